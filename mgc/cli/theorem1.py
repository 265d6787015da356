"""``mgc theorem1``: build the Theorem 1 line instance and verify every step of its proof.

    mgc theorem1 --alpha A --beta B [--z-min Z] [--phi P] [--v V] [--margin M]
                 [--d12 D --d23 D] [--json] [--plot FILE] [--simulate]

Prints the construction (targets' initial positions and velocities, d12, d23, tau, Q*(0),
Q*(tau)) and each verified inequality with its numbers; ``--json`` prints one JSON object
instead. ``--plot FILE`` (or ``--simulate``) also runs the line-world trackers and, with
``--plot``, saves a PNG of ``Q(t)`` and ``Q*(t)``. ``--phi`` is the half-angle of view from the
vertical in radians and also accepts ``pi/4``-style input (``pi``, ``pi/6``, ``0.3pi``).

Exit status: 0 when every essential check holds; 1 when one fails (possible only with
user-supplied ``--d12``/``--d23``); 2 for invalid parameters (alpha outside (0, 1], beta <= 0,
phi outside (0, pi/2), z_min <= 0), with a one-line message naming the parameter.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys

NAME = "theorem1"
HELP = "Theorem 1: build the line instance for alpha and beta and verify each step of the proof"

_PI = re.compile(
    r"^\s*([0-9]*\.?[0-9]*(?:[eE][-+]?[0-9]+)?)\s*\*?\s*pi\s*(?:/\s*([0-9]*\.?[0-9]+))?\s*$"
)


def parse_angle(text: str) -> float:
    """``"0.785"`` -> 0.785; ``"pi/4"``, ``"0.25pi"``, ``"0.25*pi"``, ``"pi"``: multiples of pi."""
    try:
        return float(text)
    except ValueError:
        pass
    match = _PI.match(text)
    if not match:
        from mgc.errors import InvalidInstanceError

        raise InvalidInstanceError("phi", text, "must be a number of radians or of the form a*pi/b")
    factor = float(match.group(1)) if match.group(1) else 1.0
    divisor = float(match.group(2)) if match.group(2) else 1.0
    if divisor == 0:
        from mgc.errors import InvalidInstanceError

        raise InvalidInstanceError("phi", text, "divides by zero")
    return factor * math.pi / divisor


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--alpha", type=float, required=True,
                        help="approximation factor, 0 < alpha <= 1")
    parser.add_argument("--beta", type=float, required=True,
                        help="robot speed as a multiple of the target speed v, beta > 0")
    parser.add_argument("--z-min", type=float, default=1.0, dest="z_min",
                        help="minimum flying altitude (default 1)")
    parser.add_argument("--phi", default="pi/4",
                        help="half-angle of view from the vertical, in radians or as a*pi/b "
                             "(default pi/4)")
    parser.add_argument("--v", type=float, default=1.0, help="target speed (default 1)")
    parser.add_argument("--margin", type=float, default=0.1,
                        help="relative margin above the proof's bounds (default 0.1)")
    parser.add_argument("--d12", type=float, default=None,
                        help="use this d12 instead of the construction's (needs --d23)")
    parser.add_argument("--d23", type=float, default=None,
                        help="use this d23 instead of the construction's (needs --d12)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--plot", metavar="FILE", default=None,
                        help="simulate the trackers and save a PNG of Q(t) and Q*(t)")
    parser.add_argument("--simulate", action="store_true",
                        help="simulate the trackers and report their worst Q(t)/Q*(t)")


def _fmt(x: float) -> str:
    return f"{x:.10g}"


def run(args: argparse.Namespace) -> int:
    from mgc.errors import InvalidInstanceError
    from mgc.theory.theorem1 import LineInstance, check_parameters, construct, verify

    if args.plot is not None:  # before the work: a FIFO or a missing folder is refused at once
        from mgc.files import check_output_path

        check_output_path(args.plot)
    phi = parse_angle(args.phi)
    alpha, beta, z_min, phi, v = check_parameters(args.alpha, args.beta, z_min=args.z_min,
                                                  phi=phi, v=args.v)
    if (args.d12 is None) != (args.d23 is None):
        which = "d12" if args.d12 is None else "d23"
        raise InvalidInstanceError(which, None, "--d12 and --d23 must be given together")
    if args.d12 is None:
        inst = construct(alpha, beta, z_min=z_min, phi=phi, v=v, margin=args.margin)
    else:
        inst = LineInstance(alpha, beta, args.d12, args.d23, z_min=z_min, phi=phi, v=v)
    ver = verify(inst)

    traces = []
    if args.plot or args.simulate:
        from mgc.theory.line_world import default_trackers, plot_traces, simulate

        traces = [simulate(inst, tracker) for tracker in default_trackers()]
        if args.plot:
            plot_traces(traces, args.plot, inst)

    if args.json:
        out = inst.to_dict()
        out["verification"] = ver.to_dict()
        if traces:
            out["trackers"] = [t.summary() for t in traces]
        if args.plot:
            out["plot"] = args.plot
        json.dump(out, sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
        return 0 if ver.ok else 1

    w = sys.stdout.write
    w(f"Theorem 1 line instance: alpha = {_fmt(alpha)}, beta = {_fmt(beta)}, "
      f"z_min = {_fmt(z_min)}, phi = {_fmt(phi)} rad ({_fmt(math.degrees(phi))} deg), "
      f"v = {_fmt(v)}" + (f", margin = {_fmt(inst.margin)}" if inst.margin else "") + "\n")
    w(f"  k = 3 robots with maximum speed beta*v = {_fmt(inst.max_speed)}; 4 targets on a line\n")
    w("  target   position(0)      velocity\n")
    for i, (p, u) in enumerate(zip(inst.initial_positions, inst.velocities), start=1):
        w(f"  t{i}       {p:<16.10g} {u:.10g}\n")
    w(f"  d12 = {_fmt(inst.d12)}   d23 = {_fmt(inst.d23)}   tau = {_fmt(inst.tau)}   "
      f"t_sep = {_fmt(inst.t_sep)}\n")
    w(f"  Q*(0) = {_fmt(inst.q_star_0)}   Q*(tau) = {_fmt(inst.q_star_tau)}   "
      f"(paper's closed forms {'apply' if inst.in_paper_regime else 'do NOT apply'}: "
      f"d12 {'>=' if inst.in_paper_regime else '<'} 2 z_min tan(phi))\n")
    w("Proof steps:\n")
    for c in ver.checks:
        w("  " + str(c).replace("\n", "\n  ") + "\n")
    essential = [c for c in ver.checks if c.essential]
    if ver.ok:
        w(f"All {len(essential)} essential checks hold: no algorithm with robots of speed "
          f"{_fmt(inst.max_speed)} keeps Q(t) >= {_fmt(alpha)} Q*(t) for all t on this instance.\n")
    else:
        w(f"{len(ver.failures)} of {len(essential)} essential checks FAIL: "
          + ", ".join(c.name for c in ver.failures) + "\n")
    if traces:
        w("Trackers (horizon 1.25 tau, altitude free, horizontal speed <= beta v):\n")
        for t in traces:
            when = (f"first below alpha at t = {_fmt(t.first_below_alpha)}"
                    if t.fails else "never below alpha")
            w(f"  {t.tracker}: min Q/Q* = {t.min_ratio:.4f} at t = {_fmt(t.argmin_time)}; {when}\n")
    if args.plot:
        w(f"Plot written to {args.plot}\n")
    return 0 if ver.ok else 1
