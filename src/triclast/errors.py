"""Exception types.

Every error a user can cause (a bad scene, a bad file, a value out of
range) is a :class:`TriclastError`; the command line prints its message as
one line and exits with status 2.  Anything else is a bug in triclast.
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "TriclastError",
    "SceneError",
    "StateFormatError",
    "PrecisionError",
    "InvariantError",
    "RunawayError",
    "NoSuchTriangle",
    "OutputError",
    "output_error",
]


class TriclastError(Exception):
    """Base class of the errors a user can cause and fix."""


class SceneError(TriclastError, ValueError):
    """A scene or option is invalid: unknown key, value out of range, bad triangle."""


class StateFormatError(TriclastError, ValueError):
    """A state, golden or scene file cannot be read: wrong version, missing keys, bad values."""


class NoSuchTriangle(TriclastError, KeyError):
    """An id names no triangle of the state (a KeyError too, as a dict lookup would raise)."""

    def __str__(self) -> str:
        # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class PrecisionError(TriclastError, ArithmeticError):
    """A coordinate is not exactly representable in float64 where float64 was required.

    triclast's own kinematics never needs float64 (it is exact on integers);
    this is raised by adapters that hand coordinates to float libraries
    (Shapely predicates, float-based accuracy modes) instead of rounding.
    """


class InvariantError(RuntimeError):
    """The engine found a broken invariant (interiors overlapping): a bug, please report it."""


class RunawayError(TriclastError, RuntimeError):
    """The kinematic rule exceeded its move guard (MODEL.md R8)."""


class OutputError(TriclastError, OSError):
    """An output file or folder cannot be written (or replaced): the message names the path and the reason."""


def output_error(exc: OSError, path: str | Path | None = None, doing: str = "write") -> OutputError:
    """The :class:`OutputError` of an ``OSError`` *exc* met writing *path*: one line, path and reason.

    Examples
    --------
    >>> str(output_error(NotADirectoryError(20, "Not a directory", "/etc/passwd/x")))
    'cannot write /etc/passwd/x: Not a directory'
    """
    where = exc.filename if getattr(exc, "filename", None) else path
    reason = exc.strerror or str(exc) or type(exc).__name__
    return OutputError(f"cannot {doing} {where}: {reason}")
