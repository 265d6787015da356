"""Docstring examples of mgc.sim run as tests; importing mgc.sim stays light."""

from __future__ import annotations

import doctest
import importlib
import subprocess
import sys

import pytest

MODULES = ["mgc.sim", "mgc.sim.world", "mgc.sim.simulation", "mgc.sim.registry", "mgc.sim.config",
           "mgc.sim._pairs"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    failures, tried = doctest.testmod(importlib.import_module(name),
                                      optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0


def test_import_is_light():
    code = ("import sys, mgc.sim; from mgc.sim import SimulationConfig; "
            "print(any(m in sys.modules for m in ('matplotlib', 'scipy', 'highspy', 'numba')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
