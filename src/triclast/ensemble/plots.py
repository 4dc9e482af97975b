"""Pictures of ensembles: median and 5-95 % bands over seeds, spreads, the calibration maps.

Every drawing function takes the axes to draw on; :func:`plot_ensemble`
and :func:`plot_calibration` write the PNGs of ``triclast ensemble`` and
``triclast calibrate`` into ``DIR/plots``.
"""

from __future__ import annotations

import math
from pathlib import Path

from triclast.ensemble import calibrate as cal
from triclast.ensemble.run import band, read_task_csv
from triclast.ensemble.tasks import fmt_value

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
]


def groups(tasks, rows):
    """{params tuple: [(task, row), ...]} over the complete tasks, in grid order."""
    out = {}
    for t, r in zip(tasks, rows):
        if r.get("status") == "complete":
            out.setdefault(t.params, []).append((t, r))
    return out


def label(params):
    """A group's legend text: its parameters, or "all seeds"."""
    return ", ".join(f"{k}={fmt_value(v)}" for k, v in params) or "all seeds"


def step_curves(root, members, key):
    """(stress, y) step curves of the members, starting from the loose sample at the first stress."""
    curves = []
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


def draw_band(curves, ax, *, log_x=True, color=None, label=None, npts=200):
    """Median line and shaded 5-95 % band of step curves (see :func:`triclast.ensemble.band`)."""
    import numpy as np

    xs = [x for c in curves for x in c[0] if x is not None and x > 0]
    if not xs:
        return ax
    lo, hi = min(xs), max(xs)
    grid = np.geomspace(lo, hi, npts) if log_x and hi > lo else np.linspace(lo, hi, npts)
    med, p5, p95 = band(curves, grid)
    line, = ax.plot(grid, med, color=color, label=f"{label} (n={len(curves)})" if label else None, lw=1.5)
    ax.fill_between(grid, p5, p95, color=line.get_color(), alpha=0.2, lw=0)
    if log_x:
        ax.set_xscale("log")
    return ax


def draw_compression_bands(root, grouped, ax, key="void_ratio"):
    import matplotlib.pyplot as plt

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        draw_band(step_curves(root, members, key), ax, color=colors[i % len(colors)], label=label(params))
    ax.set_xlabel("stress s / s0")
    ax.set_ylabel("sub-sample void ratio e" if key == "void_ratio" else "triangles")
    ax.legend(fontsize=7)
    return ax


def draw_grading_bands(root, grouped, ax):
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
    ax.set_xlabel("leg d / d0")
    ax.set_ylabel("% of sub-sample triangles with size <= d (by number)")
    ax.legend(fontsize=7)
    return ax


HEADLINE = (("triangles", "final triangles"), ("passes", "passes"), ("void_ratio", "final void ratio"),
            ("fractal_dimension", "fractal dimension"))


def draw_headline_spread(grouped, axes):
    for ax, (key, title) in zip(axes, HEADLINE):
        data, names = [], []
        for params, members in grouped.items():
            vals = [r.get(key) for _, r in members]
            vals = [v for v in vals if isinstance(v, (int, float)) and math.isfinite(v)]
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


def plot_ensemble(root, tasks, rows):
    """Write DIR/plots/{compression,triangles,grading,headline}.png; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from triclast import plot

    root = Path(root)
    grouped = groups(tasks, rows)
    if not grouped:
        return []
    paths = []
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


def draw_reading_map(table, reading, ax, target_iterations=cal.TARGET_ITERATIONS):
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


def relative_curves(root, members):
    """Per run, (s / s_first, e - e0) and (triangles, e - e0) step curves from its level points."""
    by_stress, by_count = [], []
    for t, r in members:
        pts = read_task_csv(root, t.name, "curve")
        hist = read_task_csv(root, t.name, "history")
        if not hist:
            continue
        s1, e0 = hist[0]["stress"], r["void_ratio_initial"]
        by_stress.append(([1.0] + [p["stress"] / s1 for p in pts], [0.0] + [p["void_ratio"] - e0 for p in pts]))
        by_count.append(([r["triangles_initial"]] + [p["triangles"] for p in pts], [0.0] + [p["void_ratio"] - e0 for p in pts]))
    return by_stress, by_count


def plot_calibration(root, tasks, rows, study, target_iterations=cal.TARGET_ITERATIONS):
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
    fig.colorbar(im, ax=axes, shrink=0.8, label=f"log10(median I / {target_iterations})")
    p1 = root / "plots" / "calibration.png"
    plot.save(fig, p1, caption=f"Median iteration I at which the count reaches the paper's triangles, per reading; "
                               f"white = {target_iterations} (the paper), red = later, blue = earlier; '>' = cut short by the pass cap.")
    grouped = groups(tasks, rows)
    picks = []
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
    axes[0].set_xlabel("stress / stress of the first pass")
    axes[1].set_xlabel("triangles")
    for ax in axes:
        ax.set_ylabel("e - e0 (sub-sample void ratio minus the loose sample's)")
        ax.legend(fontsize=7)
    fig.subplots_adjust(bottom=0.17)
    p2 = root / "plots" / "calibration_curves.png"
    plot.save(fig, p2, caption="Change of the sub-sample void ratio from the loose sample (median, 5-95 % band over seeds) "
                               "for the closest (m, a) of three readings, m = a = 3 and m = 2, a = 0.")
    return [p1, p2]
