"""Exact answers of the load paths (R22-R24): who rests on whom, along how much x, and who lies above whom.

Every edge of a model triangle is horizontal, vertical or at 45 degrees, so
two touching triangles are separated by a line of one of the four axes of
:mod:`triclast.kernel.sweep` (x, y, u = x + y, w = x - y), and their
contact lies on it.  A triangle *t* **rests on** *b* when *b* blocks it in
direction D at drop 0 (R7): they touch and every separating line has *t*
on its upper side, which is one of

- ``t.y0 == b.y1`` (a horizontal line: *t*'s bottom on *b*'s top),
- ``t.u0 == b.u1`` (a 45-degree line rising to the left, "\\"),
- ``t.w1 == b.w0`` (a 45-degree line rising to the right, "/").

The contact is the intersection of the two faces on that line (the points
of each triangle on it: an edge or a vertex), and its **extent** is the
length of its projection on x.  The extent of a contact along a 45-degree
edge is its length over sqrt(2); x is dyadic, so the extent is an exact
dyadic number where the length is not.  A corner contact (two separating
lines at once, or a face that is a vertex) has extent 0; a vertical face
never blocks D, so it bears nothing.

The functions take supports and coordinates in any kernel's numbers
(integers at the state's scale, Fractions or floats) and use only
comparisons, additions and subtractions: on the exact kernel's integers
every answer is exact.

Examples
--------
The upper half of a unit square rests on the lower one along the diagonal
(extent 1), and touches the floor at a corner (extent 0):

>>> from triclast.kernel.triangle import supports
>>> lower, upper = (1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1)
>>> contact_extent(upper, supports(upper), lower, supports(lower), 0)
1
>>> floor_extent(upper, supports(upper)), floor_extent(lower, supports(lower))
(0, 1)
>>> lies_above(supports(lower), supports(upper), 0), lies_above(supports(upper), supports(lower), 0)
(True, False)
"""

from __future__ import annotations

from triclast.kernel.triangle import Coords, Supports

__all__ = ["contact_extent", "floor_extent", "lies_above", "face_x"]


def face_x(c: Coords, axis: int, level: int, ox: int = 0) -> tuple[int, int] | None:
    """The x-range of the points of triangle *c* (shifted by *ox*) on the line ``axis == level``.

    The points of a triangle on one of its supporting lines are a vertex or
    an edge: their x-range is that of the vertices on the line.

    Parameters
    ----------
    c : Coords
        The triangle's coordinates.
    axis : {1, 2, 3}
        The line's axis: 1 (y), 2 (u = x + y) or 3 (w = x - y).
    level : int
        The line's value on that axis.
    ox : int
        Shift added to *c*'s x.

    Returns
    -------
    (int, int) or None
        The least and greatest x of the vertices on the line; None when no vertex is on it.

    Examples
    --------
    >>> face_x((1, 0, 1, 1, 0, 0), 1, 0)        # the bottom edge of the lower half-square
    (0, 1)
    >>> face_x((1, 0, 1, 1, 0, 0), 3, 1)        # its corner P = (1, 0) at w = 1
    (1, 1)
    >>> face_x((1, 0, 1, 1, 0, 0), 1, 0, 2), face_x((1, 0, 1, 1, 0, 0), 1, 5)
    ((2, 3), None)
    """
    lo = hi = None
    for i in (0, 2, 4):
        x, y = c[i] + ox, c[i + 1]
        v = y if axis == 1 else (x + y) if axis == 2 else (x - y)
        if v == level:
            if lo is None or x < lo:
                lo = x
            if hi is None or x > hi:
                hi = x
    if lo is None or hi is None:
        return None
    return lo, hi


def _overlap(a: tuple[int, int] | None, b: tuple[int, int] | None) -> int:
    if a is None or b is None:
        return 0
    lo = a[0] if a[0] > b[0] else b[0]
    hi = a[1] if a[1] < b[1] else b[1]
    return hi - lo if hi > lo else 0


