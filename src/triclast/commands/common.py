"""Options shared by several subcommands."""

from __future__ import annotations

import sys

from fractions import Fraction

from triclast.errors import SceneError
from triclast.kernel.modes import MODES, make_kernel
from triclast.scene import load_scene

__all__ = ["add_scene_options", "scene_from_args", "progress_bar", "add_accuracy_options", "kernel_from_args"]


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
    )
    over.update(extra)
    return load_scene(args.scene, **over)


def progress_bar(total, desc, quiet=False, unit="it"):
    """A tqdm bar on a terminal; None (no output) when quiet or not a terminal."""
    if quiet or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, dynamic_ncols=True, leave=True)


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
    g.add_argument("--step", type=str, default=None, help="step h of --accuracy stepping, e.g. 1/64 (default 1/16)")


def kernel_from_args(args):
    """The kernel selected by :func:`add_accuracy_options`."""
    h = None
    if getattr(args, "step", None) is not None:
        try:
            h = float(Fraction(args.step))
        except (ValueError, ZeroDivisionError):
            raise SceneError(f"--step must be a number such as 1/64, got {args.step!r}") from None
    try:
        return make_kernel(args.accuracy, eps=args.accuracy_eps, h=h)
    except ValueError as exc:
        raise SceneError(str(exc)) from None
