"""Compare methods on instance files: the library behind ``mgc compare``.

For each instance file and each method one ``solve`` job runs through
:func:`mgc.studies.run_jobs` (so results are stored, resumable and reused). Each row reports
the objective, the bound, and the ratios to the **best known value** of that instance:

* the largest objective any method found for it in this run (objectives are recomputed by
  :func:`mgc.evaluate`, so each is a true lower bound on the optimum), or
* the value in the instance library's solutions file when it is larger or proven optimal.

Known values come only from the solutions file named with ``solutions=`` (``mgc compare
--solutions FILE``) or, without one, from the instance library of this mgc checkout
(``solutions.json`` of :func:`mgc.library.find_library`: ``$MGC_INSTANCES``,
``instances/`` beside the package, in the current folder or in the mgc clone it is in;
format ``mgc-solutions``), and an instance is matched **only by its content hash**
(:attr:`mgc.Instance.content_hash`): never by its file name or path, and never from a
``solutions.json`` that happens to lie in some folder above the instance (a planted file
cannot rate a result). In an entry, ``"optimum": {"value", "tag", "bound"}`` gives the value,
tagged ``"opt"`` (proven optimal) or ``"best"`` (best known, with the best proven ``bound``).
Simpler files are read too: an entry may hold ``"value"``/``"objective"``/``"opt"`` and
``"status"``/``"tag"`` (``"optimal"``, ``"best_known"``) itself, and ``"instances"`` (or
``"solutions"``) may be a list of entries or an object mapping names to entries; an entry
without ``"content_hash"`` is ignored.

``ratio = objective / best`` (<= 1, 1 for the best method) and ``bound_ratio = bound / best``
(>= 1 for a valid bound); both are None when undefined (best 0 counts a 0 as ratio 1). A
method's bound below the objective another method found is listed in
:attr:`CompareReport.inconsistencies`: one of the methods is wrong.

**Claims are checked, not trusted.** A value from a solutions file (the library's, one named
by ``MGC_INSTANCES``, or ``solutions=``) is a claim about the instance, checked against what
the run itself proved: a claimed optimum or best-known value above the smallest bound a
method of the run proved (``claimed OPT = 100`` where ``ilp`` just proved ``OPT <= 7.24``), a
claimed optimum below the value of an assignment the run found, or a claimed bound below it,
is a :class:`~mgc.errors.FormatError` naming the solutions file and the entry
(``instances[12]``); the rows computed are in the store, so the run, with a corrected file, is
answered from it. Stored rows are checked too (:mod:`mgc.studies.checks`): a row that fails
its check is computed again and :attr:`CompareReport.recomputed` counts it.

Each row names its ``file`` (instance names need not be unique: five library files are
called ``geometric-k20-m9-n200-s1``). A directory among the files stands for the instance
files under it (:func:`instance_files`: hidden folders, virtual environments and installed
packages are not entered; the number and size of the files found are checked before any is
read). :func:`summarise` gives one line per method (mean, median and worst ratio to the best
known, mean time) and :func:`plot` draws them.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mgc
from mgc import plotting
from mgc.budget import memory_budget_bytes
from mgc.errors import FormatError, InvalidArgumentError
from mgc.files import check_depth, read_text
from mgc.library import find_library
from mgc.solvers import method_info
from mgc.studies.jobs import Job
from mgc.studies.runner import run_jobs
from mgc.validation import check_budget

__all__ = [
    "CONSISTENCY_RTOL",
    "DEFAULT_STORE",
    "INSTANCE_SUFFIXES",
    "LOADED_BYTES_PER_FILE_BYTE",
    "MAX_FILES",
    "SKIPPED_FOLDERS",
    "CompareReport",
    "Solutions",
    "compare",
    "instance_files",
    "load_solutions",
    "plot",
    "summarise",
]

#: Where ``mgc compare`` keeps its store unless told otherwise.
DEFAULT_STORE = os.path.join(".mgc", "studies.sqlite")

#: Relative slack for the consistency checks (objective <= bound).
CONSISTENCY_RTOL = 1e-7

@dataclass
class Solutions:
    """Values from one solutions file, looked up by content hash only."""

    path: Path | None = None
    by_hash: dict[str, dict[str, Any]] = field(default_factory=dict)

    def lookup(self, instance_path: Path | None, content_hash: str) -> dict[str, Any] | None:
        """The entry of the instance with ``content_hash`` (``instance_path`` is not used:
        a file's name proves nothing about its content)."""
        return self.by_hash.get(content_hash)

    def contradiction(self, entry: Mapping[str, Any], *, proven_bound: float | None,
                      bound_by: str = "", best_found: float | None = None,
                      found_by: str = "", rtol: float = CONSISTENCY_RTOL) -> str | None:
        """Why the claim of ``entry`` (from :meth:`lookup`) contradicts what a run proved:
        ``proven_bound`` (the smallest upper bound on OPT the run proved, by ``bound_by``) and
        ``best_found`` (the largest value of an assignment the run found, by ``found_by``);
        None when it does not. Slack ``rtol`` relative to the values compared."""
        def above(a: float, b: float) -> bool:
            return a > b + rtol * max(abs(a), abs(b))

        claimed, tag = entry["value"], entry["tag"]
        what = "optimum" if tag == "optimal" else "best-known value"
        if proven_bound is not None and above(claimed, proven_bound):
            return (f"claims the {what} {claimed:.10g}, but {bound_by or 'the run'} proved "
                    f"OPT <= {proven_bound:.10g}")
        if best_found is not None and tag == "optimal" and above(best_found, claimed):
            return (f"claims the optimum {claimed:.10g}, but {found_by or 'the run'} found an "
                    f"assignment worth {best_found:.10g}")
        bound = entry.get("bound")
        if best_found is not None and bound is not None and above(best_found, bound):
            return (f"claims OPT <= {bound:.10g}, but {found_by or 'the run'} found an "
                    f"assignment worth {best_found:.10g}")
        return None

    def refuse(self, entry: Mapping[str, Any], why: str, *, more: int = 0) -> FormatError:
        """The error of a contradicted ``entry``: names this file and the entry."""
        where = entry.get("entry") or "an entry"
        detail = f"{where} (content hash {str(entry.get('content_hash'))[:16]}...): {why}"
        if more:
            detail += f" (and {more} more contradicted entr{'ies' if more > 1 else 'y'})"
        return FormatError("", str(self.path), detail + "; correct or remove the entry",
                           source=str(self.path))


_TAGS = {"opt": "optimal", "optimal": "optimal", "best": "best_known", "best_known": "best_known",
         "best-known": "best_known", "infeasible": "infeasible"}


def _entry(raw: Any, where: str, path: Path) -> dict[str, Any] | None:
    if not isinstance(raw, Mapping):
        raise FormatError(where, raw, "must be a JSON object", source=str(path))
    source = raw.get("optimum") if isinstance(raw.get("optimum"), Mapping) else raw
    value = next((source[k] for k in ("value", "objective", "opt") if k in source), None)
    tag = next((source[k] for k in ("tag", "status") if k in source and str(source[k]) in _TAGS),
               "best_known")
    if value is None:
        return None
    bound = source.get("bound")
    for name, v in (("value", value), ("bound", bound)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))):
            raise FormatError(f"{where}.{name}", v, "must be a number", source=str(path))
    tag = _TAGS[str(tag)]
    if tag == "optimal" and bound is None:
        bound = value
    return {"value": float(value), "tag": tag, "bound": None if bound is None else float(bound),
            "content_hash": raw.get("content_hash") or raw.get("hash"),
            "file": raw.get("file") or raw.get("path"), "entry": where}


