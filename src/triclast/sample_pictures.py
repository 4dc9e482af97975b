"""The two pictures of ``triclast init``: the solid array and the loose sample (the paper's figures 1 and 2).

They are drawn on a :class:`matplotlib.figure.Figure` with the Agg
canvas, never through :mod:`matplotlib.pyplot`: pyplot's figure manager
is of no use to a file.  Each picture is one
:class:`~matplotlib.collections.PolyCollection` (:func:`triclast.plot.draw_sample`),
drawn once for all its files, its crop measured once (``triclast.plot.render_all``).
The same state gives the same PNG bytes.

A short run's pictures cost more than its iterations: importing
matplotlib's figure machinery alone is about half the default scene's
whole process (docs/performance.md).  :class:`Painter` takes that off
the run's way: a child forked as the run starts (``triclast init`` forks
it before it imports numpy, the state or the engine) imports numpy and
matplotlib, draws figure 1 of the solid array the parent hands it while
the parent iterates, then draws figure 2 of the state the parent hands
it at the end, and gives both back as bytes; the parent writes them,
through the same writer as every other file.  The parent hands over
each state's float triangles as the picture draws them
(:func:`triclast.plot.sheet_polygons`, computed in the run), so the
painter never imports the state's modules (nor rtree); only a state no
sheet holds goes over as its rows, to be drawn afresh.

The painter's run loop (the child's side)::

    ignore SIGINT (Ctrl-C reaches the whole process group: the parent decides), stop on SIGTERM
        (both held from the fork until these handlers are set: the caller's must never run here)
    import numpy (OpenBLAS on one thread), matplotlib and the picture code
    read the solid array's triangles from the parent (end of file: the run ended before it; exit)
    draw figure 1 of them, every format, into memory
    make figure 2 ready: its axes, labels, title and crop (plot.SampleSheet)
    read the final state's triangles from the parent (end of file: the run ended without one; exit)
    draw figure 2 of them, every format, into memory
    send ("ok", files) or ("error", one line) to the parent; exit
"""

from __future__ import annotations

import importlib
import os
import pickle
import signal
import struct
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Literal, NamedTuple, cast

from triclast.errors import PictureError, TriclastError

if TYPE_CHECKING:
    import matplotlib.axes
    import numpy as np
    import numpy.typing as npt

    from triclast import plot
    from triclast.state import State

__all__ = ["draw", "solid_array", "loose_sample", "solid_array_files", "loose_sample_files", "loose_sample_sheet",
           "new_axes", "file_formats", "Painter", "NAMES", "SOLID_TITLE", "LOOSE_TITLE", "STOP_GRACE"]

#: the two pictures' file names, without the suffix
NAMES = ("fig01_solid_array", "fig02_loose_sample")
#: figure 1's title
SOLID_TITLE = "Solid array"
#: figure 2's title
LOOSE_TITLE = "Loose sample"


def new_axes(figsize: tuple[float, float] = (6, 6)) -> matplotlib.axes.Axes:
    """The one axes of a new figure on an Agg canvas, without pyplot (nothing to close afterwards).

    Parameters
    ----------
    figsize : (float, float)
        The figure's width and height, inches.

    Returns
    -------
    matplotlib.axes.Axes
        Its axes, on a :class:`matplotlib.figure.Figure` with an Agg canvas
        whose PNGs are greyscale when every pixel is grey (:func:`triclast.plot.grey_canvas`).

    Examples
    --------
    >>> type(new_axes().figure.canvas).__name__
    'GreyPNGCanvas'
    """
    from matplotlib.figure import Figure

    from triclast import plot

    fig = Figure(figsize=figsize)
    plot.grey_canvas(fig)  # the pictures are grey: 8-bit greyscale PNGs, the same pixels as RGBA in a third of the bytes
    return fig.add_subplot()


