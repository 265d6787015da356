"""``mgc reproduce``: every study, one report.

:func:`reproduce` runs the registered studies (:mod:`mgc.report.study`: mgc's five sections,
then any a package or :func:`mgc.report.register_study` adds) at the ``quick`` or ``full``
preset:

1. each study's :meth:`~mgc.report.study.Study.plan`: the study jobs it needs;
2. one batch of every study's jobs on the runner (:func:`mgc.studies.run_jobs`: local
   processes or a Dask cluster, each finished job committed to the SQLite store at once),
   the slow jobs first (Theorem 1's tracker rows, Section VII-A, the worst counterexample
   cells, the simulated trials) so that the many small solves fill the workers around them;
3. per study, :meth:`~mgc.report.study.Study.analyse` (its rows, from the outcomes),
   :meth:`~mgc.report.study.Study.claims` (the verdicts, re-derived from the rows, never read
   from the store) and :meth:`~mgc.report.study.Study.write` (figures as PNG and SVG through
   :mod:`mgc.plotting`, CSV tables);
4. ``report.md`` and ``report.html`` (:mod:`mgc.report.document`) and the manifest.

The verdicts come in two kinds and are counted apart: the paper's claims (and findings
beyond the paper that could come out false), and the toolkit's checks of itself.

A run that is interrupted (Ctrl-C, SIGTERM, a killed process) keeps every finished job in the
store (``DIR/.mgc/reproduce.sqlite`` unless ``store`` names another); running the same command
again computes only the rest. The output folder is handled by
:class:`mgc.report.document.Output`: a path that is not a directory is refused, nothing is
deleted, and only files the report wrote before (its manifest) are overwritten; two runs into
one folder at once (different ``--sections``) both land in its manifest.
"""

from __future__ import annotations

import os
import platform
import sys
import time
import traceback
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import mgc
from mgc.errors import InvalidArgumentError
from mgc.plotting import check_path
from mgc.report.document import (CHECK, Claim, Output, Report, Section, render_html,
                                 render_markdown)
from mgc.report import BUILTIN
from mgc.report.study import (StudyPlan, check_sections, plugin_studies, section_files, studies,
                              study_info)
from mgc.studies.executors import default_workers, local_executor
from mgc.studies.runner import run_jobs
from mgc.studies.store import Store
from mgc.validation import check_int

__all__ = ["PRESET_NAMES", "reproduce", "section_files", "STORE_NAME"]  # and SECTIONS

#: The presets every study has.
PRESET_NAMES = ("quick", "full")

#: The store inside the output folder (unless ``store`` is given).
STORE_NAME = os.path.join(".mgc", "reproduce.sqlite")


def __getattr__(name: str) -> Any:
    if name == "SECTIONS":  # the registry's now, so a registered study is in it
        return {key: study_info(key).title for key in studies()}
    if name == "PRESETS":
        warnings.warn("mgc.report.reproduce.PRESETS is deprecated: each study's presets are "
                      "mgc.report.study_info(key).presets", DeprecationWarning, stacklevel=2)
        return {p: {key: p for key in studies()} for p in PRESET_NAMES}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _failed_section(key: str, title: str, exc: BaseException) -> Section:
    line = f"{type(exc).__name__}: {exc}"
    return Section(key, title, [f"This section failed: `{line}`."],
                   [Claim("the section was computed", False, line, CHECK)])


def _batch(plans: Sequence[StudyPlan]) -> list[Any]:
    """Every plan's jobs as one batch: the slow ones first, by the plans' priority (the same
    solve may serve two sections: the runner runs it once)."""
    ordered = sorted(plans, key=lambda p: -p.priority)
    return [*(j for p in ordered for j in p.slow), *(j for p in plans for j in p.jobs)]


def _write_one(key: str, data: Any, out: Output, formats: Sequence[str], dpi: float | None
               ) -> tuple[Section, list[str], float]:
    """Write one study's section (in a pool process or here): the section, the files it
    wrote, the seconds it took."""
    t = time.perf_counter()
    sec = study_info(key).write(data, out, formats=formats, dpi=dpi)
    return sec, list(out.written), time.perf_counter() - t


