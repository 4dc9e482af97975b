"""The figure-9 studies (issue 23): sample size and looseness, on the ensemble mechanism.

Every task is the base scene (a scene file: every option it sets reaches
every run) with the study's own changes, crossed with any further grid
axes (``params``, e.g. ``[("a", [0, 3])]``, or a future scene option such
as the stress model of issue 24: ``[("stress", ["fair-share",
"load-paths"])]``); the tables group the runs by the study's axis and by
those.  Each task records the measures of ``triclast paper``'s figure 9
(:data:`EXTRAS`); :func:`run_measures` reads them back from the task's
folder as one row of shape measures.

``size``
    square samples of n x n squares (default 10, 20, 40): the sub-sample
    rule (10-60 % of H) unchanged, the stop rule scaled with the area
    (2083 triangles per 200 initial ones, :data:`TRIANGLES_PER_INITIAL`)
    and, by default, the initialisation too (1000 iterations per 200
    initial triangles: every triangle is removed as often), so that the
    loose samples are alike.
``looseness``
    the base size with longer initialisations (default 1000, 3000, 10000
    iterations).

Examples
--------
>>> from triclast.scene import Scene
>>> tasks = size_tasks(Scene(), [10, 20], {10: [0, 1], 20: [0]})
>>> [(t.name, t.scene().nx, t.scene().iterations, t.scene().max_triangles) for t in tasks]
[('nx10_seed0000', 10, 1000, 2083), ('nx10_seed0001', 10, 1000, 2083), ('nx20_seed0000', 20, 4000, 8332)]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from triclast import ensemble as ens
from triclast.ensemble.run import PathArg, csv_text
from triclast.ensemble.tasks import Row, Task, Value
from triclast.errors import SceneError
from triclast.io import write_atomic
from triclast.scene import Scene

__all__ = ["EXTRAS", "SIZES", "ITERATIONS", "TRIANGLES_PER_INITIAL", "ITERATIONS_PER_INITIAL", "MEASURES",
           "size_scene", "size_tasks", "looseness_tasks", "run_measures", "analyse", "summarise", "median_ci",
           "size_verdict", "rank_correlations", "fractal_by_count", "COUNTS_PER_INITIAL", "write_tables", "LOAD_EXTRAS",
           "LOAD_BINS", "loads_by_stress"]

#: what every task of a study records besides the standard files (triclast.ensemble.EXTRAS)
EXTRAS = ("readings", "flow", "grading", "settlement", "fractures")
#: and what a study of the stress rule records too (the loads of the fractured triangles, docs/paper.md "The paradox")
LOAD_EXTRAS = ("loads",)


def _extras(base: Scene, params: Sequence[tuple[str, Sequence[Value]]]) -> tuple[str, ...]:
    """EXTRAS, and the loads when the study is about the stress rule (load paths in the scene or on a grid axis)."""
    return EXTRAS + LOAD_EXTRAS if base.stress_rule != "fair-share" or any(k == "stress" for k, _ in params) else EXTRAS
#: the default sizes (squares a side) and initialisations of the studies
SIZES = (10, 20, 40)
ITERATIONS = (1000, 3000, 10000)
#: the paper's stop and initialisation per initial triangle: 2083 triangles and 1000 iterations for 200
TRIANGLES_PER_INITIAL = Fraction(2083, 200)
ITERATIONS_PER_INITIAL = Fraction(1000, 200)


def size_scene(base: Scene, n: int, scale_iterations: bool = True) -> Scene:
    """The base scene at n x n squares: the stop scaled with the area, the initialisation too unless told not to.

    >>> s = size_scene(Scene(), 40)
    >>> s.nx, s.ny, s.max_triangles, s.iterations, size_scene(Scene(), 40, scale_iterations=False).iterations
    (40, 40, 33328, 16000, 1000)
    """
    initial = 2 * n * n
    changes: dict[str, Any] = {"nx": n, "ny": n, "max_triangles": round(TRIANGLES_PER_INITIAL * initial)}
    if scale_iterations:
        changes["iterations"] = round(ITERATIONS_PER_INITIAL * initial)
    return base.replace(**changes)


def size_tasks(base: Scene, sizes: Sequence[int], seeds: Mapping[int, Sequence[int]],
               params: Sequence[tuple[str, Sequence[Value]]] = (), scale_iterations: bool = True,
               max_passes: int = 5000) -> list[Task]:
    """Every size with its seeds (``seeds[n]``) and every combination of *params*; names ``nx<n>_...``."""
    if not sizes:
        raise SceneError("the size study needs at least one size")
    for n in sizes:
        if isinstance(n, bool) or not isinstance(n, int) or n < 2:
            raise SceneError(f"a size must be an integer >= 2 (squares a side), got {n!r}")
    tasks: list[Task] = []
    for n in sizes:
        sc = size_scene(base.replace(fracture=True, passes=max_passes, max_stress=None), n, scale_iterations)
        # the size as the grid's first axis (it is already the scene's): the tables group by it
        tasks += ens.make_tasks(sc, list(seeds[n]), [("nx", [n]), *params], extras=_extras(base, params))
    return tasks


def looseness_tasks(base: Scene, iterations: Sequence[int], seeds: Sequence[int],
                    params: Sequence[tuple[str, Sequence[Value]]] = (), max_passes: int = 5000,
                    target: int | None = None) -> list[Task]:
    """The base scene with every initialisation length and seed (and *params*); the stop at *target* triangles."""
    if not iterations:
        raise SceneError("the looseness study needs at least one initialisation length")
    sc = base.replace(fracture=True, passes=max_passes, max_stress=None,
                      max_triangles=target if target is not None else round(TRIANGLES_PER_INITIAL * 2 * base.nx * base.ny))
    return ens.make_tasks(sc, list(seeds), [("iterations", list(iterations)), *params], extras=_extras(base, params))


# ------------------------------------------------------------- one run
#: the shape measures of a run, in table order (docs/paper.md, "What figure 9 needs")
MEASURES = ("e0", "vacancies", "sites", "e_end", "net_fall", "early", "early_y1", "early_y5", "early_y25", "fall_y5", "fall_per_decade_y5",
            "decades", "decades_y5", "stress_ratio_y5", "flat_until", "flow_net_share", "first_flow_at",
            "whole_e0", "whole_fall", "early_whole", "early_whole_y5", "centroid_drop", "centroid_drop_share",
            "surface_drop", "early_centroid_y5", "D_number", "fit_decades", "K_work", "half_work_at", "half_area_at",
            "triangles_initial", "triangles", "passes", "levels", "seconds",
            "zero_load_fractures", "little_load_fractures", "zero_load_fractures_y5", "max_generation")


def run_measures(root: PathArg, task: Task, row: Mapping[str, Any]) -> Row:
    """One complete task's shape measures (:data:`MEASURES`), read from its folder.

    ``early``: the share of the fall in the first half of the log-stress
    range from the first fracture; ``early_y1/5/25`` the same from the
    yield stress of the 1, 5, 25 % rule (:func:`triclast.measures.yield_point`);
    ``fall_y5`` and ``fall_per_decade_y5`` the fall of e from that yield;
    ``flow_net_share`` the net solid gained by the sub-sample over its solid
    at the start; ``vacancies`` and ``sites``: the loose sub-sample's empty
    half-squares and all its half-squares (e0 = vacancies / (sites - vacancies)); ``centroid_drop_share`` the solid's centroid's fall over
    H; ``D_number`` None unless the final grading is a power law.
    ``zero_load_fractures`` and ``little_load_fractures``: the shares of
    all the run's fractures that broke triangles carrying no load, and less
    than a quarter of the fair share (R26's factor below
    :data:`~triclast.reporters.LoadShares.LITTLE`, zero included), at their
    pass's start; ``zero_load_fractures_y5`` the first from the 5 % yield
    on (None without the loads extra); ``max_generation`` the deepest
    generation of the final grading.
    """
    from triclast.ensemble.calibrate import shape_from
    from triclast.measures import fractal_fit, yield_point
    from triclast.paper.analysis import curve_story, flow_story, settlement_story, work_story

    name = task.name
    hist = ens.read_task_csv(root, name, "history")
    readings = ens.read_task_csv(root, name, "readings")
    flow = ens.read_task_csv(root, name, "flow")
    settle = ens.read_task_csv(root, name, "settlement")
    frac_rows = ens.read_task_csv(root, name, "subsample_fractures")
    grading = ens.read_task_csv(root, name, "grading")
    for r in frac_rows:
        r["by_generation"] = {int(k[3:]): v for k, v in r.items() if k.startswith("f_r") and v}
    scene = task.scene()
    out: Row = {"task": name, "seed": task.seed, **{k: v for k, v in task.params}}
    out.update({k: None for k in MEASURES})
    out.update(triangles_initial=row.get("triangles_initial"), triangles=row.get("triangles"), passes=row.get("passes"),
               levels=row.get("levels"), seconds=row.get("seconds"))
    if len(readings) < 2 or not hist:
        return out
    e0 = readings[0]["fixed"]
    pts = [{"stress": r["stress"], "void_ratio": r["fixed"], "fractures": 0} for r in readings[1:]]
    story = curve_story(e0, pts)
    assert story is not None  # the readings hold a level
    out.update(e0=e0, e_end=story["e_end"], net_fall=story["net"], early=story["early"], decades=story["decades"],
               flat_until=story["flat_until"])
    ys = {k: yield_point(hist, Fraction(k, 100)) for k in (1, 5, 25)}
    for k, y in ys.items():
        if y is not None:
            out[f"early_y{k}"] = shape_from(e0, y["stress"], pts)["early"]
    y5 = ys[5]
    if y5 is not None:
        sh = shape_from(e0, y5["stress"], pts)
        out.update(fall_y5=sh["fall"], fall_per_decade_y5=sh["fall_per_decade"], decades_y5=sh["decades"],
                   stress_ratio_y5=y5["stress"] / hist[0]["stress"])
    fl = flow_story(flow, pts, e0)
    if fl and fl["solid_start"] and fl["net"] is not None:
        out.update(flow_net_share=fl["net"] / fl["solid_start"], first_flow_at=fl["first_flow_at"])
        # the loose sample is all generation 0 on the unit grid (R12): its voids are whole half-squares of area 1/2
        region = fl["region"]
        if region is not None:
            out.update(vacancies=round(2 * (region - fl["solid_start"])), sites=round(2 * region))
    whole = [{"stress": r["stress"], "void_ratio": r["whole"]} for r in readings[1:] if r["whole"] is not None]
    if whole and readings[0]["whole"] is not None:
        w0 = readings[0]["whole"]
        from triclast.ensemble.calibrate import curve_shape

        out.update(whole_e0=w0, whole_fall=w0 - whole[-1]["void_ratio"],
                   early_whole=curve_shape(w0, whole[0]["stress"], whole)["early"],
                   early_whole_y5=shape_from(w0, y5["stress"], whole)["early"] if y5 else None)
    st = settlement_story(settle, y5["stress"] if y5 else None)
    if st:
        out.update(centroid_drop=st["centroid_drop"], centroid_drop_share=st["centroid_drop"] / scene.H,
                   surface_drop=st["surface_drop"], early_centroid_y5=st["early_centroid_yield"])
    fit = fractal_fit([(g["generation"], g["size"], g["count_subsample"]) for g in grading], "number")
    if fit is not None:
        out.update(D_number=fit.D, fit_decades=fit.decades)
    gens = [g["generation"] for g in grading if g["count"]]
    out["max_generation"] = max(gens) if gens else None
    if "loads" in task.extras:
        loads = ens.read_task_csv(root, name, "load_shares")
        total = sum(r["fractures"] for r in loads)
        if total:
            out.update(zero_load_fractures=sum(r["fractures_zero_load"] for r in loads) / total,
                       little_load_fractures=sum(r["fractures_zero_load"] + r["fractures_little_load"] for r in loads) / total)
        if y5 is not None:
            after = [r for r in loads if r["stress"] is not None and r["stress"] >= y5["stress"]]
            n5 = sum(r["fractures"] for r in after)
            if n5:
                out["zero_load_fractures_y5"] = sum(r["fractures_zero_load"] for r in after) / n5
    curve = [{"stress": r["stress"], "void_ratio": r["fixed"], "fractures": 0} for r in readings[1:]]
    wk = work_story(e0, curve, frac_rows, y5["stress"] if y5 else None)
    if wk:
        out.update(K_work=wk["K"], half_work_at=wk["half_work_at"], half_area_at=wk["half_area_at"])
    return out


def analyse(root: PathArg, tasks: Sequence[Task], rows: Sequence[Mapping[str, Any]]) -> list[Row]:
    """:func:`run_measures` of every complete task."""
    return [run_measures(root, t, r) for t, r in zip(tasks, rows) if r.get("status") == "complete"]


# ------------------------------------------------------------ summaries
def median_ci(values: Sequence[float], resamples: int = 2000, level: float = 0.95, seed: int = 0) -> tuple[float, float]:
    """A percentile bootstrap interval of the median (numpy generator seeded with *seed*, not a run's stream).

    >>> lo, hi = median_ci([1.0, 2.0, 3.0, 4.0, 5.0], resamples=500)
    >>> 1.0 <= lo <= 3.0 <= hi <= 5.0
    True
    """
    import numpy as np

    v = np.asarray(values, dtype=float)
    rng = np.random.default_rng(seed)
    meds = np.median(v[rng.integers(0, len(v), (resamples, len(v)))], axis=1)
    q = (1 - level) / 2
    return float(np.quantile(meds, q)), float(np.quantile(meds, 1 - q))


def summarise(runs: Sequence[Mapping[str, Any]], by: Sequence[str]) -> list[Row]:
    """One row per group (the values of the columns *by*) and measure: median, 5-95 %, n, a 95 % interval of the median."""
    import numpy as np

    groups: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for r in runs:
        groups.setdefault(tuple(r.get(k) for k in by), []).append(r)
    out: list[Row] = []
    for key in sorted(groups, key=lambda k: tuple((v is None, v if not isinstance(v, str) else 0, str(v)) for v in k)):
        group = groups[key]
        for m in MEASURES:
            vals = [float(r[m]) for r in group if r.get(m) is not None and math.isfinite(float(r[m]))]
            row: Row = dict(zip(by, key))
            row.update(measure=m, seeds=len(group), n=len(vals))
            if vals:
                lo, hi = median_ci(vals) if len(vals) > 1 else (vals[0], vals[0])
                row.update(median=float(np.median(vals)), p5=float(np.percentile(vals, 5)), p95=float(np.percentile(vals, 95)),
                           ci_lo=lo, ci_hi=hi)
            out.append(row)
    return out


def size_verdict(table: Sequence[Mapping[str, Any]], measure: str = "early_y5", by: str = "nx") -> dict[str, Any]:
    """Is the flat start a finite-size effect?  From the medians of *measure* by size and their 95 % intervals.

    ``changes``: the intervals of the smallest and the largest size do not
    overlap; ``verdict``: "finite-size effect: the paper's shape at the
    largest size" when it changes and the largest size's median early
    share reaches 2/3, "changes with size, but not to the paper's shape"
    when it changes otherwise, "not a finite-size effect" when it does not.

    >>> t = [{"nx": 10, "measure": "early_y5", "median": 0.05, "ci_lo": 0.0, "ci_hi": 0.2, "n": 16},
    ...      {"nx": 40, "measure": "early_y5", "median": 0.1, "ci_lo": 0.0, "ci_hi": 0.3, "n": 8}]
    >>> size_verdict(t)["verdict"]
    'not a finite-size effect'
    """
    from triclast.ensemble.calibrate import STEEP_EARLY

    rows = sorted((r for r in table if r["measure"] == measure and r.get("median") is not None), key=lambda r: r[by])
    if len(rows) < 2:
        return {"measure": measure, "verdict": "too few sizes", "changes": None}
    small, large = rows[0], rows[-1]
    changes = small["ci_hi"] < large["ci_lo"] or large["ci_hi"] < small["ci_lo"]
    if changes and large["median"] >= STEEP_EARLY:
        verdict = "finite-size effect: the paper's shape at the largest size"
    elif changes:
        verdict = "changes with size, but not to the paper's shape"
    else:
        verdict = "not a finite-size effect"
    return {"measure": measure, "verdict": verdict, "changes": changes,
            "by_size": {r[by]: (r["median"], r["ci_lo"], r["ci_hi"], r["n"]) for r in rows}}


def rank_correlations(runs: Sequence[Mapping[str, Any]], x: str = "e0",
                      ys: Sequence[str] = ("early", "early_y5", "early_y25", "net_fall", "fall_per_decade_y5", "flat_until",
                                           "flow_net_share", "centroid_drop_share"),
                      by: Sequence[str] = ()) -> list[Row]:
    """Spearman's rank correlation of *x* with each of *ys* (scipy.stats.spearmanr): rho, p, n.

    Over all *runs* (``group`` "all") and, with *by*, within every group of
    the columns *by* as well (a study's axis moves e0 and the measures
    together: the size study's e0 falls with the size, and so does the fall
    of e, so only a correlation within a size speaks of looseness).
    """
    try:
        from scipy import stats  # type: ignore[import-untyped]  # scipy ships no type hints (no scipy-stubs in the venv)
    except ImportError:
        raise SceneError("the rank correlations need scipy: pip install 'triclast[stats]'") from None
    groups: list[tuple[str, list[Mapping[str, Any]]]] = [("all", list(runs))]
    if by:
        keys = sorted({tuple(r.get(k) for k in by) for r in runs}, key=str)
        groups += [(", ".join(f"{k} {v}" for k, v in zip(by, key)), [r for r in runs if tuple(r.get(k) for k in by) == key])
                   for key in keys]
    out: list[Row] = []
    for name, members in groups:
        for y in ys:
            pairs = [(float(r[x]), float(r[y])) for r in members if r.get(x) is not None and r.get(y) is not None]
            row: Row = {"group": name, "x": x, "y": y, "n": len(pairs), "rho": None, "p": None}
            if len(pairs) >= 3 and len({p[0] for p in pairs}) > 1 and len({p[1] for p in pairs}) > 1:
                res = stats.spearmanr([p[0] for p in pairs], [p[1] for p in pairs])
                row.update(rho=float(res.statistic), p=float(res.pvalue))
            out.append(row)
    return out


#: the counts at which :func:`fractal_by_count` fits the seeds' pooled gradings, in triangles per initial triangle
#: (2083/200 is the paper's stop; 6000/200 and 12000/200 run on)
COUNTS_PER_INITIAL = (Fraction(2083, 200), Fraction(4000, 200), Fraction(6000, 200), Fraction(12000, 200))


def fractal_by_count(root: PathArg, tasks: Sequence[Task], rows: Sequence[Mapping[str, Any]], by: Sequence[str] = (),
                     counts: Sequence[Fraction] = COUNTS_PER_INITIAL, resamples: int = 1000) -> list[Row]:
    """Does D level off?  The pooled sub-sample grading of each group's seeds as the sample grows.

    For every group (the task parameters *by*) and count c (triangles per
    initial triangle), each run's sub-sample grading at its first level with
    at least c times its initial triangles (grading_history.csv), pooled over
    the seeds that get there and fitted with a bootstrap interval over them
    (:func:`triclast.measures.fractal_bootstrap`).  A run that stops earlier
    is left out of that count (``seeds`` says how many got there).
    """
    from triclast.measures import fractal_bootstrap, fractal_fit

    groups: dict[tuple[Any, ...], list[tuple[Task, Mapping[str, Any]]]] = {}
    for t, r in zip(tasks, rows):
        if r.get("status") == "complete":
            p = dict(t.params)
            groups.setdefault(tuple(p.get(k) for k in by), []).append((t, r))
    out: list[Row] = []
    for key, members in groups.items():
        per_run = []
        for t, r in members:
            curve = ens.read_task_csv(root, t.name, "curve")
            hist = ens.read_task_csv(root, t.name, "grading_history")
            per_run.append((r["triangles_initial"], {row["pass"]: row for row in hist}, curve))
        for c in counts:
            gradings = []
            for n0, by_pass, curve in per_run:
                level = next((p for p in curve if p["triangles"] >= c * n0), None)
                g = by_pass.get(level["pass"]) if level else None
                if g is not None:
                    gradings.append([(int(k[3:]), 2.0 ** (-int(k[3:]) / 2), int(v)) for k, v in g.items()
                                     if k.startswith("n_r") and v])
            row: Row = dict(zip(by, key))
            row.update(per_initial=float(c), seeds=len(gradings), D=None, lo=None, hi=None, power_law_share=None,
                       decades_median=None, seeds_power_law=None)
            if gradings:
                b = fractal_bootstrap(gradings, "number", resamples=resamples)
                fits = [fractal_fit(g, "number") for g in gradings]
                import numpy as np

                row.update(D=b["D"], lo=b["lo"], hi=b["hi"], power_law_share=b["power_law_share"],
                           decades_median=float(np.median([f.decades for f in fits if f is not None])) if any(fits) else None,
                           seeds_power_law=sum(1 for f in fits if f is not None and f.power_law))
            out.append(row)
    return out


#: the bins of stress over the 5 % yield stress in which :func:`loads_by_stress` pools the fractures
LOAD_BINS = (0.0, 1.0, 1.05, 1.1, 1.2, 1.5, 2.0, 4.0, math.inf)


def loads_by_stress(root: PathArg, tasks: Sequence[Task], rows: Sequence[Mapping[str, Any]],
                    by: Sequence[str] = ()) -> list[Row]:
    """The paradox pass by pass: the share of fractures in triangles carrying no (and little) load, by stress from yield.

    For every group (the task parameters *by*) and bin of sigma / sigma_y
    (:data:`LOAD_BINS`, sigma_y each run's 5 % yield stress,
    :func:`triclast.measures.yield_point`), the fractures of every pass of
    the group's runs whose stress falls in the bin, pooled, and how many of
    them broke a triangle that carried nothing, or less than a quarter of
    the fair share, at the pass start (the tasks' load_shares.csv); also
    the mean share of the triangles present that carried nothing.  Tasks
    without the loads extra are left out.
    """
    from triclast.measures import yield_point

    acc: dict[tuple[Any, ...], dict[int, list[float]]] = {}
    seeds: dict[tuple[Any, ...], set[int]] = {}
    for t, r in zip(tasks, rows):
        if r.get("status") != "complete" or "loads" not in t.extras:
            continue
        hist = ens.read_task_csv(root, t.name, "history")
        y = yield_point(hist, Fraction(5, 100))
        if y is None:
            continue
        p = dict(t.params)
        key = tuple(p.get(k) for k in by)
        seeds.setdefault(key, set()).add(t.seed)
        bins = acc.setdefault(key, {})
        for row in ens.read_task_csv(root, t.name, "load_shares"):
            if row["stress"] is None:
                continue
            x = row["stress"] / y["stress"]
            k = next(i for i in range(len(LOAD_BINS) - 1) if LOAD_BINS[i] <= x < LOAD_BINS[i + 1])
            b = bins.setdefault(k, [0, 0, 0, 0.0, 0])
            b[0] += row["fractures"]
            b[1] += row["fractures_zero_load"]
            b[2] += row["fractures_zero_load"] + row["fractures_little_load"]
            b[3] += row["zero_load"] / row["triangles"] if row["triangles"] else 0.0
            b[4] += 1
    out: list[Row] = []
    for key, bins in acc.items():
        for k in sorted(bins):
            n, zero, little, zshare, passes = bins[k]
            out.append({**dict(zip(by, key)), "from": LOAD_BINS[k], "to": LOAD_BINS[k + 1], "seeds": len(seeds[key]),
                        "passes": passes, "fractures": n, "zero_load_share": zero / n if n else None,
                        "little_load_share": little / n if n else None, "zero_load_triangles": zshare / passes})
    return out


def write_tables(root: PathArg, name: str, runs: Sequence[Mapping[str, Any]], table: Sequence[Mapping[str, Any]],
                 by: Sequence[str], correlations: Sequence[Mapping[str, Any]] = (),
                 fractal: Sequence[Mapping[str, Any]] = (), loads: Sequence[Mapping[str, Any]] = ()) -> Path:
    """``<name>_runs.csv`` (one row per run), ``<name>.csv`` (per group and measure), ``<name>_correlations.csv``,
    ``<name>_fractal.csv`` (:func:`fractal_by_count`), ``<name>_loads.csv`` (:func:`loads_by_stress`)."""
    folder = Path(root)
    params = [k for k in (runs[0] if runs else {}) if k not in ("task", "seed", *MEASURES)]
    write_atomic(folder / f"{name}_runs.csv", csv_text(["task", "seed", *params, *MEASURES], runs))
    write_atomic(folder / f"{name}.csv", csv_text([*by, "measure", "seeds", "n", "median", "p5", "p95", "ci_lo", "ci_hi"], table))
    if correlations:
        write_atomic(folder / f"{name}_correlations.csv", csv_text(["group", "x", "y", "n", "rho", "p"], correlations))
    if fractal:
        write_atomic(folder / f"{name}_fractal.csv", csv_text([*by, "per_initial", "seeds", "D", "lo", "hi", "power_law_share",
                                                                "seeds_power_law", "decades_median"], fractal))
    if loads:
        write_atomic(folder / f"{name}_loads.csv", csv_text([*by, "from", "to", "seeds", "passes", "fractures", "zero_load_share",
                                                              "little_load_share", "zero_load_triangles"], loads))
    return folder / f"{name}.csv"
