"""``triclast paper``: reproduce the paper's figures 1-11 and write report.md."""

from __future__ import annotations

import sys
import time

from triclast.commands.common import add_accuracy_options, add_scene_options, kernel_from_args, progress_bar, scene_from_args
from triclast.errors import SceneError
from triclast.runfolder import RunFolder

HELP = "reproduce the paper: figures 1-11 and report.md from the default scene"

#: the paper's figure 8 is "after 1193 iterations", "containing 2083 triangles"
PAPER_PASSES = 1193
PAPER_TRIANGLES = 2083


def _num(name, text, kind=float):
    if text is None:
        return None
    try:
        return kind(text)
    except ValueError:
        raise SceneError(f"--{name} must be a number, got {text!r}") from None


def add_parser(sub):
    p = sub.add_parser("paper", help=HELP, description=HELP)
    add_scene_options(p)
    g = p.add_argument_group("fracture")
    g.add_argument("--m", default=None, help="Weibull modulus")
    g.add_argument("--a", default=None, help="coordination exponent")
    g.add_argument("--s0", default=None, help="reference stress (default 1)")
    g.add_argument("--eps", default=None, help="contact tolerance of R15, exact (default 1/1000000)")
    g.add_argument("--passes", default=None, help=f"stop after this many passes (default {PAPER_PASSES})")
    g.add_argument("--max-triangles", default=None, help=f"stop at this many triangles (default {PAPER_TRIANGLES})")
    g.add_argument("--max-stress", default=None, help="stop when the stress would exceed this")
    g = p.add_argument_group("figures")
    g.add_argument("--no-fig4", action="store_true", help="skip figure 4's long initialisation study")
    g.add_argument("--fig4-iterations", default="10000", help="length of figure 4's study (default 10000)")
    g.add_argument("--fig4-period", default="1000", help="averaging period of figure 4 (default 1000)")
    g.add_argument("--K", default=None, help="work-equation constant of the implicit model (default 0.0003)")
    g.add_argument("--e0", default=None, help="initial void ratio of the implicit model (default 0.8)")
    g.add_argument("--snapshots", default="", help="comma-separated passes after which to save the state (snapshots/)")
    g.add_argument("--svg", action="store_true", help="also write SVG pictures")
    # --eps is the contact tolerance of R15 here, so float-eps's own tolerance is --accuracy-eps
    add_accuracy_options(p, eps_flag="--accuracy-eps")
    p.add_argument("--out", required=True, help="output folder (created; must be empty unless --force)")
    p.add_argument("--force", action="store_true", help="write into a non-empty output folder")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no messages")
    g = p.add_argument_group("interruption")
    g.add_argument("--resume", action="store_true",
                   help="continue the interrupted run in --out from its checkpoint.json (same scene and options)")
    g.add_argument("--checkpoint-every", default="60", metavar="SECONDS",
                   help="seconds of compression between checkpoints (default 60); Ctrl-C or SIGTERM also writes one")
    return p


#: options a resumed run takes from its checkpoint, not from the command line
_FROM_CHECKPOINT = ("scene", "seed", "iterations", "nx", "ny", "pattern", "m", "a", "s0", "eps", "passes",
                    "max_triangles", "max_stress", "no_fig4", "fig4_iterations", "fig4_period", "K", "e0",
                    "snapshots", "svg", "force", "accuracy", "accuracy_eps", "step")


def _resume(args, every, progress, log):
    from triclast import checkpoint as ckpt
    from triclast.cli import build_parser
    from triclast.paper import CHECKPOINT, PaperOptions, reproduce
    from triclast.scene import Scene

    defaults = build_parser()[0].parse_args(["paper", "--out", args.out])
    given = [k for k in _FROM_CHECKPOINT if getattr(args, k) != getattr(defaults, k)]
    if given:
        flag = given[0] if given[0] == "scene" else "--" + given[0].replace("_", "-")
        raise SceneError(f"--resume continues {args.out} with the scene and options it started with; drop {flag}")
    folder = RunFolder(args.out, command="paper", resume=True, argv=getattr(args, "argv", None))
    if not (folder.path / CHECKPOINT).exists():
        raise SceneError(f"{folder.path} holds no {CHECKPOINT} (the run stopped before its initialisation ended); "
                         "start it again with the same command and --force")
    cp = ckpt.load(folder.path / CHECKPOINT)
    if cp["command"] != "paper":
        raise SceneError(f"{folder.path / CHECKPOINT} is the checkpoint of a '{cp['command']}' run, not of 'paper'")
    try:
        scene = Scene.from_dict(cp["scene"])
        opts = PaperOptions.from_dict(cp["options"])
    except (TypeError, ValueError) as exc:
        raise SceneError(f"{folder.path / CHECKPOINT}: bad options ({exc})") from None
    with folder, ckpt.Interrupts() as stops:
        reproduce(scene, folder, opts, progress=progress(scene, opts), log=log, resume=cp,
                  checkpoint_every=every, interrupts=stops)


