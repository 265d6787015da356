"""``mgc solve FILE --method M [--time-limit S] [--json] [-o RESULT.json]``."""

from __future__ import annotations

import argparse
import json

NAME = "solve"
HELP = "solve an instance file with one method and print the result"


def _options(pairs: list[str]) -> dict:
    from mgc.errors import InvalidArgumentError

    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise InvalidArgumentError("--option", pair, "must be KEY=VALUE")
        try:
            out[key.replace("-", "_")] = json.loads(value)
        except json.JSONDecodeError:
            out[key.replace("-", "_")] = value
    return out


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="an mgc-instance file (.json or .json.gz)")
    parser.add_argument("--method", "-m", default="greedy",
                        help="method name (default greedy; `mgc methods` lists them)")
    parser.add_argument("--time-limit", type=float, default=None, metavar="S",
                        help="seconds for exact methods (they then report the incumbent and bound)")
    parser.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                        help="a method option, VALUE parsed as JSON if it can be (repeatable)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("-o", "--output", metavar="RESULT.json",
                        help="also write the full result (with its bound certificate) to a file")


def run(args: argparse.Namespace) -> int:
    import mgc
    from mgc.files import check_output_path
    from mgc.result import save_result

    if args.output is not None:
        check_output_path(args.output)  # before the work: '' or a FIFO is refused at once
    instance = mgc.load(args.file)
    result = mgc.solve(instance, method=args.method, time_limit=args.time_limit,
                       **_options(args.option))
    if args.output is not None:
        save_result(result, args.output)
    if args.json:
        doc = result.to_dict(certificate=False)
        doc["instance"] = {"file": args.file, "name": instance.name,
                           "content_hash": instance.content_hash}
        print(json.dumps(doc, allow_nan=False))
    else:
        label = instance.name or args.file
        print(f"instance     {label}: {instance.n_robots} robots, {instance.n_candidates} "
              f"trajectories, {instance.n_targets} targets")
        print(result.summary())
    return 0
