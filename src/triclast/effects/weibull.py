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

__all__ = ["effective_c", "failure_probability", "first_stress", "decide", "decide_local", "local_stress",
           "validate_weibull"]

_ldexp = math.ldexp
_expm1 = math.expm1
_log1p = math.log1p


def effective_c(c: int) -> int:
    """C_eff of R16: C when C >= 3, else 10 (a nearly free triangle rarely breaks).

    Parameters
    ----------
    c : int
        The coordination number C (R15).

    Returns
    -------
    int
        C_eff.

    Examples
    --------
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

    Parameters
    ----------
    u : float
        The triangle's draw, in [0, 1).
    c : int
        Its coordination number C (R15).
    r : int
        Its generation.
    m, a, s0 : float
        Weibull modulus, coordination exponent, reference stress.

    Returns
    -------
    float
        The stress, ``inf`` where it overflows float64.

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
    """(m, a, s0) as floats, or SceneError with the reason (m > 0, a >= 0, s0 > 0, all finite).

    Parameters
    ----------
    m : float or Fraction
        The Weibull modulus (> 0).
    a : float or Fraction
        The coordination exponent (>= 0).
    s0 : float or Fraction
        The reference stress (> 0).

    Returns
    -------
    (float, float, float)
        m, a and s0.

    Raises
    ------
    triclast.errors.SceneError
        A parameter that is no number, not finite or out of range.

    Examples
    --------
    >>> validate_weibull(3, Fraction(1, 2), 1.0)
    (3.0, 0.5, 1.0)
    >>> validate_weibull(0, 3, 1)
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: fracture parameter m must be finite and > 0, got 0
    """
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
           s0: float = 1.0, local: Sequence[tuple[float, float, Fraction]] | None = None) -> tuple[float | None, list[int]]:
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
    m, a, s0 : float
        Weibull modulus, coordination exponent, reference stress (R16).
    local : sequence of (float, float, Fraction), optional
        The ``load-paths`` rule (R26-R27): for each item, its stress factor
        f_T, its weight term g_T and its exact load lambda_T (for the
        tape), so that it feels the local stress ``s * f_T + g_T`` instead
        of s (see :func:`decide_local`).  None (the default) is the fair
        share of R16: every triangle feels s.

    Returns
    -------
    (stress, fractured)
        The stress of the pass and the ids that fracture, ascending (a
        first pass over no triangle has no stress: None).

    Raises
    ------
    triclast.errors.SceneError
        A first pass whose stress comes out as 0 or infinite in float64.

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
    if local is not None:
        return decide_local(stream, items, stress, m, a, s0, local)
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


# ------------------------------------------------------------- load paths R26-R27
def local_stress(s: float, f: float, g: float = 0.0) -> float:
    """The local stress of R26 in float64: ``s * f`` (one product), and ``+ g`` (one sum) when there is self-weight.

    A factor of 1 gives s itself, bit for bit, and a factor of 0 gives 0: a
    triangle that carries nothing never fractures.

    Parameters
    ----------
    s : float
        The macroscopic stress.
    f : float
        The triangle's stress factor (its exact load over its width, per
        unit macroscopic stress, rounded once to float64).
    g : float
        Its weight term (0 without self-weight).

    Returns
    -------
    float
        The stress the triangle feels.

    Examples
    --------
    >>> local_stress(1.25, 1.0), local_stress(1.25, 0.0), local_stress(2.0, 0.5, 0.25)
    (1.25, 0.0, 1.25)
    """
    return s * f + g if g else s * f


def decide_local(stream: Stream, items: Sequence[tuple[int, int, int]], stress: float | None, m: float, a: float,
                 s0: float, local: Sequence[tuple[float, float, Fraction]]) -> tuple[float | None, list[int]]:
    """One pass's decisions under the ``load-paths`` rule (R26-R27): R17 with each triangle's local stress.

    The same draws as :func:`decide`, in the same order.  A triangle of
    factor f and weight term g fails with R16's probability at the local
    stress :func:`local_stress` ``(s, f, g)``.  On the first pass a
    triangle's stress is the macroscopic stress at which its local stress
    reaches R17's ``first_stress``: ``(first_stress - g) / f`` in float64
    (infinite when f = 0: it carries no load and cannot be the first to
    break); the smallest wins, the lowest id on ties.  The tape notes each
    fracture draw's factor ``f`` and exact load ``load`` beside C and r.

    Parameters
    ----------
    stream : triclast.rng.Stream
        The stream the draws come from.
    items : sequence of (id, r, C)
        As in :func:`decide`.
    stress : float or None
        The pass's macroscopic stress; None on a compression's first pass.
    m, a, s0 : float
        Weibull modulus, coordination exponent, reference stress (R16).
    local : sequence of (float, float, Fraction)
        ``(f, g, load)`` of each item, in the order of *items*.

    Returns
    -------
    (stress, fractured)
        The stress of the pass and the ids that fracture, ascending.

    Raises
    ------
    triclast.errors.SceneError
        A first pass that cannot start the ramp (a triangle broken by its
        self-weight alone, or a stress out of float64's range).

    Examples
    --------
    Seed 0 draws 0.637, 0.270 and 0.041.  With the fair share (f = 1)
    triangle 2 breaks first at s = 0.347.  When it carries nothing and
    triangle 0 feels half of s (its own first stress is 1.004), triangle 1
    breaks first, at its own first stress:

    >>> from triclast.rng import Stream
    >>> items = [(0, 0, 3), (1, 0, 4), (2, 0, 3)]
    >>> one, half, none = (1.0, 0.0, Fraction(1)), (0.5, 0.0, Fraction(1, 2)), (0.0, 0.0, Fraction(0))
    >>> decide_local(Stream(0), items, None, 3.0, 3.0, 1.0, [one] * 3)
    (0.347151288962625, [2])
    >>> s, ids = decide_local(Stream(0), items, None, 3.0, 3.0, 1.0, [half, one, none])
    >>> st = Stream(0); u0, u1 = st.uniform("x", 0), st.uniform("x", 1)
    >>> ids, s == first_stress(u1, 4, 0, 3.0, 3.0), round(s, 3)
    ([1], True, 1.36)
    """
    uniform = stream.uniform
    tape = stream.tape
    if stress is None:
        best: float | None = None
        bid: int | None = None
        entries: list[tuple[list[object], int, dict[str, object]]] = []
        for (tid, r, c), (f, g, lam) in zip(items, local, strict=True):
            u = uniform("fracture", tid)
            need = first_stress(u, c, r, m, a, s0)
            s = (need - g) / f if f > 0 else math.inf
            if tape is not None:
                entries.append((tape[-1], tid, {"c": c, "r": r, "s": s, "f": f, "load": lam}))
            if best is None or s < best:
                best, bid = s, tid
        for entry, tid, facts in entries:
            entry.append(tid == bid)
            entry.append(facts)
        if best is not None and not 0 < best < math.inf:
            if best <= 0:
                raise SceneError(f"triangle {bid} breaks under the self-weight it carries alone (first stress "
                                 f"{best!r}): the stress ramp of R18 cannot start; lower fracture.unit_weight")
            raise SceneError(f"the first pass's stress comes out as {best!r} in float64 (fracture.m = {m:g}, "
                             f"a = {a:g}): the stress ramp of R18 cannot start from it; choose a larger m")
        return best, ([] if bid is None else [bid])
    note = stream.note
    cache: dict[tuple[int, int, float], float] = {}
    fractured: list[int] = []
    for (tid, r, c), (f, g, lam) in zip(items, local, strict=True):
        u = uniform("fracture", tid)
        sl = stress * f + g if g else stress * f
        key = (c if c >= 3 else 10, r, sl)
        pf = cache.get(key)
        if pf is None:
            pf = cache[key] = failure_probability(sl, c, r, m, a, s0)
        hit = u < pf
        if tape is not None:
            note(hit, {"c": c, "r": r, "pf": pf, "f": f, "load": lam})
        if hit:
            fractured.append(tid)
    return stress, fractured
