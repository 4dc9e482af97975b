"""The figures and tables of docs/paper.md's "The paradox" (issue 24), from a ``triclast study`` of both stress rules.

Usage (the 10 x 10 study of docs/paper.md, 16 seeds of each rule)::

    nice -n 10 triclast study size --sizes 10 --seeds 0:16 --param stress=fair-share,load-paths \\
        --jobs 1 --out out/paradox10
    PYTHONPATH=src python bench/paradox_figures.py out/paradox10 --docs docs

and with the 20 x 20 sample too (8 seeds)::

    nice -n 10 triclast study size --sizes 10,20 --seeds 0:16 --seeds-for 20=0:8 \\
        --param stress=fair-share,load-paths --jobs 1 --out out/paradox
    PYTHONPATH=src python bench/paradox_figures.py out/paradox --docs docs

It prints the table of docs/paper.md's "The paradox" (:func:`summary_table`;
tests/test_r21_r27_load_paths.py keeps the page equal to the tables it
copies).

It reads only what the study wrote (``size_loads.csv``, ``size.csv``,
``size_runs.csv``, ``size_fractal.csv`` and each task's ``grading.csv``,
``history.csv``, ``readings.csv`` and ``state.json``), copies the tables to
``docs/paradox/`` and draws, in the style of the paper's figures (:func:`triclast.plot.style`),
each as a vector PDF beside a 300 dpi PNG (``paradox_*.pdf`` with every ``paradox_*.png``
below) and no caption in the picture (the captions are docs/paper.md's); where a figure shades the
5-95 % of the seeds, its legend shows each series' band behind its median line and keys the two,

- ``docs/img/paradox_curves.png``: the compression curves of figure 9 from
  yield, every reading of the sub-sample's void ratio (fixed, moving,
  whole sample), e - e(sigma_y) against sigma / sigma_y, the median and
  5-95 % of the seeds per rule and size (where at least half the seeds
  still run), and ``docs/paradox/curves_from_yield.csv`` its numbers;
- ``docs/paradox/debris_at_stop.csv``: the triangles at the stop carrying
  no load and some, their mean coordination number and median generation
  (:func:`debris_at_stop`);
- ``docs/img/paradox_zero_load.png``: the share of a pass's fractures that
  broke a triangle carrying no load at the pass start, against the stress
  from yield, per rule and size (pooled over the seeds);
- ``docs/img/paradox_grading.png``: the final grading of the sub-sample by
  number, the median and 5-95 % of the seeds, per rule and size;
- ``docs/img/paradox_loads.png``: one seed's final sample under each rule,
  coloured by the load each triangle carries (the load paths of R22-R25).
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _f(v):
    return None if v in ("", None) else float(v)


#: the table of docs/paper.md's "The paradox": (measure of size.csv, its heading, digits)
SUMMARY = (("zero_load_fractures", "fractures at zero load", 3), ("zero_load_fractures_y5", "the same from yield", 3),
           ("little_load_fractures", "fractures at < 1/4 of the fair share", 3), ("net_fall", "fall of e", 3),
           ("early", "early share", 2),
           ("early_y5", "early share from yield", 2),
           ("fall_y5", "fall of e from yield", 3), ("decades_y5", "decades of stress from yield", 2),
           ("max_generation", "deepest generation", 0), ("e0", "e0", 3))


def _num(v, digits):
    return "-" if v in ("", None) else f"{float(v):.{digits}f}"


def summary_table(folder):
    """docs/paper.md's table of the paradox, from the study's tables copied to *folder* (docs/paradox).

    One row per stress rule and size: the seeds, and for each measure of
    :data:`SUMMARY` the median over the seeds with its 95 % bootstrap
    interval in brackets; then the fractal dimension of the pooled grading
    at the stop with its 95 % interval (``size_fractal.csv``), and the
    shape verdict of docs/calibration.md
    (:func:`triclast.ensemble.calibrate.shape_verdict`) of the curve from
    the first pass (the net fall from e0) and from yield.
    """
    folder = Path(folder)
    rows = _rows(folder / "size.csv")
    fractal = {(r["stress"], r["nx"]): r for r in _rows(folder / "size_fractal.csv")
               if abs(float(r["per_initial"]) - 10.415) < 1e-9}
    groups = sorted({(r["stress"], int(r["nx"])) for r in rows}, key=lambda k: (k[1], k[0]))
    from triclast.ensemble.calibrate import shape_verdict

    runs = _rows(folder / "size_runs.csv")
    head = ("| rule | size | seeds | " + " | ".join(h for _, h, _ in SUMMARY)
            + " | D at the stop | shape (figure 9's verdict) | from yield |")
    out = [head, "|---|---|---|" + "---|" * len(SUMMARY) + "---|---|---|"]
    for rule, n in groups:
        by = {r["measure"]: r for r in rows if (r["stress"], int(r["nx"])) == (rule, n)}
        cells = []
        for m, _, d in SUMMARY:
            r = by.get(m)
            if r is None or r["median"] in ("", None):
                cells.append("-")
            elif r["ci_lo"] in ("", None):
                cells.append(_num(r["median"], d))
            else:
                cells.append(f"{_num(r['median'], d)} [{_num(r['ci_lo'], d)}, {_num(r['ci_hi'], d)}]")
        f = fractal.get((rule, str(n)))
        if f is None or f["D"] in ("", None):
            dcell = "no power law" + (f" ({float(f['power_law_share']):.0%} of resamples)" if f and f["power_law_share"] else "")
        else:
            dcell = f"{float(f['D']):.2f} [{_num(f['lo'], 2)}, {_num(f['hi'], 2)}]"
        seeds = by["e0"]["n"] if "e0" in by else "?"
        mine = [r for r in runs if (r["stress"], int(r["nx"])) == (rule, n)]
        verdicts = []
        for early, fall in (("early", "net_fall"), ("early_y5", "fall_y5")):
            got = [float(r[early]) for r in mine if r[early] not in ("", None)]
            verdicts.append(shape_verdict(_f(by[early]["median"]) if early in by else None,
                                          _f(by[fall]["median"]) if fall in by else None,
                                          sum(1 for v in got if v > 0.5) / len(got) if got else 0.0))
        out.append(f"| {rule} | {n} x {n} | {seeds} | " + " | ".join(cells) + f" | {dcell} | " + " | ".join(verdicts) + " |")
    return "\n".join(out) + "\n"


def debris_at_stop(root, size=10):
    """Rows per stress rule: the triangles at the stop carrying no load and those carrying some, pooled over the seeds.

    For each group, the count, the mean coordination number C of R15 and
    the median generation, from every complete task's final state of the
    sample *size* (the load paths of R22-R25 computed on it, under either
    rule).
    """
    import statistics

    from triclast.effects.coordination import Coordination
    from triclast.effects.loads import LoadPaths
    from triclast.io import load_state

    root = Path(root)
    out = []
    runs = _rows(root / "size_runs.csv")
    for rule in sorted({r["stress"] for r in runs}):
        acc = {"none": ([], []), "some": ([], [])}
        tasks = [r["task"] for r in runs if r["stress"] == rule and int(r["nx"]) == size]
        for t in tasks:
            st = load_state(root / "tasks" / t / "state.json")
            lp = LoadPaths(st)
            lp.update()
            c = Coordination(st).update()
            for tid, tri in st.tris.items():
                cs, gs = acc["none" if lp.load[tid] == 0 else "some"]
                cs.append(c[tid])
                gs.append(tri.r)
        for k, (cs, gs) in acc.items():
            out.append({"stress": rule, "nx": size, "seeds": len(tasks), "load": k, "triangles": len(cs),
                        "mean_C": f"{statistics.mean(cs):.2f}" if cs else "",
                        "median_generation": statistics.median(gs) if gs else ""})
    return out


def _band_legend(fig, series, keys_apart):
    """The legend over the panels (:func:`triclast.plot.band_legend`): a column a rule, its series in drawing order."""
    from triclast import plot

    columns: dict[str, list] = {}
    for rule, band, line in series:
        columns.setdefault(rule, []).append((band, line))
    return plot.band_legend(fig, list(columns.values()), keys_apart=keys_apart)


def _texts(fig):
    """Every visible text of *fig* (titles, labels, ticks, legends): what a test reads of a figure it does not see."""
    import matplotlib.text

    return [t.get_text() for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text().strip()]


def main(argv=None):
    """Copy the tables, draw the figures; return every figure's texts by name (``curves``, ``zero_load``, ...)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", help="the study folder (triclast study size ... --out DIR)")
    ap.add_argument("--docs", default="docs", help="the docs folder to write into")
    ap.add_argument("--seed", type=int, default=0, help="the seed of the sample pictures")
    ap.add_argument("--size", type=int, default=10, help="the sample size (squares a side) of the sample pictures")
    args = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import warnings

    import numpy as np

    # a grid stress no seed reaches gives an all-nan column: drawn as a gap, not worth a warning
    warnings.filterwarnings("ignore", "All-NaN slice encountered", RuntimeWarning)

    from triclast import plot
    from triclast.effects.loads import LoadPaths
    from triclast.ensemble.plots import study_label
    from triclast.io import load_state

    root = Path(args.study)
    docs = Path(args.docs)
    (docs / "paradox").mkdir(parents=True, exist_ok=True)
    for name in ("size.csv", "size_runs.csv", "size_loads.csv", "size_fractal.csv"):
        shutil.copyfile(root / name, docs / "paradox" / name)
    written: list[Path] = []
    texts: dict[str, list[str]] = {}
    with plot.style():  # the print sizes of triclast's own figures
        colors = {"fair-share": "tab:blue", "load-paths": "tab:orange"}
        styles = {10: "-", 20: "--", 40: ":"}

        # the compression curves from yield, every reading (figure 9's, and the two other readings of e)
        from fractions import Fraction

        from triclast.measures import yield_point

        runs = _rows(root / "size_runs.csv")
        readings = ("fixed", "moving", "whole")
        grid = np.logspace(0.0, 2.0, 81)
        fig, axes = plot.subplots(1, 3, figsize=(7.2, 3.1), sharey=True, layout="constrained")
        table = []
        curve_series = []  # (rule, band, median line) of the first panel, for the legend
        for key in sorted({(r["stress"], int(r["nx"])) for r in runs}):
            rule, n = key
            curves: dict[str, list[np.ndarray]] = {k: [] for k in readings}
            for r in runs:
                if (r["stress"], int(r["nx"])) != key:
                    continue
                hist = [{"pass": int(h["pass"]), "stress": float(h["stress"]), "fractures": int(h["fractures"]),
                         "n": int(h["n"])} for h in _rows(root / "tasks" / r["task"] / "history.csv")]
                y = yield_point(hist, Fraction(5, 100))
                if y is None:
                    continue
                rd = _rows(root / "tasks" / r["task"] / "readings.csv")
                pts = [(float(p["stress"]) / y["stress"], p) for p in rd[1:] if p["stress"]]
                for k in readings:
                    e_from = float(rd[0][k])
                    for x, p in pts:
                        if x < 1.0:
                            e_from = float(p[k])
                    xs = np.array([x for x, _ in pts if x >= 1.0])
                    es = np.array([float(p[k]) for x, p in pts if x >= 1.0]) - e_from
                    # e at each grid stress: the last level at or below it (nan beyond the run's last level)
                    idx = np.searchsorted(xs, grid, side="right") - 1
                    v = np.where(idx >= 0, es[np.clip(idx, 0, None)] if len(es) else 0.0, 0.0)
                    v = np.where(grid <= (xs[-1] if len(xs) else 1.0), v, np.nan)
                    curves[k].append(v)
            for ax, k in zip(axes, readings):
                arr = np.array(curves[k])
                alive = np.sum(~np.isnan(arr), axis=0)
                ok = alive >= max(1, (len(arr) + 1) // 2)
                med = np.where(ok, np.nanmedian(np.where(np.isnan(arr), np.nan, arr), axis=0), np.nan)
                lo = np.where(ok, np.nanpercentile(arr, 5, axis=0), np.nan)
                hi = np.where(ok, np.nanpercentile(arr, 95, axis=0), np.nan)
                band = ax.fill_between(grid, lo, hi, step="post", color=colors[rule], alpha=0.12, lw=0)
                (line,) = ax.step(grid, med, styles.get(n, "-"), where="post", color=colors[rule], lw=1,
                                  label=f"{study_label([('stress', rule), ('nx', n)])} (n={len(arr)})")
                if ax is axes[0]:
                    curve_series.append((rule, band, line))
                for x, m, a, b, na in zip(grid, med, lo, hi, alive):
                    table.append({"stress": rule, "nx": n, "reading": k, "sigma_over_sigma_y": f"{x:.6g}",
                                  "seeds": int(na), "median": "" if np.isnan(m) else f"{m:.6g}",
                                  "p5": "" if np.isnan(a) else f"{a:.6g}", "p95": "" if np.isnan(b) else f"{b:.6g}"})
        titles = {"fixed": "(a) sub-sample, fixed window", "moving": "(b) sub-sample, moving window",
                  "whole": "(c) whole sample below its surface"}
        for ax, k in zip(axes, readings):
            ax.set_xscale("log")
            plot.log_ticks(ax, "x")
            ax.set_xlabel(r"$\sigma/\sigma_y$ (log scale)")
            ax.set_title(titles[k])
        axes[0].set_ylabel(r"$e - e(\sigma_y)$")  # the panels share it
        _band_legend(fig, curve_series, keys_apart=True)  # over no band
        with open(docs / "paradox" / "curves_from_yield.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(table[0]))
            w.writeheader()
            w.writerows(table)
        texts["curves"] = _texts(fig)
        written += plot.save_all(fig, [docs / "img" / "paradox_curves.pdf", docs / "img" / "paradox_curves.png"])

        # the share of fractures at zero load, pass by pass (binned by stress from yield)
        loads = _rows(root / "size_loads.csv")
        fig, axes = plot.subplots(1, 2, figsize=(7.2, 3.2), layout="constrained")
        for key in sorted({(r["stress"], int(r["nx"])) for r in loads}):
            rule, n = key
            rows = [r for r in loads if (r["stress"], int(r["nx"])) == key and float(r["from"]) >= 1.0]
            mid = [float(r["from"]) * (float(r["to"]) / float(r["from"])) ** 0.5 if r["to"] != "inf" else float(r["from"]) * 1.4
                   for r in rows]
            lab = study_label([("stress", rule), ("nx", n)]) + (f" (n={rows[0]['seeds']})" if rows else "")
            axes[0].plot(mid, [_f(r["zero_load_share"]) or 0.0 for r in rows], styles.get(n, "-"), marker="o", ms=3,
                         color=colors[rule], label=lab)
            axes[1].plot(mid, [_f(r["zero_load_triangles"]) or 0.0 for r in rows], styles.get(n, "-"), marker="o", ms=3,
                         color=colors[rule], label=lab)
        for ax in axes:
            ax.set_xscale("log")
            ax.set_xlabel(r"stress from yield $\sigma/\sigma_y$ (log scale)")
            plot.log_ticks(ax, "x")
        axes[0].set_ylabel("share of the fractures")
        axes[0].set_title("(a) fractures of triangles carrying no load")
        axes[1].set_ylabel("share of the triangles")
        axes[1].set_title("(b) triangles carrying no load")
        fig.legend(*axes[0].get_legend_handles_labels(), loc="outside upper center", ncols=4, frameon=False)  # over no curve
        texts["zero_load"] = _texts(fig)
        written += plot.save_all(fig, [docs / "img" / "paradox_zero_load.pdf", docs / "img" / "paradox_zero_load.png"])

        # gradings: the sub-sample's final grading by number, median and 5-95 % over the seeds
        fig, ax = plot.subplots(1, 1, figsize=(4.6, 3.5), layout="constrained")
        ax = ax[0]
        runs = _rows(root / "size_runs.csv")
        grading_series = []
        for key in sorted({(r["stress"], int(r["nx"])) for r in runs}):
            rule, n = key
            tasks = [r["task"] for r in runs if (r["stress"], int(r["nx"])) == key]
            curves = []
            for t in tasks:
                g = _rows(root / "tasks" / t / "grading.csv")
                total = sum(int(r["count_subsample"]) for r in g)
                if not total:
                    continue
                d = {float(r["size"]): int(r["count_subsample"]) for r in g}
                curves.append(d)
            sizes = sorted({s for c in curves for s in c})
            finer = np.array([[sum(v for s2, v in c.items() if s2 <= s) / max(1, sum(c.values())) * 100 for s in sizes]
                              for c in curves])
            med = np.median(finer, axis=0)
            lo, hi = np.percentile(finer, 5, axis=0), np.percentile(finer, 95, axis=0)
            band = ax.fill_between(sizes, lo, hi, step="post", color=colors[rule], alpha=0.15, lw=0)
            (line,) = ax.step(sizes, med, styles.get(n, "-"), where="post", color=colors[rule],
                              label=f"{study_label([('stress', rule), ('nx', n)])} (n={len(curves)})")
            grading_series.append((rule, band, line))
        ax.set_xscale("log")
        ax.set_xlabel(plot.SIZE_LABEL + ", log scale")
        ax.set_ylabel(r"percentage by number with size $\leq d$")
        _band_legend(fig, grading_series, keys_apart=False)  # over no band
        texts["grading"] = _texts(fig)
        written += plot.save_all(fig, [docs / "img" / "paradox_grading.pdf", docs / "img" / "paradox_grading.png"])

        # one seed's final samples, coloured by load
        fig, axes = plot.subplots(1, 2, figsize=(7.2, 3.9), gridspec_kw={"wspace": 0.15})
        states = {}
        for rule in ("fair-share", "load-paths"):
            t = f"nx{args.size}_stress{rule}_seed{args.seed:04d}"
            st = load_state(root / "tasks" / t / "state.json")
            lp = LoadPaths(st)
            lp.update()
            states[rule] = (st, lp)
        vals = [float(v) for _, lp in states.values() for v in lp.load.values() if v > 0]
        rng = (min(vals), max(vals))
        for ax, (rule, (st, lp)) in zip(axes, states.items()):
            plot.draw_sample(st, ax=ax, color_by="load", loads=lp.load, linewidth=0.05, load_range=rng)
            plot.mark_subsample(ax, st.W, st.H, (0.1, 0.6), text=False)
            zero = sum(1 for v in lp.load.values() if v == 0)
            ax.set_title(f"{rule}: {len(st)} triangles, {zero} ({100 * zero / len(st):.0f} %) carry no load", fontsize=8)
        fig.colorbar(axes[0].collections[0], ax=list(axes), orientation="horizontal", label=plot.LOAD_LABEL, shrink=0.6,
                     pad=0.22, aspect=40)
        texts["loads"] = _texts(fig)
        written += plot.save_all(fig, [docs / "img" / "paradox_loads.pdf", docs / "img" / "paradox_loads.png"])
    debris = debris_at_stop(root, args.size)
    with open(docs / "paradox" / "debris_at_stop.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(debris[0]))
        w.writeheader()
        w.writerows(debris)
    print(summary_table(docs / "paradox"))
    print("wrote", *written, "and", docs / "paradox")
    return texts


if __name__ == "__main__":
    main()
