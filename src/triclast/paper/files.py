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
    ``--png-captions``).
    """

    def __call__(self, n: int | str, ax: matplotlib.axes.Axes, name: str, caption: str, dpi: int | None = None) -> None: ...


#: the PNGs' resolution: what journals ask of a raster figure
DPI = 300


def figure_files(name: str, svg: bool) -> list[str]:
    """The files of figure *name*: ``name.pdf`` (vector), ``name.png`` and, with *svg*, ``name.svg``.

    >>> figure_files("fig03_directions", svg=True)
    ['fig03_directions.pdf', 'fig03_directions.svg', 'fig03_directions.png']
    """
    return [f"{name}.pdf"] + ([f"{name}.svg"] if svg else []) + [f"{name}.png"]


def write_csv(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[object]]) -> None:
    write_atomic(path, "\n".join([",".join(header)] + [",".join(str(v) for v in r) for r in rows]) + "\n")


def save_figure(folder: RunFolder, ax: matplotlib.axes.Axes, name: str, caption: str, svg: bool, dpi: int | None = None,
                png_caption: bool = False) -> None:
    """Figure *name* in *folder*: ``name.pdf`` (and ``name.svg`` with *svg*) beside ``name.png`` at 300 dpi.

    *caption* is burnt into the PNG only with *png_caption* (a picture
    that must stand alone): report.md holds every caption, and a journal
    sets its own under a vector figure.
    """
    from triclast import plot

    plot.save_all(ax, [folder.file(f) for f in figure_files(name, svg)], caption=caption if png_caption else None,
                  dpi=dpi or DPI)


def write_curve(folder: RunFolder, curve: Sequence[Mapping[str, Any]]) -> None:
    """compression.csv: one row per completed level, with the fractures by generation."""
    gens = sorted({r for p in curve for r in p["by_generation"]})
    head = (["level", "pass", "stress", "void_ratio", "void_ratio_exact", "triangles", "fractures", "passes"]
            + [f"fractures_r{r}" for r in gens])
    rows: list[list[object]] = []
    for p in curve:
        rows.append([p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])), frac(p["void_ratio"]),
                     p["triangles"], p["fractures"], p["passes"]] + [p["by_generation"].get(r, 0) for r in gens])
    write_csv(folder.file("compression.csv"), head, rows)


def fmt_g(v: float | None, spec: str) -> str:
    """A number for a caption or a message; a run that stopped before its first pass has no stress yet."""
    return "not reached (no pass ran)" if v is None else format(v, spec)
