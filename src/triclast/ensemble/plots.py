"""Pictures of ensembles: median and 5-95 % bands over seeds, spreads, the calibration maps, the curve-shape study.

Every drawing function takes the axes to draw on; :func:`plot_ensemble`,
:func:`plot_calibration` and :func:`plot_shape` write the PNGs of
``triclast ensemble`` and ``triclast calibrate`` into ``DIR/plots``.
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeAlias

from triclast.ensemble import calibrate as cal
from triclast.ensemble.run import PathArg, band, read_task_csv
from triclast.ensemble.tasks import Row, Task, Value, fmt_value

if TYPE_CHECKING:
    # matplotlib is imported only when a picture is drawn; the signatures below that name its types spell every
    # name out (the API reference cannot evaluate them, and shows them as written)
    import matplotlib.axes
    import matplotlib.figure
    import matplotlib.image
    import numpy
    import numpy.typing

#: step curves, one (xs, ys) a run (spelled out in the API reference: autodoc cannot document a builtin generic alias)
Curves: TypeAlias = list[tuple[list[float], list[float]]]

__all__ = [
    "groups",
    "label",
    "step_curves",
    "draw_band",
    "draw_compression_bands",
    "draw_grading_bands",
    "draw_headline_spread",
    "plot_ensemble",
    "draw_reading_map",
    "relative_curves",
    "plot_calibration",
    "reading_curves",
    "normalised",
    "flow_curves",
    "plot_shape",
]


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f}"


def groups(tasks: Sequence[Task], rows: Sequence[Row]) -> dict[tuple[tuple[str, Value], ...], list[tuple[Task, Row]]]:
    """{params tuple: [(task, row), ...]} over the complete tasks, in grid order."""
    out: dict[tuple[tuple[str, Value], ...], list[tuple[Task, Row]]] = {}
    for t, r in zip(tasks, rows):
        if r.get("status") == "complete":
            out.setdefault(t.params, []).append((t, r))
    return out


def label(params: Iterable[tuple[str, Value]]) -> str:
    """A group's legend text: its parameters, or "all seeds"."""
    return ", ".join(f"{k}={fmt_value(v)}" for k, v in params) or "all seeds"


def step_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]], key: str) -> Curves:
    """(stress, y) step curves of the members, starting from the loose sample at the first stress."""
    curves: Curves = []
    for t, r in members:
        pts = read_task_csv(root, t.name, "curve")
        hist = read_task_csv(root, t.name, "history")
        if not hist:
            continue
        s0 = hist[0]["stress"]
        y0 = r["void_ratio_initial"] if key == "void_ratio" else r["triangles_initial"]
        xs = [s0] + [p["stress"] for p in pts]
        ys = [y0] + [p[key] for p in pts]
        # the last pass may not end a level: its state is the run's last point
        if hist[-1]["stress"] > xs[-1] or not pts:
            xs.append(hist[-1]["stress"])
            ys.append(r["void_ratio"] if key == "void_ratio" else r["triangles"])
        curves.append((xs, ys))
    return curves


def draw_band(curves: Sequence[tuple[Sequence[float], Sequence[float]]], ax: matplotlib.axes.Axes, *, log_x: bool = True,
              color: str | None = None, label: str | None = None, npts: int = 200) -> matplotlib.axes.Axes:
    """Median line and shaded 5-95 % band of step curves (see :func:`triclast.ensemble.band`)."""
    import numpy as np

    xs = [x for c in curves for x in c[0] if x is not None and x > 0]
    if not xs:
        return ax
    lo, hi = min(xs), max(xs)
    grid = np.geomspace(lo, hi, npts) if log_x and hi > lo else np.linspace(lo, hi, npts)
    med, p5, p95 = band(curves, grid)
    if not np.isfinite(med).any():
        # curves of one point each (a single pass) have no band: nothing to draw, and a log axis without data cannot be drawn
        return ax
    line, = ax.plot(grid, med, color=color, label=f"{label} (n={len(curves)})" if label else None, lw=1.5)
    ax.fill_between(grid, p5, p95, color=line.get_color(), alpha=0.2, lw=0)
    if log_x:
        ax.set_xscale("log")
    return ax


