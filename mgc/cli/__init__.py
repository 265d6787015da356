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
(:class:`mgc.errors.SolverError`); 130 when interrupted by Ctrl-C (SIGINT), 143 by SIGTERM
and 129 by SIGHUP (128 + the signal number). Errors print one line on stderr, never a
traceback (set ``MGC_DEBUG=1`` to see one), and at most :data:`MAX_LINE` characters; a warning
is one line too. The machine running out of room -- memory (MemoryError), disk (ENOSPC, EFBIG,
a quota) -- is one line and exit 2, never exit 3; what was written before is intact.
``mgc compare``, ``mgc search``, ``mgc worst`` and study runs exit 1 when a job failed, after
writing and printing what finished (the table lists the failure).

Interruption: SIGTERM and SIGHUP are turned into the same unwinding as Ctrl-C, so every
command stops within a second or two: a running HiGHS solve is told to stop, local worker
processes are killed (finished results are already in the store), temporary files of writes
in progress are removed, and one line says what was kept. A second Ctrl-C while stopping
ends the process at once.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import os
import pkgutil
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence

from mgc.cli import vocabulary

__all__ = ["main", "build_parser", "Terminated", "one_line", "MAX_LINE", "EXIT_OK", "EXIT_CHECK_FAILED",
           "EXIT_BAD_INPUT", "EXIT_INTERNAL", "EXIT_SOLVER_FAILED", "EXIT_INTERRUPTED"]

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 3
EXIT_SOLVER_FAILED = 4
EXIT_INTERRUPTED = 130


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised like Ctrl-C's KeyboardInterrupt so that everything unwinds
    the same way; ``signum`` is the signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _on_terminate(signum: int, frame: object) -> None:
    raise Terminated(signum)


def _install_signal_handlers() -> dict[int, object]:
    """SIGTERM and SIGHUP raise :class:`Terminated` (main thread only); returns the old ones."""
    old: dict[int, object] = {}
    if threading.current_thread() is not threading.main_thread():
        return old
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) is not signal.SIG_IGN:
            old[sig] = signal.signal(sig, _on_terminate)
    return old


def _interrupted(command: str, exc: KeyboardInterrupt) -> int:
    """Stop quietly: a second signal now ends the process; temporary files are removed."""
    from mgc.files import remove_temporary_files

    if threading.current_thread() is threading.main_thread():
        for name in ("SIGINT", "SIGTERM", "SIGHUP"):
            sig = getattr(signal, name, None)
            if sig is not None:
                signal.signal(sig, signal.SIG_DFL)
    remove_temporary_files()
    signum = exc.signum if isinstance(exc, Terminated) else signal.SIGINT
    what = "interrupted" if signum == signal.SIGINT else f"stopped by {signal.Signals(signum).name}"
    detail = getattr(exc, "saved", None)
    print(f"mgc {command}: {what}" + (f"; {detail}" if detail else ""), file=sys.stderr)
    return 128 + int(signum)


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
    vocabulary.apply(parser)  # the old spellings, as deprecated aliases
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``mgc`` console script; returns the exit status.

    Run as the program (``argv`` None), an interrupted command ends the process at once after
    its one line (``os._exit``), so no thread or library teardown can hold it up.
    """
    old = _install_signal_handlers()
    command = "?"
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        command = args.command
        code = _run(args)
    except KeyboardInterrupt as exc:
        code = _interrupted(command, exc)
        if argv is None:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)  # type: ignore[arg-type]
    return code


#: The longest message line the CLI prints (an error listing 20,000 array names is cut).
MAX_LINE = 1000

#: errno values that mean the machine ran out of room (a full disk, a file-size limit, a
#: quota): the environment, not the input, and not a bug.
_NO_ROOM = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT}


def one_line(text: str, limit: int = MAX_LINE) -> str:
    """``text`` on one line (runs of whitespace, newlines included, become one space), cut to
    ``limit`` characters with a note of how many were left out."""
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    return text[:limit] + f"... ({len(text) - limit} more characters)"


def _say(command: str, text: str) -> None:
    print(one_line(f"mgc {command}: {text}"), file=sys.stderr)


def _run(args: argparse.Namespace) -> int:
    from mgc.errors import MGCError, SolverError

    debug = bool(os.environ.get("MGC_DEBUG"))
    try:
        with _one_line_warnings(args.command):
            return int(args._run(args) or 0)
    except SolverError as exc:
        if debug:
            raise
        _say(args.command, f"solver failed: {exc}")
        return EXIT_SOLVER_FAILED
    except MGCError as exc:
        if debug:
            raise
        _say(args.command, f"error: {exc}")
        return int(getattr(exc, "exit_status", EXIT_BAD_INPUT))
    except BrokenPipeError:
        return EXIT_OK
    except MemoryError:
        if debug:
            raise
        _say(args.command, "error: out of memory (the machine could not give this command the "
             "memory it needed; nothing finished was lost)")
        return EXIT_BAD_INPUT
    except OSError as exc:
        if debug:
            raise
        if exc.errno in _NO_ROOM:
            name = f"{exc.filename}: " if exc.filename else ""
            _say(args.command, f"error: {name}{exc.strerror or exc} (no room to write; the "
                 "files written before are intact)")
            return EXIT_BAD_INPUT
        if exc.filename is None:  # not about a file the user named: treat as internal below
            return _internal(args.command, exc)
        name = exc.filename if exc.filename != "" else "''"
        _say(args.command, f"error: {name}: {exc.strerror or exc}")
        return EXIT_BAD_INPUT
    except Exception as exc:  # an internal error: still one line, unless debugging
        if debug:
            raise
        return _internal(args.command, exc)


@contextlib.contextmanager
def _one_line_warnings(command: str) -> Iterator[None]:
    """Show each warning as one line, ``mgc CMD: warning: MESSAGE (Category, file:line)``,
    instead of Python's two (the message, then the source line)."""
    old = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        where = f"{os.path.basename(filename)}:{lineno}"
        _say(command, f"warning: {message} ({category.__name__}, {where})")

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = old


def _internal(command: str, exc: BaseException) -> int:
    _say(command, f"internal error: {type(exc).__name__}: {exc} (set MGC_DEBUG=1 for a traceback)")
    return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
