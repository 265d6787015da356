"""``mgc simulate``: one trial of the kinematic drone simulator (Section VI).

    mgc simulate [--robots K] [--targets N] [--rounds R] [--planner METHOD] [--seed S]
                 [one option per parameter of mgc.sim.registry] [--param NAME=VALUE ...]
                 [--config FILE] [--json] [--trace FILE.csv] [--links FILE.csv]
                 [--plot FILE [--round R] [--footprints T,T,...]]
                 [--animate FILE.gif|.mp4|.html [--speed X]]

The defaults are the paper's setting: 8 robots, 50 targets, 50 rounds of 2 s, 3.5 m, a 20 m
world, greedy. Every parameter option, its help and the names it accepts come from
:mod:`mgc.sim.registry`, grouped by the part it configures; ``--param NAME=VALUE`` sets any
registered parameter (those of an installed plugin too). ``--json`` prints the
``mgc-simulation`` version 1 document; ``--trace`` writes one CSV row per robot and target per
sensing step (``t,kind,id,x,y,z,footprint_radius,in_view``, then the footprint polygon's
corners); ``--links`` the communication (``t,i,j,i_to_j,j_to_i`` per edge in range per
step); ``--plot`` draws the trial (paths coloured by time, targets tracked, lost and never
seen, footprints at the times of ``--footprints``) or, with ``--round R``, round R before
and after (the paper's Fig. 8); ``--animate`` writes every frame as a ``.gif``, an ``.mp4``
(with ffmpeg) or a self-contained ``.html`` player, at ``--speed`` simulated seconds per
second.
``--config FILE`` reads parameters from a TOML or JSON table (the names of
:class:`mgc.sim.SimulationConfig`); options override it. Nonsense (no robots, a negative
speed, a round shorter than a sensing step, an unknown planner, a world smaller than a
footprint, a bad file name, a trial that would not fit in memory or, without ``--force``,
would run for hours: :mod:`mgc.sim.cost`) is one line on stderr and exit status 2, before
any work.
"""

from __future__ import annotations

import argparse

NAME = "simulate"
HELP = "simulate drones tracking moving targets with a planner in the loop (Section VI)"

_TYPES = {"int": int, "float": float, "str": str}


def _add(group, param, registry) -> None:
    """The option of a registered parameter; its default stays None (the config's applies,
    and a value from --config is not overridden)."""
    text = registry.help_text(param)
    if param.type == "bool":
        group.add_argument(param.flag, dest=param.name, action=argparse.BooleanOptionalAction,
                           default=None, help=text)
    elif param.type == "floats":
        group.add_argument(param.flag, dest=param.name, default=None,
                           metavar=param.metavar or "X,Y,...", help=text)
    else:
        group.add_argument(param.flag, dest=param.name, type=_TYPES[param.type], default=None,
                           metavar=param.metavar or param.name.upper(), help=text)


def configure(parser: argparse.ArgumentParser) -> None:
    from mgc.sim import registry

    groups = {registry.TRIAL: parser.add_argument_group("the trial")}
    for name in registry.roles():
        groups[name] = parser.add_argument_group(f"{name}: {registry.role(name).summary}")
    for param in registry.parameters(plugins=False):
        _add(groups.get(param.group, parser), param, registry)
    parser.add_argument("--param", "-p", dest="param", action="append", default=None,
                        metavar="NAME=VALUE", help="set any registered parameter (one of an "
                        "installed plugin's too); repeatable")
    parser.add_argument("--config", metavar="FILE", help="parameters from a TOML or JSON table")
    parser.add_argument("--json", action="store_true", help="print the mgc-simulation document")
    parser.add_argument("--trace", metavar="FILE.csv", help="write the trace CSV")
    parser.add_argument("--links", metavar="FILE.csv",
                        help="write the communication CSV: t,i,j,i_to_j,j_to_i per edge and step")
    parser.add_argument("--plot", metavar="FILE", help="draw the trial (.png, .pdf, .svg, ...)")
    parser.add_argument("--round", type=int, default=None, metavar="R",
                        help="with --plot: draw round R before and after (the paper's Fig. 8)")
    parser.add_argument("--footprints", default=None, metavar="T,T,...",
                        help="with --plot: the times (s) whose footprints are drawn "
                        "(default: the end)")
    parser.add_argument("--animate", metavar="FILE", help="write every frame: .gif, .mp4 "
                        "(needs ffmpeg) or a self-contained .html player")
    parser.add_argument("--speed", type=float, default=4.0, metavar="X",
                        help="simulated seconds per second of --animate (default: 4.0)")
    parser.add_argument("--dpi", type=float, default=None, help="resolution of a raster plot (default: the house style's 200)")
    parser.add_argument("--force", action="store_true", help="run a trial whose estimated "
                        "work is beyond the limit (mgc.sim.cost.WORK_LIMIT)")