def draw_compression_bands(root: str | pathlib.Path,
                           grouped: Mapping[tuple[tuple[str, int | float | str | bool], ...], list[tuple[Task, dict[str, Any]]]],
                           ax: matplotlib.axes.Axes, key: str = "void_ratio") -> matplotlib.axes.Axes:
    import matplotlib.pyplot as plt

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        draw_band(step_curves(root, members, key), ax, color=colors[i % len(colors)], label=label(params))
    if not ax.lines:
        ax.text(0.5, 0.5, "no compression curve to draw: every run's curve is a single point", ha="center", va="center",
                transform=ax.transAxes, fontsize=8)
    ax.set_xlabel("macroscopic stress σ/σ0 (log scale)")
    ax.set_ylabel("sub-sample void ratio e (void area / solid area)" if key == "void_ratio" else "triangles")
    if ax.lines:
        ax.legend(fontsize=7)
    return ax


def draw_grading_bands(root: str | pathlib.Path,
                       grouped: Mapping[tuple[tuple[str, int | float | str | bool], ...], list[tuple[Task, dict[str, Any]]]],
                       ax: matplotlib.axes.Axes) -> matplotlib.axes.Axes:
    import matplotlib.pyplot as plt
    import numpy as np

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        rows = [read_task_csv(root, t.name, "grading") for t, _ in members]
        depth = max((len(g) for g in rows), default=0)
        if depth == 0:
            continue
        vals = np.full((len(rows), depth), np.nan)
        for k, g in enumerate(rows):
            for j in range(depth):
                # deeper than a run's finest generation: nothing finer, 0 %
                vals[k, j] = g[j]["percent_finer"] if j < len(g) and g[j]["percent_finer"] is not None else 0.0
        sizes = 2.0 ** (-np.arange(depth) / 2)
        c = colors[i % len(colors)]
        ax.plot(sizes, np.median(vals, axis=0), color=c, marker=".", label=f"{label(params)} (n={len(rows)})")
        ax.fill_between(sizes, np.percentile(vals, 5, axis=0), np.percentile(vals, 95, axis=0), color=c, alpha=0.2, lw=0)
    ax.set_xscale("log")
    ax.set_xlabel("size d / d0 (leg length, log scale)")
    ax.set_ylabel("% of sub-sample triangles with size <= d (by number)")
    ax.legend(fontsize=7)
    return ax


HEADLINE = (("triangles", "final triangles"), ("passes", "passes"), ("void_ratio", "final void ratio"),
            ("fractal_dimension", "fractal dimension"))


def draw_headline_spread(grouped: Mapping[tuple[tuple[str, int | float | str | bool], ...], list[tuple[Task, dict[str, Any]]]],
                         axes: Iterable[matplotlib.axes.Axes]) -> Iterable[matplotlib.axes.Axes]:
    for ax, (key, title) in zip(axes, HEADLINE):
        data: list[list[float]] = []
        names: list[str] = []
        for params, members in grouped.items():
            got = [r.get(key) for _, r in members]
            vals = [v for v in got if isinstance(v, (int, float)) and math.isfinite(v)]
            data.append(vals)
            names.append(label(params))
        if any(data):
            ax.boxplot([d if d else [float("nan")] for d in data], whis=(5, 95), showfliers=True)
            for k, d in enumerate(data):
                ax.plot([k + 1] * len(d), d, ".", color="k", alpha=0.4, ms=3)
        ax.set_xticks(range(1, len(names) + 1))
        ax.set_xticklabels(names, rotation=60, ha="right", fontsize=6)
        ax.set_title(title, fontsize=9)
    return axes


