"""The method registry: one :class:`Method` record describes each solve method.

A record holds the method's name, its implementing function, its kind, its guarantee *as
data* (:class:`Guarantee`), its options (derived from the function's signature, with a
description and a check where one is needed), whether it takes a time limit, and a version.
Everything else reads the record: :func:`mgc.solve` (dispatch and option checks),
``mgc methods`` (the listing, ``--json`` and ``--markdown``), the README's Methods table
(:func:`methods_table`, checked by a test), the contract test that runs every method, the
study runner's option checks and the counterexample search's guarantees.

Kinds: ``"heuristic"`` (an assignment, a guarantee, maybe a bound), ``"exact"`` (proves
optimality unless a limit stops it) and ``"relaxation"`` (a bound only).

Where methods come from, in this order:

* mgc's own: every module of :mod:`mgc.solvers` that defines ``METHODS`` (a tuple of
  :class:`Method`), so adding one touches no other file;
* installed plugins: the entry point group ``mgc.methods``, one entry point per method, named
  like it and pointing at its :class:`Method` (``name = "package.module:RECORD"``); an entry
  point is imported only when its method is first asked for;
* :func:`register_method` at run time.

:func:`mgc.solve` also takes ``method=`` a callable ``f(instance, **options)`` returning a
:class:`~mgc.Result` or an assignment, or a :class:`Method` (networkx's ``method=`` is the
model): no registration needed.

>>> from mgc.solvers import method_info
>>> g = method_info("greedy")
>>> g.kind, g.guarantee.statement.split(" (")[0], g.guarantee.ratio(8)
('heuristic', 'objective >= OPT / 2', 0.5)
>>> method_info("lp").guarantee.ratio(2)  # OPT / bound >= 1 - (1 - 1/k)^k
0.75
>>> [o.name for o in method_info("local-search").options]
['start', 'strategy', 'max_passes']
"""

from __future__ import annotations

import importlib
import inspect
import math
import pkgutil
import typing
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from mgc.errors import InvalidArgumentError, SolverError
from mgc.validation import check_bool, check_choice, check_float, check_int

__all__ = ["Method", "Option", "Guarantee", "KINDS", "ENTRY_POINT_GROUP", "methods",
           "method_info", "register_method", "unregister_method", "resolve_method",
           "is_builtin", "methods_table", "NO_GUARANTEE", "half", "one", "one_minus_inv_e",
           "lp_factor"]

KINDS = ("heuristic", "exact", "relaxation")

#: The entry point group through which installed packages provide methods.
ENTRY_POINT_GROUP = "mgc.methods"

#: Parameters of a method's function that are :func:`mgc.solve`'s own, not options.
_SOLVE_PARAMETERS = ("instance", "time_limit", "rng")


# ---------------------------------------------------------------------------- guarantees
def half(n_robots: int) -> float:
    """The ratio 1/2 (greedy's)."""
    return 0.5


def one(n_robots: int) -> float:
    """The ratio 1 (an exact method's)."""
    return 1.0


def one_minus_inv_e(n_robots: int) -> float:
    """The ratio 1 - 1/e (Filmus and Ward's local search)."""
    return 1.0 - math.exp(-1.0)


def lp_factor(n_robots: int) -> float:
    """``1 - (1 - 1/k)^k``: independent rounding's factor against the LP for k robots.

    It decreases from 1 (k = 1) to 1 - 1/e; the ``lp-gap`` family makes it tight.
    """
    k = max(1, int(n_robots))
    return 1.0 - (1.0 - 1.0 / k) ** k


