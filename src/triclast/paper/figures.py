"""The paper reproduction's figures, drawn from the run's data (and, with ``--seeds``, every seed's).

Conventions (docs/paper.md): lengths in d0, the leg of an initial
triangle (R1: the side of an initial square); stress as σ/σ0; void ratio
e = void area / solid area, porosity n = void area / region area (R13);
generation r, one colour each; the sub-sample marked by dashed lines;
with several seeds, seed A (the run of this folder) is drawn as a line,
the median of all seeds as a thick line and their 5-95 % band shaded.
Formulas are matplotlib mathtext; the labels of the quantities are
:mod:`triclast.plot`'s (``STRESS_LABEL``, ...).  Sizes are print sizes
(at most 7.2 inches wide, 8-point text, :data:`triclast.plot.STYLE`);
a single-panel figure has no title (its caption, in report.md, is it),
a figure of several panels names them (a), (b), ...
"""

from __future__ import annotations

import fractions
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from triclast.paper.files import FigureWriter
from triclast.paper.options import ITERATION_STATE, PAPER_ITERATIONS, PaperOptions
from triclast.plot import (
    POROSITY_LABEL,
    SIZE_LABEL,
    STRESS_LABEL,
    VOID_RATIO_LABEL,
    log_ticks,
    mark_subsample,
    subplots,
)
from triclast.runfolder import RunFolder
from triclast.scene import Scene
from triclast.state import State

if TYPE_CHECKING:
    # matplotlib is imported only when a figure is drawn: the signatures that name its types spell every name out
    # in full (the API reference cannot evaluate them, and shows them as written)
    import matplotlib.axes
    import matplotlib.legend
    import numpy
    import numpy.typing

__all__ = ["draw_all", "draw_fig4", "solid_array", "loose_sample", "implicit_fragments", "implicit_compression", "average_porosity"]

SIGMA = STRESS_LABEL
E_LABEL = VOID_RATIO_LABEL
#: the change of the void ratio from the loose sample's
DE_LABEL = r"$e - e_0$ ($e_0$: the loose sample)"
#: height of a layer's middle
HEIGHT_LABEL = r"height $y/d_0$ (layer mid-height)"
#: the full width of a page, in inches (a journal's double column)
FULL = 7.2
SEED_COLOR = "tab:blue"
BAND_COLOR = "0.35"


# --------------------------------------------------------------- stages 1-7
def solid_array(state: State, scene: Scene) -> matplotlib.axes.Axes:
    """Figure 1: the solid array (R5), every triangle outlined in one colour.

    Parameters
    ----------
    state : triclast.state.State
        The solid array.
    scene : triclast.scene.Scene
        The run's scene.

    Returns
    -------
    matplotlib.axes.Axes
        The figure's axes (a pyplot figure: the caller saves and closes it).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = solid_array(State.solid(2, 2), Scene(nx=2, ny=2))
    >>> len(ax.collections[0].get_paths()), [float(x) for x in ax.get_xlim()], ax.get_xlabel()   # 2 images across x = W (R3)
    (10, [0.0, 2.0], '$x/d_0$')
    >>> plt.close(ax.figure)
    """
    from triclast import plot

    return plot.draw_sample(state, ax=plot.axes(None, (4.2, 4.2)), color_by=None)


def loose_sample(state: State, scene: Scene) -> matplotlib.axes.Axes:
    """Figure 2: the loose sample after the initialisation (R12), the sub-sample marked (R13).

    Parameters
    ----------
    state : triclast.state.State
        The loose sample.
    scene : triclast.scene.Scene
        The run's scene (its sub-sample).

    Returns
    -------
    matplotlib.axes.Axes
        The figure's axes.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> scene = Scene(nx=2, ny=2, iterations=2, seed=1, fracture=False)
    >>> sim = scene.build_simulation()
    >>> sim.initialise(scene.iterations)
    >>> ax = loose_sample(sim.state, scene)
    >>> [line.get_ydata() for line in ax.get_lines()[1:]]   # the sub-sample's bounds, 0.1 H and 0.6 H (R13)
    [[0.2, 0.2], [1.2, 1.2]]
    >>> plt.close(ax.figure)
    """
    from triclast import plot

    return plot.draw_sample(state, ax=plot.axes(None, (4.4, 4.2)), color_by=None, subsample=scene.subsample)


def implicit_fragments(triangles: Sequence[tuple[int, int, tuple[tuple[fractions.Fraction, fractions.Fraction], ...]]],
                       scene: Scene) -> matplotlib.axes.Axes:
    """Figure 6: the implicit-voids model's fragments in place (R19), one colour a generation.

    Parameters
    ----------
    triangles : sequence of (int, int, tuple of points)
        The fragments: id, generation, exact vertices.
    scene : triclast.scene.Scene
        The run's scene (the solid array's size).

    Returns
    -------
    matplotlib.axes.Axes
        The figure's axes.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from triclast.implicit import ImplicitModel
    >>> _, fragments = ImplicitModel(2, 2, m=3.0, a=3.0, K=3e-4, e0=0.8, seed=1).run(passes=3)
    >>> ax = implicit_fragments(fragments, Scene(nx=2, ny=2))
    >>> len(ax.collections[0].get_paths()) == len(fragments)
    True
    >>> plt.close(ax.figure)
    """
    from triclast import plot

    ax = plot.axes(None, (4.8, 4.2))
    plot.draw_triangles(triangles, scene.nx, scene.ny, ax=ax, linewidth=0.05)
    return ax


def implicit_compression(icurve: Sequence[Mapping[str, Any]], opt: PaperOptions) -> matplotlib.axes.Axes:
    """Figure 7: the implicit model's compression curve by the work equation (R19, the paper's eq. 5).

    Parameters
    ----------
    icurve : sequence of mapping
        The implicit model's level points (``stress``, ``void_ratio``).
    opt : PaperOptions
        The run's options (the work equation's K and e0).

    Returns
    -------
    matplotlib.axes.Axes
        The figure's axes, stress on a log scale.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from triclast.implicit import ImplicitModel
    >>> curve, _ = ImplicitModel(2, 2, m=3.0, a=3.0, K=3e-4, e0=0.8, seed=1).run(passes=3)
    >>> ax = implicit_compression(curve, PaperOptions(fig4=False))
    >>> ax.get_xscale(), len(ax.get_lines()[0].get_xdata()) == len(curve)
    ('log', True)
    >>> plt.close(ax.figure)
    """
    from triclast import plot

    ax = plot.draw_compression_curve(icurve, ax=plot.axes(None, (4.6, 3.2)),
                                     label=r"work equation $de = (K/\sigma)\,\sum_r B_r d_r$ (implicit voids)")
    log_ticks(ax)  # again: the span is known now
    ax.legend()
    return ax


# ------------------------------------------------------------------ helpers
def _has_x(ax: matplotlib.axes.Axes) -> bool:
    """True when some line or collection on *ax* has a positive x (a log axis can show it)."""
    import numpy as np

    for line in ax.get_lines():
        if line.get_transform() != ax.transData:  # axhline and the like: x in axes units
            continue
        x = np.asarray(line.get_xdata(), dtype=float)
        if x.size and np.nanmax(x) > 0:
            return True
    return any(len(c.get_paths()) for c in ax.collections)


