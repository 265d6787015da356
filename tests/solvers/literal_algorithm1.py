"""A literal, line-by-line transcription of Algorithm 1 (Tokekar, Isler, Franchi, IROS 2014).

Deliberately naive (pure Python sets and dicts, no numpy tricks), so that it can be checked
against the paper by reading it. Arithmetic is exact: every float64 quality becomes the
``Fraction`` it denotes, so "Q(R_i(x) ∪ C) is greatest" is decided exactly, and ties (exactly
equal values) go to the lowest robot index, then the lowest trajectory index -- the rule
documented in ``mgc.solvers.greedy``. The tests compare ``mgc.solve(method="greedy")`` and
``lazy-greedy`` to it, and the greedy benchmark times it.
"""

from __future__ import annotations

from fractions import Fraction


def Q(covered: dict[int, Fraction]) -> Fraction:
    """Total quality of a covered set: sum over targets of their best quality."""
    return sum(covered.values(), Fraction(0))


def union(R: dict[int, Fraction], C: dict[int, Fraction]) -> dict[int, Fraction]:
    """R ∪ C for weighted sets: each target keeps its best quality."""
    out = dict(C)
    for t, q in R.items():
        out[t] = max(out.get(t, Fraction(0)), q)
    return out


def algorithm1(instance) -> list[int]:
    """Return sigma, one trajectory index per robot, exactly as Algorithm 1 computes it."""
    k = instance.n_robots
    R = [[{int(t): Fraction(float(q)) for t, q in zip(*instance.trajectory(j, x))}
          for x in range(instance.n_trajectories(j))] for j in range(k)]
    sigma = [None] * k
    C: dict[int, Fraction] = {}                     # 1  C <- {}, I <- {}
    I: set[int] = set()
    for p in range(k):                              # 2  for p = 1 to k do
        values = {(i, x): Q(union(R[i][x], C))      # 3  find R_i(x), i not in I, such that
                  for i in range(k) if i not in I   #    Q(R_i(x) ∪ C) is greatest
                  for x in range(len(R[i]))}
        best = max(values.values())
        i, x = min(key for key, v in values.items() if v == best)
        sigma[i] = x                                # 4  sigma(i) <- x
        C = union(R[i][x], C)                       # 5  C <- C ∪ R_i(x)
        I.add(i)                                    # 6  I <- I ∪ {i}
    return sigma                                    # 8  return sigma


def exact_value(instance, assignment) -> Fraction:
    """f(assignment) in exact arithmetic on the float64 data (the tests' oracle for
    comparisons with bounds, which are rounded up, and float objectives, rounded to nearest)."""
    import mgc

    return sum(map(Fraction, mgc.coverage(instance, assignment).tolist()), Fraction(0))


def exact_optimum(instance) -> Fraction:
    """The optimum in exact arithmetic: every assignment, evaluated exactly."""
    import itertools

    ranges = [range(int(m)) for m in instance.trajectory_counts]
    return max(exact_value(instance, list(a)) for a in itertools.product(*ranges))
