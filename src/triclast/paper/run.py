"""The paper reproduction's driver: the stages in order, checkpoints between them, summary.json."""

from __future__ import annotations

import contextlib
import json
import time
import traceback
from collections.abc import Callable, Iterable, Mapping
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

from triclast import checkpoint as ckpt
from triclast import measures
from triclast.checkpoint import CheckpointDict
from triclast.ensemble.executors import Executor
from triclast.ensemble.tasks import Row, Task
from triclast.errors import SceneError
from triclast.golden.format import frac
from triclast.interrupts import Interrupts
from triclast.io import save_state, state_hash, write_atomic, write_json
from triclast.paper import analysis, explicit, figures, implicit_voids
from triclast.paper import fig4 as fig4_study
from triclast.paper import seeds as seeds_stage
from triclast.paper.files import Progress, Say, figure_files, fmt_g, save_figure
from triclast.paper.options import CHECKPOINT, ITERATION_STATE, PAPER_ITERATIONS, PaperOptions
from triclast.paper.report import docs_folder, report, shape_of_curve
from triclast.reporters import (
    BoundaryFlow,
    GradingHistory,
    LayerProfile,
    Settlement,
    SubsampleFractures,
    VoidRatioReadings,
)
from triclast.runfolder import RunFolder
from triclast.scene import Scene
from triclast.simulation import Reporter, Simulation

if TYPE_CHECKING:
    import matplotlib.axes

__all__ = ["reproduce", "seed_task", "compression_reporters", "reporter_list", "check_scene", "ITERATION_STATE"]



class _Snapshots(Reporter):
    """Save the state after chosen compression passes (file name: *name(pass)*)."""

    def __init__(self, folder: RunFolder, passes: Iterable[int],
                 name: Callable[[int], str] = lambda k: f"snapshots/pass_{k:05d}.json") -> None:
        self.folder = folder
        self.passes = set(passes)
        self.name = name

    def on_pass(self, sim: Simulation, summary: Mapping[str, Any]) -> None:
        if summary["pass"] in self.passes:
            save_state(self.folder.file(self.name(summary["pass"])), sim.state.exact(), sim.stream)


def check_scene(scene: Scene) -> None:
    """Raise SceneError unless *scene* can be the paper's: it starts from the solid array.

    Figure 1 is the solid array, and the implicit model of figures 5-7
    divides the same nx x ny squares; a hand-made sample has neither.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The scene to reproduce the paper with.

    Returns
    -------
    None

    Raises
    ------
    triclast.errors.SceneError
        *scene* is a hand-made sample (``sample.triangles``).

    Examples
    --------
    >>> check_scene(Scene(nx=2, ny=2))
    >>> check_scene(Scene(width=2, height=2, triangles=[{"p": [0, 0], "q": [1, 0], "r": [0, 1]}]))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: triclast paper reproduces the paper from the solid array (sample.nx x sample.ny); ...
    """
    if scene.triangles is not None:
        raise SceneError("triclast paper reproduces the paper from the solid array (sample.nx x sample.ny); "
                         "a hand-made sample (sample.triangles) runs with triclast init or triclast golden")


def _figure_order(n: str) -> tuple[int, str]:
    """Figures in the paper's order: "4" before "7b" before "10"."""
    digits = n[:len(n) - len(n.lstrip("0123456789"))]
    return int(digits), n[len(digits):]


def _exact(e: Fraction | float) -> str:
    """A sub-sample's void ratio as ``"num/den"``; ``inf`` when the sub-sample holds no triangle."""
    return frac(e) if isinstance(e, Fraction) else repr(e)


def compression_reporters(scene: Scene, progress: Mapping[str, Any] | None = None
                          ) -> explicit.CompressionReporters:
    """The measures the paper's figures 9-11 need during the compression (restored from a checkpoint's *progress*).

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (its sub-sample, R13).
    progress : mapping or None
        A checkpoint's reporters' progress; each reporter restores its own key.  None: new reporters.

    Returns
    -------
    CompressionReporters
        The boundary flow, the settlement, the void ratio readings, the grading history and the sub-sample's fractures.

    Examples
    --------
    >>> sorted(compression_reporters(Scene(nx=2, ny=2)))
    ['flow', 'fractures', 'grading', 'readings', 'settlement']
    """
    # the settlement first: the readings after it reuse its surface height of the same state
    reps: explicit.CompressionReporters = {
        "flow": BoundaryFlow(scene.subsample), "settlement": Settlement(), "readings": VoidRatioReadings(scene.subsample),
        "grading": GradingHistory(scene.subsample), "fractures": SubsampleFractures(scene.subsample)}
    if progress:
        # each restores what its own progress() wrote (a checkpoint written before a reporter existed lacks its key)
        if "flow" in progress:
            reps["flow"].restore(progress["flow"])
        for rows in (reps["settlement"], reps["readings"], reps["grading"]):
            key = {Settlement: "settlement", VoidRatioReadings: "readings", GradingHistory: "grading"}[type(rows)]
            if key in progress:
                rows.restore(progress[key])
        if "fractures" in progress:
            reps["fractures"].restore(progress["fractures"])
    return reps