def _log_x(ax: matplotlib.axes.Axes, empty: str = "no completed stress level: nothing to draw") -> bool:
    """A log x axis with plain ticks, or, on an axis with no data, a note saying so."""
    if _has_x(ax):
        ax.set_xscale("log")
        log_ticks(ax)
        return True
    ax.set_xscale("linear")
    ax.text(0.5, 0.5, empty, ha="center", va="center", transform=ax.transAxes, fontsize=8)
    return False


def _band(ax: matplotlib.axes.Axes, curves: Iterable[tuple[Sequence[float], Sequence[float]]], color: str = BAND_COLOR,
          label: str | None = None,
          log_x: bool = True, npts: int = 300, hold_from: bool = True) -> None:
    """Median and 5-95 % band of step curves (x ascending) over seeds; nothing for fewer than two curves.

    With *hold_from*, every curve starts at the smallest first x of them all
    with its own first value: below the stress of its first fracture a run
    is still its loose sample.  After its last point a curve is undefined:
    the median is solid while every seed is there, dashed where some have
    stopped (a label at the end says how many remain), and the band stops
    where fewer than half are left (:func:`triclast.ensemble.band`).
    """
    import numpy as np

    from triclast.ensemble import band, defined

    curves = [c for c in curves if len(c[0])]
    if hold_from and curves:
        x0 = min(c[0][0] for c in curves)
        curves = [([x0] + list(xs), [ys[0]] + list(ys)) if xs[0] > x0 else (xs, ys) for xs, ys in curves]
    if len(curves) < 2:
        return
    xs = [x for c in curves for x in c[0]]
    lo, hi = min(xs), max(xs)
    grid = np.geomspace(lo, hi, npts) if log_x and lo > 0 and hi > lo else np.linspace(lo, hi, npts)
    med, p5, p95 = band(curves, grid)
    n = defined(curves, grid)
    total = len(curves)
    ax.fill_between(grid, p5, p95, color=color, alpha=0.22, lw=0, label=f"5-95 % of {total} seeds")
    every = np.where(n == total, med, np.nan)
    some = np.where((n < total) & ~np.isnan(med), med, np.nan)
    # the dashed part starts where the solid one ends, so that the line is unbroken
    k = int(np.argmax(n < total)) if np.any(n < total) else None
    if k is not None and k > 0 and not np.isnan(med[k - 1]):
        some[k - 1] = med[k - 1]
    ax.plot(grid, every, color=color, lw=2.0, label=label or f"median of {total} seeds")
    if np.any(~np.isnan(some)):
        ax.plot(grid, some, color=color, lw=1.4, ls="--", label="  median where some seeds have stopped")
        last = int(np.flatnonzero(~np.isnan(med))[-1])
        ax.annotate(f"n = {n[last]} of {total}", (grid[last], med[last]), fontsize=6.5, color=color,
                    xytext=(2, 2), textcoords="offset points")


def _seeds_text(everyone: Sequence[Mapping[str, Any]]) -> str:
    seeds = [r["seed"] for r in everyone]
    return f"seeds {seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else "seeds " + ", ".join(map(str, seeds))


def _e_curve(run: Mapping[str, Any], key: str = "fixed", relative: bool = False) -> tuple[list[float], list[float]]:
    """(stress, e) step curve of a run's reading *key*, from the loose sample at the first level's stress."""
    rd = run["readings"] or []
    if len(rd) < 2:
        return [], []
    e0 = rd[0][key]
    pts = [r for r in rd[1:] if r[key] is not None]
    xs = [pts[0]["stress"]] + [r["stress"] for r in pts]
    ys = [e0] + [r[key] for r in pts]
    if relative:
        ys = [y - e0 for y in ys]
    return xs, ys


# ---------------------------------------------------------------- figure 4
def average_porosity(scene: Scene, opt: PaperOptions, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]]) -> matplotlib.axes.Axes:
    """Figure 4: the mean porosity of each layer over each period of the long initialisation (with a band over seeds).

    Ten profiles that nearly coincide cannot be told apart by colour: the
    first period and the last are drawn in colours of their own, the
    periods between as thin grey lines, their spread shaded and their mean
    as a thick line; the periods' spread is the figure's point.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (its layers and sub-sample).
    opt : PaperOptions
        The run's options.
    me : mapping
        This run's data: ``fig4`` (:func:`triclast.paper.analysis.read_fig4`) and ``seed``.
    everyone : sequence of mapping
        Every seed's data (the band, with two or more that ran the study).

    Returns
    -------
    matplotlib.axes.Axes
        The figure's axes: porosity against height.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> me = {"seed": 1, "fig4": [("1-2", [0.5] * 20), ("3-4", [0.25] * 20), ("5-6", [0.125] * 20)]}
    >>> ax = average_porosity(Scene(nx=2, ny=2), PaperOptions(), me, [me])
    >>> [t.get_text() for t in ax.get_legend().get_texts()][-3:]
    ['first period: 1-2', 'last period: 5-6', 'mean of the 3 periods']
    >>> plt.close(ax.figure)
    """
    import numpy as np

    fig, (ax,) = subplots(figsize=(4.8, 4.4))
    n = scene.layers
    mids = [(k + 0.5) * scene.H / n for k in range(n)]
    periods = me["fig4"]
    profs = np.array([prof for _, prof in periods], dtype=float)
    others = [r["fig4"] for r in everyone if r["fig4"]]
    if len(others) > 1:
        means = np.array([np.mean([p for _, p in f], axis=0) for f in others])
        ax.fill_betweenx(mids, np.percentile(means, 5, axis=0), np.percentile(means, 95, axis=0), color=BAND_COLOR,
                         alpha=0.25, lw=0, label=f"5-95 % of {len(others)} seeds (mean of all periods)")
        ax.plot(np.median(means, axis=0), mids, color=BAND_COLOR, lw=2.2, label="median of the seeds")
    if len(periods) > 2:
        ax.fill_betweenx(mids, profs.min(axis=0), profs.max(axis=0), color="tab:blue", alpha=0.12, lw=0,
                         label=f"range of the {len(periods)} periods")
        for i, (_, prof) in enumerate(periods[1:-1]):
            ax.plot(prof, mids, color="0.55", lw=0.5, label=f"periods {periods[1][0]} to {periods[-2][0]}" if i == 0 else None)
    first, last = periods[0], periods[-1]
    ax.plot(first[1], mids, "o-", ms=2.5, lw=0.9, color="tab:orange", label=f"first period: {first[0]}")
    if len(periods) > 1:
        ax.plot(last[1], mids, "s-", ms=2.5, lw=0.9, color="tab:purple", label=f"last period: {last[0]}")
    ax.plot(profs.mean(axis=0), mids, color="k", lw=1.8, label=f"mean of the {len(periods)} periods")
    mark_subsample(ax, 1.0, scene.H, scene.subsample)  # the label outside the frame, away from the data
    ax.set_xlim(0, 1)
    ax.set_ylim(0, scene.H)
    ax.set_xlabel(POROSITY_LABEL)
    ax.set_ylabel(HEIGHT_LABEL)
    ax.legend(title=f"iterations (seed {me['seed']})", loc="center right")
    return ax


