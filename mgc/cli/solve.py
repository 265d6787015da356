"""``mgc solve FILE --method M [--time-limit S] [--json] [-o RESULT.json]``, and for the
decentralised methods ``[--graph NETWORK.json | --comm-range R [--positions ROBOTS.csv]]
[--rounds N]``."""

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


def _network(args: argparse.Namespace, instance, options: dict):
    from mgc.errors import InvalidArgumentError
    from mgc.importing.networks import comm_network
    from mgc.solvers import method_info
    from mgc.solvers.decentralised import GRAPH_METHODS

    if "graph" in options:
        raise InvalidArgumentError("--option", "graph", "give the network with --graph or "
                                   "--comm-range, not as an option")
    takes = [o.name for o in method_info(args.method).options]
    if "graph" not in takes:
        raise InvalidArgumentError("--method", args.method, "takes no communication graph (the "
                                   f"decentralised methods do: {', '.join(GRAPH_METHODS)})")
    return comm_network(instance, graph=args.graph, comm_range=args.comm_range,
                        positions=args.positions, rounds=args.rounds)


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
    comm = parser.add_argument_group(
        "communication (decentralised methods: info-greedy, parallel-greedy, random-partition, "
        "distributed-greedy, cbba; without these, the complete graph)")
    comm.add_argument("--graph", metavar="NETWORK.json",
                      help="an mgc-network file: robots, edges, directed, rounds (format in "
                           "mgc/network.py)")
    comm.add_argument("--comm-range", type=float, metavar="R",
                      help="robots within R metres hear each other; positions from --positions "
                           "or from a `mgc generate geometric` instance's recorded scene")
    comm.add_argument("--positions", metavar="ROBOTS.csv",
                      help="robot positions for --comm-range (the robots CSV of `mgc import "
                           "positions`)")
    comm.add_argument("--rounds", type=int, metavar="N",
                      help="communication rounds allowed (replaces the file's; no limit if "
                           "not given)")


def run(args: argparse.Namespace) -> int:
    import mgc
    from mgc.files import check_output_path
    from mgc.result import save_result

    if args.output is not None:
        check_output_path(args.output)  # before the work: '' or a FIFO is refused at once
    instance = mgc.load(args.file)
    options = _options(args.option)
    if any(v is not None for v in (args.graph, args.comm_range, args.positions, args.rounds)):
        options["graph"] = _network(args, instance, options)
    result = mgc.solve(instance, method=args.method, time_limit=args.time_limit, **options)
    if args.output is not None:
        save_result(result, args.output)
    if args.json:
        doc = result.to_dict(certificate=False)
        doc["instance"] = {"file": args.file, "name": instance.name,
                           "content_hash": instance.content_hash}
        print(json.dumps(doc, allow_nan=False))
    else:
        print(text(result, instance.name or args.file, instance))
    return 0


def text(result, label: str, instance) -> str:
    """``mgc solve``'s human-readable answer: the result's fields, the gap said in words (to
    the result's own proven upper bound, which is not the optimum unless the status is
    optimal) and the assignment labelled (robot j's trajectory, both counted from 0)."""
    def num(v):
        return "-" if v is None else f"{v:.10g}"

    gap, status = result.gap, result.status.value
    if gap is None:
        gap_text = "- (no upper bound to measure it against)"
    elif status == "optimal":
        gap_text = "0: the objective meets the upper bound, so it is the optimum"
        if gap > 0:
            gap_text += f" (relative difference {gap:.1e}, within the 1e-9 tolerance)"
    else:
        gap_text = (f"{100 * gap:.4g}% = (upper bound - objective) / upper bound: the optimum "
                    f"lies between the two, so this answer is at most {100 * gap:.4g}% below it "
                    f"(the bound is this method's own, not the optimum)")
    assignment = "-" if result.assignment is None else (
        " ".join(map(str, result.assignment))
        + "  (robot j's trajectory, j = 0, 1, ...; both counted from 0)")
    rows = [
        ("instance", f"{label}: {instance.n_robots} robots, {instance.n_candidates} "
                     f"trajectories, {instance.n_targets} targets"),
        ("method", result.method),
        ("status", status + (f" ({result.limit} limit)" if result.limit else "")),
        ("objective", num(result.objective)),
        ("upper bound", num(result.bound) + (" (proven: the optimum is at most this)"
                                             if result.bound is not None else "")),
        ("gap", gap_text),
        ("assignment", assignment),
        ("seconds", f"{result.seconds:.4g}"),
        ("message", result.message or "-"),
    ]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)
