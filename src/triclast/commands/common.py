"""Options shared by several subcommands.

Building a parser imports nothing of the engine (the choices come from
:mod:`triclast.choices`): ``triclast init`` parses its options before
numpy and the kernel are loaded, to start its picture painter first.
"""

from __future__ import annotations

from fractions import Fraction

from triclast.choices import MODES, STRESS_RULES
from triclast.errors import SceneError

__all__ = ["add_scene_options", "scene_from_args", "progress_bar", "add_accuracy_options", "kernel_from_args",
           "add_size_option", "add_stress_option", "check_size", "open_resume", "MIN_STEP", "MAX_EPS"]

#: the smallest --step of --accuracy stepping: a fall of one unit takes 1/h tests per candidate
MIN_STEP = 2.0**-16
#: the largest --eps of --accuracy float-eps: a tolerance near a leg lets triangles pass through each other
MAX_EPS = 2.0**-10


def _seed(text):
    try:
        v = int(text, 10)
    except ValueError:
        raise SceneError(f"--seed must be a non-negative integer, got {text!r}") from None
    return v


def add_scene_options(p, iterations_default=None):
    g = p.add_argument_group("scene")
    g.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml", help="scene file (TOML); defaults otherwise")
    g.add_argument("--seed", type=str, default=None, help="seed of the PCG64 stream (default 0)")
    g.add_argument("--iterations", type=str, default=None, help="initialisation iterations (default 1000)")
    g.add_argument("--nx", type=str, default=None, help="solid array width in squares (default 10, >= 2)")
    g.add_argument("--ny", type=str, default=None, help="solid array height in squares (default 10, >= 1)")
    g.add_argument("--pattern", choices=["/", "\\"], default=None, help='split pattern of the squares (default "/")')
    add_size_option(g)


def add_stress_option(p, what="the compression"):
    """``--stress fair-share|load-paths``: the stress rule of R21 (over the scene file's ``[fracture] stress``)."""
    p.add_argument("--stress", choices=STRESS_RULES, default=None,
                   help=f"what a triangle feels in {what} (R21): the macroscopic stress (fair-share, the default) or "
                        "the load it carries down the load paths over its width (load-paths, docs/model.md R22-R27)")


def add_size_option(p):
    """``--no-size-limit``: run sizes beyond :data:`triclast.scene.LIMITS` (and tiny steps) anyway."""
    p.add_argument("--no-size-limit", action="store_true",
                   help="run a sample (or --step, --eps) beyond what this machine does in reasonable time")


def check_size(scene, args, kernel=None):
    """SceneError naming the limit when *scene* (or *kernel*'s setting) is too big, unless --no-size-limit."""
    from triclast.scene import size_problem

    if getattr(args, "no_size_limit", False):
        return
    why = size_problem(scene)
    if why is None and kernel is not None:
        h = getattr(kernel, "h", None)
        eps = getattr(kernel, "eps", None) if kernel.name == "float-eps" else None
        if h is not None and h < MIN_STEP:
            why = f"--step {h:g} takes {1 / h:.3g} tests per unit of fall; the smallest step is 1/{int(1 / MIN_STEP)}"
        elif eps is not None and eps > MAX_EPS:
            flag = getattr(args, "accuracy_eps_flag", "--eps")
            why = (f"{flag} {eps:g} is a tolerance close to a triangle's size (it lets triangles pass through each other); "
                   f"the largest is {MAX_EPS:g}")
    if why:
        raise SceneError(f"{why}; pass --no-size-limit to run it anyway")

def _intarg(name, text):
    if text is None:
        return None
    try:
        return int(text, 10)
    except ValueError:
        raise SceneError(f"--{name} must be an integer, got {text!r}") from None


def scene_from_args(args, **extra):
    """The scene of a file (or defaults) with the command-line overrides applied and validated."""
    over = dict(
        seed=_intarg("seed", args.seed),
        iterations=_intarg("iterations", args.iterations),
        nx=_intarg("nx", args.nx),
        ny=_intarg("ny", args.ny),
        pattern=args.pattern,
        stress=getattr(args, "stress", None),
    )
    over.update(extra)
    from triclast.scene import load_scene

    return load_scene(args.scene, **over)