def _write_sections(analysed: Mapping[str, tuple[Any, float]], out: Output,
                    formats: Sequence[str], dpi: float | None, workers: int | None,
                    scheduler: str | None) -> dict[str, Any]:
    """Every analysed study's section: ``{key: (section, files, seconds)}`` or the exception
    it raised. Drawing the figures is most of a section's time, so with local workers the
    sections are written by a pool of processes at once (each study writes its own files;
    a study registered in this process only is written here)."""
    n = min(len(analysed), default_workers() if workers is None else workers)
    remote = [k for k in analysed if k in BUILTIN or k in plugin_studies()]
    results: dict[str, Any] = {}
    if n > 1 and scheduler is None and len(remote) > 1:
        with local_executor(n) as pool:
            try:
                futures = {k: pool.submit(_write_one, k, analysed[k][0], out, formats, dpi)
                           for k in remote}
                for k in analysed:
                    if k not in futures:
                        results[k] = _guarded(_write_one, k, analysed[k][0], out, formats, dpi)
                for k, f in futures.items():
                    try:
                        results[k] = f.result()
                    except Exception as exc:  # noqa: BLE001 - the section failed, reported
                        results[k] = exc
            except BaseException:
                pool.kill_workers()
                raise
        return results
    return {k: _guarded(_write_one, k, data, out, formats, dpi)
            for k, (data, _) in analysed.items()}


def _guarded(fn: Callable[..., Any], *args: Any) -> Any:
    try:
        return fn(*args)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - the section failed, reported
        return exc


