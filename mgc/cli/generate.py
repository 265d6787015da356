"""``mgc generate KIND [options] [--seed S] -o FILE``: write a generated instance.

The kinds and their options come from :mod:`mgc.generators.registry`; ``mgc generate KIND
--help`` lists a kind's options. The same KIND, options and seed always write the same bytes.
Without ``--seed`` a fresh seed is drawn, recorded in the file and printed.

Sizes are checked before any work: the memory an instance needs (the generators refuse what
the budget cannot hold) and, for the random kind, the work: more than
:data:`MAX_RANDOM_TRAJECTORIES` trajectories (k x m) is refused unless ``--force``.
"""

from __future__ import annotations

import argparse
import json

NAME = "generate"
HELP = "generate an instance (random, geometric, adversarial families)"


def _floats(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def _optional(type_):
    def parse(text: str):
        if text.lower() in ("none", "null", ""):
            return None
        return type_(text)

    parse.__name__ = type_.__name__
    return parse


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"seed must be an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"seed must be >= 0, got {value}")
    return value


_TYPES = {"int": int, "float": float, "str": str, "floats": _floats}

#: The most trajectories (k x m) ``mgc generate random`` draws without ``--force``: each is
#: drawn on its own, and 10^7 of them took 200 s (2 cores at load 9.5) and 4.8 GB.
MAX_RANDOM_TRAJECTORIES = 10**7


def add_parameter(group, param, *, flag: str | None = None, **action) -> None:
    """Add the option of a generator parameter (:class:`mgc.generators.registry.Param`) to an
    argparse parser or group: ``flag`` (default ``--name-with-dashes``; the CLI's vocabulary,
    :data:`mgc.cli.vocabulary.GENERATOR_FLAGS`, names the counts), its type, accepted values
    and default (the parser's default is the parameter's, and the help shows it once:
    :func:`~mgc.generators.registry.option_help`); ``action`` overrides argparse keywords.
    ``mgc import positions`` reuses it for the geometric generator's motion and quality
    options."""
    from mgc.generators.registry import option_help

    flag = flag or "--" + param.name.replace("_", "-")
    if param.type == "bool":
        group.add_argument(flag, dest=param.name, action=argparse.BooleanOptionalAction,
                           default=param.default, help=option_help(param))
        return
    type_ = _TYPES[param.type]
    if param.optional:
        type_ = _optional(type_)
    # A closed set of values is shown by argparse as {a,b,c} (no metavar to hide it).
    extra = {"choices": param.choices} if param.choices else {"metavar": param.name.upper()}
    kwargs = {"type": type_, "default": argparse.SUPPRESS if param.required else param.default,
              "required": param.required, "help": option_help(param), **extra, **action}
    group.add_argument(flag, dest=param.name, **kwargs)


def configure(parser: argparse.ArgumentParser) -> None:
    from mgc.cli.vocabulary import GENERATOR_FLAGS, CountOrPlacement
    from mgc.generators.registry import KINDS

    sub = parser.add_subparsers(dest="kind", metavar="KIND", parser_class=type(parser))
    sub.required = True
    for kind in KINDS.values():
        p = sub.add_parser(kind.name, help=kind.help, description=kind.help)
        group = p.add_argument_group(f"{kind.name} parameters")
        flags = GENERATOR_FLAGS.get(kind.name, {})
        layouts = {name: kind.param(name).choices for name in ("robots", "targets")
                   if kind.name == "geometric"}
        for param in kind.params:
            extra = {}
            if flags.get(param.name) in ("--robots", "--targets") and layouts:
                # the old --robots LAYOUT / --targets LAYOUT still work (one deprecation line)
                placement = flags[param.name][2:]
                extra = {"action": CountOrPlacement, "placement": placement,
                         "layouts": layouts[placement], "type": None, "metavar": "COUNT"}
            add_parameter(group, param, flag=flags.get(param.name), **extra)
        p.add_argument("--seed", type=_seed, default=None,
                       help="random seed (default: a fresh one, recorded and printed)")
        p.add_argument("-o", "--output", required=True, metavar="FILE",
                       help="instance file to write (.json, or .json.gz compressed)")
        p.add_argument("--name", default=argparse.SUPPRESS, help="instance name")
        p.add_argument("--json", action="store_true", help="print a JSON summary")
        if kind.name == "random":
            p.add_argument("--force", action="store_true",
                           help="draw more than 10^7 trajectories (k x m) too")


def run(args: argparse.Namespace) -> int:
    from mgc.files import check_output_path
    from mgc.generators.registry import KINDS, generate
    from mgc.io import save

    check_output_path(args.output)
    spec = KINDS[args.kind]
    params = {p.name: getattr(args, p.name) for p in spec.params if hasattr(args, p.name)}
    if args.kind == "random" and not args.force:
        from mgc.validation import check_budget

        rows = params["k"] * params["m"]
        check_budget("--k x --m", f"{params['k']} x {params['m']}", need=rows,
                     limit=MAX_RANDOM_TRAJECTORIES, unit="trajectories", what="drawing",
                     override="give --force to draw them anyway")
    if hasattr(args, "name"):
        params["name"] = args.name
    instance = generate(args.kind, seed=args.seed, **params)
    save(instance, args.output)
    seed = instance.meta.get("seed")
    summary = {"file": args.output, "kind": args.kind, "name": instance.name, "seed": seed,
               "robots": instance.n_robots, "trajectories": instance.n_candidates,
               "targets": instance.n_targets, "qualities": instance.nnz}
    if args.json:
        print(json.dumps(summary, sort_keys=True))
    else:
        drawn = " (drawn)" if args.seed is None else ""
        print(f"wrote {args.output}: {instance.name}, {instance.n_robots} robots, "
              f"{instance.n_candidates} trajectories, {instance.n_targets} targets, "
              f"{instance.nnz} qualities, seed {seed}{drawn}")
    return 0
