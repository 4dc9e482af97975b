"""report.md: the parameters, versions, timings, and each figure of the run set beside the paper's words."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from triclast.accuracy import describe_kernel
from triclast.paper.files import fmt_g
from triclast.paper.options import PAPER, PaperOptions
from triclast.scene import Scene

__all__ = ["report", "shape_of_curve", "fit_text", "boot_text"]


def shape_of_curve(curve: Sequence[Mapping[str, Any]]) -> dict[str, float] | None:
    """Numbers that say whether a compression curve falls steeply, then levels out."""
    if len(curve) < 4:
        return None
    ls = [math.log10(p["stress"]) for p in curve]
    es = [float(p["void_ratio"]) for p in curve]
    lo, hi = ls[0], ls[-1]
    if hi <= lo:
        return None
    third = (hi - lo) / 3

    def e_at(x: float) -> float:
        best = min(range(len(ls)), key=lambda i: abs(ls[i] - x))
        return es[best]

    d1 = es[0] - e_at(lo + third)
    d3 = e_at(lo + 2 * third) - es[-1]
    return {"e_start": es[0], "e_end": es[-1], "drop_first_third": d1, "drop_last_third": d3,
            "decades": hi - lo, "min_e": min(es)}


def versions_line() -> str:
    from triclast.runfolder import versions

    v = versions()
    return ", ".join(f"{k} {v[k]}" for k in ("triclast", "contract", "python", "numpy", "shapely", "geos", "rtree", "matplotlib")
                     if v.get(k))


def _g(v: float | None, fmt: str = ".3f") -> str:
    return "-" if v is None else format(v, fmt)


def _sp(sp: Mapping[str, float] | None, fmt: str = ".3f") -> str:
    """'median (5-95 %: p5-p95)' of a spread, or '-'."""
    if not sp:
        return "-"
    return f"{sp['median']:{fmt}} ({sp['p5']:{fmt}}-{sp['p95']:{fmt}})"


def fit_text(fit: Mapping[str, Any] | None) -> str:
    """A fit of :func:`~triclast.paper.explicit.fit_dict` in words: 'D = 1.23 (R² ..., over ...)' or 'no power law (why; ...)'."""
    if not fit:
        return "no fit (fewer than three sizes in the range)"
    where = f"d = {fit['d_min']:.3g}-{fit['d_max']:.3g} d0, {fit['sizes']} sizes"
    if fit["D"] is not None:
        return f"D = {fit['D']:.2f} ({where}, {fit['decades']:.2f} decade, R² {fit['r2']:.3f})"
    return f"no power law ({fit['reason']}; slope {fit['slope']:.2f} over {where})"


def boot_text(b: Mapping[str, Any] | None) -> str:
    """A bootstrap of :func:`triclast.measures.fractal_bootstrap` in words."""
    if not b or b.get("seeds", 0) == 0:
        return "-"
    share = b["power_law_share"]
    if b["D"] is None:
        return f"no power law ({100 * share:.0f} % of {b['resamples']} resamples of the {b['seeds']} seeds are one)"
    if b["lo"] is None:
        return (f"D = {b['D']:.2f}, no confidence interval: only {100 * share:.0f} % of {b['resamples']} resamples of the "
                f"{b['seeds']} seeds are a power law")
    return f"D = {b['D']:.2f} (95 % bootstrap interval over the {b['seeds']} seeds {b['lo']:.2f}-{b['hi']:.2f})"


def stop_rules(scene: Scene) -> str:
    """The stop rules that are set, in words ('after 1193 passes or at 2083 triangles')."""
    rules = []
    if scene.passes is not None:
        rules.append(f"after {scene.passes} passes")
    if scene.max_triangles is not None:
        rules.append(f"at {scene.max_triangles} triangles")
    if scene.max_stress is not None:
        rules.append(f"when the stress would exceed σ/σ0 = {scene.max_stress:g}")
    return " or ".join(rules) if rules else "never (no stop rule)"


def report(scene: Scene, opt: PaperOptions, s: Mapping[str, Any]) -> str:
    """The text of report.md: parameters, versions, timings, and each figure against the paper, with the reasons it differs."""
    f = s["final"]
    lo = s["loose"]
    an = s.get("analysis") or {}
    me = an.get("this") or {}
    sp = an.get("spread") or {}
    story = me.get("story")
    flow = me.get("flow")
    ish = s["implicit_shape"]
    seeds = an.get("seeds") or [scene.seed]
    many = len(seeds) > 1
    H, W = scene.H, scene.W
    ylo, yhi = (float(v) * H for v in scene.subsample)
    lines = [
        "# triclast paper reproduction",
        "",
        "Robertson & Bolton, statistical fracture of a granular aggregate with explicit voids, figures 1-11, "
        "reproduced by triclast under model contract version 1.  Lengths are in d0, the leg of an initial triangle "
        "(the side of an initial square, R1); stresses are σ/σ0; e = void area / solid area (R13).",
        "",
        "## Parameters",
        "",
        f"- sample: {scene.nx} x {scene.ny} solid array, pattern '{scene.pattern}' ({2 * scene.nx * scene.ny} triangles), "
        f"W = {W} d0, H = {H} d0",
        f"- seed {scene.seed}; PCG64 initial state {s['pcg64_initial']['state']}, increment {s['pcg64_initial']['inc']}; "
        f"{s['draws']} draws in all",
        f"- initialisation: {scene.iterations} iterations; sub-sample {scene.subsample[0]}-{scene.subsample[1]} of H "
        f"(y = {ylo:g}-{yhi:g} d0)",
        f"- fracture: m = {scene.m:g}, a = {scene.a:g}, s0 = {scene.s0:g}, eps = {scene.eps}; stop {stop_rules(scene)}",
        f"- implicit model: K = {opt.K:g}, e0 = {opt.e0:g}",
        f"- geometry: {describe_kernel(s.get('kernel'))}",
    ]
    if many:
        lines.append(f"- seeds: {seeds[0]} (this folder, drawn as a line) and {len(seeds) - 1} more ({seeds[1]}-{seeds[-1]}, "
                     "in seeds/tasks/); bands and the spread below are over all of them")
    lines += [
        f"- versions: {versions_line()}",
        "- run time: " + ", ".join(f"{k} {v:.1f} s" for k, v in s["seconds"].items()),
        "",
        "The paper gives neither m nor a (MODEL.md R18a): docs/calibration.md measures which (m, a) match its triangle "
        "count and which give its curve shape.",
        "",
    ]
    # --------------------------------------------------------- in short
    short = []
    k1193 = 1193 - scene.iterations
    if me.get("iteration_state_triangles") is not None:
        short.append(f"Figure 8: the paper's 2083 triangles 'after 1193 iterations'; here {f['triangles']} triangles after "
                     f"{f['passes']} passes (stopped by the {f['stopped_by']} rule) and {me['iteration_state_triangles']} after "
                     f"{scene.iterations} + {k1193} = 1193 iterations (passes counted on from the initialisation).")
    if story and flow:
        short.append(f"Figure 9: not the paper's steep fall then levelling out. e stays at e0 = {story['e0']:.4f} for the first "
                     f"{100 * story['flat_until']:.0f} % of the log-stress range, then moves between {story['e_min']:.4f} and "
                     f"{story['e_max']:.4f}; net change {-story['net']:+.4f}. The sub-sample's e changes only by solid area "
                     f"crossing its bounds: {flow['in_top']:.3f} d0² in at the top, {flow['out_bottom']:.3f} d0² out at the bottom, "
                     f"against {flow['solid_start']:.2f} d0² of solid in it.")
    fn = (f.get("fractal") or {}).get("number")
    if fn:
        fm = (f.get("fractal") or {}).get("mass")
        short.append(f"Figure 10: by number {fit_text(fn)}" + (f"; by area {fit_text(fm)}" if fm else "")
                     + ". The paper gives no D.")
    short.append("Figure 6: the paper's caption says 'explicit voids', its text the implicit model; the implicit model is drawn.")
    lines += ["## Where this run differs from the paper, in short", ""] + [f"- {x}" for x in short] + [""]
    lines += ["## Figures: what the paper says, what this run shows, why they differ", ""]

    def item(n: int | str, shows: str, why: str | None = None) -> None:
        key = str(n)
        lines.extend([f"### Figure {n}: {s['figures'].get(key, '(not drawn)')}", ""])
        if n in PAPER:
            lines.append(f"- Paper: {PAPER[n]}")
        lines.append(f"- This run: {shows}")
        if why:
            lines.append(f"- Why: {why}")
        lines.append("")

    item(1, f"the solid array of {2 * scene.nx * scene.ny} triangles, no voids (void ratio 0).")
    item(2, f"after {scene.iterations} iterations the sample holds {lo['triangles']} triangles; the sub-sample void ratio is "
            f"{lo['float']:.4f} (exactly {lo['subsample_void_ratio']}), porosity {lo['float'] / (1 + lo['float']):.3f}"
            + (f" (over the seeds: e0 {_sp(sp.get('e0'))})" if many else "") + ". "
            "The voids are whole half-squares: gen-0 triangles can only fall by whole units here, so the loose sample keeps the grid. "
            "The paper gives no number to compare.")
    item(3, "the three directions D, L, R of the kinematic rule.")
    if s["fig4"]:
        per = s["fig4"]["subsample_porosity_by_period"]
        item(4, f"{opt.fig4_iterations} iterations in {s['fig4']['seconds']:.1f} s. Mean sub-sample porosity per "
                f"{opt.fig4_period}-iteration period: " + ", ".join(f"{p:.3f}" for p in per) +
                (f". The spread between periods is {max(per) - min(per):.3f}: "
                 + ("a stable level, as the paper says." if max(per) - min(per) < 0.05
                 else "not as stable as the paper describes.") if per else "")
                + (" The band is the spread over the seeds of each seed's mean profile." if many else ""))
    else:
        item(4, "not run in this reproduction (switched off with --no-fig4).")
    item(5, "the survival function for m = 1, 3, 5, 10; all curves pass 37 % at σ = σ0, larger m is steeper.")
    item(6, f"the implicit model after {s['implicit']['passes']} passes holds {s['implicit']['triangles']} triangles in place, "
            "fragments of many generations nested inside the original squares.",
         "the paper's caption reads 'Fractal geometry for explicit voids', but its text introduces the figure as McDowell, "
         "Bolton & Robertson's model, which 'did not explicitly represent voids'; the text is followed here.")
    imp = me.get("implicit")
    if ish:
        item(7, f"e falls from {ish['e_start']:.3f} to {ish['e_end']:.3f} over {ish['decades']:.2f} decades of stress "
                f"(first third of the log-stress range: {ish['drop_first_third']:.3f}, last third: {ish['drop_last_third']:.3f}"
                + (f"; share of the fall in the first half, early = {_g(imp['early'], '.2f')}" if imp else "") + "). "
                "The work equation's curve depends on K and e0, which the paper does not give; ours are chosen for a visible curve.",
             "the paper's figure 7 cannot be compared point by point (no K, e0, m or a); its form is: de = (K/σ) Σ B_r d_r grows "
             "with the breakage, which grows with the stress, so the curve steepens on log σ.")
    else:
        item(7, "too few stress levels for a curve.")
    w = me.get("work")
    if w:
        item("7b", f"the work equation (eq. 5) applied to this explicit run's own fractures (the curve points' by_generation), "
                   f"level by level, with the implicit model's K = {opt.K:g}: Δe = {w['delta_e_work']:.4f} over the run, against "
                   f"{w['delta_e_area']:+.4f} from areas (K = {_g(w['K_matching'], '.3g')} would give the same total). "
                   f"The share of the change in the first half of the log-stress range: work equation {_g(w['early_work'], '.2f')}, "
                   f"areas {_g(w['early_area'], '.2f')}"
                   + (f" (over the seeds: {_sp(sp.get('early_work'), '.2f')} and {_sp(sp.get('early_area'), '.2f')})"
                      if many else "") + ".",
             "this is the contrast the paper draws between figures 7 and 9: the work equation turns every fracture into a fall "
             "of e, so it falls wherever fractures happen, steepening as they multiply; the area-based e moves only when "
             "solid crosses the sub-sample's bounds (figure 9), which fractures in place do not make it do.")
    item(8, f"{f['triangles']} triangles after {f['passes']} passes ({f['levels']} stress levels, "
            f"final stress σ/σ0 = {fmt_g(f['stress'], '.4g')}), "
            f"stopped by the {f['stopped_by']} rule; generations {f['generations'][0]}-{f['generations'][-1]}"
            + (f"; after {scene.iterations} + {k1193} = 1193 iterations (the 'initialisation + passes' reading, panel a) "
               f"{me['iteration_state_triangles']} triangles" if me.get("iteration_state_triangles") is not None else
               f"; the run ended before pass {k1193} (1193 iterations counted on from the initialisation)")
            + (f". Over the seeds: {_sp(sp.get('triangles'), '.0f')} triangles at the stop, "
               f"{_sp(sp.get('iteration_state_triangles'), '.0f')} after 1193 iterations" if many else "") + ".",
         "the paper's count of 'iterations' is not defined; docs/calibration.md finds that counting the compression's passes "
         "on from the 1000 initialisation iterations is the reading that m and a near 3 match, and the stop at 2083 "
         "triangles is the other half of the paper's caption.")
    if story:
        why9 = ""
        if flow:
            why9 = (f"splitting conserves area (R4) and nothing is removed during a compression, so the solid area of the "
                    f"sub-sample [{ylo:g}, {yhi:g}] d0 changes only when material crosses y = {yhi:g} d0 (in) or y = {ylo:g} d0 (out). "
                    f"The first {flow['fractures_before_flow']} fractures (to pass {flow['first_flow_pass']}, σ/σ0 = "
                    f"{_g(flow['first_flow_stress'], '.3g')}, {100 * (flow['first_flow_at'] or 0):.0f} % of the log-stress range) "
                    f"moved no solid across either bound (every half settled on the side its parent was on): e did not move. "
                    f"Over the run {flow['in_top']:.3f} d0² came in at the top "
                    f"({flow['in_top_fragments']:.3f} as fragments, {flow['in_top_whole']:.3f} as whole triangles) and "
                    f"{flow['out_bottom']:.3f} d0² left at the bottom ({flow['out_bottom_fragments']:.3f} fragments, "
                    f"{flow['out_bottom_whole']:.3f} whole), in {flow['passes_with_flow']} of {flow['passes']} passes: a net "
                    f"{flow['net']:+.3f} d0² on {flow['solid_start']:.2f} d0² of solid in {flow['region']:.0f} d0², i.e. "
                    f"Δe ≈ -{_g(flow['de_per_area'], '.4f')} per d0² gained. Up to the highest e (σ/σ0 = {story['e_max_stress']:.3g}) "
                    f"{flow['out_until']:.3f} d0² had left at the bottom and {flow['in_until']:.3f} d0² come in at the top"
                    + (": fragments falling out of the window's floor into the voids below raise e before material from "
                       "above lowers it." if flow["out_until"] > flow["in_until"] else ".")
                    + " The paper's account (a fall, then larger triangles forming a structure the smaller ones "
                    "cannot pass) needs solid to migrate into the sub-sample early; here the net gain over the whole run is "
                    f"{100 * flow['net'] / flow['solid_start']:.2f} % of its solid, and {flow['net_first_half']:+.3f} d0² of it in the "
                    "first half of the log-stress range. docs/calibration.md ('Curve shape') measures the grid of m and a, "
                    "and the other readings of the "
                    "sub-sample's void ratio (figure 9b), for the paper's shape.")
        rd = me.get("readings") or {}
        extra = ""
        if rd.get("moving"):
            extra = (f" Other readings (figure 9b): the window at "
                     f"{float(scene.subsample[0]) * 100:g}-{float(scene.subsample[1]) * 100:g} % "
                     f"of the current height (top {rd['top_start']:.3g} -> {rd['top_end']:.3g} d0) falls by "
                     f"{_g(rd['moving']['fall'], '.4f')}, the whole sample below its top by {_g(rd['whole']['fall'], '.4f')}.")
        item(9, f"e = {story['e0']:.4f} before the first pass; it stays exactly there for {story['flat_levels']} of "
                f"{me['levels']} levels ({100 * story['flat_until']:.0f} % of the {story['decades']:.2f} decades of stress), reaches "
                f"{story['e_max']:.4f} at {100 * story['e_max_at']:.0f} % and {story['e_min']:.4f} at {100 * story['e_min_at']:.0f} %, "
                f"and ends at {story['e_end']:.4f}: a net change of {-story['net']:+.4f}, fall over the first half of the "
                f"log-stress range {story['fall1']:.4f}, over the second {story['fall2']:.4f} (early share "
                f"{_g(story['early'], '.2f')}). The whole excursion is {story['range']:.4f}, {100 * story['range'] / story['e0']:.1f} % "
                "of e0: panel (a) shows e from 0, panel (b) magnifies the change." + extra
                + (f" Over the {len(seeds)} seeds: net change of e {_sp(sp.get('net'), '.4f')} (as a fall), early share "
                   f"{_sp(sp.get('early'), '.2f')}, flat for the first {_sp(sp.get('flat_until'), '.2f')} of the log-stress range."
                   if many else ""),
             why9)
    else:
        item(9, "too few stress levels for a curve.")
    fits = f.get("fractal") or {}
    fn, fm = fits.get("number"), fits.get("mass")
    fr = me.get("fractal") or {}
    if fn:
        txt = (f"sizes from generation {f['generations'][0]} to {f['generations'][-1]} "
               f"(legs 1 to {2 ** (-f['generations'][-1] / 2):.3g} d0). The fit rule (docs/paper.md): from the largest size "
               "but one (the largest are the unbroken originals) to the most numerous size (finer sizes are fewer: still being "
               "produced); a power law needs a decade of sizes or more, R² >= 0.99 and 0 < D < 2 (a grading of a plane), "
               f"else it is no power law and has no D. Number form N(>= d) ~ d^-D: {fit_text(fn)}")
        if fm:
            txt += f"; mass form (area per size class) A_d/A ~ d^(2-D): {fit_text(fm)}"
        if fr.get("implicit_number"):
            inum, imas = fr["implicit_number"], fr.get("implicit_mass")
            txt += (f". The implicit model's fragments (figure 6): by number {fit_text(inum)}"
                    + (f", by area {fit_text(imas)}" if imas else ""))
        dv = me.get("fractal_vs_stress")
        if dv:
            txt += (f". Against stress (figure 10c): {dv['levels_power_law']} of {dv['levels_with_fit']} levels with a fit "
                    "are a power law" + (f", D from {dv['D_first']:.2f} to {dv['D_last']:.2f}" if dv["D_first"] is not None else ""))
        boot = an.get("fractal_bootstrap")
        if many and boot:
            txt += (f". Over the {boot['seeds']} seeds pooled: by number " + boot_text(boot["number"])
                    + "; by area " + boot_text(boot["mass"]))
        item(10, txt + ".",
             "the paper gives no D: it says only that in the hardening, crushing aggregate 'particle size distributions can "
             "display some fractal properties' and that 'work is in hand relating the kinematics of broken fragments to "
             "earlier observations of fractals'. A fractal grading is a straight line on log-log axes over a decade or more "
             "(Turcotte 1986, Sammis et al. 1987). Here the local slope of N(>= d)"
             + (f" runs from {fr['slopes'][0]:.2f} at the coarse end to {fr['slopes'][-1]:.2f} at the fine end"
                if fr.get("slopes") else " is not constant")
             + ": each generation comes from the one before, so the finest sizes are still being produced and the grading "
             "is a front moving towards small sizes; within 2083 triangles its regular part spans less than a decade.")
    else:
        item(10, "too few sizes for a fractal fit.")
    sl = me.get("slices") or {}
    item(11, f"over the sub-sample's height (R13) the {scene.slices} slice porosities range from {s['slices']['min']:.3f} to "
             f"{s['slices']['max']:.3f} (coefficient of variation {_g(sl.get('cv'), '.2f')}); through the entire sample space "
             f"[0, {H}] d0 from {s['slices']['full_min']:.3f} to {s['slices']['full_max']:.3f} (CV {_g(sl.get('full_cv'), '.2f')})"
             + (f". Over the seeds: CV {_sp(sp.get('slices_cv'), '.2f')} and {_sp(sp.get('slices_full_cv'), '.2f')}" if many else "") + ".",
         f"a slice is {W / scene.slices:g} d0 wide, narrower than an unbroken triangle (leg 1 d0), so whole triangles and the "
         "half-square voids between them make single slices very full or very empty; the paper's 'reasonably consistent' "
         "holds better for the taller reading, which averages over more of the sample.")
    item("11b", "the porosity of the 20 layers by height after the compression beside the loose sample's "
                "(layers_final.csv, layers.csv): where the compression moved the voids.")
    if many:
        lines += ["## Spread over the seeds", "",
                  f"Median and 5-95 % over {len(seeds)} seeds ({seeds[0]}-{seeds[-1]}); seed {scene.seed} is this folder's run.", "",
                  "| measure | median | 5 % | 95 % |", "|---|---|---|---|"]
        names = {"e0": "loose sample's e0", "e_end": "final e", "net": "net fall of e", "early": "early share of the fall",
                 "flat_until": "share of log stress with e flat", "in_top": "solid in at the top (d0²)",
                 "out_bottom": "solid out at the bottom (d0²)", "fall_moving": "fall of e, window at 10-60 % of current height",
                 "fall_whole": "fall of e, whole sample below its top", "triangles": "triangles at the stop", "passes": "passes",
                 "levels": "levels", "iteration_state_triangles": "triangles after 1000 + 193 iterations",
                 "D_number": "D (number form)", "r2_number": "R² of D (number)", "D_mass": "D (mass form)",
                 "D_implicit": "D of the implicit model", "early_work": "early share, work equation on the explicit run",
                 "implicit_fall": "fall of e, implicit model", "slices_cv": "CV of slice porosity (sub-sample height)",
                 "slices_full_cv": "CV of slice porosity (whole height)"}
        for k, name in names.items():
            v = sp.get(k)
            if v:
                lines.append(f"| {name} | {v['median']:.4g} | {v['p5']:.4g} | {v['p95']:.4g} |")
        lines.append("")
    lines += [
        "## Exactness",
        "",
        f"The final state uses {f['bits_needed']} fractional bits (scale 2^-{f['scale_bits']}); every coordinate "
        + ("is still exactly a float64." if f["float64_exact"]
           else "is NOT representable in float64 any more: triclast carried on exactly.")
        + f" Canonical hash (R20): `{f['sha256']}`.",
        "",
        f"Coordination numbers computed: {f['coordination_computed']}, reused because nothing near a triangle changed: "
        f"{f['coordination_saved']}.",
        "",
    ]
    return "\n".join(lines)
