"""Soundness at every scale (issue 15): a larger sweep than the test suite's.

For every registered method, on small instances of several families, times factors c in
[1e-12, 1e12] (the three kinds of tests/solvers/test_scale.py: powers of two, short-mantissa
factors where the rescaling is exact, arbitrary factors on generic continuous data), check

* invariance: the same assignment, status and limit as at c = 1, the objective and the bound
  scaled by c (exactly for powers of two, to 1e-12 for short mantissas, to 1e-9 otherwise);
* soundness against brute force at every scale, in exact arithmetic on the float data:
  OPT <= bound, an ``optimal`` status only at OPT (relative 1e-9), greedy and lazy-greedy at
  least OPT / 2 with no slack. (A float64 objective is a rounded sum and may sit an ulp
  above the exact value; bounds are rounded up, so they are compared with the exact OPT.)

Families: ``weighted`` (uniform qualities), ``integer`` (1..3, many exact ties), ``traps``
(weighted and unweighted greedy traps, lp-gap, issue 15's near-tie trap), ``mixed``
(qualities log-uniform over 30 orders of magnitude). Writes benchmarks/results/scale.json|md
with the number of (instance, factor) pairs checked per method and every violation found.
Usage: ``python benchmarks/bench_scale.py [--per-family N]``.
"""

from __future__ import annotations

import math
import sys
import time
from fractions import Fraction
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

import mgc  # noqa: E402
from mgc.generators import generate, random_instance  # noqa: E402
from mgc.result import OPTIMALITY_TOLERANCE  # noqa: E402
from mgc.solvers import methods  # noqa: E402

POWERS_OF_TWO = [2.0 ** e for e in (-40, -33, -27, -20, -9, -3, 5, 11, 19, 25, 33, 40)]
SHORT_MANTISSA = [3 * 2.0 ** -38, 5 * 2.0 ** -17, 9 * 2.0 ** -4, 1023 * 2.0 ** 20,
                  7 * 2.0 ** 37]
ARBITRARY = [1e-12, 3.7e-9, 3.7e-7, 1e-3, 0.1, 7.1e5, 2.9e8, 1e12]


def scaled(inst: mgc.Instance, c: float) -> mgc.Instance:
    return mgc.Instance.from_csr(inst.indptr, inst.indices, inst.data * c, inst.offsets,
                                 inst.n_targets)


def exact_rescaling(inst: mgc.Instance, c: float) -> bool:
    if math.frexp(c)[0] == 0.5:
        return True
    return bool(np.all((inst.data * c) / c == inst.data)) and inst.exact_grid > 0 \
        and scaled(inst, c).exact_grid > 0


def _trap(dummies: int) -> mgc.Instance:
    d = 0.99e-10 * (dummies + 1)
    robot0 = [{0: 1 - d}, {1: 1.0}] + [{2 + i: 1.0} for i in range(dummies)]
    return mgc.Instance.from_covers([robot0, [{0: 1 - d}]], n_targets=dummies + 2)


def _mixed(seed: int) -> mgc.Instance:
    rng = np.random.default_rng(seed)
    covered = rng.random((4, 3, 10)) < 0.35
    return mgc.Instance.from_dense(
        np.where(covered, 10.0 ** rng.uniform(-15, 15, (4, 3, 10)), 0.0))


def families(per: int) -> dict[str, list[mgc.Instance]]:
    rng = np.random.default_rng(2026)

    def shape():
        return int(rng.integers(2, 5)), int(rng.integers(2, 4)), int(rng.integers(4, 12))

    traps: list[mgc.Instance] = []
    for s in range(per):
        kind = s % 4
        if kind == 0:
            traps.append(generate("weighted-trap", eps=float(rng.choice([0.5, 0.1, 1e-3])),
                                  robots=int(rng.integers(2, 5)), seed=s))
        elif kind == 1:
            traps.append(generate("unweighted-trap", n=int(rng.integers(2, 4)), seed=s))
        elif kind == 2:
            traps.append(generate("lp-gap", k=int(rng.integers(2, 4)), shuffle=True, seed=s))
        else:
            traps.append(_trap(int(rng.integers(5, 60))))
    return {
        "weighted": [random_instance(*shape(), density=0.5, rng=100 + s) for s in range(per)],
        "integer": [random_instance(*shape(), density=0.5, quality="integer", scale=3,
                                    rng=200 + s) for s in range(per)],
        "traps": traps,
        "mixed": [_mixed(300 + s) for s in range(per)],
    }


def exact_value(inst: mgc.Instance, assignment) -> Fraction:
    """f(assignment) in exact arithmetic on the float64 data."""
    return sum(map(Fraction, mgc.coverage(inst, assignment).tolist()), Fraction(0))


