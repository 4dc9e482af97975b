"""Figures 5-7: the Weibull function and the implicit-voids model of McDowell, Bolton & Robertson (R19)."""

from __future__ import annotations

import time

from triclast.paper.files import write_csv
from triclast.paper.report import shape_of_curve

__all__ = ["stage"]


def stage(scene, opt, plot, fig, folder, progress, say):
    """Figures 5-7: the Weibull function and the implicit-voids model (R19); returns the stage's results."""
    from triclast.implicit import ImplicitModel

    fig(5, plot.draw_weibull(), "fig05_weibull", "The Weibull function Ps = exp(-(σ/σ0)^m).")
    t0 = time.perf_counter()
    model = ImplicitModel(scene.nx, scene.ny, scene.pattern, m=scene.m, a=scene.a, s0=scene.s0,
                          K=opt.K, e0=opt.e0, seed=scene.seed)
    ipasses = opt.implicit_passes if opt.implicit_passes is not None else scene.passes
    itris = opt.implicit_triangles if opt.implicit_triangles is not None else scene.max_triangles
    if ipasses is None and itris is None:
        ipasses = 200
    icurve, itriangles = model.run(passes=ipasses, max_triangles=itris,
                                   progress=(lambda m, s: progress("implicit", m, s)) if progress else None)
    seconds = time.perf_counter() - t0
    gens = sorted({r for _, r, _ in itriangles})
    fig(6, plot.draw_triangles(itriangles, scene.nx, scene.ny), "fig06_implicit_fractal",
        f"Fractal geometry of the implicit-voids model after {model.ramp.passes} passes "
        f"(stress {model.ramp.stress:.3g}): {len(itriangles)} triangles, generations {gens[0]}-{gens[-1]}.")
    ax = plot.draw_compression_curve(icurve)
    ax.set_title("Work equation (implicit voids)")
    fig(7, ax, "fig07_implicit_compression", f"Compression curve using the work equation (K = {opt.K:g}, e0 = {opt.e0:g}).")
    write_csv(folder.file("implicit_compression.csv"), ["level", "pass", "stress", "void_ratio", "de", "triangles", "fractures", "passes"],
              [[p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])), repr(p["de"]), p["triangles"], p["fractures"], p["passes"]]
               for p in icurve])
    say(f"implicit model: {model.ramp.passes} passes, {len(itriangles)} triangles ({seconds:.1f} s)")

    return {"passes": model.ramp.passes, "triangles": len(itriangles), "K": opt.K, "e0": opt.e0,
            "final_void_ratio": float(model.void_ratio), "shape": shape_of_curve(icurve), "seconds": seconds}