def solid_array_files(solid: State, formats: Sequence[str], sheet: plot.SampleSheet | None = None) -> list[bytes]:
    """Figure 1, the solid array, drawn once, as the bytes of one file per format.

    Parameters
    ----------
    solid : State
        The solid array (R5).
    formats : sequence of str
        ``"png"``, ``"svg"``: the files' formats.
    sheet : triclast.plot.SampleSheet, optional
        An empty sheet of the solid array's size, titled :data:`SOLID_TITLE`:
        the same bytes, drawn on it (and the sheet emptied again, for figure
        2: :meth:`triclast.plot.SampleSheet.again`); a state the sheet cannot
        hold is drawn afresh.

    Returns
    -------
    list of bytes
        One file's contents per format, in their order.

    Examples
    --------
    >>> from triclast.state import State
    >>> png, = solid_array_files(State.solid(2, 2), ["png"])
    >>> png[1:4]
    b'PNG'
    """
    return _solid_files(_picture_of(solid, sheet is not None), formats, sheet)


def _solid_files(solid: _Picture, formats: Sequence[str], sheet: plot.SampleSheet | None) -> list[bytes]:
    data = _files(solid, formats, SOLID_TITLE, f"Fig. 1 - Solid array of {solid.triangles} triangles.", sheet)
    if sheet is not None and sheet.filled:
        sheet.again()  # emptied for figure 2
    return data


def _both_sheet(width: int, height: int) -> plot.SampleSheet:
    # one sheet for both pictures (figure 1 first): the axes, ticks and labels are made once
    from triclast import plot

    return plot.SampleSheet(width, height, ax=new_axes(), title=SOLID_TITLE)


def loose_sample_sheet(width: int, height: int) -> plot.SampleSheet:
    """Figure 2 made ready before the sample is known: a :class:`triclast.plot.SampleSheet` of W x H.

    Parameters
    ----------
    width, height : int
        W and H of the scene.

    Returns
    -------
    triclast.plot.SampleSheet
        For :func:`loose_sample_files`.

    Examples
    --------
    >>> sheet = loose_sample_sheet(4, 3)
    >>> sheet.ax.get_title(), [float(x) for x in sheet.ax.get_xlim()]
    ('Loose sample', [0.0, 4.0])
    """
    from triclast import plot

    return plot.SampleSheet(width, height, ax=new_axes(), title=LOOSE_TITLE)


def loose_sample_files(state: State, formats: Sequence[str], sheet: plot.SampleSheet | None = None) -> list[bytes]:
    """Figure 2, the loose sample after the initialisation, drawn once, as the bytes of one file per format.

    Parameters
    ----------
    state : State
        The sample after the initialisation (R12).
    formats : sequence of str
        ``"png"``, ``"svg"``: the files' formats.
    sheet : triclast.plot.SampleSheet, optional
        The picture made ready before (:func:`loose_sample_sheet`): the
        same bytes, sooner; a state the sheet cannot hold is drawn afresh.

    Returns
    -------
    list of bytes
        One file's contents per format, in their order.

    Examples
    --------
    >>> from triclast.state import State
    >>> png, svg = loose_sample_files(State.solid(2, 2), ["png", "svg"])
    >>> svg.rstrip().endswith(b"</svg>")
    True
    """
    return _loose_files(_picture_of(state, sheet is not None), formats, sheet)


def _loose_files(sample: _Picture, formats: Sequence[str], sheet: plot.SampleSheet | None) -> list[bytes]:
    return _files(sample, formats, LOOSE_TITLE, f"Fig. 2 - Generation of 'initial' sample ({sample.triangles} triangles).",
                  sheet)


class _Picture(NamedTuple):
    """What figure 1 or 2 draws of a state: its size, its number of triangles and its float triangles.

    ``polys`` is :func:`triclast.plot.sheet_polygons`' answer (None: a
    state no sheet holds, drawn afresh by draw_sample); ``state`` is the
    state itself, None in the painter, which is handed the triangles alone
    (and the state's rows only where polys is None).
    """

    width: int
    height: int
    triangles: int
    polys: list[npt.NDArray[np.float64]] | None
    state: State | None


