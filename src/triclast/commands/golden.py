"""``triclast golden``: write golden sets (one scene, a seed range, or the built-in suite)."""

from __future__ import annotations

from pathlib import Path

from triclast import golden
from triclast.commands.common import add_size_option, add_stress_option, check_size
from triclast.ensemble.tasks import MAX_TASKS
from triclast.errors import SceneError
from triclast.golden import suite
from triclast.runfolder import clear_output, output_path
from triclast.scene import Scene

HELP = "write a golden set: scene, PCG64 state, draw tape, event log, snapshots, curves"


def add_parser(sub):
    p = sub.add_parser("golden", help=HELP, description=HELP + ". See docs/formats.md and docs/checking-an-engine.md.")
    p.add_argument("scene", nargs="?", default=None, metavar="SCENE", help="a scene file (TOML) or a built-in suite name (see --list)")
    p.add_argument("--seed", default=None, help="seed of the PCG64 stream (default: the scene's)")
    p.add_argument("--seeds", default=None, metavar="A:B", help="one golden set per seed A, A+1, ..., B-1 in OUT/seed-NNNN (an ensemble)")
    p.add_argument("--iterations", default=None, help="initialisation iterations (default: the scene's)")
    p.add_argument("--passes", default=None, help="compression passes (default: the scene's)")
    p.add_argument("--snapshot", action="append", default=None, metavar="STEP",
                   help="snapshot step i<iteration> or p<pass> (repeatable; default i0, i1, i2, i4, ... and p1, p2, p4, ...)")
    p.add_argument("--out", default=None, help="output folder (must be empty unless --force)")
    p.add_argument("--force", action="store_true", help="replace a non-empty output folder")
    p.add_argument("--list", action="store_true", help="list the built-in suite and exit")
    p.add_argument("--suite", default=None, metavar="DIR", help="write every built-in scene to DIR/<name>")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    add_stress_option(p, "the scene's compression (with --suite, every suite scene's; a load-paths set records every "
                         "triangle's load at every pass in tape.jsonl)")
    add_size_option(p)
    return p


def _int(name, text, lo=0):
    if text is None:
        return None
    try:
        v = int(text, 10)
    except ValueError:
        raise SceneError(f"--{name} must be an integer, got {text!r}") from None
    if v < lo:
        raise SceneError(f"--{name} must be >= {lo}, got {v}")
    return v


def _scene(text):
    if text in suite.SUITE:
        return suite.scene(text), text
    path = Path(text)
    if path.suffix == ".toml" or path.exists():
        return Scene.from_toml(path), path.stem
    raise SceneError(f"{text!r} is neither a scene file nor a built-in scene (known: {', '.join(suite.names())})")


def _line(name, man):
    r = man["run"]
    return (f"{name}: {r['iterations']} iterations, {r['passes']} passes, {r['draws']} draws, {r['events']} events, "
            f"{r['triangles']} triangles (generation <= {r['max_generation']})")


def run(args):
    if args.list:
        width = max(map(len, suite.names()))
        for name in suite.names():
            print(f"{name:{width}s} {suite.describe(name)}")
        return 0
    if args.suite:
        if args.scene:
            raise SceneError("give a SCENE or --suite, not both")
        out = output_path(args.suite, "--suite")
        if out.exists() and not out.is_dir():
            raise SceneError(f"--suite {out} exists and is not a folder")
        if out.is_dir() and any(out.iterdir()) and not args.force:
            raise SceneError(f"output folder {out} is not empty; choose another folder or pass --force")
        for name in suite.names():
            clear_output(out / name, args.force)  # refused before the first set is written
        for name in suite.names():
            s = suite.SUITE[name]
            sc = s.scene() if args.stress is None else s.scene().replace(stress=args.stress)
            man = suite.generate(name, out / name, force=args.force, scene=sc)
            if not args.quiet:
                print(_line(name, man))
        return 0
    if not args.scene:
        raise SceneError("give a SCENE (a TOML file or a built-in name), --suite DIR or --list")
    if args.out is None:
        raise SceneError("--out is required")
    if args.seed is not None and args.seeds is not None:
        raise SceneError("give --seed (one golden set) or --seeds A:B (one per seed), not both")
    sc, name = _scene(args.scene)
    over = {"iterations": _int("iterations", args.iterations), "passes": _int("passes", args.passes), "stress": args.stress}
    if over["passes"] is not None:
        over["fracture"] = True
    sc = sc.replace(**{k: v for k, v in over.items() if v is not None})
    check_size(sc, args)
    steps = args.snapshot
    if steps:
        steps = [golden.step_label(*golden.parse_step(s)) for s in steps]
    elif name in suite.SUITE and (suite_steps := suite.SUITE[name].steps):
        steps = list(suite_steps)
    # a suite set on a scripted stream (rounding-removals) records that stream, from the seed it is given
    scripted = suite.SUITE[name] if name in suite.SUITE and suite.SUITE[name].stream is not None and args.scene in suite.SUITE else None
    if args.seeds:
        try:
            a, b = (int(v, 10) for v in args.seeds.split(":"))
        except ValueError:
            raise SceneError(f"--seeds must be A:B (two integers), got {args.seeds!r}") from None
        if not 0 <= a < b:
            raise SceneError(f"--seeds A:B needs 0 <= A < B, got {args.seeds!r}")
        if b - a > MAX_TASKS:
            raise SceneError(f"--seeds {args.seeds} names {b - a} seeds, more than {MAX_TASKS}")
        out = output_path(args.out)
        if out.exists() and not out.is_dir():
            raise SceneError(f"output path {out} exists and is not a folder")
        if out.is_dir() and any(out.iterdir()) and not args.force:
            raise SceneError(f"output folder {out} is not empty; choose another --out or pass --force")
        for seed in range(a, b):
            clear_output(out / f"seed-{seed:04d}", args.force)
        for seed in range(a, b):
            run = sc.replace(seed=seed)
            man = golden.generate(run, out / f"seed-{seed:04d}", name=name, steps=steps, force=args.force,
                                  sim=scripted.simulation(run) if scripted else None)
            if not args.quiet:
                print(_line(f"{name} seed {seed}", man))
        return 0
    seed = _int("seed", args.seed)
    if seed is not None:
        sc = sc.replace(seed=seed)
    man = golden.generate(sc, args.out, name=name, steps=steps, force=args.force, sim=scripted.simulation(sc) if scripted else None)
    if not args.quiet:
        print(_line(f"{args.out}", man))
    return 0