# ---------------------------------------------------------------- figure 7b
def _work_equation_figure(scene: Scene, opt: PaperOptions, me: Mapping[str, Any], an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    fig, (a1, a2) = subplots(2, 1, figsize=(5.4, 6.2))  # stacked: the legends need the width
    we = me["work_equation"] or []
    ic = me["implicit_compression"] or []
    rd = me["readings"] or []
    w = an["this"].get("work") or {}
    if we and rd:
        e0 = rd[0]["fixed"]
        xs = [we[0]["stress"]] + [r["stress"] for r in we]
        ya = [e0] + [r["e_area"] for r in we]
        yw = [e0] + [r["e_work"] for r in we] if w.get("K") is not None else None
        a1.step(xs, ya, where="post", color=SEED_COLOR, lw=1.5, label="from areas (figure 9)")
        if yw:
            a1.step(xs, yw, where="post", color="tab:red", lw=1.5,
                    label=f"eq. 4 form on the sub-sample's own fractures, $K$ = {w['K']:.3g} (fitted to the total)")
        total = ya[-1] - e0
        if total:
            a2.step(xs, [(y - e0) / total for y in ya], where="post", color=SEED_COLOR, lw=1.5, label="from areas")
            if yw:
                a2.step(xs, [(y - e0) / total for y in yw], where="post", color="tab:red", lw=1.5, label="eq. 4 form, same K")
        if ic and ic[-1]["void_ratio"] != opt.e0:
            itot = ic[-1]["void_ratio"] - opt.e0
            a2.semilogx([p["stress"] for p in ic], [(p["void_ratio"] - opt.e0) / itot for p in ic], color="tab:green", lw=1.2,
                        ls="--", label="implicit model, eq. 5 (figure 7)")
        for ax in (a1, a2):
            ax.set_xlabel(SIGMA)
        _log_x(a1)
        # a sub-sample whose e never changes has no shape to normalise (only the implicit model's, when drawn)
        _log_x(a2, "no completed stress level: nothing to draw" if total else "e does not change: no shape to normalise")
        a2.axhline(0, color="0.6", lw=0.5)
        a2.axhline(1, color="0.6", lw=0.5)
        a1.set_ylabel(E_LABEL)
        a2.set_ylabel(r"$(e - e_0)$ / its final change")
        a1.set_title(f"(a) the sub-sample (seed {me['seed']}): the same fractures, two ways to $e$")
        a2.set_title("(b) normalised: the shapes alone (0 at the start, 1 at the end)")
        a1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.17), frameon=False, borderaxespad=0)  # the curves fill (a)
        if a2.get_legend_handles_labels()[1]:
            a2.legend(loc="best")
    fig.tight_layout()
    return a1


