"""Compression at scale: cost per pass and per triangle, and memory, at 20,000, 50,000 and 100,000 triangles.

Run from the repository root (one child process per kernel, one after the other)::

    nice -n 10 python bench/compression_scale.py [--nx 40] [--to 100000] [--modes exact shapely] [--out DIR]

The use case is figure 9's study on 40 x 40 samples (3200 triangles,
``1000 * 40 * 40 / 100`` iterations to loosen them, as the study scales
the default scene).  Each child initialises the sample (seed 0), then
compresses it (m = a = 3) pass by pass up to ``--to`` triangles, timing
every pass in CPU time (``time.process_time``) and reading the resident
memory (``/proc/self/statm``) as it goes.  Per milestone (the first pass
that starts at or above 20,000, 50,000, 100,000 triangles) the table
gives the passes around it (the 10 before and the 10 after), their CPU
ms per pass and per triangle, and the resident memory per triangle
(the increase since the loose sample, over the triangles added).  The
load average is written beside every figure.  Each pass's line of the log
also holds the state's scale (its finest unit, ``2**-scale``), the kernel's
sweep decisions and fallbacks to the exact kernel in that pass (a Shapely
kernel's counters; none for exact) and the garbage collector's full
collections.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()
ROOT = HERE.parents[1]
MILESTONES = (20_000, 50_000, 100_000)


def _rss() -> int:
    """Resident memory of this process, bytes."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def _load() -> float:
    return os.getloadavg()[0]


def child(spec: dict) -> dict:
    from triclast.accuracy import mode_simulation
    from triclast.io import state_hash

    nx, to = spec["nx"], spec["to"]
    c0 = time.process_time()
    sim = mode_simulation(spec["mode"], nx=nx, ny=nx, seed=0, fracture=dict(m=3, a=3, max_triangles=to))
    sim.initialise(1000 * nx * nx // 100)
    init_cpu = time.process_time() - c0
    frac = sim.effect("fracture")
    base_n, base_rss = len(sim.state), _rss()
    # every pass as a line of the log as soon as it is done: a run stopped early keeps what it measured
    log = open(spec["log"], "w") if spec.get("log") else None
    head = {"mode": spec["mode"], "nx": nx, "init_cpu": init_cpu, "loose": base_n, "loose_rss": base_rss}
    if log:
        log.write(json.dumps(head) + "\n")
    passes = []
    kernel = sim.state.kernel
    counted = hasattr(kernel, "decisions")

    def counts() -> tuple[int, int, int]:
        full = gc.get_stats()[2]["collections"]
        if not counted:
            return 0, 0, full
        return kernel.decisions["sweep"], sum(kernel.fallbacks.values()), full

    while frac.stop_reason() is None:
        n = len(sim.state)
        before = counts()
        c = time.process_time()
        sim.compress(1)
        cpu = time.process_time() - c
        after = counts()
        passes.append({"n": n, "cpu": cpu, "rss": _rss(), "load": _load(), "scale": sim.state.scale,
                       "sweeps": after[0] - before[0], "fallbacks": after[1] - before[1], "gc2": after[2] - before[2]})
        if log:
            log.write(json.dumps(passes[-1]) + "\n")
            log.flush()
    if log:
        log.close()
    return {"mode": spec["mode"], "nx": nx, "init_cpu": init_cpu, "loose": base_n, "loose_rss": base_rss,
            "passes": passes, "hash": state_hash(sim.state), "final": len(sim.state)}


def from_log(path: str) -> dict:
    """The result of a child from its pass log (complete or not)."""
    lines = Path(path).read_text().splitlines()
    res = json.loads(lines[0])
    res["passes"] = [json.loads(x) for x in lines[1:] if x.strip()]
    return res


def milestones(res: dict) -> list[dict]:
    rows = []
    ps = res["passes"]
    for m in MILESTONES:
        k = next((i for i, p in enumerate(ps) if p["n"] >= m), None)
        if k is None:
            continue
        window = ps[max(0, k - 10): k + 10]
        ms = [1e3 * p["cpu"] for p in window]
        n = statistics.mean(p["n"] for p in window)
        p = ps[k]
        rows.append({"milestone": m, "pass": k + 1, "triangles": p["n"], "ms_per_pass": statistics.median(ms),
                     "us_per_triangle": 1e3 * statistics.median(ms) / n,
                     "bytes_per_triangle": (p["rss"] - res["loose_rss"]) / max(1, p["n"] - res["loose"]),
                     "rss_mb": p["rss"] / 2**20, "cpu_so_far": sum(q["cpu"] for q in ps[:k]),
                     "load": statistics.mean(q["load"] for q in window)})
    return rows


def table(results: list[dict]) -> str:
    out = ["| kernel | triangles | pass | CPU ms/pass | CPU us/triangle | RSS MB | bytes/triangle added | CPU s so far | load |",
           "|---|---|---|---|---|---|---|---|---|"]
    for res in results:
        for r in milestones(res):
            out.append(f"| {res['mode']} | {r['triangles']:,} | {r['pass']} | {r['ms_per_pass']:.0f} | {r['us_per_triangle']:.1f} "
                       f"| {r['rss_mb']:.0f} | {r['bytes_per_triangle']:.0f} | {r['cpu_so_far']:.0f} | {r['load']:.1f} |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--nx", type=int, default=40)
    ap.add_argument("--to", type=int, default=MILESTONES[-1] + 1000)
    ap.add_argument("--modes", nargs="*", default=["exact"])
    ap.add_argument("--out", default=None, help="folder for the raw per-pass JSON (and each pass's line as it is done)")
    ap.add_argument("--from-log", nargs="*", default=None, metavar="LOG",
                    help="print the table from the pass logs of earlier runs (complete or stopped) and exit")
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(json.loads(args.child))))
        return
    if args.from_log is not None:
        print(table([from_log(p) for p in args.from_log]))
        return
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    results = []
    for mode in args.modes:
        spec = {"mode": mode, "nx": args.nx, "to": args.to}
        if args.out:
            Path(args.out).mkdir(parents=True, exist_ok=True)
            spec["log"] = str(Path(args.out) / f"compression_scale_{mode}.log")
        p = subprocess.run([sys.executable, str(HERE), "--child", json.dumps(spec)], env=env, capture_output=True, text=True)
        if p.returncode:
            raise SystemExit(p.stderr)
        res = json.loads(p.stdout.strip().splitlines()[-1])
        results.append(res)
        print(f"# {mode}: {args.nx}x{args.nx} loosened in {res['init_cpu']:.1f} s CPU to {res['loose']} triangles, "
              f"{len(res['passes'])} passes to {res['final']} (hash {res['hash'][:16]})", flush=True)
        if args.out:
            Path(args.out).mkdir(parents=True, exist_ok=True)
            (Path(args.out) / f"compression_scale_{mode}.json").write_text(json.dumps(res))
    if len({r["hash"] for r in results}) > 1:
        raise SystemExit("the kernels end in different states")
    print(table(results))


if __name__ == "__main__":
    main()
