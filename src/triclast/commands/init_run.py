"""The run of ``triclast init`` (:mod:`triclast.commands.init` parses and starts it): the iterations and their files."""

from __future__ import annotations

import contextlib
import sys
import time
from typing import Any, cast

from triclast import checkpoint as ckpt
from triclast import measures, sample_pictures
from triclast.checkpoint import Stopped, StopWhenAsked
from triclast.commands.common import (
    check_size,
    kernel_from_args,
    open_resume,
    progress_bar,
    scene_from_args,
)
from triclast.errors import SceneError
from triclast.interrupts import Interrupts
from triclast.io import save_state, state_hash, write_atomic, write_json
from triclast.reporters import LayerProfile
from triclast.runfolder import RunFolder
from triclast.simulation import Reporter


def fmt_fraction(f):
    return None if f is None else f"{f.numerator}/{f.denominator}"


#: the header of tape.csv
TAPE_HEAD = "index,b,u,purpose,subject,outcome"


def tape_line(row):
    """One draw of the tape as a line of tape.csv."""
    idx, b, purpose, subject = row[:4]
    outcome = row[4] if len(row) > 4 else ""
    return f"{idx},{b},{b * 2.0**-53!r},{purpose},{'' if subject is None else subject},{'' if outcome is None else outcome}"


def write_tape(path, tape):
    write_atomic(path, "\n".join([TAPE_HEAD, *map(tape_line, tape)]) + "\n")


class Journals(Reporter):
    """The layer profile and the tape written to the run folder as they grow (:class:`triclast.checkpoint.Journal`).

    After every iteration the new rows of the profile (and the new draws of
    the tape) are appended to ``layers.csv.part`` (``tape.csv.part``); a
    stop then writes a checkpoint that names how far they go instead of
    holding them, so it takes as long after a million iterations as after
    ten; and the rows written are let go, so the run's memory does not grow
    with its history either.  A completed run renames them to layers.csv
    and tape.csv, the bytes :meth:`LayerProfile.to_csv` and
    :func:`write_tape` would write.
    """

    needs = ()

    def __init__(self, folder, prof, stream=None, at=None):
        self.folder, self.prof, self.stream = folder, prof, stream
        if at is None:
            self.layers = ckpt.Journal.create(folder.file("layers.csv.part"), prof.csv_head() + "\n")
            self.tape = None if stream is None else ckpt.Journal.create(folder.file("tape.csv.part"), TAPE_HEAD + "\n")
        else:
            # what the stop left as layers.csv (tape.csv) is the journal itself, linked: not to be changed by appending
            names = [("layers.csv", True), ("tape.csv", stream is not None)]
            for name, used in names:
                if used:
                    ckpt.Journal.detach_snapshot(folder.path / f"{name}.part", folder.path / name)
            self.layers = ckpt.Journal.reopen(folder.file("layers.csv.part"), at["layers.csv"])
            self.tape = None if stream is None else ckpt.Journal.reopen(folder.file("tape.csv.part"), at["tape.csv"])
        self.catch_up()

    def catch_up(self):
        # what is written is let go: the run's memory, like its checkpoint, does not grow with its history
        if self.prof.rows:
            self.layers.write("\n".join(self.prof.csv_lines()) + "\n")
            self.prof.rows.clear()
        if self.tape is not None and self.stream.tape:
            # every draw of a finished iteration has its outcome (the engine appends it when it decides)
            self.tape.write("\n".join(map(tape_line, self.stream.tape)) + "\n")
            self.stream.tape.clear()

    def on_start(self, sim):
        self.catch_up()

    def on_iteration(self, sim):
        self.catch_up()

    def positions(self):
        """How far each journal goes: what the checkpoint records (everything so far flushed)."""
        self.catch_up()
        out = {"layers.csv": self.layers.position()}
        if self.tape is not None:
            out["tape.csv"] = self.tape.position()
        return out

    def keep(self):
        """layers.csv (and tape.csv) as they stand, at a stop: links to the journals, whatever the run's length."""
        self.catch_up()
        self.layers.snapshot(self.folder.file("layers.csv"))
        if self.tape is not None:
            self.tape.snapshot(self.folder.file("tape.csv"))

    def close(self):
        self.layers.close()
        if self.tape is not None:
            self.tape.close()

    def finish(self):
        self.catch_up()
        self.layers.finish(self.folder.finished("layers.csv.part", "layers.csv"))
        if self.tape is not None:
            self.tape.finish(self.folder.finished("tape.csv.part", "tape.csv"))