def reporter_list(reps: explicit.CompressionReporters) -> list[Reporter]:
    """The compression's reporters in the order they run (the settlement before the readings that reuse it).

    Parameters
    ----------
    reps : CompressionReporters
        :func:`compression_reporters`'s.

    Returns
    -------
    list of triclast.reporters.Reporter
        Flow, settlement, readings, grading, fractures.

    Examples
    --------
    >>> [type(r).__name__ for r in reporter_list(compression_reporters(Scene(nx=2, ny=2)))]
    ['BoundaryFlow', 'Settlement', 'VoidRatioReadings', 'GradingHistory', 'SubsampleFractures']
    """
    return [reps["flow"], reps["settlement"], reps["readings"], reps["grading"], reps["fractures"]]


def reproduce(scene: Scene, folder: RunFolder, options: PaperOptions | None = None, progress: Progress | None = None,
              log: Say | None = print, *, resume: CheckpointDict | None = None, checkpoint_every: float = 60.0,
              interrupts: Interrupts | None = None, executor: Executor | None = None) -> dict[str, Any]:
    """reproduce(scene: Scene, folder: RunFolder, options: PaperOptions | None = None, \
progress: Callable[[str, object, object], None] | None = None, log: Callable[[str], None] | None = print, *, \
resume: CheckpointDict | None = None, checkpoint_every: float = 60.0, interrupts: Interrupts | None = None, \
executor: SerialExecutor | LocalExecutor | DaskExecutor | None = None) -> dict[str, Any]

    Run the paper reproduction of *scene* into the open RunFolder *folder*.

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
    interrupts : triclast.interrupts.Interrupts, optional
        Stop requests (SIGINT, SIGTERM) honoured after the pass under way,
        once its checkpoint is written.
    executor : optional
        Where the further seeds of ``options.seeds`` run (an executor of
        :mod:`triclast.ensemble.executors`; default: this process).

    Returns
    -------
    dict
        The summary written to summary.json.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> scene = Scene(nx=2, ny=2, iterations=2, passes=2, seed=1)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "paper", command="paper") as rf:
    ...         s = reproduce(scene, rf, PaperOptions(fig4=False, figures=False), log=None)
    ...     written = {p.name for p in rf.path.iterdir()}
    >>> s["final"]["passes"], {"compression.csv", "state_final.json", "summary.json"} <= written
    (2, True)
    """
    check_scene(scene)
    opt = options or PaperOptions()
    # figure 4's study is a simulation of its own: on a second core it runs while the other stages do
    # (started first, before matplotlib's import)
    stages = resume["stages"] if resume is not None else {}
    background = fig4_study.Background.start(scene, opt) if opt.fig4 and opt.parallel and "fig4" not in stages else None
    try:
        return _reproduce(scene, folder, opt, progress, log, resume, checkpoint_every, interrupts, executor, background)
    finally:
        if background is not None:
            background.stop()


def _reproduce(scene: Scene, folder: RunFolder, opt: PaperOptions, progress: Progress | None, log: Say | None,
               resume: CheckpointDict | None, checkpoint_every: float, interrupts: Interrupts | None, executor: Executor | None,
               background: fig4_study.Background | None) -> dict[str, Any]:
    """The body of :func:`reproduce` (which starts and stops the background study around it)."""
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    with plot.style():  # the figures' print sizes and fonts, for this run only (a notebook keeps its own)
        return _stages(scene, folder, opt, progress, log, resume, checkpoint_every, interrupts, executor, background)


