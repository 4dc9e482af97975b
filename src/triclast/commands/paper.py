"""``triclast paper``: reproduce the paper's figures 1-11 and write report.md."""

from __future__ import annotations

import math
import sys
import time
from typing import TYPE_CHECKING, Literal, Never

from triclast.commands.common import (
    add_accuracy_options,
    add_scene_options,
    add_stress_option,
    check_size,
    kernel_from_args,
    open_resume,
    progress_bar,
    scene_from_args,
)
from triclast.errors import SceneError
from triclast.interrupts import Interrupts
from triclast.progress import Lines
from triclast.runfolder import RunFolder

if TYPE_CHECKING:
    from tqdm import tqdm

HELP = "reproduce the paper: figures 1-11 and report.md from the default scene"

#: the paper's figure 8 is "after 1193 iterations", "containing 2083 triangles"
PAPER_PASSES = 1193
PAPER_TRIANGLES = 2083


def _num(name, text, kind=float):
    if text is None:
        return None
    try:
        v = kind(text) if kind is not int else int(text, 10)
    except (ValueError, OverflowError):
        raise SceneError(f"--{name} must be {'an integer' if kind is int else 'a number'}, got {text!r}") from None
    if kind is float and not math.isfinite(v):
        raise SceneError(f"--{name} must be a finite number, got {text!r}")
    return v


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
    add_stress_option(g)
    g = p.add_argument_group("figures")
    g.add_argument("--no-fig4", action="store_true", help="skip figure 4's long initialisation study")
    g.add_argument("--fig4-iterations", default="10000", help="length of figure 4's study (default 10000)")
    g.add_argument("--fig4-period", default="1000", help="averaging period of figure 4 (default 1000)")
    g.add_argument("--K", default=None, help="work-equation constant of the implicit model (default 0.0003)")
    g.add_argument("--e0", default=None, help="initial void ratio of the implicit model (default 0.8)")
    g.add_argument("--snapshots", default="", help="comma-separated passes after which to save the state (snapshots/)")
    g.add_argument("--svg", action="store_true", help="also write SVG pictures (PDF and 300 dpi PNG are always written)")
    g.add_argument("--png-captions", action="store_true",
                   help="burn each figure's caption into its PNG, for pictures that must stand alone "
                        "(report.md holds every caption beside its figure)")
    g.add_argument("--serial", action="store_true",
                   help="run figure 4's study in this process (by default it runs in a second one, beside the other stages, "
                        "when there is a second CPU; the results are the same)")
    g = p.add_argument_group("seeds")
    g.add_argument("--seeds", default=None, metavar="A:B",
                   help="run seeds A to B-1 (seed A in --out, the others' data in --out/seeds/): figures 4, 9, 10 and 11 "
                        "get the median and 5-95 %% band over the seeds, report.md the spread")
    g.add_argument("--jobs", default=None, help="local worker processes for --seeds (default 1: this process)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the --seeds on a Dask cluster (tcp://host:8786, or local[:N])")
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
_FROM_CHECKPOINT = ("scene", "seed", "iterations", "nx", "ny", "pattern", "m", "a", "s0", "eps", "passes", "stress",
                    "max_triangles", "max_stress", "no_fig4", "fig4_iterations", "fig4_period", "K", "e0",
                    "snapshots", "svg", "png_captions", "force", "seeds", "accuracy", "accuracy_eps", "step")


def _executor(args):
    """Where the further seeds run: --scheduler (Dask), --jobs N local processes, or this process."""
    from triclast import ensemble as ens
    from triclast.commands.ensemble import jobs_from_args

    jobs = jobs_from_args(args)
    if args.scheduler:
        return ens.make_executor(jobs, args.scheduler)
    return ens.make_executor(jobs or 1)


def _resume(args, every, progress, log):
    from triclast.paper import CHECKPOINT, PaperOptions, reproduce
    from triclast.scene import Scene

    folder, cp = open_resume(args, "paper", _FROM_CHECKPOINT, "the run stopped before its initialisation ended")
    try:
        scene = Scene.from_dict(cp["scene"])
        opts = PaperOptions.from_dict(cp["options"])
        opts.parallel = not args.serial  # how to run, not what: a resumed run may choose again
    except (TypeError, ValueError) as exc:
        raise SceneError(f"{folder.path / CHECKPOINT}: bad options ({exc})") from None
    if not opts.seeds and (args.jobs is not None or args.scheduler is not None):
        raise SceneError(f"--jobs and --scheduler run the further seeds of --seeds A:B, and {args.out} was started without "
                         "--seeds; drop them")
    executor = _executor(args)
    with folder, Interrupts() as stops:
        reproduce(scene, folder, opts, progress=progress(scene, opts), log=log, resume=cp,
                  checkpoint_every=every, interrupts=stops, executor=executor)


