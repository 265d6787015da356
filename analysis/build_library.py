"""Build the benchmark instance library (``instances/``) and its solutions file.

The library is the list of commands in ``instances/commands.txt`` (and in any
``instances/*/commands.txt``, e.g. the shrunk counterexamples): each line is an ``mgc``
command that writes one instance file with ``-o instances/...``. This script

1. runs every command (in-process, through :func:`mgc.cli.main`), writing the files;
2. solves every instance -- ``greedy``, the LP relaxation ``lp`` and the exact ``ilp`` under a
   time limit -- and writes ``instances/solutions.json`` (format ``mgc-solutions``, version 1):
   per instance the optimum tagged ``opt`` (proven) or ``best`` (best known, with the best
   proven bound), the LP bound, the greedy value and bound, solver and seconds, the command,
   and the file's SHA-256. Values an instance states in ``meta.known`` (the adversarial
   families) are checked against the solvers.

Usage (from the repository root)::

    python analysis/build_library.py                 # regenerate and solve everything
    python analysis/build_library.py --check         # regenerate into a temporary folder and
                                                     # compare bytes with the stored files
    python analysis/build_library.py --only geometric/paper --time-limit 10

The tests (tests/instances/) call :func:`read_commands`, :func:`regenerate` and
:func:`solve_instance`, so this script runs in CI.
"""

from __future__ import annotations

import argparse
import contextlib
import fnmatch
import hashlib
import io
import json
import os
import shlex
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
LIBRARY = ROOT / "instances"
SOLUTIONS = LIBRARY / "solutions.json"
SOLUTIONS_FORMAT = "mgc-solutions"
SOLUTIONS_VERSION = 1
#: Bump when instances are added, removed or change.
LIBRARY_VERSION = 1
DEFAULT_TIME_LIMIT = 60.0
TOLERANCE = 1e-6
LP_OPTIONS = {"solver": "ipm"}


@dataclass(frozen=True)
class Command:
    """One library entry: the command line, its arguments and the file it writes."""

    line: str
    argv: tuple[str, ...]  # without the leading "mgc"
    output: str  # path relative to the repository root, e.g. "instances/random/x.json"
    source: str  # the commands file and line number

    @property
    def file(self) -> str:
        """Path relative to ``instances/``."""
        return str(Path(self.output).relative_to("instances"))

    def with_output(self, path: str | os.PathLike[str]) -> list[str]:
        """The arguments with ``-o`` pointing at ``path`` instead."""
        argv = list(self.argv)
        i = _output_index(argv)
        argv[i] = str(path)
        return argv


def _output_index(argv: list[str]) -> int:
    for i, a in enumerate(argv[:-1]):
        if a in ("-o", "--output"):
            return i + 1
    raise ValueError("command has no -o FILE")


def command_files(library: Path = LIBRARY) -> list[Path]:
    """``instances/commands.txt`` first, then ``instances/*/commands.txt`` sorted."""
    main = library / "commands.txt"
    others = sorted(p for p in library.glob("*/commands.txt"))
    return ([main] if main.exists() else []) + others