@dataclass(frozen=True)
class Guarantee:
    """What a method proves about its answer, as data.

    ``statement`` is the inequality (``"objective >= OPT / 2"``), ``source`` the reference
    it rests on, ``formula`` the ratio in words (``"1/2"``, ``"1 - (1 - 1/k)^k"``) and
    ``ratio_of`` computes it. :meth:`ratio` is the proven lower bound, for an instance with
    ``k`` robots, on ``objective / OPT`` (methods returning assignments) or on ``OPT / bound``
    (relaxations); None when nothing is proven. It holds for every result whose ``limit`` is
    None (a limit may void it; the statement says what is left then), up to the tolerances
    the statement names.
    """

    statement: str
    source: str
    formula: str = "none"
    ratio_of: Callable[..., float] | None = field(default=None, repr=False, compare=False)

    def ratio(self, n_robots: int, **options: Any) -> float | None:
        """The proven ratio for an instance with ``n_robots`` robots (None: no guarantee).

        ``options`` are the method's options of the run (e.g. ``graph=`` of a decentralised
        method, whose guarantee is a function of the communication graph); those that
        ``ratio_of`` does not take are ignored, and without options the ratio is that of the
        method's defaults. ``ratio_of(k)`` alone (every guarantee that depends on k only) is
        called as before.
        """
        n_robots = check_int("n_robots", n_robots, minimum=1)
        if self.ratio_of is None:
            return None
        return float(self.ratio_of(n_robots, **_accepted(self.ratio_of, options)))

    @classmethod
    def best_of(cls, parts: Sequence["Guarantee"], *, statement: str, source: str) -> "Guarantee":
        """The guarantee of a method returning the best of ``parts``' answers: the largest
        of their ratios, for every k (and options)."""
        ratios = tuple(p.ratio_of for p in parts if p.ratio_of is not None)
        formula = "max(" + ", ".join(dict.fromkeys(p.formula for p in parts
                                                   if p.ratio_of is not None)) + ")"

        def ratio_of(k: int, **options: Any) -> float:
            return max(r(k, **_accepted(r, options)) for r in ratios)

        return cls(statement, source, formula, ratio_of if ratios else None)


def _accepted(function: Callable[..., Any], options: Mapping[str, Any]) -> dict[str, Any]:
    """The entries of ``options`` that ``function`` takes as keywords (all of them with
    ``**kwargs``; none when its signature cannot be read)."""
    if not options:
        return {}
    try:
        params = inspect.signature(function).parameters.values()
    except (TypeError, ValueError):
        return {}
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return dict(options)
    names = {p.name for p in params if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)}
    return {k: v for k, v in options.items() if k in names}


#: The guarantee of a method that states none (a callable passed to ``mgc.solve``).
NO_GUARANTEE = Guarantee("none stated", "", "none", None)


# ---------------------------------------------------------------------------- options
@dataclass(frozen=True)
class Option:
    """One keyword option of a method: derived from the function's signature.

    ``type`` is the annotation as written; ``choices`` come from a ``Literal[...]``
    annotation; ``check(value)`` returns the value to pass or raises
    :class:`~mgc.errors.InvalidArgumentError` (None: the function checks it itself).
    """

    name: str
    default: Any
    type: str
    description: str = ""
    choices: tuple[Any, ...] | None = None
    check: Callable[[Any], Any] | None = field(default=None, repr=False, compare=False)

    def validate(self, value: Any) -> Any:
        return value if self.check is None else self.check(value)


def _annotation_text(annotation: Any) -> str:
    if annotation is inspect.Parameter.empty:
        return "any"
    if isinstance(annotation, str):
        return annotation
    return getattr(annotation, "__name__", None) or str(annotation).replace("typing.", "")


def _derived_check(name: str, hint: Any) -> tuple[tuple[Any, ...] | None, Callable | None]:
    """``(choices, check)`` from a resolved type hint (None, None when nothing is derivable)."""
    if typing.get_origin(hint) is typing.Literal:
        choices = typing.get_args(hint)
        if all(isinstance(c, str) for c in choices):
            return choices, lambda v: check_choice(name, v, choices)
        return choices, None
    if hint is bool:
        return None, lambda v: check_bool(name, v)
    if hint is int:
        return None, lambda v: check_int(name, v)
    if hint is float:
        return None, lambda v: check_float(name, v)
    return None, None