def _picture_of(state: State, on_sheet: bool = True) -> _Picture:
    # the float triangles are computed only for a sheet (draw_sample computes its own)
    from triclast import plot

    return _Picture(state.W, state.H, len(state), plot.sheet_polygons(state) if on_sheet else None, state)


def _files(picture: _Picture, formats: Sequence[str], title: str, caption: str,
           sheet: plot.SampleSheet | None) -> list[bytes]:
    if not formats:
        return []
    from triclast import plot

    if sheet is not None and sheet.ax.get_title() == title and sheet.fill_polygons(picture.width, picture.height,
                                                                                    picture.polys):
        return sheet.render(formats, caption)
    if picture.state is not None:
        return _afresh(picture.state, formats, title, caption)
    # the painter's picture of triangles alone (it is handed the state's rows where no sheet holds them), on a sheet
    # the picture has to itself: the bytes draw_sample gives
    sheet = plot.SampleSheet(picture.width, picture.height, ax=new_axes(), title=title)
    sheet.fill_polygons(picture.width, picture.height, picture.polys)
    return sheet.render(formats, caption)


def _afresh(state: State, formats: Sequence[str], title: str, caption: str) -> list[bytes]:
    from triclast import plot

    ax = plot.draw_sample(state, ax=new_axes(), color_by=None, title=title)
    return plot.render_all(ax, list(formats), caption=caption, caption_in=None)


def _write(paths: Sequence[Path], data: Sequence[bytes]) -> None:
    from triclast.io import write_atomic

    for path, body in zip(paths, data):
        write_atomic(path, body)


def file_formats(svg: bool = False) -> list[str]:
    """The formats of each of ``triclast init``'s pictures: PNG, and SVG too with ``--svg``.

    Parameters
    ----------
    svg : bool
        Whether SVG files are asked for.

    Returns
    -------
    list of str
        The formats, PNG first.

    Examples
    --------
    >>> file_formats(), file_formats(svg=True)
    (['png'], ['png', 'svg'])
    """
    return ["png", "svg"] if svg else ["png"]


def _formats(paths: Sequence[Path]) -> list[str]:
    return [Path(p).suffix.lstrip(".").lower() or "png" for p in paths]


def solid_array(solid: State, paths: Sequence[Path]) -> None:
    """Figure 1, the solid array, into *paths* (PNG or SVG by suffix), drawn once.

    Parameters
    ----------
    solid : State
        The solid array (R5).
    paths : sequence of pathlib.Path
        The files, each in the format of its suffix; none, nothing is drawn.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> from triclast.state import State
    >>> d = Path(tempfile.mkdtemp())
    >>> solid_array(State.solid(2, 2), [d / "fig01.png", d / "fig01.svg"])
    >>> sorted(p.name for p in d.iterdir())
    ['fig01.png', 'fig01.svg']
    """
    _write(paths, solid_array_files(solid, _formats(paths)))


def loose_sample(state: State, paths: Sequence[Path]) -> None:
    """Figure 2, the loose sample after the initialisation, into *paths*, drawn once.

    Parameters
    ----------
    state : State
        The sample after the initialisation (R12).
    paths : sequence of pathlib.Path
        The files, each in the format of its suffix; none, nothing is drawn.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> from triclast.state import State
    >>> d = Path(tempfile.mkdtemp())
    >>> loose_sample(State.solid(2, 2), [d / "fig02.png"])
    >>> [p.name for p in d.iterdir()]
    ['fig02.png']
    """
    _write(paths, loose_sample_files(state, _formats(paths)))


def draw(solid: State, state: State, fig01: Sequence[Path], fig02: Sequence[Path]) -> None:
    """Both pictures of a run: figure 1 of *solid* into *fig01*, figure 2 of *state* into *fig02*.

    Parameters
    ----------
    solid, state : State
        The solid array and the loose sample.
    fig01, fig02 : sequence of pathlib.Path
        The files of each picture (PNG, SVG by suffix).

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> from triclast.state import State
    >>> d = Path(tempfile.mkdtemp())
    >>> draw(State.solid(2, 2), State.solid(2, 2), [d / "a.png"], [d / "b.png"])
    >>> sorted(p.name for p in d.iterdir())
    ['a.png', 'b.png']
    """
    solid_array(solid, fig01)
    loose_sample(state, fig02)