def read_commands(library: Path = LIBRARY) -> list[Command]:
    """Every command of the library, validated (an ``mgc`` command with ``-o instances/...``,
    each output written once)."""
    out: list[Command] = []
    seen: dict[str, str] = {}
    for path in command_files(library):
        for number, raw in enumerate(path.read_text().splitlines(), 1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            where = f"{path.relative_to(library.parent)}:{number}"
            words = shlex.split(line)
            if words[0] != "mgc":
                raise ValueError(f"{where}: a library command starts with 'mgc': {line!r}")
            try:
                output = words[1:][_output_index(words[1:])]
            except ValueError:
                raise ValueError(f"{where}: no '-o instances/...' in {line!r}") from None
            if not output.startswith("instances/") or not (
                    output.endswith(".json") or output.endswith(".json.gz")):
                raise ValueError(f"{where}: output must be instances/....json[.gz]: {output!r}")
            if output in seen:
                raise ValueError(f"{where}: {output} is already written by {seen[output]}")
            seen[output] = where
            out.append(Command(line, tuple(words[1:]), output, where))
    return out


def run_command(argv: list[str]) -> None:
    """Run one ``mgc`` command in-process; raise with its stderr if it fails."""
    from mgc.cli import main

    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            status = main(argv)
        except SystemExit as exc:  # argparse usage errors
            status = exc.code
    if status != 0:
        raise RuntimeError(f"mgc {' '.join(argv)} failed ({status}): {err.getvalue().strip()}")


def regenerate(command: Command, path: str | os.PathLike[str]) -> bytes:
    """Run ``command`` writing to ``path`` instead of its library file; return the bytes."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    run_command(command.with_output(path))
    return Path(path).read_bytes()


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _versions() -> dict[str, str]:
    import importlib.metadata as md

    out = {}
    for pkg in ("mgc", "highspy", "numpy", "scipy"):
        try:
            out[pkg] = md.version(pkg)
        except md.PackageNotFoundError:  # pragma: no cover
            pass
    return out


def solve_instance(instance: Any, *, time_limit: float = DEFAULT_TIME_LIMIT) -> dict[str, Any]:
    """Greedy, LP and ILP results of ``instance`` as the solutions-file record (no file data)."""
    import mgc

    greedy = mgc.solve(instance, method="greedy")
    # HiGHS's interior point method: on the larger random instances the default (dual
    # simplex) is 5-20x slower (k100-m10-n1000: 0.6 s vs 5 s; k200-m10-n2000: 3 s vs > 60 s).
    lp = mgc.solve(instance, method="lp", time_limit=time_limit, options=LP_OPTIONS)
    ilp = mgc.solve(instance, method="ilp", time_limit=time_limit)
    lp_value = lp.bound
    candidates = [(r.objective, r.method) for r in (ilp, greedy) if r.objective is not None]
    value, method = max(candidates)
    bounds = [b for b in (ilp.bound, lp_value) if b is not None]
    bound = min(bounds) if bounds else None
    proven = ilp.is_optimal or (bound is not None and bound - value <= TOLERANCE * max(1.0, abs(value)))
    record = {
        "optimum": {"tag": "opt" if proven else "best", "value": value,
                    "bound": value if ilp.is_optimal else bound, "method": method,
                    "status": ilp.status.value, "seconds": round(ilp.seconds, 4),
                    "time_limit": time_limit},
        "lp": {"value": lp_value, "method": "lp", "options": LP_OPTIONS, "status": lp.status.value,
               "seconds": round(lp.seconds, 4)},
        "greedy": {"value": greedy.objective, "bound": greedy.bound, "method": "greedy",
                   "seconds": round(greedy.seconds, 4)},
    }
    check_record(instance, record)
    return record


def check_record(instance: Any, record: dict[str, Any]) -> None:
    """Raise if the record is inconsistent: greedy <= OPT <= LP, and ``meta.known`` agrees."""
    tol = TOLERANCE * max(1.0, abs(record["optimum"]["value"] or 0.0))
    opt = record["optimum"]["value"]
    lp = record["lp"]["value"]
    greedy = record["greedy"]["value"]
    problems = []
    if greedy > opt + tol:
        problems.append(f"greedy {greedy} > optimum {opt}")
    if lp is not None and opt > lp + tol:
        problems.append(f"optimum {opt} > LP {lp}")
    if greedy < opt / 2 - tol:
        problems.append(f"greedy {greedy} < optimum / 2 = {opt / 2}")
    known = instance.meta.get("known")
    if known:
        record["known"] = known
        for key, got in (("greedy", greedy), ("lp", lp)):
            if got is not None and abs(known[key] - got) > tol:
                problems.append(f"meta.known.{key} = {known[key]} but the solver says {got}")
        if record["optimum"]["tag"] == "opt" and abs(known["opt"] - opt) > tol:
            problems.append(f"meta.known.opt = {known['opt']} but the solver says {opt}")
    if problems:
        raise RuntimeError(f"{instance.name}: " + "; ".join(problems))


def build(*, solve: bool = True, time_limit: float = DEFAULT_TIME_LIMIT, only: str | None = None,
          root: Path = ROOT, log=print) -> dict[str, Any]:
    """Regenerate the library files (all, or those whose file matches ``only``) and, with
    ``solve``, rewrite ``instances/solutions.json`` (entries not rebuilt are kept)."""
    import mgc

    library = root / "instances"
    commands = read_commands(library)
    old = {}
    if (library / "solutions.json").exists():
        old = {e["file"]: e for e in json.loads((library / "solutions.json").read_text())["instances"]}
    entries = []
    for cmd in commands:
        selected = only is None or fnmatch.fnmatch(cmd.file, f"*{only}*")
        path = root / cmd.output
        if selected:
            t0 = time.perf_counter()
            regenerate(cmd, path)
            gen_s = time.perf_counter() - t0
        inst = mgc.load(path)
        entry = {"file": cmd.file, "command": cmd.line, "sha256": sha256(path),
                 "bytes": path.stat().st_size, "content_hash": inst.content_hash,
                 "name": inst.name,
                 "size": {"robots": inst.n_robots, "trajectories": inst.n_candidates,
                          "targets": inst.n_targets, "qualities": inst.nnz}}
        if solve and selected:
            entry.update(solve_instance(inst, time_limit=time_limit))
            log(f"{cmd.file}: generated in {gen_s:.2f} s; opt[{entry['optimum']['tag']}] "
                f"{entry['optimum']['value']:.6g} ({entry['optimum']['seconds']:.2f} s), "
                f"LP {entry['lp']['value']}, greedy {entry['greedy']['value']:.6g}")
        elif cmd.file in old and old[cmd.file].get("sha256") == entry["sha256"]:
            entry = {**old[cmd.file], **entry}
        entries.append(entry)
    doc = {"format": SOLUTIONS_FORMAT, "version": SOLUTIONS_VERSION,
           "library_version": LIBRARY_VERSION, "tolerance": TOLERANCE,
           "solvers": _versions(), "instances": entries}
    if solve:
        from mgc.files import write_text_atomic

        write_text_atomic(library / "solutions.json", json.dumps(doc, indent=1, sort_keys=True) + "\n")
    return doc


def check(*, root: Path = ROOT, log=print) -> list[str]:
    """Regenerate every file into a temporary folder; return the files whose bytes differ."""
    bad = []
    with tempfile.TemporaryDirectory() as tmp:
        for cmd in read_commands(root / "instances"):
            data = regenerate(cmd, Path(tmp) / cmd.file)
            if data != (root / cmd.output).read_bytes():
                bad.append(cmd.file)
                log(f"differs: {cmd.file}")
    return bad


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="regenerate into a temporary folder and compare bytes")
    parser.add_argument("--no-solve", action="store_true", help="only regenerate the files")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        help="seconds per ILP/LP solve (default %(default)s)")
    parser.add_argument("--only", help="rebuild only files whose path contains this")
    args = parser.parse_args(argv)
    os.chdir(ROOT)
    if args.check:
        bad = check()
        print(f"{len(read_commands())} files, {len(bad)} differ")
        return 1 if bad else 0
    build(solve=not args.no_solve, time_limit=args.time_limit, only=args.only)
    return 0


if __name__ == "__main__":
    sys.exit(main())
