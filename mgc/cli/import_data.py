"""``mgc import positions|matrix``: an instance file from your own data::

    mgc import positions --robot-positions robots.csv --target-positions targets.csv
                         [--trajectories 9] [motion and quality options of
                         `mgc generate geometric`] -o instance.json
    mgc import matrix qualities.npy|.npz|.csv [--trajectories M|M1,M2,...] -o instance.json

The file layouts are those of :mod:`mgc.importing`. The motion and quality options of
``positions`` are the geometric generator's (names, accepted values and defaults from
:mod:`mgc.generators.registry`). The output is checked before anything is read and written
atomically; a bad file is one line naming the file, the line or index, the column and the value.
"""

from __future__ import annotations

import argparse
import dataclasses

NAME = "import"
#: ``--trajectories``' default for positions: the paper's candidates, stay + 8 headings.
DEFAULT_TRAJECTORIES = 9

HELP = "build an instance from your own data: robot and target positions (CSV) or a quality matrix (CSV, .npy, .npz)"


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="instance file to write (.json, or .json.gz compressed)")
    p.add_argument("--name", default=None, help="instance name (default: from the file names)")
    p.add_argument("--json", action="store_true", help="print a JSON summary")


def configure(parser: argparse.ArgumentParser) -> None:
    from mgc.cli.generate import add_parameter
    from mgc.generators.registry import POSITION_PARAMS, get_kind

    sub = parser.add_subparsers(dest="kind", metavar="KIND", parser_class=type(parser))
    sub.required = True
    p = sub.add_parser("positions", help="robots CSV (x, y[, z][, name]) and targets CSV "
                       "(x, y[, vx, vy][, name]), covered as `mgc generate geometric` does",
                       description="An instance from robot and target positions: each robot "
                       "gets the candidate trajectories of --motion, each target the quality "
                       "of --quality; the options are those of `mgc generate geometric`.")
    p.add_argument("--robot-positions", dest="robots", required=True, metavar="ROBOTS.csv",
                   help="robot positions: columns x, y in metres, optional z (start altitude) "
                        "and name; a header row names them (required)")
    p.add_argument("--target-positions", dest="targets", required=True, metavar="TARGETS.csv",
                   help="target positions: columns x, y in metres, optional vx, vy "
                        "(displacement per round) and name (required)")
    group = p.add_argument_group("motion and quality (as in mgc generate geometric)")
    geometric = get_kind("geometric")
    for name in POSITION_PARAMS:
        param = geometric.param(name)
        if name == "m":  # the paper's candidates, stay + 8 headings, unless told otherwise
            param = dataclasses.replace(param, required=False, default=DEFAULT_TRAJECTORIES)
        add_parameter(group, param, flag="--trajectories" if name == "m" else None)
    p.add_argument("--seed", type=int, default=0,
                   help="seed of what is random: --target-speed headings, --motion graph paths "
                        "(default: 0)")
    _common(p)
    q = sub.add_parser("matrix", help="qualities q[robot][trajectory][target] from .npy, .npz "
                       "or CSV", description="An instance from a quality matrix: a (k, m, n) "
                       "array, a 2-D (rows, n) matrix with --trajectories or a robot column, "
                       "a scipy sparse .npz, or a long CSV (robot, trajectory, target, "
                       "quality); see mgc.importing for the layouts.")
    q.add_argument("file", metavar="FILE", help="the matrix (.npy, .npz, .csv, .tsv, .txt, "
                   "optionally .gz for text)")
    q.add_argument("--trajectories", metavar="M|M1,M2,...", default=None,
                   help="rows per robot of a 2-D matrix: M for every robot, or one count per "
                        "robot (default: from the file's robot column or array)")
    _common(q)


def run(args: argparse.Namespace) -> int:
    import json

    from mgc.files import check_output_path
    from mgc.io import save

    check_output_path(args.output)
    if args.kind == "positions":
        from mgc.generators.registry import POSITION_PARAMS
        from mgc.importing import positions_instance

        options = {name: getattr(args, name) for name in POSITION_PARAMS}
        instance = positions_instance(args.robots, args.targets, rng=args.seed, name=args.name,
                                      **options)
    else:
        from mgc.importing import read_matrix

        instance = read_matrix(args.file, trajectories=args.trajectories, name=args.name)
    save(instance, args.output)
    summary = {"file": args.output, "kind": args.kind, "name": instance.name,
               "robots": instance.n_robots, "trajectories": instance.n_candidates,
               "targets": instance.n_targets, "qualities": instance.nnz,
               "content_hash": instance.content_hash}
    if args.json:
        print(json.dumps(summary, sort_keys=True))
    else:
        print(f"wrote {args.output}: {instance.name}, {instance.n_robots} robots, "
              f"{instance.n_candidates} trajectories, {instance.n_targets} targets, "
              f"{instance.nnz} qualities")
    return 0
