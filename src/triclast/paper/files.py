"""Small writers shared by the stages of the paper reproduction (tables, figures, exact numbers as text)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, TypeAlias

from triclast.golden.format import frac
from triclast.io import write_atomic
from triclast.runfolder import RunFolder

if TYPE_CHECKING:
    # matplotlib is imported only when a figure is drawn: signatures that name its types spell them out in full
    import matplotlib.axes

__all__ = ["write_csv", "save_figure", "figure_files", "write_curve", "FigureWriter", "Say", "Progress", "DPI"]

#: where a stage's one-line messages go (``print``, or nothing)
Say: TypeAlias = Callable[[str], None]
#: a progress hook ``progress(stage, sim_or_model, info)`` (see :func:`triclast.paper.reproduce`): the stage's name,
#: then what it reports on (a Simulation, the implicit model, or None) and the stage's own information
Progress: TypeAlias = Callable[[str, object, object], None]


class FigureWriter(Protocol):
    """How a stage hands over figure *n*: ``fig(n, ax, name, caption, dpi=None)`` (``name.png`` and ``name.pdf``, or closed).

    The caption goes to report.md, beside the picture (in it only with
    ``--png-captions``).  A structural type (:class:`typing.Protocol`):
    the driver's writer saves the figure (:func:`save_figure`); any callable
    of this signature will do (one that only collects the figures, say).

    Parameters
    ----------
    *args, **kwargs
        Not taken: a protocol is not instantiated.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> drawn = {}
    >>> def collect(n, ax, name, caption, dpi=None):
    ...     drawn[n] = (name, caption)
    ...     plt.close(ax.figure)
    >>> writer: FigureWriter = collect
    >>> writer(3, plt.subplots()[1], "fig03_directions", "Fig. 3 - The fall directions.")
    >>> drawn
    {3: ('fig03_directions', 'Fig. 3 - The fall directions.')}
    """

    def __call__(self, n: int | str, ax: matplotlib.axes.Axes, name: str, caption: str, dpi: int | None = None) -> None: ...


#: the PNGs' resolution: what journals ask of a raster figure
DPI = 300


def figure_files(name: str, svg: bool) -> list[str]:
    """The files of figure *name*: ``name.pdf`` (vector), ``name.png`` and, with *svg*, ``name.svg``.

    Parameters
    ----------
    name : str
        The figure's file stem (``fig03_directions``).
    svg : bool
        Also an SVG.

    Returns
    -------
    list of str
        The file names, in the order they are written.

    Examples
    --------
    >>> figure_files("fig03_directions", svg=True)
    ['fig03_directions.pdf', 'fig03_directions.svg', 'fig03_directions.png']
    """
    return [f"{name}.pdf"] + ([f"{name}.svg"] if svg else []) + [f"{name}.png"]


def write_csv(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[object]]) -> None:
    """A CSV file of *header* and *rows*, written atomically (each value as ``str`` gives it; no quoting).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    header : sequence of str
        The column names.
    rows : iterable of sequence
        The rows, one value a column.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_csv(Path(d) / "t.csv", ["level", "stress"], [[1, 0.5], [2, 0.75]])
    ...     print((Path(d) / "t.csv").read_text(), end="")
    level,stress
    1,0.5
    2,0.75
    """
    write_atomic(path, "\n".join([",".join(header)] + [",".join(str(v) for v in r) for r in rows]) + "\n")


def save_figure(folder: RunFolder, ax: matplotlib.axes.Axes, name: str, caption: str, svg: bool, dpi: int | None = None,
                png_caption: bool = False) -> None:
    """Figure *name* in *folder*: ``name.pdf`` (and ``name.svg`` with *svg*) beside ``name.png`` at 300 dpi.

    *caption* is burnt into the PNG only with *png_caption* (a picture
    that must stand alone): report.md holds every caption, and a journal
    sets its own under a vector figure.

    Parameters
    ----------
    folder : triclast.runfolder.RunFolder
        The open run folder (the files are registered as its own).
    ax : matplotlib.axes.Axes
        An axes of the figure.
    name : str
        The file stem.
    caption : str
        The figure's caption.
    svg : bool
        Also an SVG.
    dpi : int or None
        The PNG's resolution; None: :data:`DPI`.
    png_caption : bool
        Burn the caption into the PNG.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> from triclast.plot import axes
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "run", command="paper") as rf:
    ...         ax = axes(None, (2, 2))
    ...         _ = ax.plot([0, 1], [1, 0])
    ...         save_figure(rf, ax, "fig00_line", "A line.", svg=False, dpi=50)
    ...     names = sorted(p.name for p in rf.path.iterdir())
    >>> names
    ['fig00_line.pdf', 'fig00_line.png', 'run.json']
    """
    from triclast import plot

    plot.save_all(ax, [folder.file(f) for f in figure_files(name, svg)], caption=caption if png_caption else None,
                  dpi=dpi or DPI)


def write_curve(folder: RunFolder, curve: Sequence[Mapping[str, Any]]) -> None:
    """compression.csv: one row per completed level, with the fractures by generation.

    Parameters
    ----------
    folder : triclast.runfolder.RunFolder
        The open run folder.
    curve : sequence of mapping
        The ramp's level points (R18): ``level``, ``pass``, ``stress``,
        ``void_ratio`` (exact), ``triangles``, ``fractures``, ``passes``
        and ``by_generation``.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> from fractions import Fraction
    >>> pt = {"level": 1, "pass": 3, "stress": 0.5, "void_ratio": Fraction(1, 3), "triangles": 9, "fractures": 1,
    ...       "passes": 2, "by_generation": {0: 1}}
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "run", command="paper") as rf:
    ...         write_curve(rf, [pt])
    ...     print((rf.path / "compression.csv").read_text(), end="")
    level,pass,stress,void_ratio,void_ratio_exact,triangles,fractures,passes,fractures_r0
    1,3,0.5,0.3333333333333333,1/3,9,1,2,1
    """
    gens = sorted({r for p in curve for r in p["by_generation"]})
    head = (["level", "pass", "stress", "void_ratio", "void_ratio_exact", "triangles", "fractures", "passes"]
            + [f"fractures_r{r}" for r in gens])
    rows: list[list[object]] = []
    for p in curve:
        rows.append([p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])), frac(p["void_ratio"]),
                     p["triangles"], p["fractures"], p["passes"]] + [p["by_generation"].get(r, 0) for r in gens])
    write_csv(folder.file("compression.csv"), head, rows)


def fmt_g(v: float | None, spec: str) -> str:
    """A number for a caption or a message; a run that stopped before its first pass has no stress yet.

    Parameters
    ----------
    v : float or None
        The number; None: not reached.
    spec : str
        Its format spec (``".4g"``).

    Returns
    -------
    str
        *v* formatted, or ``"not reached (no pass ran)"``.

    Examples
    --------
    >>> fmt_g(0.123456, ".3g"), fmt_g(None, ".3g")
    ('0.123', 'not reached (no pass ran)')
    """
    return "not reached (no pass ran)" if v is None else format(v, spec)