def load_solutions(path: str | os.PathLike[str]) -> Solutions:
    """Read a solutions file (format in the module docstring)."""

    path = Path(path)
    try:
        doc = json.loads(read_text(path))
    except (json.JSONDecodeError, RecursionError, ValueError) as exc:
        raise FormatError("", str(path), f"not a JSON solutions file: {exc}", source=str(path)) from None
    check_depth(doc, source=str(path))
    if not isinstance(doc, Mapping):
        raise FormatError("", str(path), "a solutions file holds a JSON object", source=str(path))
    items = doc.get("instances", doc.get("solutions"))
    out = Solutions(path=path)
    if items is None:
        return out
    pairs: list[tuple[str | None, Any]]
    if isinstance(items, Mapping):
        pairs = list(items.items())
    elif isinstance(items, list):
        pairs = [(None, e) for e in items]
    else:
        raise FormatError("instances", items, "must be a list or an object", source=str(path))
    for i, (name, raw) in enumerate(pairs):
        entry = _entry(raw, f"instances[{name if name is not None else i}]", path)
        if entry is None:
            continue
        if entry["content_hash"]:
            out.by_hash[str(entry["content_hash"])] = entry
    return out


def _default_solutions() -> Solutions | None:
    folder = find_library()
    return load_solutions(folder / "solutions.json") if folder is not None else None


