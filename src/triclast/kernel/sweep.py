"""Exact sweeps of one triangle against another (MODEL.md R6-R7).

Every edge of every triangle of the model is horizontal, vertical or at 45
degrees (a dyadic right-isosceles triangle has no other orientation), so
the four axes x, y, u = x + y and w = x - y contain every edge normal.  By
the separating-axis theorem two such triangles have overlapping interiors
exactly when their open projections overlap on all four axes.  A triangle
is therefore summarised by its *supports*, the eight numbers

    (x0, x1, y0, y1, u0, u1, w0, w1)

(minimum and maximum of each projection), and a sweep is a handful of
integer subtractions: for a motion ``s * dir`` each axis gives an open
interval of s in which the projections overlap, and the interiors overlap
on the intersection of those intervals.  The fall stops at its lower end.

Drops are returned *doubled* (``2 s``): the diagonal directions move
``x + y`` or ``x - y`` by ``2 s``, so a stop against a 45-degree edge can be
half an odd difference; doubling keeps everything an integer and tells the
caller exactly when one more bit of scale is needed.

Examples
--------
Two unit triangles, one resting corner-on-hypotenuse above the other:

>>> from triclast.kernel.triangle import supports
>>> below = supports((1, 0, 1, 1, 0, 0))        # P=(1,0) Q=(1,1) R=(0,0)
>>> above = supports((1, 2, 1, 3, 0, 2))        # the same, two units higher
>>> enter2(above, below, 0, D)                   # falls 1 (doubled: 2)
2
>>> resting = supports((1, 1, 1, 2, 0, 1))
>>> enter2(resting, below, 0, D), enter2(resting, below, 0, L)
(0, None)

The second answer is the slide: moving left-down, the resting triangle's
right-angle corner runs along the lower one's hypotenuse and the interiors
never meet, so it is not blocked.
"""

from __future__ import annotations

from triclast.kernel.triangle import Supports

__all__ = ["D", "L", "R", "DIRECTIONS", "DIRECTION_NAMES", "DISPLACEMENT", "Overlap", "enter2", "overlaps"]

D, L, R = 0, 1, 2
#: the three directions of R6 in the order the kinematic rule tries them: down, then left-down, then right-down
DIRECTIONS: tuple[int, int, int] = (D, L, R)
#: the directions' names, by index (``DIRECTION_NAMES[L] == "L"``)
DIRECTION_NAMES: tuple[str, str, str] = ("D", "L", "R")
#: displacement (dx, dy) per unit of vertical drop
DISPLACEMENT: tuple[tuple[int, int], tuple[int, int], tuple[int, int]] = ((0, -1), (-1, -1), (1, -1))


class Overlap(Exception):
    """Two interiors already overlap: the state is not a valid packing.

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> lower = supports((1, 0, 1, 1, 0, 0))
    >>> try:
    ...     enter2(lower, lower, 0, D)
    ... except Overlap:
    ...     print("overlap")
    overlap
    """


def enter2(a: Supports, b: Supports, ox: int, d: int) -> int | None:
    """Doubled drop at which triangle *a*, moving in direction *d*, first meets *b* (R7).

    Parameters
    ----------
    a, b : tuple of 8 int
        Supports of the moving and of the fixed triangle.
    ox : int
        Shift added to *b*'s x (an image of b, ``k * W``).
    d : {D, L, R}
        The direction (R6).

    Returns
    -------
    int or None
        ``2 s`` for the smallest ``s >= 0`` at which the interiors would start
        to overlap, or None when they never do on the whole ray ``s >= 0``
        (touching, sliding along an edge and passing a corner are allowed).

    Raises
    ------
    Overlap
        If the interiors overlap already at ``s = 0``.

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> below = supports((1, 0, 1, 1, 0, 0))
    >>> enter2(supports((1, 2, 1, 3, 0, 2)), below, 0, D)          # two units above: falls 1
    2
    >>> enter2(supports((3, 2, 3, 3, 2, 2)), below, 0, L), enter2(supports((3, 2, 3, 3, 2, 2)), below, 0, R)
    (2, None)
    >>> enter2(supports((2, 2, 2, 3, 1, 2)), below, -1, L)          # b's image one unit to the left
    2
    """
    ax0, ax1, ay0, ay1, au0, au1, aw0, aw1 = a
    bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = b
    if ox:
        bx0 += ox
        bx1 += ox
        bu0 += ox
        bu1 += ox
        bw0 += ox
        bw1 += ox
    # y moves by -s in every direction
    lo = 2 * (ay0 - by1)
    hi = 2 * (ay1 - by0)
    if d == 0:
        if bx1 <= ax0 or ax1 <= bx0:  # x does not move: must overlap already
            return None
        t = 2 * (au0 - bu1)  # u moves by -s
        if t > lo:
            lo = t
        t = 2 * (au1 - bu0)
        if t < hi:
            hi = t
        t = 2 * (bw0 - aw1)  # w moves by +s
        if t > lo:
            lo = t
        t = 2 * (bw1 - aw0)
        if t < hi:
            hi = t
    elif d == 1:
        if bw1 <= aw0 or aw1 <= bw0:  # w = x - y does not move
            return None
        t = 2 * (ax0 - bx1)  # x moves by -s
        if t > lo:
            lo = t
        t = 2 * (ax1 - bx0)
        if t < hi:
            hi = t
        t = au0 - bu1  # u moves by -2s
        if t > lo:
            lo = t
        t = au1 - bu0
        if t < hi:
            hi = t
    else:
        if bu1 <= au0 or au1 <= bu0:  # u = x + y does not move
            return None
        t = 2 * (bx0 - ax1)  # x moves by +s
        if t > lo:
            lo = t
        t = 2 * (bx1 - ax0)
        if t < hi:
            hi = t
        t = bw0 - aw1  # w moves by +2s
        if t > lo:
            lo = t
        t = bw1 - aw0
        if t < hi:
            hi = t
    if lo >= hi or hi <= 0:
        return None
    if lo < 0:
        raise Overlap()
    return lo


def overlaps(a: Supports, b: Supports, ox: int = 0) -> bool:
    """True when the interiors of *a* and *b* (shifted by *ox* in x) overlap.

    Parameters
    ----------
    a, b : Supports
        The two triangles' supports.
    ox : int
        Shift added to *b*'s x.

    Returns
    -------
    bool
        Whether their open projections overlap on all four axes (separating-axis theorem).

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> lower = supports((1, 0, 1, 1, 0, 0)); upper = supports((0, 1, 0, 0, 1, 1))
    >>> overlaps(lower, upper), overlaps(lower, lower), overlaps(lower, lower, 1)
    (False, True, False)
    """
    return (
        a[0] < b[1] + ox
        and b[0] + ox < a[1]
        and a[2] < b[3]
        and b[2] < a[3]
        and a[4] < b[5] + ox
        and b[4] + ox < a[5]
        and a[6] < b[7] + ox
        and b[6] + ox < a[7]
    )