def _options_of(function: Callable[..., Any], descriptions: Mapping[str, str],
                checks: Mapping[str, Callable[[Any], Any]]) -> tuple[tuple[Option, ...], bool, bool, bool]:
    """``(options, takes_time_limit, takes_rng, takes_any_keyword)`` of ``function``."""
    try:
        params = list(inspect.signature(function).parameters.values())
    except (TypeError, ValueError):  # a builtin without a signature: nothing is known
        return (), False, False, True
    try:
        hints = typing.get_type_hints(function)
    except Exception:  # noqa: BLE001 - an unresolvable annotation: fall back to the text
        hints = {}
    options = []
    for k, p in enumerate(params):
        if k == 0 or p.name in _SOLVE_PARAMETERS or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue  # the instance, solve's own parameters, *args / **kwargs
        choices, check = _derived_check(p.name, hints.get(p.name, p.annotation))
        if p.name in checks:
            check = checks[p.name]
        default = None if p.default is inspect.Parameter.empty else p.default
        kind = "str" if choices and all(isinstance(c, str) for c in choices) \
            else _annotation_text(p.annotation)
        options.append(Option(p.name, default, kind, descriptions.get(p.name, ""), choices,
                              check))
    names = {p.name for p in params}
    unknown = set(descriptions) - {o.name for o in options}
    if unknown:
        raise InvalidArgumentError("option_help", sorted(unknown),
                                   f"{getattr(function, '__name__', function)} takes no such option")
    return (tuple(options), "time_limit" in names, "rng" in names,
            any(p.kind is p.VAR_KEYWORD for p in params))


# ---------------------------------------------------------------------------- the record
@dataclass(frozen=True)
class Method:
    """A solve method: the one place it is described (see the module docstring).

    Give ``name``, ``function`` (``f(instance, *, [time_limit], [rng], **options)`` returning
    a :class:`~mgc.Result` or an assignment), ``kind`` (one of :data:`KINDS`),
    ``guarantee``, a one-line ``summary`` and a ``version`` (change it when the method's
    answers change: studies key stored results by it). ``option_help`` describes options
    and ``option_checks`` validates those whose annotation says too little (``Literal``,
    ``bool``, ``int`` and ``float`` annotations are checked without one). ``prepare(instance,
    options)``, if given, does the work that is not the solve -- imports, loading compiled
    code, starting a backend process -- and :func:`mgc.solve` calls it before its clock
    starts, so ``Result.seconds`` measures the solve alone. ``options``,
    ``takes_time_limit`` and ``takes_rng`` are derived from the function's signature.
    """

    name: str
    function: Callable[..., Any] = field(repr=False)
    kind: str
    guarantee: Guarantee
    summary: str = ""
    version: str = "1"
    option_help: Mapping[str, str] = field(default_factory=dict, repr=False)
    option_checks: Mapping[str, Callable[[Any], Any]] = field(default_factory=dict, repr=False)
    prepare: Callable[[Any, dict[str, Any]], None] | None = field(default=None, repr=False,
                                                                  compare=False)
    options: tuple[Option, ...] = field(init=False, repr=False)
    takes_time_limit: bool = field(init=False)
    takes_rng: bool = field(init=False, repr=False)
    takes_any_option: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip() or self.name != self.name.strip():
            raise InvalidArgumentError("name", self.name, "a method name is a non-empty string")
        if not callable(self.function):
            raise InvalidArgumentError("function", self.function, "must be callable")
        check_choice("kind", self.kind, KINDS)
        if not isinstance(self.guarantee, Guarantee):
            raise InvalidArgumentError("guarantee", self.guarantee, "must be an mgc Guarantee")
        if not isinstance(self.version, str) or not self.version:
            raise InvalidArgumentError("version", self.version, "must be a non-empty string")
        options, takes_time_limit, takes_rng, takes_any = _options_of(
            self.function, self.option_help, self.option_checks)
        object.__setattr__(self, "options", options)
        object.__setattr__(self, "takes_time_limit", takes_time_limit)
        object.__setattr__(self, "takes_rng", takes_rng)
        object.__setattr__(self, "takes_any_option", takes_any)
        if not self.summary:
            doc = inspect.getdoc(self.function) or ""
            object.__setattr__(self, "summary", doc.strip().split("\n")[0])

    def option(self, name: str) -> Option:
        """The :class:`Option` called ``name``."""
        for o in self.options:
            if o.name == name:
                return o
        raise InvalidArgumentError("option", name, self._takes())

    def _takes(self) -> str:
        names = [o.name for o in self.options]
        return f"method {self.name!r} takes {', '.join(names) if names else 'no options'}"

    def check_options(self, options: Mapping[str, Any], *, field: str = "options") -> dict[str, Any]:
        """The keyword arguments to pass for ``options``, each checked; an unknown one (or one
        of ``solve``'s own parameters) is an :class:`~mgc.errors.InvalidArgumentError` naming
        the options the method takes."""
        known = {o.name: o for o in self.options}
        out: dict[str, Any] = {}
        for key, value in options.items():
            if key in known:
                out[key] = known[key].validate(value)
            elif self.takes_any_option and key not in _SOLVE_PARAMETERS:
                out[key] = value
            else:
                raise InvalidArgumentError(field, key, self._takes())
        return out

    def describe(self) -> dict[str, Any]:
        """A JSON-friendly description (what ``mgc methods --json`` prints)."""
        return {
            "name": self.name, "kind": self.kind, "summary": self.summary,
            "version": self.version, "time_limit": self.takes_time_limit,
            "guarantee": {"statement": self.guarantee.statement, "ratio": self.guarantee.formula,
                          "source": self.guarantee.source},
            "options": [{"name": o.name, "type": o.type, "default": _jsonable(o.default),
                         "choices": list(o.choices) if o.choices else None,
                         "description": o.description} for o in self.options],
        }


