"""The compression's tables (figures 8-11): curve, grading, slices, layers, and the measures recorded during it."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, TypedDict

from triclast import measures
from triclast.effects.fracture import Fracture
from triclast.golden.format import frac
from triclast.paper.files import write_csv, write_curve
from triclast.paper.options import PaperOptions
from triclast.reporters import BoundaryFlow, GradingHistory, Settlement, SubsampleFractures, VoidRatioReadings
from triclast.runfolder import RunFolder
from triclast.scene import Scene
from triclast.state import State

__all__ = ["tables", "fit_dict", "work_equation_eq4", "CompressionReporters", "FRACTAL_HISTORY"]


class CompressionReporters(TypedDict):
    """The reporters the paper's compression runs for figures 9-11 (:func:`triclast.paper.run.compression_reporters`).

    Attributes
    ----------
    flow : BoundaryFlow
        The solid area through the sub-sample's bounds, pass by pass.
    settlement : Settlement
        The whole sample's settlement, pass by pass.
    readings : VoidRatioReadings
        The sub-sample's void ratio under three readings, level by level.
    grading : GradingHistory
        The sub-sample's triangles of each generation, level by level.
    fractures : SubsampleFractures
        The sub-sample's own fractures by generation, level by level.

    Examples
    --------
    >>> reps = CompressionReporters(flow=BoundaryFlow(Scene().subsample), settlement=Settlement(),
    ...                             readings=VoidRatioReadings(Scene().subsample), grading=GradingHistory(Scene().subsample),
    ...                             fractures=SubsampleFractures(Scene().subsample))
    >>> sorted(reps)
    ['flow', 'fractures', 'grading', 'readings', 'settlement']
    """

    flow: BoundaryFlow
    settlement: Settlement
    readings: VoidRatioReadings
    grading: GradingHistory
    fractures: SubsampleFractures


def fit_dict(fit: measures.FractalFit | None) -> dict[str, Any] | None:
    """A :class:`~triclast.measures.FractalFit` as JSON-ready numbers (None stays None; ``D`` None: no power law).

    Parameters
    ----------
    fit : triclast.measures.FractalFit or None
        A fit of a grading (:func:`triclast.measures.fractal_fit`).

    Returns
    -------
    dict or None
        Its fields by name; None for None.

    Examples
    --------
    >>> n = [round(1000 * 2 ** (0.75 * r)) for r in range(14)]
    >>> counts = [n[0]] + [b - a for a, b in zip(n, n[1:])][:11] + [40, 3]
    >>> d = fit_dict(measures.fractal_fit([(r, 2 ** (-r / 2), c) for r, c in enumerate(counts)]))
    >>> round(d["D"], 2), d["sizes"], d["power_law"], fit_dict(None)
    (1.5, 11, True, None)
    """
    if fit is None:
        return None
    return {"D": fit.D, "slope": fit.slope, "r2": fit.r2, "d_min": fit.d_min, "d_max": fit.d_max, "sizes": fit.sizes,
            "decades": fit.decades, "power_law": fit.power_law, "reason": fit.reason}


#: the columns of fractal_history.csv: the fit of the sub-sample's grading after every level (D empty: no power law)
FRACTAL_HISTORY = ["level", "pass", "stress", "D_number", "slope_number", "r2_number", "d_min", "d_max", "sizes", "decades",
                   "power_law", "D_mass", "slope_mass", "r2_mass", "power_law_mass"]


def _r(v: float | None) -> str:
    return "" if v is None else repr(v)


def work_equation_eq4(e0: float, levels: Iterable[Mapping[str, Any]], e_end: float | None = None) -> dict[str, Any]:
    """Equation 4's form applied to the sub-sample's own fractures, with K fitted to the area-based total.

    The paper's eq. 4, de / (1 + e) ∝ (1 / σ) Σ_r B_r d_r, integrated level
    by level with a constant K: ln((1 + e) / (1 + e0)) = -K Σ_levels
    (1 / σ) Σ_r B_r d_r, B_r the fractures of the sub-sample's triangles of
    size d_r = 2**(-r/2) (legs, d0) during the level, σ its stress (σ/σ0).
    K is fitted so that the last level's e is *e_end* (the area-based e at
    the end); None when the area-based e did not fall (no positive K gives a
    rise) or nothing broke.

    Parameters
    ----------
    e0 : float
        The sub-sample's void ratio at the start of the compression.
    levels : iterable of mapping
        Each level's ``stress`` and ``by_generation`` (the sub-sample's fractures, :class:`~triclast.reporters.SubsampleFractures`).
    e_end : float or None
        The area-based void ratio at the end (R13); None: no K is fitted.

    Returns
    -------
    dict
        ``{"K": K or None, "rows": [{"stress", "fractures", "sum_B_d", "W", "e_work"}, ...]}``,
        W the cumulative Σ (1/σ) Σ B_r d_r and e_work None without a K.

    Examples
    --------
    >>> w = work_equation_eq4(0.25, [{"stress": 1.0, "by_generation": {0: 2}}, {"stress": 2.0, "by_generation": {0: 2}}], 0.2)
    >>> round(w["K"], 6), [round(r["e_work"], 6) for r in w["rows"]]
    (0.013607, [0.21644, 0.2])
    """
    import math

    rows: list[dict[str, Any]] = []
    W = 0.0
    for p in levels:
        bd = math.fsum(n * 2.0 ** (-r / 2) for r, n in p["by_generation"].items())
        W += bd / p["stress"]
        rows.append({"stress": p["stress"], "fractures": sum(p["by_generation"].values()), "sum_B_d": bd, "W": W})
    K = None
    if rows and W > 0 and e_end is not None and e_end < e0:
        K = math.log((1 + e0) / (1 + e_end)) / W
    for r in rows:
        r["e_work"] = (1 + e0) * math.exp(-K * r["W"]) - 1 if K is not None else None
    return {"K": K, "rows": rows}


def tables(scene: Scene, final: State, fracture: Fracture,
           reps: CompressionReporters, folder: RunFolder,
           opt: PaperOptions) -> dict[str, Any]:
    """Write the compression's data files; returns the fits and slice porosities the summary needs.

    Files: compression.csv, grading.csv, slices.csv, layers_final.csv (as
    before), slices_full.csv (the slices through the whole sample space
    [0, H]), slices_1d0.csv (W slices of 1 d0 over the sub-sample's
    height), flow.csv, settlement.csv, readings.csv, grading_history.csv,
    subsample_fractures.csv (the reporters), work_equation.csv (eq. 4's
    form on the sub-sample's own fractures, K fitted to the area-based
    total), fractal_history.csv (the fractal fit of the sub-sample after
    every level).

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (its slices and layers).
    final : triclast.state.State
        The final state.
    fracture : triclast.effects.fracture.Fracture
        The compression's fracture effect (its curve, R18).
    reps : CompressionReporters
        The compression's reporters.
    folder : triclast.runfolder.RunFolder
        The open run folder.
    opt : PaperOptions
        The run's options.

    Returns
    -------
    dict
        ``fractal`` (the number and mass fits of the final grading, :func:`fit_dict`),
        ``slices``, ``slices_full``, ``slices_1d0`` (exact porosities) and ``work_K``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from triclast.paper.run import compression_reporters, reporter_list
    >>> scene = Scene(nx=2, ny=2, iterations=2, passes=2, seed=1)
    >>> sim = scene.build_simulation()
    >>> reps = compression_reporters(scene)
    >>> sim.reporters.extend(reporter_list(reps))
    >>> sim.initialise(scene.iterations)
    >>> sim.compress()
    'passes'
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "run", command="paper") as rf:
    ...         out = tables(scene, sim.state, sim.effect("fracture"), reps, rf, PaperOptions(fig4=False))
    ...     written = sorted(p.name for p in rf.path.iterdir())
    >>> len(out["slices"]) == scene.slices, written[:4]
    (True, ['compression.csv', 'flow.csv', 'fractal_history.csv', 'grading.csv'])
    """
    curve = fracture.curve
    write_curve(folder, curve)
    # the sizes present in the sub-sample, as the figure and its table show them
    grading = [g for g in measures.grading(final) if g.count]
    write_csv(folder.file("grading.csv"), ["generation", "size", "count", "percent_finer"],
              [[g.generation, repr(g.size), g.count, repr(g.percent_finer)] for g in grading])
    slices = measures.slice_porosities(final, scene.slices)
    layers = measures.layer_porosities(final, scene.layers)
    write_csv(folder.file("slices.csv"), ["slice", "porosity"], [[k + 1, frac(p)] for k, p in enumerate(slices)])
    write_csv(folder.file("layers_final.csv"), ["layer", "porosity"], [[k + 1, frac(p)] for k, p in enumerate(layers)])
    full = [measures.porosity(final, r) for r in measures.vertical_slices(final, scene.slices, 0, final.H)]
    write_csv(folder.file("slices_full.csv"), ["slice", "porosity"], [[k + 1, frac(p)] for k, p in enumerate(full)])
    wide = [measures.porosity(final, r) for r in measures.vertical_slices(final, final.W)]
    write_csv(folder.file("slices_1d0.csv"), ["slice", "porosity"], [[k + 1, frac(p)] for k, p in enumerate(wide)])
    from triclast.io import write_atomic

    for name, rep in (("flow.csv", reps["flow"]), ("settlement.csv", reps["settlement"]), ("readings.csv", reps["readings"]),
                      ("grading_history.csv", reps["grading"]), ("subsample_fractures.csv", reps["fractures"])):
        write_atomic(folder.file(name), rep.to_csv())
    readings = reps["readings"].rows
    work_rows: list[list[object]] = []
    K = None
    if readings and curve:
        e0 = readings[0]["fixed"]  # the sub-sample's void ratio at the start of the compression
        e_end = curve[-1]["void_ratio"]
        # the explicit run's sub-sample holds triangles at every reading (an empty one stops the run)
        assert e0 is not None and e_end is not None
        eq4 = work_equation_eq4(float(e0), reps["fractures"].rows, float(e_end))
        K = eq4["K"]
        for p, w in zip(curve, eq4["rows"]):
            e = p["void_ratio"]
            assert e is not None
            work_rows.append([p["level"], repr(p["stress"]), w["fractures"], repr(w["sum_B_d"]), repr(float(e)),
                              "" if w["e_work"] is None else repr(w["e_work"])])
    write_csv(folder.file("work_equation.csv"), ["level", "stress", "fractures", "sum_B_d", "e_area", "e_work"], work_rows)
    hist: list[list[object]] = []
    for row in reps["grading"].rows:
        rows = [(r, 2.0 ** (-r / 2), n) for r, n in row["counts"].items()]
        fn, fm = measures.fractal_fit(rows, "number"), measures.fractal_fit(rows, "mass")
        line: list[object] = [row["level"] if row["level"] is not None else "", row["pass"],
                              repr(row["stress"]) if row["stress"] is not None else ""]
        hist.append(line
                    + ([_r(fn.D), repr(fn.slope), repr(fn.r2), repr(fn.d_min), repr(fn.d_max), fn.sizes, repr(fn.decades),
                        str(fn.power_law).lower()] if fn else [""] * 8)
                    + ([_r(fm.D), repr(fm.slope), repr(fm.r2), str(fm.power_law).lower()] if fm else [""] * 4))
    write_csv(folder.file("fractal_history.csv"), FRACTAL_HISTORY, hist)
    fits = {"number": fit_dict(measures.fractal_fit(grading, "number")),
            "mass": fit_dict(measures.fractal_fit(grading, "mass"))}
    return {"fractal": fits, "slices": slices, "slices_full": full, "slices_1d0": wide, "work_K": K}
