"""What the paper reproduction runs besides the scene, and what the paper says of each figure."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from triclast.checkpoint import FILE as CHECKPOINT
from triclast.kernel.protocol import Kernel

__all__ = ["PaperOptions", "PAPER", "CHECKPOINT", "PAPER_ITERATIONS", "PAPER_TRIANGLES"]

#: the paper's figure 8: "the sample after 1193 iterations", "containing 2083 triangles"
PAPER_ITERATIONS = 1193
PAPER_TRIANGLES = 2083

#: what the paper says of each figure (quoted or closely paraphrased from the seed text)
PAPER: dict[int, str] = {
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
    """PaperOptions(fig4: bool = True, fig4_iterations: int = 10000, fig4_period: int = 1000, implicit_passes: int | None = None, \
implicit_triangles: int | None = None, K: float = 0.0003, e0: float = 0.8, snapshots: tuple[int, ...] = (), svg: bool = False, \
extra: dict[str, Any] = {}, figures: bool = True, seeds: tuple[int, ...] = (), parallel: bool = True, \
accuracy: dict[str, Any] = {})

    What :func:`~triclast.paper.reproduce` runs besides the scene itself.
    """

    fig4: bool = True
    fig4_iterations: int = 10000
    fig4_period: int = 1000
    implicit_passes: int | None = None
    implicit_triangles: int | None = None
    K: float = 0.0003
    e0: float = 0.8
    snapshots: tuple[int, ...] = ()
    svg: bool = False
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
        """The geometry kernel of the run (:mod:`triclast.kernel.modes`); None for the exact default."""
        if not self.accuracy:
            return None
        from triclast.kernel.modes import make_kernel

        return make_kernel(**self.accuracy)

    def __post_init__(self) -> None:
        self.validate()

    def validate(self, passes: int | None = None) -> None:
        """SceneError naming the option that is wrong (before any work starts); *passes*: the scene's stop rule.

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
        d = dataclasses.asdict(self)
        d["snapshots"] = list(self.snapshots)
        d["seeds"] = list(self.seeds)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> PaperOptions:
        d = dict(d)
        d["snapshots"] = tuple(d.get("snapshots", ()))
        d["seeds"] = tuple(d.get("seeds", ()))
        return cls(**d)
