"""``triclast ensemble``: every seed x parameter combination of a scene, on processes or Dask.

Writes ``DIR/tasks/<name>/`` (one result folder per task), ``DIR/ensemble.csv``
(the combined table) and ``DIR/plots/`` (median and 5-95 % bands of the
compression curve, the triangle count and the grading; the spread of the
headline numbers).  See docs/ensembles.md.
"""

from __future__ import annotations

import math
from pathlib import Path

from triclast import ensemble as ens
from triclast.errors import SceneError
from triclast.scene import load_scene

HELP = "run a scene over many seeds and parameters (local processes or Dask), with a combined table and plots"


def add_parser(sub):
    p = sub.add_parser("ensemble", help=HELP, description=HELP)
    add_ensemble_options(p)
    p.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml", help="scene file (TOML); defaults otherwise")
    p.add_argument("--seeds", default="0:8", help="seeds: START:STOP[:STEP] (STOP excluded; 0:N is N seeds), a list A,B,C, or one seed S (default 0:8)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="vary a scene parameter (m, a, s0, iterations, nx, ny, passes, max_triangles, ...); repeat for a grid")
    p.add_argument("--no-plots", action="store_true", help="skip the ensemble plots")
    return p


def add_ensemble_options(p):
    """--jobs, --scheduler, --out, --force, --quiet (shared with ``triclast calibrate``)."""
    p.add_argument("--jobs", type=str, default=None, help="local worker processes (default: all cores); 1 runs in this process")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on a Dask cluster (tcp://host:8786), or 'local[:N]' for a LocalCluster of N workers")
    p.add_argument("--out", required=True, help="ensemble folder; an existing one is resumed (complete tasks are kept)")
    p.add_argument("--force", action="store_true", help="rerun complete tasks too")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no summary line")
    from triclast.commands.common import add_size_option

    add_size_option(p)


def jobs_from_args(args):
    if args.jobs is None:
        return None
    try:
        j = int(args.jobs, 10)
    except ValueError:
        raise SceneError(f"--jobs must be a positive integer, got {args.jobs!r}") from None
    if j < 1:
        raise SceneError(f"--jobs must be a positive integer, got {args.jobs!r}")
    return j


def check_stop_rules(tasks, args=None):
    from triclast.commands.common import check_size

    for t in tasks:
        sc = t.scene()
        if args is not None:
            try:
                check_size(sc, args)
            except SceneError as exc:
                raise SceneError(f"task {t.name}: {exc}") from None
        if sc.fracture and sc.passes is None and sc.max_stress is None and sc.max_triangles is None:
            raise SceneError(
                f"task {t.name}: fracture is on but the compression has no stop rule; set [fracture] passes, "
                "max_stress or max_triangles in the scene, or --param passes=1193 (or fracture=false)"
            )


def run(args):
    base = load_scene(args.scene)
    seeds = ens.parse_seeds(args.seeds)
    params = [ens.parse_param(p) for p in args.param]
    tasks = ens.make_tasks(base, seeds, params)
    check_stop_rules(tasks, args)
    executor = ens.make_executor(jobs_from_args(args), args.scheduler)
    info = {"command": "ensemble", "scene": args.scene, "seeds": args.seeds, "params": args.param}
    res = ens.run_ensemble(tasks, args.out, executor, force=args.force, progress=not args.quiet, info=info)
    if not args.no_plots:
        plot_ensemble(args.out, tasks, res.rows)
    if not args.quiet:
        print(summary_line(args.out, res))
    return 1 if res.failed else 0


def summary_line(out, res):
    text = f"{out}: {len(res.rows)} tasks ({res.ran} run, {res.skipped} already complete), table {res.table} ({res.seconds:.1f} s)"
    if res.failed:
        text += f"; {len(res.failed)} FAILED: " + ", ".join(n for n, _ in res.failed[:5]) + (" ..." if len(res.failed) > 5 else "")
    return text


# ------------------------------------------------------------------ pictures
def groups(tasks, rows):
    """{params tuple: [(task, row), ...]} over the complete tasks, in grid order."""
    out = {}
    for t, r in zip(tasks, rows):
        if r.get("status") == "complete":
            out.setdefault(t.params, []).append((t, r))
    return out


def label(params):
    return ", ".join(f"{k}={ens.fmt_value(v)}" for k, v in params) or "all seeds"


def _curves(root, members, key):
    """(stress, y) step curves of the members, starting from the loose sample at the first stress."""
    curves = []
    for t, r in members:
        pts = ens.read_task_csv(root, t.name, "curve")
        hist = ens.read_task_csv(root, t.name, "history")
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
    med, p5, p95 = ens.band(curves, grid)
    line, = ax.plot(grid, med, color=color, label=f"{label} (n={len(curves)})" if label else None, lw=1.5)
    ax.fill_between(grid, p5, p95, color=line.get_color(), alpha=0.2, lw=0)
    if log_x:
        ax.set_xscale("log")
    return ax


def draw_compression_bands(root, grouped, ax, key="void_ratio"):
    import matplotlib.pyplot as plt

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        draw_band(_curves(root, members, key), ax, color=colors[i % len(colors)], label=label(params))
    ax.set_xlabel("stress s / s0")
    ax.set_ylabel("sub-sample void ratio e" if key == "void_ratio" else "triangles")
    ax.legend(fontsize=7)
    return ax


def draw_grading_bands(root, grouped, ax):
    import matplotlib.pyplot as plt
    import numpy as np

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        rows = [ens.read_task_csv(root, t.name, "grading") for t, _ in members]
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
