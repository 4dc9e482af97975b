"""``triclast study``: the figure-9 studies of docs/paper.md ("What figure 9 needs"): sample size and looseness.

Runs on the ensemble mechanism (DIR/tasks/, DIR/ensemble.csv, resumable,
local processes or Dask), then writes DIR/<study>_runs.csv (one row of
shape measures a run), DIR/<study>.csv (median, 5-95 %, n and a 95 %
interval of the median per group and measure),
DIR/<study>_correlations.csv (Spearman's rank correlation of e0 with the
shape measures) and the figures DIR/plots/<study>_*.pdf with a 300 dpi
PNG beside each (their captions in DIR/plots/<study>.md), and prints
the verdict.

Every option of the scene file reaches every run (and ``--stress``, the
stress rule of R21); ``--param KEY=V1,V2`` adds grid axes, and the tables
group by them: ``--param stress=fair-share,load-paths`` runs the study
under both stress rules side by side, with every table and plot split by
the rule.
"""

from __future__ import annotations

from triclast import ensemble as ens
from triclast.commands.ensemble import add_ensemble_options, check_stop_rules, jobs_from_args, summary_line
from triclast.ensemble import study as st
from triclast.errors import SceneError
from triclast.scene import load_scene

HELP = "the figure-9 studies: sample size (10 x 10, 20 x 20, 40 x 40) and looseness (longer initialisations)"


def add_parser(sub):
    p = sub.add_parser("study", help=HELP, description=HELP)
    p.add_argument("study", choices=("size", "looseness"), help="size: n x n samples, the stop (and the initialisation) "
                   "scaled with the area; looseness: longer initialisations of the base sample")
    p.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml",
                   help="base scene: every option it sets reaches every run (default: the paper's 10 x 10, m = a = 3)")
    p.add_argument("--seeds", default="0:16", help="seeds, START:STOP or A,B,C (default 0:16)")
    p.add_argument("--sizes", default=",".join(map(str, st.SIZES)), help="size: squares a side (default 10,20,40)")
    p.add_argument("--seeds-for", action="append", default=None, metavar="N=SEEDS",
                   help="size: other seeds for size N (repeatable; default 40=0:8)")
    p.add_argument("--no-scale-iterations", action="store_true",
                   help="size: keep the scene's initialisation instead of 1000 iterations per 200 initial triangles")
    p.add_argument("--iterations", default=",".join(map(str, st.ITERATIONS)),
                   help="looseness: initialisation lengths (default 1000,3000,10000)")
    p.add_argument("--target-triangles", type=int, default=None,
                   help="looseness: the stop (default 2083 per 200 initial triangles)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="a further grid axis over a scene parameter (repeat for more); the tables group by it")
    p.add_argument("--max-passes", type=int, default=5000, help="pass cap of each run (default 5000)")
    from triclast.commands.common import add_stress_option

    add_stress_option(p, "every run of the study (--param stress=fair-share,load-paths runs both, side by side)")
    add_ensemble_options(p)
    return p


def _ints(name, text):
    try:
        vals = [int(v, 10) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SceneError(f"--{name} must be integers separated by commas, got {text!r}") from None
    if not vals or min(vals) < 1:
        raise SceneError(f"--{name} must be positive integers, got {text!r}")
    if len(set(vals)) != len(vals):
        raise SceneError(f"--{name} names a value twice: {text!r}")
    return vals


def run(args):
    base = load_scene(args.scene, stress=args.stress)
    seeds = ens.parse_seeds(args.seeds)
    params = [ens.parse_param(p) for p in args.param]
    for key, _ in params:
        if key in ("nx", "ny", "iterations", "max_triangles"):
            raise SceneError(f"--param {key}: the {args.study} study sets it itself")
    if args.max_passes < 1 or (args.target_triangles is not None and args.target_triangles < 1):
        raise SceneError("--max-passes and --target-triangles must be positive")
    if args.study == "size":
        sizes = _ints("sizes", args.sizes)
        per = {n: seeds for n in sizes}
        for spec in args.seeds_for if args.seeds_for is not None else ["40=0:8"]:
            n_text, eq, s_text = spec.partition("=")
            if not eq:
                raise SceneError(f"--seeds-for must be N=SEEDS (e.g. 40=0:8), got {spec!r}")
            n = _ints("seeds-for", n_text)[0]
            if n in per:
                per[n] = ens.parse_seeds(s_text)
            elif args.seeds_for is not None:
                raise SceneError(f"--seeds-for {n}: {n} is not one of --sizes {args.sizes}")
        tasks = st.size_tasks(base, sizes, per, params, not args.no_scale_iterations, args.max_passes)
        by, axis = "nx", r"sample size $n_x$ (an $n_x \times n_x$ sample)"
    else:
        iterations = _ints("iterations", args.iterations)
        tasks = st.looseness_tasks(base, iterations, seeds, params, args.max_passes, args.target_triangles)
        by, axis = "iterations", "initialisation iterations"
    check_stop_rules(tasks, args)
    executor = ens.make_executor(jobs_from_args(args), args.scheduler)
    info = {"command": f"study {args.study}", "scene": args.scene, "seeds": args.seeds, "params": args.param,
            "sizes": args.sizes if args.study == "size" else None, "seeds_for": args.seeds_for,
            "iterations": args.iterations if args.study == "looseness" else None}
    res = ens.run_ensemble(tasks, args.out, executor, force=args.force, progress=not args.quiet, info=info)
    runs = st.analyse(args.out, tasks, res.rows)
    groups = [by] + [k for k, _ in params]
    table = st.summarise(runs, groups)
    corr = st.rank_correlations(runs, by=groups)
    fractal = st.fractal_by_count(args.out, tasks, res.rows, groups)
    loads = st.loads_by_stress(args.out, tasks, res.rows, groups)
    path = st.write_tables(args.out, args.study, runs, table, groups, corr, fractal, loads)
    if runs:
        from triclast.ensemble.plots import plot_study

        plot_study(args.out, args.study, tasks, res.rows, runs, table, by, axis, corr)
    if not args.quiet:
        print(summary_line(args.out, res) + f"; study table {path}")
        for m in ("early_y5", "early", "flat_until", "net_fall"):
            v = st.size_verdict(table, m, by)
            cells = "; ".join(f"{by} {k}: {med:.3f} ({lo:.3f}-{hi:.3f}, {n} seeds)" for k, (med, lo, hi, n) in
                              (v.get("by_size") or {}).items())
            print(f"  {m}: {cells} -> {v['verdict'] if args.study == 'size' else ('changes' if v['changes'] else 'no change')}")
        for c in corr:
            if c["rho"] is not None:
                print(f"  {c['group']}: Spearman rho(e0, {c['y']}) = {c['rho']:+.2f} (p = {c['p']:.2g}, {c['n']} runs)")
        for f in fractal:
            if f["seeds"]:
                where = ", ".join(f"{k} {f[k]}" for k in groups)
                d = "no power law" if f["D"] is None else f"D = {f['D']:.2f}" + (
                    f" ({f['lo']:.2f}-{f['hi']:.2f})" if f["lo"] is not None else " (no interval)")
                print(f"  {where}, {f['per_initial']:.1f} triangles per initial one ({f['seeds']} seeds): {d}, "
                      f"fit range {f['decades_median']:.2f} decade (median)")
    return 1 if res.failed else 0
