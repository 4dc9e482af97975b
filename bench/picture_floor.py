"""The floor of ``triclast init``'s pictures: what one picture costs a fresh process, phase by phase, in CPU.

Run from the repository root::

    python bench/picture_floor.py [--rounds 5] [--nx 10]

Each round is a fresh interpreter (``python -c``) that imports what the
painter imports, in its order (numpy with OpenBLAS on one thread, then
matplotlib's figure machinery and triclast.plot), then, apart, the state's
modules (the run's: the painter never imports them, it is handed each
state's float triangles, ``plot.sheet_polygons``), and draws the two
pictures on one sheet as the painter does (``plot.SampleSheet``: the
sheet made ready, figure 1 filled and rendered, the sheet emptied and
retitled, figure 2 filled and rendered), timing every phase with
``time.process_time`` (all threads of the process).  The medians over
the rounds are printed with the load average: the numbers
docs/performance.md uses to bound what the painter can reach (issue 28's
1.1x).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_ROUND = r"""
import importlib, json, sys, time
T = time.process_time
marks = {"start": T()}
import numpy
marks["numpy"] = T()
for m in ("matplotlib.figure", "matplotlib.backends.backend_agg", "matplotlib.collections", "triclast.plot"):
    importlib.import_module(m)
marks["matplotlib and triclast.plot"] = T()
import triclast.state
marks["state modules (the run's)"] = T()
from triclast import plot, sample_pictures as sp
from triclast.state import State
nx = int(sys.argv[1])
solid = State.solid(nx, nx)
polys = plot.sheet_polygons(solid)
marks["the triangles (the run's)"] = T()
sheet = plot.SampleSheet(nx, nx, ax=sp.new_axes(), title=sp.SOLID_TITLE)
marks["sheet made ready"] = T()
sheet.fill_polygons(nx, nx, polys)
sheet.render(["png"], "Fig. 1")
marks["figure 1 filled and rendered"] = T()
sheet.again(sp.LOOSE_TITLE)
marks["sheet emptied and retitled"] = T()
sheet.fill_polygons(nx, nx, polys)
sheet.render(["png"], "Fig. 2")
marks["figure 2 filled and rendered"] = T()
print(json.dumps(marks))
"""


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--nx", type=int, default=10, help="the solid array's size, nx x nx squares (default 10)")
    args = p.parse_args(argv)
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), OPENBLAS_NUM_THREADS="1")  # as the painter sets it
    rows, loads = [], []
    for _ in range(args.rounds):
        out = subprocess.run([sys.executable, "-c", _ROUND, str(args.nx)], env=env, capture_output=True, text=True,
                             check=True)
        marks = json.loads(out.stdout.strip().splitlines()[-1])
        names = list(marks)
        rows.append({b: marks[b] - marks[a] for a, b in zip(names, names[1:])} | {"interpreter": marks["start"]})
        loads.append(os.getloadavg()[0])
    print(f"{args.rounds} fresh processes, {args.nx} x {args.nx}, load {min(loads):.1f}-{max(loads):.1f}; "
          "CPU s, median (min-max):")
    for key in rows[0]:
        v = [r[key] for r in rows]
        print(f"  {key:32s} {statistics.median(v):.3f} ({min(v):.3f}-{max(v):.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
