"""``mgc simulate``: one trial of the kinematic drone simulator (Section VI).

    mgc simulate [--robots K] [--targets N] [--rounds R] [--round-seconds T]
                 [--max-target-speed V] [--robot-speed U] [--altitude Z] [--world W]
                 [--planner METHOD] [--seed S] [--json] [--trace FILE.csv] [--plot FILE]

The defaults are the paper's setting: 8 robots, 50 targets, 50 rounds of 2 s, 3.5 m, a 20 m
world, greedy. ``--json`` prints the ``mgc-simulation`` version 1 document; ``--trace``
writes one CSV row per robot and target per sensing step
(``t,kind,id,x,y,z,footprint_radius,in_view``); ``--plot`` draws the trial. ``--config FILE``
reads parameters from a TOML or JSON table (the names of :class:`mgc.sim.SimulationConfig`);
flags override it. Nonsense (no robots, a negative speed, a round shorter than a sensing step,
an unknown planner, a world smaller than a footprint, a bad file name) is one line on stderr
and exit status 2, before any work.
"""

from __future__ import annotations

import argparse

NAME = "simulate"
HELP = "simulate drones tracking moving targets with a planner in the loop (Section VI)"

#: (flag, config name, type, help). Defaults live in SimulationConfig only.
_FLAGS = (
    ("--robots", "robots", int, "robots (default 8)"),
    ("--targets", "targets", int, "targets (default 50)"),
    ("--rounds", "rounds", int, "planning rounds (default 50)"),
    ("--round-seconds", "round_seconds", float, "seconds per round (default 2)"),
    ("--max-target-speed", "max_target_speed", float, "targets' maximum speed, m/s (default 0.5)"),
    ("--robot-speed", "robot_speed", float, "robots' candidate speed, m/s (default 0.5)"),
    ("--altitude", "altitude", float, "start altitude, m (default 3.5)"),
    ("--world", "world", float, "side of the square world, m (default 20)"),
    ("--planner", "planner", str, "an mgc method (greedy, ilp, ...; see `mgc methods`), "
                                  "random or stay (default greedy)"),
    ("--seed", "seed", int, "seed of the trial (default 0)"),
    ("--sensing-rate", "sensing_rate", float, "sensing and estimation rate, Hz (default 10)"),
    ("--target-motion", "target_motion", str, "paper, constant-velocity or random-walk "
                                              "(default paper)"),
    ("--candidates", "candidates", str, "radial (stay + headings) or grid4 (default radial)"),
    ("--headings", "headings", int, "headings of the radial candidates (default 8)"),
    ("--z-min", "z_min", float, "lowest altitude, m (default 1)"),
    ("--z-max", "z_max", float, "highest altitude, m (default 10)"),
    ("--max-accel", "max_accel", float, "acceleration limit, m/s^2 (default: none)"),
    ("--start-side", "start_side", float, "side of the central start square, m "
                                          "(default: half the world)"),
    ("--sensor", "sensor", str, "disc or camera footprint (default disc)"),
    ("--fov", "fov", float, "field of view, degrees (default 60)"),
    ("--estimator", "estimator", str, "moving-average or kalman (default moving-average)"),
    ("--window", "window", int, "moving-average window (default 5)"),
    ("--track-timeout", "track_timeout", float, "seconds unseen before a track is lost "
                                                "(default: one round)"),
    ("--time-limit", "time_limit", float, "planner seconds per round (exact methods)"),
    ("--quality", "quality", str, "mgc.sensing quality kind: binary-footprint, inverse-area, "
                                  "inverse-distance or inverse-min-distance (default "
                                  "inverse-min-distance)"),
)


def configure(parser: argparse.ArgumentParser) -> None:
    for flag, dest, typ, text in _FLAGS:
        parser.add_argument(flag, dest=dest, type=typ, default=None, help=text)
    parser.add_argument("--climb-rates", dest="climb_rates", default=None, metavar="R,R,...",
                        help="vertical rates of the altitude steps, m/s, including 0 "
                             "(e.g. --climb-rates=-0.5,0,0.5; default 0)")
    parser.add_argument("--noise", dest="noise", action="store_true", default=None,
                        help="backprojection measurement noise (Section VII-A bounds)")
    parser.add_argument("--config", metavar="FILE", help="parameters from a TOML or JSON table")
    parser.add_argument("--json", action="store_true", help="print the mgc-simulation document")
    parser.add_argument("--trace", metavar="FILE.csv", help="write the trace CSV")
    parser.add_argument("--plot", metavar="FILE", help="draw the trial (.png, .pdf, .svg, ...)")
    parser.add_argument("--dpi", type=float, default=None, help="resolution of a raster plot (default: the house style's 200)")


