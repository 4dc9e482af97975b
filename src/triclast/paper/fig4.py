"""Figure 4: the long initialisation study (mean porosity of the layers over periods of iterations)."""

from __future__ import annotations

import time
from fractions import Fraction

from triclast.paper.files import write_csv
from triclast.reporters import LayerProfile

__all__ = ["study"]


def study(scene, opt, solid, fig, folder, progress, say):
    """Run figure 4's study and write fig04_periods.csv; returns the stage's results (a dict).

    The figure is drawn from fig04_periods.csv at the end of the run
    (:func:`triclast.paper.figures.average_porosity`), with the other seeds'
    band when there are any.
    """
    t0 = time.perf_counter()
    prof = LayerProfile(scene.layers, scene.subsample)
    ssim = scene.replace(fracture=False).build_simulation(reporters=[prof])
    ssim.initialise(opt.fig4_iterations, progress=(lambda s: progress("fig4", s, None)) if progress else None)
    seconds = time.perf_counter() - t0
    periods = []
    rows = []
    for k in range(opt.fig4_iterations // opt.fig4_period):
        lo, hi = k * opt.fig4_period, (k + 1) * opt.fig4_period
        mean = prof.mean_profile(lo, hi)
        periods.append((lo, hi, mean))
        rows.append([f"{lo + 1}-{hi}"] + [repr(float(p)) for p in mean])
    write_csv(folder.file("fig04_periods.csv"), ["iterations"] + [f"layer_{k + 1:02d}" for k in range(scene.layers)], rows)
    sub_series = [float(r["subsample_e"]) for r in prof.rows if r["subsample_e"] is not None]
    result = {"seconds": seconds, "periods": len(periods),
              "subsample_porosity_by_period": [
                  float(sum((1 - 1 / (1 + r["subsample_e"]) for r in prof.rows if lo < r["iteration"] <= hi), Fraction(0))
                        / max(1, hi - lo)) for lo, hi, _ in periods],
              "subsample_e_first_100": sub_series[1:101]}
    say(f"figure 4 study: {opt.fig4_iterations} iterations ({seconds:.1f} s)")
    return result