# ---------------------------------------------------------------- figure 8
def _compressed_sample(scene: Scene, folder: RunFolder, me: Mapping[str, Any], an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    import numpy as np

    from triclast import plot
    from triclast.io import load_state

    final = load_state(folder.path / "state_final.json")
    early_path = folder.path / ITERATION_STATE
    early = load_state(early_path) if early_path.exists() else None
    fig, axes = subplots(1, 3, figsize=(FULL, 2.75), gridspec_kw={"wspace": 0.38})
    gmax = max(t.r for t in final)
    k = PAPER_ITERATIONS - scene.iterations
    curve = me["curve"]
    passes = curve[-1]["pass"] if curve else 0
    # one colour a generation, the same in the three panels (the finest of the final state)
    lw = 0.05
    if early is not None:
        plot.draw_sample(early, ax=axes[0], color_by="generation", linewidth=lw, top_generation=gmax)
        mark_subsample(axes[0], early.W, early.H, scene.subsample, text=False)  # no room for the label between panels
        axes[0].set_title(f"(a) {scene.iterations} + {k} = {PAPER_ITERATIONS} iterations\n{len(early)} triangles")
    else:
        axes[0].text(0.5, 0.5, f"the run stopped before pass {k}\n({scene.iterations} + {k} = {PAPER_ITERATIONS} iterations)",
                     ha="center", va="center", transform=axes[0].transAxes)
        axes[0].set_axis_off()
    plot.draw_sample(final, ax=axes[1], color_by="generation", linewidth=lw, top_generation=gmax)
    mark_subsample(axes[1], final.W, final.H, scene.subsample, text=False)
    coll = axes[1].collections[0]
    axes[1].set_title(f"(b) at the stop, {passes} passes\n{len(final)} triangles (the paper: 2083)")
    # (c): a close-up around the finest fragments
    finest = [t for t in final if t.r == gmax]
    inv = 1.0 / final.one
    cx = float(np.mean([(t.c[0] + t.c[2] + t.c[4]) * inv / 3 for t in finest])) % final.W
    cy = float(np.mean([(t.c[1] + t.c[3] + t.c[5]) * inv / 3 for t in finest]))
    half = 1.0
    x0 = min(max(cx - half, 0), final.W - 2 * half)
    y0 = max(cy - half, 0)
    from matplotlib.collections import PolyCollection
    from matplotlib.transforms import Bbox

    plot.draw_sample(final, ax=axes[2], color_by="generation", linewidth=0.15, frame=False, top_generation=gmax)
    # only the triangles in the close-up's window: a vector file writes every path, seen or not
    close = axes[2].collections[0]
    assert isinstance(close, PolyCollection)  # draw_sample's first collection: the triangles
    paths, gens = close.get_paths(), np.asarray(close.get_array())
    seen = [i for i, pth in enumerate(paths) if pth.get_extents().overlaps(Bbox.from_extents(x0, y0, x0 + 2 * half, y0 + 2 * half))]
    close.set_verts([paths[i].vertices for i in seen])
    close.set_array(gens[seen])
    axes[2].set_xlim(x0, x0 + 2 * half)
    axes[2].set_ylim(y0, y0 + 2 * half)
    axes[2].set_title(f"(c) close-up of (b)\nfinest: $r = {gmax}$, $d = {2 ** (-gmax / 2):.3f}\\,d_0$")
    from matplotlib.patches import Rectangle

    axes[1].add_patch(Rectangle((x0, y0), 2 * half, 2 * half, fc="none", ec="tab:orange", lw=1.0, zorder=6))
    for spine in axes[2].spines.values():  # the close-up framed in the colour of its square in (b)
        spine.set_edgecolor("tab:orange")
        spine.set_linewidth(1.2)
    for y in (float(scene.subsample[0]) * scene.H, float(scene.subsample[1]) * scene.H):
        if y0 < y < y0 + 2 * half:
            axes[2].axhline(y, color="tab:red", ls="--", lw=1.0)
    plot.generation_colorbar(coll, axes, gmax, shrink=0.9, pad=0.02, fraction=0.03)
    shown = axes[1]
    return shown


def load_figure(scene: Scene, folder: RunFolder, me: Mapping[str, Any]) -> matplotlib.axes.Axes:
    """Figure 8b: the compressed sample coloured by the load each triangle carries, and how the loads are spread.

    The load paths of docs/model.md R22-R25 on the final state: under
    the ``load-paths`` rule the loads the next pass would decide by; under
    the fair share the loads the triangles would carry, which decide
    nothing there and show where the load goes.  (b) the distribution of
    the stress factors f = load / width of the loaded triangles, P(F >= f)
    on a log scale against f, beside an exponential of the same mean (the
    tail of the q-model's forces).

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (its stress rule and sub-sample).
    folder : triclast.runfolder.RunFolder
        The run's folder, holding ``state_final.json``.
    me : mapping
        This run's data (not read here).

    Returns
    -------
    matplotlib.axes.Axes
        Panel (a)'s axes.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import matplotlib.pyplot as plt
    >>> from triclast.io import save_state
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "run", command="paper") as rf:
    ...         save_state(rf.file("state_final.json"), State.solid(2, 2))
    ...         ax = load_figure(Scene(nx=2, ny=2), rf, {})
    >>> ax.get_title()
    '(a) 8 triangles, fair-share: 0 (0 %) carry no load'
    >>> plt.close(ax.figure)
    """

    from triclast import plot
    from triclast.effects.loads import LoadPaths
    from triclast.io import load_state

    final = load_state(folder.path / "state_final.json")
    lp = LoadPaths(final)
    lp.update()
    fig, axes = subplots(1, 2, figsize=(FULL, 3.6), gridspec_kw={"wspace": 0.3, "width_ratios": [1, 1]})
    plot.draw_sample(final, ax=axes[0], color_by="load", loads=lp.load, linewidth=0.05)
    fig.colorbar(axes[0].collections[0], ax=axes[0], orientation="horizontal", label=plot.LOAD_LABEL, shrink=0.85,
                 pad=0.2, aspect=30)
    mark_subsample(axes[0], final.W, final.H, scene.subsample, text=False)
    zero = sum(1 for v in lp.load.values() if v == 0)
    rule = scene.stress_rule
    axes[0].set_title(f"(a) {len(final)} triangles, {rule}: {zero} ({100 * zero / max(1, len(final)):.0f} %) carry no load",
                      fontsize=8)
    draw_stress_factors([v for v in lp.factors.values() if v > 0], axes[1])
    axes[1].set_title("(b) the spread of the local stress", fontsize=8)
    return axes[0]


def draw_stress_factors(factors: Sequence[float], ax: matplotlib.axes.Axes) -> None:
    """Figure 8b (b): P(F >= f) of the loaded triangles' stress factors, beside an exponential of the same mean.

    The legend goes in the first corner where it covers neither curve
    (both fall to the right, so the lower left is usually free), else
    beside the axes.

    Parameters
    ----------
    factors : sequence of float
        The loaded triangles' stress factors f (local stress / σ, R25); none: only the axis labels.
    ax : matplotlib.axes.Axes
        The panel to draw on.

    Returns
    -------
    None

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_stress_factors([0.5, 1.0, 1.0, 2.0], ax)
    >>> [t.get_text() for t in ax.get_legend().get_texts()], ax.get_xscale()
    (['4 loaded triangles', 'exponential, mean 1.12'], 'log')
    >>> plt.close(fig)
    """
    import numpy as np

    f = np.sort(np.asarray(factors, dtype=float))
    if len(f):
        ccdf = 1.0 - np.arange(len(f)) / len(f)
        ax.step(f, ccdf, where="post", color=SEED_COLOR, label=f"{len(f)} loaded triangles")
        x = np.geomspace(f[0], f[-1], 200)
        ax.plot(x, np.exp(-x / f.mean()), color=BAND_COLOR, ls="--", lw=1.0, label=f"exponential, mean {f.mean():.3g}")
        ax.axvline(1.0, color="0.6", lw=0.8, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(0.5 / len(f), 1.5)
        _legend_clear_of_lines(ax, fontsize=7)
    ax.set_xlabel(r"stress factor $f$: local stress / $\sigma$ (dotted: the fair share, 1)")
    ax.set_ylabel(r"share of loaded triangles with $F \geq f$")


def _line_points(ax: matplotlib.axes.Axes, per_segment: int = 20) -> numpy.typing.NDArray[numpy.float64]:
    """The display coordinates of every labelled line of *ax* as drawn (steps with their corners), densely sampled."""
    import numpy as np

    out = [np.empty((0, 2))]
    for line in ax.get_lines():
        if str(line.get_label()).startswith("_"):
            continue
        x, y = (np.asarray(v, dtype=float) for v in line.get_data())
        if line.get_drawstyle() == "steps-post" and len(x) > 1:
            x, y = np.repeat(x, 2)[1:], np.repeat(y, 2)[:-1]
        xy = ax.transData.transform(np.column_stack([x, y]))
        t = np.linspace(0.0, 1.0, per_segment, endpoint=False)[:, None, None]
        out.append((xy[:-1] + t * (xy[1:] - xy[:-1])).reshape(-1, 2))
        out.append(xy[-1:])
    return np.concatenate(out)


def _legend_clear_of_lines(ax: matplotlib.axes.Axes, **kw: Any) -> matplotlib.legend.Legend:
    """A legend in the first corner of *ax* where it covers no labelled line, else beside the axes, on the right."""
    import matplotlib.figure

    fig = ax.get_figure(root=True)
    assert isinstance(fig, matplotlib.figure.Figure)
    fig.draw_without_rendering()  # the limits autoscaling gives, and the layout, before anything is measured
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    points = _line_points(ax)
    for loc in ("lower left", "upper right", "lower right", "upper left"):
        leg = ax.legend(loc=loc, **kw)
        box = leg.get_window_extent(renderer)
        if not ((points[:, 0] >= box.x0) & (points[:, 0] <= box.x1) & (points[:, 1] >= box.y0)
                & (points[:, 1] <= box.y1)).any():
            return leg
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), **kw)


