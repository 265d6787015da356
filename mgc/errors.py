"""Exception hierarchy of mgc.

Ordinary outcomes of a solve (a time limit, an approximate answer) are *statuses* of a
:class:`mgc.Result`; exceptions signal misuse or a broken backend. Every exception mgc raises
on purpose derives from :class:`MGCError`, so a caller can catch one type:

``InvalidInstanceError``
    the *content* of an instance (a quality, a target index, a trajectory list) is invalid;
    :class:`FormatError` is its subclass for files that are not readable documents.
``InvalidArgumentError``
    an argument is invalid (a method name, a time limit, a worker count, a path, a
    generator parameter): misuse of a function or a command, not bad instance data.
``ProblemTooLargeError``
    a method refuses an instance above its documented size limit.
``SolverError``
    a backend failed in a way that is not an ordinary solve outcome (the CLI exits with its
    own status, 4, for it: the input was fine, the solver was not).

Instance and argument errors carry ``field``, ``value`` and ``reason`` (and ``source``, the
file, when there is one), and their message names all of them.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "MGCError",
    "InvalidInstanceError",
    "InvalidArgumentError",
    "FormatError",
    "ProblemTooLargeError",
    "SolverError",
]


def _show(value: Any, limit: int = 60) -> str:
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a value whose repr fails is still reported
        text = f"<{type(value).__name__}>"
    text = text.encode("utf-8", "backslashreplace").decode("utf-8")
    return text if len(text) <= limit else text[: limit - 3] + "..."


class MGCError(Exception):
    """Base class of every error mgc raises on purpose."""


class _FieldError(MGCError, ValueError):
    """An error about one named ``field`` with an offending ``value`` and a ``reason``.

    An empty ``field`` means the whole input (an empty or non-JSON file, say); then the
    message is just the source and the reason.
    """

    def __init__(self, field: str, value: Any, reason: str, *, source: str | None = None):
        self.field = field
        self.value = value
        self.reason = reason
        self.source = source
        super().__init__(self._compose())

    def _compose(self) -> str:
        where = f"{self.source}: " if self.source else ""
        if not self.field:
            return f"{where}{self.reason}"
        return f"{where}{self.field} = {_show(self.value)}: {self.reason}"

    def with_source(self, source: str) -> "_FieldError":
        """Return a copy of this error that names ``source`` (a file path)."""
        err = type(self).__new__(type(self))
        _FieldError.__init__(err, self.field, self.value, self.reason, source=source)
        return err

    def __reduce__(self):  # picklable across processes (study workers)
        return (_rebuild, (type(self), self.field, self.value, self.reason, self.source))


def _rebuild(cls: type, field: str, value: Any, reason: str, source: str | None) -> "_FieldError":
    return cls(field, value, reason, source=source)


class InvalidInstanceError(_FieldError):
    """Instance content that does not describe a valid instance.

    The message names the offending ``field`` (a path such as
    ``robots[0].trajectories[2].covers[1]``), the ``value`` and the ``reason``; ``source`` is
    the file it came from, when there is one.
    """


class InvalidArgumentError(_FieldError):
    """An invalid argument of a function or command (not instance content).

    ``field`` is the parameter (``"time_limit"``, ``"method"``, ``"--workers"``), ``value``
    what was given and ``reason`` what is accepted.
    """


class FormatError(InvalidInstanceError):
    """A file that is not a readable mgc document (``mgc-instance``, ``mgc-result`` or an
    instance library's ``mgc-solutions`` file)."""


class ProblemTooLargeError(MGCError, ValueError):
    """A method refuses an instance above its documented size limit."""


class SolverError(MGCError, RuntimeError):
    """A backend failed in a way that is not an ordinary solve outcome."""
