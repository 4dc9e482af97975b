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

PassSummary = TypedDict("PassSummary", {
    "pass": int, "level": int, "stress": float | None, "n": int, "fractures": int, "triangles": int,
    "level_complete": bool, "first": bool, "coordination": NotRequired[dict[int, int]],
})
PassSummary.__doc__ = """The summary of one pass (:meth:`Ramp.end_pass`), a :class:`typing.TypedDict`.

Attributes
----------
pass, level : int
    The pass's number (from 1) and its level's (from 0).
stress : float or None
    The stress it ran at; None only for a first pass over no triangle
    (:func:`~triclast.effects.weibull.decide`).
n, triangles : int
    Triangles present at its start and after it.
fractures : int
    Triangles it fractured.
level_complete, first : bool
    Whether it completed its level (R18), whether it was a compression's first (R17).
coordination : dict of int to int
    {C: count} of R15, only when a reporter needs it.

Examples
--------
>>> summary, _ = Ramp(2.0).end_pass(2.0, 100, [0, 0], 102)
>>> summary["pass"], summary["fractures"], summary["level_complete"]
(1, 2, False)
"""

class LevelMeasure(TypedDict, total=False):
    """What a measure adds to a completed level's point (a :class:`typing.TypedDict`).

    Attributes
    ----------
    void_ratio : Fraction, float or None
        The void ratio: an exact Fraction for the explicit model, None for an
        empty sub-sample; a float for the implicit one.
    de : float
        The implicit model's void ratio change.

    Examples
    --------
    >>> m: LevelMeasure = {"void_ratio": Fraction(1, 2)}
    >>> Ramp(2.0).end_pass(2.0, 100, [], 100, measure=lambda s, by: m)[1]["void_ratio"]
    Fraction(1, 2)
    """

    void_ratio: Fraction | float | None
    de: float


LevelPoint = TypedDict("LevelPoint", {
    "level": int, "pass": int, "stress": float,
    "void_ratio": NotRequired[Fraction | float | None], "de": NotRequired[float],
    "triangles": int, "fractures": int, "by_generation": dict[int, int], "passes": int,
})
LevelPoint.__doc__ = """A point of the compression curve: one completed level (:meth:`Ramp.end_pass`), a :class:`typing.TypedDict`.

Attributes
----------
level, pass : int
    The level and the pass that completed it.
stress : float
    The level's stress.
void_ratio : Fraction, float or None
    What the measure gave (:class:`LevelMeasure`), when there is one.
de : float
    The implicit model's void ratio change, when there is one.
triangles : int
    Triangles present after the pass.
fractures, passes : int
    The level's fractures and passes.
by_generation : dict of int to int
    The level's fractures by generation.

Examples
--------
>>> _, point = Ramp(2.0).end_pass(2.0, 102, [1], 103)
>>> point["level"], point["stress"], point["by_generation"]
(0, 2.0, {1: 1})
"""

#: ``measure(stress, by_generation)``: the extra fields of a completed level's point
Measure = Callable[[float, dict[int, int]], LevelMeasure]


