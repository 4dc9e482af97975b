"""Pictures.  Every function takes ``ax=`` (a new figure when None) and returns it.

The library never calls ``show`` or ``savefig``; :func:`save` is a helper
for the command line.  Coordinates are converted to float only here, for
drawing (a picture may round; the model never does).
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

import numpy as np

from triclast.errors import SceneError

if TYPE_CHECKING:
    # only for the type checker (matplotlib is imported when a picture is drawn); the names are spelled out in
    # full in the public signatures, so that the API reference links them without importing them
    import collections.abc
    import fractions
    import pathlib
    import typing

    import matplotlib.axes
    import matplotlib.cm
    import matplotlib.colorbar
    import matplotlib.colors
    import matplotlib.figure
    import matplotlib.legend
    import matplotlib.transforms
    import numpy.typing

    import triclast.state
    from triclast.state import State, Tri

__all__ = [
    "log_ticks",
    "subplots",
    "band_legend",
    "style",
    "generation_colors",
    "generation_colorbar",
    "draw_sample",
    "draw_directions",
    "draw_layer_profile",
    "draw_slices",
    "save",
    "save_all",
    "render_all",
    "file_format",
    "grey_canvas",
    "SampleSheet",
]

# ------------------------------------------------------------------ notation
# One symbol per quantity, in every picture (docs/paper.md, "Conventions of the figures"), as matplotlib mathtext:
# lengths in d0 (R1), stress as σ/σ0, e the void ratio and n the porosity (R13), r the generation, d the leg.

#: the unit of every length: the leg of an initial triangle (the side of an initial square), R1
LENGTH = r"$d_0$"
#: the horizontal coordinate, in d0
X_LABEL = r"$x/d_0$"
#: the height, in d0
Y_LABEL = r"$y/d_0$"
#: the macroscopic stress, in units of the Weibull law's σ0 (R16)
STRESS_LABEL = r"macroscopic stress $\sigma/\sigma_0$"
#: the void ratio (R13)
VOID_RATIO_LABEL = r"void ratio $e$ (void area / solid area)"
#: the porosity of a region (R13)
POROSITY_LABEL = r"porosity $n$ (void area / region area)"
#: a triangle's size: its leg (R1)
SIZE_LABEL = r"size $d/d_0$ (leg length)"
#: a triangle's generation and the leg it gives (R1)
GENERATION_LABEL = r"generation $r$ (leg $d = 2^{-r/2}\,d_0$)"
#: the load a triangle carries per unit macroscopic stress (the load paths, docs/model.md R25)
LOAD_LABEL = r"load per unit stress $L/\sigma$ ($d_0$)"
#: the face colour of a triangle that carries no load
NO_LOAD_COLOR = "0.93"

#: rcParams of the pictures triclast writes (:func:`style`): print sizes (8-point text on figures at most
#: 7.2 inches wide, a journal's double column) and mathtext in the text's font.  PDF fonts are left to the
#: user's matplotlibrc: matplotlib's default embeds them as Type 3; ``pdf.fonttype: 42`` (TrueType, which a
#: few journals' checkers ask for) costs a third of a second a figure, in subsetting the fonts.
STYLE: dict[str, typing.Any] = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "legend.fontsize": 7,
    "legend.title_fontsize": 7,
    "figure.titlesize": 8.5,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.minor.width": 0.4,
    "ytick.minor.width": 0.4,
    "lines.linewidth": 1.2,
    "lines.markersize": 3.5,
    "legend.framealpha": 0.9,
    "mathtext.fontset": "dejavusans",
    "savefig.dpi": 300,
}


def style() -> typing.ContextManager[None]:
    """The pictures' style (:data:`STYLE`) for the drawing done inside the ``with`` block.

    triclast's commands draw inside it; the drawing functions of this
    module keep the caller's own style when called outside it.

    Returns
    -------
    context manager
        ``matplotlib.rc_context(STYLE)``.

    Examples
    --------
    >>> import matplotlib
    >>> with style():
    ...     matplotlib.rcParams["font.size"]
    8.0
    """
    import matplotlib

    return matplotlib.rc_context(STYLE)  # type: ignore[arg-type]  # its stub asks for a dict of literal keys


#: the colour of generation 0, the unbroken initial triangles (a neutral grey: the fragments stand out)
GENERATION_0 = "0.84"


def generation_colors(top: int, cmap: str | None = None) -> tuple[matplotlib.colors.ListedColormap,
                                                                   matplotlib.colors.BoundaryNorm]:
    """One discrete colour for each generation 0 ... *top* (an integer quantity: no colour between two).

    Generation 0 is grey, generations 1 ... *top* are steps of
    ``viridis`` reversed (light to dark: the finer, the darker, so the
    smallest fragments show against the white voids).

    Parameters
    ----------
    top : int
        The highest generation to colour (>= 0).
    cmap : str, optional
        A matplotlib colormap to take every generation's colour from
        instead (sampled at ``top + 1`` evenly spaced steps).

    Returns
    -------
    tuple of (matplotlib.colors.ListedColormap, matplotlib.colors.BoundaryNorm)
        The colours and the norm that sends generation r to the r-th.

    Examples
    --------
    >>> cmap, norm = generation_colors(3)
    >>> cmap.N, [int(norm(r)) for r in (0, 1, 2, 3)]
    (4, [0, 1, 2, 3])
    """
    import matplotlib
    from matplotlib.colors import BoundaryNorm, ListedColormap, to_rgba

    top = max(int(top), 0)
    if cmap is not None:
        cols = [matplotlib.colormaps[cmap](x) for x in np.linspace(0, 1, top + 1)]
    else:
        steps = matplotlib.colormaps["viridis_r"](np.linspace(0.0, 1.0, top)) if top else np.zeros((0, 4))
        cols = [to_rgba(GENERATION_0)] + [tuple(c) for c in steps]
    return ListedColormap(cols, name="triclast_generations"), BoundaryNorm(np.arange(-0.5, top + 1), top + 1)


def generation_colorbar(mappable: matplotlib.cm.ScalarMappable, ax: typing.Any, top: int,
                        **kw: typing.Any) -> matplotlib.colorbar.Colorbar:
    """A colour bar of whole generations 0 ... *top*: one block each, its number at its middle.

    Parameters
    ----------
    mappable : matplotlib.cm.ScalarMappable
        What was drawn with :func:`generation_colors`.
    ax : matplotlib Axes or list of Axes
        The axes the bar takes its room from.
    top : int
        The highest generation.
    **kw
        Passed on to ``Figure.colorbar`` (``shrink``, ``pad``, ...).

    Returns
    -------
    matplotlib.colorbar.Colorbar

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.state import State
    >>> ax = draw_sample(State.solid(2, 2), colorbar=True)
    >>> ax.figure.axes[-1].get_ylabel() == GENERATION_LABEL
    True
    """
    first = ax[0] if isinstance(ax, (list, tuple)) else ax
    kw.setdefault("label", GENERATION_LABEL)
    cb: matplotlib.colorbar.Colorbar = first.figure.colorbar(mappable, ax=ax, **kw)
    step = 1 + top // 16
    cb.set_ticks(range(0, top + 1, step))
    cb.ax.minorticks_off()
    return cb


def log_ticks(ax: matplotlib.axes.Axes, axis: str = "x") -> None:
    """Plain tick labels on a log axis (0.2, 0.5, 1, 2, ...), as many as its span needs (no 2x10^0 minor labels).

    Call it after drawing: the labelled steps follow the axis' span (1, 2,
    5 in each decade over 1.5 to three decades; 1, 2, 3, 5, 7 over less;
    every digit over less than half a decade, evenly spaced round numbers
    over less than 0.3 of one; the powers of ten alone over more than
    three), so that a short axis still has several labels.  Over more
    than five decades the labels are powers of ten in maths ($10^{6}$),
    never Python's ``1e+06``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes, drawn on (their limits set).
    axis : {"x", "y"}
        Which axis.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot(); _ = ax.semilogx([1, 3], [0, 1]); log_ticks(ax)
    >>> ax.xaxis.get_major_locator().tick_values(1, 3).tolist()[5:8]      # 1, 2, 3 over half a decade
    [1.0, 2.0, 3.0]
    >>> ax.xaxis.get_major_formatter()(2.0), ax.xaxis.get_major_formatter()(1e6)
    ('2', '$10^{6}$')
    """
    from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter

    a = ax.xaxis if axis == "x" else ax.yaxis
    lo, hi = ax.get_xlim() if axis == "x" else ax.get_ylim()
    span = math.log10(hi / lo) if lo > 0 and hi > lo else 1.0
    def label(v: float, _: object = None) -> str:
        # plain numbers, but never Python's "1e+06": over more than five decades every tick a power of ten in maths
        text = f"{v:g}"
        if v > 0 and (span > 5 or "e" in text):
            k = math.floor(math.log10(v) + 1e-9)
            mant = v / 10 ** k
            return f"$10^{{{k}}}$" if abs(mant - 1) < 1e-9 else f"${mant:g} \\times 10^{{{k}}}$"
        return text

    a.set_major_formatter(FuncFormatter(label))
    a.set_minor_formatter(NullFormatter())
    if span < 0.3:
        # a log axis this short is nearly linear: evenly spaced round numbers
        a.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
        return
    subs: tuple[float, ...]
    if span > 3:
        subs = (1.0,)
    elif span >= 1.5:
        subs = (1.0, 2.0, 5.0)
    elif span >= 0.5:
        subs = (1.0, 2.0, 3.0, 5.0, 7.0)
    else:
        subs = (1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)
    a.set_major_locator(LogLocator(base=10, subs=subs))


def axes(ax: matplotlib.axes.Axes | None, figsize: tuple[float, float] = (6, 6)) -> matplotlib.axes.Axes:
    """*ax*, or the axes of a new figure when None (what every drawing function starts with).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Axes to draw on.
    figsize : (float, float)
        The new figure's size, inches (when *ax* is None).

    Returns
    -------
    matplotlib.axes.Axes
        *ax* itself, or the one axes of a new :mod:`matplotlib.pyplot` figure.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> axes(ax) is ax
    True
    >>> new = axes(None, (3, 2)); new.figure.get_size_inches().tolist()
    [3.0, 2.0]
    >>> import matplotlib.pyplot as plt; plt.close(new.figure)
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    return ax