#: The file names a directory given to :func:`compare` expands to.
INSTANCE_SUFFIXES = (".json", ".json.gz")

#: Folders the expansion of a directory never enters (besides hidden ones, ``.name``, and
#: any folder holding a ``pyvenv.cfg``, a virtual environment): installed packages and
#: caches are not instance libraries.
SKIPPED_FOLDERS = frozenset({"node_modules", "site-packages", "dist-packages", "__pycache__"})

#: At most this many files are compared unless ``max_files`` says otherwise.
MAX_FILES = 1000

#: Memory a loaded instance keeps per byte of its file (measured on the library's largest
#: ``.json.gz`` files: 3.2 and 4.2 bytes per compressed byte, about 1 per byte of JSON);
#: the files a comparison names must fit in the memory budget by this estimate.
LOADED_BYTES_PER_FILE_BYTE = 5


def _skipped(folder: str, name: str) -> bool:
    if name.startswith(".") or name in SKIPPED_FOLDERS:
        return True
    return os.path.isfile(os.path.join(folder, name, "pyvenv.cfg"))


def instance_files(paths: Sequence[str | os.PathLike[str]], *,
                   max_files: int | None = MAX_FILES) -> list[tuple[Path, bool]]:
    """The files ``paths`` name, as ``(path, from_directory)``: a file as it is given, a
    directory as the regular files under it (recursively, symbolic links to folders not
    followed, hidden folders, virtual environments and :data:`SKIPPED_FOLDERS` not entered)
    whose names end in :data:`INSTANCE_SUFFIXES`, in the order of their paths relative to it
    (deterministic, whatever the file system's order). A file is listed once however often it
    is named. An empty name, a directory without such files, more than ``max_files`` files
    (None: no limit) or files too large together to be held in memory (by
    :data:`LOADED_BYTES_PER_FILE_BYTE`) are an :class:`~mgc.errors.InvalidArgumentError`,
    raised before any file is read. :func:`compare` skips a listed file of a directory that
    is another mgc document (``solutions.json``, a result): its ``format`` tells.

    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = tempfile.TemporaryDirectory()
    >>> for name in ("b.json", "sub/a.json.gz", "notes.txt", ".venv/x.json"):
    ...     (Path(folder.name) / name).parent.mkdir(exist_ok=True)
    ...     _ = (Path(folder.name) / name).write_text("{}")
    >>> [(p.relative_to(folder.name).as_posix(), d) for p, d in instance_files([folder.name])]
    [('b.json', True), ('sub/a.json.gz', True)]
    >>> folder.cleanup()
    """

    out: dict[str, tuple[Path, bool]] = {}

    def full() -> bool:
        return max_files is not None and len(out) > max_files

    for given in paths:
        text = os.fspath(given)
        if not isinstance(text, str):
            text = os.fsdecode(text)
        if not text.strip():
            raise InvalidArgumentError("files", text, "an empty name is not a file or a folder "
                                       "(name the folder: '.' for the current one)")
        path = Path(text)
        if not path.is_dir():
            out.setdefault(os.path.abspath(path), (path, False))
            if full():
                break
            continue
        found = []
        for root, dirs, names in os.walk(path, onerror=None):
            dirs[:] = sorted(d for d in dirs if not _skipped(root, d))
            for name in names:
                full_path = Path(root) / name
                if name.lower().endswith(INSTANCE_SUFFIXES) and full_path.is_file():
                    found.append(full_path)
            if max_files is not None and len(found) + len(out) > max_files:
                break
        if not found:
            raise InvalidArgumentError("", str(path), "a directory without instance files "
                                       f"({', '.join('*' + s for s in INSTANCE_SUFFIXES)})",
                                       source=str(path))
        for full_path in sorted(found, key=lambda f: f.relative_to(path).as_posix()):
            out.setdefault(os.path.abspath(full_path), (full_path, True))
        if full():
            break
    if full():
        raise InvalidArgumentError("files", ", ".join(os.fspath(p) for p in paths),
                                   f"name more than {max_files} instance files (the "
                                   "folders given hold more); give --max-files N to compare "
                                   "that many")
    total = 0
    for path, _ in out.values():
        try:
            total += os.stat(path).st_size
        except OSError:
            pass  # reported when the file is read
    check_budget("files", f"{len(out)} files of {total} bytes",
                 need=LOADED_BYTES_PER_FILE_BYTE * total, limit=memory_budget_bytes(),
                 override="compare fewer files, or set MGC_MAX_BYTES")
    return list(out.values())


