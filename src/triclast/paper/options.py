"""What the paper reproduction runs besides the scene, and what the paper says of each figure."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from triclast.checkpoint import FILE as CHECKPOINT
from triclast.kernel.protocol import Kernel

__all__ = ["PaperOptions", "PAPER", "CHECKPOINT", "PAPER_ITERATIONS", "PAPER_TRIANGLES", "ITERATION_STATE"]

#: the paper's figure 8: "the sample after 1193 iterations"
PAPER_ITERATIONS = 1193
#: the paper's figure 8: "Sample containing 2083 triangles."
PAPER_TRIANGLES = 2083
#: the state after the pass that makes 1193 iterations under the reading "initialisation + passes"
ITERATION_STATE = f"state_iteration{PAPER_ITERATIONS}.json"

#: what the paper says of each figure, quoted from its text (its captions in brackets)
PAPER: dict[int, str] = {
    1: '"As a first step, a solid array of 200 triangles containing no voids is created (e.g. Fig. 1)"',
    2: '"Particles are next removed, one at a time, opening up voids within the sample. [...] Whenever a sufficient amount '
       'of space becomes available at the top of the sample, a fresh block of 20 triangles is introduced and allowed to '
       'fall [...] until a region has been formed within the sample in which the density of the triangles might acceptably '
       'be described as "loose" (e.g. Fig. 2)."',
    3: '"Triangles are not allowed to rotate and are permitted to fall in only three directions: vertically, or downwards '
       'at an angle of 45 degrees (Fig. 3)."',
    4: '"Fig. 4 shows the porosity of the 20 layers averaged out over periods of 1000 iterations within an initialisation '
       'period of 10,000 iterations. [...] An initialisation period of 1,000 iterations was found to be sufficient [...] In '
       'general, the porosity in the sub-sample rises rapidly to a reasonably stable level long before this."',
    5: '"m, the Weibull modulus, is a measure of the variability in the strength of the material [...] and σ_0 is the value '
       'of stress at which approximately 37% of the samples survive (Fig. 5)."',
    6: '"McDowell, Bolton and Robertson did not explicitly represent voids in the model. Fig. 6 shows the fractal geometry '
       'of the broken fragments after a significant increase in stress." (caption: "Fractal geometry for explicit voids.")',
    7: '"Fig. 7 shows a simulated compression curve generated using this approach." (caption: "Compression curve using the '
       'work equation.")',
    8: '"Fig. 8 shows the sample after 1193 iterations" (caption: "Sample containing 2083 triangles.")',
    9: '"The form of this curve differs from the curve generated using the work equation. During the first stages of '
       'fracturing the sample has undergone significant compression, corresponding to the fall in the first part of the '
       'compression curve. However, larger triangles with relatively large survival probabilities then begin to form a '
       'stable structure through which the smaller particles are unable to fall. Although fracturing continues to occur, '
       'the tendency is for the smaller particles to continue crushing and the curve begins to level out."',
    10: '"The grading curve of the sub-sample, is shown in Fig. 10." (axis: "percentage equal or smaller than by numbers")',
    11: '"Fig. 11 shows the porosity within 20 vertical slices through the entire sample space. This shows the values '
        'within the chosen sub-sample to be reasonably consistent."',
}


@dataclass
class PaperOptions:
    """PaperOptions(fig4: bool = True, fig4_iterations: int = 10000, fig4_period: int = 1000, implicit_passes: int | None = None, \
implicit_triangles: int | None = None, K: float = 0.0003, e0: float = 0.8, snapshots: tuple[int, ...] = (), svg: bool = False, \
png_captions: bool = False, extra: dict[str, Any] = {}, figures: bool = True, seeds: tuple[int, ...] = (), parallel: bool = True, \
accuracy: dict[str, Any] = {})

    What :func:`~triclast.paper.reproduce` runs besides the scene itself.

    Parameters
    ----------
    fig4 : bool
        Run figure 4's study (a long initialisation, the layers' porosity averaged over periods).
    fig4_iterations : int
        The study's initialisation length (the paper's 10,000).
    fig4_period : int
        The period its porosities are averaged over (the paper's 1000).
    implicit_passes, implicit_triangles : int or None
        The implicit-voids model's stop rule (R19, figures 6 and 7); None: the scene's.
    K : float
        The work equation's constant of figure 7 (R19).
    e0 : float
        The implicit model's initial void ratio.
    snapshots : tuple of int
        Passes after which the compressed sample is drawn.
    svg : bool
        Also write every figure as SVG.
    png_captions : bool
        Burn each figure's caption into its PNG.
    extra : dict
        Further settings recorded with the run.
    figures : bool
        Draw the figures and write report.md.
    seeds : tuple of int
        Further seeds whose runs give figures 4, 9, 10 and 11 their bands.
    parallel : bool
        Run figure 4's study in a second process.
    accuracy : dict
        The accuracy mode (:func:`triclast.kernel.modes.make_kernel`'s keywords); empty: exact.

    Examples
    --------
    >>> opt = PaperOptions(fig4=False, seeds=(3, 4))
    >>> PaperOptions.from_dict(opt.as_dict()) == opt, opt.kernel() is None
    (True, True)
    """

    fig4: bool = True
    fig4_iterations: int = 10000
    fig4_period: int = 1000
    implicit_passes: int | None = None
    implicit_triangles: int | None = None
    K: float = 0.0003
    e0: float = 0.8
    snapshots: tuple[int, ...] = ()
    #: also write every figure as SVG (PDF and a 300 dpi PNG are always written)
    svg: bool = False
    #: burn each figure's caption into its PNG (pictures that must stand alone; report.md holds every caption)
    png_captions: bool = False
    extra: dict[str, Any] = field(default_factory=dict)
    #: draw the figures and write report.md (False: the data files only, as a seed of ``--seeds`` does)
    figures: bool = True
    #: further seeds whose runs give figures 4, 9, 10 and 11 their bands (``--seeds A:B``: A+1 ... B-1)
    seeds: tuple[int, ...] = ()
    #: run figure 4's study in a second process, beside the other stages (when there is a second CPU)
    parallel: bool = True
    #: the accuracy mode's keyword arguments for :func:`triclast.kernel.modes.make_kernel` (empty: exact)
    accuracy: dict[str, Any] = field(default_factory=dict)

    def kernel(self) -> Kernel | None:
        """The geometry kernel of the run (:mod:`triclast.kernel.modes`); None for the exact default.

        Returns
        -------
        triclast.kernel.protocol.Kernel or None
            :func:`triclast.kernel.modes.make_kernel` of :attr:`accuracy`; None when it is empty.

        Examples
        --------
        >>> PaperOptions().kernel() is None
        True
        >>> type(PaperOptions(accuracy={"mode": "shapely"}).kernel()).__name__
        'ShapelyKernel'
        """
        if not self.accuracy:
            return None
        from triclast.kernel.modes import make_kernel

        return make_kernel(**self.accuracy)

    def __post_init__(self) -> None:
        self.validate()

    def validate(self, passes: int | None = None) -> None:
        """SceneError naming the option that is wrong (before any work starts); *passes*: the scene's stop rule.

        Parameters
        ----------
        passes : int or None
            The scene's last pass (a snapshot after it is an error); None: not known.

        Returns
        -------
        None

        Raises
        ------
        triclast.errors.SceneError
            An option is out of range; the message names it as its command-line option.

        Examples
        --------
        >>> PaperOptions(e0=-3)
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: --e0 must be a finite void ratio >= 0, got -3
        >>> PaperOptions(snapshots=(5, 999)).validate(passes=50)
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: --snapshots 999 is after the last pass (--passes 50)
        """
        from triclast.errors import SceneError

        def number(name: str, v: object, ok: Callable[[float], bool], what: str) -> None:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not ok(v):
                raise SceneError(f"--{name} must be {what}, got {v!r}")

        number("K", self.K, lambda v: v > 0, "a finite number > 0")
        number("e0", self.e0, lambda v: v >= 0, "a finite void ratio >= 0")
        for name, v, lo in (("fig4-iterations", self.fig4_iterations, 1), ("fig4-period", self.fig4_period, 1)):
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise SceneError(f"--{name} must be an integer >= {lo}, got {v!r}")
        if self.fig4 and self.fig4_iterations < self.fig4_period:
            raise SceneError("--fig4-period must be no longer than --fig4-iterations")
        for name in ("implicit_passes", "implicit_triangles"):
            v = getattr(self, name)
            if v is not None and (isinstance(v, bool) or not isinstance(v, int) or v < 0):
                raise SceneError(f"{name} must be a non-negative integer or None, got {v!r}")
        for k in self.snapshots:
            if isinstance(k, bool) or not isinstance(k, int) or k < 1:
                raise SceneError(f"--snapshots must be pass numbers >= 1, got {k!r}")
            if passes is not None and k > passes:
                raise SceneError(f"--snapshots {k} is after the last pass (--passes {passes})")
        if len(set(self.snapshots)) != len(self.snapshots):
            raise SceneError("--snapshots names a pass twice")

    def as_dict(self) -> dict[str, Any]:
        """The options as JSON values (summary.json, the checkpoint).

        Returns
        -------
        dict
            Every field by name, the tuples as lists.

        Examples
        --------
        >>> PaperOptions(snapshots=(5,)).as_dict()["snapshots"]
        [5]
        """
        d = dataclasses.asdict(self)
        d["snapshots"] = list(self.snapshots)
        d["seeds"] = list(self.seeds)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> PaperOptions:
        """The options :meth:`as_dict` wrote, validated.

        Parameters
        ----------
        d : mapping
            Fields by name (those left out take their defaults).

        Returns
        -------
        PaperOptions
            The options.

        Examples
        --------
        >>> PaperOptions.from_dict({"fig4": False, "snapshots": [2, 4]}).snapshots
        (2, 4)
        """
        d = dict(d)
        d["snapshots"] = tuple(d.get("snapshots", ()))
        d["seeds"] = tuple(d.get("seeds", ()))
        return cls(**d)