def _hint(out):
    from pathlib import Path

    from triclast.paper import CHECKPOINT

    if (Path(out) / CHECKPOINT).exists():
        print(f"triclast: {Path(out) / CHECKPOINT} holds the run so far; continue it with: "
              f"triclast paper --out {out} --resume", file=sys.stderr)


class StopRuleBar:
    """A progress bar whose total is the stop rule nearest to ending the run, ending at 100 %.

    A compression stops at whichever of its rules holds first (R18:
    passes, a triangle count, a stress); the bar follows the rule that is
    furthest along, in its own units (triangles towards max_triangles,
    passes towards the pass cap, or per cent of the log-stress range
    towards max_stress), and :meth:`finish` fills it when the run ends.

    Examples
    --------
    >>> bar = StopRuleBar(None, passes=1193, triangles=2083)
    >>> bar.rule(passes=10, triangles=300, stress=1.0), bar.rule(passes=1000, triangles=300, stress=1.0)
    (('triangles', 300, 2083), ('passes', 1000, 1193))
    """

    def __init__(self, bar, passes=None, triangles=None, stress=None):
        self.bar = bar
        self.limits = {"passes": passes, "triangles": triangles, "stress": stress}
        self.s_first = None
        self.current = None

    def rule(self, passes, triangles, stress):
        """(rule, progress, total) of the rule furthest along."""
        best = None
        for name, lim in self.limits.items():
            if lim is None:
                continue
            if name == "passes":
                cand = (passes / lim if lim else 1.0, name, passes, lim)
            elif name == "triangles":
                cand = (triangles / lim, name, triangles, lim)
            else:
                if self.s_first is None and stress:
                    self.s_first = stress
                if not (stress and self.s_first and lim > self.s_first):
                    continue
                f = max(0.0, math.log(stress / self.s_first) / math.log(lim / self.s_first))
                cand = (f, name, round(100 * f), 100)
            if best is None or cand[0] > best[0]:
                best = cand
        if best is None:
            return ("passes", passes, None)
        return best[1:]

    def update(self, passes, triangles, stress, **postfix):
        name, n, total = self.rule(passes, triangles, stress)
        if self.bar is None:
            return
        if name != self.current:
            self.current = name
            unit = {"passes": "pass", "triangles": "tri", "stress": "%"}[name]
            self.bar.unit = unit
            if name == "stress":
                desc = f"{self.stage} (to σ/σ0 {self.limits['stress']:g})"
            else:
                desc = f"{self.stage} (to {total} {name})"
            self.bar.set_description_str(desc)
        self.bar.total = total
        self.bar.n = min(n, total) if total else n
        self.bar.set_postfix(passes=passes, triangles=triangles, stress=f"{stress:.4g}" if stress else "-", refresh=False, **postfix)
        self.bar.refresh()

    def finish(self):
        if self.bar is not None and self.bar.total:
            self.bar.n = self.bar.total
            self.bar.refresh()

    stage = "compress"


def _progress(args, bars):
    def make(scene, opts):
        if args.quiet:
            return None  # no bars, nor the further seeds' ensemble bar

        def progress(stage, obj, info):
            if stage == "compress-done":
                if bars.get("compress"):
                    bars["compress"].finish()
                if bars.get("paper"):
                    bars["paper"].set_postfix_str("the compression done; " + ("the further seeds, then the figures"
                                                                              if opts.seeds else "drawing the figures"))
                return
            bar = bars.get(stage)
            if bar is None:
                # the stages run one after the other: a new one's bar ends the bars of those before it
                for name, old in bars.items():
                    if name != "paper" and old:
                        (old.bar if isinstance(old, StopRuleBar) else old).close()
                if stage in ("compress", "implicit"):
                    tq = progress_bar(None, stage, args.quiet, unit="pass")
                    if stage == "compress":
                        bar = StopRuleBar(tq, scene.passes, scene.max_triangles, scene.max_stress)
                    else:
                        ip = opts.implicit_passes if opts.implicit_passes is not None else scene.passes
                        it = opts.implicit_triangles if opts.implicit_triangles is not None else scene.max_triangles
                        bar = StopRuleBar(tq, ip if (ip is not None or it is not None) else 200, it)
                    bar.stage = stage
                    bars[stage] = bar if tq is not None else False
                else:
                    total = {"init": scene.iterations, "fig4": opts.fig4_iterations}.get(stage)
                    bar = bars[stage] = progress_bar(total, stage, args.quiet, unit="it")
                    if bar is None:
                        bars[stage] = False
                bar = bars[stage]
            if bar is False:
                return
            if stage == "compress":
                bar.update(info.passes, len(obj.state), info.stress)
            elif stage == "implicit":
                bar.update(obj.ramp.passes, len(obj), obj.ramp.stress)
            else:
                bar.update(1)

        return progress

    return make