def _parameters(args: argparse.Namespace) -> dict:
    from mgc.errors import InvalidArgumentError

    params: dict = {}
    if args.config:
        from mgc.sim.sweep import read_parameters

        params.update(read_parameters(args.config))
    for _, dest, _, _ in _FLAGS:
        value = getattr(args, dest)
        if value is not None:
            params[dest] = value
    if args.climb_rates is not None:
        try:
            params["climb_rates"] = [float(x) for x in args.climb_rates.split(",") if x.strip()]
        except ValueError:
            raise InvalidArgumentError("--climb-rates", args.climb_rates,
                                       "must be numbers separated by commas") from None
    if args.noise:
        params["noise"] = True
    return params


def check_table_path(path: str, suffixes: tuple[str, ...], field: str):
    """A table path (``--trace``, ``--out``): a known extension, in an existing folder."""
    from pathlib import Path

    from mgc.errors import InvalidArgumentError

    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise InvalidArgumentError(field, path, f"must end in {' or '.join(suffixes)}")
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InvalidArgumentError(field, path, f"the folder {str(folder)!r} does not exist")
    if p.exists() and not p.is_file():
        raise InvalidArgumentError(field, path, "exists and is not a regular file")
    return p


def run(args: argparse.Namespace) -> int:
    import json
    import sys

    from mgc.plotting import check_path
    from mgc.sim.config import SimulationConfig

    source = args.config if args.config else None
    config = SimulationConfig.from_dict(_parameters(args), source=source)
    if args.plot:
        check_path(args.plot, dpi=args.dpi)
    if args.trace:
        check_table_path(args.trace, (".csv",), "--trace")
    from mgc.sim.simulation import Simulation

    result = Simulation(config).run(trace=args.trace, record_paths=bool(args.plot))
    if args.plot:
        from mgc.sim.plots import plot_trial

        plot_trial(result, args.plot, dpi=args.dpi)
    if args.json:
        json.dump(result.to_dict(), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
        return 0
    _print(result)
    if args.trace:
        print(f"trace written to {args.trace}")
    if args.plot:
        print(f"plot written to {args.plot}")
    return 0


def _print(result) -> None:
    from mgc.cli._table import print_table

    cfg, s = result.config, result.summary
    d = result.description
    print(f"{cfg.robots} robots ({cfg.planner}) tracking {cfg.targets} targets "
          f"({cfg.target_motion} motion, up to {cfg.max_target_speed:g} m/s) in a "
          f"{cfg.world:g} x {cfg.world:g} m world; {cfg.rounds} rounds of {cfg.round_seconds:g} s, "
          f"sensing at {cfg.sensing_rate:g} Hz; altitude {cfg.altitude:g} m, footprint radius "
          f"{d['footprint_radius']:.3g} m; {d['candidates_per_robot']} candidates per robot; "
          f"seed {cfg.seed}")
    every = max(1, -(-len(result.rounds) // 10))
    head = ("round", "start s", "tracked", "held", "quality", "planned", "bound", "status",
            "planner ms")
    table = [head]
    for r in result.rounds[::every]:
        bound = "-" if r["planned_bound"] is None else f"{r['planned_bound']:.4g}"
        table.append((str(r["round"]), f"{r['start']:g}", f"{r['tracked']:.2f}",
                      f"{r['held']:.2f}", f"{r['quality']:.4g}", f"{r['planned_objective']:.4g}",
                      bound, r["planner_status"], f"{1e3 * r['planner_seconds']:.3g}"))
    if every > 1:
        print(f"(every {every}th round)")
    print_table(table, right=True)
    print(f"mean tracked {s['mean_tracked']:.3f} of {cfg.targets}, tracks held "
          f"{s['mean_held']:.3f}, quality {s['mean_quality']:.4g} (1/m; "
          f"{s['mean_quality_per_tracked']:.4g} per tracked target); "
          f"{s['simulated_seconds']:g} s simulated in {s['wall_seconds']:.3g} s "
          f"(planner {s['planner_seconds']:.3g} s)")
