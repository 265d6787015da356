"""Every docstring example in the package runs as a test (they are part of the documented
contract); a module is found by walking mgc, so a new one needs no edit here."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import mgc


def _modules() -> list[str]:
    names = ["mgc"]
    for info in pkgutil.walk_packages(mgc.__path__, prefix="mgc."):
        if info.name != "mgc.__main__":  # the command itself: importing it runs it
            names.append(info.name)
    return sorted(names)


MODULES = _modules()


def _examples(name: str) -> int:
    module = importlib.import_module(name)
    return sum(len(t.examples) for t in doctest.DocTestFinder().find(module, name))


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    failures, _ = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE
                                  | doctest.ELLIPSIS, raise_on_error=False, verbose=False)
    assert failures == 0


def test_the_core_modules_have_examples():
    for name in ("mgc.instance", "mgc.objective", "mgc.solvers", "mgc.solvers.registry",
                 "mgc.verify", "mgc.result", "mgc.validation", "mgc._csr"):
        assert _examples(name) > 0, name
