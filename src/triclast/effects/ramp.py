"""The stress ramp (R18): levels, the 2 % rule, the compression curve, the stop rules.

Shared by the explicit model (:mod:`triclast.effects.fracture`) and the
implicit one (:mod:`triclast.implicit`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from fractions import Fraction
from typing import NotRequired, TypedDict, cast

from triclast.errors import SceneError

__all__ = ["Ramp", "encode_point", "decode_point", "validate_stops", "PassSummary", "LevelMeasure", "LevelPoint",
           "RampDict", "Measure"]

#: the summary of one pass (:meth:`Ramp.end_pass`); ``coordination`` ({C: count}) only when a reporter needs it;
#: the stress is None only for a first pass over no triangle (:func:`~triclast.effects.weibull.decide`)
PassSummary = TypedDict("PassSummary", {
    "pass": int, "level": int, "stress": float | None, "n": int, "fractures": int, "triangles": int,
    "level_complete": bool, "first": bool, "coordination": NotRequired[dict[int, int]],
})

class LevelMeasure(TypedDict, total=False):
    """What a measure adds to a completed level's point.

    The void ratio (an exact Fraction for the explicit model, None for an
    empty sub-sample; a float for the implicit one) and the implicit
    model's ``de``.
    """

    void_ratio: Fraction | float | None
    de: float


#: a point of the compression curve: one completed level (:meth:`Ramp.end_pass`)
LevelPoint = TypedDict("LevelPoint", {
    "level": int, "pass": int, "stress": float,
    "void_ratio": NotRequired[Fraction | float | None], "de": NotRequired[float],
    "triangles": int, "fractures": int, "by_generation": dict[int, int], "passes": int,
})

#: ``measure(stress, by_generation)``: the extra fields of a completed level's point
Measure = Callable[[float, dict[int, int]], LevelMeasure]


class RampDict(TypedDict):
    """What :meth:`Ramp.to_dict` writes (JSON-ready) and :meth:`Ramp.from_dict` reads."""

    stress: float | None
    passes: int
    level: int
    fractures: int
    level_passes: int
    level_fractures: int
    level_by_generation: list[list[int]]
    curve: list[dict[str, object]]


class Ramp:
    """Levels of the stress ramp (R18), shared by the explicit and implicit models.

    A level is complete after a pass in which ``50 B < n`` (fewer than 2 %
    of the n triangles present at the pass start fractured); its point of
    the compression curve is recorded and the stress is multiplied by 1.01
    (one float64 multiplication).

    Parameters
    ----------
    stress : float or None
        None until the first pass of a compression fixes it (R17).

    Examples
    --------
    >>> rp = Ramp(2.0)
    >>> rp.end_pass(2.0, 100, [0, 0], 102)[0]["level_complete"]     # 50 * 2 == 100: not < 100
    False
    >>> summary, point = rp.end_pass(2.0, 102, [1], 103)
    >>> point["fractures"], point["by_generation"], point["passes"], rp.stress == 2.0 * 1.01
    (3, {0: 2, 1: 1}, 2, True)
    """

    def __init__(self, stress: float | None = None) -> None:
        self.stress = stress
        self.passes = 0
        self.level = 0
        self.fractures = 0
        self.curve: list[LevelPoint] = []
        self._reset()

    def _reset(self) -> None:
        self.level_passes = 0
        self.level_fractures = 0
        self.level_by_generation: dict[int, int] = {}

    def end_pass(self, stress: float | None, n: int, generations: Sequence[int], triangles: int, first: bool = False,
                 measure: Measure | None = None) -> tuple[PassSummary, LevelPoint | None]:
        """Book a finished pass; returns (summary, point or None).

        Parameters
        ----------
        stress : float or None
            The stress the pass ran at (None: a first pass over no triangle).
        n : int
            Triangles present at the start of the pass.
        generations : sequence of int
            The generation of each triangle that fractured.
        triangles : int
            Triangles present after the pass.
        measure : callable, optional
            ``measure(stress, by_generation)`` -> dict of extra fields of
            a completed level's point (e.g. the void ratio).
        """
        b = len(generations)
        self.passes += 1
        self.level_passes += 1
        self.level_fractures += b
        self.fractures += b
        by = self.level_by_generation
        for r in generations:
            by[r] = by.get(r, 0) + 1
        complete = 50 * b < n
        summary: PassSummary = {
            "pass": self.passes,
            "level": self.level,
            "stress": stress,
            "n": n,
            "fractures": b,
            "triangles": triangles,
            "level_complete": complete,
            "first": first,
        }
        point: LevelPoint | None = None
        if complete:
            # a pass that completes a level had triangles (50 B < n), so its stress is set
            assert stress is not None
            by_gen = dict(sorted(by.items()))
            # the measure's fields come between the stress and the counts (the order of the point's keys)
            extra: LevelMeasure = measure(stress, by_gen) if measure is not None else {}
            point = {
                "level": self.level, "pass": self.passes, "stress": stress,
                **extra,
                "triangles": triangles,
                "fractures": self.level_fractures,
                "by_generation": by_gen,
                "passes": self.level_passes,
            }
            self.curve.append(point)
            self.level += 1
            self._reset()
            self.stress = stress * 1.01
        else:
            self.stress = stress
        return summary, point

    def to_dict(self) -> RampDict:
        """The ramp's progress as JSON-ready data (exact: Fractions as 'num/den', floats round-trip).

        >>> rp = Ramp(2.0); _ = rp.end_pass(2.0, 102, [1], 103)
        >>> Ramp.from_dict(rp.to_dict()).to_dict() == rp.to_dict()
        True
        """
        return {
            "stress": self.stress,
            "passes": self.passes,
            "level": self.level,
            "fractures": self.fractures,
            "level_passes": self.level_passes,
            "level_fractures": self.level_fractures,
            "level_by_generation": [[r, c] for r, c in sorted(self.level_by_generation.items())],
            "curve": [encode_point(p) for p in self.curve],
        }

    @classmethod
    def from_dict(cls, d: RampDict) -> Ramp:
        """The ramp :meth:`to_dict` wrote (``KeyError``/``TypeError``/``ValueError`` on a malformed one)."""
        stress = d["stress"]
        rp = cls(None if stress is None else float(stress))
        for k in ("passes", "level", "fractures", "level_passes", "level_fractures"):
            v = d[k]
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"ramp {k} must be a non-negative integer, got {v!r}")
            setattr(rp, k, v)
        rp.level_by_generation = {int(r): int(c) for r, c in d["level_by_generation"]}
        # a checkpoint's curve is what to_dict wrote of LevelPoints (the file's hash vouches for it)
        rp.curve = [cast(LevelPoint, decode_point(p)) for p in d["curve"]]
        return rp

    def stop_reason(self, n: int, max_passes: int | None = None, max_stress: float | None = None,
                    max_triangles: int | None = None) -> str | None:
        """Why a run must stop before its next pass, or None.

        ``"passes"`` (max_passes passes done), ``"stress"`` (the stress of
        the next pass would exceed max_stress), ``"triangles"`` (at least
        max_triangles triangles), ``"empty"`` (nothing left to fracture).
        """
        if n == 0:
            return "empty"
        if max_passes is not None and self.passes >= max_passes:
            return "passes"
        if max_stress is not None and self.stress is not None and self.stress > max_stress:
            return "stress"
        if max_triangles is not None and n >= max_triangles:
            return "triangles"
        return None


def encode_point(p: Mapping[str, object]) -> dict[str, object]:
    """A compression-curve point (or pass summary) as JSON: Fractions 'num/den', {int: int} as pairs."""
    out: dict[str, object] = {}
    for k, v in p.items():
        if isinstance(v, Fraction):
            v = {"fraction": f"{v.numerator}/{v.denominator}"}
        elif isinstance(v, dict):
            v = {"pairs": [[a, b] for a, b in v.items()]}
        out[k] = v
    return out


def decode_point(p: Mapping[str, object]) -> dict[str, object]:
    """The inverse of :func:`encode_point`."""
    out: dict[str, object] = {}
    for k, v in p.items():
        if isinstance(v, dict) and set(v) == {"fraction"}:
            v = Fraction(v["fraction"])
        elif isinstance(v, dict) and set(v) == {"pairs"}:
            v = {int(a): int(b) for a, b in v["pairs"]}
        out[k] = v
    return out


def validate_stops(max_passes: int | None, max_stress: float | Fraction | None,
                   max_triangles: int | None) -> tuple[int | None, float | None, int | None]:
    """Check the stop rules (SceneError on a bad one); returns them."""
    if max_passes is not None and (isinstance(max_passes, bool) or not isinstance(max_passes, int) or max_passes < 0):
        raise SceneError(f"max_passes must be a non-negative integer or None, got {max_passes!r}")
    if max_stress is not None:
        if isinstance(max_stress, bool) or not isinstance(max_stress, (int, float, Fraction)) or not float(max_stress) > 0:
            raise SceneError(f"max_stress must be a positive number or None, got {max_stress!r}")
        max_stress = float(max_stress)
    if max_triangles is not None and (
        isinstance(max_triangles, bool) or not isinstance(max_triangles, int) or max_triangles < 1
    ):
        raise SceneError(f"max_triangles must be a positive integer or None, got {max_triangles!r}")
    return max_passes, max_stress, max_triangles
