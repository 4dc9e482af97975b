"""The Weibull decisions of a pass: R16's failure probability, R17's first stress and draws.

The float64 formulas are written exactly as the contract writes them, so
that two engines with the same draws make the same decisions (a decision
within 1e-12 of its probability is a near-tie, which a checker reports as
such: pow, exp and log are not correctly rounded in every library).  They
are shared by the explicit model (:mod:`triclast.effects.fracture`) and the
implicit one (:mod:`triclast.implicit`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

from triclast.errors import SceneError

if TYPE_CHECKING:
    from triclast.rng import Stream

__all__ = ["effective_c", "failure_probability", "first_stress", "decide", "validate_weibull"]

_ldexp = math.ldexp
_expm1 = math.expm1
_log1p = math.log1p


def effective_c(c: int) -> int:
    """C_eff of R16: C when C >= 3, else 10 (a nearly free triangle rarely breaks).

    >>> [effective_c(c) for c in (0, 1, 2, 3, 7)]
    [10, 10, 10, 3, 7]
    """
    return c if c >= 3 else 10


def failure_probability(s: float, c: int, r: int, m: float, a: float, s0: float = 1.0) -> float:
    """Pf of R16 for a triangle of generation *r* with coordination *c* at stress *s*.

    Computed in float64 exactly as the contract writes it,
    ``x = ldexp((s / s0) ** m / (C_eff - 2) ** a, -r)`` and
    ``Pf = -expm1(-x)``.  Where a power overflows float64 the value is
    taken in logarithms instead, so a huge stress gives 1 and a zero
    stress 0, never NaN.

    Parameters
    ----------
    s : float
        Macroscopic stress (>= 0).
    c : int
        Coordination number C (R15).
    r : int
        Generation ((d / d0)**2 = 2**-r).
    m, a, s0 : float
        Weibull modulus, coordination exponent, reference stress.

    Returns
    -------
    float in [0, 1]

    Examples
    --------
    >>> failure_probability(1.0, 3, 0, 3.0, 3.0)        # x = 1
    0.6321205588285577
    >>> failure_probability(2.0, 4, 1, 3.0, 3.0) == -math.expm1(-math.ldexp(8.0 / 8.0, -1))
    True
    >>> failure_probability(0.0, 3, 0, 3.0, 3.0), failure_probability(1e300, 3, 0, 3.0, 3.0)
    (0.0, 1.0)
    """
    ce = c if c >= 3 else 10
    try:
        x = _ldexp((s / s0) ** m / (ce - 2) ** a, -r)
    except OverflowError:
        x = _x_by_logs(s, ce, r, m, a, s0)
    if x != x:  # inf / inf
        x = _x_by_logs(s, ce, r, m, a, s0)
    return -_expm1(-x)


def _x_by_logs(s: float, ce: int, r: int, m: float, a: float, s0: float) -> float:
    if s <= 0:
        return 0.0
    lx = m * math.log(s / s0) - a * math.log(ce - 2) - r * math.log(2.0)
    try:
        return math.exp(lx)
    except OverflowError:
        return math.inf


def first_stress(u: float, c: int, r: int, m: float, a: float, s0: float = 1.0) -> float:
    """The stress at which a triangle fractures with its draw *u* (R17's first pass).

    ``s = s0 * ((C_eff - 2) ** a * ldexp(-log1p(-u), r)) ** (1 / m)``: the
    inverse of :func:`failure_probability` in *s* (``u < Pf(s)`` for every
    larger stress, up to float rounding).

    Examples
    --------
    >>> s = first_stress(0.5, 4, 2, 3.0, 3.0)
    >>> round(s, 12), round(failure_probability(s, 4, 2, 3.0, 3.0), 12)
    (2.809690478858, 0.5)
    """
    ce = c if c >= 3 else 10
    try:
        # float ** float is typed Any (a negative base gives a complex); this base is >= 0
        s: float = s0 * ((ce - 2) ** a * _ldexp(-_log1p(-u), r)) ** (1 / m)
        return s
    except OverflowError:
        return math.inf


def validate_weibull(m: float | Fraction, a: float | Fraction, s0: float | Fraction) -> tuple[float, float, float]:
    """(m, a, s0) as floats, or SceneError with the reason (m > 0, a >= 0, s0 > 0, all finite)."""
    out: list[float] = []
    for name, v, low, strict in (("m", m, 0.0, True), ("a", a, 0.0, False), ("s0", s0, 0.0, True)):
        if isinstance(v, bool) or not isinstance(v, (int, float, Fraction)):
            raise SceneError(f"fracture parameter {name} must be a number, got {v!r}")
        f = float(v)
        if not math.isfinite(f) or (f <= low if strict else f < low):
            rel = ">" if strict else ">="
            raise SceneError(f"fracture parameter {name} must be finite and {rel} {low:g}, got {v!r}")
        out.append(f)
    return out[0], out[1], out[2]


# ------------------------------------------------------------------ pass R17
def decide(stream: Stream, items: Sequence[tuple[int, int, int]], stress: float | None, m: float, a: float,
           s0: float = 1.0) -> tuple[float | None, list[int]]:
    """One pass's decisions: one draw per triangle, in the order of *items* (R17).

    Parameters
    ----------
    stream : triclast.rng.Stream
        Draws ``uniform("fracture", id)`` and notes True/False on the tape,
        with what decided it (C, r and Pf, or the first pass's stress s).
    items : sequence of (id, r, C)
        Every triangle present at the start of the pass, ascending id, with
        its coordination number from the start of the pass.
    stress : float or None
        The stress of the pass; None on the first pass of a compression,
        which takes the smallest :func:`first_stress` over the triangles and
        fractures exactly that triangle (the lowest id on ties).

    Returns
    -------
    (stress, fractured)
        The stress of the pass and the ids that fracture, ascending (a
        first pass over no triangle has no stress: None).

    Examples
    --------
    The first three draws of seed 0 are 0.637, 0.270 and 0.041:

    >>> from triclast.rng import Stream

    >>> items = [(0, 0, 3), (1, 0, 4), (2, 0, 3)]
    >>> decide(Stream(0), items, None, 3.0, 3.0)      # first pass: triangle 2 at s = 0.347
    (0.347151288962625, [2])
    >>> decide(Stream(0), items, 1.2, 3.0, 3.0)       # Pf = 0.82, 0.23, 0.82
    (1.2, [0, 2])
    """
    uniform = stream.uniform
    tape = stream.tape
    if stress is None:
        best: float | None = None
        bid: int | None = None
        entries: list[tuple[list[object], int, dict[str, float]]] = []
        for tid, r, c in items:
            u = uniform("fracture", tid)
            s = first_stress(u, c, r, m, a, s0)
            if tape is not None:
                entries.append((tape[-1], tid, {"c": c, "r": r, "s": s}))
            if best is None or s < best:
                best, bid = s, tid
        for entry, tid, facts in entries:
            entry.append(tid == bid)
            entry.append(facts)
        if best is not None and not 0 < best < math.inf:
            # 0 never rises under R18's ramp (0 * 1.01 = 0) and inf breaks every triangle: no compression
            # either way.  It takes an m whose 1/m power leaves float64's range (or a draw u = 0).
            raise SceneError(f"the first pass's stress comes out as {best!r} in float64 (fracture.m = {m:g}, "
                             f"a = {a:g}): the stress ramp of R18 cannot start from it; choose a larger m")
        return best, ([] if bid is None else [bid])
    note = stream.note
    cache: dict[tuple[int, int], float] = {}
    fractured: list[int] = []
    for tid, r, c in items:
        u = uniform("fracture", tid)
        key = (c if c >= 3 else 10, r)
        pf = cache.get(key)
        if pf is None:
            pf = cache[key] = failure_probability(stress, c, r, m, a, s0)
        f = u < pf
        if tape is not None:
            note(f, {"c": c, "r": r, "pf": pf})
        if f:
            fractured.append(tid)
    return stress, fractured