def run(args):
    every = _num("checkpoint-every", args.checkpoint_every)
    if not (every >= 0 and every != float("inf")):
        raise SceneError(f"--checkpoint-every must be a number of seconds >= 0, got {args.checkpoint_every!r}")
    bars: dict[str, StopRuleBar | tqdm[Never] | Lines | Literal[False]] = {}
    if not args.quiet and not sys.stderr.isatty():
        # in a log, a line every few seconds between the stages' own too (the figures, a checkpoint)
        bars["paper"] = Lines(None, "paper", unit="")
    t0 = time.perf_counter()
    log = None if args.quiet else (lambda msg: print(msg, flush=True))
    try:
        (_resume if args.resume else _start)(args, every, _progress(args, bars), log)
    except KeyboardInterrupt:
        _hint(args.out)
        raise
    finally:
        for bar in bars.values():
            if isinstance(bar, StopRuleBar):
                bar.bar.close()
            elif bar:
                bar.close()
    if log:
        done = "resumed; figures" if args.resume else "figures"
        log(f"{args.out}: {done} 1-11 and report.md written in {time.perf_counter() - t0:.1f} s")
    return 0


def _start(args, every, progress, log):
    from triclast.paper import PaperOptions, reproduce
    from triclast.paper.run import check_scene

    # every option is checked here, before the folder is touched and before any work
    extra = dict(
        m=_num("m", args.m), a=_num("a", args.a), s0=_num("s0", args.s0), eps=args.eps,
        passes=_num("passes", args.passes, int), max_triangles=_num("max-triangles", args.max_triangles, int),
        max_stress=_num("max-stress", args.max_stress), fracture=True,
    )
    seeds: list[int] = []
    if args.seeds is not None:
        from triclast import ensemble as ens

        seeds = ens.parse_seeds(args.seeds)
        if args.seed is not None and args.seed.strip() != str(seeds[0]):
            raise SceneError(f"--seed {args.seed} and --seeds {args.seeds} disagree: seed A of --seeds is the run of --out; drop --seed")
        extra["seed"] = seeds[0]
    elif args.jobs is not None or args.scheduler is not None:
        raise SceneError("--jobs and --scheduler run the further seeds of --seeds A:B; add --seeds, or drop them")
    scene = scene_from_args(args, **extra)
    check_scene(scene)
    if scene.passes is None and scene.max_triangles is None and scene.max_stress is None:
        scene = scene.replace(passes=PAPER_PASSES, max_triangles=PAPER_TRIANGLES)
    kernel = kernel_from_args(args)  # validated before anything is written
    executor = _executor(args) if seeds else None
    check_size(scene, args, kernel)  # --step and the float-eps tolerance held to init's limits too
    try:
        from triclast.ensemble.tasks import split_values

        snaps = tuple(int(x, 10) for x in split_values(args.snapshots, "--snapshots")) if args.snapshots.strip() else ()
    except SceneError:
        raise
    except ValueError:
        raise SceneError(f"--snapshots must be comma-separated pass numbers, got {args.snapshots!r}") from None
    accuracy = {} if kernel.name == "exact" else {"mode": kernel.name, **kernel.setting}
    opts = PaperOptions(fig4=not args.no_fig4, fig4_iterations=_num("fig4-iterations", args.fig4_iterations, int),
                        fig4_period=_num("fig4-period", args.fig4_period, int), snapshots=snaps, svg=args.svg,
                        png_captions=args.png_captions,
                        seeds=tuple(seeds[1:]), parallel=not args.serial, accuracy=accuracy,
                        **{k: _num(k, getattr(args, k)) for k in ("K", "e0") if getattr(args, k) is not None})
    opts.validate(passes=scene.passes)
    with RunFolder(args.out, force=args.force, command="paper", info={"seed": scene.seed},
                   argv=getattr(args, "argv", None)) as folder, Interrupts() as stops:
        reproduce(scene, folder, opts, progress=progress(scene, opts), log=log, checkpoint_every=every, interrupts=stops,
                  executor=executor)
