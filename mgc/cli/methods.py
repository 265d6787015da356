"""``mgc methods [--json | --markdown]``: the registered solve methods, from their records."""

from __future__ import annotations

import argparse

NAME = "methods"
HELP = "list the methods `mgc solve --method` accepts, with their guarantees and options"


def configure(parser: argparse.ArgumentParser) -> None:
    out = parser.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print a JSON list of the records")
    out.add_argument("--markdown", action="store_true",
                     help="print the Markdown table (the guide's Methods table, docs/guide.md)")


def _json(value: object) -> str:
    import json

    try:
        return json.dumps(value)
    except (TypeError, ValueError):
        return repr(value)


def run(args: argparse.Namespace) -> int:
    import json
    import textwrap

    from mgc.solvers import method_info, methods
    from mgc.solvers.registry import methods_table

    if args.markdown:
        print(methods_table())
        return 0
    records = [method_info(m) for m in methods()]
    if args.json:
        print(json.dumps([r.describe() for r in records]))
        return 0
    for r in records:
        limit = "takes a time limit" if r.takes_time_limit else "no time limit"
        print(f"{r.name}  ({r.kind}, {limit}, version {r.version})")
        for line in textwrap.wrap(r.summary, 88, initial_indent="    ", subsequent_indent="    "):
            print(line)
        for line in textwrap.wrap(f"guarantee: {r.guarantee.statement} [ratio {r.guarantee.formula}]",
                                  88, initial_indent="    ", subsequent_indent="      "):
            print(line)
        for o in r.options:
            text = f"--option {o.name}=... ({o.type}, default {_json(o.default)})"
            if o.description:
                text += f": {o.description}"
            for line in textwrap.wrap(text, 88, initial_indent="    ", subsequent_indent="      "):
                print(line)
    return 0