def _can_fork() -> bool:
    """True where a fork is safe: ``os.fork`` exists and this process runs no other Python thread.

    A thread's locks (a logging handler's, a buffered file's) would be held
    for ever in the child; a library's native threads that register fork
    handlers (OpenBLAS stops its own before a fork) are theirs to look after.
    """
    import threading

    return hasattr(os, "fork") and threading.active_count() == 1


#: what drawing the pictures imports: the painter, forked before the run imports anything of its own, imports it
#: while the run imports numpy, the state and the engine; it never needs the state's modules (_message)
_DRAWING = ("numpy", "matplotlib.figure", "matplotlib.backends.backend_agg", "matplotlib.collections", "triclast.plot")

#: the signals held across the painter's fork, until the child has its own handlers
_HELD = {signal.SIGINT, signal.SIGTERM}

#: seconds a painter asked to stop (SIGTERM) is given before it is killed (SIGKILL)
STOP_GRACE = 2.0


class _PaintingStopped(BaseException):
    """The parent asked the painter to stop (SIGTERM): raised in the child, so that ``finally`` blocks run."""


def _stop_painting(signum: int, frame: object) -> None:  # pragma: no cover - runs in the forked child
    raise _PaintingStopped


#: the length of a message between the parent and the painter (``_send``): 8 bytes, big-endian
_LENGTH = struct.Struct(">Q")


def _send(fd: int, obj: object) -> None:
    # one message: its length, then its pickle
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    _write_all(fd, _LENGTH.pack(len(data)) + data)


def _read_exactly(fd: int, n: int) -> bytes | None:
    chunks: list[bytes] = []
    while n:
        chunk = os.read(fd, min(n, 1 << 20))
        if not chunk:
            return None
        chunks.append(chunk)
        n -= len(chunk)
    return b"".join(chunks)


def _receive(fd: int) -> object | None:
    # the next message; None at the end of the pipe (the sender closed it, or ended, before a whole message)
    head = _read_exactly(fd, _LENGTH.size)
    if head is None:
        return None
    body = _read_exactly(fd, _LENGTH.unpack(head)[0])
    return None if body is None else pickle.loads(body)


def _read_all(fd: int) -> bytes:
    chunks: list[bytes] = []
    while True:
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


#: a state as it goes through the pipe: W, H, the scale and every triangle (id, generation, integer corners)
_Rows = tuple[int, int, int, list[tuple[int, int, tuple[int, ...]]]]
#: a picture as it goes through the pipe (_Picture): W, H, the number of triangles, and either the float triangles a
#: sheet draws, as one (n, 3, 2) array, or (where no sheet holds them) the state's rows
_Message = tuple[int, int, int, "npt.NDArray[np.float64] | None", "_Rows | None"]


def _message(picture: _Picture) -> _Message:
    # the painter gets the triangles as the picture draws them, computed here: it never imports the state's modules
    import numpy as np

    if picture.polys is not None:
        return picture.width, picture.height, picture.triangles, np.array(picture.polys), None
    assert picture.state is not None  # a picture made here (_picture_of) holds its state
    return picture.width, picture.height, picture.triangles, None, _state_rows(picture.state)


def _taken(message: _Message) -> _Picture:
    # the painter's side of _message: the triangles alone, or the state rebuilt (then the state's modules imported)
    width, height, triangles, polys, rows = message
    if polys is not None:
        return _Picture(width, height, triangles, list(polys), None)
    assert rows is not None  # _message sends one or the other
    return _Picture(width, height, triangles, None, _state_from_rows(rows))


def _state_rows(state: State) -> _Rows:
    # what figure 2 draws of a state: its size, its scale, and every triangle (id, generation, integer corners)
    # in the state's own order (which is the order of their ids: an id is never reused)
    return state.W, state.H, state.scale, [(t.id, t.r, tuple(t.c)) for t in state]


