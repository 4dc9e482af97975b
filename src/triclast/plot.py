"""Pictures.  Every function takes ``ax=`` (a new figure when None) and returns it.

The library never calls ``show`` or ``savefig``; :func:`save` is a helper
for the command line.  Coordinates are converted to float only here, for
drawing (a picture may round; the model never does).
"""

from __future__ import annotations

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
    import matplotlib.colorbar
    import matplotlib.figure
    import numpy.typing

    import triclast.state
    from triclast.state import State, Tri

__all__ = [
    "log_ticks",
    "subplots",
    "draw_sample",
    "draw_directions",
    "draw_layer_profile",
    "draw_slices",
    "save",
]


def log_ticks(ax: matplotlib.axes.Axes, axis: str = "x") -> None:
    """Plain tick labels (1, 2, 5, 10, 20, ...) on a log axis, whatever its span (no 2x10^0 minor labels).

    >>> import matplotlib; matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> _, ax = plt.subplots(); _ = ax.semilogx([1, 3], [0, 1]); log_ticks(ax)
    >>> ax.figure.canvas.draw(); [t.get_text() for t in ax.get_xticklabels() if 1 <= t.get_position()[0] <= 3]
    ['1', '2']
    >>> plt.close(ax.figure)
    """
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    a = ax.xaxis if axis == "x" else ax.yaxis
    a.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    a.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    a.set_minor_formatter(NullFormatter())


def axes(ax: matplotlib.axes.Axes | None, figsize: tuple[float, float] = (6, 6)) -> matplotlib.axes.Axes:
    """*ax*, or the axes of a new figure when None (what every drawing function starts with)."""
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


#: the unit of every length: the leg of an initial triangle (the side of an initial square), R1
LENGTH = "d0"


def draw_sample(state: triclast.state.State, ax: matplotlib.axes.Axes | None = None, color_by: str | None = "generation",
                cmap: str = "viridis", edgecolor: str = "k", linewidth: float = 0.3, frame: bool = True, labels: bool = False,
                highlight: collections.abc.Iterable[int] = (), title: str | None = None, colorbar: bool = False,
                subsample: collections.abc.Iterable[fractions.Fraction | float] | None = None,
                axis_labels: bool = True) -> matplotlib.axes.Axes:
    """Draw the sample in [0, W] x [0, H'] with the wrap-around images.

    Parameters
    ----------
    color_by : {"generation", "size", None}
        Shade by generation r (or leg size d); None draws plain grey.
    labels : bool
        Write each triangle's id at its centroid (small samples).
    highlight : iterable of int
        Ids drawn in red on top.
    subsample : (lo, hi), optional
        Mark the sub-sample [lo H, hi H] (fractions of H, R13) by two dashed
        lines and a label at the side.
    axis_labels : bool
        Label the axes x / d0 and y / d0 (lengths in units of d0, R1).
    """
    from matplotlib.collections import PolyCollection

    if color_by not in ("generation", "size", None):
        raise SceneError(f"draw_sample(color_by=...): color_by must be 'generation', 'size' or None, got {color_by!r}"[:200])
    ax = axes(ax)
    polys, tris = _polys(state)
    if color_by in ("generation", "size"):
        vals = np.array([t.r for t in tris], dtype=float)
        if color_by == "size":
            vals = 2.0 ** (-vals / 2)
        coll = PolyCollection(polys, array=vals, cmap=cmap, edgecolors=edgecolor, linewidths=linewidth)
        if len(vals):
            coll.set_clim(vals.min(), max(vals.max(), vals.min() + 1))
    else:
        coll = PolyCollection(polys, facecolors="0.75", edgecolors=edgecolor, linewidths=linewidth)
    ax.add_collection(coll)
    # fragments below float64's resolution where they lie have no area in the picture: dots, and say so
    flat = [p for p in polys if abs((p[1, 0] - p[0, 0]) * (p[2, 1] - p[0, 1]) - (p[1, 1] - p[0, 1]) * (p[2, 0] - p[0, 0])) == 0]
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
            if 0 <= cx <= state.W:
                ax.text(cx, cy, str(t.id), ha="center", va="center", fontsize=6)
    top = max(state.H, max((t.s[3] for t in state), default=0) / state.one)
    ax.set_xlim(0, state.W)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    if frame:
        ax.plot([0, state.W, state.W, 0, 0], [0, 0, state.H, state.H, 0], color="0.4", lw=0.6, ls="--")
    if colorbar and color_by in ("generation", "size"):
        cb = ax.figure.colorbar(coll, ax=ax, label="generation r" if color_by == "generation" else f"size d / {LENGTH}",
                                shrink=0.7)
        if color_by == "generation" and len(vals):
            _generation_ticks(cb, vals)
    if subsample is not None:
        mark_subsample(ax, state.W, state.H, subsample)
    if axis_labels:
        ax.set_xlabel(f"x / {LENGTH}")
        ax.set_ylabel(f"y / {LENGTH}")
    if title:
        ax.set_title(title)
    return ax