def contact_extent(tc: Coords, ts: Supports, bc: Coords, bs: Supports, ox: int) -> int:
    """The x-extent of the contact of *t* resting on *b* (shifted by *ox*); 0 for a corner contact (R22).

    The caller has established that *t* rests on *b* (they touch and *b*
    blocks *t* in D).  When two separating lines hold at once the contact
    is a single point and every face overlap is a point too, so taking the
    largest is exact.

    Parameters
    ----------
    tc, ts : Coords, Supports
        The coordinates and supports of the triangle borne, *t*.
    bc, bs : Coords, Supports
        The coordinates and supports of the bearer, *b*.
    ox : int
        Shift added to *b*'s x.

    Returns
    -------
    int
        The length of the contact's projection on x, in the coordinates' units.

    Examples
    --------
    In units of 1/2: a quarter-size piece resting on the lower half of
    the unit half-square's diagonal bears on it along 1 unit of x.

    >>> from triclast.kernel.triangle import supports
    >>> lower = (2, 0, 2, 2, 0, 0)                    # P=(1,0) Q=(1,1) R=(0,0)
    >>> piece = (0, 1, 0, 0, 1, 1)                    # P=(0,1/2) Q=(0,0) R=(1/2,1/2)
    >>> contact_extent(piece, supports(piece), lower, supports(lower), 0)
    1
    """
    best = 0
    if ts[2] == bs[3]:
        e = _overlap(face_x(tc, 1, ts[2]), face_x(bc, 1, bs[3], ox))
        if e > best:
            best = e
    if ts[4] == bs[5] + ox:
        e = _overlap(face_x(tc, 2, ts[4]), face_x(bc, 2, bs[5] + ox, ox))
        if e > best:
            best = e
    if ts[7] == bs[6] + ox:
        e = _overlap(face_x(tc, 3, ts[7]), face_x(bc, 3, bs[6] + ox, ox))
        if e > best:
            best = e
    return best


def floor_extent(c: Coords, s: Supports) -> int | None:
    """The x-extent of the contact of triangle *c* with the floor y = 0 (0 for a corner), or None if it does not touch it.

    Parameters
    ----------
    c : Coords
        The triangle's coordinates.
    s : Supports
        Its supports.

    Returns
    -------
    int or None
        The length of its face on y = 0, or None when its lowest point is above the floor.

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> lower, upper, high = (1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1), (1, 1, 1, 2, 0, 1)
    >>> floor_extent(lower, supports(lower)), floor_extent(upper, supports(upper)), floor_extent(high, supports(high))
    (1, 0, None)
    """
    if s[2] != 0:
        return None
    f = face_x(c, 1, s[2])
    assert f is not None  # the lowest vertex is on the floor
    return f[1] - f[0]


def lies_above(ts: Supports, bs: Supports, ox: int) -> bool:
    """True when triangle *b* (shifted by *ox*) lies above *t* over their common x-range.

    For two triangles with disjoint interiors whose open x-ranges overlap,
    one lies above the other on every vertical line through both (they are
    convex), and a separating line of the y, u or w axis with *b* on its
    upper side says which: ``b.y0 >= t.y1``, ``b.u0 >= t.u1`` or
    ``b.w1 <= t.w0``.

    Parameters
    ----------
    ts, bs : Supports
        The supports of *t* and of *b*.
    ox : int
        Shift added to *b*'s x.

    Returns
    -------
    bool
        Whether *b* (+ *ox*) lies above *t*.

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> lower, upper = supports((1, 0, 1, 1, 0, 0)), supports((0, 1, 0, 0, 1, 1))
    >>> lies_above(lower, upper, 0), lies_above(upper, lower, 0)
    (True, False)
    """
    return bs[2] >= ts[3] or bs[4] + ox >= ts[5] or bs[7] + ox <= ts[6]