def plot_ensemble(root: PathArg, tasks: Sequence[Task], rows: Sequence[Row]) -> list[Path]:
    """Write DIR/plots/{compression,triangles,grading,headline}.png; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from triclast import plot

    root = Path(root)
    grouped = groups(tasks, rows)
    if not grouped:
        return []
    paths: list[Path] = []
    compress = any(r.get("passes") for _, ms in grouped.items() for _, r in ms)
    if compress:
        for key, name, cap in (("void_ratio", "compression", "Compression curve: sub-sample void ratio against stress"),
                               ("triangles", "triangles", "Triangle count against stress")):
            fig, ax = plt.subplots(figsize=(6.5, 4.5))
            draw_compression_bands(root, grouped, ax, key)
            fig.subplots_adjust(bottom=0.16)
            p = root / "plots" / f"{name}.png"
            plot.save(fig, p, caption=f"{cap}: median and 5-95 % band over seeds.")
            paths.append(p)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    draw_grading_bands(root, grouped, ax)
    fig.subplots_adjust(bottom=0.16)
    p = root / "plots" / "grading.png"
    plot.save(fig, p, caption="Final grading of the sub-sample: median and 5-95 % band over seeds.")
    paths.append(p)
    fig, axes = plt.subplots(1, len(HEADLINE), figsize=(3 * len(HEADLINE), 3.8))
    draw_headline_spread(grouped, axes)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    p = root / "plots" / "headline.png"
    plot.save(fig, p, caption="Spread across seeds (box: quartiles, whiskers 5-95 %, dots: runs).")
    paths.append(p)
    return paths


def draw_reading_map(table: Iterable[Mapping[str, Any]], reading: str, ax: matplotlib.axes.Axes,
                     target_iterations: int = cal.TARGET_ITERATIONS) -> matplotlib.image.AxesImage:
    """log10(median I / target) over the (m, a) grid for one reading; cells annotated with I."""
    import numpy as np

    rows = [r for r in table if r["reading"] == reading]
    ms = sorted({r["m"] for r in rows})
    as_ = sorted({r["a"] for r in rows})
    z = np.full((len(as_), len(ms)), np.nan)
    for r in rows:
        i, j = as_.index(r["a"]), ms.index(r["m"])
        z[i, j] = math.log10(r["I_median"] / target_iterations) if r["I_median"] > 0 else np.nan
    lim = max(0.5, float(np.nanmax(np.abs(z)))) if np.isfinite(z).any() else 1
    im = ax.imshow(z, origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim, aspect="auto")
    for r in rows:
        i, j = as_.index(r["a"]), ms.index(r["m"])
        ax.text(j, i, f"{'>' if r['lower_bound'] else ''}{r['I_median']:.0f}", ha="center", va="center", fontsize=6)
    ax.set_xticks(range(len(ms)))
    ax.set_xticklabels([f"{v:g}" for v in ms])
    ax.set_yticks(range(len(as_)))
    ax.set_yticklabels([f"{v:g}" for v in as_])
    ax.set_xlabel("m")
    ax.set_ylabel("a")
    ax.set_title(f"iteration = {reading}", fontsize=9)
    return im


def relative_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]]) -> tuple[Curves, Curves]:
    """Per run, (s / s_first, e - e0) and (triangles, e - e0) step curves from its level points."""
    by_stress: Curves = []
    by_count: Curves = []
    for t, r in members:
        pts = read_task_csv(root, t.name, "curve")
        hist = read_task_csv(root, t.name, "history")
        if not hist:
            continue
        s1, e0 = hist[0]["stress"], r["void_ratio_initial"]
        by_stress.append(([1.0] + [p["stress"] / s1 for p in pts], [0.0] + [p["void_ratio"] - e0 for p in pts]))
        by_count.append(([r["triangles_initial"]] + [p["triangles"] for p in pts], [0.0] + [p["void_ratio"] - e0 for p in pts]))
    return by_stress, by_count


def plot_calibration(root: PathArg, tasks: Sequence[Task], rows: Sequence[Row], study: cal.Study,
                     target_iterations: int = cal.TARGET_ITERATIONS) -> list[Path]:
    """calibration.png (one map per reading) and calibration_curves.png (the closest combinations)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from triclast import plot

    root = Path(root)
    fig, axes = plt.subplots(1, len(cal.READINGS), figsize=(3.6 * len(cal.READINGS), 3.6))
    im = None
    for ax, k in zip(axes, cal.READINGS):
        im = draw_reading_map(study.table, k, ax, target_iterations)
    assert im is not None  # one map a reading, and there are readings
    fig.colorbar(im, ax=axes, shrink=0.8, label=f"log10(median I / {target_iterations})")
    p1 = root / "plots" / "calibration.png"
    plot.save(fig, p1, caption=f"Median iteration I at which the count reaches the paper's triangles, per reading; "
                               f"white = {target_iterations} (the paper), red = later, blue = earlier; '>' = cut short by the pass cap.")
    grouped = groups(tasks, rows)
    picks: list[tuple[tuple[str, Value], ...]] = []
    for k in ("pass", "init+pass", "init+level"):
        for r in cal.best(study.table, 1, k):
            if (("m", r["m"]), ("a", r["a"])) not in picks:
                picks.append((("m", r["m"]), ("a", r["a"])))
    for extra in ((("m", 3.0), ("a", 3.0)), (("m", 2.0), ("a", 0.0))):
        if extra in grouped and extra not in picks:
            picks.append(extra)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, params in enumerate(picks):
        lab = ", ".join(f"{k}={v:g}" for k, v in params)
        by_stress, by_count = relative_curves(root, grouped.get(params, []))
        draw_band(by_stress, axes[0], color=colors[i % len(colors)], label=lab)
        draw_band(by_count, axes[1], log_x=True, color=colors[i % len(colors)], label=lab)
    axes[0].set_xlabel("σ / σ of the first pass (log scale)")
    axes[1].set_xlabel("triangles (log scale)")
    plot.log_ticks(axes[0])
    for ax in axes:
        ax.set_ylabel("e - e0 (sub-sample void ratio minus the loose sample's)")
        ax.legend(fontsize=7)
    fig.subplots_adjust(bottom=0.17)
    p2 = root / "plots" / "calibration_curves.png"
    plot.save(fig, p2, caption="Change of the sub-sample void ratio from the loose sample (median, 5-95 % band over seeds) "
                               "for the closest (m, a) of three readings, m = a = 3 and m = 2, a = 0.")
    return [p1, p2]