@dataclass
class CompareReport:
    """Rows (one per instance x method, in input order), what the run did, and the files of
    the directories given that were skipped (other mgc documents)."""

    rows: list[dict[str, Any]]
    computed: int
    from_store: int
    errors: int
    seconds: float
    inconsistencies: list[str]
    failed: int = 0
    rechecked: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)

    @property
    def recomputed(self) -> int:
        """Stored rows that failed their check and were computed again (of ``computed``)."""
        return len(self.rechecked)

    @property
    def summary(self) -> list[dict[str, Any]]:
        """One line per method: :func:`summarise` of the rows."""
        return summarise(self.rows)


def _parse_methods(methods: Sequence[str] | str) -> list[str]:

    if isinstance(methods, str):
        methods = [m.strip() for m in methods.split(",")]
    methods = [m for m in methods if m]
    if not methods:
        raise InvalidArgumentError("methods", methods, "name at least one method")
    for m in methods:
        method_info(m)  # an unknown method is a clear error listing the known ones
    return list(dict.fromkeys(methods))


def _check_options(options: Mapping[str, Mapping[str, Any]] | None,
                   methods: list[str]) -> dict[str, dict[str, Any]]:
    """Refuse, before anything runs, options for methods not compared, not taken or invalid
    (the method's own record checks them, as :func:`mgc.solve` does)."""

    out: dict[str, dict[str, Any]] = {}
    for method, opts in (options or {}).items():
        if method not in methods:
            raise InvalidArgumentError("options", method, f"is not one of the methods compared ({', '.join(methods)})")
        method_info(method).check_options(opts, field=f"options[{method!r}]")
        out[method] = dict(opts)
    return out