def _jsonable(value: Any) -> Any:
    return value if isinstance(value, (str, int, float, bool, type(None))) else repr(value)


# ---------------------------------------------------------------------------- the registry
#: Solver modules listed first, and last (the rest follow by name between): the registry's order.
_FIRST = {"greedy": 0, "ilp": 1, "lp": 2, "brute_force": 3}
_LAST = {"decentralised": 10}

_BUILTIN: dict[str, Method] | None = None
_REGISTERED: dict[str, Method] = {}
_PLUGINS: dict[str, Any] | None = None   # entry point name -> entry point, then Method


def _builtin() -> dict[str, Method]:
    global _BUILTIN
    if _BUILTIN is None:
        import mgc.solvers as package  # deferred: the package imports this registry

        found: dict[str, Method] = {}
        infos = sorted(pkgutil.iter_modules(package.__path__),
                       key=lambda i: (_FIRST.get(i.name, _LAST.get(i.name, 9)), i.name))
        for info in infos:
            if info.name.startswith("_"):
                continue
            module = importlib.import_module(f"{package.__name__}.{info.name}")
            for record in getattr(module, "METHODS", ()):
                if record.name in found:
                    raise RuntimeError(f"method {record.name!r} is defined twice")
                found[record.name] = record
        _BUILTIN = found
    return _BUILTIN


def _plugins() -> dict[str, Any]:
    global _PLUGINS
    if _PLUGINS is None:
        from importlib.metadata import entry_points

        builtin = _builtin()
        _PLUGINS = {ep.name: ep for ep in sorted(entry_points(group=ENTRY_POINT_GROUP),
                                                 key=lambda ep: ep.name)
                    if ep.name not in builtin}
    return _PLUGINS


def _load_plugin(name: str) -> Method:
    entry = _plugins()[name]
    if isinstance(entry, Method):
        return entry
    try:
        record = entry.load()
    except Exception as exc:  # noqa: BLE001 - a broken plugin is reported, not a traceback
        raise SolverError(f"method {name!r} (entry point {entry.value!r}) cannot be "
                          f"loaded: {type(exc).__name__}: {exc}") from None
    if not isinstance(record, Method) or record.name != name:
        raise SolverError(f"entry point {name!r} = {entry.value!r} must name an mgc Method "
                          f"called {name!r}, not {record!r}")
    _plugins()[name] = record
    return record


def methods(*, own_only: bool = False) -> list[str]:
    """The names of every available method: mgc's own, then plugins, then registered ones
    (``own_only``: mgc's own only, without looking for plugins)."""
    if own_only:
        return list(_builtin())
    return [*_builtin(), *_plugins(), *(n for n in _REGISTERED if n not in _plugins())]


