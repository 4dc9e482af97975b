"""``triclast ensemble``: every seed x parameter combination of a scene, on processes or Dask.

Writes ``DIR/tasks/<name>/`` (one result folder per task), ``DIR/ensemble.csv``
(the combined table) and ``DIR/plots/`` (median and 5-95 % bands of the
compression curve, the triangle count and the grading; the spread of the
headline numbers).  See docs/ensembles.md.
"""

from __future__ import annotations

from triclast import ensemble as ens
from triclast.ensemble.plots import plot_ensemble
from triclast.errors import SceneError
from triclast.scene import load_scene

HELP = "run a scene over many seeds and parameters (local processes or Dask), with a combined table and plots"


def add_parser(sub):
    p = sub.add_parser("ensemble", help=HELP, description=HELP)
    add_ensemble_options(p)
    p.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml", help="scene file (TOML); defaults otherwise")
    p.add_argument("--seeds", default="0:8",
                   help="seeds: START:STOP[:STEP] (STOP excluded; 0:N is N seeds), a list A,B,C, or one seed S (default 0:8)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="vary a scene parameter (m, a, s0, iterations, nx, ny, passes, max_triangles, ...); repeat for a grid")
    p.add_argument("--no-plots", action="store_true", help="skip the ensemble plots")
    from triclast.commands.common import add_stress_option

    add_stress_option(p, "every task's compression (--param stress=fair-share,load-paths runs both)")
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
    base = load_scene(args.scene, stress=args.stress)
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