def painter(scene, svg=False):
    """The run's two pictures, drawn beside it (:class:`triclast.sample_pictures.Painter`)."""
    return sample_pictures.Painter(scene.build_state(), sample_pictures.file_formats(svg))


#: options a resumed run takes from its checkpoint: only where to, and how loudly, may be given again
_MAY_BE_GIVEN = ("out", "resume", "quiet", "command", "argv", "accuracy_eps_flag")


def run(args, early=None):
    """``triclast init`` of the parsed *args*: every option validated, then the run.

    *early*, the painter :mod:`triclast.commands.init` started before the
    engine was imported (without its solid array), is handed figure 1's
    state once every option is valid; whatever stops the run, the
    caller's context ends it.
    """
    if args.resume:
        return _resume(args)
    scene = scene_from_args(args, fracture=False)
    kernel = kernel_from_args(args)
    check_size(scene, args, kernel)
    if not args.no_pictures:
        from triclast.scene import float64_problem

        why = float64_problem(scene)
        if why:
            # said now, not after the run when fig01 is drawn
            raise SceneError(f"{why}: the pictures cannot draw it; run with --no-pictures (the engine holds it exactly)")
    options = {"accuracy": args.accuracy, "accuracy_eps": args.accuracy_eps, "step": args.step, "tape": bool(args.tape),
               "svg": bool(args.svg), "no_pictures": bool(args.no_pictures)}
    if early is not None:
        early.begin(scene.build_state())  # every option is valid: figure 1 is drawn while the engine starts
    prof = LayerProfile(scene.layers, scene.subsample)
    # the scene's simulation, its geometry in the accuracy mode asked for (exact by default)
    sim = scene.build_simulation(tape=options["tape"], reporters=[prof], kernel=kernel)
    folder = RunFolder(args.out, force=args.force, command="init", info={"seed": scene.seed}, argv=getattr(args, "argv", None))
    return _run(args, folder, scene, kernel, options, sim, prof, before=0.0, early=early)


def _resume(args):
    """``--resume``: go on from the checkpoint an interrupted ``triclast init`` left in --out."""
    from argparse import Namespace

    from triclast.scene import Scene

    fixed = [k for k in vars(args) if k not in _MAY_BE_GIVEN]
    folder, cp = open_resume(args, "init", fixed, "the run was stopped inside an iteration, before any checkpoint")
    path = folder.path / ckpt.FILE
    opts, stages = cp["options"], cp["stages"]
    try:
        scene = Scene.from_dict(cp["scene"])
        options = {k: opts[k] for k in ("accuracy", "accuracy_eps", "step", "tape", "svg", "no_pictures")}
        kernel = kernel_from_args(Namespace(accuracy=options["accuracy"], accuracy_eps=options["accuracy_eps"],
                                            step=options["step"]))
        prof = LayerProfile(scene.layers, scene.subsample)
        before = float(cast(float, stages["seconds"]))
        at = stages.get("journals")
        tape: list[list[object]] | None = [] if options["tape"] else None
        if at is None:
            # a checkpoint of an earlier triclast holds the rows themselves: they start the journals again
            prof.restore(cast("list[list[Any]]", stages["layers"]))
            if options["tape"]:
                tape = stages.get("tape")  # rows as the stream wrote them (the body's hash matched)
                if not isinstance(tape, list):
                    raise ValueError("no tape")
        elif not isinstance(at, dict) or "layers.csv" not in at or (options["tape"] and "tape.csv" not in at):
            raise ValueError("the journals' positions are missing")
        if at is None and len(prof.rows) != cp["iteration"] + 1:
            raise ValueError(f"{len(prof.rows)} profile rows for {cp['iteration']} iterations")
    except (KeyError, TypeError, ValueError) as exc:
        raise SceneError(f"{path}: not a checkpoint this command can continue ({exc}); start the run again with --force") from None
    sim = ckpt.resume_simulation(cp, scene, reporters=[prof], kernel=kernel)
    if tape is not None:
        sim.stream.tape = tape
    # the journals, checked against the checkpoint (and cut back to it) before the run goes on
    journals = Journals(folder, prof, sim.stream if options["tape"] else None, at)
    folder.info["seed"] = scene.seed
    return _run(args, folder, scene, kernel, options, sim, prof, before=before, journals=journals)


