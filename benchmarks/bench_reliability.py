"""Reliability numbers (issue 11): memory and time of hostile big inputs, stop latency after
Ctrl-C/SIGTERM, processes left after the parent is killed, lost-scheduler detection.

Every case runs ``mgc`` as a child process (``/usr/bin/time``-free: peak RSS from
``resource.getrusage(RUSAGE_CHILDREN)`` of a fresh helper process per case) under an address
space cap (``MEMORY_CAP``) so a regression fails instead of swapping the machine.

    python benchmarks/bench_reliability.py            # all cases (a few minutes)
    python benchmarks/bench_reliability.py --quick    # without the 200 MB file

Writes benchmarks/results/reliability.json and .md.
"""

from __future__ import annotations

import argparse
import gzip
import json
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

MEMORY_CAP = 8 * 2**30
PY = sys.executable


def _measured(args: list[str], *, cwd: str) -> dict:
    """Run ``mgc ARGS`` in a helper that reports the child's peak RSS and wall time."""
    helper = (
        "import resource, subprocess, sys, time, json\n"
        f"resource.setrlimit(resource.RLIMIT_AS, ({MEMORY_CAP}, {MEMORY_CAP}))\n"
        "t = time.perf_counter()\n"
        "p = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
        "dt = time.perf_counter() - t\n"
        "rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024\n"
        "print(json.dumps({'rc': p.returncode, 'seconds': round(dt, 2), 'peak_rss_mb': round(rss),"
        " 'stderr': p.stderr.strip()[-300:]}))\n")
    out = subprocess.run([PY, "-c", helper, PY, "-m", "mgc", *args], capture_output=True,
                         text=True, cwd=cwd, timeout=900)
    return json.loads(out.stdout)


def _bomb(path: Path, mib: int) -> None:
    with gzip.open(path, "wb", compresslevel=9) as fh:
        fh.write(b'{"format": "mgc-instance", "version": 1, "n_targets": 1, "robots": '
                 b'[{"trajectories": [{"covers": []}]}], "meta": {"x": "')
        block = b" " * (1 << 20)
        for _ in range(mib):
            fh.write(block)
        fh.write(b'"}}')


def big_inputs(folder: Path, quick: bool) -> list[dict]:
    ok = {"format": "mgc-instance", "version": 1, "n_targets": 2,
          "robots": [{"trajectories": [{"covers": [[0, 1.0]]}]}]}
    cases = []
    for n in (100_000_000, 400_000_000):
        path = folder / f"n{n}.json"
        path.write_text(json.dumps({**ok, "n_targets": n}))
        cases.append((f"{path.stat().st_size}-byte file, n_targets {n:.0e}", ["solve", str(path)]))
    for mib in (1000, 10000):
        path = folder / f"bomb{mib}.json.gz"
        _bomb(path, mib)
        cases.append((f"gzip bomb: {path.stat().st_size / 2**20:.1f} MiB -> {mib} MiB", ["solve", str(path)]))
    if not quick:
        path = folder / "big.json"
        subprocess.run([PY, "-m", "mgc", "generate", "random", "--k", "200", "--m", "50", "--n",
                        "100000", "--density", "0.007", "--seed", "1", "-o", str(path)],
                       check=True, capture_output=True)
        text = path.read_text()
        cut = text.rfind("]]}")
        start = text.rfind("[", 0, cut)
        bad = folder / "big-bad-last.json"
        bad.write_text(text[:start] + "[" + text[start + 1:cut].split(",")[0] + ", -1]" + text[cut + 1:])
        del text
        cases.append((f"{bad.stat().st_size / 1e6:.0f} MB file, bad last value", ["solve", str(bad)]))
        cases.append((f"{path.stat().st_size / 1e6:.0f} MB valid file, greedy", ["solve", str(path)]))
    rows = []
    for name, args in cases:
        row = {"case": name, **_measured(args, cwd=str(folder))}
        print(row, flush=True)
        rows.append(row)
    return rows


