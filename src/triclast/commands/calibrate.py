"""``triclast calibrate``: which (m, a) and which reading of "iteration" match the paper (R18a).

Runs the grid on the ensemble mechanism (DIR/tasks/, DIR/ensemble.csv,
resumable, local processes or Dask), then writes DIR/calibration_runs.csv,
DIR/calibration.csv and DIR/plots/calibration*.png.  See docs/calibration.md.
"""

from __future__ import annotations

import math
from pathlib import Path

from triclast.ensemble import calibrate as cal
from triclast import ensemble as ens
from triclast.commands.ensemble import add_ensemble_options, check_stop_rules, jobs_from_args
from triclast.errors import SceneError
from triclast.scene import load_scene

HELP = "the R18a study: which (m, a) and reading of 'iteration' give 2083 triangles after 1193 iterations"


def add_parser(sub):
    p = sub.add_parser("calibrate", help=HELP, description=HELP)
    p.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml", help="base scene (default: the paper's 10 x 10, 1000 iterations)")
    p.add_argument("--seeds", default="0:6", help="seeds, START:STOP or A,B,C (default 0:6, as in docs/calibration.md)")
    p.add_argument("--m", default="0.5,1,1.5,2,3,5", help="Weibull moduli (default 0.5,1,1.5,2,3,5)")
    p.add_argument("--a", default="0,3,5,8,12", help="coordination exponents (default 0,3,5,8,12)")
    p.add_argument("--target-triangles", type=int, default=cal.TARGET_TRIANGLES, help="the paper's count (2083)")
    p.add_argument("--target-iterations", type=int, default=cal.TARGET_ITERATIONS, help="the paper's iterations (1193)")
    p.add_argument("--max-passes", type=int, default=5000, help="pass cap of each run (default 5000; runs cut short are censored)")
    add_ensemble_options(p)
    return p


def _floats(name, text):
    try:
        vals = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SceneError(f"--{name} must be numbers separated by commas, got {text!r}") from None
    if not vals:
        raise SceneError(f"--{name}: no values")
    return vals


def run(args):
    base = load_scene(args.scene)
    seeds = ens.parse_seeds(args.seeds)
    ms, as_ = _floats("m", args.m), _floats("a", args.a)
    if args.target_triangles < 1 or args.target_iterations < 1 or args.max_passes < 1:
        raise SceneError("--target-triangles, --target-iterations and --max-passes must be positive")
    tasks = cal.calibration_tasks(base, seeds, ms, as_, args.target_triangles, args.max_passes)
    check_stop_rules(tasks, args)  # the size limits too, before anything runs
    executor = ens.make_executor(jobs_from_args(args), args.scheduler)
    info = {"command": "calibrate", "scene": args.scene, "seeds": args.seeds, "m": ms, "a": as_,
            "target_triangles": args.target_triangles, "target_iterations": args.target_iterations,
            "max_passes": args.max_passes}
    res = ens.run_ensemble(tasks, args.out, executor, force=args.force, progress=not args.quiet, info=info)
    runs = cal.analyse(args.out, tasks, res.rows, args.target_triangles, args.target_iterations)
    study = cal.Study(runs, cal.summarise(runs, args.target_iterations))
    table = cal.write_tables(args.out, study)
    if runs:
        plot_calibration(args.out, tasks, res.rows, study, args.target_iterations)
    if not args.quiet:
        print(f"{args.out}: {len(tasks)} runs ({res.ran} run now, {res.skipped} already complete, {len(res.failed)} failed); table {table}")
        for r in cal.best(study.table, 8):
            print(f"  m={r['m']:g} a={r['a']:g} reading {r['reading']:<10} median I = {r['I_median']:.0f}"
                  f" (5-95 %: {r['I_p5']:.0f}-{r['I_p95']:.0f}), early share {_g(r['early_median'])}")
    return 1 if res.failed else 0


def _g(v):
    return "-" if v is None else f"{v:.2f}"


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
        pts = ens.read_task_csv(root, t.name, "curve")
        hist = ens.read_task_csv(root, t.name, "history")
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
    from triclast.commands.ensemble import draw_band, groups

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