def reading_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]], reading: str) -> Curves:
    """Per run, the step curve (stress / stress of the first pass, e - e0) of one reading of the void ratio."""
    out: Curves = []
    for t, _ in members:
        rows = read_task_csv(root, t.name, "readings")
        hist = read_task_csv(root, t.name, "history")
        if not rows or not hist:
            continue
        s1, e0 = hist[0]["stress"], rows[0][reading]
        pts = [r for r in rows[1:] if r[reading] is not None]
        out.append(([1.0] + [r["stress"] / s1 for r in pts], [0.0] + [r[reading] - e0 for r in pts]))
    return out


def normalised(curves: Iterable[tuple[Sequence[float], Sequence[float]]]) -> list[tuple[list[float], Sequence[float]]]:
    """The curves with x rescaled to the position in each run's own log-stress range (0 at its first pass, 1 at its end)."""
    out: list[tuple[list[float], Sequence[float]]] = []
    for xs, ys in curves:
        if len(xs) < 2 or xs[-1] <= xs[0]:
            continue
        lo, hi = math.log(xs[0]), math.log(xs[-1])
        out.append(([(math.log(x) - lo) / (hi - lo) for x in xs], ys))
    return out


def flow_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]]) -> tuple[Curves, Curves]:
    """Per run, cumulative solid area in at the top and out at the bottom (d0^2) against stress / first stress."""
    ins: Curves = []
    outs: Curves = []
    for t, _ in members:
        rows = read_task_csv(root, t.name, "flow")
        if not rows:
            continue
        s1 = rows[0]["stress"]
        xs, a, b = [1.0], [0.0], [0.0]
        for r in rows:
            xs.append(r["stress"] / s1)
            a.append(a[-1] + r["in_top_whole"] + r["in_top_fragments"])
            b.append(b[-1] + r["out_bottom_whole"] + r["out_bottom_fragments"])
        ins.append((xs, a))
        outs.append((xs, b))
    return ins, outs


READING_LABELS = {"fixed": "window fixed at initialisation (R13: 10-60 % of H)",
                  "moving": "window at 10-60 % of the current height",
                  "whole": "whole sample below its highest point"}