def _children(pid: int) -> list:
    import psutil

    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def stop_latency(folder: Path) -> list[dict]:
    import psutil

    from mgc.generators.registry import generate
    from mgc.io import save

    hard = folder / "hard.json"
    save(generate("random", seed=3, k=40, m=30, n=300, density=0.2), hard)
    rows = []
    cases = [("solve -m ilp", ["solve", str(hard), "-m", "ilp", "--time-limit", "120"], 5.0),
             ("compare -j 2 (ilp, greedy)", ["compare", str(hard), str(hard), "-m", "ilp,greedy",
                                             "-j", "2", "--store", str(folder / "s.sqlite"),
                                             "--no-progress", "--time-limit", "120"], 8.0)]
    for name, args, after in cases:
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if sig == signal.SIGKILL and name.startswith("solve"):
                continue
            proc = subprocess.Popen([PY, "-m", "mgc", *args], stdout=subprocess.DEVNULL,
                                    stderr=subprocess.PIPE, text=True, start_new_session=True)
            time.sleep(after)
            kids = _children(proc.pid)
            t0 = time.monotonic()
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=300)
            latency = time.monotonic() - t0
            alive = kids
            while alive and time.monotonic() - t0 < 30:
                alive = [k for k in alive if k.is_running() and k.status() != psutil.STATUS_ZOMBIE]
                time.sleep(0.05)
            row = {"command": name, "signal": signal.Signals(sig).name, "rc": proc.returncode,
                   "stop_seconds": round(latency, 2), "helper_processes": len(kids),
                   "all_gone_seconds": round(time.monotonic() - t0, 2) if not alive else None,
                   "left_after_30s": len(alive), "stderr_lines": len(err.strip().splitlines())}
            print(row, flush=True)
            rows.append(row)
    return rows


def cluster_faults(folder: Path) -> dict:
    from mgc.errors import InvalidArgumentError
    from mgc.studies import Job, Store, run_jobs
    from mgc.studies.cluster import local_dask_cluster
    from mgc.studies.executors import ClusterLost

    out: dict = {}
    t0 = time.monotonic()
    try:
        run_jobs([Job("mgc.testing.tasks:sleep", {"seconds": 0})], store=Store(":memory:"),
                 scheduler="tcp://127.0.0.1:9")
    except InvalidArgumentError:
        out["unreachable_scheduler_seconds"] = round(time.monotonic() - t0, 2)
    with local_dask_cluster(folder / "c", workers=2, timeout=90) as cluster:
        jobs = ([Job("mgc.testing.tasks:sleep", {"seconds": 0.5, "i": i}) for i in range(2)]
                + [Job("mgc.testing.tasks:sleep", {"seconds": 60, "i": i}) for i in range(4)])
        import threading

        killed: dict = {}

        def kill() -> None:
            time.sleep(5)
            killed["at"] = time.monotonic()
            cluster["processes"][0].kill()

        threading.Thread(target=kill, daemon=True).start()
        with Store(folder / "lost.sqlite") as store:
            try:
                run_jobs(jobs, store=store, scheduler=cluster["address"])
            except ClusterLost:
                out["lost_scheduler_detected_seconds"] = round(time.monotonic() - killed["at"], 2)
            out["rows_stored_after_loss"] = [r["status"] for r in store.rows()]
    print(out, flush=True)
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        big = big_inputs(folder, args.quick)
        stops = stop_latency(folder)
        faults = cluster_faults(folder)
    lines = ["# Reliability (issue 11)", "",
             f"Peak RSS of the `mgc` process, wall time (address space capped at {MEMORY_CAP >> 30} GiB).", "",
             "| case | exit | seconds | peak RSS MB |", "| --- | ---: | ---: | ---: |"]
    lines += [f"| {r['case']} | {r['rc']} | {r['seconds']} | {r['peak_rss_mb']} |" for r in big]
    lines += ["", "Stop latency (signal to exit) and helper processes left behind.", "",
              "| command | signal | exit | stop s | helpers | all gone after s | stderr lines |",
              "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    lines += [f"| {r['command']} | {r['signal']} | {r['rc']} | {r['stop_seconds']} | "
              f"{r['helper_processes']} | {r['all_gone_seconds']} | {r['stderr_lines']} |" for r in stops]
    lines += ["", f"Unreachable scheduler refused after {faults.get('unreachable_scheduler_seconds')} s; "
              f"scheduler killed under a run: noticed after {faults.get('lost_scheduler_detected_seconds')} s, "
              f"rows stored: {faults.get('rows_stored_after_loss')}.", "",
              "Regenerate: `python benchmarks/bench_reliability.py`."]
    write("reliability", {"big_inputs": big, "stops": stops, "cluster": faults}, "\n".join(lines))


if __name__ == "__main__":
    main()