def _generation_ticks(cb: matplotlib.colorbar.Colorbar, vals: numpy.typing.NDArray[np.float64]) -> None:
    """Whole-number ticks on a colour bar of generations (every one up to 16 of them)."""
    lo, hi = int(vals.min()), int(vals.max())
    step = 1 + (hi - lo) // 16
    cb.set_ticks(range(lo, hi + 1, step))


def mark_subsample(ax: matplotlib.axes.Axes, width: float, height: float,
                   subsample: collections.abc.Iterable[fractions.Fraction | float], color: str = "tab:red",
                   text: bool = True) -> matplotlib.axes.Axes:
    """Two dashed lines at lo H and hi H and, outside the frame, the label "sub-sample"."""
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
    """The three fall directions D, L, R of a triangle (the paper's figure 3)."""
    from matplotlib.patches import Polygon

    ax = axes(ax, (4, 4))
    tri = np.array([[1.0, 2.0], [1.0, 3.0], [0.0, 2.0]]) + [0.5, 0]
    ax.add_patch(Polygon(tri, closed=True, fc="0.8", ec="k"))
    c = tri.mean(axis=0)
    for (dx, dy), name in (((0, -1), "D (vertical)"), ((-1, -1), "L (45° left)"), ((1, -1), "R (45° right)")):
        ax.annotate("", xy=(c[0] + dx * 1.3, c[1] + dy * 1.3), xytext=c, arrowprops=dict(arrowstyle="->", lw=1.5))
        ax.text(c[0] + dx * 1.45, c[1] + dy * 1.45, name, ha="center", va="top", fontsize=8)
    ax.set_xlim(-1.5, 3.5)
    ax.set_ylim(-0.2, 3.3)
    ax.set_aspect("equal")
    ax.set_axis_off()
    return ax


def draw_layer_profile(porosities: collections.abc.Sequence[fractions.Fraction | float], height: float,
                       ax: matplotlib.axes.Axes | None = None, label: str | None = None, **kw: typing.Any) -> matplotlib.axes.Axes:
    """Porosity of horizontal layers against height (the paper's figure 4)."""
    ax = axes(ax, (5, 5))
    n = len(porosities)
    mids = [(k + 0.5) * height / n for k in range(n)]
    ax.plot([float(p) for p in porosities], mids, marker="o", ms=3, label=label, **kw)
    ax.set_xlabel("porosity (void area / layer area)")
    ax.set_ylabel(f"height y / {LENGTH} (layer mid-height)")
    ax.set_ylim(0, height)
    return ax


def draw_slices(porosities: collections.abc.Sequence[fractions.Fraction | float], width: float,
                ax: matplotlib.axes.Axes | None = None, **kw: typing.Any) -> matplotlib.axes.Axes:
    """Porosity of vertical slices (the paper's figure 11), in percent void."""
    ax = axes(ax, (6, 3.5))
    n = len(porosities)
    ax.bar([(k + 0.5) * width / n for k in range(n)], [100 * float(p) for p in porosities], width=width / n * 0.9, **kw)
    ax.set_xlabel(f"slice position x / {LENGTH}")
    ax.set_ylabel("percentage void (%)")
    return ax


#: the font size of a picture's caption, in points
CAPTION_SIZE = 8


