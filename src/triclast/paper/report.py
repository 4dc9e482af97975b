"""report.md: the parameters, versions, timings, and each figure of the run set beside the paper's words."""

from __future__ import annotations

import math

from triclast.paper.options import PAPER

__all__ = ["report", "shape_of_curve"]


def shape_of_curve(curve):
    """Numbers that say whether a compression curve falls steeply, then levels out."""
    if len(curve) < 4:
        return None
    ls = [math.log10(p["stress"]) for p in curve]
    es = [float(p["void_ratio"]) for p in curve]
    lo, hi = ls[0], ls[-1]
    if hi <= lo:
        return None
    third = (hi - lo) / 3

    def e_at(x):
        best = min(range(len(ls)), key=lambda i: abs(ls[i] - x))
        return es[best]

    d1 = es[0] - e_at(lo + third)
    d3 = e_at(lo + 2 * third) - es[-1]
    return {"e_start": es[0], "e_end": es[-1], "drop_first_third": d1, "drop_last_third": d3,
            "decades": hi - lo, "min_e": min(es)}


def versions_line():
    from triclast.runfolder import versions

    v = versions()
    return ", ".join(f"{k} {v[k]}" for k in ("triclast", "contract", "python", "numpy", "shapely", "geos", "rtree", "matplotlib") if v.get(k))


def report(scene, opt, s):
    """The text of report.md: parameters, versions, timings, and each figure against the paper."""
    f = s["final"]
    lo = s["loose"]
    sh = s["shape"]
    ish = s["implicit_shape"]
    lines = [
        "# triclast paper reproduction",
        "",
        "Robertson & Bolton, statistical fracture of a granular aggregate with explicit voids, figures 1-11, "
        "reproduced by triclast under model contract version 1.",
        "",
        "## Parameters",
        "",
        f"- sample: {scene.nx} x {scene.ny} solid array, pattern '{scene.pattern}' ({2 * scene.nx * scene.ny} triangles)",
        f"- seed {scene.seed}; PCG64 initial state {s['pcg64_initial']['state']}, increment {s['pcg64_initial']['inc']}; {s['draws']} draws in all",
        f"- initialisation: {scene.iterations} iterations; sub-sample {scene.subsample[0]}-{scene.subsample[1]} of H",
        f"- fracture: m = {scene.m:g}, a = {scene.a:g}, s0 = {scene.s0:g}, eps = {scene.eps}; stop after "
        f"{scene.passes} passes or at {scene.max_triangles} triangles or stress {scene.max_stress}",
        f"- implicit model: K = {opt.K:g}, e0 = {opt.e0:g}",
        f"- versions: {versions_line()}",
        "- run time: " + ", ".join(f"{k} {v:.1f} s" for k, v in s["seconds"].items()),
        "",
        "The paper gives neither m nor a (MODEL.md R18a): see docs/calibration.md for what the defaults rest on.",
        "",
        "## Figures: what the paper says, what this run shows",
        "",
    ]

    def item(n, shows):
        lines.extend([f"### Figure {n}: {s['figures'].get(n, '(not drawn)')}", "", f"- Paper: {PAPER[n]}", f"- This run: {shows}", ""])

    item(1, f"the solid array of {2 * scene.nx * scene.ny} triangles, no voids (void ratio 0).")
    item(2, f"after {scene.iterations} iterations the sample holds {lo['triangles']} triangles; the sub-sample void ratio is "
            f"{lo['float']:.4f} (exactly {lo['subsample_void_ratio']}), porosity {lo['float'] / (1 + lo['float']):.3f}. "
            "The voids are whole half-squares: gen-0 triangles can only fall by whole units here, so the loose sample keeps the grid.")
    item(3, "the three directions D, L, R of the kinematic rule.")
    if s["fig4"]:
        per = s["fig4"]["subsample_porosity_by_period"]
        item(4, f"{opt.fig4_iterations} iterations in {s['fig4']['seconds']:.1f} s. Mean sub-sample porosity per "
                f"{opt.fig4_period}-iteration period: " + ", ".join(f"{p:.3f}" for p in per) +
                (f". The spread between periods is {max(per) - min(per):.3f}: " + ("a stable level, as the paper says." if max(per) - min(per) < 0.05
                 else "not as stable as the paper describes.") if per else ""))
    else:
        item(4, "not run in this reproduction (switched off with --no-fig4).")
    item(5, "the survival function for m = 1, 3, 5, 10; all curves pass 37 % at σ = σ0, larger m is steeper.")
    item(6, f"the implicit model after {s['implicit']['passes']} passes holds {s['implicit']['triangles']} triangles in place, "
            "fragments of many generations nested inside the original squares.")
    if ish:
        item(7, f"e falls from {ish['e_start']:.3f} to {ish['e_end']:.3f} over {ish['decades']:.2f} decades of stress "
                f"(first third of the log-stress range: {ish['drop_first_third']:.3f}, last third: {ish['drop_last_third']:.3f}). "
                "The work equation's curve depends on K and e0, which the paper does not give; ours are chosen for a visible curve.")
    else:
        item(7, "too few stress levels for a curve.")
    item(8, f"{f['triangles']} triangles after {f['passes']} passes ({f['levels']} stress levels, final stress {f['stress']:.4g}), "
            f"stopped by the {f['stopped_by']} rule; generations {f['generations'][0]}-{f['generations'][-1]}. "
            + ("This matches the paper's 2083 triangles only through the stop rule; the paper's 1193 'iterations' are not reached at this count."
               if f["stopped_by"] == "triangles" and f["passes"] < 1193 else ""))
    if sh:
        steep = sh["drop_first_third"] > 2 * max(sh["drop_last_third"], 1e-12)
        item(9, f"the sub-sample void ratio goes from {sh['e_start']:.3f} to {sh['e_end']:.3f} (minimum {sh['min_e']:.3f}) over "
                f"{sh['decades']:.2f} decades of stress; drop over the first third of the log-stress range {sh['drop_first_third']:.3f}, "
                f"over the last third {sh['drop_last_third']:.3f}. "
                + ("It falls steeply first and then levels out, as the paper describes." if steep
                   else "It does not show the paper's steep-then-level shape clearly in this run."))
    else:
        item(9, "too few stress levels for a curve.")
    D = f["fractal_dimension"]
    item(10, (f"sizes from generation {f['generations'][0]} to {f['generations'][-1]}; fitted fractal dimension D = {D:.2f} "
              f"(N(size >= d) ~ d^-D over d in [{f['fractal_fit_range'][0]:.3g}, {f['fractal_fit_range'][1]:.3g}])")
             if D else "too few sizes for a fractal fit.")
    item(11, f"slice porosities range from {s['slices']['min']:.3f} to {s['slices']['max']:.3f}.")
    lines += [
        "## Exactness",
        "",
        f"The final state uses {f['bits_needed']} fractional bits (scale 2^-{f['scale_bits']}); every coordinate "
        + ("is still exactly a float64." if f["float64_exact"] else "is NOT representable in float64 any more: triclast carried on exactly.")
        + f" Canonical hash (R20): `{f['sha256']}`.",
        "",
        f"Coordination numbers computed: {f['coordination_computed']}, reused because nothing near a triangle changed: {f['coordination_saved']}.",
        "",
    ]
    return "\n".join(lines)