def _stages(scene: Scene, folder: RunFolder, opt: PaperOptions, progress: Progress | None, log: Say | None,
            resume: CheckpointDict | None, checkpoint_every: float, interrupts: Interrupts | None, executor: Executor | None,
            background: fig4_study.Background | None) -> dict[str, Any]:
    """The stages in order (:func:`reproduce`'s pseudocode), in the figures' style."""
    from triclast import plot

    say = log or (lambda *a, **k: None)
    times: dict[str, float | None] = {}
    summary: dict[str, Any] = {"scene": scene.to_dict(), "figures": {}}
    done: dict[str, Any] = dict(resume["stages"]) if resume else {}
    cp_path = folder.path / CHECKPOINT
    if resume is None:
        write_json(folder.file("scene.json"), scene.to_dict())
    else:
        folder.file("scene.json")

    # each figure's caption, for report.md; kept in the checkpoint with the stage that drew it
    # each figure's caption, for report.md; a stage keeps its figures' in the checkpoint (a resumed run skips it)
    captions: dict[str, str] = {}
    for stage in ("init", "implicit"):
        captions.update((done.get(stage) or {}).get("captions", {}))

    def fig(n: int | str, ax: matplotlib.axes.Axes, name: str, caption: str, dpi: int | None = None) -> None:
        if opt.figures:
            save_figure(folder, ax, name, f"Fig. {n}. {caption}", opt.svg, dpi, png_caption=opt.png_captions)
            summary["figures"][str(n)] = f"{name}.png"
            captions[str(n)] = caption
        else:
            import matplotlib.pyplot as plt
            from matplotlib.figure import Figure

            figure = ax.figure
            assert isinstance(figure, Figure)  # a stage's axes are on a figure of their own, never a subfigure
            plt.close(figure)

    def checkpoint(at: Simulation) -> None:
        ckpt.save(cp_path, at, command="paper", scene=scene, stages=done, options=opt.as_dict())

    def skip(stage: str, *figs: tuple[int, str]) -> bool:
        if stage not in done:
            return False
        for n, name in figs if opt.figures else ():
            summary["figures"][str(n)] = f"{name}.png"
            for f in figure_files(name, opt.svg):
                folder.file(f)
        return True

    solid = scene.build_state()
    sim = None
    if not skip("init", (1, "fig01_solid_array"), (2, "fig02_loose_sample"), (3, "fig03_directions")):
        # 1 ------------------------------------------------------------ solid
        if opt.figures:
            fig(1, figures.solid_array(solid, scene), "fig01_solid_array",
                f"Solid array of {len(solid)} triangles (pattern '{scene.pattern}'), {scene.nx} × {scene.ny} squares of side $d_0$; "
                "no voids.")

        # 2 -------------------------------------------------- initialisation
        t0 = time.perf_counter()
        prof = LayerProfile(scene.layers, scene.subsample)
        sim = scene.build_simulation(reporters=[prof], kernel=opt.kernel())
        sim.initialise(scene.iterations, progress=(lambda s: progress("init", s, None)) if progress else None)
        loose = sim.state.exact()  # the measures and files are exact whatever the kernel (an accuracy mode's own numbers)
        e_loose = measures.subsample_void_ratio(loose)
        save_state(folder.file("state_loose.json"), loose, sim.stream)

        write_atomic(folder.file("layers.csv"), prof.to_csv())
        sim.reporters.remove(prof)  # the compression does not need the layers after every iteration
        if opt.figures:
            fig(2, figures.loose_sample(loose, scene), "fig02_loose_sample",
                f"Generation of 'initial' sample: {len(loose)} triangles after {scene.iterations} iterations; "
                f"sub-sample (dashed, {float(scene.subsample[0]) * 100:g}-{float(scene.subsample[1]) * 100:g} % of $H$) "
                f"void ratio $e$ = {float(e_loose):.3f}.")
        done["init"] = {"triangles": len(loose), "subsample_void_ratio": _exact(e_loose),
                        "seconds": time.perf_counter() - t0}
        say(f"initialisation: {scene.iterations} iterations, {len(loose)} triangles, e_sub = {float(e_loose):.4f} "
            f"({done['init']['seconds']:.1f} s)")

        # 3 ------------------------------------------------------- directions
        if opt.figures:
            fig(3, plot.draw_directions(), "fig03_directions",
                "Directions in which particles may fall: D vertically, L and R at 45° to the left and the right; a triangle "
                "never rotates.")
        done["init"]["captions"] = {n: captions[n] for n in ("1", "2", "3") if n in captions}
        checkpoint(sim)
    else:
        assert resume is not None  # a finished "init" stage comes from a checkpoint
        sim = ckpt.resume_simulation(resume, scene, kernel=opt.kernel())
        folder.file("state_loose.json"), folder.file("layers.csv")
    times["initialisation"] = done["init"]["seconds"]
    n_loose = done["init"]["triangles"]
    e_loose = Fraction(done["init"]["subsample_void_ratio"])

    # 4 -------------------------------------------------------- layer study
    if "fig4" in done:
        fig4 = done["fig4"]  # None when the study was switched off
        if fig4:
            folder.file("fig04_periods.csv")
            times["fig4_study"] = fig4["seconds"]
    elif not opt.fig4:
        fig4 = done["fig4"] = None
    elif background is not None and not background.finished():
        fig4 = None  # the second process is still on it: taken after the other figures, so that this one does not wait
        times["fig4_study"] = None  # its place in the timings is kept
    else:
        fig4 = done["fig4"] = fig4_study.study(scene, opt, solid, fig, folder, progress, say, background)
        times["fig4_study"] = fig4["seconds"]
        checkpoint(sim)

    if not skip("implicit", (5, "fig05_weibull"), (6, "fig06_implicit_fractal"), (7, "fig07_implicit_compression")):
        done["implicit"] = implicit_voids.stage(scene, opt, plot, fig, folder, progress, say)
        done["implicit"]["captions"] = {n: captions[n] for n in ("5", "6", "7") if n in captions}
        checkpoint(sim)
    else:
        for name in implicit_voids.FILES:
            folder.file(name)
    implicit = done["implicit"]
    times["implicit"] = implicit["seconds"]

    # 8-11 ------------------------------------------------------ compression
    fracture = sim.effect("fracture")
    if fracture is None:
        sim.add(scene.build_effects(["fracture"])[0])
        fracture = sim.effect("fracture")
    assert fracture is not None  # the scene's, or added just above
    reps = compression_reporters(scene, done.get("reporters"))
    sim.reporters.extend(reporter_list(reps))
    keep: dict[int, str] = {}
    k1193 = PAPER_ITERATIONS - scene.iterations
    if k1193 > 0:
        keep[k1193] = ITERATION_STATE
    if opt.snapshots:
        keep.update({k: f"snapshots/pass_{k:05d}.json" for k in opt.snapshots if k not in keep})
    if keep:
        sim.reporters.append(_Snapshots(folder, keep, name=keep.__getitem__))
        for k, name in keep.items():
            if k <= fracture.passes and (folder.path / name).exists():
                folder.file(name)
    before = done.get("compression_seconds", 0.0)
    t0 = time.perf_counter()

    def compression_checkpoint(at: Simulation) -> None:
        done["compression_seconds"] = before + time.perf_counter() - t0
        done["reporters"] = {"flow": reps["flow"].progress(), "settlement": reps["settlement"].progress(),
                             "readings": reps["readings"].progress(), "grading": reps["grading"].progress(),
                             "fractures": reps["fractures"].progress()}
        checkpoint(at)

    sim.reporters.append(ckpt.Checkpointer(compression_checkpoint, every=checkpoint_every, interrupts=interrupts))
    if fracture.passes:
        say(f"compression: resumed at pass {fracture.passes} ({len(sim.state)} triangles, stress {fmt_g(fracture.stress, '.4g')})")
    with interrupts.deferred() if interrupts is not None else contextlib.nullcontext():
        reason = sim.compress(progress=(lambda s: progress("compress", s, fracture)) if progress else None)
    if progress:
        progress("compress-done", sim, fracture)
    times["compression"] = before + time.perf_counter() - t0
    final = sim.state.exact()
    save_state(folder.file("state_final.json"), final, sim.stream)
    tables = explicit.tables(scene, final, fracture, reps, folder, opt)
    curve = fracture.curve
    say(f"compression: {fracture.passes} passes, {fracture.level} levels, {len(final)} triangles, stopped by {reason} "
        f"({times['compression']:.1f} s)")
    e_final = measures.subsample_void_ratio(final)
    initial = sim.stream.initial_state
    assert initial is not None  # a run's own stream (a ReplayStream has none)
    fits = tables["fractal"]
    summary.update({
        "seed": scene.seed,
        "pcg64_initial": {k: str(v) for k, v in initial.items()},
        "draws": sim.stream.drawn,
        "loose": {"triangles": n_loose, "subsample_void_ratio": frac(e_loose), "float": float(e_loose)},
        "final": {
            "triangles": len(final), "passes": fracture.passes, "levels": fracture.level, "stress": fracture.stress,
            "stopped_by": reason, "subsample_void_ratio": _exact(e_final), "float": float(e_final),
            "sha256": state_hash(final), "scale_bits": final.scale, "bits_needed": final.bits_needed(),
            "float64_exact": final.float64_exact(),
            "fractal_dimension": fits["number"]["D"] if fits.get("number") else None,
            "fractal_fit_range": [fits["number"]["d_min"], fits["number"]["d_max"]] if fits.get("number") else None,
            "fractal": fits,
            "generations": sorted({t.r for t in final}),
            "coordination_computed": fracture.c_computed, "coordination_saved": fracture.c_saved,
        },
        "implicit": {k: v for k, v in implicit.items() if k not in ("shape", "seconds", "captions")},
        "fig4": fig4,
        "shape": shape_of_curve(curve),
        "implicit_shape": implicit["shape"],
        "slices": {"min": float(min(tables["slices"])), "max": float(max(tables["slices"])),
                   "full_min": float(min(tables["slices_full"])), "full_max": float(max(tables["slices_full"]))},
        "kernel": final.kernel.summary(),
    })

    # further seeds --------------------------------------------------------
    others: list[dict[str, Any]] = []
    if opt.seeds:
        compression_checkpoint(sim)  # a stop in the seeds' stage resumes here, not in the compression
        t1 = time.perf_counter()
        others = seeds_stage.run(scene, opt, folder, seed_task, executor=executor, say=say, progress=progress is not None)
        times["seeds"] = time.perf_counter() - t1

    drawing = 0.0
    if opt.figures:
        t1 = time.perf_counter()
        me = analysis.read_run(folder.path)
        everyone = [me] + others
        summary["analysis"] = analysis.analyse(scene, opt, me, everyone)
        figures.draw_all(scene, opt, fig, folder, me, everyone, summary["analysis"])
        drawing = time.perf_counter() - t1
    if "fig4" not in done:
        # left to the second process (see above), which has had the figures' time to finish
        fig4 = summary["fig4"] = done["fig4"] = fig4_study.study(scene, opt, solid, fig, folder, progress, say, background)
        times["fig4_study"] = fig4["seconds"]
    if opt.figures:
        t1 = time.perf_counter()
        me["fig4"] = analysis.read_fig4(folder.path)
        figures.draw_fig4(scene, opt, fig, me, everyone)
        times["figures"] = drawing + time.perf_counter() - t1
        # one order whichever process ran figure 4's study, and whenever its figure was drawn
        summary["figures"] = dict(sorted(summary["figures"].items(), key=lambda kv: _figure_order(kv[0])))
        summary["captions"] = {n: captions[n] for n in summary["figures"] if n in captions}
    seconds: dict[str, float] = {}
    for what, took in times.items():
        assert took is not None  # figure 4's place is filled once its study ran
        seconds[what] = round(took, 3)
    summary["seconds"] = seconds
    write_json(folder.file("summary.json"), summary)
    if opt.figures:
        write_atomic(folder.file("report.md"), report(scene, opt, summary, docs=docs_folder(folder.path)))
    cp_path.unlink(missing_ok=True)  # complete: state_final.json and the data files hold everything
    return summary