def compare(files: Sequence[str | os.PathLike[str]], methods: Sequence[str] | str, *,
            store: Any, time_limit: float | None = None,
            options: Mapping[str, Mapping[str, Any]] | None = None,
            workers: int | None = None, scheduler: str | None = None,
            scheduler_file: str | None = None, solutions: str | os.PathLike[str] | None = None,
            retry_errors: bool = False, progress: Any = None,
            max_files: int | None = MAX_FILES) -> CompareReport:
    """Solve every file with every method and compare (see the module docstring).

    ``files`` are instance files or directories of them (:func:`instance_files`, at most
    ``max_files`` of them).
    ``store`` is a :class:`~mgc.studies.Store`; ``options`` maps a method name to its solve
    options; the other arguments go to :func:`mgc.studies.run_jobs`.
    """
    methods = _parse_methods(methods)
    if not files:
        raise InvalidArgumentError("files", [], "name at least one instance file")
    options = _check_options(options, methods)
    listed = instance_files(files, max_files=max_files)  # sizes before any file is read
    sols = load_solutions(solutions) if solutions is not None else _default_solutions()
    instances = []
    jobs = []
    skipped: list[str] = []
    # A method's version is part of the job's key (and the code fingerprint of its module,
    # Job.code): a method whose answers change gets new keys; its stored results are computed
    # again.
    versions = {m: f"{mgc.__version__}+{m}.{method_info(m).version}" for m in methods}
    for path, from_directory in listed:
        try:
            inst = mgc.load(path)
        except FormatError as exc:
            if from_directory and exc.field == "format":  # another mgc document
                skipped.append(str(path))
                continue
            raise
        instances.append((path, inst))
        for m in methods:
            jobs.append(Job("solve", inst, {"method": m, **dict(options.get(m, {}))},
                            time_limit=time_limit, version=versions[m],
                            labels={"file": str(path), "instance": inst.name}))
    if not instances:
        raise InvalidArgumentError("", skipped, "no instance files: every file under the "
                                   "directories is another mgc document (skipped: "
                                   f"{', '.join(skipped)})", source=", ".join(map(str, files)))
    report = run_jobs(jobs, store=store, workers=workers, scheduler=scheduler,
                      scheduler_file=scheduler_file, retry_errors=retry_errors, progress=progress)
    rows: list[dict[str, Any]] = []
    problems: list[str] = []
    contradicted: list[tuple[dict[str, Any], str]] = []
    per_instance = len(methods)
    for idx, (path, inst) in enumerate(instances):
        outs = report.outcomes[idx * per_instance:(idx + 1) * per_instance]
        known = sols.lookup(path, inst.content_hash) if sols is not None else None
        found = [(o.record["objective"], o.job.method) for o in outs
                 if o.ok and o.record.get("objective") is not None]
        bounds = [(o.record["upper_bound"], o.job.method) for o in outs
                  if o.ok and o.record.get("upper_bound") is not None]
        objectives = [v for v, _ in found]
        if known is not None and sols is not None:  # the claim against the run's own proof
            top_found, low_bound = max(found, default=None), min(bounds, default=None)
            why = sols.contradiction(
                known, proven_bound=low_bound[0] if low_bound else None,
                bound_by=f"{low_bound[1]} (in this run, on {path})" if low_bound else "",
                best_found=top_found[0] if top_found else None,
                found_by=f"{top_found[1]} (in this run, on {path})" if top_found else "")
            if why is not None:
                contradicted.append((known, why))
                continue
        best = max(objectives) if objectives else None
        source = "run" if best is not None else None
        if known is not None and known["tag"] in ("optimal", "best_known"):
            if best is None or known["value"] > best or known["tag"] == "optimal":
                best, source = known["value"], f"solutions ({known['tag']})"
        label = inst.name or path.name
        top = max(objectives) if objectives else None
        for o in outs:
            rec = o.record or {}
            obj, bound = rec.get("objective"), rec.get("upper_bound")
            if top is not None and bound is not None and bound < top - CONSISTENCY_RTOL * abs(top):
                problems.append(f"{path}: {o.job.method} bound {bound:.10g} is below the objective "
                                f"{top:.10g} another method found")
            rows.append({
                "instance": label, "file": str(path), "content_hash": inst.content_hash,
                "method": o.job.method, "status": rec.get("status", "error") if o.ok else "error",
                "objective": obj, "bound": bound, "gap": rec.get("gap"),
                "best_known": best, "best_source": source,
                "ratio": _ratio(obj, best), "bound_ratio": _ratio(bound, best),
                "seconds": rec.get("seconds"), "cached": o.cached, "error": o.error,
            })
    if contradicted:
        raise sols.refuse(*contradicted[0], more=len(contradicted) - 1)  # type: ignore[union-attr]
    return CompareReport(rows=rows, computed=report.computed, from_store=report.from_store,
                         errors=report.errors, seconds=report.seconds, inconsistencies=problems,
                         failed=report.failed, rechecked=report.problems, skipped=skipped)


def _ratio(value: float | None, best: float | None) -> float | None:
    if value is None or best is None:
        return None
    if best == 0:
        return 1.0 if value == 0 else None
    return value / best


