"""The pipe protocol between mgc and its solver processes: length-prefixed pickles.

A message is an 8-byte little-endian length followed by that many bytes of pickle. The
backend worker (``python -m mgc.solvers._worker``, :mod:`mgc.solvers._deadline`) and the
racer (``python -m mgc.solvers._racer``, :mod:`mgc.solvers.portfolio`) speak it on their
standard input and a copy of their standard output. It lives apart from the two processes'
own modules so that importing :mod:`mgc.solvers` never imports a module that is later run
as ``__main__`` (``runpy`` warns when it finds such a module already in ``sys.modules``).
"""

from __future__ import annotations

import pickle
import struct

HEADER = struct.Struct("<Q")


def read_message(stream) -> object | None:
    """One length-prefixed pickle from ``stream`` (None at end of file or on a cut message)."""
    head = stream.read(HEADER.size)
    if len(head) < HEADER.size:
        return None
    (size,) = HEADER.unpack(head)
    body = stream.read(size)
    if len(body) < size:
        return None
    return pickle.loads(body)


def write_message(stream, message: object) -> None:
    """Write ``message`` to ``stream`` as one length-prefixed pickle and flush it."""
    body = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(HEADER.pack(len(body)) + body)
    stream.flush()
