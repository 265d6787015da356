"""The ``mgc`` command line.

The CLI is thin: each sub-command lives in its own module of this package and only parses
arguments, calls the library and prints. A sub-command module defines

``NAME``
    the sub-command (``"solve"``);
``HELP``
    a one-line description;
``configure(parser)``
    adds its arguments to an :class:`argparse.ArgumentParser`;
``run(args) -> int``
    does the work and returns the exit status.

Modules are discovered, so adding a sub-command touches no other file. They must import only
the standard library at module level (heavy imports go inside ``run``), which keeps
``mgc --help`` fast.

Exit status: 0 on success; 1 when a command ran and its check failed (``mgc verify`` on a
result that does not verify, ``mgc theorem1`` with user-given distances that break the proof);
2 for bad input (an invalid file, a bad option, a missing file); 3 for an internal error (a
bug: please report it); 4 when a solver backend failed on valid input
(:class:`mgc.errors.SolverError`); 130 when interrupted. Errors print one line on stderr, never a
traceback (set ``MGC_DEBUG=1`` to see one).
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
from collections.abc import Sequence

__all__ = ["main", "build_parser", "EXIT_OK", "EXIT_CHECK_FAILED", "EXIT_BAD_INPUT",
           "EXIT_INTERNAL", "EXIT_SOLVER_FAILED"]

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 3
EXIT_SOLVER_FAILED = 4


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit with status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)


def _command_modules() -> list:
    modules = []
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(module, "NAME") and hasattr(module, "run"):
            modules.append(module)
    return modules


def build_parser() -> argparse.ArgumentParser:
    """The full ``mgc`` argument parser, one sub-parser per discovered command module."""
    from mgc import __version__

    parser = _Parser(
        prog="mgc",
        description="Multi-robot multi-target tracking as weighted Maximum Group Coverage.",
    )
    parser.add_argument("--version", action="version", version=f"mgc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for module in _command_modules():
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.configure(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``mgc`` console script; returns the exit status."""
    from mgc.errors import MGCError, SolverError

    parser = build_parser()
    args = parser.parse_args(argv)
    debug = bool(os.environ.get("MGC_DEBUG"))
    try:
        return int(args._run(args) or 0)
    except SolverError as exc:
        if debug:
            raise
        print(f"mgc {args.command}: solver failed: {exc}", file=sys.stderr)
        return EXIT_SOLVER_FAILED
    except MGCError as exc:
        if debug:
            raise
        print(f"mgc {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        if debug:
            raise
        name = exc.filename if exc.filename is not None else ""
        print(f"mgc {args.command}: error: {name}: {exc.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"mgc {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as exc:  # an internal error: still one line, unless debugging
        if debug:
            raise
        print(
            f"mgc {args.command}: internal error: {type(exc).__name__}: {exc} "
            "(set MGC_DEBUG=1 for a traceback)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
