"""The tables of docs/paper.md's "What figure 9 needs", from finished study folders, and their files copied under docs/.

    PYTHONPATH=src nice -n 10 python -m triclast study size --jobs 1 --out out/size             # the studies (long)
    PYTHONPATH=src nice -n 10 python -m triclast study looseness --jobs 1 --out out/looseness
    PYTHONPATH=src nice -n 10 python -m triclast study looseness --iterations 1000 --target-triangles 12000 \\
        --jobs 1 --out out/long
    PYTHONPATH=src nice -n 10 python -m triclast calibrate --study shape --jobs 1 --out out/shape
    PYTHONPATH=src python bench/figure9_tables.py --size out/size --looseness out/looseness --long out/long \\
        --shape out/shape [--docs docs]                                                            # these tables

Prints the markdown tables (median, 5-95 % and n over the seeds, with the
95 % bootstrap interval of the median where the verdict rests on it) and,
with --docs, copies each study's tables (CSV) to docs/figure9/ and the
pictures the page shows (PICTURES, PDF and PNG) to docs/img/figure9_*.  Every folder is optional: a table
whose study is missing is left out.

    PYTHONPATH=src python bench/figure9_tables.py --redraw docs

redraws the pictures that need only the tables (the size study's measures, the looseness study's e0 figure)
from docs/figure9/ with triclast's own drawing, without the studies.
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
from pathlib import Path


def rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def cell(table: list[dict[str, str]], measure: str, ci: bool = False, fmt: str = ".3f", **where: str) -> str:
    """'median (p5 to p95, n)' of one group and measure of a study table ('-' when absent)."""
    for r in table:
        if r["measure"] == measure and all(r.get(k) == v for k, v in where.items()):
            if not r["median"]:
                return f"- (n = {r['n']})"
            text = f"{float(r['median']):{fmt}} ({float(r['p5']):{fmt}} to {float(r['p95']):{fmt}}, n = {r['n']})"
            if ci:
                text += f" [{float(r['ci_lo']):{fmt}}, {float(r['ci_hi']):{fmt}}]"
            return text
    return "-"


def study_time(folder: Path) -> str:
    """The tasks' time from the task rows, and the ensemble's wall time when its last invocation ran every task.

    A resumed study's ensemble.json times only the last invocation (the
    complete tasks it skipped cost it nothing), so its wall time is left
    out then: docs/paper.md gives the time of each invocation.
    """
    info = json.loads((folder / "ensemble.json").read_text())
    secs = [float(r["seconds"]) for r in rows(folder / "ensemble.csv") if r.get("seconds")]
    wall = f"{info['seconds'] / 60:.0f} min of wall time, " if not info.get("skipped") else ""
    return (f"{info['tasks']} runs, {wall}{sum(secs) / 60:.0f} min of task time "
            f"(median {sorted(secs)[len(secs) // 2]:.0f} s a run, longest {max(secs):.0f} s)")


def void_rise(folder: Path, study: str, key: str) -> dict[str, list[float]]:
    """Per group of *key*: the solid's centroid fall over the whole sample's e0, in d0, run by run.

    The solid and the voids fill the sample space, so the solid's moment
    falls by as much as the voids' rises: S * (centroid fall) is the voids'
    area times the mean height they rose, and over the void area below the
    surface at the start (whole_e0 * S) it is the mean rise of those voids.
    """
    out: dict[str, list[float]] = {}
    for r in rows(folder / f"{study}_runs.csv"):
        if r["centroid_drop"] and r["whole_e0"] and float(r["whole_e0"]) > 0:
            out.setdefault(r[key], []).append(float(r["centroid_drop"]) / float(r["whole_e0"]))
    return out


def net_flow(folder: Path, study: str, key: str) -> dict[str, list[float]]:
    """Per group of *key*: the net solid the sub-sample gained, in d0², run by run (the share times its solid at the start).

    The sub-sample of an n x n sample is n d0 wide and n / 2 tall; its solid
    at the start is its area over 1 + e0.
    """
    out: dict[str, list[float]] = {}
    for r in rows(folder / f"{study}_runs.csv"):
        if r["flow_net_share"] and r["e0"]:
            n = int(r["nx"]) if "nx" in r and r["nx"] else 10
            out.setdefault(r[key], []).append(float(r["flow_net_share"]) * n * n / 2 / (1 + float(r["e0"])))
    return out


def spread_text(v: list[float], fmt: str = ".2f") -> str:
    """'median (min to max, n = ...)' of a list of run values."""
    v = sorted(v)
    mid = v[len(v) // 2] if len(v) % 2 else (v[len(v) // 2 - 1] + v[len(v) // 2]) / 2
    return f"{mid:{fmt}} ({v[0]:{fmt}} to {v[-1]:{fmt}}, n = {len(v)})"


def size_tables(folder: Path) -> None:
    t = rows(folder / "size.csv")
    sizes = sorted({r["nx"] for r in t}, key=int)
    print(f"\n### Size ({study_time(folder)})\n")
    print("| measure | " + " | ".join(f"{n} x {n}" for n in sizes) + " |")
    print("|---|" + "---|" * len(sizes))
    for m, name, ci, fmt in (("e0", "e0 (loose sub-sample)", False, ".3f"),
                             ("early_y5", "early share from yield (5 %)", True, ".2f"),
                             ("early", "early share from the first fracture", True, ".2f"),
                             ("early_y1", "early share from yield (1 %)", False, ".2f"),
                             ("early_y25", "early share from yield (25 %)", False, ".2f"),
                             ("flat_until", "share of log stress with e flat", True, ".2f"),
                             ("net_fall", "net fall of e", True, ".4f"),
                             ("fall_per_decade_y5", "fall of e per decade from yield", False, ".4f"),
                             ("decades_y5", "decades of stress from yield", False, ".2f"),
                             ("flow_net_share", "net solid gained / solid at the start", False, ".4f"),
                             ("first_flow_at", "first flow across a bound (share of log stress)", False, ".2f"),
                             ("whole_fall", "fall of e below the surface", False, ".4f"),
                             ("early_whole_y5", "early share from yield, below the surface", False, ".2f"),
                             ("centroid_drop_share", "fall of the centroid / H", False, ".4f"),
                             ("centroid_drop", "fall of the centroid (d0)", False, ".3f"),
                             ("surface_drop", "fall of the surface (d0)", False, ".3f"),
                             ("fit_decades", "decades of sizes in the fit range", False, ".2f"),
                             ("half_work_at", "half the change by: eq. 4 (share of log stress)", False, ".2f"),
                             ("half_area_at", "half the change by: areas", False, ".2f")):
        print(f"| {name} | " + " | ".join(cell(t, m, ci, fmt, nx=n) for n in sizes) + " |")
    rise = void_rise(folder, "size", "nx")
    print("| mean rise of the voids (centroid fall / whole e0, d0; min to max) | "
          + " | ".join(spread_text(rise[n]) if n in rise else "-" for n in sizes) + " |")
    flow = net_flow(folder, "size", "nx")
    print("| net solid gained by the sub-sample (d0²; min to max) | "
          + " | ".join(spread_text(flow[n]) if n in flow else "-" for n in sizes) + " |")
    print("| the sub-sample's height (d0) | " + " | ".join(f"{0.5 * int(n):g}" for n in sizes) + " |")
    fr = rows(folder / "size_fractal.csv") if (folder / "size_fractal.csv").exists() else []
    if fr:
        print("\nD of the pooled sub-sample grading (number form) at c triangles per initial triangle:\n")
        print("| size | c | seeds | D (95 % interval over the seeds) | resamples a power law | median fit range (decades) |")
        print("|---|---|---|---|---|---|")
        for r in fr:
            if r["seeds"] != "0":
                d = "no power law" if not r["D"] else f"{float(r['D']):.2f}" + (
                    f" ({float(r['lo']):.2f}-{float(r['hi']):.2f})" if r["lo"] else " (no interval)")
                print(f"| {r['nx']} | {float(r['per_initial']):.1f} | {r['seeds']} | {d} | "
                      f"{100 * float(r['power_law_share']):.0f} % | {float(r['decades_median']):.2f} |")
    corr = rows(folder / "size_correlations.csv") if (folder / "size_correlations.csv").exists() else []
    if corr:
        print("\nSpearman's rank correlation of e0 with the shape measures, within each size and over every run:\n")
        print("| group | measure | rho | p | runs |")
        print("|---|---|---|---|---|")
        for c in corr:
            if c["rho"]:
                print(f"| {c['group']} | {c['y']} | {float(c['rho']):+.2f} | {float(c['p']):.2g} | {c['n']} |")


def looseness_tables(folder: Path, title: str) -> None:
    t = rows(folder / "looseness.csv")
    its = sorted({r["iterations"] for r in t}, key=int)
    print(f"\n### {title} ({study_time(folder)})\n")
    print("| measure | " + " | ".join(f"{i} iterations" for i in its) + " |")
    print("|---|" + "---|" * len(its))
    for m, name, ci, fmt in (("e0", "e0 (loose sub-sample)", False, ".3f"), ("triangles_initial", "loose triangles", False, ".0f"),
                             ("early_y5", "early share from yield (5 %)", True, ".2f"),
                             ("early", "early share from the first fracture", True, ".2f"),
                             ("flat_until", "share of log stress with e flat", False, ".2f"),
                             ("net_fall", "net fall of e", True, ".4f"),
                             ("fall_per_decade_y5", "fall of e per decade from yield", False, ".4f"),
                             ("decades", "decades of stress from the first fracture", False, ".2f"),
                             ("whole_fall", "fall of e below the surface", False, ".4f"),
                             ("fit_decades", "decades of sizes in the fit range", False, ".2f"),
                             ("triangles", "triangles at the stop", False, ".0f")):
        print(f"| {name} | " + " | ".join(cell(t, m, ci, fmt, iterations=i) for i in its) + " |")
    corr = rows(folder / "looseness_correlations.csv") if (folder / "looseness_correlations.csv").exists() else []
    if corr:
        print("\nSpearman's rank correlation of e0 with the shape measures, within each initialisation and over every run:\n")
        print("| group | measure | rho | p | runs |")
        print("|---|---|---|---|---|")
        for c in corr:
            if c["rho"]:
                print(f"| {c['group']} | {c['y']} | {float(c['rho']):+.2f} | {float(c['p']):.2g} | {c['n']} |")
    fr = rows(folder / "looseness_fractal.csv") if (folder / "looseness_fractal.csv").exists() else []
    if fr:
        print("\nD of the pooled sub-sample grading (number form) at c triangles per initial triangle:\n")
        print("| iterations | c | seeds | D (95 % interval over the seeds) | resamples a power law | median fit range (decades) |")
        print("|---|---|---|---|---|---|")
        for r in fr:
            if r["seeds"] != "0":
                d = "no power law" if not r["D"] else f"{float(r['D']):.2f}" + (
                    f" ({float(r['lo']):.2f}-{float(r['hi']):.2f})" if r["lo"] else " (no interval)")
                print(f"| {r['iterations']} | {float(r['per_initial']):.1f} | {r['seeds']} | {d} | "
                      f"{100 * float(r['power_law_share']):.0f} % | {float(r['decades_median']):.2f} |")
    print(f"\nThe final gradings' fit: {pooled_final_fit(folder)}")


def pooled_final_fit(folder: Path) -> str:
    """The number-form fit of the runs' final sub-sample gradings pooled generation by generation, and each run's."""
    from collections import Counter

    from triclast.measures import fractal_fit

    pool: Counter[int] = Counter()
    size: dict[int, float] = {}
    each = []
    for g in sorted((folder / "tasks").glob("*/grading.csv")):
        grading = [(int(r["generation"]), float(r["size"]), int(r["count_subsample"])) for r in rows(g)]
        f = fractal_fit(grading, "number")
        if f is not None:
            each.append(f"{f.slope:.2f} (R² {f.r2:.3f}{', D' if f.power_law else ''})")
        for gen, d, n in grading:
            pool[gen] += n
            size[gen] = d
    f = fractal_fit([(gen, size[gen], pool[gen]) for gen in sorted(pool)], "number")
    if f is None:
        return "no fit"
    return (f"pooled over {len(each)} runs: slope {f.slope:.2f}, R² {f.r2:.3f}, {f.sizes} sizes, {f.decades:.2f} decades, "
            f"d = {f.d_min:.3g}-{f.d_max:.3g} d0, " + (f"D = {f.D:.2f}" if f.power_law else f"no power law ({f.reason})")
            + "; each run: " + ", ".join(each))


def shape_tables(folder: Path) -> None:
    t = [r for r in rows(folder / "shape.csv") if r["reading"] == "fixed"]
    info = json.loads((folder / "ensemble.json").read_text())
    print(f"\n### The (m, a) grid from yield ({info['tasks']} runs, {info['seconds'] / 60:.0f} min of wall time)\n")
    as_ = sorted({r["a"] for r in t}, key=float)
    print("Median early share from the first fracture / from yield (5 %), median fall of e from yield, and the verdict "
          "from yield, over the seeds (fixed window):\n")
    print("| m \\ a | " + " | ".join(f"{float(a):g}" for a in as_) + " |")
    print("|---|" + "---|" * len(as_))
    for m in sorted({r["m"] for r in t}, key=float):
        out = []
        for a in as_:
            r = next((x for x in t if x["m"] == m and x["a"] == a), None)
            if r is None:
                out.append("-")
                continue

            def g(k: str, r: dict[str, str] = r) -> str:
                return "-" if not r[k] else f"{float(r[k]):.2f}"

            out.append(f"{g('early_median')} / {g('early_yield_median')} / "
                       f"{'-' if not r['fall_yield_median'] else format(float(r['fall_yield_median']), '.3f')}: "
                       f"{r['verdict_yield']}")
        print(f"| **{float(m):g}** | " + " | ".join(out) + " |")


#: the pictures docs/paper.md shows, per study (the others stay in the study's plots/ folder)
PICTURES = {"size": ("size_curves", "size_measures"), "looseness": ("looseness_e0",), "long": (),
            "shape": ("shape_normalised",)}


def copy(folder: Path | None, docs: Path, name: str) -> None:
    if folder is None:
        return
    (docs / "figure9").mkdir(exist_ok=True)
    (docs / "img").mkdir(exist_ok=True)
    for p in folder.glob("*.csv"):
        if p.name != "ensemble.csv":
            shutil.copy(p, docs / "figure9" / f"{name}_{p.name}" if not p.name.startswith(name) else docs / "figure9" / p.name)
    for stem in PICTURES[name]:
        for suffix in (".pdf", ".png"):  # the vector figure and its 300 dpi PNG, as the study drew them
            p = folder / "plots" / f"{stem}{suffix}"
            if p.exists():
                shutil.copy(p, docs / "img" / f"figure9_{name}_{p.stem.removeprefix(name + '_')}{suffix}")


def typed(rows: list[dict[str, str]]) -> list[dict[str, object]]:
    """A study table's rows with their numbers as the study had them: int, float, None for an empty cell."""
    def cell(v: str) -> object:
        if v == "":
            return None
        for kind in (int, float):
            try:
                return kind(v)
            except ValueError:
                pass
        return v

    return [{k: cell(v) for k, v in r.items()} for r in rows]


