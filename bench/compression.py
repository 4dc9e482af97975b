"""Compression benchmark: passes per second against triangle count (issue 3).

Usage::

    python bench/compression.py [--seed 0] [--m 3] [--a 3] [--max-triangles 5000] [--full-c]

Initialises the default 10 x 10 scene (1000 iterations), then runs the
compression pass by pass, timing each pass (coordination, draws, splits,
settling, the ramp's measure) and printing a table of passes per second in
triangle-count bins, the time of the first 200 passes, and how many
coordination numbers the incremental cache saved.  ``--full-c`` recomputes
every coordination number at every pass, to measure what the cache buys.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from triclast.effects import Falling, Removal, Replenishment
from triclast.effects.fracture import Fracture
from triclast.simulation import Simulation
from triclast.state import State


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--m", type=float, default=3.0)
    ap.add_argument("--a", type=float, default=3.0)
    ap.add_argument("--max-triangles", type=int, default=5000)
    ap.add_argument("--full-c", action="store_true", help="no incremental coordination cache")
    args = ap.parse_args(argv)

    frac = Fracture(m=args.m, a=args.a, max_triangles=args.max_triangles, incremental=not args.full_c)
    sim = Simulation(State.solid(10, 10), seed=args.seed, effects=[Removal(), Falling(), Replenishment("/")])
    t0 = time.perf_counter()
    sim.initialise(1000)
    t_init = time.perf_counter() - t0
    sim = Simulation(sim.state, stream=sim.stream, effects=[Falling(), frac])
    sim._started = True
    bins = {}
    t_first200 = None
    t_start = time.perf_counter()
    passes = 0
    while frac.stop_reason() is None:
        n = len(sim.state)
        t = time.perf_counter()
        sim.compress(passes=1)
        dt = time.perf_counter() - t
        passes += 1
        if passes == 200:
            t_first200 = time.perf_counter() - t_start
        b = min(n // 500 * 500, 5000)
        tot, cnt = bins.get(b, (0.0, 0))
        bins[b] = (tot + dt, cnt + 1)
    total = time.perf_counter() - t_start
    print(f"# python {platform.python_version()}, m={args.m:g} a={args.a:g} seed={args.seed}, incremental C: {not args.full_c}")
    print(f"initialisation 1000 iterations: {t_init:.2f} s ({len(sim.state)} triangles after compression)")
    print(f"compression: {passes} passes in {total:.2f} s; first 200 passes {t_first200 if t_first200 else float('nan'):.2f} s")
    print(f"coordination computed {frac.c_computed}, reused {frac.c_saved}")
    print("| triangles at pass start | passes | ms per pass | passes per second |")
    print("|---|---|---|---|")
    for b in sorted(bins):
        tot, cnt = bins[b]
        print(f"| {b}-{b + 499} | {cnt} | {1000 * tot / cnt:.1f} | {cnt / tot:.0f} |")


if __name__ == "__main__":
    main()
