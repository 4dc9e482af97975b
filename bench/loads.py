"""Load-paths benchmark (issue 24): the CPU time of one load computation against the number of triangles.

Usage::

    nice -n 10 python bench/loads.py [--seed 0] [--sizes 10x10:2000,10x10:4000,20x20:8000] [--repeat 3]

For each size ``NXxNY:N`` it makes the scene's loose sample (1000
iterations), compresses it under the fair share until it holds N triangles
or more (a state with fragments of many generations and their voids), then
times, in CPU time (``time.process_time``: the machine is shared), one
whole load computation from scratch (``LoadPaths(incremental=False)``:
every support asked of the kernel, the envelope, the exact propagation), by
stage, the best of ``--repeat``, and the incremental update of a
load-paths compression to the same size (the mean per pass, beside the
mean CPU time of the whole pass that contains it).
It prints a table: triangles, microseconds per triangle by stage, the
largest denominator of a load in bits.  A linear computation keeps the
microseconds per triangle flat as N grows.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from triclast.effects.loads import LoadPaths
from triclast.scene import Scene


def _state(nx, ny, n, seed, rule="fair-share"):
    sc = Scene.from_dict({"sample": {"nx": nx, "ny": ny}, "run": {"seed": seed},
                          "fracture": {"max_triangles": n, "stress": rule}})
    sim = sc.build_simulation()
    sim.initialise(sc.iterations)
    t = time.process_time()
    sim.compress()
    return sim, time.process_time() - t


def _stages(state, repeat):
    best = None
    for _ in range(repeat):
        lp = LoadPaths(state, incremental=False)
        t0 = time.process_time()
        lp._refresh_supports()
        t1 = time.process_time()
        lp._expose()
        t2 = time.process_time()
        lp._propagate()
        t3 = time.process_time()
        row = (t1 - t0, t2 - t1, t3 - t2)
        if best is None or sum(row) < sum(best):
            best = row
    assert best is not None
    return best, lp


def _incremental(nx, ny, n, seed):
    """Mean CPU time of an incremental update between the passes of a load-paths compression to *n* triangles."""
    sc = Scene.from_dict({"sample": {"nx": nx, "ny": ny}, "run": {"seed": seed},
                          "fracture": {"max_triangles": n, "stress": "load-paths"}})
    sim = sc.build_simulation()
    sim.initialise(sc.iterations)
    fr = sim.effect("fracture")
    # a second incremental graph on the run's own contact graph, timed alone between the passes (the contact
    # graph brought up to date first, as a pass does before it asks for loads)
    mine = LoadPaths(sim.state, contacts=fr.contacts)
    fr.update_coordination()
    mine.update()
    spent, passes, pass_time = 0.0, 0, 0.0
    while fr.stop_reason() is None:
        t = time.process_time()
        sim.compress(passes=1)
        pass_time += time.process_time() - t
        fr.update_coordination()
        t = time.process_time()
        mine.update()
        spent += time.process_time() - t
        passes += 1
    return (spent / passes, pass_time / passes, passes) if passes else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sizes", default="10x10:500,10x10:1000,10x10:2000,10x10:4000,20x20:4000,20x20:8000")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    print(f"# {platform.python_implementation()} {platform.python_version()}, {platform.machine()}; "
          f"load average {os.getloadavg()[0]:.2f} at the start (CPU times below)")
    print("| sample | triangles | supports µs/tri | envelope µs/tri | propagation µs/tri | whole ms | µs/tri "
          "| max denominator bits | load-paths run: passes | incremental update ms/pass | whole pass ms |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for spec in args.sizes.split(","):
        dims, n = spec.split(":")
        nx, ny = (int(v) for v in dims.split("x"))
        sim, _ = _state(nx, ny, int(n), args.seed)
        st = sim.state
        (a, b, c), lp = _stages(st, args.repeat)
        k = len(st)
        bits = max(v.denominator.bit_length() for v in lp.load.values())
        per_pass = _incremental(nx, ny, int(n), args.seed)
        print(f"| {nx} x {ny} | {k} | {1e6 * a / k:.1f} | {1e6 * b / k:.1f} | {1e6 * c / k:.1f} | "
              f"{1e3 * (a + b + c):.1f} | {1e6 * (a + b + c) / k:.1f} | {bits} | "
              + ("- | - | - |" if per_pass is None else
                 f"{per_pass[2]} | {1e3 * per_pass[0]:.1f} | {1e3 * per_pass[1]:.1f} |"))
    print(f"# load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