def _hint(out):
    from pathlib import Path

    from triclast.paper import CHECKPOINT

    if (Path(out) / CHECKPOINT).exists():
        print(f"triclast: {Path(out) / CHECKPOINT} holds the run so far; continue it with: "
              f"triclast paper --out {out} --resume", file=sys.stderr)


def _progress(args, bars):
    def make(scene, opts):
        def progress(stage, obj, info):
            bar = bars.get(stage)
            if bar is None:
                total = {"init": scene.iterations, "fig4": opts.fig4_iterations}.get(stage, scene.passes)
                bar = bars[stage] = progress_bar(total, stage, args.quiet, unit="it" if stage in ("init", "fig4") else "pass")
                if bar is None:
                    bars[stage] = False
                    return
                if stage == "compress" and info.passes:
                    bar.update(info.passes - 1)  # resumed: the passes already done
            if bar is False:
                return
            bar.update(1)
            if stage == "compress":
                bar.set_postfix(stress=f"{info.stress:.4g}" if info.stress else "-", passes=info.passes, triangles=len(obj.state))
            elif stage == "implicit":
                bar.set_postfix(stress=f"{obj.ramp.stress:.4g}", triangles=len(obj))

        return progress

    return make


def run(args):
    every = _num("checkpoint-every", args.checkpoint_every)
    if not (every >= 0 and every != float("inf")):
        raise SceneError(f"--checkpoint-every must be a number of seconds >= 0, got {args.checkpoint_every!r}")
    bars = {}
    t0 = time.perf_counter()
    log = None if args.quiet else (lambda msg: print(msg, flush=True))
    try:
        (_resume if args.resume else _start)(args, every, _progress(args, bars), log)
    except KeyboardInterrupt:
        _hint(args.out)
        raise
    finally:
        for bar in bars.values():
            if bar:
                bar.close()
    if log:
        done = "resumed; figures" if args.resume else "figures"
        log(f"{args.out}: {done} 1-11 and report.md written in {time.perf_counter() - t0:.1f} s")
    return 0


def _start(args, every, progress, log):
    from triclast import checkpoint as ckpt
    from triclast.paper import PaperOptions, reproduce

    extra = dict(
        m=_num("m", args.m), a=_num("a", args.a), s0=_num("s0", args.s0), eps=args.eps,
        passes=_num("passes", args.passes, int), max_triangles=_num("max-triangles", args.max_triangles, int),
        max_stress=_num("max-stress", args.max_stress), fracture=True,
    )
    scene = scene_from_args(args, **extra)
    if scene.passes is None and scene.max_triangles is None and scene.max_stress is None:
        scene = scene.replace(passes=PAPER_PASSES, max_triangles=PAPER_TRIANGLES)
    try:
        snaps = tuple(int(x) for x in args.snapshots.split(",") if x.strip())
    except ValueError:
        raise SceneError(f"--snapshots must be comma-separated pass numbers, got {args.snapshots!r}") from None
    fig4_it = _num("fig4-iterations", args.fig4_iterations, int)
    fig4_per = _num("fig4-period", args.fig4_period, int)
    if fig4_per <= 0 or fig4_it < fig4_per:
        raise SceneError("--fig4-period must be > 0 and no longer than --fig4-iterations")
    kernel = kernel_from_args(args)  # validated before anything is written
    accuracy = {} if kernel.name == "exact" else {"mode": kernel.name, **kernel.setting}
    opts = PaperOptions(fig4=not args.no_fig4, fig4_iterations=fig4_it, fig4_period=fig4_per, snapshots=snaps, svg=args.svg,
                        accuracy=accuracy)
    if args.K is not None:
        opts.K = _num("K", args.K)
    if args.e0 is not None:
        opts.e0 = _num("e0", args.e0)
    with RunFolder(args.out, force=args.force, command="paper", info={"seed": scene.seed},
                   argv=getattr(args, "argv", None)) as folder, ckpt.Interrupts() as stops:
        reproduce(scene, folder, opts, progress=progress(scene, opts), log=log, checkpoint_every=every, interrupts=stops)
