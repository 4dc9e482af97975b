"""Pictures.  Every function takes ``ax=`` (a new figure when None) and returns it.

The library never calls ``show`` or ``savefig``; :func:`save` is a helper
for the command line.  Coordinates are converted to float only here, for
drawing (a picture may round; the model never does).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "draw_sample",
    "draw_directions",
    "draw_layer_profile",
    "draw_slices",
    "draw_triangle_sweep",
    "save",
]


def _axes(ax, figsize=(6, 6)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    return ax


def _polys(state, clip=True):
    """Float vertex arrays of every triangle and the images that show in [0, W]."""
    inv = 1.0 / state.one
    w = state.W
    out, tris = [], []
    for t in state:
        c = t.c
        xy = np.array([[c[0], c[1]], [c[2], c[3]], [c[4], c[5]]], dtype=float) * inv
        for k in (-1, 0, 1):
            shifted = xy + [k * w, 0.0]
            if k == 0 or (shifted[:, 0].max() > 0 and shifted[:, 0].min() < w):
                out.append(shifted)
                tris.append(t)
    return out, tris


def draw_sample(state, ax=None, color_by="generation", cmap="viridis", edgecolor="k", linewidth=0.3,
                frame=True, labels=False, highlight=(), title=None, colorbar=False):
    """Draw the sample in [0, W] x [0, H'] with the wrap-around images.

    Parameters
    ----------
    color_by : {"generation", "size", None}
        Shade by generation r (or leg size d); None draws plain grey.
    labels : bool
        Write each triangle's id at its centroid (small samples).
    highlight : iterable of int
        Ids drawn in red on top.
    """
    from matplotlib.collections import PolyCollection

    ax = _axes(ax)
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
        ax.figure.colorbar(coll, ax=ax, label="generation r" if color_by == "generation" else "size d", shrink=0.7)
    if title:
        ax.set_title(title)
    return ax


def draw_directions(ax=None):
    """The three fall directions D, L, R of a triangle (the paper's figure 3)."""
    from matplotlib.patches import Polygon

    ax = _axes(ax, (4, 4))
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


def draw_layer_profile(porosities, height, ax=None, label=None, **kw):
    """Porosity of horizontal layers against height (the paper's figure 4)."""
    ax = _axes(ax, (5, 5))
    n = len(porosities)
    mids = [(k + 0.5) * height / n for k in range(n)]
    ax.plot([float(p) for p in porosities], mids, marker="o", ms=3, label=label, **kw)
    ax.set_xlabel("porosity")
    ax.set_ylabel("height")
    ax.set_ylim(0, height)
    return ax


def draw_slices(porosities, width, ax=None, **kw):
    """Porosity of vertical slices (the paper's figure 11), in percent void."""
    ax = _axes(ax, (6, 3.5))
    n = len(porosities)
    ax.bar([(k + 0.5) * width / n for k in range(n)], [100 * float(p) for p in porosities], width=width / n * 0.9, **kw)
    ax.set_xlabel("x")
    ax.set_ylabel("percentage void")
    return ax


def draw_triangle_sweep(state, tid, ax=None, falling=None):
    """One triangle's maxfall in each direction, with the blocking triangle highlighted."""
    from matplotlib.patches import Polygon

    from triclast.effects.falling import Falling
    from triclast.kernel.sweep import DIRECTION_NAMES, DISPLACEMENT

    ax = _axes(ax)
    t = state[tid]
    fall = falling or _attached_falling(state)
    inv = 1.0 / state.one
    xy = np.array([[t.c[0], t.c[1]], [t.c[2], t.c[3]], [t.c[4], t.c[5]]], dtype=float) * inv
    blockers = []
    for d, color in zip(range(3), ("tab:blue", "tab:orange", "tab:green")):
        drop2, blocker = fall.maxfall(t, d)
        s = drop2 / 2 * inv
        dx, dy = DISPLACEMENT[d]
        ax.add_patch(Polygon(xy + [dx * s, dy * s], closed=True, fc="none", ec=color, ls="--",
                             label=f"{DIRECTION_NAMES[d]}: drop {s:g}, blocker {'floor' if blocker < 0 else blocker}"))
        if blocker >= 0:
            blockers.append(blocker)
    draw_sample(state, ax=ax, color_by=None, highlight=set(blockers), labels=len(state) <= 60)
    ax.add_patch(Polygon(xy, closed=True, fc="gold", ec="k"))
    ax.legend(fontsize=7, loc="upper right")
    return ax


def _attached_falling(state):
    from triclast.effects.falling import Falling

    class _Sim:
        pass

    sim = _Sim()
    sim.state = state
    sim.stream = None
    sim.events = None
    f = Falling()
    f.attach(sim)
    return f


def save(ax_or_fig, path, caption=None, dpi=130):
    """Save a figure (PNG, or SVG by suffix) atomically, with an optional caption below."""
    import os
    import tempfile
    from pathlib import Path

    fig = ax_or_fig.figure if hasattr(ax_or_fig, "figure") and not hasattr(ax_or_fig, "savefig") else ax_or_fig
    if caption:
        # below everything already drawn; bbox_inches="tight" grows the canvas to hold it
        fig.text(0.5, -0.01, caption, ha="center", va="top", fontsize=8, wrap=True)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
        import matplotlib.pyplot as plt

        plt.close(fig)
    return path


def draw_compression_curve(curve, ax=None, label=None, key="void_ratio", **kw):
    """Void ratio against log stress, one point per completed level (figures 7 and 9)."""
    ax = _axes(ax, (6, 4))
    xs = [float(p["stress"]) for p in curve]
    ys = [float(p[key]) for p in curve]
    ax.semilogx(xs, ys, marker=".", ms=3, lw=1, label=label, **kw)
    ax.set_xlabel("macroscopic stress σ/σ0 (log scale)")
    ax.set_ylabel("void ratio e")
    return ax


def draw_grading(rows, ax=None, label=None, **kw):
    """Percentage by number finer than or equal to each size, log size axis (figure 10)."""
    ax = _axes(ax, (6, 4))
    ds = [r[1] for r in rows]
    ps = [r[3] for r in rows]
    ax.semilogx(ds, ps, marker="o", ms=4, label=label, **kw)
    ax.set_xlabel("size d (leg length, log scale)")
    ax.set_ylabel("percentage equal or smaller than (by number)")
    ax.set_ylim(0, 105)
    return ax


def draw_weibull(ms=(1, 3, 5, 10), ax=None):
    """The Weibull survival probability exp(-(σ/σ0)^m) (figure 5)."""
    ax = _axes(ax, (5, 4))
    s = np.linspace(0, 2.5, 400)
    for m in ms:
        ax.plot(s, np.exp(-(s**m)), label=f"m = {m:g}")
    ax.axhline(math.exp(-1), color="0.5", lw=0.7, ls=":")
    ax.text(2.45, math.exp(-1) + 0.02, "37 %", ha="right", fontsize=8, color="0.3")
    ax.set_xlabel("σ / σ0")
    ax.set_ylabel("survival probability Ps")
    ax.legend(fontsize=8)
    return ax


def draw_triangles(triangles, width, height, ax=None, cmap="viridis", linewidth=0.2):
    """Draw (id, r, vertices) triples shaded by generation (e.g. the implicit model, figure 6)."""
    from matplotlib.collections import PolyCollection

    ax = _axes(ax)
    polys = [np.array([[float(x), float(y)] for x, y in v]) for _, _, v in triangles]
    vals = np.array([r for _, r, _ in triangles], dtype=float)
    coll = PolyCollection(polys, array=vals, cmap=cmap, edgecolors="k", linewidths=linewidth)
    ax.add_collection(coll)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    ax.figure.colorbar(coll, ax=ax, label="generation r", shrink=0.7)
    return ax
