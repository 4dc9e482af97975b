"""Exact distances and contacts between two triangles (MODEL.md R15, R19).

Two triangles of a valid state never have overlapping interiors, so the
distance between them is the smallest distance from a vertex of one to an
edge of the other, taken both ways (the closest points of two disjoint
convex polygons include a vertex of one of them; touching shapes meet at a
vertex lying on the other's boundary).  Every coordinate is an integer at
the state's scale S (it stands for ``n / 2**S``), so a squared
vertex-to-segment distance is a ratio of integers: nothing here rounds.

The coordination tolerance of R15 compares the squared distance with
``eps**2 * min(d1, d2)**2``, where ``d**2 = 2**-r`` (R1) and ``eps`` is an
exact rational (``1/10**6`` by default).  With the distance in scaled
units this is the integer inequality

    num * q**2 * 2**max(r1, r2) <= p**2 * den * 4**S

for ``eps = p/q`` and a squared distance ``num/den``.

Every edge of a model triangle is horizontal, vertical or at 45 degrees,
so the supports (see :mod:`triclast.kernel.sweep`) give a cheap exact
pre-test: a gap on the x or y axis, or a gap divided by sqrt(2) on the
u = x + y or w = x - y axis, is a lower bound of the distance, and when
there is no gap on any of the four axes the closed triangles meet
(separating-axis theorem), so the distance is 0.

Examples
--------
Two unit triangles sharing the diagonal of a square, then the upper one
lifted by 1/4 (scale 2, so 1 stands for 1/4):

>>> lower = (4, 0, 4, 4, 0, 0)              # P=(1,0) Q=(1,1) R=(0,0)
>>> upper = (0, 4, 0, 0, 4, 4)              # P=(0,1) Q=(0,0) R=(1,1)
>>> sqdist(lower, upper)
Fraction(0, 1)
>>> contact_kind(lower, upper, 0, 0, 0, 2)
'edge-edge'
>>> lifted = (0, 5, 0, 1, 4, 5)
>>> sqdist(lower, lifted)                   # (1/4)**2 / 2, in units of 1/4
Fraction(1, 2)
>>> within(lower, lifted, 0, 0, 0, 2), within(lower, lifted, 0, 0, 0, 2, eps=1)
(False, True)
"""

from __future__ import annotations

from collections.abc import Iterator
from fractions import Fraction
from math import isqrt
from typing import TypeAlias

from triclast.kernel.triangle import Coords, Point, Supports, supports

__all__ = [
    "EPS",
    "sqdist",
    "sqdist_ratio",
    "within",
    "in_contact",
    "Tolerance",
    "margin",
    "support_test",
    "contact_kind",
    "shares_edge",
    "KINDS",
    "Tol",
]

#: A tolerance of R15 as a user may give it: an exact rational (a Fraction, an int or its text, ``"1/1000000"``).
Tol: TypeAlias = Fraction | int | str

#: the default coordination tolerance of R15, as an exact rational
EPS = Fraction(1, 10**6)

#: the contact kinds, as returned by :func:`contact_kind`
KINDS = ("edge-edge", "edge-corner", "corner-corner")

# (start, end) vertex indices of the three edges PQ, QR, RP
_EDGES = ((0, 1), (1, 2), (2, 0))


def _pts(c: Coords, ox: int = 0, oy: int = 0) -> tuple[Point, Point, Point]:
    return ((c[0] + ox, c[1] + oy), (c[2] + ox, c[3] + oy), (c[4] + ox, c[5] + oy))


def _point_segment(p: Point, a: Point, b: Point) -> tuple[int, int, bool]:
    """(num, den, at_vertex): squared distance from p to segment ab, exactly.

    at_vertex is True when the closest point of the segment is one of its
    end points (the projection of p falls outside the open segment).
    """
    dx, dy = b[0] - a[0], b[1] - a[1]
    px, py = p[0] - a[0], p[1] - a[1]
    t = px * dx + py * dy
    if t <= 0:
        return px * px + py * py, 1, True
    l2 = dx * dx + dy * dy
    if t >= l2:
        qx, qy = p[0] - b[0], p[1] - b[1]
        return qx * qx + qy * qy, 1, True
    cr = dx * py - dy * px
    return cr * cr, l2, False


