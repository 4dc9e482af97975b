"""The paper reproduction: figures 1-11 of Robertson & Bolton and a report.

:func:`reproduce` runs the default scene (or any scene) and writes every
figure with a caption naming the paper's figure, the data behind each one,
and ``report.md``, which sets what the paper says beside what this run
shows.  The command ``triclast paper`` is a thin front to it.

Run order::

    solid array                                   -> figure 1
    initialisation (R12), layers every iteration  -> figure 2, layers.csv
    fall directions                               -> figure 3
    [study] long initialisation, mean layers      -> figure 4 (switchable)
    Weibull function                              -> figure 5
    implicit-voids model (R19)                    -> figures 6, 7
    compression of the loose sample (R15-R18)     -> figures 8, 9, 10, 11
    report.md

A checkpoint (``checkpoint.json``, :mod:`triclast.checkpoint`) is written
after each of the first three stages and during the compression; a run
resumed from it skips the finished stages and continues the compression at
the pass where it stopped, writing the same data files.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import time
from dataclasses import dataclass, field
from fractions import Fraction

from triclast import checkpoint as ckpt
from triclast import measures
from triclast.io import save_state, state_hash, write_atomic, write_json
from triclast.reporters import LayerProfile
from triclast.simulation import Reporter

__all__ = ["PaperOptions", "reproduce", "PAPER", "CHECKPOINT"]

#: the checkpoint file of an unfinished paper run, in its output folder
CHECKPOINT = "checkpoint.json"

#: what the paper says of each figure (quoted or closely paraphrased from the seed text)
PAPER = {
    1: "A solid array of 200 triangles containing no voids is created.",
    2: "Particles are removed one at a time, the rest fall and slide by the kinematic rules, fresh blocks of triangles replenish the top; "
       "after enough iterations a region of the sample can be described as 'loose'.",
    3: "Triangles do not rotate and fall in three directions: vertically, or downwards at 45 degrees.",
    4: "The porosity of 20 horizontal layers averaged over periods of 1000 iterations within a 10,000-iteration initialisation; "
       "from it the sub-sample from 10 % to 60 % of the height was chosen. 1000 iterations suffice; the sub-sample porosity "
       "rises rapidly to a reasonably stable level long before.",
    5: "The Weibull function: sigma_0 is the stress at which about 37 % of samples survive; m measures the variability.",
    6: "Fractal geometry of the broken fragments after a significant increase in stress (implicit voids).",
    7: "The compression curve from the work equation (implicit voids).",
    8: "The sample after 1193 iterations, containing 2083 triangles.",
    9: "The compression curve from areas: a significant fall during the first stages of fracturing, then larger triangles form "
       "a stable structure through which the smaller ones cannot fall, and the curve begins to level out.",
    10: "The grading curve of the sub-sample (percentage equal or smaller than, by number).",
    11: "Porosity within 20 vertical slices through the sample space: the values within the sub-sample are reasonably consistent.",
}


@dataclass
class PaperOptions:
    """What :func:`reproduce` runs besides the scene itself."""

    fig4: bool = True
    fig4_iterations: int = 10000
    fig4_period: int = 1000
    implicit_passes: int | None = None
    implicit_triangles: int | None = None
    K: float = 0.0003
    e0: float = 0.8
    snapshots: tuple = ()
    svg: bool = False
    extra: dict = field(default_factory=dict)
    #: the accuracy mode's keyword arguments for :func:`triclast.kernel.modes.make_kernel` (empty: exact)
    accuracy: dict = field(default_factory=dict)

    def kernel(self):
        """The geometry kernel of the run (:mod:`triclast.kernel.modes`); None for the exact default."""
        if not self.accuracy:
            return None
        from triclast.kernel.modes import make_kernel

        return make_kernel(**self.accuracy)

    def as_dict(self):
        d = dataclasses.asdict(self)
        d["snapshots"] = list(self.snapshots)
        return d

    @classmethod
    def from_dict(cls, d):
        d = dict(d)
        d["snapshots"] = tuple(d.get("snapshots", ()))
        return cls(**d)


class _Snapshots(Reporter):
    """Save the state after chosen compression passes."""

    def __init__(self, folder, passes):
        self.folder = folder
        self.passes = set(passes)

    def on_pass(self, sim, summary):
        if summary["pass"] in self.passes:
            save_state(self.folder.file(f"snapshots/pass_{summary['pass']:05d}.json"), sim.state, sim.stream)


def _frac(f):
    return None if f is None else f"{f.numerator}/{f.denominator}"


def _csv(path, header, rows):
    write_atomic(path, "\n".join([",".join(header)] + [",".join(str(v) for v in r) for r in rows]) + "\n")


def _save(folder, ax, name, caption, svg):
    from triclast import plot

    if svg:
        plot.save(ax.figure, folder.file(f"{name}.svg"), caption=caption, close=False)
        caption = None  # already on the figure
    plot.save(ax.figure, folder.file(f"{name}.png"), caption=caption)


def _shape_of_curve(curve):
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


def reproduce(scene, folder, options=None, progress=None, log=print, *, resume=None, checkpoint_every=60.0,
              interrupts=None):
    """Run the paper reproduction of *scene* into the open RunFolder *folder*.

    Parameters
    ----------
    scene : triclast.scene.Scene
    folder : triclast.runfolder.RunFolder
    options : PaperOptions
    progress : callable, optional
        ``progress(stage, sim_or_model, info)`` for progress bars.
    log : callable
        Where one-line stage messages go (None for silence).
    resume : dict, optional
        A checkpoint read by :func:`triclast.checkpoint.load` from this
        folder: finished stages are skipped, the compression continues.
    checkpoint_every : float
        Seconds of compression between checkpoints.
    interrupts : triclast.checkpoint.Interrupts, optional
        Stop requests (SIGINT, SIGTERM) honoured after the pass under way,
        once its checkpoint is written.

    Returns
    -------
    dict
        The summary written to summary.json.
    """
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    opt = options or PaperOptions()
    say = log or (lambda *a, **k: None)
    times = {}
    summary = {"scene": scene.to_dict(), "figures": {}}
    done = dict(resume["stages"]) if resume else {}
    cp_path = folder.path / CHECKPOINT
    if resume is None:
        write_json(folder.file("scene.json"), scene.to_dict())
    else:
        folder.file("scene.json")

    def fig(n, ax, name, caption):
        _save(folder, ax, name, f"Fig. {n} - {caption}", opt.svg)
        summary["figures"][n] = f"{name}.png"

    def checkpoint(at):
        ckpt.save(cp_path, at, command="paper", scene=scene, stages=done, options=opt.as_dict())

    def skip(stage, *figures):
        if stage not in done:
            return False
        for n, name in figures:
            summary["figures"][n] = f"{name}.png"
            folder.file(f"{name}.png")
        return True

    solid = scene.build_state()
    kernel = opt.kernel()
    sim = None
    if not skip("init", (1, "fig01_solid_array"), (2, "fig02_loose_sample"), (3, "fig03_directions")):
        # 1 ------------------------------------------------------------ solid
        fig(1, plot.draw_sample(solid, color_by=None, title="Solid array"), "fig01_solid_array",
            f"Solid array of {len(solid)} triangles (pattern '{scene.pattern}').")

        # 2 -------------------------------------------------- initialisation
        t0 = time.perf_counter()
        prof = LayerProfile(scene.layers, scene.subsample)
        sim = scene.build_simulation(reporters=[prof], kernel=kernel)
        sim.initialise(scene.iterations, progress=(lambda s: progress("init", s, None)) if progress else None)
        loose = sim.state
        e_loose = measures.subsample_void_ratio(loose)
        save_state(folder.file("state_loose.json"), loose, sim.stream)

        write_atomic(folder.file("layers.csv"), prof.to_csv())
        sim.reporters.remove(prof)  # the compression does not need the layers after every iteration
        fig(2, plot.draw_sample(loose, color_by=None, title=f"Loose sample after {scene.iterations} iterations"),
            "fig02_loose_sample", f"Generation of 'initial' sample: {len(loose)} triangles after {scene.iterations} iterations; "
            f"sub-sample void ratio {float(e_loose):.3f}.")
        done["init"] = {"triangles": len(loose), "subsample_void_ratio": _frac(e_loose),
                        "seconds": time.perf_counter() - t0}
        say(f"initialisation: {scene.iterations} iterations, {len(loose)} triangles, e_sub = {float(e_loose):.4f} "
            f"({done['init']['seconds']:.1f} s)")

        # 3 ------------------------------------------------------- directions
        fig(3, plot.draw_directions(), "fig03_directions", "Directions in which particles may fall.")
        checkpoint(sim)
    else:
        sim = ckpt.resume_simulation(resume, scene, kernel=kernel)
        folder.file("state_loose.json"), folder.file("layers.csv")
    times["initialisation"] = done["init"]["seconds"]
    n_loose = done["init"]["triangles"]
    e_loose = Fraction(done["init"]["subsample_void_ratio"])

    # 4 -------------------------------------------------------- layer study
    if "fig4" in done:
        fig4 = done["fig4"]  # None when the study was switched off
        if fig4:
            skip("fig4", (4, "fig04_average_porosity"))
            folder.file("fig04_periods.csv")
            times["fig4_study"] = fig4["seconds"]
    elif not opt.fig4:
        fig4 = done["fig4"] = None
    else:
        t0 = time.perf_counter()
        study = LayerProfile(scene.layers, scene.subsample)
        ssim = scene.replace(fracture=False).build_simulation(reporters=[study], kernel=opt.kernel())
        ssim.initialise(opt.fig4_iterations, progress=(lambda s: progress("fig4", s, None)) if progress else None)
        times["fig4_study"] = time.perf_counter() - t0
        periods = []
        ax = None
        rows = []
        for k in range(opt.fig4_iterations // opt.fig4_period):
            lo, hi = k * opt.fig4_period, (k + 1) * opt.fig4_period
            mean = study.mean_profile(lo, hi)
            periods.append((lo, hi, mean))
            ax = plot.draw_layer_profile(mean, scene.H, ax=ax, label=f"{lo + 1}-{hi}", lw=0.8)
            rows.append([f"{lo + 1}-{hi}"] + [repr(float(p)) for p in mean])
        sub = measures.subsample(solid)
        ax.axhspan(float(sub.y0), float(sub.y1), color="0.9", zorder=-1)
        ax.legend(fontsize=6, title="iterations", title_fontsize=7)
        ax.set_title("Average porosity of 20 layers")
        fig(4, ax, "fig04_average_porosity",
            f"Average porosity of {scene.layers} layers over each {opt.fig4_period}-iteration period of a "
            f"{opt.fig4_iterations}-iteration initialisation (shaded: the sub-sample).")
        _csv(folder.file("fig04_periods.csv"), ["iterations"] + [f"layer_{k + 1:02d}" for k in range(scene.layers)], rows)
        sub_series = [float(r["subsample_e"]) for r in study.rows if r["subsample_e"] is not None]
        fig4 = {"seconds": times["fig4_study"], "periods": len(periods),
                "subsample_porosity_by_period": [
                    float(sum((1 - 1 / (1 + r["subsample_e"]) for r in study.rows if lo < r["iteration"] <= hi), Fraction(0))
                          / max(1, hi - lo)) for lo, hi, _ in periods],
                "subsample_e_first_100": sub_series[1:101]}
        done["fig4"] = fig4
        say(f"figure 4 study: {opt.fig4_iterations} iterations ({times['fig4_study']:.1f} s)")
        checkpoint(sim)

    if not skip("implicit", (5, "fig05_weibull"), (6, "fig06_implicit_fractal"), (7, "fig07_implicit_compression")):
        done["implicit"] = _implicit(scene, opt, plot, fig, folder, progress, say)
        checkpoint(sim)
    else:
        folder.file("implicit_compression.csv")
    implicit = done["implicit"]
    times["implicit"] = implicit["seconds"]

    # 8-11 ------------------------------------------------------ compression
    fracture = sim.effect("fracture")
    if fracture is None:
        sim.add(scene.build_effects(["fracture"])[0])
        fracture = sim.effect("fracture")
    if opt.snapshots:
        sim.reporters.append(_Snapshots(folder, opt.snapshots))
        for k in opt.snapshots:
            if k <= fracture.passes and (folder.path / f"snapshots/pass_{k:05d}.json").exists():
                folder.file(f"snapshots/pass_{k:05d}.json")
    before = done.get("compression_seconds", 0.0)
    t0 = time.perf_counter()

    def compression_checkpoint(at):
        done["compression_seconds"] = before + time.perf_counter() - t0
        checkpoint(at)

    sim.reporters.append(ckpt.Checkpointer(compression_checkpoint, every=checkpoint_every, interrupts=interrupts))
    if fracture.passes:
        say(f"compression: resumed at pass {fracture.passes} ({len(sim.state)} triangles, stress {fracture.stress:.4g})")
    with interrupts.deferred() if interrupts is not None else contextlib.nullcontext():
        reason = sim.compress(progress=(lambda s: progress("compress", s, fracture)) if progress else None)
    times["compression"] = before + time.perf_counter() - t0
    final = sim.state
    save_state(folder.file("state_final.json"), final, sim.stream)
    curve = fracture.curve
    _write_curve(folder, curve)
    fig(8, plot.draw_sample(final, color_by="generation", colorbar=True, linewidth=0.1,
                            title=f"{len(final)} triangles after {fracture.passes} passes"),
        "fig08_compressed_sample", f"Sample containing {len(final)} triangles after {fracture.passes} passes "
        f"({fracture.level} stress levels), shaded by generation.")
    ax = plot.draw_compression_curve(curve)
    ax.set_title("Void ratio of the sub-sample from areas")
    fig(9, ax, "fig09_compression_curve", "Compression curve calculated from area (sub-sample void ratio against log stress).")
    # the sizes present in the sub-sample, as the figure and its table show them
    grading = [g for g in measures.grading(final) if g.count]
    D, fit_range, _ = measures.fractal_dimension(grading)
    ax = plot.draw_grading(grading)
    ax.set_title("Grading of the sub-sample" + (f" (fractal dimension {D:.2f})" if D else ""))
    fig(10, ax, "fig10_grading", "Distribution of particle sizes in the sub-sample (by number).")
    _csv(folder.file("grading.csv"), ["generation", "size", "count", "percent_finer"],
         [[g.generation, repr(g.size), g.count, repr(g.percent_finer)] for g in grading])
    slices = measures.slice_porosities(final, scene.slices)
    ax = plot.draw_slices(slices, scene.W)
    ax.set_title(f"Porosity of {scene.slices} vertical slices over the sub-sample height")
    fig(11, ax, "fig11_vertical_slices", "Porosity within vertical slices (percentage void).")
    layers = measures.layer_porosities(final, scene.layers)
    _csv(folder.file("slices.csv"), ["slice", "porosity"], [[k + 1, _frac(p)] for k, p in enumerate(slices)])
    _csv(folder.file("layers_final.csv"), ["layer", "porosity"], [[k + 1, _frac(p)] for k, p in enumerate(layers)])
    say(f"compression: {fracture.passes} passes, {fracture.level} levels, {len(final)} triangles, stopped by {reason} "
        f"({times['compression']:.1f} s)")

    e_final = measures.subsample_void_ratio(final)
    summary.update({
        "seed": scene.seed,
        "pcg64_initial": {k: str(v) for k, v in sim.stream.initial_state.items()},
        "draws": sim.stream.drawn,
        "loose": {"triangles": n_loose, "subsample_void_ratio": _frac(e_loose), "float": float(e_loose)},
        "final": {
            "triangles": len(final), "passes": fracture.passes, "levels": fracture.level, "stress": fracture.stress,
            "stopped_by": reason, "subsample_void_ratio": _frac(e_final), "float": float(e_final),
            "sha256": state_hash(final), "scale_bits": final.scale, "bits_needed": final.bits_needed(),
            "float64_exact": final.float64_exact(), "fractal_dimension": D,
            "fractal_fit_range": list(fit_range) if fit_range else None,
            "generations": sorted({t.r for t in final}),
            "coordination_computed": fracture.c_computed, "coordination_saved": fracture.c_saved,
        },
        "implicit": {k: v for k, v in implicit.items() if k not in ("shape", "seconds")},
        "fig4": fig4,
        "shape": _shape_of_curve(curve),
        "implicit_shape": implicit["shape"],
        "slices": {"min": float(min(slices)), "max": float(max(slices))},
        "seconds": {k: round(v, 3) for k, v in times.items()},
        "kernel": final.kernel.summary(),
    })
    write_json(folder.file("summary.json"), summary)
    write_atomic(folder.file("report.md"), report(scene, opt, summary))
    cp_path.unlink(missing_ok=True)  # complete: state_final.json and the data files hold everything
    return summary


def _implicit(scene, opt, plot, fig, folder, progress, say):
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
    _csv(folder.file("implicit_compression.csv"), ["level", "pass", "stress", "void_ratio", "de", "triangles", "fractures", "passes"],
         [[p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])), repr(p["de"]), p["triangles"], p["fractures"], p["passes"]]
          for p in icurve])
    say(f"implicit model: {model.ramp.passes} passes, {len(itriangles)} triangles ({seconds:.1f} s)")

    return {"passes": model.ramp.passes, "triangles": len(itriangles), "K": opt.K, "e0": opt.e0,
            "final_void_ratio": float(model.void_ratio), "shape": _shape_of_curve(icurve), "seconds": seconds}


def _write_curve(folder, curve):
    gens = sorted({r for p in curve for r in p["by_generation"]})
    head = ["level", "pass", "stress", "void_ratio", "void_ratio_exact", "triangles", "fractures", "passes"] + [f"fractures_r{r}" for r in gens]
    rows = []
    for p in curve:
        rows.append([p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])), _frac(p["void_ratio"]),
                     p["triangles"], p["fractures"], p["passes"]] + [p["by_generation"].get(r, 0) for r in gens])
    _csv(folder.file("compression.csv"), head, rows)


def _versions_line():
    from triclast.runfolder import versions

    v = versions()
    return ", ".join(f"{k} {v[k]}" for k in ("triclast", "contract", "python", "numpy", "shapely", "geos", "rtree", "matplotlib") if v.get(k))


def report(scene, opt, s):
    """The text of report.md: parameters, versions, timings, and each figure against the paper."""
    from triclast.accuracy import describe_kernel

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
        f"- geometry: {describe_kernel(s.get('kernel'))}",
        f"- versions: {_versions_line()}",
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
