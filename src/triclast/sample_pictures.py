"""The two pictures of ``triclast init``: the solid array and the loose sample (the paper's figures 1 and 2).

They are drawn on a :class:`matplotlib.figure.Figure` with the Agg
canvas, never through :mod:`matplotlib.pyplot`: pyplot's figure manager
is of no use to a file, and a short run's pictures are most of its cost
(importing matplotlib's figure machinery alone is about as long as the
default scene's 1000 iterations; docs/performance.md).  Each picture is one
:class:`~matplotlib.collections.PolyCollection` (:func:`triclast.plot.draw_sample`),
drawn once for all its files, its crop measured once (:func:`triclast.plot.save_all`).
The same state gives the same PNG bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import matplotlib.axes

    from triclast.state import State

__all__ = ["draw", "solid_array", "loose_sample", "new_axes"]


def new_axes(figsize: tuple[float, float] = (6, 6)) -> matplotlib.axes.Axes:
    """The one axes of a new figure on the Agg canvas, without pyplot (nothing to close afterwards).

    Examples
    --------
    >>> type(new_axes().figure.canvas).__name__
    'FigureCanvasAgg'
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig.add_subplot()


def solid_array(solid: State, paths: Sequence[Path]) -> None:
    """Figure 1, the solid array, into *paths* (PNG or SVG by suffix), drawn once.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.state import State
    >>> d = Path(tempfile.mkdtemp())
    >>> solid_array(State.solid(2, 2), [d / "fig01.png", d / "fig01.svg"])
    >>> sorted(p.name for p in d.iterdir())
    ['fig01.png', 'fig01.svg']
    """
    _picture(solid, paths, "Solid array", f"Fig. 1 - Solid array of {len(solid)} triangles.")


def loose_sample(state: State, paths: Sequence[Path]) -> None:
    """Figure 2, the loose sample after the initialisation, into *paths*, drawn once.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.state import State
    >>> d = Path(tempfile.mkdtemp())
    >>> loose_sample(State.solid(2, 2), [d / "fig02.png"])
    >>> [p.name for p in d.iterdir()]
    ['fig02.png']
    """
    _picture(state, paths, "Loose sample", f"Fig. 2 - Generation of 'initial' sample ({len(state)} triangles).")


def _picture(state: State, paths: Sequence[Path], title: str, caption: str) -> None:
    if not paths:
        return
    from triclast import plot

    ax = plot.draw_sample(state, ax=new_axes(), color_by=None, title=title)
    plot.save_all(ax, list(paths), caption=caption, caption_in=None)


def draw(solid: State, state: State, fig01: Sequence[Path], fig02: Sequence[Path]) -> None:
    """Both pictures of a run: figure 1 of *solid* into *fig01*, figure 2 of *state* into *fig02*.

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
