"""The paper reproduction's driver: the stages in order, checkpoints between them, summary.json."""

from __future__ import annotations

import contextlib
import time
from fractions import Fraction

from triclast import checkpoint as ckpt
from triclast import measures
from triclast.io import save_state, state_hash, write_atomic, write_json
from triclast.paper import explicit, implicit_voids
from triclast.paper import fig4 as fig4_study
from triclast.paper.files import frac, save_figure
from triclast.paper.options import CHECKPOINT, PaperOptions
from triclast.paper.report import report, shape_of_curve
from triclast.reporters import LayerProfile
from triclast.simulation import Reporter

__all__ = ["reproduce"]


class _Snapshots(Reporter):
    """Save the state after chosen compression passes."""

    def __init__(self, folder, passes):
        self.folder = folder
        self.passes = set(passes)

    def on_pass(self, sim, summary):
        if summary["pass"] in self.passes:
            save_state(self.folder.file(f"snapshots/pass_{summary['pass']:05d}.json"), sim.state, sim.stream)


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
        save_figure(folder, ax, name, f"Fig. {n} - {caption}", opt.svg)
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
    sim = None
    if not skip("init", (1, "fig01_solid_array"), (2, "fig02_loose_sample"), (3, "fig03_directions")):
        # 1 ------------------------------------------------------------ solid
        fig(1, plot.draw_sample(solid, color_by=None, title="Solid array"), "fig01_solid_array",
            f"Solid array of {len(solid)} triangles (pattern '{scene.pattern}').")

        # 2 -------------------------------------------------- initialisation
        t0 = time.perf_counter()
        prof = LayerProfile(scene.layers, scene.subsample)
        sim = scene.build_simulation(reporters=[prof])
        sim.initialise(scene.iterations, progress=(lambda s: progress("init", s, None)) if progress else None)
        loose = sim.state
        e_loose = measures.subsample_void_ratio(loose)
        save_state(folder.file("state_loose.json"), loose, sim.stream)

        write_atomic(folder.file("layers.csv"), prof.to_csv())
        sim.reporters.remove(prof)  # the compression does not need the layers after every iteration
        fig(2, plot.draw_sample(loose, color_by=None, title=f"Loose sample after {scene.iterations} iterations"),
            "fig02_loose_sample", f"Generation of 'initial' sample: {len(loose)} triangles after {scene.iterations} iterations; "
            f"sub-sample void ratio {float(e_loose):.3f}.")
        done["init"] = {"triangles": len(loose), "subsample_void_ratio": frac(e_loose),
                        "seconds": time.perf_counter() - t0}
        say(f"initialisation: {scene.iterations} iterations, {len(loose)} triangles, e_sub = {float(e_loose):.4f} "
            f"({done['init']['seconds']:.1f} s)")

        # 3 ------------------------------------------------------- directions
        fig(3, plot.draw_directions(), "fig03_directions", "Directions in which particles may fall.")
        checkpoint(sim)
    else:
        sim = ckpt.resume_simulation(resume, scene)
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
        fig4 = done["fig4"] = fig4_study.study(scene, opt, solid, fig, folder, progress, say)
        times["fig4_study"] = fig4["seconds"]
        checkpoint(sim)

    if not skip("implicit", (5, "fig05_weibull"), (6, "fig06_implicit_fractal"), (7, "fig07_implicit_compression")):
        done["implicit"] = implicit_voids.stage(scene, opt, plot, fig, folder, progress, say)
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
    drawn = explicit.figures(scene, final, fracture, plot, fig, folder)
    curve = fracture.curve
    D, fit_range, slices = drawn["fractal_dimension"], drawn["fractal_fit_range"], drawn["slices"]
    say(f"compression: {fracture.passes} passes, {fracture.level} levels, {len(final)} triangles, stopped by {reason} "
        f"({times['compression']:.1f} s)")

    e_final = measures.subsample_void_ratio(final)
    summary.update({
        "seed": scene.seed,
        "pcg64_initial": {k: str(v) for k, v in sim.stream.initial_state.items()},
        "draws": sim.stream.drawn,
        "loose": {"triangles": n_loose, "subsample_void_ratio": frac(e_loose), "float": float(e_loose)},
        "final": {
            "triangles": len(final), "passes": fracture.passes, "levels": fracture.level, "stress": fracture.stress,
            "stopped_by": reason, "subsample_void_ratio": frac(e_final), "float": float(e_final),
            "sha256": state_hash(final), "scale_bits": final.scale, "bits_needed": final.bits_needed(),
            "float64_exact": final.float64_exact(), "fractal_dimension": D,
            "fractal_fit_range": list(fit_range) if fit_range else None,
            "generations": sorted({t.r for t in final}),
            "coordination_computed": fracture.c_computed, "coordination_saved": fracture.c_saved,
        },
        "implicit": {k: v for k, v in implicit.items() if k not in ("shape", "seconds")},
        "fig4": fig4,
        "shape": shape_of_curve(curve),
        "implicit_shape": implicit["shape"],
        "slices": {"min": float(min(slices)), "max": float(max(slices))},
        "seconds": {k: round(v, 3) for k, v in times.items()},
    })
    write_json(folder.file("summary.json"), summary)
    write_atomic(folder.file("report.md"), report(scene, opt, summary))
    cp_path.unlink(missing_ok=True)  # complete: state_final.json and the data files hold everything
    return summary
