"""What figure 9's measures cost the paper's compression: CPU time with and without them, interleaved.

    PYTHONPATH=src nice -n 10 python bench/figure9_overhead.py [--repeats 5] [--nx 10]

The default scene (seed 0, m = a = 3) is initialised once; its loose state
is then compressed to 2083 triangles per 200 initial ones with, in turn,
no reporter, the reporters of figure 9 before issue 23 (the flow across
the sub-sample's bounds, the three readings, the grading history), and
all of ``triclast paper``'s (those and the settlement after every pass and
the sub-sample's own fractures).  Each variant runs *repeats* times,
interleaved, so that a change of the machine's load falls on all of them;
the CPU time (``time.process_time``) of each compression, its median and
the ratios to the bare run are printed with the load average.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from triclast.io import state_hash
from triclast.paper.run import compression_reporters, reporter_list
from triclast.rng import Stream
from triclast.scene import Scene
from triclast.simulation import Reporter


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--nx", type=int, default=10)
    args = ap.parse_args()
    n = args.nx
    sc = Scene(nx=n, ny=n, iterations=1000 * n * n // 100, max_triangles=round(2083 * n * n / 100))
    sim = sc.build_simulation()
    sim.initialise(sc.iterations)
    loose = sim.state.copy()

    def variant(name: str) -> list[Reporter]:
        reps = compression_reporters(sc)
        if name == "none":
            return []
        if name == "before":
            return [reps["flow"], reps["readings"], reps["grading"]]
        return reporter_list(reps)

    times: dict[str, list[float]] = {"none": [], "before": [], "paper": []}
    print(f"{n} x {n}, {len(loose)} loose triangles, load average {os.getloadavg()[0]:.2f} at the start")
    snap = sim.stream.snapshot()
    hashes = set()
    for k in range(args.repeats):
        for name in times:
            # the stream continues where the initialisation left it: the same draws, the same run, for every variant
            stream = Stream(state=snap["pcg64"], drawn=snap["drawn"])
            run = sc.build_simulation(state=loose.copy(), stream=stream, reporters=variant(name))
            t0 = time.process_time()
            run.compress()
            times[name].append(time.process_time() - t0)
            hashes.add(state_hash(run.state))
        print(f"repeat {k + 1}: " + ", ".join(f"{name} {v[-1]:.2f} s" for name, v in times.items()), flush=True)
    assert len(hashes) == 1, "the variants must compute the same run (R20)"
    med = {name: statistics.median(v) for name, v in times.items()}
    print("median CPU s: " + ", ".join(f"{name} {v:.2f}" for name, v in med.items())
          + f"; before / none {med['before'] / med['none']:.2f}, paper / none {med['paper'] / med['none']:.2f}, "
            f"paper / before {med['paper'] / med['before']:.2f}; load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