class RampDict(TypedDict):
    """What :meth:`Ramp.to_dict` writes (JSON-ready) and :meth:`Ramp.from_dict` reads (a :class:`typing.TypedDict`).

    Attributes
    ----------
    stress : float or None
        The stress of the next pass.
    passes, level, fractures : int
        Passes done, the current level, fractures so far.
    level_passes, level_fractures : int
        Passes and fractures of the current level so far.
    level_by_generation : list of [int, int]
        The current level's fractures by generation, ``[r, count]`` pairs.
    curve : list of dict
        The completed levels' points, :func:`encode_point` of each.

    Examples
    --------
    >>> d: RampDict = Ramp(2.0).to_dict()
    >>> d["stress"], d["passes"], d["curve"]
    (2.0, 0, [])
    """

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
        #: the completed levels' points (R18), in order: the compression curve
        self.curve: list[LevelPoint] = []
        self._reset()

    def _reset(self) -> None:
        self.level_passes = 0
        self.level_fractures = 0
        self.level_by_generation: dict[int, int] = {}

    def end_pass(self, stress: float | None, n: int, generations: Sequence[int], triangles: int, first: bool = False,
                 measure: Measure | None = None) -> tuple[PassSummary, LevelPoint | None]:
        """Book a finished pass; returns (summary, point or None).

        A level is complete when fewer than 2 % of the triangles fractured
        (``50 B < n``, R18): its point is recorded and the stress multiplied by 1.01.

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
        first : bool
            Whether the pass is a compression's first (R17), as the summary records.
        measure : callable, optional
            ``measure(stress, by_generation)`` -> dict of extra fields of
            a completed level's point (e.g. the void ratio).

        Returns
        -------
        summary : PassSummary
            The pass's summary.
        point : LevelPoint or None
            The compression curve's point when the pass completes a level.

        Examples
        --------
        >>> rp = Ramp(2.0)
        >>> summary, point = rp.end_pass(2.0, 102, [1], 103, measure=lambda s, by: {"void_ratio": Fraction(1, 2)})
        >>> summary["level_complete"], point["void_ratio"], point["by_generation"], rp.stress == 2.0 * 1.01
        (True, Fraction(1, 2), {1: 1}, True)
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

        Returns
        -------
        RampDict
            What :meth:`from_dict` reads back.

        Examples
        --------
        >>> rp = Ramp(2.0); _ = rp.end_pass(2.0, 102, [1], 103)
        >>> d = rp.to_dict(); d["level"], d["curve"][0]["by_generation"]
        (1, {'pairs': [[1, 1]]})
        >>> Ramp.from_dict(d).to_dict() == d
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
        """The ramp :meth:`to_dict` wrote.

        Parameters
        ----------
        d : RampDict
            What :meth:`to_dict` wrote (read back from a checkpoint).

        Returns
        -------
        Ramp
            A ramp in the same progress.

        Raises
        ------
        KeyError, TypeError, ValueError
            A malformed *d* (a key missing, a count no non-negative integer).

        Examples
        --------
        >>> rp = Ramp(2.0); _ = rp.end_pass(2.0, 102, [1], 103)
        >>> back = Ramp.from_dict(rp.to_dict())
        >>> back.level, back.stress == rp.stress, back.curve == rp.curve
        (1, True, True)
        """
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

        Parameters
        ----------
        n : int
            Triangles present.
        max_passes : int, optional
            Stop once this many passes are done.
        max_stress : float, optional
            Stop when the next pass's stress would exceed it.
        max_triangles : int, optional
            Stop at this many triangles.

        Returns
        -------
        {"passes", "stress", "triangles", "empty"} or None
            ``"passes"`` (max_passes passes done), ``"stress"`` (the stress of
            the next pass would exceed max_stress), ``"triangles"`` (at least
            max_triangles triangles), ``"empty"`` (nothing left to fracture).

        Examples
        --------
        >>> rp = Ramp(2.0)
        >>> rp.stop_reason(10), rp.stop_reason(0), rp.stop_reason(10, max_passes=0)
        (None, 'empty', 'passes')
        >>> rp.stop_reason(10, max_stress=1.5), rp.stop_reason(10, max_triangles=10)
        ('stress', 'triangles')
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
    """A compression-curve point (or pass summary) as JSON: Fractions 'num/den', {int: int} as pairs.

    Parameters
    ----------
    p : mapping of str to object
        The point.

    Returns
    -------
    dict of str to object
        The same keys; a Fraction as ``{"fraction": "num/den"}``, a dict as ``{"pairs": [[k, v], ...]}``.

    Examples
    --------
    >>> encode_point({"level": 0, "void_ratio": Fraction(1, 3), "by_generation": {0: 2, 1: 1}})
    {'level': 0, 'void_ratio': {'fraction': '1/3'}, 'by_generation': {'pairs': [[0, 2], [1, 1]]}}
    """
    out: dict[str, object] = {}
    for k, v in p.items():
        if isinstance(v, Fraction):
            v = {"fraction": f"{v.numerator}/{v.denominator}"}
        elif isinstance(v, dict):
            v = {"pairs": [[a, b] for a, b in v.items()]}
        out[k] = v
    return out


def decode_point(p: Mapping[str, object]) -> dict[str, object]:
    """The inverse of :func:`encode_point`.

    Parameters
    ----------
    p : mapping of str to object
        A point as :func:`encode_point` wrote it.

    Returns
    -------
    dict of str to object
        The point, its Fractions and {int: int} dicts restored.

    Examples
    --------
    >>> p = {"level": 0, "void_ratio": Fraction(1, 3), "by_generation": {0: 2, 1: 1}}
    >>> decode_point(encode_point(p)) == p
    True
    """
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
    """Check the stop rules; returns them (*max_stress* as a float).

    Parameters
    ----------
    max_passes : int or None
        A non-negative integer.
    max_stress : float, Fraction or None
        A positive number.
    max_triangles : int or None
        A positive integer.

    Returns
    -------
    (int or None, float or None, int or None)
        The three rules.

    Raises
    ------
    triclast.errors.SceneError
        A rule out of its range, naming it.

    Examples
    --------
    >>> validate_stops(10, Fraction(3, 2), None)
    (10, 1.5, None)
    >>> validate_stops(-1, None, None)
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: max_passes must be a non-negative integer or None, got -1
    """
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