def _closest(c1: Coords, c2: Coords, ox: int, oy: int) -> Iterator[tuple[int, int, bool]]:
    """Yield (num, den, at_vertex) for the 18 vertex-to-edge pairs, both ways."""
    p1 = _pts(c1)
    p2 = _pts(c2, ox, oy)
    for pts, other in ((p1, p2), (p2, p1)):
        for i, j in _EDGES:
            a, b = other[i], other[j]
            for p in pts:
                yield _point_segment(p, a, b)


def sqdist_ratio(c1: Coords, c2: Coords, ox: int = 0, oy: int = 0) -> tuple[int, int]:
    """The squared distance as a pair of integers (num, den), in scaled units squared.

    Parameters
    ----------
    c1, c2 : tuple of 6 int
        Coordinates (px, py, qx, qy, rx, ry) at the same scale.
    ox, oy : int
        Shift added to *c2* (an image of it, e.g. ``k * W`` in scaled units).

    Returns
    -------
    (int, int)
        ``num / den`` is the exact squared distance; ``den > 0``.

    Examples
    --------
    >>> sqdist_ratio((1, 0, 1, 1, 0, 0), (1, 0, 1, 1, 0, 0), ox=3)   # 2 apart in x
    (4, 1)
    """
    bn: int | None
    bn, bd = None, 1
    for num, den, _ in _closest(c1, c2, ox, oy):
        if bn is None or num * bd < bn * den:
            bn, bd = num, den
            if bn == 0:
                break
    return bn, bd  # type: ignore[return-value]  # set by the first of the 18 vertex-to-edge pairs


def sqdist(c1: Coords, c2: Coords, ox: int = 0, oy: int = 0) -> Fraction:
    """Exact squared distance between two triangles, as a Fraction in scaled units squared.

    Divide by ``4**scale`` for real units.  The interiors must not overlap
    (they never do in a valid state); touching triangles are at distance 0.

    Parameters
    ----------
    c1, c2 : Coords
        Coordinates at the same scale.
    ox, oy : int
        Shift added to *c2* (an image of it).

    Returns
    -------
    fractions.Fraction
        The squared distance (:func:`sqdist_ratio` reduced).

    Examples
    --------
    >>> sqdist((1, 0, 1, 1, 0, 0), (3, 1, 3, 2, 2, 1))   # corner (1,1) to corner (2,1)
    Fraction(1, 1)
    >>> sqdist((1, 0, 1, 1, 0, 0), (3, 1, 3, 2, 2, 1), ox=-1)   # touching
    Fraction(0, 1)
    """
    num, den = sqdist_ratio(c1, c2, ox, oy)
    return Fraction(num, den)


def _eps(eps: Tol) -> tuple[int, int]:
    e = Fraction(eps)
    if e < 0:
        raise ValueError(f"the tolerance eps must be >= 0, got {e}")
    return e.numerator, e.denominator


def _bound(r1: int, r2: int, scale: int, eps: Tol) -> tuple[int, int]:
    """(lhs, rhs) multipliers: a squared distance num/den is within when num*lhs <= den*rhs."""
    return Tolerance(eps).bounds(max(r1, r2), scale)


def within(c1: Coords, c2: Coords, ox: int, r1: int, r2: int, scale: int, eps: Tol = EPS) -> bool:
    """R15's exact contact test: squared distance <= eps**2 * min(d1, d2)**2.

    Parameters
    ----------
    c1, c2 : tuple of 6 int
        Coordinates at the same *scale*; *c2* is shifted by *ox* in x.
    ox : int
        Image shift of *c2* in scaled units (``k * W * 2**scale``).
    r1, r2 : int
        Generations: ``d**2 = 2**-r`` (R1).
    scale : int
        The number of fractional bits S of the coordinates.
    eps : Fraction, int or str
        The relative tolerance, an exact rational (default 1/10**6).

    Returns
    -------
    bool

    Examples
    --------
    A gap of 2**-20 between two unit triangles, side by side in x (scale 20):

    >>> one = 1 << 20
    >>> a = (one, 0, one, one, 0, 0)                      # vertical leg at x = 1
    >>> b = (one + 1, 0, 2 * one + 1, 0, one + 1, one)    # vertical leg at x = 1 + 2**-20
    >>> within(a, b, 0, 0, 0, 20)                          # 2**-20 < 10**-6
    True
    >>> within(a, b, 0, 0, 8, 20)                          # smaller size: 10**-6 / 16
    False
    >>> within(a, b, 0, 0, 0, 20, eps=Fraction(1, 2**20))  # exactly at the tolerance
    True
    """
    lhs, rhs = _bound(r1, r2, scale, eps)
    return in_contact(c1, c2, ox, lhs, rhs)