def progress_bar(total, desc, quiet=False, unit="it"):
    """A tqdm bar on a terminal, a line every few seconds in a log (:mod:`triclast.progress`); None when quiet."""
    from triclast.progress import bar_for

    return bar_for(total, desc, quiet, unit=unit)


def add_accuracy_options(p, eps_flag="--eps"):
    """Add ``--accuracy MODE``, the float-eps tolerance (``--eps``, or *eps_flag*) and ``--step`` to a parser.

    A command whose ``--eps`` already means something else (``paper``: the
    contact tolerance of R15) names the float-eps tolerance otherwise.
    """
    g = p.add_argument_group("accuracy")
    g.add_argument("--accuracy", choices=MODES, default="exact",
                   help="geometry kernel: exact (default), rational (slow reference), float-eps, stepping, "
                        "shapely (Shapely/GEOS geometry certified against exact: the same results), "
                        "shapely-float (Shapely/GEOS in plain float64)")
    g.add_argument(eps_flag, dest="accuracy_eps", metavar="EPS", type=float, default=None,
                   help="tolerance of --accuracy float-eps (default 1e-9)")
    p.set_defaults(accuracy_eps_flag=eps_flag)
    g.add_argument("--step", type=str, default=None, help="step h of --accuracy stepping, e.g. 1/64 (default 1/16)")


def kernel_from_args(args):
    """The kernel selected by :func:`add_accuracy_options`; --eps and --step only with the mode they set."""
    flag = getattr(args, "accuracy_eps_flag", "--eps")
    if args.accuracy_eps is not None and args.accuracy != "float-eps":
        raise SceneError(f"{flag} sets the tolerance of --accuracy float-eps, not of --accuracy {args.accuracy}; "
                         f"drop {flag} or add --accuracy float-eps")
    if args.step is not None and args.accuracy != "stepping":
        raise SceneError(f"--step sets the step of --accuracy stepping, not of --accuracy {args.accuracy}; "
                         "drop --step or add --accuracy stepping")
    h = None
    if getattr(args, "step", None) is not None:
        try:
            h = float(Fraction(args.step))
        except (ValueError, ZeroDivisionError, OverflowError):
            raise SceneError(f"--step must be a number such as 1/64, got {args.step!r}") from None
    try:
        from triclast.kernel.modes import make_kernel

        return make_kernel(args.accuracy, eps=args.accuracy_eps, h=h)
    except ValueError as exc:
        raise SceneError(str(exc)) from None


def open_resume(args, command, fixed, missing):
    """The run folder and the checkpoint ``COMMAND --out DIR --resume`` goes on from, every check made before any work.

    *fixed*: the options (argparse names) a resumed run takes from its
    checkpoint; giving one is refused.  *missing*: why a folder may hold
    no checkpoint, for that error.
    """
    from triclast import checkpoint as ckpt
    from triclast.cli import build_parser
    from triclast.io import read_json
    from triclast.runfolder import RunFolder

    defaults = build_parser(command)[0].parse_args([command, "--out", args.out])
    given = [k for k in fixed if getattr(args, k) != getattr(defaults, k)]
    if given:
        flag = given[0] if given[0] == "scene" else "--" + given[0].replace("_", "-")
        raise SceneError(f"--resume continues {args.out} with the scene and options it started with; drop {flag}")
    folder = RunFolder(args.out, command=command, resume=True, argv=getattr(args, "argv", None))
    path = folder.path / ckpt.FILE
    if not path.exists():
        raise SceneError(f"{folder.path} holds no {ckpt.FILE} ({missing}); start it again with the same command and --force")
    cp = ckpt.load(path)
    if cp["scene"] != read_json(folder.path / "scene.json", "scene file"):
        raise SceneError(f"{path}: the checkpoint's scene is not the run folder's scene.json; start the run again with --force")
    if cp["command"] != command:
        raise SceneError(f"{path} is the checkpoint of a '{cp['command']}' run, not of '{command}'")
    return folder, cp