def reproduce(out_dir: str | os.PathLike[str], *, quick: bool = False,
              workers: int | None = None, scheduler: str | None = None,
              dpi: float | None = None, store: str | os.PathLike[str] | None = None,
              formats: Sequence[str] = ("png", "svg"), progress: bool = False,
              log: Callable[[str], None] | None = None, command: str | None = None,
              sections: Sequence[str] | None = None,
              presets: Mapping[str, Mapping[str, Any]] | None = None) -> dict[str, Any]:
    """Run every study and write the report into ``out_dir`` (see the module docstring).

    ``sections`` (study keys, :func:`mgc.report.study.studies`) runs only those; an empty
    list is an error. ``presets`` maps a study's key to parameters laid over its preset
    (``{"optimum": {...}}``): for small runs such as the tests' (the command line has
    ``--sections``, not ``presets``).

    Returns ``{"report": Report, "files": [...], "seconds", "failed_sections",
    "job_errors", "timings", "jobs": {"computed", "from_store", "total"}}``.
    """
    t0 = time.perf_counter()
    say = log or (lambda text: None)
    name = "quick" if quick else "full"
    chosen = check_sections(sections)
    for key in presets or {}:
        if key not in studies():
            raise InvalidArgumentError("presets", key, f"must be among {', '.join(studies())}")
    if workers is not None:
        check_int("--workers", workers, minimum=0)
    if workers is not None and scheduler is not None:
        raise InvalidArgumentError("--scheduler", scheduler, "give --workers or --scheduler, not both")
    out = Output(out_dir)
    for fmt in formats:
        check_path(out.path / f"check.{fmt}", dpi=dpi)
    out.check(section_files(formats, chosen))
    if command is None:
        command = (f"mgc reproduce{' --quick' if quick else ''} --output-dir {out_dir}"
                   + (f" --sections {','.join(chosen)}" if sections is not None else ""))
    store_path = Path(store) if store is not None else out.path / STORE_NAME
    if store is None:
        store_path.parent.mkdir(exist_ok=True)

    timings: dict[str, float] = {}
    built: list[Section] = []
    failed: list[str] = []
    plans: dict[str, StudyPlan] = {}

    def fail(key: str, title: str, exc: Exception) -> Section:
        if os.environ.get("MGC_REPORT_DEBUG"):
            traceback.print_exc()
        failed.append(f"{title}: {type(exc).__name__}: {exc}")
        return _failed_section(key, title, exc)

    planned: dict[str, Section] = {}
    for key in chosen:
        study = study_info(key)
        try:
            plans[key] = study.plan(study.preset(name, (presets or {}).get(key)))
        except Exception as exc:  # noqa: BLE001 - a failed section is reported, the rest go on
            planned[key] = fail(key, study.title, exc)
    jobs = _batch(list(plans.values()))
    n_jobs = len({j.key for j in jobs})
    with Store(store_path) as st:
        say(f"mgc reproduce: {n_jobs} study jobs (store {store_path})")
        t = time.perf_counter()
        rep = run_jobs(jobs, store=st, workers=workers, scheduler=scheduler, progress=progress)
        timings["jobs"] = time.perf_counter() - t
    say(f"  jobs: {rep.computed} computed, {rep.from_store} from the store, {rep.errors} "
        f"errors ({timings['jobs']:.1f} s)")
    outcomes = {o.job.key: o for o in rep.outcomes}
    analysed: dict[str, tuple[Any, float]] = {}
    for key in chosen:
        if key in planned:
            continue
        study = study_info(key)
        t = time.perf_counter()
        try:
            analysed[key] = (study.analyse(plans[key], outcomes), time.perf_counter() - t)
        except Exception as exc:  # noqa: BLE001 - a failed section is reported, the rest go on
            planned[key] = fail(key, study.title, exc)
    written = _write_sections(analysed, out, formats, dpi, workers, scheduler)
    for key in chosen:
        study = study_info(key)
        if key in planned:
            sec = planned[key]
        else:
            result = written[key]
            if isinstance(result, BaseException):
                sec = fail(key, study.title, result)
            else:
                sec, names, seconds = result
                for name_ in names:
                    out.claim(name_)
                sec.seconds = analysed[key][1] + seconds
        timings[key] = sec.seconds or 0.0
        built.append(sec)
        say(f"  {study.title}: {timings[key]:.1f} s")
    seconds = time.perf_counter() - t0
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    preamble = [
        "Tokekar, Isler and Franchi, *Multi-Target Visual Tracking With Aerial Robots* (IROS "
        "2014), reproduced with mgc, and the study the paper did not do: greedy against the "
        "proven optimum. Every verdict below is computed by this run from its own numbers. "
        "The claims of the paper, the findings beyond it (each could have come out false) and "
        "the toolkit's checks of itself are counted apart.",
        f"Generated by `{command}` (preset `{name}`) with mgc {mgc.__version__}, Python "
        f"{platform.python_version()}, in {seconds:.0f} s on {os.cpu_count()} CPUs"
        + (f" (load average {load[0]:.1f} at the end)" if load else "") + f"; {n_jobs} "
        f"study jobs ({rep.computed} computed in this run, {rep.from_store} from the store). "
        "Figures: PNG (embedded in report.html) and SVG; tables: CSV, all in this folder.",
    ]
    if failed:
        preamble.append("**Failed sections**: " + "; ".join(failed))
    report = Report("mgc: the paper reproduced, and greedy against the optimum", preamble,
                    built)
    missing = [f for f in report.files if not (out.path / f).is_file()]
    if missing:
        failed.append(f"files the report links are missing: {', '.join(missing[:5])}")
    out.write_text("report.md", render_markdown(report))
    out.write_text("report.html", render_html(report, out.path))
    out.finish({"command": command, "preset": name, "sections": list(chosen),
                "seconds": seconds, "timings": timings,
                "load_average": list(load) if load else None,
                "python": sys.version.split()[0], "mgc": mgc.__version__})
    return {"report": report, "files": list(out.written), "seconds": seconds,
            "failed_sections": failed, "job_errors": rep.errors, "timings": timings,
            "jobs": {"computed": rep.computed, "from_store": rep.from_store, "total": n_jobs}}