def method_info(name: str) -> Method:
    """The :class:`Method` record of ``name``; an unknown name is an
    :class:`~mgc.errors.InvalidArgumentError` listing the known ones."""
    if isinstance(name, str):
        if name in _builtin():
            return _builtin()[name]
        if name in _REGISTERED:
            return _REGISTERED[name]
        if name in _plugins():
            return _load_plugin(name)
    raise InvalidArgumentError("method", name, f"unknown method; known: {', '.join(methods())}")


def register_method(method: Method | str, function: Callable[..., Any] | None = None, *,
                    kind: str = "heuristic", guarantee: Guarantee = NO_GUARANTEE,
                    summary: str = "", version: str = "1",
                    option_help: Mapping[str, str] | None = None,
                    option_checks: Mapping[str, Callable[[Any], Any]] | None = None,
                    replace: bool = False) -> Method:
    """Make a method available to :func:`mgc.solve`, ``mgc methods``, studies and tests.

    Pass a :class:`Method`, or its ``name`` and ``function`` with the record's other fields
    as keywords. A name already taken is an error unless ``replace`` (mgc's own methods can
    not be replaced). Returns the record; :func:`unregister_method` removes it again.

    >>> import mgc
    >>> def first_choice(instance):
    ...     '''Every robot takes its first trajectory.'''
    ...     return [0] * instance.n_robots
    >>> record = mgc.register_method("first-choice", first_choice)
    >>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    >>> r = mgc.solve(inst, method="first-choice")
    >>> r.method, r.status.value, r.objective
    ('first-choice', 'approximate', 1.5)
    >>> unregister_method("first-choice")
    """
    if not isinstance(method, Method):
        method = Method(method, function, kind=kind, guarantee=guarantee, summary=summary,  # type: ignore[arg-type]
                        version=version, option_help=dict(option_help or {}),
                        option_checks=dict(option_checks or {}))
    elif function is not None:
        raise InvalidArgumentError("function", function, "give a Method or a name and a function")
    check_bool("replace", replace)
    if method.name in _builtin():
        raise InvalidArgumentError("name", method.name, "is one of mgc's own methods")
    if not replace and (method.name in _REGISTERED or method.name in _plugins()):
        raise InvalidArgumentError("name", method.name, "is registered already (replace=True "
                                   "replaces it)")
    _REGISTERED[method.name] = method  # shadows a plugin of the same name (replace=True)
    return method


def unregister_method(name: str) -> None:
    """Remove a method added by :func:`register_method` (mgc's own and plugins stay)."""
    if name not in _REGISTERED:
        raise InvalidArgumentError("name", name, "was not added by register_method")
    del _REGISTERED[name]


def resolve_method(method: str | Method | Callable[..., Any]) -> Method:
    """The record for :func:`mgc.solve`'s ``method=``: a name, a :class:`Method`, or a
    callable (described by a record without a guarantee, of kind ``"heuristic"``)."""
    if isinstance(method, Method):
        return method
    if isinstance(method, str):
        return method_info(method)
    if callable(method):
        return Method(getattr(method, "__name__", None) or type(method).__name__, method,
                      kind="heuristic", guarantee=NO_GUARANTEE)
    raise InvalidArgumentError("method", method, "must be a method name, an mgc Method or a "
                               f"callable; known names: {', '.join(methods())}")


def is_builtin(method: Method) -> bool:
    """Is ``method`` one of mgc's own records (whose results need no re-checking)?"""
    return _builtin().get(method.name) is method


# ---------------------------------------------------------------------------- documents
def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def methods_table(names: Iterable[str] | None = None) -> str:
    """The Markdown table of methods (the README's, and ``mgc methods --markdown``)."""
    rows = ["| method | kind | what it does | guarantee | proven ratio | options | time limit |",
            "|---|---|---|---|---|---|---|"]
    for name in (methods() if names is None else names):
        m = method_info(name)
        opts = ", ".join(f"`{o.name}`" + ("" if o.default is None else f" = `{o.default!r}`")
                         for o in m.options) or "-"
        rows.append(f"| `{m.name}` | {m.kind} | {_cell(m.summary)} | "
                    f"{_cell(m.guarantee.statement)} | {_cell(m.guarantee.formula)} | "
                    f"{_cell(opts)} | {'yes' if m.takes_time_limit else 'no'} |")
    return "\n".join(rows)
