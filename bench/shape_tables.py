"""The curve-shape study's tables for docs/calibration.md, from a finished study folder.

    PYTHONPATH=src python -m triclast calibrate --study shape --jobs 1 --out out/shape   # the study (long)
    PYTHONPATH=src python bench/shape_tables.py out/shape                                # its tables, as markdown

Prints, per (m, a): the fall of e and the early share (median, 5-95 % over
the seeds) and the verdict under each reading; the share of each run's
log-stress range over which the fixed window's e stays exactly at e0
(median); the solid area in at the top and out at the bottom (median
over the seeds, d0^2); the wall and task time of the study.
"""

from __future__ import annotations

import argparse
import csv
import functools
import json
import math
import statistics
from pathlib import Path

from triclast import ensemble as ens


def _median(rows, key):
    return statistics.median(float(r[key]) for r in rows)

def flat_share(root, task):
    """Share of the run's log-stress range (first level to last) over which e of the fixed window stays at e0."""
    rows = ens.read_task_csv(root, task, "readings")
    if len(rows) < 3:
        return None
    e0 = rows[0]["fixed"]
    pts = rows[1:]
    s1, s2 = pts[0]["stress"], pts[-1]["stress"]
    moved = next((i for i, r in enumerate(pts) if r["fixed"] != e0), None)
    if moved is None:
        return 1.0
    if moved == 0 or s2 <= s1:
        return 0.0
    return math.log(pts[moved - 1]["stress"] / s1) / math.log(s2 / s1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    args = ap.parse_args()
    root = Path(args.folder)
    table = list(csv.DictReader(open(root / "shape.csv")))
    runs = list(csv.DictReader(open(root / "shape_runs.csv")))
    f = lambda v, fmt=".3f": "-" if v in ("", None) else format(float(v), fmt)  # noqa: E731
    cells = sorted({(float(r["m"]), float(r["a"])) for r in table})
    print("| m | a | reading | fall of e, median (5-95 %) | early, median (5-95 %) | seeds with early > 1/2 | verdict |")
    print("|---|---|---|---|---|---|---|")
    for m, a in cells:
        for r in [r for r in table if (float(r["m"]), float(r["a"])) == (m, a)]:
            print(f"| {m:g} | {a:g} | {r['reading']} | {f(r['fall_median'])} ({f(r['fall_p5'])} to {f(r['fall_p95'])}) | "
                  f"{f(r['early_median'], '.2f')} ({f(r['early_p5'], '.2f')} to {f(r['early_p95'], '.2f')}) | "
                  f"{100 * float(r['early_over_half']):.0f} % | {r['verdict']} |")
    print()
    print("| m | a | e flat for (median share of the log-stress range) | in at the top (d0²) | out at the bottom (d0²) "
          "| of it fragments: in / out | decades of stress |")
    print("|---|---|---|---|---|---|---|")
    for m, a in cells:
        names = sorted({r["task"] for r in runs if (float(r["m"]), float(r["a"])) == (m, a)})
        flats = [v for v in (flat_share(root, n) for n in names) if v is not None]
        fixed = [r for r in runs if r["task"] in names and r["reading"] == "fixed"]
        med = functools.partial(_median, fixed)
        print(f"| {m:g} | {a:g} | {statistics.median(flats):.2f} | {med('in_top'):.2f} | {med('out_bottom'):.2f} | "
              f"{med('in_top_fragments'):.2f} / {med('out_bottom_fragments'):.2f} | {med('decades'):.2f} |")
    info = json.loads((root / "ensemble.json").read_text())
    secs = [float(r["seconds"]) for r in ens.read_table(root / "ensemble.csv") if r["seconds"]]
    print()
    print(f"{info['tasks']} runs; ensemble wall time {info['seconds']:.0f} s; task time {sum(secs):.0f} s "
          f"(median {statistics.median(secs):.1f} s, longest {max(secs):.1f} s)")


if __name__ == "__main__":
    main()