def _run(args, folder, scene, kernel, options, sim, prof, before, journals=None, early=None):
    """The iterations still to run, then the files (a fresh run's or a resumed one's, whose *journals* are open).

    *early*: the painter started before the engine's import (its caller's context ends it); else one starts here.
    """
    sim_tape = options["tape"]
    pictures: contextlib.AbstractContextManager[sample_pictures.Painter | None]
    if options["no_pictures"]:
        pictures = contextlib.nullcontext(None)
    elif early is not None:
        pictures = contextlib.nullcontext(early)
    else:
        # forked (when it can be) before the progress bar's thread exists: it imports matplotlib and draws figure 1
        # while the iterations run
        pictures = painter(scene, svg=options["svg"])
    bar = progress_bar(scene.iterations, "init", args.quiet)
    if bar and sim.iteration:
        bar.update(sim.iteration)
    with folder, pictures as paint:
        if folder.resume:
            folder.file("scene.json")  # written when the run started
        else:
            write_json(folder.file("scene.json"), scene.to_dict())
        t0 = time.perf_counter()
        # the profile and the tape go to the folder as they grow: a stop writes what is new, not the run's history
        if journals is None:
            journals = Journals(folder, prof, sim.stream if sim_tape else None)
        sim.reporters.insert(sim.reporters.index(prof) + 1, journals)

        def keep(done):
            # the state after *done* whole iterations
            save_state(folder.file("state.json"), sim.state.exact(), sim.stream)
            folder.info["iterations_done"] = done

        try:
            # a signal stops the run between two iterations, so the state saved is whole
            with Interrupts() as stops, stops.deferred():
                sim.reporters.append(StopWhenAsked(stops))
                sim.initialise(scene.iterations - sim.iteration, progress=(lambda s: bar.update(1)) if bar else None)
        except Stopped:
            keep(sim.iteration)
            stages = {"journals": journals.positions(), "seconds": before + time.perf_counter() - t0}
            journals.keep()
            ckpt.save(folder.path / ckpt.FILE, sim, command="init", scene=scene, stages=stages, options=options)
            journals.close()
            folder.info["stopped"] = (f"interrupted after iteration {sim.iteration} of {scene.iterations}: "
                                      f"state.json and layers.csv hold the sample after {sim.iteration} iterations; "
                                      f"continue with: triclast init --out {args.out} --resume")
            print(f"triclast: {folder.path / ckpt.FILE} holds the run so far; continue it with: "
                  f"triclast init --out {args.out} --resume", file=sys.stderr)
            raise
        except KeyboardInterrupt:
            # stopped inside an iteration: that state is no sample of the model; nothing is kept
            journals.close()
            folder.info["iterations_done"] = sim.iteration
            kept = ("; the checkpoint of an earlier interruption is kept for --resume"
                    if (folder.path / ckpt.FILE).exists() else "")
            folder.info["stopped"] = (f"interrupted inside iteration {sim.iteration + 1} of {scene.iterations}; "
                                      f"no state was saved (it would be caught half-way through the iteration){kept}")
            raise
        finally:
            if bar:
                bar.close()
        st = sim.state.exact()
        if paint is not None:
            paint.send(st)  # figure 2 is drawn while the files below are written
        keep(sim.iteration)
        journals.finish()
        seconds = before + time.perf_counter() - t0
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
            "accuracy": options["accuracy"],
            "kernel": kernel.summary(),
        })
        if paint is not None:
            for name, data in paint.files():
                write_atomic(folder.file(name), data)
            folder.child_versions.update(paint.versions)
        # complete: state.json and the files above hold everything
        (folder.path / ckpt.FILE).unlink(missing_ok=True)
    if not args.quiet:
        shown = "undefined (no triangle in it)" if e is None else f"{float(e):.4f}"
        done = "resumed; " if folder.resume else ""
        print(f"{args.out}: {done}{len(st)} triangles after {sim.iteration} iterations, sub-sample void ratio {shown} "
              f"({seconds:.2f} s)")
        if kernel.name != "exact":
            from triclast.accuracy import describe_kernel

            print(f"geometry: {describe_kernel(kernel.summary())}")
    return 0
