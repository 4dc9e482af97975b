"""Exact areas of triangles inside axis-aligned regions (MODEL.md R13).

All results are exact :class:`fractions.Fraction` values in the state's
units (the caller divides by ``4**scale``).  Region bounds may be any
rationals (``0.1 H`` need not be dyadic).

Examples
--------
>>> from fractions import Fraction
>>> c = (1, 0, 1, 1, 0, 0)               # area 1/2, y from 0 to 1
>>> area_below(c, Fraction(1, 2))         # the part below y = 1/2
Fraction(3, 8)
>>> clip_area(c, 0, 0, 1, 1), clip_area(c, Fraction(1, 2), 0, 1, 1)
(Fraction(1, 2), Fraction(3, 8))
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from fractions import Fraction
from typing import TypeAlias

from triclast.kernel.triangle import Coords

__all__ = ["area_below", "clip_area", "band_areas", "band_parts", "Rational"]

#: An exact rational bound: a Fraction or an int (a region bound need not be dyadic).
Rational: TypeAlias = Fraction | int
# a vertex of a clipped polygon (exact)
_Pt: TypeAlias = tuple[Rational, Rational]


def area_below(c: Coords, y: Rational) -> Fraction:
    """Area of the triangle *c* below the horizontal line at height *y*.

    Piecewise quadratic in y between the sorted vertex heights.

    Parameters
    ----------
    c : Coords
        The triangle's coordinates (any one scale).
    y : Rational
        The height, in the same units.

    Returns
    -------
    fractions.Fraction
        The area below *y*, in squared units of the coordinates.

    Examples
    --------
    >>> c = (1, 0, 1, 1, 0, 0)               # area 1/2, y from 0 to 1
    >>> area_below(c, Fraction(1, 2)), area_below(c, 0), area_below(c, 5)
    (Fraction(3, 8), Fraction(0, 1), Fraction(1, 2))
    """
    ya, yb, yc = sorted((c[1], c[3], c[5]))
    px, py, qx, qy, rx, ry = c
    a2 = abs((qx - px) * (ry - py) - (qy - py) * (rx - px))
    if y <= ya:
        return Fraction(0)
    if y >= yc:
        return Fraction(a2, 2)
    if y <= yb:
        # below the middle vertex the cut is a triangle similar to the lower part
        return Fraction(a2, 2) * (y - ya) ** 2 / ((yc - ya) * (yb - ya))
    return Fraction(a2, 2) * (1 - Fraction((yc - y) ** 2) / ((yc - ya) * (yc - yb)))


def _clip(poly: list[_Pt], inside: Callable[[_Pt], bool], cross: Callable[[_Pt, _Pt], _Pt]) -> list[_Pt]:
    out: list[_Pt] = []
    n = len(poly)
    for i in range(n):
        cur, prev = poly[i], poly[i - 1]
        cin, pin = inside(cur), inside(prev)
        if cin:
            if not pin:
                out.append(cross(prev, cur))
            out.append(cur)
        elif pin:
            out.append(cross(prev, cur))
    return out


def _xcut(c: Rational) -> Callable[[_Pt, _Pt], _Pt]:
    def cross(p: _Pt, q: _Pt) -> _Pt:
        t = Fraction(c - p[0]) / (q[0] - p[0])
        return (c, p[1] + t * (q[1] - p[1]))

    return cross


def _ycut(c: Rational) -> Callable[[_Pt, _Pt], _Pt]:
    def cross(p: _Pt, q: _Pt) -> _Pt:
        t = Fraction(c - p[1]) / (q[1] - p[1])
        return (p[0] + t * (q[0] - p[0]), c)

    return cross


def clip_area(c: Coords, x0: Rational, y0: Rational, x1: Rational, y1: Rational) -> Fraction:
    """Area of triangle *c* inside the rectangle [x0, x1] x [y0, y1] (exact).

    Parameters
    ----------
    c : Coords
        The triangle's coordinates (any one scale).
    x0, y0, x1, y1 : Rational
        The rectangle, in the same units.

    Returns
    -------
    fractions.Fraction
        The area of the intersection, in squared units of the coordinates.

    Examples
    --------
    >>> c = (1, 0, 1, 1, 0, 0)               # the lower right half of the unit square
    >>> clip_area(c, 0, 0, 1, 1), clip_area(c, Fraction(1, 2), 0, 1, 1), clip_area(c, 2, 0, 3, 1)
    (Fraction(1, 2), Fraction(3, 8), Fraction(0, 1))
    """
    px, py, qx, qy, rx, ry = c
    if max(px, qx, rx) <= x0 or min(px, qx, rx) >= x1 or max(py, qy, ry) <= y0 or min(py, qy, ry) >= y1:
        return Fraction(0)
    poly: list[_Pt] = [(px, py), (qx, qy), (rx, ry)]
    poly = _clip(poly, lambda p: p[0] >= x0, _xcut(x0))
    if poly:
        poly = _clip(poly, lambda p: p[0] <= x1, _xcut(x1))
    if poly:
        poly = _clip(poly, lambda p: p[1] >= y0, _ycut(y0))
    if poly:
        poly = _clip(poly, lambda p: p[1] <= y1, _ycut(y1))
    if len(poly) < 3:
        return Fraction(0)
    s: Rational = 0
    for i in range(len(poly)):
        (ax, ay), (bx, by) = poly[i - 1], poly[i]
        s += ax * by - ay * bx
    return abs(Fraction(s)) / 2


def _below(y: int, ya: int, yb: int, yc: int, a2: int, p1: int, p2: int, unit: int, m2u: int) -> int | Fraction:
    """Area of a triangle (heights ya <= yb <= yc) below y in units of 1 / (2 m^2 2^k2) scaled^2 (band_areas)."""
    if y <= ya:
        return 0
    if y >= yc:
        return a2 * m2u
    if y <= yb:
        num = a2 * (y - ya) ** 2 * unit
        q, rem = divmod(num, p1)
        return q if not rem else Fraction(num, p1)
    num = a2 * (yc - y) ** 2 * unit
    q, rem = divmod(num, p2)
    return a2 * m2u - (q if not rem else Fraction(num, p2))


def band_areas(coords: Iterable[Coords], scale: int, bounds: Sequence[Rational]) -> list[Fraction]:
    """Exact areas of triangles inside horizontal bands spanning the whole period.

    A band [y_k, y_k+1] x [0, W] meets every triangle through exactly one
    image's worth of area, so no wrap-around is needed.  Integer arithmetic
    over one common denominator keeps this fast enough to run after every
    iteration.

    Parameters
    ----------
    coords : iterable of 6-tuples of int
        Triangle coordinates at *scale*.
    scale : int
    bounds : sequence of Fraction
        Increasing band boundaries in real units (any rationals).

    Returns
    -------
    list of Fraction
        Covered area of each of the ``len(bounds) - 1`` bands, real units.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> band_areas([(1, 0, 1, 1, 0, 0)], 0, [F(0), F(1, 2), F(1)])
    [Fraction(3, 8), Fraction(1, 8)]
    """
    from bisect import bisect_right
    from math import lcm

    one = 1 << scale
    scaled = [Fraction(b) * one for b in bounds]
    m = 1
    for b in scaled:
        m = lcm(m, b.denominator)
    big = [int(b * m) for b in scaled]
    nb = len(big) - 1
    k2 = 2 * scale + 4
    unit = 1 << k2
    full = [0] * nb
    part = [0] * nb
    odd = [Fraction(0)] * nb
    m2u = m * m * unit
    lo_b, hi_b = big[0], big[-1]
    for c in coords:
        y1, y2, y3 = c[1], c[3], c[5]
        if y1 > y2:
            y1, y2 = y2, y1
        if y2 > y3:
            y2, y3 = y3, y2
            if y1 > y2:
                y1, y2 = y2, y1
        ya, yb, yc = y1 * m, y2 * m, y3 * m
        if yc <= lo_b or ya >= hi_b:
            continue
        k = bisect_right(big, ya) - 1
        if k >= 0 and k < nb and yc <= big[k + 1]:
            full[k] += abs((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]))
            continue
        a2 = abs((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]))
        p1 = (y3 - y1) * (y2 - y1)
        p2 = (y3 - y1) * (y3 - y2)
        kk = max(k, 0)
        prev = _below(big[kk], ya, yb, yc, a2, p1, p2, unit, m2u)
        while kk < nb and big[kk] < yc:
            cur = _below(big[kk + 1], ya, yb, yc, a2, p1, p2, unit, m2u)
            diff = cur - prev
            if isinstance(diff, Fraction):
                odd[kk] += diff
            else:
                part[kk] += diff
            prev = cur
            kk += 1
    den = 2 * m2u * one * one
    return [Fraction(full[i] * m2u + part[i], den) + odd[i] / den for i in range(nb)]


def band_parts(c: Coords, big: Sequence[int], m: int = 1) -> list[tuple[int, int | Fraction]]:
    """Twice the area of one triangle inside each band, exactly, in integers when it can.

    The bands are ``[big[k], big[k+1]]`` (increasing integers) on a grid
    *m* times finer than the triangle's coordinates *c* (integers at some
    scale), i.e. the band boundaries are ``big[k] / m`` in the coordinates'
    units.  A part is ``m**2`` times twice the area in the band, so for a
    model triangle (right isosceles, legs axis-aligned or at 45 degrees)
    every part is an integer: the area below a height is the square of a
    height difference times 1 or 2 (or the whole minus one).  For any other
    triangle a part that does not divide exactly is a Fraction.

    Parameters
    ----------
    c : 6-tuple of int
    big : sequence of int
        Band boundaries times m, increasing.
    m : int

    Returns
    -------
    list of (int, int or Fraction)
        (band index, part) for every band the triangle covers some of;
        the parts add up to ``m**2`` times twice its area inside
        [big[0], big[-1]].

    Examples
    --------
    >>> band_parts((1, 0, 1, 1, 0, 0), [0, 1, 2], 2)     # bands [0, 1/2] and [1/2, 1]: areas 3/8, 1/8
    [(0, 3), (1, 1)]
    """
    from bisect import bisect_right

    y1, y2, y3 = c[1], c[3], c[5]
    if y1 > y2:
        y1, y2 = y2, y1
    if y2 > y3:
        y2, y3 = y3, y2
        if y1 > y2:
            y1, y2 = y2, y1
    ya, yb, yc = y1 * m, y2 * m, y3 * m
    nb = len(big) - 1
    if yc <= big[0] or ya >= big[nb]:
        return []
    a2 = abs((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]))
    full = a2 * m * m
    k = bisect_right(big, ya) - 1
    if k >= 0 and yc <= big[k + 1]:
        return [(k, full)]
    p1 = (y3 - y1) * (y2 - y1)
    p2 = (y3 - y1) * (y3 - y2)

    def below(y: int) -> int | Fraction:
        # m**2 times twice the area below the fine height y: (y - ya)**2 a2 / p1, or from the top
        if y <= ya:
            return 0
        if y >= yc:
            return full
        if y <= yb:
            num = a2 * (y - ya) ** 2
            q, rem = divmod(num, p1)
            return q if not rem else Fraction(num, p1)
        num = a2 * (yc - y) ** 2
        q, rem = divmod(num, p2)
        return full - (q if not rem else Fraction(num, p2))

    out: list[tuple[int, int | Fraction]] = []
    if k < 0:
        k = 0
    prev = below(big[k])
    while k < nb and big[k] < yc:
        cur = below(big[k + 1])
        if cur != prev:
            out.append((k, cur - prev))
        prev = cur
        k += 1
    return out
