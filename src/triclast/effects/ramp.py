"""The stress ramp (R18): levels, the 2 % rule, the compression curve, the stop rules.

Shared by the explicit model (:mod:`triclast.effects.fracture`) and the
implicit one (:mod:`triclast.implicit`).
"""

from __future__ import annotations

from fractions import Fraction

from triclast.errors import SceneError

__all__ = ["Ramp", "encode_point", "decode_point", "validate_stops"]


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

    def __init__(self, stress=None):
        self.stress = stress
        self.passes = 0
        self.level = 0
        self.fractures = 0
        self.curve = []
        self._reset()

    def _reset(self):
        self.level_passes = 0
        self.level_fractures = 0
        self.level_by_generation = {}

    def end_pass(self, stress, n, generations, triangles, first=False, measure=None):
        """Book a finished pass; returns (summary, point or None).

        Parameters
        ----------
        stress : float
            The stress the pass ran at.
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
        summary = {
            "pass": self.passes,
            "level": self.level,
            "stress": stress,
            "n": n,
            "fractures": b,
            "triangles": triangles,
            "level_complete": complete,
            "first": first,
        }
        point = None
        if complete:
            by_gen = dict(sorted(by.items()))
            point = {"level": self.level, "pass": self.passes, "stress": stress}
            if measure is not None:
                point.update(measure(stress, by_gen))
            point.update(
                {
                    "triangles": triangles,
                    "fractures": self.level_fractures,
                    "by_generation": by_gen,
                    "passes": self.level_passes,
                }
            )
            self.curve.append(point)
            self.level += 1
            self._reset()
            self.stress = stress * 1.01
        else:
            self.stress = stress
        return summary, point

    def to_dict(self):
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
    def from_dict(cls, d):
        """The ramp :meth:`to_dict` wrote (``KeyError``/``TypeError``/``ValueError`` on a malformed one)."""
        stress = d["stress"]
        rp = cls(None if stress is None else float(stress))
        for k in ("passes", "level", "fractures", "level_passes", "level_fractures"):
            v = d[k]
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"ramp {k} must be a non-negative integer, got {v!r}")
            setattr(rp, k, v)
        rp.level_by_generation = {int(r): int(c) for r, c in d["level_by_generation"]}
        rp.curve = [decode_point(p) for p in d["curve"]]
        return rp

    def stop_reason(self, n, max_passes=None, max_stress=None, max_triangles=None):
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


def encode_point(p):
    """A compression-curve point (or pass summary) as JSON: Fractions 'num/den', {int: int} as pairs."""
    out = {}
    for k, v in p.items():
        if isinstance(v, Fraction):
            v = {"fraction": f"{v.numerator}/{v.denominator}"}
        elif isinstance(v, dict):
            v = {"pairs": [[a, b] for a, b in v.items()]}
        out[k] = v
    return out


def decode_point(p):
    """The inverse of :func:`encode_point`."""
    out = {}
    for k, v in p.items():
        if isinstance(v, dict) and set(v) == {"fraction"}:
            v = Fraction(v["fraction"])
        elif isinstance(v, dict) and set(v) == {"pairs"}:
            v = {int(a): int(b) for a, b in v["pairs"]}
        out[k] = v
    return out


def validate_stops(max_passes, max_stress, max_triangles):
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