def exact_optimum(inst: mgc.Instance) -> Fraction:
    """The optimum in exact arithmetic: every assignment evaluated exactly (the float
    evaluation brute force ranks by can misorder assignments within an ulp)."""
    import itertools

    ranges = [range(int(m)) for m in inst.trajectory_counts]
    return max(exact_value(inst, list(a)) for a in itertools.product(*ranges))


def _close(a: float | None, b: float | None, rel: float) -> bool:
    if a is None or b is None:
        return a is b
    return a == b if rel == 0 else abs(a - b) <= rel * max(abs(a), abs(b))


def check(method: str, family: str, inst: mgc.Instance, opt: float, ref: mgc.Result,
          c: float, kind: str) -> list[str]:
    r = mgc.solve(scaled(inst, c), method=method)
    rel = {"pow2": (0.0, 0.0), "short": (0.0, 1e-12), "arbitrary": (1e-12, 1e-9)}[kind]
    out = []
    if (r.status, r.limit, r.assignment) != (ref.status, ref.limit, ref.assignment):
        out.append(f"changed: {ref.status.value}/{ref.assignment} -> "
                   f"{r.status.value}/{r.assignment}")
    if not _close(r.objective, None if ref.objective is None else ref.objective * c, rel[0]):
        out.append(f"objective {r.objective!r} vs {ref.objective!r} * c")
    if not _close(r.bound, None if ref.bound is None else ref.bound * c, rel[1]):
        out.append(f"bound {r.bound!r} vs {ref.bound!r} * c")
    # Soundness in exact arithmetic: objectives are float64 sums (rounded to nearest, so one
    # can sit an ulp above the exact value), bounds are rounded up.
    sc = scaled(inst, c)
    opt_c = exact_optimum(sc)
    if r.bound is not None and Fraction(r.bound) < opt_c:
        out.append(f"bound {r.bound!r} below OPT {float(opt_c)!r}")
    if r.assignment is not None:
        value = exact_value(sc, r.assignment)
        if r.status is mgc.Status.OPTIMAL and value < opt_c * (1 - Fraction(OPTIMALITY_TOLERANCE)):
            out.append(f"optimal at {r.objective!r} < OPT {float(opt_c)!r}")
        if method in ("greedy", "lazy-greedy") and 2 * value < opt_c:
            out.append(f"greedy {r.objective!r} < OPT/2 ({float(opt_c)!r})")
    return [f"{method} {family} x {c!r}: {p}" for p in out]


def main(per: int = 12) -> int:
    fams = families(per)
    counts: dict[str, dict[str, int]] = {m: {"pow2": 0, "short": 0, "arbitrary": 0}
                                         for m in methods()}
    problems: list[str] = []
    t0 = time.perf_counter()
    for family, group in fams.items():
        for inst in group:
            opt = mgc.solve(inst, method="brute-force").objective
            for method in methods():
                ref = mgc.solve(inst, method=method)
                for c in POWERS_OF_TWO + SHORT_MANTISSA + ARBITRARY:
                    kind = ("pow2" if c in POWERS_OF_TWO else
                            "short" if c in SHORT_MANTISSA else "arbitrary")
                    if kind == "short" and not exact_rescaling(inst, c):
                        continue
                    if kind == "arbitrary" and family != "weighted":
                        continue
                    problems += check(method, family, inst, opt, ref, c, kind)
                    counts[method][kind] += 1
        print(family, f"{time.perf_counter() - t0:.0f} s", len(problems), "problems", flush=True)
    lines = [f"Instances: {', '.join(f'{f} {len(g)}' for f, g in fams.items())} "
             f"({sum(len(g) for g in fams.values())} in all); factors: "
             f"{len(POWERS_OF_TWO)} powers of two in [2^-40, 2^40], {len(SHORT_MANTISSA)} "
             f"short-mantissa (exact rescalings only), {len(ARBITRARY)} arbitrary in "
             "[1e-12, 1e12] (generic weighted data only).", "",
             "| method | powers of two | short mantissa | arbitrary | total | violations |",
             "|---|---|---|---|---|---|"]
    for m, c in counts.items():
        bad = sum(1 for p in problems if p.startswith(m + " "))
        lines.append(f"| `{m}` | {c['pow2']} | {c['short']} | {c['arbitrary']} | "
                     f"{sum(c.values())} | {bad} |")
    total = sum(sum(c.values()) for c in counts.values())
    lines += ["", f"{total} (instance, factor, method) checks in "
                  f"{time.perf_counter() - t0:.0f} s; {len(problems)} violations."]
    lines += [f"- {p}" for p in problems[:50]]
    write("scale", {"per_family": per, "counts": counts, "problems": problems},
          "\n".join(lines))
    return 0 if not problems else 1


if __name__ == "__main__":
    args = sys.argv[1:]
    raise SystemExit(main(per=int(args[args.index("--per-family") + 1])
                          if "--per-family" in args else 12))