#: the figures that need only a study's tables, redrawn from docs/figure9/: (study, figure, docs/img/ name)
FROM_TABLES = (("size", "measures", "figure9_size_measures"), ("looseness", "e0", "figure9_looseness_e0"))


def redraw_from_tables(docs: Path) -> None:
    """The measures and e0 figures the page shows, redrawn from the study tables kept in docs/figure9/ (no study run).

    The curves figure needs every run's history, which only the study's folder holds: it is copied from there
    (``--size DIR --docs``), never redrawn here.
    """
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot
    from triclast.ensemble.plots import draw_study_e0, draw_study_measures

    axes = {"size": ("nx", r"sample size $n_x$ (an $n_x \times n_x$ sample)"), "looseness": ("iterations", "initialisation iterations")}
    for study, figure, target in FROM_TABLES:
        by, label = axes[study]
        runs = typed(rows(docs / "figure9" / f"{study}_runs.csv"))
        with plot.style():
            if figure == "measures":
                fig = draw_study_measures(runs, typed(rows(docs / "figure9" / f"{study}.csv")), by, label)
            else:
                fig = draw_study_e0(runs, typed(rows(docs / "figure9" / f"{study}_correlations.csv")), by)
            for p in plot.save_all(fig, [docs / "img" / f"{target}.pdf", docs / "img" / f"{target}.png"]):
                print("wrote", p)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for k in ("size", "looseness", "long", "shape"):
        ap.add_argument(f"--{k}", type=Path, default=None)
    ap.add_argument("--docs", type=Path, default=None, help="copy the tables and pictures under this docs folder")
    ap.add_argument("--redraw", type=Path, default=None, metavar="DOCS",
                    help="run nothing: redraw the measures and e0 figures from the tables kept in DOCS/figure9/")
    args = ap.parse_args()
    if args.redraw:
        redraw_from_tables(args.redraw)
        return
    if args.size:
        size_tables(args.size)
    if args.looseness:
        looseness_tables(args.looseness, "Looseness: longer initialisations")
    if args.long:
        looseness_tables(args.long, "The stop rule: on to 12000 triangles")
    if args.shape:
        shape_tables(args.shape)
    if args.docs:
        for k in ("size", "looseness", "long", "shape"):
            copy(getattr(args, k), args.docs, k)


if __name__ == "__main__":
    main()
