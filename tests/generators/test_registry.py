"""mgc.generators.registry: kinds, parameters matching the functions, generate()."""

from __future__ import annotations

import inspect
import subprocess
import sys

import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.generators import KINDS, generate, get_kind, kinds


def test_kinds():
    assert kinds() == ("random", "geometric", "weighted-trap", "unweighted-trap", "lp-gap")


@pytest.mark.parametrize("name", list(KINDS))
def test_parameters_match_the_function_signature(name):
    kind = KINDS[name]
    sig = inspect.signature(kind.function)
    fn_params = {p: v for p, v in sig.parameters.items() if p not in ("rng", "name")}
    assert [p.name for p in kind.params] == list(fn_params)
    for param in kind.params:
        fp = fn_params[param.name]
        if param.required:
            assert fp.default is inspect.Parameter.empty
        else:
            assert fp.default == param.default, param.name
        assert param.type in ("int", "float", "bool", "str", "floats")
        if param.default is None and not param.required:
            assert param.optional, param.name
    assert "rng" in sig.parameters and "name" in sig.parameters


def test_generate_runs_each_kind_and_records_the_kind():
    samples = {"random": dict(k=2, m=2, n=4), "geometric": dict(k=2, m=9, n=10)}
    for name in KINDS:
        inst = generate(name, seed=5, **samples.get(name, {}))
        assert isinstance(inst, mgc.Instance)
        assert inst.meta["generator"] == name and inst.meta["seed"] == 5


def test_unknown_kind_lists_the_known_ones():
    with pytest.raises(InvalidArgumentError, match="known: random, geometric"):
        get_kind("spiral")
    with pytest.raises(InvalidArgumentError):
        generate("spiral", seed=0)


def test_unknown_and_missing_parameters():
    with pytest.raises(InvalidArgumentError, match="not a parameter of 'lp-gap'"):
        generate("lp-gap", seed=0, n=3)
    with pytest.raises(InvalidArgumentError) as info:
        generate("random", seed=0, k=2, m=2)
    assert info.value.field == "n"


def test_registry_imports_no_numpy():
    code = "import sys, mgc.generators.registry; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