def _wrap(text: str, renderer: typing.Any, width: float, size: float) -> str:
    """*text* broken into lines no wider than *width* pixels, at word boundaries, greedily.

    What matplotlib's ``wrap=True`` gives, with each word measured once:
    matplotlib measures every candidate line again word by word, and a
    long caption cost a tenth of a second that way.
    """
    from matplotlib.font_manager import FontProperties

    prop = FontProperties(size=size)

    def wide(s: str) -> float:
        w: float = renderer.get_text_width_height_descent(s, prop, ismath=False)[0]
        return w

    space = wide("a b") - wide("ab")
    out = []
    for para in text.split("\n"):
        line: list[str] = []
        used = 0.0
        for word in para.split():
            w = wide(word)
            if line and used + space + w > width:
                out.append(" ".join(line))
                line, used = [], 0.0
            used += (space if line else 0.0) + w
            line.append(word)
        out.append(" ".join(line))
    return "\n".join(out)


def save(ax_or_fig: matplotlib.axes.Axes | matplotlib.figure.Figure, path: str | pathlib.Path, caption: str | None = None,
         dpi: int = 130, close: bool = True) -> pathlib.Path:
    """Save a figure (PNG, or SVG by suffix) atomically, with an optional caption below.

    The picture is cropped to what is drawn (as ``bbox_inches="tight"``
    would, with the same padding), the caption just below it.  The crop is
    measured once, at the resolution of the file, and the figure drawn
    once: matplotlib's ``"tight"`` draws the whole figure an extra time to
    find it, which was a third of the cost of the paper's sixteen figures.
    The figure is closed afterwards unless *close* is False (its own
    resolution is then given back).
    """
    from pathlib import Path

    from matplotlib import rcParams
    from matplotlib.figure import Figure
    from matplotlib.transforms import Bbox

    fig = ax_or_fig.figure if hasattr(ax_or_fig, "figure") and not hasattr(ax_or_fig, "savefig") else ax_or_fig
    if not isinstance(fig, Figure):  # an Axes' figure, or the figure itself (a sub-figure has no savefig)
        raise TypeError(f"save(ax_or_fig, ...): give a matplotlib Axes or Figure, not {type(ax_or_fig).__name__}")
    if not isinstance(path, (str, Path)):
        raise TypeError(f"save(..., path): path must be a str or Path, not {type(path).__name__}")
    path = Path(path)
    kind = path.suffix.lstrip(".").lower() or "png"
    formats = fig.canvas.get_supported_filetypes()
    if kind not in formats:
        raise SceneError(f"save(..., path): {path.name} has the suffix .{kind}, which matplotlib cannot write; "
                         f"use one of {', '.join('.' + k for k in sorted(formats))} (.png, or .svg for vector output)")
    own_dpi = fig.dpi
    fig.set_dpi(dpi)  # text is measured at the resolution it is drawn at
    try:
        # Agg-based canvases have get_renderer (FigureCanvasBase does not declare it): others fall back on "tight"
        renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
        drawn = fig.get_tightbbox(renderer)  # inches
    except (AttributeError, ValueError):
        renderer, drawn = None, None
    if caption:
        # just below everything already drawn (not below the figure's empty margin)
        y = -0.01 if drawn is None else drawn.y0 / fig.get_figheight() - 0.01
        lines = caption if renderer is None else _wrap(caption, renderer, fig.bbox.width, CAPTION_SIZE)
        text = fig.text(0.5, y, lines, ha="center", va="top", fontsize=CAPTION_SIZE, wrap=renderer is None)
        if drawn is not None:
            below = text.get_window_extent(renderer).transformed(fig.dpi_scale_trans.inverted())
            drawn = Bbox.union([drawn, below])
    pad = rcParams["savefig.pad_inches"]
    bbox = "tight" if drawn is None else drawn.padded(pad, pad)
    from triclast.io import atomic_path

    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches=bbox, format=kind)
    finally:
        if close:
            import matplotlib.pyplot as plt

            plt.close(fig)
        else:
            fig.set_dpi(own_dpi)
    return path


