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
draws them).

The shape study's curves need its 192 runs (and the 6000 triangles' its 48
longer ones), too long to rerun here: ``--shape DIR`` and ``--shape6000
DIR`` redraw them from the finished folders of::

    nice -n 10 triclast calibrate --study shape --m 1,2,3,5 --a 0,0.5,1,1.5,2,3 --seeds 0:8 --jobs 1 --out out/shape
    nice -n 10 triclast calibrate --study shape --m 1,3 --a 0,1,3 --seeds 0:8 --target-triangles 6000 --jobs 1 --out out/shape6000
    python bench/calibration_figures.py --shape out/shape --shape6000 out/shape6000

with the very drawing of ``triclast calibrate --study shape``
(:func:`triclast.ensemble.plots.plot_shape`, into ``DIR/plots``), copied
to ``docs/img/shape_normalised``, ``shape_curves_fixed`` and
``shape_flow`` (and ``shape6000_normalised``), each a PDF beside a 300 dpi
PNG.  The runs are deterministic: the table each folder gives is compared,
cell for cell, with ``docs/shape_table.csv`` (``shape6000_table.csv``) and
every difference printed; ``--tables`` then writes the folder's table
there (after a change of the measures; the maps are redrawn from it).  With ``--shape`` or ``--shape6000`` only the shape study's
figures are drawn (the count study's 24 runs are not rerun).
"""

from __future__ import annotations

import argparse
import csv
import json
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


#: the figures of a finished shape study copied into docs/img: {folder option: (table, {plots/ name: docs/img/ name})}
SHAPE_FIGURES = {
    "shape": ("shape_table.csv", {"shape_normalised": "shape_normalised", "shape_curves_fixed": "shape_curves_fixed",
                                  "shape_flow": "shape_flow"}),
    "shape6000": ("shape6000_table.csv", {"shape_normalised": "shape6000_normalised"}),
}


def table_differences(want: list[dict[str, str]], got: list[dict[str, str]]) -> list[str]:
    """Every cell of *want* that *got* does not hold as written (rows keyed by m, a and reading; columns of *want*)."""
    key = ("m", "a", "reading")
    have = {tuple(r[k] for k in key): r for r in got}
    out = []
    for r in want:
        k = tuple(r[c] for c in key)
        g = have.pop(k, None)
        if g is None:
            out.append(f"m={k[0]} a={k[1]} {k[2]}: no such row in the rerun")
            continue
        out += [f"m={k[0]} a={k[1]} {k[2]} {c}: {r[c]} (docs) != {g.get(c)} (rerun)" for c in r if g.get(c) != r[c]]
    out += [f"m={k[0]} a={k[1]} {k[2]}: a row the docs do not have" for k in have]
    return out


def shape_figures(folder: Path, docs: Path, which: str, write_tables: bool) -> int:
    """Redraw a finished shape study's figures (triclast calibrate's own plot_shape) and copy them into docs/img."""
    from triclast.ensemble import calibrate as cal
    from triclast.ensemble.plots import plot_shape
    from triclast.ensemble.run import completed_row, csv_text
    from triclast.scene import load_scene

    try:
        info = json.loads((folder / "ensemble.json").read_text())
    except (OSError, ValueError) as exc:
        print(f"{folder}: not an ensemble folder ({exc})", file=sys.stderr)
        return 1
    if info.get("command") != "calibrate --study shape":
        print(f"{folder}: not a 'triclast calibrate --study shape' folder", file=sys.stderr)
        return 1
    seeds = list(range(*info["seeds"]))
    tasks = cal.shape_tasks(load_scene(info["scene"]), seeds, info["m"], info["a"], info["target_triangles"],
                            info["max_passes"])
    rows = [completed_row(t, folder) for t in tasks]
    missing = [t.name for t, r in zip(tasks, rows) if r is None]
    if missing:
        print(f"{folder}: {len(missing)} of {len(tasks)} runs not complete (first {missing[0]}); finish the study first",
              file=sys.stderr)
        return 1
    runs = cal.analyse_shape(folder, tasks, rows)
    table = cal.summarise_shape(runs)
    text = csv_text(cal.SHAPE_COLUMNS, table)
    name, copies = SHAPE_FIGURES[which]
    target = docs / name
    diff = table_differences(_rows(target.read_text()), _rows(text))
    print(f"{folder}: {len(tasks)} runs, m {info['m']}, a {info['a']}, seeds {seeds[0]}:{seeds[-1] + 1}, "
          f"{info['target_triangles']} triangles; table against {target}: "
          f"{'the same, cell for cell' if not diff else f'{len(diff)} cells differ'}")
    for d in diff:
        print("  " + d)
    if write_tables:
        target.write_text(text)
        print("wrote", target)
    plot_shape(folder, tasks, rows, table)
    for src, dst in copies.items():
        for ext in ("pdf", "png"):
            shutil.copyfile(folder / "plots" / f"{src}.{ext}", docs / "img" / f"{dst}.{ext}")
            print("wrote", docs / "img" / f"{dst}.{ext}")
    print((folder / "plots" / "shape.md").read_text())
    return 0


def _rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(text.splitlines()))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=Path("out/calibration-curves"))
    ap.add_argument("--docs", type=Path, default=Path("docs"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--shape", type=Path, metavar="DIR", help="a finished shape study (the 192 runs): redraw its curves")
    ap.add_argument("--shape6000", type=Path, metavar="DIR",
                    help="a finished shape study to 6000 triangles (the 48 runs): redraw its normalised curves")
    ap.add_argument("--tables", action="store_true",
                    help="after the comparison, write the shape folders' tables into docs/ (after a change of the measures)")
    args = ap.parse_args(argv)
    if args.shape or args.shape6000:
        import matplotlib

        matplotlib.use("Agg")
        rc = 0
        for which in ("shape", "shape6000"):
            folder = getattr(args, which)
            if folder is not None:
                rc |= shape_figures(folder, args.docs, which, args.tables)
        if rc == 0 and args.shape:
            shape_maps(args.docs)  # from the table just compared (or written)
        return rc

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
