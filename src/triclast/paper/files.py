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

__all__ = ["write_csv", "save_figure", "write_curve", "FigureWriter", "Say", "Progress"]

#: where a stage's one-line messages go (``print``, or nothing)
Say: TypeAlias = Callable[[str], None]
#: a progress hook ``progress(stage, sim_or_model, info)`` (see :func:`triclast.paper.reproduce`): the stage's name,
#: then what it reports on (a Simulation, the implicit model, or None) and the stage's own information
Progress: TypeAlias = Callable[[str, object, object], None]


class FigureWriter(Protocol):
    """How a stage hands over figure *n*: ``fig(n, ax, name, caption, dpi=None)`` (``name.png`` with the caption, or closed)."""

    def __call__(self, n: int | str, ax: matplotlib.axes.Axes, name: str, caption: str, dpi: int | None = None) -> None: ...


def write_csv(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[object]]) -> None:
    write_atomic(path, "\n".join([",".join(header)] + [",".join(str(v) for v in r) for r in rows]) + "\n")


def save_figure(folder: RunFolder, ax: matplotlib.axes.Axes, name: str, caption: str, svg: bool, dpi: int | None = None) -> None:
    """``name.png`` in *folder* (and ``name.svg`` with *svg*), the caption under the picture.

    *dpi*: the PNG's resolution (default 150; figure 8, whose smallest
    fragments have legs of a few hundredths of d0, asks for 300).
    """
    from triclast import plot

    png_caption: str | None = caption
    if svg:
        plot.save(ax, folder.file(f"{name}.svg"), caption=caption, close=False)
        png_caption = None  # already on the figure
    plot.save(ax, folder.file(f"{name}.png"), caption=png_caption, dpi=dpi or 150)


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