def in_contact(
    c1: Coords, c2: Coords, ox: int, lhs: int, rhs: int, s1: Supports | None = None, s2: Supports | None = None
) -> bool:
    """The one exact pair test of R15, on precomputed bounds (see :func:`within` and :class:`Tolerance`).

    The supports decide nearly every pair (:func:`support_test`); the exact
    vertex-to-edge distance decides the rest: ``num * lhs <= den * rhs``.

    Parameters
    ----------
    c1, c2 : Coords
        Coordinates at the same scale; *c2* is shifted by *ox* in x.
    ox : int
        Image shift of *c2*.
    lhs, rhs : int
        The bounds of :meth:`Tolerance.bounds`: a squared distance num/den is within when ``num * lhs <= den * rhs``.
    s1, s2 : Supports, optional
        Precomputed supports of *c1* and *c2* (*s2* unshifted).

    Returns
    -------
    bool
        Whether the two are in contact.

    Examples
    --------
    >>> in_contact((1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1), 0, 1, 0)    # a shared edge, zero tolerance
    True
    >>> lhs, rhs = Tolerance(1).bounds(0, 0)                           # tolerance: one leg
    >>> in_contact((1, 0, 1, 1, 0, 0), (1, 0, 1, 1, 0, 0), 2, lhs, rhs), in_contact((1, 0, 1, 1, 0, 0), (1, 0, 1, 1, 0, 0), 3, lhs, rhs)
    (True, False)
    """
    hit = support_test(c1, c2, ox, lhs, rhs, s1, s2)
    if hit is None:
        num, den = sqdist_ratio(c1, c2, ox)
        hit = num * lhs <= den * rhs
    return hit


class Tolerance:
    """R15's tolerance *eps* as exact integer bounds and box margins, cached by generation and scale.

    Parameters
    ----------
    eps : Fraction, int or str
        The relative tolerance (exact rational, >= 0).

    Examples
    --------
    >>> tol = Tolerance()
    >>> tol.bounds(0, 20) == _bound(0, 0, 20, EPS), tol.margin(0, 30)
    (True, 1074)
    """

    __slots__ = ("eps", "_p2", "_q2", "_bounds", "_margins")

    eps: Fraction
    _p2: int
    _q2: int
    _bounds: dict[tuple[int, int], tuple[int, int]]
    _margins: dict[tuple[int, int], int]

    def __init__(self, eps: Tol = EPS) -> None:
        p, q = _eps(eps)
        self.eps = Fraction(p, q)
        self._p2, self._q2 = p * p, q * q
        self._bounds = {}
        self._margins = {}

    def bounds(self, rmax: int, scale: int) -> tuple[int, int]:
        """(lhs, rhs): a squared distance num/den (scaled units) is within when num * lhs <= den * rhs.

        Parameters
        ----------
        rmax : int
            The larger generation of the pair (the smaller triangle: min(d1, d2), R15).
        scale : int
            The coordinates' scale S.

        Returns
        -------
        (int, int)
            ``q**2 * 2**rmax`` and ``p**2 * 4**S`` for eps = p/q (the factor of
            2 moves to *rhs* for a negative *rmax*), cached.

        Examples
        --------
        >>> Tolerance(Fraction(1, 2)).bounds(1, 2), Tolerance(Fraction(1, 2)).bounds(-1, 0)
        ((8, 16), (4, 2))
        """
        key = (rmax, scale)
        b = self._bounds.get(key)
        if b is None:
            lhs, rhs = self._q2, self._p2 << (2 * scale)
            if rmax >= 0:
                lhs <<= rmax
            else:
                rhs <<= -rmax
            b = self._bounds[key] = (lhs, rhs)
        return b

    def margin(self, r: int, scale: int) -> int:
        """:func:`margin` of a triangle of generation *r* at *scale*, cached.

        Parameters
        ----------
        r : int
            The triangle's generation.
        scale : int
            The coordinates' scale S.

        Returns
        -------
        int
            How far to grow the triangle's box, in scaled units.

        Examples
        --------
        >>> Tolerance().margin(0, 30) == margin(0, 30) == 1074
        True
        """
        key = (r, scale)
        g = self._margins.get(key)
        if g is None:
            g = self._margins[key] = margin(r, scale, self.eps)
        return g


