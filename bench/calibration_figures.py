"""The figures of docs/calibration.md's count study (R18a), redrawn from its table and from the runs its curves show.

Usage::

    nice -n 10 python bench/calibration_figures.py --out out/calibration-curves --docs docs

The full study (``triclast calibrate --out out/calibration``, 150 runs, 25
minutes of task time) wrote ``docs/calibration_table.csv``.  The map of the
median iteration I needs only that table; the curves figure needs the runs
of the four (m, a) it shows, and each run depends only on its scene and
seed, so running those 24 (4 x 6 seeds, about 3 minutes of CPU on a free
core) gives the very runs of the full study.  The folder ``--out`` is an
ensemble folder (resumable).  Written, as ``triclast calibrate`` writes
them (PDF beside a 300 dpi PNG, captions in ``plots/calibration.md``, not in
the pictures): ``docs/img/calibration_map.{pdf,png}`` and
``docs/img/calibration_curves.{pdf,png}``; and, from
``docs/shape_table.csv`` alone, the maps of the shape study
(``docs/img/shape_map.{pdf,png}``, as ``triclast calibrate --study shape``
draws them).  The shape study's curves need its 192 runs (and the 6000
triangles' its 48 longer ones): they are not redrawn here.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

#: the (m, a) of docs/calibration.md's curves: the closest of the readings pass and init+pass, m = a = 3, m = 2, a = 0
PICKS = ((1.0, 12.0), (5.0, 5.0), (2.0, 0.0), (3.0, 3.0))
SEEDS = range(6)


def _cell(v: str) -> object:
    if v == "":
        return None
    if v in ("true", "false"):
        return v == "true"
    try:
        return float(v)
    except ValueError:
        return v


def _table(path: Path) -> list[dict[str, object]]:
    with open(path, newline="") as fh:
        return [{k: _cell(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def shape_maps(docs: Path) -> None:
    """docs/img/shape_map.{pdf,png} from docs/shape_table.csv."""
    from triclast import plot
    from triclast.ensemble.plots import draw_shape_maps

    with plot.style():
        fig = draw_shape_maps(_table(docs / "shape_table.csv"))
        for p in plot.save_all(fig, [docs / "img" / "shape_map.pdf", docs / "img" / "shape_map.png"]):
            print("wrote", p)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=Path("out/calibration-curves"))
    ap.add_argument("--docs", type=Path, default=Path("docs"))
    ap.add_argument("--jobs", type=int, default=1)
    args = ap.parse_args(argv)

    import matplotlib

    from triclast import ensemble as ens
    from triclast.ensemble import calibrate as cal
    from triclast.ensemble.plots import plot_calibration
    from triclast.scene import load_scene

    matplotlib.use("Agg")
    shape_maps(args.docs)
    table = _table(args.docs / "calibration_table.csv")
    base = load_scene(None)
    tasks = [t for m, a in PICKS for t in cal.calibration_tasks(base, list(SEEDS), [m], [a])]
    res = ens.run_ensemble(tasks, args.out, ens.make_executor(args.jobs), info={"command": "bench/calibration_figures.py"})
    if res.failed:
        print(f"{len(res.failed)} runs failed", file=sys.stderr)
        return 1
    runs = cal.analyse(args.out, tasks, res.rows)
    # the same runs as the full study's: their medians are the table's
    full = {(r["m"], r["a"], r["reading"]): r for r in table}
    for r in cal.summarise(runs):
        want = full[(r["m"], r["a"], r["reading"])]
        same = r["I_median"] == want["I_median"] and r["e0_median"] == want["e0_median"]
        print(f"m={r['m']:g} a={r['a']:g} {r['reading']:<10} I_median {r['I_median']:g} (table {want['I_median']:g}), "
              f"e0_median {r['e0_median']:.6g} (table {want['e0_median']:.6g}): {'same' if same else 'DIFFERENT'}")
        if not same:
            return 1
    plot_calibration(args.out, tasks, res.rows, cal.Study(runs, table), picks=PICKS)
    img = args.docs / "img"
    for src, dst in (("calibration", "calibration_map"), ("calibration_curves", "calibration_curves")):
        for ext in ("pdf", "png"):
            shutil.copyfile(args.out / "plots" / f"{src}.{ext}", img / f"{dst}.{ext}")
            print("wrote", img / f"{dst}.{ext}")
    print((args.out / "plots" / "calibration.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