def _value(param, flag: str, text: str):
    """A command-line value for ``param`` (checked later by the config)."""
    from mgc.errors import InvalidArgumentError

    if param.optional and text.strip().lower() in ("none", "null"):
        return None
    try:
        if param.type == "floats":
            return [float(x) for x in text.split(",") if x.strip()]
        if param.type == "bool":
            return {"true": True, "false": False}[text.strip().lower()]
        return _TYPES[param.type](text)
    except (ValueError, KeyError):
        what = {"floats": "numbers separated by commas", "bool": "true or false",
                "int": "an integer", "float": "a number"}.get(param.type, "a string")
        raise InvalidArgumentError(flag, text, f"must be {what}") from None


def _parameters(args: argparse.Namespace) -> dict:
    from mgc.errors import InvalidArgumentError
    from mgc.sim import registry

    params: dict = {}
    if args.config:
        from mgc.sim.sweep import read_parameters

        params.update(read_parameters(args.config))
    for param in registry.parameters(plugins=False):
        value = getattr(args, param.name, None)
        if value is not None:
            params[param.name] = _value(param, param.flag, value) if param.type == "floats" \
                else value
    for item in args.param or ():
        name, eq, text = item.partition("=")
        if not eq or not name.strip():
            raise InvalidArgumentError("--param", item, "must be NAME=VALUE")
        try:
            param = registry.parameter(name.strip())
        except InvalidArgumentError as exc:
            raise InvalidArgumentError("--param", item, exc.reason) from None
        params[param.name] = _value(param, f"--param {param.name}", text)
    return params


def check_table_path(path: str, suffixes: tuple[str, ...], field: str):
    """A table path (``--trace``, ``--out``): a known extension, then what
    :func:`mgc.files.check_output_path` checks (an existing folder, a regular file or none;
    a symlink is written through)."""
    from pathlib import Path

    from mgc.errors import InvalidArgumentError
    from mgc.files import check_output_path

    if Path(path).suffix.lower() not in suffixes:
        raise InvalidArgumentError(field, path, f"must end in {' or '.join(suffixes)}")
    check_output_path(path)
    return Path(path)


def run(args: argparse.Namespace) -> int:
    import json
    import sys

    from mgc.plotting import check_path
    from mgc.sim.config import SimulationConfig

    source = args.config if args.config else None
    config = SimulationConfig.from_dict(_parameters(args), source=source)
    views = _check_views(args, config)
    if args.plot:
        check_path(args.plot, dpi=args.dpi)
    if args.trace:
        check_table_path(args.trace, (".csv",), "--trace")
    if args.links:
        check_table_path(args.links, (".csv",), "--links")
    from mgc.sim import cost
    from mgc.sim.simulation import Simulation

    record = bool(args.plot or args.animate)
    cost.check(config, config.components(), record_paths=record, trace=args.trace,
               force=args.force)
    result = Simulation(config).run(trace=args.trace, record_paths=record,
                                    record_rounds=() if args.round is None else (args.round,),
                                    links=args.links)
    if args.plot:
        from mgc.sim.plots import plot_round, plot_trial

        if args.round is None:
            plot_trial(result, args.plot, dpi=args.dpi, footprint_times=views)
        else:
            plot_round(result, args.round, args.plot, dpi=args.dpi)
    if args.animate:
        from mgc.sim.plots import animate

        animate(result, args.animate, speed=args.speed)
    if args.json:
        json.dump(result.to_dict(), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
        return 0
    _print(result)
    if args.trace:
        print(f"trace written to {args.trace}")
    if args.links:
        print(f"communication written to {args.links}")
    if args.plot:
        print(f"plot written to {args.plot}")
    if args.animate:
        print(f"animation written to {args.animate}")
    return 0


def _check_views(args: argparse.Namespace, config) -> list[float] | None:
    """Check the figure and animation options against the trial before any work; the
    footprint times (s) of ``--footprints``, or None."""
    import math

    from mgc.errors import InvalidArgumentError

    if args.round is not None:
        if not args.plot:
            raise InvalidArgumentError("--round", args.round, "draws a round with --plot FILE")
        if not 0 <= args.round < config.rounds:
            raise InvalidArgumentError("--round", args.round,
                                       f"must be a round 0 .. {config.rounds - 1}")
    times = None
    if args.footprints is not None:
        if not args.plot or args.round is not None:
            raise InvalidArgumentError("--footprints", args.footprints, "chooses the "
                                       "footprints of --plot FILE (without --round)")
        try:
            times = [float(x) for x in args.footprints.split(",") if x.strip()]
        except ValueError:
            raise InvalidArgumentError("--footprints", args.footprints,
                                       "must be times in seconds separated by commas") from None
        end = config.rounds * config.round_seconds
        bad = [x for x in times if not (math.isfinite(x) and 0.0 <= x <= end)]
        if not times or bad:
            raise InvalidArgumentError("--footprints", args.footprints,
                                       f"must list times within [0, {end:g}] s")
    if args.animate:
        from mgc.sim.plots import check_animation_path

        check_animation_path(args.animate)
    if not (math.isfinite(args.speed) and args.speed > 0):
        raise InvalidArgumentError("--speed", args.speed, "must be a positive number")
    return times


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
