"""Shared helpers of the command-line tests."""

from __future__ import annotations

import signal
from collections.abc import Callable

import pytest

from mgc.cli import main

CliRun = Callable[..., "tuple[int, str, str]"]


@pytest.fixture
def cli(capsys) -> CliRun:
    """``cli(*argv) -> (exit code, stdout, stderr)``: ``mgc ARGV`` run in this process, as
    the ``mgc`` executable would (argparse's usage errors are its ``SystemExit`` code), under
    a 60 s alarm so that a command that hangs fails the test instead of stalling the run.

    In-process runs skip the ~1 s interpreter start and imports of a subprocess; the tests
    that need a real process (memory limits, signals, the banner HiGHS prints on fd 1) keep
    one."""

    def run(*argv: str) -> tuple[int, str, str]:
        def alarm(signum, frame):
            raise TimeoutError(f"mgc {' '.join(argv)} did not finish within 60 s")

        capsys.readouterr()
        old = signal.signal(signal.SIGALRM, alarm)
        signal.alarm(60)
        try:
            code = main(list(argv))
        except SystemExit as exc:  # argparse's usage errors
            code = int(exc.code) if exc.code is not None else 0
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)
        out, err = capsys.readouterr()
        return code, out, err

    return run