def _state_from_rows(rows: _Rows) -> State:
    from triclast.kernel.triangle import Coords
    from triclast.state import State

    width, height, scale, tris = rows
    state = State(width, height, scale=scale)
    for tid, r, c in tris:
        state.add(cast(Coords, c), r, tid=tid)  # what State.exact() does: the generation known, ids ascending
    return state


def _one_line(exc: BaseException) -> str:
    if isinstance(exc, TriclastError):
        return str(exc)
    if isinstance(exc, MemoryError):
        return "out of memory"
    text = " ".join(str(exc).split())[:300]
    return f"{type(exc).__name__}: {text} (a bug in triclast or matplotlib: please report it)"


class Painter:
    """Painter(solid, formats, fork=None)

    The two pictures of a run, drawn beside it: a context manager.

    On entry, where a fork is possible (``os.fork`` exists and this
    process runs one thread) it forks a child that imports matplotlib and
    draws figure 1 of *solid* while the caller runs; :meth:`send` hands it
    the final state, and :meth:`files` waits for both pictures' bytes.  No
    fork (or ``fork=False``): :meth:`files` draws both here.  The files are
    the same bytes either way.  The child writes nothing: every file is
    written by the caller, so a painter stopped at any moment leaves no
    file behind; leaving the context (an error, Ctrl-C, SIGTERM) stops a
    child still drawing and waits for it (:meth:`stop`).

    A painter may be started before the solid array is known
    (``solid=None``, what ``triclast init`` does before it imports the
    engine): the child imports matplotlib meanwhile, and :meth:`begin`
    hands it the solid array later.

    Parameters
    ----------
    solid : State or None
        The solid array (figure 1); None: given later by :meth:`begin`.
    formats : sequence of str
        ``"png"``, ``"svg"``: the formats of each picture's files.
    fork : bool, optional
        Draw in a forked child (default: when a fork is possible).

    Examples
    --------
    >>> from triclast.state import State
    >>> with Painter(State.solid(2, 2), ["png"]) as painter:
    ...     painter.send(State.solid(2, 2))        # the run's state, once it has one
    ...     [name for name, _ in painter.files()]
    ['fig01_solid_array.png', 'fig02_loose_sample.png']

    Started first, the solid array given once it is known:

    >>> with Painter(None, ["png"]) as painter:
    ...     painter.begin(State.solid(2, 2))
    ...     painter.send(State.solid(2, 2))
    ...     len(painter.files())
    2
    """

    def __init__(self, solid: State | None, formats: Sequence[str], fork: bool | None = None) -> None:
        self.solid = solid
        self.formats = list(formats)
        self.fork = _can_fork() if fork is None else fork
        #: the child's process id while it runs
        self.pid: int | None = None
        self._to_child: int | None = None
        self._from_child: int | None = None
        self._state: State | None = None
        #: the versions of the libraries that drew the pictures in the child, once :meth:`files` has them
        #: (``{"matplotlib": ...}``): run.json names them, though this process never loads matplotlib
        self.versions: dict[str, str] = {}

    @property
    def names(self) -> list[str]:
        """The files' names, figure 1's first.

        Examples
        --------
        >>> from triclast.state import State
        >>> Painter(State.solid(2, 2), ["png", "svg"], fork=False).names
        ['fig01_solid_array.png', 'fig01_solid_array.svg', 'fig02_loose_sample.png', 'fig02_loose_sample.svg']
        """
        return [f"{name}.{f}" for name in NAMES for f in self.formats]

    def __enter__(self) -> Painter:
        if self.fork:
            self._start()
        return self

    def __exit__(self, etype: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> Literal[False]:
        self.stop()
        return False

    def _start(self) -> None:
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        # SIGINT and SIGTERM held across the fork: the child starts with the caller's handlers (a run's raise
        # KeyboardInterrupt), and one landing before the child has its own would take the child back into the
        # caller's code; held, it waits until the child's handlers are in place (_child lets it through)
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
        try:
            pid = os.fork()
        except OSError:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
            # no process to be had (a limit on processes, memory): the pictures are drawn here at the end
            for fd in (to_child_r, to_child_w, from_child_r, from_child_w):
                os.close(fd)
            self.fork = False
            return
        if pid == 0:  # pragma: no cover - the child's side (coverage sees the parent only)
            try:
                os.close(to_child_w)
                os.close(from_child_r)
                self._child(to_child_r, from_child_w, mask)
            finally:
                os._exit(1)  # never back into the caller's code: that is the parent's
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a signal held meanwhile reaches the caller now
        os.close(to_child_r)
        os.close(from_child_w)
        self.pid, self._to_child, self._from_child = pid, to_child_w, from_child_r
        if self.solid is not None:
            self._hand(self.solid)

    def _hand(self, state: State) -> None:
        # one state to the child (the solid array, then the run's last); a child that has ended reads none
        assert self._to_child is not None  # open until the last state is handed over
        try:
            _send(self._to_child, _message(_picture_of(state)))
        except BrokenPipeError:
            pass  # the child has ended: files() reads why

    def begin(self, solid: State) -> None:
        """Hand over the solid array (figure 1's) to a painter started without it: the child draws it at once.

        Parameters
        ----------
        solid : State
            The solid array (R5).

        Raises
        ------
        ValueError
            The painter has its solid array already.

        Examples
        --------
        >>> from triclast.state import State
        >>> with Painter(None, ["png"], fork=False) as painter:
        ...     painter.begin(State.solid(2, 2)); painter.send(State.solid(2, 2))
        ...     [name for name, _ in painter.files()][0]
        'fig01_solid_array.png'
        """
        if self.solid is not None:
            raise ValueError("Painter.begin: the painter has its solid array already")
        self.solid = solid
        if self._to_child is not None:
            self._hand(solid)

    def _first(self, solid: _Picture) -> tuple[list[bytes], plot.SampleSheet | None]:
        # figure 1's files, and the sheet it was drawn on made ready for figure 2 (title, crop)
        if not self.formats:
            return [], None
        sheet = _both_sheet(solid.width, solid.height)
        first = _solid_files(solid, self.formats, sheet)
        sheet.again(LOOSE_TITLE)
        return first, sheet

    def _child(self, inbox: int, outbox: int, mask: Iterable[int]) -> None:  # pragma: no cover - runs in the forked child
        try:
            # Ctrl-C reaches the whole foreground process group: the parent decides what it stops, and ends this
            # process itself with SIGTERM, which raises here: matplotlib's own clean-up runs on the way out (the
            # lock file beside the font cache it writes on a machine's first import, which a SIGKILL would leave)
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            signal.signal(signal.SIGTERM, _stop_painting)
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # held since the fork (_start): a SIGTERM lands here
            # the imports first: they run while the parent imports numpy, the state and the engine and validates the
            # options.  The painter does no linear algebra: OpenBLAS, which numpy loads, starts no threads for it
            os.environ["OPENBLAS_NUM_THREADS"] = "1"
            for module in _DRAWING:
                importlib.import_module(module)
            solid = _receive(inbox)
            if solid is None:
                os._exit(0)  # the run ended before it had a solid array (an option refused): nothing to draw
            first, sheet = self._first(_taken(cast(_Message, solid)))
            last = _receive(inbox)
            if last is None:
                os._exit(0)  # the run ended without a sample: nothing more to draw
            second = _loose_files(_taken(cast(_Message, last)), self.formats, sheet)
            import matplotlib

            answer = pickle.dumps(("ok", (first + second, matplotlib.__version__)), protocol=pickle.HIGHEST_PROTOCOL)
        except _PaintingStopped:
            os._exit(0)  # the parent stopped the run: it reads no answer
        except BaseException as exc:  # whatever it is, the parent reports it in one line
            answer = pickle.dumps(("error", _one_line(exc)))
        try:
            _write_all(outbox, answer)
        finally:
            os._exit(0)

    def send(self, state: State) -> None:
        """Hand over the run's final state (exact integers), figure 2's: the child starts drawing it at once.

        Parameters
        ----------
        state : State
            The loose sample, exact (:meth:`triclast.state.State.exact`).

        Examples
        --------
        >>> from triclast.state import State
        >>> with Painter(State.solid(2, 2), [], fork=False) as painter:   # no format: nothing to draw, at once
        ...     painter.send(State.solid(2, 1))
        ...     painter.files()                                          # without send, a PictureError
        []
        """
        if self._to_child is None:
            self._state = state
            return
        try:
            self._hand(state)
        finally:
            fd, self._to_child = self._to_child, None
            os.close(fd)

    def files(self) -> list[tuple[str, bytes]]:
        """Both pictures, every format: (file name, bytes), figure 1's first; waits for the child.

        Returns
        -------
        list of (str, bytes)
            Each file's name (:attr:`names`) and bytes.

        Raises
        ------
        PictureError
            The child failed or was killed, or no state was sent: one line saying why.

        Examples
        --------
        >>> from triclast.state import State
        >>> with Painter(State.solid(2, 2), ["png"], fork=False) as painter:
        ...     painter.files()
        Traceback (most recent call last):
        ...
        triclast.errors.PictureError: the pictures were asked for before the run's state was given (Painter.send)
        """
        if self.pid is None:
            if self._state is None or self.solid is None:
                raise PictureError("the pictures were asked for before the run's state was given (Painter.send)")
            first, sheet = self._first(_picture_of(self.solid))
            return list(zip(self.names, first + loose_sample_files(self._state, self.formats, sheet=sheet)))
        assert self._from_child is not None  # open while the child runs
        answer = _read_all(self._from_child)
        status = self._reap()
        what = " and ".join(self.names)
        if not answer:
            how = (f"was killed by signal {-status}" if status < 0 else f"ended with status {status}")
            raise PictureError(f"{what} could not be drawn: the picture process {how}; "
                               "run again, or with --no-pictures")
        kind, body = pickle.loads(answer)
        if kind != "ok":
            raise PictureError(f"{what} could not be drawn: {body}; run again with --no-pictures to skip them")
        data, self.versions["matplotlib"] = body
        return list(zip(self.names, data))

    def _reap(self) -> int:
        # the child's exit status (negative: the signal that killed it), its pipes closed; the pid is forgotten
        # only once the child is reaped, so that a Ctrl-C landing in the wait still has stop() kill it
        for name in ("_from_child", "_to_child"):
            fd = getattr(self, name)
            if fd is not None:
                setattr(self, name, None)
                os.close(fd)
        if self.pid is None:
            return 0
        try:
            _, status = os.waitpid(self.pid, 0)
        except ChildProcessError:  # reaped by someone else (a SIGCHLD handler of the caller's)
            status = 0
        self.pid = None
        return os.waitstatus_to_exitcode(status)

    def stop(self) -> None:
        """End a child still drawing (an interrupted or failed run) and wait for it; nothing if none runs.

        The child is sent SIGTERM, which raises in it, so that the clean-up
        of what it is in the middle of runs (matplotlib's lock beside the
        font cache it writes on a machine's first import); one still alive
        :data:`STOP_GRACE` seconds later is killed.

        Examples
        --------
        >>> from triclast.state import State
        >>> painter = Painter(State.solid(2, 2), ["png"], fork=False)
        >>> painter.stop(); painter.pid is None
        True
        """
        if self.pid is None:
            return
        pid = self.pid
        try:
            # it writes no file, but matplotlib may be writing its font cache: SIGTERM lets that clean up
            os.kill(pid, signal.SIGTERM)
            deadline = time.monotonic() + STOP_GRACE
            while os.waitpid(pid, os.WNOHANG) == (0, 0):
                if time.monotonic() > deadline:
                    os.kill(pid, signal.SIGKILL)  # stuck in a native call: nothing left to protect
                    break
                time.sleep(0.002)
            else:
                self.pid = None  # reaped above
        except (ProcessLookupError, ChildProcessError):
            self.pid = None  # gone already, or reaped by a SIGCHLD handler of the caller's
        self._reap()