def margin(r: int, scale: int, eps: Tol = EPS) -> int:
    """An integer g >= eps * d * 2**scale (d**2 = 2**-r): how far to grow a box, rounded outward.

    Parameters
    ----------
    r : int
        The triangle's generation (R1).
    scale : int
        The coordinates' scale S.
    eps : Tol
        The tolerance of R15.

    Returns
    -------
    int
        The margin in scaled units, at least 1.

    Raises
    ------
    ValueError
        A negative *eps*.

    Examples
    --------
    >>> margin(0, 0), margin(0, 30), margin(2, 30)
    (1, 1074, 537)
    """
    p, q = _eps(eps)
    # g**2 >= p**2 * 4**S / (q**2 * 2**r): the ceiling of an integer square root
    num = p * p << (2 * scale)
    den = q * q
    if r >= 0:
        den <<= r
    else:
        num <<= -r
    need = -(-num // den)
    g = _isqrt_ceil(need)
    return max(g, 1)


def _isqrt_ceil(n: int) -> int:
    g = isqrt(n)
    return g if g * g == n else g + 1


def support_test(
    c1: Coords, c2: Coords, ox: int, lhs: int, rhs: int, s1: Supports | None = None, s2: Supports | None = None
) -> bool | None:
    """Decide a contact from the supports alone, or None when the exact distance is needed.

    Parameters
    ----------
    c1, c2 : Coords
        Coordinates at the same scale; *c2* is shifted by *ox* in x.
    ox : int
        Image shift of *c2*.
    lhs, rhs : int
        The tolerance's bounds (see :func:`in_contact`).
    s1, s2 : Supports, optional
        Precomputed supports (``s2`` unshifted).

    Returns
    -------
    bool or None
        True when no axis separates the triangles (the closed triangles
        meet: distance 0), False when an axis gap alone exceeds the tolerance
        ``num * lhs <= den * rhs`` (see :func:`within`), None otherwise.

    Examples
    --------
    >>> support_test((1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1), 0, 1, 0)   # they share an edge
    True
    >>> support_test((1, 0, 1, 1, 0, 0), (1, 0, 1, 1, 0, 0), 5, 1, 1)   # 4 apart, tolerance 1
    False
    >>> support_test((1, 0, 1, 1, 0, 0), (1, 0, 1, 1, 0, 0), 2, 1, 1) is None   # 1 apart: the distance decides
    True
    """
    a = s1 if s1 is not None else supports(c1)
    b = s2 if s2 is not None else supports(c2)
    gx = max(b[0] + ox - a[1], a[0] - b[1] - ox)
    gy = max(b[2] - a[3], a[2] - b[3])
    g = gx if gx > gy else gy
    gu = max(b[4] + ox - a[5], a[4] - b[5] - ox)
    gw = max(b[6] + ox - a[7], a[6] - b[7] - ox)
    gd = gu if gu > gw else gw
    if g <= 0 and gd <= 0:
        return True
    # an x/y gap g bounds the distance below by g, a u/w gap by gd / sqrt(2)
    if g > 0 and g * g * lhs > rhs:
        return False
    if gd > 0 and gd * gd * lhs > 2 * rhs:
        return False
    return None


def _edge_overlap(a: Point, b: Point, c: Point, d: Point, lhs: int, rhs: int) -> bool:
    """True when segments ab and cd are parallel, overlap over positive length and lie within tolerance."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    ex, ey = d[0] - c[0], d[1] - c[1]
    if dx * ey - dy * ex != 0:
        return False
    l2 = dx * dx + dy * dy
    # distance between the two parallel lines: |d x (c - a)| / |d|
    cr = dx * (c[1] - a[1]) - dy * (c[0] - a[0])
    if cr * cr * lhs > l2 * rhs:
        return False
    tc = (c[0] - a[0]) * dx + (c[1] - a[1]) * dy
    td = (d[0] - a[0]) * dx + (d[1] - a[1]) * dy
    lo = max(min(tc, td), 0)
    hi = min(max(tc, td), l2)
    return lo < hi


def contact_kind(c1: Coords, c2: Coords, ox: int, r1: int, r2: int, scale: int, eps: Tol = EPS) -> str | None:
    """The kind of contact of R15 between two triangles, or None when they are not in contact.

    Parameters
    ----------
    c1, c2 : Coords
        Coordinates at the same *scale*; *c2* is shifted by *ox* in x.
    ox : int
        Image shift of *c2*.
    r1, r2 : int
        Their generations.
    scale : int
        The coordinates' scale S.
    eps : Tol
        The tolerance of R15.

    Returns
    -------
    {"edge-edge", "edge-corner", "corner-corner"} or None
        ``"edge-edge"``: an edge of each, parallel, overlapping over a
        positive length, within the tolerance of each other;
        ``"corner-corner"``: otherwise, when the closest features are two
        vertices; ``"edge-corner"``: otherwise (a vertex closest to the
        inside of an edge).

    Examples
    --------
    >>> lower = (1, 0, 1, 1, 0, 0)                       # P=(1,0) Q=(1,1) R=(0,0)
    >>> contact_kind(lower, (0, 1, 0, 0, 1, 1), 0, 0, 0, 0)   # the square's upper half
    'edge-edge'
    >>> contact_kind(lower, (2, 1, 2, 2, 1, 1), 0, 0, 0, 0)   # R=(1,1) on Q=(1,1) only
    'corner-corner'
    >>> contact_kind((2, 0, 2, 2, 0, 0), (3, 1, 3, 2, 2, 1), 0, 0, 2, 1)   # corner (1, 1/2) inside the leg x = 1
    'edge-corner'
    >>> contact_kind(lower, (1, 0, 1, 1, 0, 0), 4, 0, 0, 0) is None
    True
    """
    lhs, rhs = _bound(r1, r2, scale, eps)
    if not within(c1, c2, ox, r1, r2, scale, eps):
        return None
    p1 = _pts(c1)
    p2 = _pts(c2, ox)
    for i, j in _EDGES:
        for k, m in _EDGES:
            if _edge_overlap(p1[i], p1[j], p2[k], p2[m], lhs, rhs):
                return "edge-edge"
    bn: int | None
    bn, bd, vertex_only = None, 1, True
    for num, den, at_vertex in _closest(c1, c2, ox, 0):
        if bn is None or num * bd < bn * den:
            bn, bd, vertex_only = num, den, at_vertex
        elif num * bd == bn * den and not at_vertex:
            vertex_only = False
    return "corner-corner" if vertex_only else "edge-corner"


def shares_edge(c1: Coords, c2: Coords, ox: int = 0, oy: int = 0) -> bool:
    """True when an edge of each triangle lies on the same line and they overlap over positive length.

    The exact (zero-tolerance) edge contact of the implicit-voids model
    (R19).

    Parameters
    ----------
    c1, c2 : Coords
        Coordinates at the same scale.
    ox, oy : int
        Shift added to *c2*.

    Returns
    -------
    bool
        Whether they share a piece of edge of positive length.

    Examples
    --------
    >>> shares_edge((1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1))
    True
    >>> shares_edge((1, 0, 1, 1, 0, 0), (2, 1, 2, 2, 1, 1))   # only a corner
    False
    >>> shares_edge((1, 0, 1, 1, 0, 0), (1, 1, 1, 0, 2, 1))   # P=(1,1) Q=(1,0): the leg x = 1
    True
    """
    p1 = _pts(c1)
    p2 = _pts(c2, ox, oy)
    for i, j in _EDGES:
        for k, m in _EDGES:
            if _edge_overlap(p1[i], p1[j], p2[k], p2[m], 1, 0):
                return True
    return False