# ---------------------------------------------------------------- figure 9
def _compression_curve(scene: Scene, opt: PaperOptions, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                      an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    many = len(everyone) > 1
    fig, axes = subplots(3, 1, figsize=(5.2, 7.0), sharex=True, gridspec_kw={"height_ratios": [1.1, 1, 1.1]})
    a, b, c = axes
    story = an["this"]["story"]
    xs, ys = _e_curve(me)
    if many:
        _band(a, [_e_curve(r) for r in everyone])
        _band(b, [_e_curve(r, relative=True) for r in everyone])
    a.step(xs, ys, where="post", color=SEED_COLOR, lw=1.4, label=f"seed {me['seed']} (points: levels)")
    a.plot(xs[1:], ys[1:], ".", ms=2.5, color=SEED_COLOR)
    top = max([y for _, e in ([_e_curve(r) for r in everyone]) for y in e] + [0.05])
    a.set_ylim(0, 1.2 * top)
    a.set_ylabel(E_LABEL)
    a.set_title("(a) void ratio of the sub-sample, from areas (axis from $e$ = 0)")
    if a.get_legend_handles_labels()[0]:
        a.legend(loc="lower left")
    dx, dy = _e_curve(me, relative=True)
    b.step(dx, dy, where="post", color=SEED_COLOR, lw=1.4, label=f"seed {me['seed']}")
    b.axhline(0, color="0.6", lw=0.5)
    b.set_ylabel(DE_LABEL)
    if story:
        b.set_title(f"(b) its change, magnified: flat over the first {100 * story['flat_until']:.0f} % of $\\log\\sigma$, "
                    f"net {-story['net']:+.4f}")
    if b.get_legend_handles_labels()[0]:
        b.legend(loc="lower left")
    # (c): cumulative flow of solid area across the window's bounds
    from triclast.paper.analysis import FLOW_KEYS, level_flow

    lv = level_flow(me["flow"])
    if lv:
        s = [lv[0]["stress"]] + [r["stress"] for r in lv]
        style = {"in_top_fragments": ("in at the top: fragments", "tab:red", "-"),
                 "in_top_whole": ("in at the top: whole triangles", "tab:orange", "-"),
                 "out_bottom_fragments": ("out at the bottom: fragments", "tab:purple", "-"),
                 "out_bottom_whole": ("out at the bottom: whole triangles", "tab:brown", "-")}
        for k in FLOW_KEYS:
            acc, ys_ = 0.0, [0.0]
            for r in lv:
                acc += r[k]
                ys_.append(acc if k.startswith("in") else -acc)
            lab, col, ls = style[k]
            c.step(s, ys_, where="post", color=col, ls=ls, lw=1.1, label=lab)
        net, ys_ = 0.0, [0.0]
        for r in lv:
            net += r["in_top_whole"] + r["in_top_fragments"] - r["out_bottom_whole"] - r["out_bottom_fragments"]
            ys_.append(net)
        c.step(s, ys_, where="post", color="k", lw=1.8, label="net gain of the sub-sample's solid")
        if many:
            curves: list[tuple[list[float], list[float]]] = []
            for run in everyone:
                q = level_flow(run["flow"])
                if q:
                    acc, yy = 0.0, [0.0]
                    for p in q:
                        acc += p["in_top_whole"] + p["in_top_fragments"] - p["out_bottom_whole"] - p["out_bottom_fragments"]
                        yy.append(acc)
                    curves.append(([q[0]["stress"]] + [p["stress"] for p in q], yy))
            _band(c, curves, label="net gain: median of the seeds")
    c.axhline(0, color="0.6", lw=0.5)
    c.set_ylabel(r"solid area / $d_0^2$ (cumulative)")
    c.set_title("(c) what moves $e$: solid crossing the sub-sample's top (+) and bottom (−)")
    if c.get_legend_handles_labels()[0]:
        c.legend(loc="best")  # where no curve runs (the early, flat part of a run, mostly)
    c.set_xlabel(SIGMA)
    # the three panels share x: one decision for all
    if any(_has_x(ax) for ax in (a, b, c)):
        c.set_xscale("log")
        log_ticks(c)
    else:
        for ax in (a, b, c):
            ax.text(0.5, 0.5, "no completed stress level: nothing to draw", ha="center", va="center",
                    transform=ax.transAxes, fontsize=8)
    fig.align_ylabels(axes)
    fig.tight_layout()
    return a


def _readings_figure(scene: Scene, opt: PaperOptions, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                    an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    fig, axes = subplots(3, 1, figsize=(5.4, 7.6), sharex=True)  # three stacked panels: their legends need the width
    many = len(everyone) > 1
    colors = {"fixed": "tab:blue", "moving": "tab:orange", "whole": "tab:green"}
    lo_, hi_ = (float(v) * 100 for v in scene.subsample)
    labels = {"fixed": f"window fixed at initialisation, {lo_:g}-{hi_:g} % of $H$ (R13)",
              "moving": f"window at {lo_:g}-{hi_:g} % of the surface height",
              "whole": "whole sample below its surface"}
    styles = {"fixed": ("-", 2.6), "moving": ("--", 1.4), "whole": (":", 1.8)}
    for k in ("fixed", "moving", "whole"):
        ls, lw = styles[k]
        xs, ys = _e_curve(me, k)
        axes[0].step(xs, ys, where="post", color=colors[k], ls=ls, lw=lw, label=labels[k])
        dx, dy = _e_curve(me, k, relative=True)
        axes[1].step(dx, dy, where="post", color=colors[k], ls=ls, lw=1.0 if many else lw, label=f"seed {me['seed']}")
        if many:
            _band(axes[1], [_e_curve(r, k, relative=True) for r in everyone], color=colors[k],
                  label=f"median of {len(everyone)} seeds")
    axes[0].set_ylabel(E_LABEL)
    axes[0].set_ylim(0, None)
    axes[0].legend(loc="best")
    axes[0].set_title(f"(a) seed {me['seed']}: three readings of $e$ of the sub-sample")
    axes[1].axhline(0, color="0.6", lw=0.5)
    axes[1].set_ylabel(DE_LABEL)
    axes[1].set_title("(b) the change of each from the loose sample" + (f" (seed {me['seed']} and {len(everyone)} seeds)"
                                                                         if many else ""))
    from matplotlib.artist import Artist
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list[Artist] = [Line2D([], [], color=colors[k], ls=styles[k][0], lw=1.5, label=k) for k in ("fixed", "moving", "whole")]
    if many:
        handles += [Line2D([], [], color="0.3", lw=1.0, label=f"thin: seed {me['seed']}"),
                    Line2D([], [], color="0.3", lw=2.0, label=f"thick: median of {len(everyone)} seeds"),
                    Line2D([], [], color="0.3", lw=1.4, ls="--", label="dashed: some seeds have stopped"),
                    Patch(color="0.3", alpha=0.22, label="shaded: 5-95 %")]
    axes[1].legend(handles=handles, loc="best")
    # (c): the whole sample's settlement, pass by pass
    c = axes[2]
    st = me["settlement"] or []
    if len(st) > 1:
        first = st[0]
        xs = [st[1]["stress"]] + [r["stress"] for r in st[1:]]
        for key, col, lab in (("centroid", "k", "centroid of the solid"), ("surface", "tab:green", "surface (mean top of solid)"),
                              ("top", "tab:red", "highest point")):
            c.step(xs, [0.0] + [r[key] - first[key] for r in st[1:]], where="post", color=col, lw=1.4 if key != "top" else 1.0,
                   ls="-" if key != "top" else ":", label=f"{lab}, seed {me['seed']}")
        if many:
            curves = []
            for run in everyone:
                q = run["settlement"] or []
                if len(q) > 1:
                    curves.append(([q[1]["stress"]] + [r["stress"] for r in q[1:]],
                                   [0.0] + [r["centroid"] - q[0]["centroid"] for r in q[1:]]))
            _band(c, curves, label="centroid: median of the seeds")
    c.axhline(0, color="0.6", lw=0.5)
    c.set_ylabel(r"fall / $d_0$ (from the loose sample)")
    c.set_title("(c) the whole sample's settlement, after every pass")
    if c.get_legend_handles_labels()[0]:
        c.legend(loc="best")
    for ax in axes:
        _log_x(ax)
    c.set_xlabel(SIGMA)
    fig.align_ylabels(axes)
    fig.tight_layout()
    shown = axes[0]
    return shown


def _from_yield_figure(scene: Scene, opt: PaperOptions, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                      an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    """Figure 9c: the compression curve from yield, e - e(σ_y) against σ/σ_y, for the fixed window and the whole sample."""
    from triclast.paper.analysis import MAIN_YIELD, YIELD_LABELS, yields

    fig, axes = subplots(1, 2, figsize=(FULL, 3.2), sharex=True)
    many = len(everyone) > 1

    def curve(run: Mapping[str, Any], key: str, label: str = MAIN_YIELD) -> tuple[list[float], list[float]]:
        y = yields(run["flow"], run["loose_triangles"]).get(label)
        xs, ys = _e_curve(run, key)
        if y is None or not xs:
            return [], []
        sy = y["stress"]
        before = [e for x, e in zip(xs, ys) if x < sy]
        e_y = before[-1] if before else ys[0]
        pts = [(x / sy, e - e_y) for x, e in zip(xs, ys) if x >= sy]
        return [1.0] + [p[0] for p in pts], [0.0] + [p[1] for p in pts]

    for ax, key, name in ((axes[0], "fixed", "the sub-sample (fixed window, R13)"),
                          (axes[1], "whole", "the whole sample below its surface")):
        xs, ys = curve(me, key)
        if xs:
            ax.step(xs, ys, where="post", color=SEED_COLOR, lw=1.4, label=f"seed {me['seed']}, yield at {MAIN_YIELD}")
        ymine = yields(me["flow"], me["loose_triangles"])
        main = ymine.get(MAIN_YIELD)
        for label, style in zip(YIELD_LABELS, (":", None, "-.")):
            other = ymine.get(label)
            if style is None or main is None or other is None:
                continue
            ax.axvline(other["stress"] / main["stress"], color="0.4", ls=style, lw=0.9,
                       label=f"yield by the {label} rule (seed {me['seed']})")
        if many:
            _band(ax, [curve(r, key) for r in everyone], hold_from=False)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_xlabel(f"stress from yield $\\sigma/\\sigma_y$ ($\\sigma_y$: {MAIN_YIELD} of the initial triangles broken)")
        ax.set_ylabel(r"$e - e(\sigma_y)$")
        ax.set_title(f"{'(a)' if key == 'fixed' else '(b)'} {name}")
        if _log_x(ax, "no run reaches the yield") and ax.get_legend_handles_labels()[1]:
            ax.legend(loc="best")
    fig.tight_layout()
    return axes[0]


# ---------------------------------------------------------------- figure 10
def _grading_figure(scene: Scene, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                   an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    import numpy as np

    fig, (ax,) = subplots(figsize=(4.8, 3.4))
    g = me["grading"] or []
    if len(everyone) > 1:
        depth = max(max((r["generation"] for r in run["grading"] or ()), default=0) for run in everyone) + 1
        vals = np.full((len(everyone), depth), np.nan)
        for i, run in enumerate(everyone):
            pct = {r["generation"]: r["percent_finer"] for r in run["grading"] or ()}
            last = 100.0
            for j in range(depth):
                # a size absent from a run: as many finer as at the next larger size present, or 0 below the finest
                if j in pct:
                    last = pct[j]
                    vals[i, j] = last
                else:
                    vals[i, j] = 0.0 if j > max(pct, default=-1) else last
        sizes = 2.0 ** (-np.arange(depth) / 2)
        ax.fill_between(sizes, np.percentile(vals, 5, axis=0), np.percentile(vals, 95, axis=0), color=BAND_COLOR, alpha=0.22,
                        lw=0, label=f"5-95 % of {len(everyone)} seeds")
        ax.plot(sizes, np.median(vals, axis=0), color=BAND_COLOR, lw=2, label=f"median of {len(everyone)} seeds")
    ax.semilogx([r["size"] for r in g], [r["percent_finer"] for r in g], marker="o", ms=4, color=SEED_COLOR,
                label=f"seed {me['seed']}")
    ax.set_xlabel(SIZE_LABEL)
    ax.set_ylabel(r"finer by number: triangles of size $\leq d$ (%)")
    ax.set_ylim(0, 105)
    if _log_x(ax, "no triangle in the sub-sample"):
        ax.legend()
    return ax


def _fit_label(fit: Any) -> str:
    """A legend entry for a :class:`~triclast.measures.FractalFit`: its D, or 'no power law' and why (never a D then)."""
    where = f"$d$ = {fit.d_min:.3g}-{fit.d_max:.3g} $d_0$, {fit.decades:.2f} decade, $R^2$ = {fit.r2:.3f}"
    if fit.D is not None:
        return f"fit over {where}:\n$D$ = {fit.D:.2f}"
    return f"range {where}:\nno power law, {fit.reason}"


def _fractal_figure(scene: Scene, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                   an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    import numpy as np

    from triclast.measures import fractal_fit, grading_points

    fig, axes = subplots(1, 2, figsize=(FULL, 3.4), gridspec_kw={"wspace": 0.34})
    grading = [(r["generation"], r["size"], r["count"]) for r in me["grading"] or ()]
    igrading = [(r["generation"], r["size"], r["count"]) for r in me["implicit_grading"] or ()]
    boot = an.get("fractal_bootstrap") or {}
    for ax, form in zip(axes, ("number", "mass")):
        for rows, name, col, mk in ((grading, f"explicit, sub-sample (seed {me['seed']})", SEED_COLOR, "o"),
                                    (igrading, "implicit model, whole array", "tab:green", "s")):
            pts = [p for p in grading_points(rows, form) if p[1] > 0]
            if not pts:
                continue
            fit = fractal_fit(rows, form)
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], mk, ms=4, color=col, mfc="none", label=name)
            if fit:
                inside = [p for p in pts if fit.d_min <= p[0] <= fit.d_max]
                ds = [fit.d_min, fit.d_max]
                # the least-squares line over the rule's range: solid for a power law, dotted for none
                b, a0 = np.polyfit(np.log([p[0] for p in inside]), np.log([p[1] for p in inside]), 1)
                ax.loglog(ds, np.exp(a0 + b * np.log(ds)), "-" if fit.power_law else ":", color=col, lw=2.2, alpha=0.8,
                          label=_fit_label(fit))
        ax.set_xlabel(SIZE_LABEL)
        if ax.get_legend_handles_labels()[0]:  # a run that broke nothing has no fragments to fit
            log_ticks(ax)
            ax.legend(loc="upper left", bbox_to_anchor=(-0.02, -0.15), frameon=False, fontsize=6.5, borderaxespad=0)
    from triclast.paper.report import boot_text

    axes[0].set_ylabel(r"$N(\geq d)$: triangles at least as large as $d$")
    axes[0].set_title(r"(a) number form: $N(\geq d) \propto d^{-D}$" + (f"\npooled seeds: {boot_text(boot.get('number'))}"
                                                                        if boot else ""))
    axes[1].set_ylabel(r"$A_d/A$: area share of the size class $d$")
    axes[1].set_title(r"(b) mass form, area per size class: $A_d/A \propto d^{\,2-D}$"
                      + (f"\npooled seeds: {boot_text(boot.get('mass'))}" if boot else ""))
    shown = axes[0]
    return shown


def _fractal_vs_stress(scene: Scene, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                      an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    from triclast.measures import FIT_MIN_DECADES, fractal_fit

    fig, (ax, bx) = subplots(2, 1, figsize=(5.2, 5.4), sharex=True)
    fh = [r for r in me["fractal_history"] or () if r["r2_number"] is not None]
    if fh:
        law = [r for r in fh if r["power_law"]]
        nolaw = [r for r in fh if not r["power_law"]]
        if law:
            ax.semilogx([r["stress"] for r in law], [r["D_number"] for r in law], "o", ms=3, color=SEED_COLOR,
                        label=f"explicit, sub-sample (seed {me['seed']}): a power law, its $D$")
        if nolaw:
            ax.semilogx([r["stress"] for r in nolaw], [-r["slope_number"] for r in nolaw], "o", ms=3, mfc="none",
                        color=SEED_COLOR, label=f"explicit, sub-sample (seed {me['seed']}): no power law, the fitted exponent")
        bx.semilogx([r["stress"] for r in fh], [r["decades"] for r in fh], "-", color=SEED_COLOR, lw=1.2,
                    label=f"explicit, sub-sample (seed {me['seed']})")
    ih = me["implicit_grading_history"] or []
    pts = []
    for row in ih:
        if row["stress"] is None:
            continue
        rows = [(int(k[3:]), 2.0 ** (-int(k[3:]) / 2), v) for k, v in row.items() if k.startswith("n_r") and v]
        fit = fractal_fit(rows)
        if fit:
            pts.append((row["stress"], -fit.slope, fit.power_law, fit.decades))
    if pts:
        for law_, mfc, lab in ((True, "tab:green", "a power law, its $D$"), (False, "none", "no power law, the fitted exponent")):
            sel = [p for p in pts if p[2] == law_]
            if sel:
                ax.semilogx([p[0] for p in sel], [p[1] for p in sel], "s", ms=3, mfc=mfc, color="tab:green",
                            label=f"implicit model, whole array: {lab}")
        bx.semilogx([p[0] for p in pts], [p[3] for p in pts], "--", color="tab:green", lw=1.2, label="implicit model")
    if len(everyone) > 1:
        curves = []
        for run in everyone:
            q = [r for r in run["fractal_history"] or () if r["r2_number"] is not None]
            if q:
                curves.append(([r["stress"] for r in q], [r["decades"] for r in q]))
        _band(bx, curves, label=f"explicit: median of {len(curves)} seeds", hold_from=False)
    bx.axhline(FIT_MIN_DECADES, color="tab:red", lw=0.8, ls="--", label="a power law needs a decade")
    bx.set_xlabel(SIGMA)
    ax.set_ylabel(r"exponent of $N(\geq d)$ over the fit range")
    bx.set_ylabel("sizes the fit range spans (decades)")
    for a_ in (ax, bx):
        if _log_x(a_, "no level has three sizes in the fit range: no fit"):
            a_.legend(loc="best", fontsize=6.5)
    ax.set_title("(a) the grading's exponent after every level: a $D$ only where filled")
    bx.set_title("(b) the fit range, largest size but one to the most numerous size")
    fig.tight_layout()
    return ax


# ---------------------------------------------------------------- figure 11
def _slices_figure(scene: Scene, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                  an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    import numpy as np

    fig, (ax,) = subplots(figsize=(5.6, 3.6))
    n = scene.slices
    w = scene.W / n
    xs = np.array([(k + 0.5) * w for k in range(n)])
    sl = [100 * r["porosity"] for r in me["slices"] or ()]
    sf = [100 * r["porosity"] for r in me["slices_full"] or ()]
    lo, hi = (float(v) * 100 for v in scene.subsample)
    bars = ((xs - w * 0.2, sl, SEED_COLOR, f"over the sub-sample's height ({lo:g}-{hi:g} % of $H$)"),
            (xs + w * 0.2, sf, "tab:orange", f"through the entire sample space ($0$ to $H$ = {scene.H:g} $d_0$)"))
    for x, ys, col, lab in bars:
        ax.bar(x, ys, width=w * 0.4, color=col, label=lab)
    top = max(sl + sf + [1.0])
    for x, ys, col, _ in bars:
        # a slice with no void has a bar of height 0: its value written where the bar would be
        for xi, yi in zip(x, ys):
            if yi == 0:
                ax.text(xi, 0.01 * top, "0", color=col, ha="center", va="bottom", fontsize=6.5, fontweight="bold")
    wide = [100 * r["porosity"] for r in me["slices_1d0"] or ()]
    if wide:
        ax.bar([k + 0.5 for k in range(len(wide))], wide, width=1.0, fill=False, edgecolor="k", lw=1.0,
               label="slices of 1 $d_0$ over the sub-sample's height (the slice-width test)")
        top = max([top] + wide)
    if len(everyone) > 1:
        for key, dx, col in (("slices", -0.2, "k"), ("slices_full", 0.2, "k")):
            vals = np.array([[100 * r["porosity"] for r in run[key]] for run in everyone if run[key]])
            if len(vals) > 1:
                med = np.median(vals, axis=0)
                ax.errorbar(xs + w * dx, med, yerr=[med - np.percentile(vals, 5, axis=0), np.percentile(vals, 95, axis=0) - med],
                            fmt="_", color=col, ms=6, lw=0.8, capsize=1.5,
                            label=f"median and 5-95 % of {len(vals)} seeds" if key == "slices" else None)
                top = max(top, float(np.percentile(vals, 95, axis=0).max()))
    ax.set_xlabel(f"slice position $x/d_0$ ({n} slices of width {w:g} $d_0$)")
    ax.set_ylabel(r"porosity $n$ (% void)")
    ax.set_xlim(0, scene.W)
    ax.set_ylim(0, 1.05 * top)
    sl_ = an["this"].get("slices") or {}
    # above the bars, never over them; the coefficients of variation as its title
    ax.legend(loc="lower left", bbox_to_anchor=(0, 1.01), ncol=1, frameon=False, borderaxespad=0, alignment="left",
              title=f"seed {me['seed']}: CV {_g(sl_.get('cv'))} ({w:g} $d_0$ wide), {_g(sl_.get('cv_1d0'))} (1 $d_0$ wide)")
    return ax


def _layers_figure(scene: Scene, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]],
                  an: Mapping[str, Any]) -> matplotlib.axes.Axes:
    fig, (ax,) = subplots(figsize=(4.4, 4.2))
    n = scene.layers
    mids = [(k + 0.5) * scene.H / n for k in range(n)]
    if me["layers_loose"]:
        ax.plot(me["layers_loose"], mids, "o-", ms=3, color="0.5", label=f"loose sample (after {scene.iterations} iterations)")
    if me["layers_final"]:
        ax.plot([r["porosity"] for r in me["layers_final"]], mids, "o-", ms=3, color=SEED_COLOR, label="after the compression")
    mark_subsample(ax, 1.0, scene.H, scene.subsample)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, scene.H)
    ax.set_xlabel(POROSITY_LABEL)
    ax.set_ylabel(HEIGHT_LABEL)
    ax.legend(loc="center right")
    return ax


# ------------------------------------------------------------------- all
def _band_caption(everyone: Sequence[Mapping[str, Any]]) -> str:
    """The captions' sentence on the seeds' band (empty for one seed)."""
    if len(everyone) < 2:
        return ""
    return f" Shaded: 5-95 % of {len(everyone)} seeds ({_seeds_text(everyone)}), thick line: their median."


def draw_fig4(scene: Scene, opt: PaperOptions, fig: FigureWriter, me: Mapping[str, Any],
              everyone: Sequence[Mapping[str, Any]]) -> None:
    """Figure 4 from fig04_periods.csv (``me["fig4"]``; nothing when the study was switched off).

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene.
    opt : PaperOptions
        The run's options (the study's length and period, for the caption).
    fig : FigureWriter
        Where the figure goes.
    me : mapping
        This run's data (``fig4``, ``seed``).
    everyone : sequence of mapping
        Every seed's data.

    Returns
    -------
    None

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> drawn = {}
    >>> def collect(n, ax, name, caption, dpi=None):
    ...     drawn[n] = name
    ...     plt.close(ax.figure)
    >>> me = {"seed": 1, "fig4": [("1-2", [0.5] * 20), ("3-4", [0.25] * 20)]}
    >>> draw_fig4(Scene(nx=2, ny=2), PaperOptions(), collect, me, [me])
    >>> draw_fig4(Scene(nx=2, ny=2), PaperOptions(), collect, {"seed": 2, "fig4": None}, [])   # no study, no figure
    >>> drawn
    {4: 'fig04_average_porosity'}
    """
    if me["fig4"]:
        fig(4, average_porosity(scene, opt, me, everyone), "fig04_average_porosity",
            f"Average porosity of {scene.layers} layers over each {opt.fig4_period}-iteration period of a "
            f"{opt.fig4_iterations}-iteration initialisation (seed {me['seed']}): the first and the last period, the periods "
            "between (grey), their range (shaded blue) and their mean; dashed: the sub-sample." + _band_caption(everyone))


def draw_all(scene: Scene, opt: PaperOptions, fig: FigureWriter, folder: RunFolder, me: Mapping[str, Any],
             everyone: Sequence[Mapping[str, Any]],
             an: Mapping[str, Any]) -> None:
    """Figures 7b, 8-11 and their companions from the data (*me*: this run; *everyone*: every seed).

    Figure 4 is :func:`draw_fig4`'s: its study may still be running in the
    second process while these are drawn.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene.
    opt : PaperOptions
        The run's options.
    fig : FigureWriter
        Where each figure goes, with its caption.
    folder : triclast.runfolder.RunFolder
        The run's folder (the states figures 8 and 8b draw).
    me : mapping
        This run's data (:func:`triclast.paper.analysis.read_run`).
    everyone : sequence of mapping
        Every seed's data, this run's first.
    an : mapping
        :func:`triclast.paper.analysis.analyse`'s numbers.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import matplotlib.pyplot as plt
    >>> from triclast.paper.analysis import analyse, read_run
    >>> from triclast.paper.run import reproduce
    >>> drawn = []
    >>> def collect(n, ax, name, caption, dpi=None):
    ...     drawn.append(n)
    ...     plt.close(ax.figure)
    >>> scene, opt = Scene(nx=4, ny=4, iterations=10, passes=12, seed=1, m=3, a=3), PaperOptions(fig4=False, figures=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "paper", command="paper") as rf:
    ...         _ = reproduce(scene, rf, opt, log=None)
    ...         me = read_run(rf.path)
    ...         draw_all(scene, opt, collect, rf, me, [me], analyse(scene, opt, me, [me]))
    >>> drawn
    ['7b', 8, '8b', 9, '9b', '9c', 10, '10b', '10c', 11, '11b']
    """
    this = an["this"]
    band = _band_caption(everyone)
    if me["work_equation"]:
        w = this["work"] or {}
        fig("7b", _work_equation_figure(scene, opt, me, an), "fig07b_work_equation",
            "The work equation like for like: equation 4's form, $de/(1+e) = -(K/\\sigma)\\,\\sum_r B_r d_r$, on the fractures "
            "of the sub-sample's own triangles, $K$ fitted so that its total change is the area-based one, beside the area-based void "
            "ratio of the same sub-sample, and the implicit model's curve (figure 7) normalised. Share of each change in the "
            f"first half of the log-stress range (early): areas {_g(w.get('early_area'))}, work equation {_g(w.get('early_work'))}.")
    fig(8, _compressed_sample(scene, folder, me, an), "fig08_compressed_sample",
        "The compressed sample, one colour a generation $r$ (leg $2^{-r/2}\\,d_0$; grey: the unbroken initial triangles); "
        f"dashed: the sub-sample. (a) The paper's 'after 1193 iterations' read as {scene.iterations} initialisation "
        f"iterations + {PAPER_ITERATIONS - scene.iterations} passes (docs/calibration.md), (b) the sample at the stop, "
        "(c) a close-up of the finest fragments, $2\\,d_0 \\times 2\\,d_0$ (the orange square in b).")
    fig("8b", load_figure(scene, folder, me), "fig08b_loads",
        "The compressed sample coloured by the load each triangle carries per unit macroscopic stress, $L/\\sigma$ in "
        "$d_0$ on a log colour scale, by the load paths of docs/model.md R22-R25 (the load $\\sigma W$ enters over the "
        "free surface and each triangle passes what it carries to what it rests on, in proportion to the horizontal "
        "extent of each contact): the force chains, and in pale grey the triangles that carry nothing, the debris in the "
        "voids' shadows. "
        + ("Under this run's load-paths rule they are the loads its next pass would decide by. " if scene.stress_rule
           == "load-paths" else "Under this run's fair share they decide nothing: every triangle felt $\\sigma$. ")
        + "(b) The spread of the local stress $f$ (a triangle's load over its width, per unit $\\sigma$) over the "
        "loaded triangles, against an exponential of the same mean (the tail of the q-model's forces, Coppersmith et al. "
        "1996).")
    story = this["story"]
    fig(9, _compression_curve(scene, opt, me, everyone, an), "fig09_compression_curve",
        "Compression curve calculated from area (sub-sample void ratio against log stress), its change magnified, and the "
        "flow of solid area across the sub-sample's bounds that alone changes it (splitting conserves area)." + band
        + (f" Seed {me['seed']}: $e_0$ = {story['e0']:.4f}, final {story['e_end']:.4f}." if story else ""))
    fig("9b", _readings_figure(scene, opt, me, everyone, an), "fig09b_readings",
        "Three readings of the paper's 'void ratio of the sub-sample': the window fixed at initialisation (the contract's, R13), "
        "a window at the same fractions of the sample's surface height, and the whole sample below its surface (the mean over "
        "x of the highest solid); (c) the whole sample's settlement: the fall of the solid's centroid, of the surface and of "
        "the highest point after every pass." + band)
    fig("9c", _from_yield_figure(scene, opt, me, everyone, an), "fig09c_from_yield",
        "The compression curve from yield: $e - e(\\sigma_y)$ against $\\sigma/\\sigma_y$, $\\sigma_y$ the stress at which "
        "the fractures so far reach 5 % "
        "of the initial triangles (dotted and dash-dotted: the 1 % and 25 % rules), for the sub-sample and for the whole "
        "sample below its surface." + band)
    fig(10, _grading_figure(scene, me, everyone, an), "fig10_grading",
        "Distribution of particle sizes in the sub-sample: the percentage by number of triangles of size $\\leq d$ "
        "(triangles counted by their centroid)." + band)
    fig("10b", _fractal_figure(scene, me, everyone, an), "fig10b_fractal",
        "Gradings on log-log axes, number and mass (area) forms, for the explicit run's sub-sample and the implicit model's "
        "fragments (figure 6); the fit range runs from the largest size but one to the most numerous size, and is a power law "
        "(a $D$) only over a decade or more with $R^2 \\geq 0.99$ and $0 < D < 2$ (docs/paper.md, 'The fractal fit').")
    fig("10c", _fractal_vs_stress(scene, me, everyone, an), "fig10c_fractal_vs_stress",
        "The grading's exponent (number form, $N(\\geq d) \\propto d^{-D}$, the fit rule of figure 10b) after every stress "
        "level, and how many decades of size the fit range spans: a $D$ only where the range is a power law." + band)
    fig(11, _slices_figure(scene, me, everyone, an), "fig11_vertical_slices",
        f"Porosity within {scene.slices} vertical slices (seed {me['seed']}), two readings of the paper's 'through the entire "
        "sample space': over the sub-sample's height (R13) and over the whole sample space $[0, H]$; a 0 marks a slice "
        "with no void."
        + (" Bars: seed A; ticks: median and 5-95 % of the seeds." if len(everyone) > 1 else ""))
    fig("11b", _layers_figure(scene, me, everyone, an), "fig11b_porosity_by_height",
        f"Porosity of the {scene.layers} horizontal layers by height before and after the compression (seed {me['seed']}; "
        "layers.csv, layers_final.csv); dashed: the sub-sample.")


def _g(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f}"
