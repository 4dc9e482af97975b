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
    "PictureError",
    "output_error",
    "shown",
]


class TriclastError(Exception):
    """Base class of the errors a user can cause and fix.

    Examples
    --------
    >>> import triclast
    >>> try:
    ...     triclast.load_scene(None, nx=1)
    ... except triclast.TriclastError as exc:   # any of them: a bad scene, file, value or output
    ...     print(type(exc).__name__, exc)
    SceneError sample.nx must be >= 2, got 1
    """


class SceneError(TriclastError, ValueError):
    """A scene or option is invalid: unknown key, value out of range, bad triangle.

    Examples
    --------
    >>> import triclast
    >>> try:
    ...     triclast.hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((1, 0), (1, 1), (0, 0))])
    ... except triclast.SceneError as exc:
    ...     print(exc)
    triangles 0 and 1 overlap (their interiors intersect)
    """


class StateFormatError(TriclastError, ValueError):
    """A state, golden or scene file cannot be read: wrong version, missing keys, bad values.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from triclast.io import load_state
    >>> tmp = tempfile.TemporaryDirectory(); path = pathlib.Path(tmp.name) / "state.json"
    >>> _ = path.write_text('{"format": "triclast-state", "version": 99}')
    >>> try:
    ...     load_state(path)
    ... except StateFormatError as exc:
    ...     print(str(exc).split(": ", 1)[1])
    state format version 99 is not supported (this triclast reads version 1)
    >>> tmp.cleanup()
    """


class NoSuchTriangle(TriclastError, KeyError):
    """An id names no triangle of the state (a KeyError too, as a dict lookup would raise).

    Examples
    --------
    >>> import triclast
    >>> try:
    ...     triclast.solid(2, 1)[7]
    ... except KeyError as exc:
    ...     print(exc)
    there is no triangle 7 in this state
    """

    def __str__(self) -> str:
        # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class PrecisionError(TriclastError, ArithmeticError):
    """A coordinate is not exactly representable in float64 where float64 was required.

    triclast's own kinematics never needs float64 (it is exact on integers);
    this is raised by adapters that hand coordinates to float libraries
    (Shapely predicates, float-based accuracy modes) instead of rounding.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import triclast
    >>> from triclast.kernel.shapely_ import polygon
    >>> y = 2 + Fraction(1, 2**60)          # 61 significant bits: no float64 holds it
    >>> st = triclast.hand_made(4, 4, [((1, y), (1, y + 1), (0, y))])
    >>> try:
    ...     polygon(st[0])
    ... except triclast.PrecisionError as exc:
    ...     print(exc)
    triangle 0: coordinate 2305843009213693953/1152921504606846976 is not exactly a float64
    """


class InvariantError(RuntimeError):
    """The engine found a broken invariant (interiors overlapping): a bug, please report it.

    Examples
    --------
    A state built without the checks of a hand-made scene, then checked:

    >>> from triclast.invariants import check_state
    >>> from triclast.scene import build_hand_made
    >>> twice = [((1, 0), (1, 1), (0, 0))] * 2
    >>> try:
    ...     check_state(build_hand_made(4, 4, twice, validate=False))
    ... except InvariantError as exc:
    ...     print(exc)
    interiors of triangles 0 and 1 overlap
    """


class RunawayError(TriclastError, RuntimeError):
    """The kinematic rule exceeded its move guard (MODEL.md R8).

    Examples
    --------
    A triangle that lands on a corner and slides on needs two moves; a guard of one stops it:

    >>> import triclast
    >>> from triclast.effects import Falling
    >>> st = triclast.hand_made(4, 8, [((1, 0), (1, 1), (0, 0)), ((1, 5), (1, 6), (0, 5))])
    >>> sim = triclast.new_simulation(st, effects=[Falling(max_moves=1)], draws=[0] * 4)
    >>> try:
    ...     sim.start()
    ... except triclast.RunawayError as exc:
    ...     print(exc)
    triangle 1 made more than 1 moves in one application of the rule (R8 guard)
    """


class OutputError(TriclastError, OSError):
    """An output file or folder cannot be written (or replaced): the message names the path and the reason.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import triclast
    >>> from triclast.io import save_state
    >>> tmp = tempfile.TemporaryDirectory(); notes = pathlib.Path(tmp.name) / "notes.txt"
    >>> _ = notes.write_text("a file, not a folder")
    >>> try:
    ...     save_state(notes / "state.json", triclast.solid(2, 1))
    ... except triclast.OutputError as exc:
    ...     print(str(exc).replace(str(notes), "notes.txt"))
    cannot create the folder notes.txt: a file of that name exists
    >>> tmp.cleanup()
    """


class PictureError(TriclastError, RuntimeError):
    """A picture of a run could not be drawn: the message names it and why; the run's other files are whole.

    ``triclast init`` draws its two pictures in a process of its own
    (:class:`triclast.sample_pictures.Painter`): whatever stops that
    process (an error while drawing, a signal, memory) comes back as this
    one error, and no picture file is written.

    Examples
    --------
    >>> import triclast.errors
    >>> raise triclast.errors.PictureError("fig02_loose_sample.png: the picture process was killed by signal 9")
    Traceback (most recent call last):
    ...
    triclast.errors.PictureError: fig02_loose_sample.png: the picture process was killed by signal 9
    """


def output_error(exc: OSError, path: str | Path | None = None, doing: str = "write") -> OutputError:
    """The :class:`OutputError` of an ``OSError`` *exc* met writing *path*: one line, path and reason.

    Parameters
    ----------
    exc : OSError
        What the operating system said.
    path : str or pathlib.Path, optional
        The path written, when *exc* names none.
    doing : str
        What was being done to it (``"write"``, ``"replace"``, ...).

    Returns
    -------
    OutputError
        To raise (``from None``: the message says all a user needs).

    Examples
    --------
    >>> str(output_error(NotADirectoryError(20, "Not a directory", "/etc/passwd/x")))
    'cannot write /etc/passwd/x: Not a directory'
    """
    where = exc.filename if getattr(exc, "filename", None) else path
    reason = exc.strerror or str(exc) or type(exc).__name__
    return OutputError(f"cannot {doing} {where}: {reason}")


def shown(v: object, limit: int = 60) -> str:
    """``repr(v)``, cut to about *limit* characters: an error line names a value, it does not echo 20 MB of it.

    Parameters
    ----------
    v : object
        The value an error line names.
    limit : int, optional
        About how many characters of its ``repr`` to keep.

    Returns
    -------
    str
        The ``repr``, or its first *limit* characters and its length; an
        integer too long for ``repr`` is named by its bit length.

    Examples
    --------
    >>> shown("x" * 10**7)[:12], len(shown("x" * 10**7)) < 100
    ("'xxxxxxxxxxx", True)
    """
    try:
        text = repr(v)
    except ValueError:  # an integer past the int-to-str limit
        return f"an integer of {int(v).bit_length()} bits" if isinstance(v, int) else type(v).__name__
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text)} characters)"
