"""The compression's tables (figures 8-11): curve, grading, slices, layers, and the measures recorded during it."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, TypedDict

from triclast import measures
from triclast.effects.fracture import Fracture
from triclast.golden.format import frac
from triclast.implicit import work_equation_de
from triclast.paper.files import write_csv, write_curve
from triclast.paper.options import PaperOptions
from triclast.reporters import BoundaryFlow, GradingHistory, VoidRatioReadings
from triclast.runfolder import RunFolder
from triclast.scene import Scene
from triclast.state import State

__all__ = ["tables", "fit_dict", "work_equation", "CompressionReporters"]


class CompressionReporters(TypedDict):
    """The reporters the paper's compression runs for figures 9-11 (:func:`triclast.paper.run.compression_reporters`)."""

    flow: BoundaryFlow
    readings: VoidRatioReadings
    grading: GradingHistory


def fit_dict(fit: measures.FractalFit | None) -> dict[str, Any] | None:
    """A :class:`~triclast.measures.FractalFit` as JSON-ready numbers (None stays None; ``D`` None: no power law)."""
    if fit is None:
        return None
    return {"D": fit.D, "slope": fit.slope, "r2": fit.r2, "d_min": fit.d_min, "d_max": fit.d_max, "sizes": fit.sizes,
            "decades": fit.decades, "power_law": fit.power_law, "reason": fit.reason}


def work_equation(curve: Iterable[Mapping[str, Any]], K: float) -> list[dict[str, float]]:
    """The work equation (eq. 5, R19) applied to an explicit run's own fractures, level by level.

    Returns one dict per level point: stress, de = (K / σ) Σ_r B_r d_r of the
    level's fractures, and the cumulative change ``delta_e`` (<= 0) from the
    start of the compression.

    >>> work_equation([{"stress": 2.0, "by_generation": {0: 2}}, {"stress": 4.0, "by_generation": {2: 4}}], 0.5)
    [{'stress': 2.0, 'de': 0.5, 'delta_e': -0.5}, {'stress': 4.0, 'de': 0.25, 'delta_e': -0.75}]
    """
    out: list[dict[str, float]] = []
    total = 0.0
    for p in curve:
        de = work_equation_de(p["stress"], p["by_generation"], K)
        total += de
        out.append({"stress": p["stress"], "de": de, "delta_e": -total})
    return out


#: the columns of fractal_history.csv: the fit of the sub-sample's grading after every level (D empty: no power law)
FRACTAL_HISTORY = ["level", "pass", "stress", "D_number", "slope_number", "r2_number", "d_min", "d_max", "sizes", "decades",
                   "power_law", "D_mass", "slope_mass", "r2_mass", "power_law_mass"]


def _r(v: float | None) -> str:
    return "" if v is None else repr(v)


def tables(scene: Scene, final: State, fracture: Fracture,
           reps: CompressionReporters, folder: RunFolder,
           opt: PaperOptions) -> dict[str, Any]:
    """Write the compression's data files; returns the fits and slice porosities the summary needs.

    Files: compression.csv, grading.csv, slices.csv, layers_final.csv (as
    before), slices_full.csv (the slices through the whole sample space
    [0, H]), flow.csv, readings.csv, grading_history.csv (the reporters),
    work_equation.csv (eq. 5 on this run's fractures), fractal_history.csv
    (the fractal fit of the sub-sample after every level).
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
    from triclast.io import write_atomic

    for name, rep in (("flow.csv", reps["flow"]), ("readings.csv", reps["readings"]), ("grading_history.csv", reps["grading"])):
        write_atomic(folder.file(name), rep.to_csv())
    readings = reps["readings"].rows
    work_rows: list[list[object]] = []
    if readings:
        e0 = readings[0]["fixed"]  # the sub-sample's void ratio at the start of the compression
        for p, w in zip(curve, work_equation(curve, opt.K)):
            e = p["void_ratio"]
            # the explicit run's sub-sample holds triangles at every reading (an empty one stops the run)
            assert e is not None and e0 is not None
            work_rows.append([p["level"], repr(p["stress"]), repr(w["de"]), repr(w["delta_e"]), repr(float(e - e0))])
    write_csv(folder.file("work_equation.csv"), ["level", "stress", "de", "delta_e_work", "delta_e_area"], work_rows)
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
    return {"fractal": fits, "slices": slices, "slices_full": full}
