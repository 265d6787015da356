"""The backend worker process: ``python -m mgc.solvers._worker`` (see :mod:`mgc.solvers._deadline`).

It imports cvxpy once, says ``("ready", pid)``, then answers requests on its standard
input until it closes (it ignores Ctrl-C, which its parent answers by killing it, and dies
with its parent): each request is a message ``(module, function, args, kwargs)``, each
answer a message ``("ok", value)`` or ``("error", exception)``, in the protocol of
:mod:`mgc.solvers._messages`. File descriptor 1 is pointed at /dev/null (HiGHS prints a
banner there); the answers go to a copy of it.
"""

from __future__ import annotations

import importlib
import os
import sys

from mgc._process import die_with_parent
from mgc.solvers._messages import read_message, write_message


def main() -> int:  # pragma: no cover - runs in the worker process
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the parent, which kills us
    die_with_parent()  # and a parent killed outright takes us with it
    answers = os.fdopen(os.dup(1), "wb")
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    requests = sys.stdin.buffer
    for name in ("mgc.solvers.cvxpy_backend", "cvxpy"):
        importlib.import_module(name)
    write_message(answers, ("ready", os.getpid()))
    while True:
        request = read_message(requests)
        if request is None:
            return 0
        module, function, args, kwargs = request  # type: ignore[misc]
        try:
            value = getattr(importlib.import_module(module), function)(*args, **kwargs)
            answer: tuple[str, object] = ("ok", value)
        except BaseException as exc:  # noqa: BLE001 - sent to the parent
            answer = ("error", exc)
        try:
            write_message(answers, answer)
        except Exception as exc:  # noqa: BLE001 - an answer that does not pickle
            write_message(answers, ("error", RuntimeError(f"{type(exc).__name__}: {exc}")))


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
