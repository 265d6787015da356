"""The pipe protocol of the solver processes (mgc.solvers._messages) and the processes that
speak it starting cleanly as ``python -m``."""

from __future__ import annotations

import io
import subprocess
import sys

import pytest

from mgc.solvers._messages import HEADER, read_message, write_message


def test_a_message_round_trips_and_a_cut_one_reads_as_the_end():
    buf = io.BytesIO()
    write_message(buf, ("ok", {"x": [1.0, float("inf")]}))
    write_message(buf, ("stop",))
    data = buf.getvalue()
    stream = io.BytesIO(data)
    assert read_message(stream) == ("ok", {"x": [1.0, float("inf")]})
    assert read_message(stream) == ("stop",)
    assert read_message(stream) is None
    assert read_message(io.BytesIO(data[:HEADER.size - 1])) is None  # a cut header
    assert read_message(io.BytesIO(data[:HEADER.size + 3])) is None  # a cut body


@pytest.mark.slow
@pytest.mark.parametrize("module", ["mgc.solvers._worker", "mgc.solvers._racer"])
def test_the_solver_processes_start_without_a_runpy_warning(module):
    """``python -m`` warns when importing the package already imported the module it runs
    (importing mgc.solvers used to import ``_worker`` for its message functions); with
    warnings as errors such a process would not start."""
    p = subprocess.run([sys.executable, "-W", "error::RuntimeWarning", "-m", module],
                       stdin=subprocess.DEVNULL, capture_output=True, timeout=120)
    assert p.returncode == 0, p.stderr.decode()[-2000:]
    assert read_message(io.BytesIO(p.stdout))[0] == "ready"
    assert b"Warning" not in p.stderr
