"""The figures and tables of docs/paper.md's "The paradox" (issue 24), from a ``triclast study`` of both stress rules.

Usage::

    nice -n 10 triclast study size --sizes 10,20 --seeds 0:16 --seeds-for 20=0:8 \\
        --param stress=fair-share,load-paths --jobs 1 --out out/paradox
    PYTHONPATH=src python bench/paradox_figures.py out/paradox --docs docs

It reads only what the study wrote (``size_loads.csv``, ``size.csv``,
``size_runs.csv``, ``size_fractal.csv`` and each task's ``grading.csv``,
``state.json`` and ``load_shares.csv``), copies the tables to
``docs/paradox/`` and draws, in the style of the paper's figures,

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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", help="the study folder (triclast study size ... --out DIR)")
    ap.add_argument("--docs", default="docs", help="the docs folder to write into")
    ap.add_argument("--seed", type=int, default=0, help="the seed of the sample pictures")
    args = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    from triclast import plot
    from triclast.effects.loads import LoadPaths
    from triclast.io import load_state

    root = Path(args.study)
    docs = Path(args.docs)
    (docs / "paradox").mkdir(parents=True, exist_ok=True)
    for name in ("size.csv", "size_runs.csv", "size_loads.csv", "size_fractal.csv"):
        shutil.copyfile(root / name, docs / "paradox" / name)
    colors = {"fair-share": "tab:blue", "load-paths": "tab:orange"}
    styles = {10: "-", 20: "--", 40: ":"}

    # the share of fractures at zero load, pass by pass (binned by stress from yield)
    loads = _rows(root / "size_loads.csv")
    fig, axes = plot.subplots(1, 2, figsize=(7.2, 2.9), gridspec_kw={"wspace": 0.32})
    for key in sorted({(r["stress"], int(r["nx"])) for r in loads}):
        rule, n = key
        rows = [r for r in loads if (r["stress"], int(r["nx"])) == key and float(r["from"]) >= 1.0]
        mid = [float(r["from"]) * (float(r["to"]) / float(r["from"])) ** 0.5 if r["to"] != "inf" else float(r["from"]) * 1.4
               for r in rows]
        lab = f"{rule}, {n} x {n} ({rows[0]['seeds']} seeds)" if rows else rule
        axes[0].plot(mid, [_f(r["zero_load_share"]) or 0.0 for r in rows], styles.get(n, "-"), marker="o", ms=3,
                     color=colors[rule], label=lab)
        axes[1].plot(mid, [_f(r["zero_load_triangles"]) or 0.0 for r in rows], styles.get(n, "-"), marker="o", ms=3,
                     color=colors[rule], label=lab)
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel(r"stress from yield $\sigma/\sigma_y$ (log scale)")
        plot.log_ticks(ax, "x")
    axes[0].set_ylabel("share of the fractures")
    axes[0].set_title("(a) fractures of triangles carrying no load", fontsize=8)
    axes[1].set_ylabel("share of the triangles")
    axes[1].set_title("(b) triangles carrying no load", fontsize=8)
    axes[0].legend(fontsize=7, loc="upper left")
    plot.save(axes[0], docs / "img" / "paradox_zero_load.png",
              caption="The paradox, pass by pass: (a) of the fractures of every pass whose stress falls in a bin of "
                      "sigma/sigma_y (sigma_y: 5 % of the initial triangles broken), the share that broke a triangle carrying "
                      "no load at the pass start (the load paths of R22-R25; under the fair share they decide nothing); (b) "
                      "the mean share of the triangles present that carry none. Pooled over the seeds of each rule and size.")

    # gradings: the sub-sample's final grading by number, median and 5-95 % over the seeds
    fig, ax = plot.subplots(1, 1, figsize=(4.6, 3.2))
    ax = ax[0]
    runs = _rows(root / "size_runs.csv")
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
        ax.fill_between(sizes, lo, hi, step="post", color=colors[rule], alpha=0.15, lw=0)
        ax.step(sizes, med, styles.get(n, "-"), where="post", color=colors[rule], label=f"{rule}, {n} x {n} ({len(curves)})")
    ax.set_xscale("log")
    ax.set_xlabel(plot.SIZE_LABEL + ", log scale")
    ax.set_ylabel(r"percentage by number with size $\leq d$")
    ax.legend(fontsize=7, loc="upper left")
    plot.save(ax, docs / "img" / "paradox_grading.png",
              caption="The sub-sample's grading at the stop (2083 triangles per 200 initial ones): the percentage by number "
                      "of triangles of size <= d, the median (line) and 5-95 % (band) of the seeds, per stress rule and size.")

    # one seed's final samples, coloured by load
    fig, axes = plot.subplots(1, 2, figsize=(7.2, 3.9), gridspec_kw={"wspace": 0.15})
    states = {}
    for rule in ("fair-share", "load-paths"):
        t = f"nx10_stress{rule}_seed{args.seed:04d}"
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
    plot.save(axes[0], docs / "img" / "paradox_loads.png",
              caption=f"Seed {args.seed}, 10 x 10, at the stop: the sample coloured by the load each triangle carries per unit "
                      "stress (the load paths of R22-R25, log scale; pale grey: none). Under the fair share (left) the loads "
                      "decided nothing; under load paths (right) they decided every fracture.")
    print("wrote", docs / "img" / "paradox_zero_load.png", docs / "img" / "paradox_grading.png",
          docs / "img" / "paradox_loads.png", "and", docs / "paradox")


if __name__ == "__main__":
    main()