def summarise(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One line per method (in the rows' order): ``jobs``, ``errors``, ``rated`` (rows with a
    ratio), ``mean_ratio``, ``median_ratio`` and ``worst_ratio`` (the smallest) of
    objective / best known, ``at_best`` (rows within :data:`CONSISTENCY_RTOL` of the best
    known), ``worst_file`` (the file of the worst ratio, None when every row is at the
    best), and ``mean_seconds`` and
    ``max_seconds`` over the rows that ended without error (a stored row keeps the time of
    the run that computed it). A statistic without data is None.

    >>> rows = [{"method": "greedy", "status": "approximate", "ratio": 0.5, "seconds": 0.25,
    ...          "file": "a.json"},
    ...         {"method": "greedy", "status": "approximate", "ratio": 1.0, "seconds": 0.75,
    ...          "file": "b.json"},
    ...         {"method": "lp", "status": "optimal", "ratio": None, "seconds": 1.0,
    ...          "file": "a.json"}]
    >>> [(s["method"], s["mean_ratio"], s["worst_ratio"], s["worst_file"], s["mean_seconds"])
    ...  for s in summarise(rows)]
    [('greedy', 0.75, 0.5, 'a.json', 0.5), ('lp', None, None, None, 1.0)]
    """
    import statistics

    by_method: dict[str, list[Mapping[str, Any]]] = {}
    for r in rows:
        by_method.setdefault(str(r["method"]), []).append(r)
    out = []
    for method, rs in by_method.items():
        rated = [r for r in rs if r.get("ratio") is not None]
        ratios = [float(r["ratio"]) for r in rated]
        secs = [float(r["seconds"]) for r in rs
                if r.get("status") != "error" and r.get("seconds") is not None]
        worst = min(rated, key=lambda r: r["ratio"]) if rated else None
        out.append({
            "method": method, "jobs": len(rs),
            "errors": sum(1 for r in rs if r.get("status") == "error"),
            "rated": len(ratios),
            "mean_ratio": statistics.fmean(ratios) if ratios else None,
            "median_ratio": statistics.median(ratios) if ratios else None,
            "worst_ratio": min(ratios) if ratios else None,
            "at_best": sum(1 for v in ratios if v >= 1 - CONSISTENCY_RTOL),
            "worst_file": worst.get("file") if worst is not None and
            worst["ratio"] < 1 - CONSISTENCY_RTOL else None,
            "mean_seconds": statistics.fmean(secs) if secs else None,
            "max_seconds": max(secs) if secs else None,
        })
    return out


def plot(rows: Sequence[Mapping[str, Any]], path: str | os.PathLike[str], *,
         dpi: float | None = None, title: str | None = None) -> Path:
    """Draw the comparison to ``path`` (format from the extension, :mod:`mgc.plotting`):
    per method, the ratio objective / best known of every instance (left) and the solve time
    (right, log scale), each as a box (quartiles, whiskers to the extremes) over the
    instances with the mean marked. Methods without a ratio (``lp`` finds a bound, not an
    assignment) have an empty ratio column; errors are left out and counted under the name.
    Returns the path.
    """
    import numpy as np

    plotting.check_path(path, dpi=dpi)
    summary = summarise(rows)
    methods = [s["method"] for s in summary]
    files = {r.get("file") for r in rows}
    labels = [m if not s["errors"] else f"{m}\n({s['errors']} errors)"
              for m, s in zip(methods, summary)]
    with plotting.figure(width="page", ncols=2, aspect=0.62, title=title or (
            f"{len(methods)} methods on {len(files)} instance{'s' * (len(files) != 1)}"),
            caption="Boxes: quartiles over the instances, whiskers: extremes, "
                    "diamond: mean. Ratio = objective / best known value of the instance "
                    "(1: the best any method or the solutions file knows).") as (fig, axes):
        for ax, key, ylabel in ((axes[0], "ratio", "objective / best known"),
                                (axes[1], "seconds", "solve time (s)")):
            for i, method in enumerate(methods):
                values = np.array([float(r[key]) for r in rows if r["method"] == method
                                   and r.get(key) is not None and r.get("status") != "error"])
                if key == "seconds":
                    values = np.maximum(values, 1e-6)  # a log axis shows no 0
                if not values.size:
                    ax.text(i, 0.5, "no objective" if key == "ratio" else "no time",
                            transform=ax.get_xaxis_transform(), ha="center", va="center",
                            rotation=90, fontsize=7, color="0.4")
                    continue
                box = ax.boxplot(values, positions=[i], widths=0.55, whis=(0, 100),
                                 patch_artist=True, manage_ticks=False)
                for patch in box["boxes"]:
                    patch.set(facecolor=plotting.color(i), alpha=0.35,
                              edgecolor=plotting.color(i))
                for part in ("medians", "whiskers", "caps"):
                    for line in box[part]:
                        line.set(color=plotting.color(i))
                ax.plot([i], [values.mean()], marker="D", color=plotting.color(i),
                        markeredgecolor="black", markersize=4, linestyle="none")
            ax.set_xticks(range(len(methods)), labels, rotation=30 if len(methods) > 4 else 0)
            ax.set_xlim(-0.6, len(methods) - 0.4)
            plotting.axis_labels(ax, "method", ylabel)
        if any(r.get("seconds") is not None for r in rows):
            axes[1].set_yscale("log")
    return plotting.save(fig, path, dpi=dpi)