def draw_compression_curve(curve: collections.abc.Sequence[collections.abc.Mapping[str, typing.Any]],
                           ax: matplotlib.axes.Axes | None = None, label: str | None = None, key: str = "void_ratio",
                           **kw: typing.Any) -> matplotlib.axes.Axes:
    """Void ratio against log stress, one point per completed level (figures 7 and 9)."""
    ax = axes(ax, (6, 4))
    xs = [float(p["stress"]) for p in curve]
    ys = [float(p[key]) for p in curve]
    ax.semilogx(xs, ys, marker=".", ms=3, lw=1, label=label, **kw)
    ax.set_xlabel("macroscopic stress σ/σ0 (log scale)")
    ax.set_ylabel("void ratio e (void area / solid area)")
    log_ticks(ax)
    return ax


def draw_grading(rows: collections.abc.Sequence[collections.abc.Sequence[float]], ax: matplotlib.axes.Axes | None = None,
                 label: str | None = None, **kw: typing.Any) -> matplotlib.axes.Axes:
    """Percentage by number finer than or equal to each size, log size axis (figure 10)."""
    ax = axes(ax, (6, 4))
    ds = [r[1] for r in rows]
    ps = [r[3] for r in rows]
    ax.semilogx(ds, ps, marker="o", ms=4, label=label, **kw)
    ax.set_xlabel(f"size d / {LENGTH} (leg length, log scale)")
    ax.set_ylabel("percentage equal or smaller than (by number)")
    ax.set_ylim(0, 105)
    return ax


def draw_weibull(ms: collections.abc.Iterable[float] = (1, 3, 5, 10), ax: matplotlib.axes.Axes | None = None) -> matplotlib.axes.Axes:
    """The Weibull survival probability exp(-(σ/σ0)^m) (figure 5)."""
    ax = axes(ax, (5, 4))
    s = np.linspace(0, 2.5, 400)
    for m in ms:
        ax.plot(s, np.exp(-(s**m)), label=f"m = {m:g}")
    ax.axhline(math.exp(-1), color="0.5", lw=0.7, ls=":")
    ax.text(2.45, math.exp(-1) + 0.02, "37 %", ha="right", fontsize=8, color="0.3")
    ax.set_xlabel("stress σ/σ0")
    ax.set_ylabel("survival probability Ps")
    ax.legend(fontsize=8)
    return ax


def draw_triangles(triangles: collections.abc.Sequence[
                       tuple[int, int, collections.abc.Iterable[tuple[fractions.Fraction, fractions.Fraction]]]],
                   width: float, height: float, ax: matplotlib.axes.Axes | None = None, cmap: str = "viridis",
                   linewidth: float = 0.2) -> matplotlib.axes.Axes:
    """Draw (id, r, vertices) triples shaded by generation (e.g. the implicit model, figure 6)."""
    from matplotlib.collections import PolyCollection

    ax = axes(ax)
    polys = [np.array([[float(x), float(y)] for x, y in v]) for _, _, v in triangles]
    vals = np.array([r for _, r, _ in triangles], dtype=float)
    coll = PolyCollection(polys, array=vals, cmap=cmap, edgecolors="k", linewidths=linewidth)
    ax.add_collection(coll)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    cb = ax.figure.colorbar(coll, ax=ax, label="generation r", shrink=0.7)
    if len(vals):
        _generation_ticks(cb, vals)
    ax.set_xlabel(f"x / {LENGTH}")
    ax.set_ylabel(f"y / {LENGTH}")
    return ax


def draw_layer_bands(state: triclast.state.State, n: int = 20, ax: matplotlib.axes.Axes | None = None,
                     text: bool = True) -> matplotlib.axes.Axes:
    """The sample with its *n* horizontal layers (R13) shaded by porosity, the value written at the side.

    The shades are drawn behind the triangles, so each void shows the
    porosity of its layer.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.state import State
    >>> st = State.solid(2, 2); _ = st.remove(5)
    >>> ax = draw_layer_bands(st, n=2)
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

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.state import State
    >>> st = State.solid(2, 10); _ = st.remove(8)      # half a unit square out of a 1 x 5 slice
    >>> ax = draw_slice_bands(st, n=2)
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


__all__ += ["draw_layer_bands", "draw_slice_bands", "mark_subsample", "LENGTH"]

# drawn by the paper and named in docs/api.md (Drawing)
__all__ += ["draw_compression_curve", "draw_grading", "draw_weibull"]