def seed_task(task: Task, root: str | Path) -> Row:
    """Run one seed's paper data into ``root/tasks/<name>/``; returns its ensemble row (never raises but for Ctrl-C).

    Parameters
    ----------
    task : triclast.ensemble.tasks.Task
        The seed's task (:func:`triclast.paper.seeds.tasks_for`): its scene, seed and paper options.
    root : str or pathlib.Path
        The seeds' ensemble folder.

    Returns
    -------
    Row
        ``status`` ``"complete"`` with the run's final numbers, or ``"failed"`` with the error and its traceback.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.paper.seeds import tasks_for
    >>> task, = tasks_for(Scene(nx=2, ny=2, iterations=2, passes=2), PaperOptions(fig4=False, seeds=(5,)))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     row = seed_task(task, d)
    ...     wrote = (Path(d) / "tasks" / "seed0005" / "summary.json").exists()
    >>> row["status"], row["seed"], row["passes"], wrote
    ('complete', 5, 2, True)
    """
    folder = Path(root) / "tasks" / task.name
    row: Row = {"task": task.name, "seed": task.seed}
    t0 = time.perf_counter()
    try:
        opt = PaperOptions.from_dict(json.loads(task.options)["paper"])
        with RunFolder(folder, force=True, command="paper seed", info={"task": task.name, "key": task.key},
                       argv=["paper", "--seed", str(task.seed)]) as rf:
            s = reproduce(task.scene(), rf, opt, log=None)
            f = s["final"]
            row.update(status="complete", triangles=f["triangles"], passes=f["passes"], levels=f["levels"],
                       stress=f["stress"], stop=f["stopped_by"], void_ratio_initial=s["loose"]["float"],
                       void_ratio=f["float"], fractal_dimension=f["fractal_dimension"], generations=max(f["generations"]),
                       sha256=f["sha256"], seconds=round(time.perf_counter() - t0, 3))
            s.update({"key": task.key, "row": row})
            write_json(rf.file("summary.json"), s)
    except Exception as exc:  # a failed seed is a row, not the end of the run
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
    return row
