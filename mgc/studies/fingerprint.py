"""Fingerprints of the code that computes a study job, so stored results are never stale.

:func:`code_fingerprint` hashes the source of some modules *and of every module of the same
top-level package they import*, transitively: the import statements are read from the source
with :mod:`ast` (lazy imports inside functions included, nothing is executed), so a change to
a solver, to the objective it calls or to the record format changes the fingerprint, and a job
computed by the old code is not answered from the store (:attr:`mgc.studies.Job.key` includes
it). Editing a comment changes it too: the rule errs on the side of recomputing.

The fingerprint is the SHA-256 (first 16 hex digits) of the sorted module names and their
source bytes; it is cached per process (source files are read once; a few dozen files take a
few milliseconds). A module without a source file (a compiled extension, a frozen module)
contributes its name and, for extensions, the file's size and modification time.

>>> len(code_fingerprint(["mgc.objective"]))
16
>>> "mgc.instance" in module_closure(["mgc.objective"])
True
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import os
from collections.abc import Iterable
from functools import lru_cache

__all__ = ["code_fingerprint", "module_closure", "clear_cache"]


@lru_cache(maxsize=None)
def _source_of(name: str) -> tuple[str | None, bytes]:
    """``(origin, source bytes)`` of module ``name`` (without importing it when possible)."""
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError, AttributeError):
        return None, b""
    if spec is None or not spec.origin or spec.origin in ("built-in", "frozen"):
        return None, b""
    origin = spec.origin
    if not origin.endswith(".py"):
        try:
            st = os.stat(origin)
        except OSError:
            return origin, b""
        return origin, f"{st.st_size}:{st.st_mtime_ns}".encode()
    try:
        with open(origin, "rb") as fh:
            return origin, fh.read()
    except OSError:
        return origin, b""


def _is_package(name: str) -> bool:
    origin, _ = _source_of(name)
    return bool(origin) and os.path.basename(origin) == "__init__.py"


def _imports(name: str, source: bytes, root: str) -> set[str]:
    """Modules of package ``root`` that the source of module ``name`` imports."""
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError):
        return set()
    package = name if _is_package(name) else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1] if node.level > 1 else base
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if not module:
                continue
            found.add(module)
            for alias in node.names:  # `from pkg import sub` may name a submodule
                found.add(f"{module}.{alias.name}")
    out = set()
    for mod in found:
        if mod == root or mod.startswith(root + "."):
            while mod and _source_of(mod)[0] is None:  # an attribute, not a module
                mod = mod.rpartition(".")[0]
            if mod:
                out.add(mod)
    return out


@lru_cache(maxsize=None)
def _closure(names: tuple[str, ...]) -> frozenset[str]:
    seen: set[str] = set()
    todo = list(names)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        root = name.split(".")[0]
        _, source = _source_of(name)
        if source:
            todo.extend(_imports(name, source, root) - seen)
    return frozenset(seen)


def module_closure(modules: Iterable[str]) -> frozenset[str]:
    """``modules`` and every module of their top-level packages they import, transitively."""
    return _closure(tuple(sorted(set(modules))))


@lru_cache(maxsize=None)
def _fingerprint(names: tuple[str, ...]) -> str:
    h = hashlib.sha256(b"mgc-code-fingerprint-1")
    for name in sorted(_closure(names)):
        _, source = _source_of(name)
        h.update(name.encode() + b"\0" + hashlib.sha256(source).digest())
    return h.hexdigest()[:16]


def code_fingerprint(modules: Iterable[str]) -> str:
    """The fingerprint of ``modules`` and their imports (see the module docstring)."""
    return _fingerprint(tuple(sorted(set(modules))))


def clear_cache() -> None:
    """Forget the cached sources and fingerprints (after editing code in a running process)."""
    _source_of.cache_clear()
    _closure.cache_clear()
    _fingerprint.cache_clear()