def subplots(nrows: int = 1, ncols: int = 1, **kw: typing.Any) -> tuple[matplotlib.figure.Figure, list[matplotlib.axes.Axes]]:
    """A new figure and its grid of axes, as a flat list typed as what it holds.

    ``matplotlib.pyplot.subplots`` returns its axes as an array typed ``Any``;
    this is the one place the figures of the package make a grid, so that the
    axes they draw on and return are typed.

    Parameters
    ----------
    nrows, ncols : int
        The grid's rows and columns.
    **kw
        Passed on to ``matplotlib.pyplot.subplots`` (``figsize``, ``sharex``,
        ``gridspec_kw``, ...); ``squeeze`` is always False.

    Returns
    -------
    tuple of (matplotlib.figure.Figure, list of matplotlib.axes.Axes)
        The figure and its axes, row by row.

    Examples
    --------
    >>> from triclast import plot
    >>> fig, (left, right) = plot.subplots(1, 2, figsize=(6, 3))
    >>> len(fig.axes), left is fig.axes[0]
    (2, True)
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    import matplotlib.pyplot as plt

    fig, grid = plt.subplots(nrows, ncols, squeeze=False, **kw)
    axes: list[matplotlib.axes.Axes] = [ax for row in grid for ax in row]
    return fig, axes


def band_legend(fig: matplotlib.figure.Figure,
                columns: collections.abc.Sequence[collections.abc.Sequence[tuple[typing.Any, typing.Any]]],
                keys_apart: bool = True, **kw: typing.Any) -> matplotlib.legend.Legend:
    """The legend of median lines over shaded 5-95 % bands: each series' band behind its line, and what the two are.

    A band drawn with ``fill_between`` has no legend entry of its own; here
    each series' entry shows its band with its line drawn over it, and two
    keys say what a line and a band are ("median of the seeds", "5-95 % of
    the seeds").  Each inner sequence of *columns* is a column of the
    legend, in order (matplotlib fills a legend a column at a time).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure the legend goes on (over its panels, crossing none).
    columns : sequence of sequence of (band, line)
        The series, column by column: the band (what ``fill_between``
        returned) and the median line (a ``Line2D`` with its label).
    keys_apart : bool
        The two keys in a column of their own (True), or closing the
        first columns, one each (False: for a legend too narrow for
        another column).
    **kw
        Passed on to ``Figure.legend``; by default ``loc="outside upper
        center"`` (room made by a constrained layout), no frame.

    Returns
    -------
    matplotlib.legend.Legend
        The legend.

    Examples
    --------
    >>> from triclast import plot
    >>> fig, (ax,) = plot.subplots(1, 1, layout="constrained")
    >>> band = ax.fill_between([1, 2], [0, 0], [1, 1], alpha=0.2, lw=0)
    >>> (line,) = ax.plot([1, 2], [0.5, 0.5], label="$m$ = 3 (n=8)")
    >>> legend = plot.band_legend(fig, [[(band, line)]])
    >>> [t.get_text() for t in legend.get_texts()]
    ['$m$ = 3 (n=8)', 'median of the seeds', '5-95 % of the seeds']
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    from matplotlib.legend_handler import HandlerTuple
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    cols: list[list[tuple[typing.Any, str]]] = [[((band, line), line.get_label()) for band, line in col] for col in columns]
    bands = [band for col in columns for band, _ in col]
    if not bands:
        raise ValueError("band_legend: no series to put in the legend")
    # the key's band as pale as the bands it stands for (but visible on its own)
    alpha = max(0.2, bands[0].get_alpha() or 0.0)
    keys = [(Line2D([], [], color="0.35", lw=1), "median of the seeds"),
            (Patch(facecolor="0.35", alpha=alpha, lw=0), "5-95 % of the seeds")]
    if keys_apart:
        cols.append(keys)
    else:
        for i, key in enumerate(keys):
            cols[min(i, len(cols) - 1)].append(key)
    entries = [e for col in cols for e in col]
    opts: dict[str, typing.Any] = {"loc": "outside upper center", "frameon": False, "ncols": len(cols),
                                   # a handle long enough for a dashed line to read as dashed
                                   "handlelength": 2.6}
    opts.update(kw)
    # ndivide=1: the line drawn over its band in one handle, not beside it
    return fig.legend([h for h, _ in entries], [t for _, t in entries], handler_map={tuple: HandlerTuple(ndivide=1)},
                      **opts)


def _polys(state: State, clip: bool = True) -> tuple[list[numpy.typing.NDArray[np.float64]], list[Tri]]:
    """Float vertex arrays of every triangle and the images that show in [0, W].

    Coordinates are rounded to float64 one by one (``n / 2**S``, correctly
    rounded at any scale: ``1.0 / 2**S`` overflows past S = 1023).  A
    triangle far smaller than float64's spacing at its position collapses
    to a point or a segment; :func:`draw_sample` marks those.
    """
    one = state.one
    w = state.W
    out: list[numpy.typing.NDArray[np.float64]] = []
    tris: list[Tri] = []
    for t in state:
        c = t.c
        try:
            xy = np.array([[c[0] / one, c[1] / one], [c[2] / one, c[3] / one], [c[4] / one, c[5] / one]], dtype=float)
        except OverflowError:
            from triclast.errors import PrecisionError

            raise PrecisionError(f"triangle {t.id} lies beyond float64's range (a coordinate of 2**1024 or more): "
                                 "it cannot be drawn") from None
        for k in (-1, 0, 1):
            shifted = xy + [k * w, 0.0]
            if k == 0 or (shifted[:, 0].max() > 0 and shifted[:, 0].min() < w):
                out.append(shifted)
                tris.append(t)
    return out, tris


def _flat(polys: list[numpy.typing.NDArray[np.float64]]) -> list[numpy.typing.NDArray[np.float64]]:
    # the triangles of no area in float64 where they lie (draw_sample shows them as dots)
    return [p for p in polys if abs((p[1, 0] - p[0, 0]) * (p[2, 1] - p[0, 1]) - (p[1, 1] - p[0, 1]) * (p[2, 0] - p[0, 0])) == 0]


#: what :func:`draw_sample` can shade the triangles by (None: plain grey)
COLOR_BY = ("generation", "size", "load", None)


#: the triangles' edges in :func:`draw_sample` (and :class:`SampleSheet`): their colour and width, points
EDGE_COLOR, EDGE_WIDTH = "k", 0.3


def draw_sample(state: triclast.state.State, ax: matplotlib.axes.Axes | None = None, color_by: str | None = "generation",
                cmap: str | None = None, edgecolor: str = EDGE_COLOR, linewidth: float = EDGE_WIDTH, frame: bool = True,
                labels: bool = False,
                highlight: collections.abc.Iterable[int] = (), title: str | None = None, colorbar: bool = False,
                subsample: collections.abc.Iterable[fractions.Fraction | float] | None = None,
                axis_labels: bool = True, top_generation: int | None = None,
                loads: collections.abc.Mapping[int, fractions.Fraction | float] | None = None,
                load_range: tuple[float, float] | None = None) -> matplotlib.axes.Axes:
    """Draw the sample in [0, W] x [0, H'] with the wrap-around images.

    Parameters
    ----------
    state : State
        The sample.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    color_by : {"generation", "size", "load", None}
        Shade by generation r, one colour each (:func:`generation_colors`),
        by leg size d (a log colour scale), or by the load each triangle
        carries (*loads*, a log colour scale; the triangles carrying none
        in pale grey, ``NO_LOAD_COLOR``); None draws plain grey.
    cmap : str, optional
        The colormap (default: :func:`generation_colors`' for generations,
        ``viridis`` for sizes).
    edgecolor : str
        The triangles' edge colour.
    linewidth : float
        Their edges' width, points.
    frame : bool
        Draw the domain [0, W] x [0, H] as a dashed frame.
    labels : bool
        Write each triangle's id at its centroid (small samples).
    highlight : iterable of int
        Ids drawn in red on top.
    title : str, optional
        The axes' title.
    colorbar : bool
        Add a colour bar for *color_by* (generation, size or load).
    subsample : (lo, hi), optional
        Mark the sub-sample [lo H, hi H] (fractions of H, R13) by two dashed
        lines and a label at the side.
    axis_labels : bool
        Label the axes x/d0 and y/d0 (lengths in units of d0, R1).
    top_generation : int, optional
        The highest generation the colours cover (default: the sample's
        own): panels of one figure given the same share one colour scale.
    loads : dict id -> number, optional
        With ``color_by="load"``: the load of every triangle per unit
        macroscopic stress (``LoadPaths.load``, in d0).
    load_range : (float, float), optional
        The colour scale's range of loads (default: the smallest positive
        and the largest of *loads*): panels given the same share one scale.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    triclast.errors.SceneError
        An unknown *color_by*, or ``"load"`` without *loads*.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.state import State
    >>> ax = draw_sample(State.solid(2, 2), top_generation=4)
    >>> ax.collections[0].norm.boundaries.tolist()
    [-0.5, 0.5, 1.5, 2.5, 3.5, 4.5]

    Plain grey, the ids written, one triangle highlighted, on a figure of one's own:

    >>> from matplotlib.figure import Figure
    >>> ax = draw_sample(State.solid(2, 1), ax=Figure().add_subplot(), color_by=None, labels=True, highlight=[0])
    >>> len(ax.collections), sorted(t.get_text() for t in ax.texts)
    (2, ['0', '1', '2', '3'])

    Coloured by load (the load paths of R25; a log scale, 0 in pale grey):

    >>> from triclast.effects.loads import LoadPaths
    >>> st = State.solid(2, 2); lp = LoadPaths(st); _ = lp.update()
    >>> lp.load[0] = 0                                  # as if nothing rested on triangle 0
    >>> ax = draw_sample(st, color_by="load", loads=lp.load, colorbar=True)
    >>> ax.collections[0].get_array().mask.tolist()[:2], ax.figure.axes[-1].get_ylabel() == LOAD_LABEL
    ([True, False], True)
    """
    from triclast.state import require_state

    require_state(state, "draw_sample")
    if color_by not in COLOR_BY:
        raise SceneError(f"draw_sample(color_by=...): color_by must be one of {', '.join(map(repr, COLOR_BY))}, got {color_by!r}"[:200])
    polys, tris = _polys(state)
    top = max(state.H, max((t.s[3] for t in state), default=0) / state.one)
    return _draw_polygons(axes(ax), state.W, state.H, top, polys, tris, color_by=color_by, cmap=cmap, edgecolor=edgecolor,
                          linewidth=linewidth, frame=frame, labels=labels, highlight=highlight, title=title,
                          colorbar=colorbar, subsample=subsample, axis_labels=axis_labels,
                          top_generation=top_generation, loads=loads, load_range=load_range)


def _draw_polygons(ax: matplotlib.axes.Axes, width: int, height: int, top: float,
                   polys: list[numpy.typing.NDArray[np.float64]], tris: list[Tri], *, color_by: str | None,
                   cmap: str | None, edgecolor: str, linewidth: float, frame: bool, labels: bool,
                   highlight: collections.abc.Iterable[int], title: str | None, colorbar: bool,
                   subsample: collections.abc.Iterable[fractions.Fraction | float] | None, axis_labels: bool,
                   top_generation: int | None, loads: collections.abc.Mapping[int, fractions.Fraction | float] | None,
                   load_range: tuple[float, float] | None) -> matplotlib.axes.Axes:
    # draw_sample from the float triangles (_polys) on: a SampleSheet, which knows no state, draws its empty picture here
    from matplotlib.collections import PolyCollection

    gtop = max((t.r for t in tris), default=0) if top_generation is None else top_generation
    if color_by == "generation":
        gens = np.array([t.r for t in tris], dtype=float)
        gcmap, norm = generation_colors(gtop, cmap)
        coll = PolyCollection(polys, array=gens, cmap=gcmap, norm=norm, edgecolors=edgecolor, linewidths=linewidth)
    elif color_by == "size":
        from matplotlib.colors import LogNorm

        sizes = 2.0 ** (-np.array([t.r for t in tris], dtype=float) / 2)
        coll = PolyCollection(polys, array=sizes, cmap=cmap or "viridis", norm=LogNorm(2.0 ** (-gtop / 2) / 1.5, 1.0),
                              edgecolors=edgecolor, linewidths=linewidth)
    elif color_by == "load":
        import matplotlib
        from matplotlib.colors import LogNorm

        if loads is None:
            raise SceneError("draw_sample(color_by='load') needs loads= (a dict id -> load per unit stress)")
        vals = np.array([float(loads.get(t.id, 0)) for t in tris], dtype=float)
        lo, hi = load_range if load_range is not None else (
            float(vals[vals > 0].min()) if (vals > 0).any() else 1.0, float(vals.max()) if (vals > 0).any() else 1.0)
        shown = np.ma.masked_less_equal(vals, 0)
        lcmap = matplotlib.colormaps[cmap or "viridis"].with_extremes(bad=NO_LOAD_COLOR)
        coll = PolyCollection(polys, array=shown, cmap=lcmap, norm=LogNorm(lo, hi if hi > lo else lo * 10),
                              edgecolors=edgecolor, linewidths=linewidth)
    else:
        coll = PolyCollection(polys, facecolors="0.75", edgecolors=edgecolor, linewidths=linewidth)
    ax.add_collection(coll)
    # fragments below float64's resolution where they lie have no area in the picture: dots, and say so
    flat = _flat(polys)
    if flat:
        pts = np.array([p.mean(axis=0) for p in flat])
        ax.plot(pts[:, 0], pts[:, 1], ".", color="tab:red", ms=4,
                label=f"{len(flat)} triangle{'s' * (len(flat) > 1)} too small for float64 here, drawn as dots")
        ax.legend(fontsize=7, loc="upper right")
    hl = set(highlight)
    if hl:
        sel = [p for p, t in zip(polys, tris) if t.id in hl]
        ax.add_collection(PolyCollection(sel, facecolors="tab:red", edgecolors="k", linewidths=linewidth * 2, alpha=0.8))
    if labels:
        for p, t in zip(polys, tris):
            cx, cy = p.mean(axis=0)
            if 0 <= cx <= width:
                ax.text(cx, cy, str(t.id), ha="center", va="center", fontsize=6)
    ax.set_xlim(0, width)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    if frame:
        ax.plot([0, width, width, 0, 0], [0, 0, height, height, 0], color="0.4", lw=0.6, ls="--")
    if colorbar and color_by == "generation":
        generation_colorbar(coll, ax, gtop, shrink=0.7)
    elif colorbar and color_by == "size":
        ax.figure.colorbar(coll, ax=ax, label=SIZE_LABEL, shrink=0.7)
    elif colorbar and color_by == "load":
        ax.figure.colorbar(coll, ax=ax, label=LOAD_LABEL, shrink=0.7)
    if subsample is not None:
        mark_subsample(ax, width, height, subsample)
    if axis_labels:
        ax.set_xlabel(X_LABEL)
        ax.set_ylabel(Y_LABEL)
    if title:
        ax.set_title(title)
    return ax


def sheet_polygons(state: triclast.state.State) -> list[numpy.typing.NDArray[np.float64]] | None:
    """The float triangles a plain grey picture of *state* draws (wrap-around images too), or None where it draws more.

    What :class:`SampleSheet` puts in (:meth:`SampleSheet.fill_polygons`):
    numpy and the state are all it needs, so that ``triclast init``
    computes it in the run and its painter draws without the state's
    modules.  None for a state :func:`draw_sample` draws otherwise: one
    reaching above H (a taller picture) or with a triangle too small for
    float64 where it lies (a dot, with a legend).

    Parameters
    ----------
    state : State
        The sample.

    Returns
    -------
    list of (3, 2) float arrays, or None
        One triangle's corners (in d0) per array, in draw_sample's order.

    Examples
    --------
    >>> from triclast.state import State
    >>> len(sheet_polygons(State.solid(2, 1)))        # 4 triangles, one of them also shown across the seam
    5
    >>> tall = State.solid(2, 1); _ = tall.add((0, 2, 1, 2, 0, 3))
    >>> sheet_polygons(tall) is None
    True
    """
    if max(state.H, max((t.s[3] for t in state), default=0) / state.one) != state.H:
        return None
    polys, _ = _polys(state)
    return None if _flat(polys) else polys


class SampleSheet:
    """SampleSheet(width, height, ax=None, title=None, dpi=300)

    A plain grey picture of a sample (:func:`draw_sample` with
    ``color_by=None``) made ready before its triangles are known: its axes,
    limits, frame, labels and title, and the crop of its files measured at
    *dpi*.  :meth:`fill` then puts a state's triangles in, and
    :meth:`render` draws the files: the same bytes as ``draw_sample`` and
    :func:`render_all` give from scratch, in about two thirds of the time
    (``triclast init``'s painter makes figure 2 ready while the run goes on).
    :meth:`again` empties it for another state of the same size, its
    title changed (``triclast init`` draws both its pictures on one sheet:
    the axes, ticks and labels are made once).

    Parameters
    ----------
    width, height : int
        W and H of the sample (R3, R12).
    ax : matplotlib Axes, optional
        The axes to draw on (default: a new figure's).
    title : str, optional
        The picture's title.
    dpi : int
        The resolution of its PNGs (and of the crop's measurement).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.state import State
    >>> sheet = SampleSheet(2, 2, title="Loose sample")
    >>> sheet.fill(State.solid(2, 2))
    True
    >>> sheet.render(["png"], caption="Fig. 2")[0][1:4]
    b'PNG'
    """

    def __init__(self, width: int, height: int, ax: matplotlib.axes.Axes | None = None, title: str | None = None,
                 dpi: int = 300) -> None:
        self.width, self.height, self.dpi = width, height, dpi
        # draw_sample's picture of an empty sample of W x H, without the state's modules: triclast init's painter
        # draws its pictures from the float triangles the run hands it (sheet_polygons) and never imports them
        self.ax = _draw_polygons(axes(ax), width, height, height, [], [], color_by=None, cmap=None,
                                 edgecolor=EDGE_COLOR, linewidth=EDGE_WIDTH, frame=True, labels=False, highlight=(),
                                 title=title, colorbar=False, subsample=None, axis_labels=True, top_generation=None,
                                 loads=None, load_range=None)
        fig = self.ax.figure
        fig.set_dpi(dpi)  # measured as render_all measures it; the figure stays at that resolution
        # Agg-based canvases have get_renderer (FigureCanvasBase does not declare it)
        self.extent = fig.get_tightbbox(fig.canvas.get_renderer())  # type: ignore[attr-defined]
        self.filled = False

    def fill(self, state: triclast.state.State) -> bool:
        """Put the triangles of *state* in; False (nothing done) when :func:`draw_sample` would draw more than them.

        That is a state of another size, one reaching above H (its picture
        is taller), or one with a triangle too small for float64 where it
        lies (drawn as a dot, with a legend): draw those with
        :func:`draw_sample`.

        Parameters
        ----------
        state : State
            The sample.

        Returns
        -------
        bool
            Whether the sheet now holds its triangles.

        Examples
        --------
        >>> import matplotlib; matplotlib.use("Agg")
        >>> from triclast.state import State
        >>> SampleSheet(2, 2).fill(State.solid(2, 2)), SampleSheet(2, 3).fill(State.solid(2, 2))
        (True, False)
        """
        if self.filled or (state.W, state.H) != (self.width, self.height):
            return False
        return self.fill_polygons(state.W, state.H, sheet_polygons(state))

    def fill_polygons(self, width: int, height: int,
                      polys: collections.abc.Sequence[numpy.typing.NDArray[np.float64]] | None) -> bool:
        """Put the float triangles :func:`sheet_polygons` gave of a W x H state in; False (nothing done) as :meth:`fill`.

        Parameters
        ----------
        width, height : int
            W and H of the state they are of.
        polys : sequence of (3, 2) float arrays, or None
            What :func:`sheet_polygons` gave (None: a state the sheet cannot hold).

        Returns
        -------
        bool
            Whether the sheet now holds them.

        Examples
        --------
        >>> import matplotlib; matplotlib.use("Agg")
        >>> from triclast.state import State
        >>> polys = sheet_polygons(State.solid(2, 2))
        >>> SampleSheet(2, 2).fill_polygons(2, 2, polys), SampleSheet(2, 2).fill_polygons(2, 2, None)
        (True, False)
        """
        if self.filled or polys is None or (width, height) != (self.width, self.height):
            return False
        from matplotlib.collections import PolyCollection

        # the one collection the sheet's empty picture made, its paths now the triangles': nothing else changes
        coll = self.ax.collections[0]
        assert isinstance(coll, PolyCollection)  # the empty picture's only collection
        coll.set_verts(list(polys))
        self.filled = True
        return True

    def render(self, formats: collections.abc.Sequence[str], caption: str | None = None) -> list[bytes]:
        """The picture's files, one per format (:func:`render_all`, the caption in each; the crop measured before).

        Parameters
        ----------
        formats : sequence of str
            ``"png"``, ``"svg"``, ``"pdf"``.
        caption : str, optional
            Text set under the picture.

        Returns
        -------
        list of bytes
            One file's contents per format, in their order.

        Examples
        --------
        >>> import matplotlib; matplotlib.use("Agg")
        >>> from triclast.state import State
        >>> sheet = SampleSheet(2, 2); _ = sheet.fill(State.solid(2, 2))
        >>> [data[:5] for data in sheet.render(["png", "svg"], caption="Fig. 2")]
        [b'\\x89PNG\\r', b'<?xml']
        """
        # close=False: the caption is taken off again, so that the sheet can take another state (again)
        return render_all(self.ax, list(formats), caption=caption, caption_in=None, dpi=self.dpi, extent=self.extent,
                          close=False)

    def again(self, title: str | None = None) -> None:
        """Take the triangles out, for another state of the same size; with *title*, the title changed (crop measured again).

        Parameters
        ----------
        title : str, optional
            The picture's new title (default: the one it has).

        Returns
        -------
        None

        Examples
        --------
        >>> import matplotlib; matplotlib.use("Agg")
        >>> from triclast.state import State
        >>> sheet = SampleSheet(2, 2, title="Solid array"); _ = sheet.fill(State.solid(2, 2))
        >>> first = sheet.render(["png"], caption="Fig. 1")
        >>> sheet.again("Loose sample"); sheet.fill(State.solid(2, 2)), sheet.ax.get_title()
        (True, 'Loose sample')
        """
        self.ax.collections[0].set_paths([])
        self.filled = False
        if title is not None and title != self.ax.get_title():
            self.ax.set_title(title)
            fig = self.ax.figure
            # measured with the renderer the last file was drawn with (_renderer_at): the next file reuses it
            self.extent = fig.get_tightbbox(_renderer_at(fig, self.dpi))


def mark_subsample(ax: matplotlib.axes.Axes, width: float, height: float,
                   subsample: collections.abc.Iterable[fractions.Fraction | float], color: str = "tab:red",
                   text: bool = True) -> matplotlib.axes.Axes:
    """Two dashed lines at lo H and hi H and, outside the frame, the label "sub-sample".

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes a sample is drawn on.
    width, height : float
        The sample's W and H, d0.
    subsample : (lo, hi)
        The sub-sample's bottom and top as shares of H (R13).
    color : str
        The marks' colour.
    text : bool
        Add the double arrow and the label at the right of the frame.

    Returns
    -------
    matplotlib.axes.Axes
        *ax*.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = mark_subsample(Figure().add_subplot(), 2, 10, (0.1, 0.6))
    >>> [line.get_ydata()[0] for line in ax.lines], [t.get_text() for t in ax.texts if t.get_text()]
    ([1.0, 6.0], ['sub-sample'])
    """
    lo, hi = (float(v) * height for v in subsample)
    for y in (lo, hi):
        ax.axhline(y, color=color, lw=1.0, ls="--", zorder=5)
    if text:
        ax.annotate("", xy=(width * 1.015, lo), xytext=(width * 1.015, hi), annotation_clip=False,
                    arrowprops=dict(arrowstyle="<->", color=color, lw=1.0))
        ax.text(width * 1.03, (lo + hi) / 2, "sub-sample", color=color, fontsize=7, va="center", ha="left", rotation=90,
                clip_on=False)
    return ax


def draw_directions(ax: matplotlib.axes.Axes | None = None) -> matplotlib.axes.Axes:
    """The three fall directions D, L, R of a triangle (the paper's figure 3), the axes fitted to the drawing.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's, 3 x 1.9 inches).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, their frame off.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> sorted(t.get_text() for t in draw_directions(Figure().add_subplot()).texts if t.get_text())
    ['D (vertical)', 'L (45° left)', 'R (45° right)']
    """
    from matplotlib.patches import Polygon

    ax = axes(ax, (3.0, 1.9))
    tri = np.array([[1.0, 2.0], [1.0, 3.0], [0.0, 2.0]]) + [0.5, 0]
    ax.add_patch(Polygon(tri, closed=True, fc="0.8", ec="k", lw=0.8))
    c = tri.mean(axis=0)
    for (dx, dy), name in (((0, -1), "D (vertical)"), ((-1, -1), "L (45° left)"), ((1, -1), "R (45° right)")):
        ax.annotate("", xy=(c[0] + dx * 1.3, c[1] + dy * 1.3), xytext=c, arrowprops=dict(arrowstyle="->", lw=1.2))
        ax.text(c[0] + dx * 1.45, c[1] + dy * 1.45, name, ha="center", va="top")
    # the drawing's own extent: the labels below the arrows' tips, the triangle's top
    ax.set_xlim(c[0] - 2.25, c[0] + 2.25)
    ax.set_ylim(c[1] - 1.75, 3.05)
    ax.set_aspect("equal")
    ax.set_axis_off()
    return ax


def draw_layer_profile(porosities: collections.abc.Sequence[fractions.Fraction | float], height: float,
                       ax: matplotlib.axes.Axes | None = None, label: str | None = None, **kw: typing.Any) -> matplotlib.axes.Axes:
    """Porosity of horizontal layers against height (the paper's figure 4).

    Parameters
    ----------
    porosities : sequence of fractions.Fraction or float
        The layers' porosities, the lowest first (:func:`triclast.measures.layer_porosities`).
    height : float
        The height they divide, d0.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    label : str, optional
        The line's legend label.
    **kw
        Passed on to :meth:`matplotlib.axes.Axes.plot`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on: one line, each point at its layer's mid-height.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = draw_layer_profile([0, 0.25], 2, ax=Figure().add_subplot())
    >>> ax.lines[0].get_xydata().tolist()
    [[0.0, 0.5], [0.25, 1.5]]
    """
    ax = axes(ax, (5, 5))
    n = len(porosities)
    mids = [(k + 0.5) * height / n for k in range(n)]
    ax.plot([float(p) for p in porosities], mids, marker="o", ms=3, label=label, **kw)
    ax.set_xlabel(POROSITY_LABEL)
    ax.set_ylabel(r"height $y/d_0$ (layer mid-height)")
    ax.set_ylim(0, height)
    return ax


def draw_slices(porosities: collections.abc.Sequence[fractions.Fraction | float], width: float,
                ax: matplotlib.axes.Axes | None = None, **kw: typing.Any) -> matplotlib.axes.Axes:
    """Porosity of vertical slices (the paper's figure 11), in percent void.

    Parameters
    ----------
    porosities : sequence of fractions.Fraction or float
        The slices' porosities, from x = 0 on (:func:`triclast.measures.slice_porosities`).
    width : float
        The sample's width W, d0.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    **kw
        Passed on to :meth:`matplotlib.axes.Axes.bar`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on: one bar per slice.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from matplotlib.figure import Figure
    >>> ax = draw_slices([Fraction(1, 10), 0], 2, ax=Figure().add_subplot())
    >>> [float(bar.get_height()) for bar in ax.patches]
    [10.0, 0.0]
    """
    ax = axes(ax, (6, 3.5))
    n = len(porosities)
    ax.bar([(k + 0.5) * width / n for k in range(n)], [100 * float(p) for p in porosities], width=width / n * 0.9, **kw)
    ax.set_xlabel(r"slice position $x/d_0$")
    ax.set_ylabel(r"porosity $n$ (% void)")
    return ax


#: the font size of a picture's caption, in points
CAPTION_SIZE = 8


def _wrap(text: str, renderer: typing.Any, width: float, size: float) -> str:
    """*text* broken into lines no wider than *width* pixels, at word boundaries, greedily.

    What matplotlib's ``wrap=True`` gives, with each word measured once:
    matplotlib measures every candidate line again word by word, and a
    long caption cost a tenth of a second that way.  A formula
    (``$...$``, mathtext) is never broken: it is one word, measured as
    mathtext.
    """
    import re

    from matplotlib.font_manager import FontProperties

    prop = FontProperties(size=size)

    def wide(s: str) -> float:
        w: float = renderer.get_text_width_height_descent(s, prop, ismath="$" in s)[0]
        return w

    space = wide("a b") - wide("ab")
    out = []
    for para in text.split("\n"):
        line: list[str] = []
        used = 0.0
        for word in re.findall(r"(?:\$[^$]*\$|[^\s$])+", para):
            w = wide(word)
            if line and used + space + w > width:
                out.append(" ".join(line))
                line, used = [], 0.0
            used += (space if line else 0.0) + w
            line.append(word)
        out.append(" ".join(line))
    return "\n".join(out)


#: what a vector file records of its making: no date, so that the same run gives the same bytes
#: (matplotlib writes the time of writing unless told not to)
_METADATA = {"pdf": {"CreationDate": None}, "svg": {"Date": None}}
#: the salt of SVG element ids (random by default): the same figure gives the same bytes
_SVG_SALT = "triclast"
#: zlib's level for PNGs: 3 writes a 300 dpi figure in half the time of the default 6, in files a fifth larger
PNG_COMPRESSION = 3


def save(ax_or_fig: matplotlib.axes.Axes | matplotlib.figure.Figure, path: str | pathlib.Path, caption: str | None = None,
         dpi: int = 300, close: bool = True) -> pathlib.Path:
    """Save a figure atomically (PNG, PDF or SVG by the suffix), with an optional caption below.

    A PNG at *dpi* (300 by default, what journals ask of a raster);
    PDF and SVG are vector files (fonts embedded in PDF, text drawn as
    paths in SVG), with no date inside: the same figure gives the same
    bytes.  A caption is burnt into the picture only when given
    (the paper's go to report.md instead).  :func:`save_all` writes
    several formats of one figure.

    The picture is cropped to what is drawn (as ``bbox_inches="tight"``
    would, with the same padding), the caption just below it.  The crop is
    measured once, at the resolution of the file, and the figure drawn
    once: matplotlib's ``"tight"`` draws the whole figure an extra time to
    find it, which was a third of the cost of the paper's sixteen figures.
    The figure is closed afterwards unless *close* is False (its own
    resolution is then given back).

    Parameters
    ----------
    ax_or_fig : matplotlib Axes or Figure
        The figure (or one of its axes).
    path : str or pathlib.Path
        The file; its suffix (``.png``, ``.pdf``, ``.svg``) is its format.
    caption : str, optional
        Text set under the picture, wrapped to its width (mathtext kept whole).
    dpi : int
        The resolution of a PNG (and of the crop's measurement).
    close : bool
        Close the figure afterwards.

    Returns
    -------
    pathlib.Path
        *path*.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import pathlib, tempfile
    >>> ax = draw_weibull()
    >>> save(ax, pathlib.Path(tempfile.mkdtemp()) / "weibull.pdf").suffix
    '.pdf'
    """
    from pathlib import Path

    if not isinstance(path, (str, Path)):
        raise TypeError(f"save(..., path): path must be a str or Path, not {type(path).__name__}")
    return save_all(ax_or_fig, [Path(path)], caption=caption, caption_in=None, dpi=dpi, close=close)[0]


def grey_canvas(fig: matplotlib.figure.Figure) -> typing.Any:
    """Give *fig* an Agg canvas whose PNGs are 8-bit greyscale when every pixel is an opaque grey (RGBA otherwise).

    A grey picture (the sample pictures of ``triclast init``: grey
    triangles, black edges and text on white) stored as RGBA carries
    every value four times: greyscale holds the same pixels exactly, in a
    third of the bytes, and encodes in a quarter of the time (Pillow's
    filter and zlib see a quarter of the data).  The check is exact: one
    pixel that is not grey, or not opaque, and the file is matplotlib's
    RGBA PNG, byte for byte.  Every other format is the Agg canvas's own.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (pyplot's figures keep their own canvas: use this on a bare ``Figure``).

    Returns
    -------
    matplotlib.backends.backend_agg.FigureCanvasAgg
        Its new canvas.

    Examples
    --------
    >>> import io
    >>> from matplotlib.figure import Figure
    >>> from PIL import Image
    >>> fig = Figure(figsize=(1, 1)); _ = grey_canvas(fig)
    >>> _ = fig.add_subplot().plot([0, 1], [0, 1], color="0.3")
    >>> buf = io.BytesIO(); fig.savefig(buf, format="png"); Image.open(buf).mode
    'L'
    >>> _ = fig.axes[0].plot([0, 1], [1, 0], color="tab:red")
    >>> buf = io.BytesIO(); fig.savefig(buf, format="png"); Image.open(buf).mode
    'RGBA'
    """
    return _grey_canvas_class()(fig)


@functools.cache
def _grey_canvas_class() -> type:
    # defined on first use: matplotlib is imported only when a picture is drawn
    import matplotlib
    import matplotlib.image
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    class GreyPNGCanvas(FigureCanvasAgg):
        """The Agg canvas, its PNGs greyscale when that holds every pixel exactly (:func:`grey_canvas`)."""

        def print_png(self, filename_or_obj: typing.Any, *, metadata: dict[str, str] | None = None,
                      pil_kwargs: dict[str, typing.Any] | None = None, **applied: typing.Any) -> None:
            # *applied*: what print_figure hands a canvas outside matplotlib (dpi, facecolor, edgecolor, orientation,
            # bbox_inches_restore), already set on the figure for the time of the print, as Agg's own print_png takes them
            FigureCanvasAgg.draw(self)  # type: ignore[no-untyped-call]  # matplotlib leaves the Agg canvas unannotated
            buffer = self.buffer_rgba()  # type: ignore[no-untyped-call]  # (the same)
            rgba = np.asarray(buffer)
            grey = rgba[..., 0]
            dpi = self.figure.dpi
            if not ((rgba[..., 3] == 255).all() and (rgba[..., 1] == grey).all() and (rgba[..., 2] == grey).all()):
                # what FigureCanvasAgg.print_png writes
                matplotlib.image.imsave(filename_or_obj, buffer, format="png", origin="upper", dpi=dpi,
                                        metadata=metadata, pil_kwargs=pil_kwargs)
                return
            from PIL import Image, PngImagePlugin

            # the text chunks and resolution matplotlib.image.imsave gives a PNG
            info = PngImagePlugin.PngInfo()
            for k, v in {"Software": f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/",
                         **(metadata or {})}.items():
                if v is not None:
                    info.add_text(k, v)
            kw = {"format": "png", "dpi": (dpi, dpi), "pnginfo": info, **(pil_kwargs or {})}
            Image.fromarray(np.ascontiguousarray(grey)).save(filename_or_obj, **kw)

    return GreyPNGCanvas


def save_all(ax_or_fig: matplotlib.axes.Axes | matplotlib.figure.Figure,
             paths: collections.abc.Sequence[str | pathlib.Path], caption: str | None = None,
             caption_in: collections.abc.Collection[str] | None = ("png",), dpi: int = 300,
             close: bool = True) -> list[pathlib.Path]:
    """Save one figure in several files (``fig.pdf``, ``fig.png``, ...), its crop measured once, as :func:`save` saves one.

    The files are drawn first (``render_all``), then each written
    atomically (:func:`triclast.io.write_atomic`): a figure that fails to
    draw writes none of them.

    Parameters
    ----------
    ax_or_fig : matplotlib Axes or Figure
        The figure (or one of its axes).
    paths : sequence of str or pathlib.Path
        The files, each in the format of its suffix.
    caption : str, optional
        Text set under the picture in the files of the formats *caption_in*.
    caption_in : collection of str, optional
        The formats (suffixes without the dot) that get the caption; None:
        every file.  By default the PNG alone: a vector figure goes to a
        journal, which sets its own caption.
    dpi : int
        The resolution of a PNG (and of the crop's measurement).
    close : bool
        Close the figure afterwards (else its own resolution is given back).

    Returns
    -------
    list of pathlib.Path
        *paths*, in their order.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import pathlib, tempfile
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> [p.name for p in save_all(draw_weibull(), [d / "w.pdf", d / "w.png"], caption="The Weibull function.")]
    ['w.pdf', 'w.png']
    """
    from pathlib import Path

    from triclast.io import write_atomic

    if isinstance(paths, (str, Path)) or any(not isinstance(p, (str, Path)) for p in paths):
        raise TypeError(f"save_all(..., paths): paths must be a list of str or Path, got {paths!r}"[:200])
    files = [Path(p) for p in paths]
    data = render_all(ax_or_fig, [file_format(p) for p in files], caption=caption, caption_in=caption_in, dpi=dpi,
                      close=close, names=[p.name for p in files])
    for path, body in zip(files, data):
        write_atomic(path, body)
    return files


def file_format(path: str | pathlib.Path) -> str:
    """The format of a picture file: its suffix, lower case, without the dot (``png`` when it has none).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    str
        ``"png"``, ``"svg"``, ``"pdf"``, ...

    Examples
    --------
    >>> file_format("fig01.PNG"), file_format("fig01")
    ('png', 'png')
    """
    from pathlib import Path

    return Path(path).suffix.lstrip(".").lower() or "png"


def _renderer_at(fig: matplotlib.figure.Figure | matplotlib.figure.SubFigure, dpi: float) -> typing.Any:
    # the renderer the canvas last drew with, when it is at *dpi* (what text measures depends on the resolution alone,
    # not on the size drawn): its text layouts and parsed mathtext are kept, and a file drawn next at the same crop
    # draws with it again (a renderer of the whole figure's size, made to measure, would replace it); else a new one
    last = getattr(fig.canvas, "renderer", None)
    if last is not None and last.dpi == dpi:
        return last
    return fig.canvas.get_renderer()  # type: ignore[attr-defined]  # (Agg-based canvases have it)


def render_all(ax_or_fig: matplotlib.axes.Axes | matplotlib.figure.Figure, formats: collections.abc.Sequence[str],
               caption: str | None = None, caption_in: collections.abc.Collection[str] | None = ("png",),
               dpi: int = 300, close: bool = True, names: collections.abc.Sequence[str] | None = None,
               extent: matplotlib.transforms.Bbox | None = None) -> list[bytes]:
    """One figure drawn in each of *formats*, as the bytes of its file: what :func:`save_all` writes.

    The crop is measured once, at *dpi*, and the figure drawn once per
    format (matplotlib's ``bbox_inches="tight"`` would draw it twice).

    Parameters
    ----------
    ax_or_fig : matplotlib Axes or Figure
        The figure (or one of its axes).
    formats : sequence of str
        ``"png"``, ``"pdf"``, ``"svg"`` (any format the canvas writes), one per file.
    caption, caption_in, dpi, close
        As :func:`save_all` takes them.
    names : sequence of str, optional
        The file names, one per format, for the message that refuses a
        format (default: the formats themselves).
    extent : matplotlib.transforms.Bbox, optional
        What the figure draws, inches, measured before at *dpi* (as
        :class:`SampleSheet` measures it): given, it is not measured again
        (nothing added since may reach outside what it covers).

    Returns
    -------
    list of bytes
        The files' contents, in the order of *formats*.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> png, = render_all(draw_weibull(), ["png"], caption="The Weibull function.")
    >>> png[:8]
    b'\\x89PNG\\r\\n\\x1a\\n'
    """
    import io

    from matplotlib import rc_context, rcParams
    from matplotlib.figure import Figure
    from matplotlib.transforms import Bbox

    fig = ax_or_fig.figure if hasattr(ax_or_fig, "figure") and not hasattr(ax_or_fig, "savefig") else ax_or_fig
    if not isinstance(fig, Figure):  # an Axes' figure, or the figure itself (a sub-figure has no savefig)
        raise TypeError(f"save(ax_or_fig, ...): give a matplotlib Axes or Figure, not {type(ax_or_fig).__name__}")
    fmts = [f.lower() for f in formats]
    shown = list(names) if names is not None else [f"a .{f} file" for f in fmts]

    def captioned(k: int) -> bool:
        return bool(caption) and (caption_in is None or fmts[k] in caption_in)

    supported = fig.canvas.get_supported_filetypes()
    for f, name in zip(fmts, shown):
        if f not in supported:
            # refused before anything is drawn
            raise SceneError(f"save(..., path): {name} has the suffix .{f}, which matplotlib cannot write; "
                             f"use one of {', '.join('.' + k for k in sorted(supported))} (.png, .pdf or .svg)")

    own_dpi = fig.dpi
    fig.set_dpi(dpi)  # text is measured at the resolution it is drawn at
    try:
        # Agg-based canvases have get_renderer (FigureCanvasBase does not declare it): others fall back on "tight"
        renderer = _renderer_at(fig, dpi) if extent is not None else fig.canvas.get_renderer()  # type: ignore[attr-defined]
        engine = fig.get_layout_engine()
        if engine is not None:
            # a constrained (or tight) layout places the axes when the figure is drawn: place them before measuring
            engine.execute(fig)
        drawn = fig.get_tightbbox(renderer) if extent is None else extent  # inches
    except (AttributeError, ValueError):
        renderer, drawn = None, None
    pad = rcParams["savefig.pad_inches"]
    text = None
    out: list[bytes] = [b""] * len(fmts)
    try:
        # the files without the caption first: once set, it stays on the figure until the end
        for k in sorted(range(len(fmts)), key=captioned):
            if captioned(k) and text is None:
                assert caption is not None  # captioned() says so
                # just below everything already drawn (not below the figure's empty margin)
                # as wide as the drawing, centred under it
                y = -0.01 if drawn is None else drawn.y0 / fig.get_figheight() - 0.01
                x = 0.5 if drawn is None else (drawn.x0 + drawn.x1) / 2 / fig.get_figwidth()
                wide = fig.bbox.width if drawn is None else min(fig.bbox.width, drawn.width * fig.dpi)
                lines = caption if renderer is None else _wrap(caption, renderer, wide, CAPTION_SIZE)
                text = fig.text(x, y, lines, ha="center", va="top", fontsize=CAPTION_SIZE, wrap=renderer is None)
                if drawn is not None:
                    below = text.get_window_extent(renderer).transformed(fig.dpi_scale_trans.inverted())
                    drawn = Bbox.union([drawn, below])
            bbox = "tight" if drawn is None else drawn.padded(pad, pad)
            f = fmts[k]
            extra: dict[str, typing.Any] = {"pil_kwargs": {"compress_level": PNG_COMPRESSION}} if f == "png" else {}
            buf = io.BytesIO()
            with rc_context({"svg.hashsalt": _SVG_SALT}):
                fig.savefig(buf, dpi=dpi, bbox_inches=bbox, format=f, metadata=_METADATA.get(f), **extra)
            out[k] = buf.getvalue()
    finally:
        if close:
            import sys

            # only pyplot holds figures open; a figure made without it (pyplot never imported) has nothing to close,
            # and importing pyplot to say so would cost more than drawing a small figure
            if "matplotlib.pyplot" in sys.modules:
                import matplotlib.pyplot as plt

                plt.close(fig)
        else:
            fig.set_dpi(own_dpi)
            if text is not None:
                text.remove()  # the figure as it was given
    return out


def draw_compression_curve(curve: collections.abc.Sequence[collections.abc.Mapping[str, typing.Any]],
                           ax: matplotlib.axes.Axes | None = None, label: str | None = None, key: str = "void_ratio",
                           **kw: typing.Any) -> matplotlib.axes.Axes:
    """Void ratio against log stress, one point per completed level (figures 7 and 9).

    Parameters
    ----------
    curve : sequence of mapping
        The levels, each with ``stress`` and *key* (a compression's curve rows).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    label : str, optional
        The curve's legend label; given, the axes get a legend.
    key : str
        The column drawn against stress (``void_ratio`` by default).
    **kw
        Passed on to :meth:`matplotlib.axes.Axes.semilogx`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> curve = [{"stress": 1, "void_ratio": 0.5}, {"stress": 2, "void_ratio": 0.4}]
    >>> ax = draw_compression_curve(curve, ax=Figure().add_subplot(), label="seed 1")
    >>> ax.lines[0].get_ydata().tolist(), ax.get_legend().texts[0].get_text(), ax.get_xscale()
    ([0.5, 0.4], 'seed 1', 'log')
    """
    ax = axes(ax, (6, 4))
    xs = [float(p["stress"]) for p in curve]
    ys = [float(p[key]) for p in curve]
    ax.semilogx(xs, ys, marker=".", ms=3, lw=1, label=label, **kw)
    ax.set_xlabel(STRESS_LABEL)
    ax.set_ylabel(VOID_RATIO_LABEL)
    log_ticks(ax)
    if label is not None:
        ax.legend(fontsize=8)  # a labelled curve is named on the axes (every labelled line drawn on them so far)
    return ax


def draw_grading(rows: collections.abc.Sequence[collections.abc.Sequence[float]], ax: matplotlib.axes.Axes | None = None,
                 label: str | None = None, **kw: typing.Any) -> matplotlib.axes.Axes:
    """Percentage by number finer than or equal to each size, log size axis (figure 10).

    Parameters
    ----------
    rows : sequence of sequence of float
        Grading rows: size at index 1, percentage finer at index 3 (:class:`triclast.measures.GradingRow`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    label : str, optional
        The curve's legend label; given, the axes get a legend.
    **kw
        Passed on to :meth:`matplotlib.axes.Axes.semilogx`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from triclast.measures import grading
    >>> from triclast.state import State
    >>> ax = draw_grading(grading(State.solid(2, 10)), ax=Figure().add_subplot())
    >>> ax.lines[0].get_xydata().tolist()
    [[1.0, 100.0]]
    """
    ax = axes(ax, (6, 4))
    ds = [r[1] for r in rows]
    ps = [r[3] for r in rows]
    ax.semilogx(ds, ps, marker="o", ms=4, label=label, **kw)
    ax.set_xlabel(SIZE_LABEL)
    ax.set_ylabel(r"finer by number: triangles of size $\leq d$ (%)")
    ax.set_ylim(0, 105)
    if label is not None:
        ax.legend(fontsize=8)
    return ax


def draw_weibull(ms: collections.abc.Iterable[float] = (1, 3, 5, 10), ax: matplotlib.axes.Axes | None = None) -> matplotlib.axes.Axes:
    r"""The Weibull survival probability :math:`P_s = \exp(-(\sigma/\sigma_0)^m)` (figure 5).

    Parameters
    ----------
    ms : iterable of float
        The Weibull moduli m, one curve each.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with a legend.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = draw_weibull((1, 3), ax=Figure().add_subplot())
    >>> [t.get_text() for t in ax.get_legend().texts]
    ['$m = 1$', '$m = 3$']
    """
    ax = axes(ax, (4.2, 3.1))
    s = np.linspace(0, 2.5, 400)
    for m in ms:
        ax.plot(s, np.exp(-(s**m)), label=f"$m = {m:g}$")
    ax.axhline(math.exp(-1), color="0.5", lw=0.7, ls=":")
    ax.text(2.45, math.exp(-1) + 0.02, r"$e^{-1} \approx 37\,\%$", ha="right", va="bottom", color="0.3")
    ax.set_xlabel(r"stress $\sigma/\sigma_0$")
    ax.set_ylabel(r"survival probability $P_s = \exp(-(\sigma/\sigma_0)^m)$")
    ax.set_xlim(0, 2.5)
    ax.set_ylim(0, 1.02)
    ax.legend()
    return ax


def draw_triangles(triangles: collections.abc.Sequence[
                       tuple[int, int, collections.abc.Iterable[tuple[fractions.Fraction, fractions.Fraction]]]],
                   width: float, height: float, ax: matplotlib.axes.Axes | None = None, cmap: str | None = None,
                   linewidth: float = 0.2) -> matplotlib.axes.Axes:
    """Draw (id, r, vertices) triples, one colour a generation (:func:`generation_colors`; the implicit model, figure 6).

    Parameters
    ----------
    triangles : sequence of (int, int, iterable of (Fraction, Fraction))
        The triangles: id, generation r and vertices.
    width, height : float
        The axes' limits, d0.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    cmap : str, optional
        The colormap (default: :func:`generation_colors`').
    linewidth : float
        The edges' width, points.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with a generation colour bar.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> from matplotlib.figure import Figure
    >>> tris = [(0, 0, [(1, 0), (1, 1), (0, 0)]), (1, 1, [(F(1, 2), F(1, 2)), (1, 1), (0, 1)])]
    >>> ax = draw_triangles(tris, 1, 1, ax=Figure().add_subplot())
    >>> len(ax.collections[0].get_paths()), len(ax.figure.axes)                # two triangles, and the colour bar
    (2, 2)
    """
    from matplotlib.collections import PolyCollection

    ax = axes(ax)
    polys = [np.array([[float(x), float(y)] for x, y in v]) for _, _, v in triangles]
    vals = np.array([r for _, r, _ in triangles], dtype=float)
    top = int(vals.max()) if len(vals) else 0
    gcmap, norm = generation_colors(top, cmap)
    coll = PolyCollection(polys, array=vals, cmap=gcmap, norm=norm, edgecolors="k", linewidths=linewidth)
    ax.add_collection(coll)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    generation_colorbar(coll, ax, top, shrink=0.7)
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(Y_LABEL)
    return ax


def draw_layer_bands(state: triclast.state.State, n: int = 20, ax: matplotlib.axes.Axes | None = None,
                     text: bool = True) -> matplotlib.axes.Axes:
    """The sample with its *n* horizontal layers (R13) shaded by porosity, the value written at the side.

    The shades are drawn behind the triangles, so each void shows the
    porosity of its layer.

    Parameters
    ----------
    state : State
        The sample (or anything with a ``state``, a Simulation).
    n : int
        How many layers.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    text : bool
        Write each layer's porosity at the right of the frame.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from triclast.state import State
    >>> st = State.solid(2, 2); _ = st.remove(5)
    >>> ax = draw_layer_bands(st, n=2, ax=Figure().add_subplot())
    >>> [t.get_text() for t in ax.texts]
    ['0.0 %', '25.0 %']
    """
    from matplotlib.patches import Rectangle

    from triclast import measures

    state = getattr(state, "state", state)
    ax = axes(ax)
    draw_sample(state, ax=ax, color_by=None, linewidth=0.2, frame=True)
    ps = measures.layer_porosities(state, n)
    h = state.H / n
    for k, p in enumerate(ps):
        # behind the triangles: the voids show their layer's shade
        ax.add_patch(Rectangle((0, k * h), state.W, h, fc="tab:red", alpha=0.15 + 0.85 * float(p), ec="0.3", lw=0.4,
                               zorder=0))
        if text:
            ax.text(state.W * 1.01, (k + 0.5) * h, f"{100 * float(p):.1f} %", va="center", fontsize=7, clip_on=False)
    ax.set_title(f"porosity of {n} layers (R13)", fontsize=9)
    return ax


def draw_slice_bands(state: triclast.state.State, n: int = 20, ax: matplotlib.axes.Axes | None = None,
                     text: bool = True) -> matplotlib.axes.Axes:
    """The sub-sample (R13, 10 % to 60 % of H) and its *n* vertical slices shaded by porosity.

    Parameters
    ----------
    state : State
        The sample (or anything with a ``state``, a Simulation).
    n : int
        How many slices.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure's).
    text : bool
        Write each slice's percentage void above it.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from triclast.state import State
    >>> st = State.solid(2, 10); _ = st.remove(8)      # half a unit square out of a 1 x 5 slice
    >>> ax = draw_slice_bands(st, n=2, ax=Figure().add_subplot())
    >>> [t.get_text() for t in ax.texts]
    ['10', '0']
    """
    from matplotlib.patches import Rectangle

    from triclast import measures

    state = getattr(state, "state", state)
    ax = axes(ax)
    draw_sample(state, ax=ax, color_by=None, linewidth=0.2, frame=True)
    regions = measures.vertical_slices(state, n)
    ps = measures.slice_porosities(state, n)
    for reg, p in zip(regions, ps):
        x0, y0 = float(reg.x0), float(reg.y0)
        ax.add_patch(Rectangle((x0, y0), float(reg.x1 - reg.x0), float(reg.y1 - reg.y0), fc="tab:blue",
                               alpha=0.15 + 0.85 * float(p), ec="0.2", lw=0.5, zorder=0))
        if text:
            ax.text((x0 + float(reg.x1)) / 2, float(reg.y1), f"{100 * float(p):.0f}", ha="center", va="bottom",
                    fontsize=6)
    sub = measures.subsample(state)
    ax.add_patch(Rectangle((0, float(sub.y0)), state.W, float(sub.y1 - sub.y0), fc="none", ec="tab:blue", lw=1.5))
    ax.set_title(f"percentage void of {n} slices of the sub-sample (R13)", fontsize=9)
    return ax


__all__ += ["COLOR_BY", "EDGE_COLOR", "EDGE_WIDTH", "sheet_polygons"]
__all__ += ["draw_layer_bands", "draw_slice_bands", "mark_subsample", "LENGTH", "X_LABEL", "Y_LABEL", "STRESS_LABEL",
            "VOID_RATIO_LABEL", "POROSITY_LABEL", "SIZE_LABEL", "GENERATION_LABEL", "STYLE", "GENERATION_0"]

# drawn by the paper and named in docs/api.md (Drawing)
__all__ += ["draw_compression_curve", "draw_grading", "draw_weibull"]
