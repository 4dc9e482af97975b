"""``triclast init``: make a loose sample (R12) and write its files."""

from __future__ import annotations

import time

from triclast import measures
from triclast.checkpoint import Interrupts, Stopped, StopWhenAsked
from triclast.commands.common import (
    add_accuracy_options,
    add_scene_options,
    check_size,
    kernel_from_args,
    progress_bar,
    scene_from_args,
)
from triclast.io import save_state, state_hash, write_atomic, write_json
from triclast.reporters import LayerProfile
from triclast.runfolder import RunFolder

HELP = "make a loose sample: removal, falling and replenishment (R12)"


def add_parser(sub):
    p = sub.add_parser("init", help=HELP, description=HELP)
    add_scene_options(p)
    p.add_argument("--out", required=True, help="output folder (created; must be empty unless --force)")
    p.add_argument("--force", action="store_true", help="write into a non-empty output folder")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--tape", action="store_true", help="record every random draw with its purpose (tape.csv)")
    p.add_argument("--svg", action="store_true", help="also write the pictures as SVG")
    p.add_argument("--no-pictures", action="store_true",
                   help="write no pictures (fig01, fig02): matplotlib is then never imported, which saves most of a short run's time")
    add_accuracy_options(p)
    return p


def fmt_fraction(f):
    return None if f is None else f"{f.numerator}/{f.denominator}"


def write_tape(path, tape):
    lines = ["index,b,u,purpose,subject,outcome"]
    for row in tape:
        idx, b, purpose, subject = row[:4]
        outcome = row[4] if len(row) > 4 else ""
        lines.append(f"{idx},{b},{b * 2.0**-53!r},{purpose},{'' if subject is None else subject},{'' if outcome is None else outcome}")
    write_atomic(path, "\n".join(lines) + "\n")


def pictures(folder, solid, state, svg=False):
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    exts = ["png", "svg"] if svg else ["png"]
    for ext in exts:
        ax = plot.draw_sample(solid, color_by=None, title="Solid array")
        plot.save(ax, folder.file(f"fig01_solid_array.{ext}"), caption=f"Fig. 1 - Solid array of {len(solid)} triangles.")
        ax = plot.draw_sample(state, color_by=None, title="Loose sample")
        plot.save(ax, folder.file(f"fig02_loose_sample.{ext}"),
                  caption=f"Fig. 2 - Generation of 'initial' sample ({len(state)} triangles).")


def run(args):
    scene = scene_from_args(args, fracture=False)
    kernel = kernel_from_args(args)
    check_size(scene, args, kernel)
    sim_tape = bool(args.tape)
    prof = LayerProfile(scene.layers, scene.subsample)
    # the scene's simulation, its geometry in the accuracy mode asked for (exact by default)
    sim = scene.build_simulation(tape=sim_tape, reporters=[prof], kernel=kernel)
    solid = scene.build_state() if not args.no_pictures else None
    bar = progress_bar(scene.iterations, "init", args.quiet)
    with RunFolder(args.out, force=args.force, command="init", info={"seed": scene.seed},
                   argv=getattr(args, "argv", None)) as folder:
        write_json(folder.file("scene.json"), scene.to_dict())
        t0 = time.perf_counter()

        def keep(done):
            # the state and the profile after *done* whole iterations
            save_state(folder.file("state.json"), sim.state.exact(), sim.stream)
            if prof.rows:
                write_atomic(folder.file("layers.csv"), prof.to_csv())
            if sim_tape:
                write_tape(folder.file("tape.csv"), sim.stream.tape)
            folder.info["iterations_done"] = done

        try:
            # a signal stops the run between two iterations, so the state saved is whole
            with Interrupts() as stops, stops.deferred():
                sim.reporters.append(StopWhenAsked(stops))
                sim.initialise(scene.iterations, progress=(lambda s: bar.update(1)) if bar else None)
        except Stopped:
            keep(sim.iteration)
            folder.info["stopped"] = (f"interrupted after iteration {sim.iteration} of {scene.iterations}: "
                                      f"state.json and layers.csv hold the sample after {sim.iteration} iterations")
            raise
        except KeyboardInterrupt:
            # stopped inside an iteration: that state is no sample of the model; nothing is kept
            folder.info["iterations_done"] = sim.iteration
            folder.info["stopped"] = (f"interrupted inside iteration {sim.iteration + 1} of {scene.iterations}; "
                                      "no state was saved (it would be caught half-way through the iteration)")
            raise
        finally:
            if bar:
                bar.close()
        keep(sim.iteration)
        seconds = time.perf_counter() - t0
        st = sim.state.exact()
        e = measures.subsample_void_ratio(st)
        write_json(folder.file("summary.json"), {
            "iterations": sim.iteration,
            "triangles": len(st),
            "subsample": [fmt_fraction(v) for v in scene.subsample],
            "subsample_void_ratio": fmt_fraction(e),
            "subsample_void_ratio_float": None if e is None else float(e),
            "subsample_porosity": fmt_fraction(measures.porosity(st, measures.subsample(st))),
            "draws": sim.stream.drawn,
            "pcg64_initial": {k: str(v) for k, v in sim.stream.initial_state.items()},
            "scale_bits": st.scale,
            "float64_exact": st.float64_exact(),
            "sha256": state_hash(st),
            "seconds": round(seconds, 3),
            "accuracy": args.accuracy,
            "kernel": kernel.summary(),
        })
        if not args.no_pictures:
            pictures(folder, solid, st, svg=args.svg)
    if not args.quiet:
        shown = "undefined (no triangle in it)" if e is None else f"{float(e):.4f}"
        print(f"{args.out}: {len(st)} triangles after {sim.iteration} iterations, sub-sample void ratio {shown} ({seconds:.2f} s)")
        if kernel.name != "exact":
            from triclast.accuracy import describe_kernel

            print(f"geometry: {describe_kernel(kernel.summary())}")
    return 0
