"""``triclast bench``: the benchmarks of the source tree (bench/*.py).

``triclast bench accuracy --out DIR`` runs bench/accuracy.py (what each
accuracy mode costs and breaks); ``triclast bench speed --out DIR`` runs
bench/speed.py (the exact engine's speed and where its time goes).  Both
live in the repository's bench/ folder, next to src/: they are studies,
not part of the installed library.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

from triclast.errors import SceneError

HELP = "benchmarks: accuracy modes against time, speed of the exact engine"

_NAMES = ("accuracy", "speed")


def bench_dir():
    """The repository's bench/ folder (src/triclast/commands -> ../../../bench)."""
    return Path(__file__).resolve().parents[3] / "bench"


def load(name):
    path = bench_dir() / f"{name}.py"
    if not path.is_file():
        raise SceneError(f"bench/{name}.py is not here ({path}); the benchmarks run from a source checkout of triclast")
    spec = importlib.util.spec_from_file_location(f"triclast_bench_{name}", path)
    assert spec is not None and spec.loader is not None  # a .py file that is there always has both
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def add_parser(sub):
    p = sub.add_parser("bench", help=HELP, description=HELP)
    bsub = p.add_subparsers(dest="bench", metavar="BENCHMARK")
    bsub.required = True
    a = bsub.add_parser("accuracy", help="every accuracy mode: time per 1000 iterations / 100 passes and divergence from exact")
    a.add_argument("--out", required=True, help="output folder (results.json, table.md, plots)")
    a.add_argument("--force", action="store_true", help="replace an earlier result in --out")
    a.add_argument("--quick", action="store_true", help="a few minutes: fewer settings, seeds and iterations")
    a.add_argument("--docs", nargs="?", const="docs", default=None, metavar="DIR",
                   help="also rewrite the results section of DIR/accuracy.md (default docs)")
    s = bsub.add_parser("speed", help="iterations per second of R12, cost growth with the sample, a cProfile summary")
    s.add_argument("--out", required=True, help="output folder (speed.json, profile.txt, plot)")
    s.add_argument("--force", action="store_true", help="replace an earlier result in --out")
    s.add_argument("--quick", action="store_true", help="fewer repeats and iterations")
    s.add_argument("--docs", nargs="?", const="docs", default=None, metavar="DIR",
                   help="also rewrite the 'Initialisation (R12)' section of DIR/performance.md (default docs)")
    return p


def run(args):
    from triclast.runfolder import RunFolder

    mod = load(args.bench)
    # a run folder like any other: a user's folder is never written into, --force replaces only an earlier result
    with RunFolder(args.out, force=args.force, command=f"bench {args.bench}", argv=getattr(args, "argv", None)) as folder:
        mod.run(folder.path, quick=args.quick, docs=args.docs, log=lambda s: print(s, flush=True))
        for p in sorted(folder.path.rglob("*")):
            if p.is_file() and p.name != "run.json" and not p.name.endswith(".tmp"):
                folder.file(p.relative_to(folder.path).as_posix())
    return 0
