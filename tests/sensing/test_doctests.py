"""Docstring examples of mgc.sensing run as tests."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["mgc.sensing.camera", "mgc.sensing.footprint", "mgc.sensing.backprojection",
           "mgc.sensing.quality", "mgc.sensing.trajectories", "mgc.sensing._hull",
           "mgc.sensing.maps", "mgc.sensing.validation"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert failures == 0
    assert tried > 0 or name == "mgc.sensing._hull"


def test_import_is_light():
    import subprocess
    import sys

    code = ("import sys, mgc.sensing; "
            "print(any(m in sys.modules for m in ('shapely', 'matplotlib', 'scipy')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
