"""Two sample sizes loosened at the same time, one per core, timed in chunks (docs/performance.md, "Scale").

The growth table of ``bench/speed.py`` runs one sample after the other, so
a change of load between them shows as a change of cost.  Here both run at
once, and each reports, for every chunk of iterations, the CPU time per
iteration, the moves per iteration and the CPU time per move, so that a
sample with twice the triangles and the same height can be compared stage
by stage (the chunks are the same share of each sample's triangle count).

Usage::

    python bench/growth_side_by_side.py                  # 100x100 beside 200x100, 30 % of n in 6 chunks
    python bench/growth_side_by_side.py 40x40 80x40 --share 0.3 --chunks 6
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def child(nx: int, ny: int, total: int, chunks: int) -> None:
    sys.path.insert(0, str(HERE))
    from speed import _sim

    sim = _sim(nx, ny)
    sim.start()
    fall = sim.effect("falling")
    chunk = max(1, total // chunks)
    done = 0
    for _ in range(chunks):
        m0, c0 = fall.moves, time.process_time()
        sim.initialise(chunk)
        done += chunk
        cpu, moves = time.process_time() - c0, fall.moves - m0
        print(f"{nx}x{ny}\t{done}\t{len(sim.state)}\t{cpu / chunk * 1e3:.2f}\t{moves / chunk:.1f}\t{cpu / max(moves, 1) * 1e6:.0f}",
              flush=True)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("sizes", nargs="*", default=["100x100", "200x100"], help="samples as NXxNY (default 100x100 200x100)")
    p.add_argument("--share", type=float, default=0.3, help="iterations as a share of each sample's triangle count")
    p.add_argument("--chunks", type=int, default=6)
    p.add_argument("--child", nargs=4, type=int, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.child:
        child(*args.child)
        return 0
    procs = []
    print("sample\titerations\ttriangles\tCPU ms per iteration\tmoves per iteration\tCPU us per move")
    for size in args.sizes:
        nx, ny = (int(v) for v in size.lower().split("x"))
        total = int(2 * nx * ny * args.share)
        procs.append(subprocess.Popen([sys.executable, __file__, "--child", str(nx), str(ny), str(total), str(args.chunks)]))
    return max(proc.wait() for proc in procs)


if __name__ == "__main__":
    raise SystemExit(main())