def _grid_axes(ms: Sequence[float], as_: Sequence[float],
               title: str) -> tuple[matplotlib.figure.Figure, numpy.typing.NDArray[numpy.object_]]:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(ms), len(as_), figsize=(2.3 * len(as_) + 0.8, 1.9 * len(ms) + 0.9),
                             sharex=True, sharey=True, squeeze=False)
    fig.suptitle(title, fontsize=10)
    return fig, axes


def plot_shape(root: PathArg, tasks: Sequence[Task], rows: Sequence[Row], table: Sequence[Mapping[str, Any]]) -> list[Path]:
    """plots/shape_map.png, plots/shape_curves_<reading>.png (one per reading) and plots/shape_flow.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from triclast import plot

    root = Path(root)
    grouped = groups(tasks, rows)
    ms = sorted({r["m"] for r in table})
    as_ = sorted({r["a"] for r in table})
    cell = {(r["m"], r["a"], r["reading"]): r for r in table}
    paths: list[Path] = []
    colors = {"fixed": "tab:blue", "moving": "tab:orange", "whole": "tab:green"}
    for reading in cal.SHAPE_READINGS:
        fig, axes = _grid_axes(ms, as_, f"Change of the void ratio, {READING_LABELS[reading]}: median and 5-95 % band over seeds")
        for i, m in enumerate(ms):
            for j, a in enumerate(as_):
                ax = axes[i][j]
                members = grouped.get((("m", m), ("a", a)), [])
                draw_band(reading_curves(root, members, reading), ax, color=colors[reading])
                ax.axhline(0, color="0.6", lw=0.5)
                plot.log_ticks(ax)
                r = cell.get((m, a, reading))
                if r:
                    ax.set_title(f"m={m:g}, a={a:g}: fall {_fmt(r['fall_median'])}, early {_fmt(r['early_median'])}\n{r['verdict']}",
                                 fontsize=6.5)
                if i == len(ms) - 1:
                    ax.set_xlabel("σ / σ of the first pass", fontsize=7)
                if j == 0:
                    ax.set_ylabel("e - e0", fontsize=7)
                ax.tick_params(labelsize=6)
        fig.tight_layout(rect=(0, 0.03, 1, 0.96))
        p = root / "plots" / f"shape_curves_{reading}.png"
        plot.save(fig, p, dpi=150, caption=f"Rows: m; columns: a. {len(next(iter(grouped.values()), []))} seeds a cell, each run "
                                           "compressed to 2083 triangles; x is the stress relative to each run's first pass.")
        paths.append(p)
    # the same, each run's log-stress range rescaled to [0, 1]: every run is defined over the whole axis,
    # and the value at 1/2 is the fall of its first half (the 'early' share's numerator)
    fig, axes = _grid_axes(ms, as_, "Change of the void ratio against the position in each run's log-stress range: "
                                    "median of the seeds, band 5-95 % (fixed window)")
    for i, m in enumerate(ms):
        for j, a in enumerate(as_):
            ax = axes[i][j]
            members = grouped.get((("m", m), ("a", a)), [])
            for reading in cal.SHAPE_READINGS:
                curves = normalised(reading_curves(root, members, reading))
                if reading == "fixed":
                    draw_band(curves, ax, log_x=False, color=colors[reading], label=reading if (i, j) == (0, 0) else None)
                elif curves:
                    med, _, _ = band(curves, np.linspace(0, 1, 200))
                    ax.plot(np.linspace(0, 1, 200), med, color=colors[reading], lw=1, ls="--" if reading == "moving" else ":",
                            label=f"{reading} (median)" if (i, j) == (0, 0) else None)
            ax.axhline(0, color="0.6", lw=0.5)
            ax.axvline(0.5, color="0.8", lw=0.5)
            r = cell.get((m, a, "fixed"))
            if r:
                ax.set_title(f"m={m:g}, a={a:g}: {r['verdict']}", fontsize=7)
            if i == len(ms) - 1:
                ax.set_xlabel("position in the run's log σ range", fontsize=7)
            if j == 0:
                ax.set_ylabel("e - e0", fontsize=7)
            ax.tick_params(labelsize=6)
    axes[0][0].legend(fontsize=5.5, loc="lower left")
    fig.tight_layout(rect=(0, 0.03, 1, 0.96))
    p = root / "plots" / "shape_normalised.png"
    plot.save(fig, p, dpi=150, caption="x = log(σ/σ1) / log(σ_end/σ1) for each run (σ1: its first pass; σ_end: its last level). "
                                       "A 'steep, then level' curve falls left of the grey line at 1/2 and is flat right of it.")
    paths.append(p)
    # maps of early and fall for each reading
    fig, axes = plt.subplots(2, len(cal.SHAPE_READINGS), figsize=(4.2 * len(cal.SHAPE_READINGS), 6.6), squeeze=False)
    for j, reading in enumerate(cal.SHAPE_READINGS):
        for i, (key, lab, cmap, lim) in enumerate((("early_median", "early share (median)", "RdBu_r", (0, 1)),
                                                   ("fall_median", "fall of e (median)", "viridis", None))):
            z = np.full((len(as_), len(ms)), np.nan)
            for r in table:
                if r["reading"] == reading and r[key] is not None:
                    z[as_.index(r["a"]), ms.index(r["m"])] = r[key]
            ax = axes[i][j]
            im = ax.imshow(z, origin="lower", aspect="auto", cmap=cmap,
                           vmin=lim[0] if lim else None, vmax=lim[1] if lim else None)
            for r in table:
                if r["reading"] == reading and r[key] is not None:
                    ax.text(ms.index(r["m"]), as_.index(r["a"]), f"{r[key]:.2f}" if key == "early_median" else f"{r[key]:.3f}",
                            ha="center", va="center", fontsize=6.5,
                            bbox=dict(boxstyle="round,pad=0.15", fc="w", ec="none", alpha=0.7))
            ax.set_xticks(range(len(ms)))
            ax.set_xticklabels([f"{v:g}" for v in ms])
            ax.set_yticks(range(len(as_)))
            ax.set_yticklabels([f"{v:g}" for v in as_])
            ax.set_xlabel("Weibull modulus m")
            ax.set_ylabel("coordination exponent a")
            ax.set_title(f"{lab}\n{reading}: {READING_LABELS[reading]}", fontsize=7.5)
            fig.colorbar(im, ax=ax, shrink=0.8, label=lab.replace(" (median)", ""))
    fig.tight_layout()
    p = root / "plots" / "shape_map.png"
    plot.save(fig, p, dpi=150, caption="Top: early = fall1 / (|fall1| + |fall2|), the share of the fall of e in the first half of "
                                       "the log-stress range (1 = all early, 0.5 = straight, 0 = all late). "
                                       "Bottom: e0 - e at 2083 triangles.")
    paths.append(p)
    # the flow across the fixed window's bounds
    fig, axes = _grid_axes(ms, as_, "Solid area across the sub-sample's bounds (cumulative, d0²): in at the top, out at the bottom")
    for i, m in enumerate(ms):
        for j, a in enumerate(as_):
            ax = axes[i][j]
            ins, outs = flow_curves(root, grouped.get((("m", m), ("a", a)), []))
            draw_band(ins, ax, color="tab:red", label="in at the top" if (i, j) == (0, 0) else None)
            draw_band(outs, ax, color="tab:purple", label="out at the bottom" if (i, j) == (0, 0) else None)
            plot.log_ticks(ax)
            ax.set_title(f"m={m:g}, a={a:g}", fontsize=7)
            if i == len(ms) - 1:
                ax.set_xlabel("σ / σ of the first pass", fontsize=7)
            if j == 0:
                ax.set_ylabel("area (d0²)", fontsize=7)
            ax.tick_params(labelsize=6)
    axes[0][0].legend(fontsize=6)
    fig.tight_layout(rect=(0, 0.03, 1, 0.96))
    p = root / "plots" / "shape_flow.png"
    plot.save(fig, p, dpi=150, caption="The sub-sample window (R13) changes its void ratio only by "
                                       "this flow (splitting conserves area). Median and 5-95 % band over seeds.")
    paths.append(p)
    return paths
