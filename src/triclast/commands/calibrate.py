"""``triclast calibrate``: which (m, a) and which reading of "iteration" match the paper (R18a),
and (``--study shape``) which (m, a) give the paper's curve shape.

Runs the grid on the ensemble mechanism (DIR/tasks/, DIR/ensemble.csv,
resumable, local processes or Dask), then writes DIR/calibration_runs.csv,
DIR/calibration.csv and DIR/plots/calibration*.png; with ``--study shape``
DIR/shape_runs.csv, DIR/shape.csv and DIR/plots/shape*.png.  See
docs/calibration.md.
"""

from __future__ import annotations

from triclast import ensemble as ens
from triclast.commands.ensemble import add_ensemble_options, check_stop_rules, jobs_from_args
from triclast.ensemble import calibrate as cal
from triclast.ensemble.plots import plot_calibration, plot_shape
from triclast.errors import SceneError, shown
from triclast.scene import load_scene

HELP = "the R18a study: which (m, a) and reading of 'iteration' give 2083 triangles after 1193 iterations"


def add_parser(sub):
    p = sub.add_parser("calibrate", help=HELP, description=HELP)
    p.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml",
                   help="base scene (default: the paper's 10 x 10, 1000 iterations)")
    p.add_argument("--study", choices=("count", "shape"), default="count",
                   help="count: the triangle count after 1193 iterations (default); shape: the compression curve's shape, "
                        "under three readings of the sub-sample's void ratio")
    p.add_argument("--seeds", default=None, help="seeds, START:STOP or A,B,C (default 0:6 for count, 0:8 for shape)")
    p.add_argument("--m", default=None, help="Weibull moduli (default 0.5,1,1.5,2,3,5 for count, 0.5,0.75,1,2,3,5 for shape)")
    p.add_argument("--a", default=None, help="coordination exponents (default 0,3,5,8,12 for count, 0,0.5,1,1.5,2,3 for shape)")
    p.add_argument("--target-triangles", type=int, default=cal.TARGET_TRIANGLES, help="the paper's count (2083)")
    p.add_argument("--target-iterations", type=int, default=cal.TARGET_ITERATIONS, help="the paper's iterations (1193)")
    p.add_argument("--max-passes", type=int, default=5000, help="pass cap of each run (default 5000; runs cut short are censored)")
    add_ensemble_options(p)
    return p


def _floats(name, text):
    items = ens.split_values(text, f"--{name}")
    try:
        return [float(v) for v in items]
    except ValueError:
        raise SceneError(f"--{name} must be numbers separated by commas, got {shown(text)}") from None


#: the grid of each study when --seeds, --m or --a are not given
DEFAULTS = {"count": ("0:6", "0.5,1,1.5,2,3,5", "0,3,5,8,12"), "shape": ("0:8", "0.5,0.75,1,2,3,5", "0,0.5,1,1.5,2,3")}


def run(args):
    base = load_scene(args.scene)
    d_seeds, d_m, d_a = DEFAULTS[args.study]
    seeds = ens.parse_seeds(d_seeds if args.seeds is None else args.seeds)
    # an empty --m '' is no values, not the default grid
    ms, as_ = _floats("m", d_m if args.m is None else args.m), _floats("a", d_a if args.a is None else args.a)
    if args.target_triangles < 1 or args.target_iterations < 1 or args.max_passes < 1:
        raise SceneError("--target-triangles, --target-iterations and --max-passes must be positive")
    if args.study == "shape":
        return run_shape(args, base, seeds, ms, as_)
    tasks = cal.calibration_tasks(base, seeds, ms, as_, args.target_triangles, args.max_passes)
    check_stop_rules(tasks, args)  # the size limits too, before anything runs
    executor = ens.make_executor(jobs_from_args(args), args.scheduler)
    info = {"command": "calibrate", "scene": args.scene, "seeds": args.seeds or d_seeds, "m": ms, "a": as_,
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


# ------------------------------------------------------------ curve shape
def run_shape(args, base, seeds, ms, as_):
    """``--study shape``: the grid with the void-ratio readings and the boundary flow recorded; tables and plots."""
    tasks = cal.shape_tasks(base, seeds, ms, as_, args.target_triangles, args.max_passes)
    executor = ens.make_executor(jobs_from_args(args), args.scheduler)
    info = {"command": "calibrate --study shape", "scene": args.scene, "seeds": [seeds[0], seeds[-1] + 1], "m": ms,
            "a": as_, "target_triangles": args.target_triangles, "max_passes": args.max_passes}
    res = ens.run_ensemble(tasks, args.out, executor, force=args.force, progress=not args.quiet, info=info)
    runs = cal.analyse_shape(args.out, tasks, res.rows)
    table = cal.summarise_shape(runs)
    path = cal.write_shape_tables(args.out, runs, table)
    if runs:
        plot_shape(args.out, tasks, res.rows, table)
    if not args.quiet:
        print(f"{args.out}: {len(tasks)} runs ({res.ran} run now, {res.skipped} already complete, {len(res.failed)} failed); table {path}")
        for r in table:
            if r["reading"] == "fixed":
                print(f"  m={r['m']:g} a={r['a']:g}: fall of e {_g(r['fall_median'])} (5-95 %: {_g(r['fall_p5'])}-{_g(r['fall_p95'])}), "
                      f"early {_g(r['early_median'])}: {r['verdict']}; from yield early {_g(r['early_yield_median'])}: "
                      f"{r['verdict_yield']}")
    return 1 if res.failed else 0
