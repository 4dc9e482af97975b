"""The shape: a right-isosceles triangle (P, Q, R) on integer coordinates.

A triangle's coordinates are the tuple ``(px, py, qx, qy, rx, ry)`` of
integers at the state's scale (see :mod:`triclast.kernel.dyadic`); P is the
right-angle vertex and P, Q, R run counter-clockwise (MODEL.md R2).

Examples
--------
>>> c = (1, 0, 1, 1, 0, 0)            # the lower "/" half of the unit square
>>> generation(c, 0), area2(c)
(0, 1)
>>> split(c, 0) is None                # the midpoint of QR needs one more bit
True
>>> a, b = split(scale_coords(c, 1), 1)
>>> a, b
((1, 1, 2, 0, 2, 2), (1, 1, 0, 0, 2, 0))
>>> generation(a, 1), generation(b, 1)
(1, 1)
"""

from __future__ import annotations

from typing import TypeAlias, overload

# the type aliases below (Coords, Supports, Point) are not in __all__: a signature shows what they stand for
__all__ = [
    "supports",
    "shift_supports",
    "translate",
    "scale_coords",
    "split",
    "area2",
    "leg2",
    "generation",
    "shape_error",
    "vertices",
]

#: A triangle's coordinates ``(px, py, qx, qy, rx, ry)``: integers at the state's scale (P the right angle,
#: P, Q, R counter-clockwise, MODEL.md R2).  A state of a non-native kernel (an accuracy mode,
#: :mod:`triclast.kernel.modes`) holds that kernel's own numbers in the same places.
Coords: TypeAlias = tuple[int, int, int, int, int, int]
#: A triangle's supports ``(x0, x1, y0, y1, u0, u1, w0, w1)``: the least and greatest of each projection,
#: u = x + y, w = x - y (see :mod:`triclast.kernel.sweep`), in the numbers of its coordinates.
Supports: TypeAlias = tuple[int, int, int, int, int, int, int, int]
#: One vertex ``(x, y)``.
Point: TypeAlias = tuple[int, int]


def supports(c: Coords) -> Supports:
    """The eight projections (x0, x1, y0, y1, u0, u1, w0, w1), u = x + y, w = x - y.

    Parameters
    ----------
    c : Coords
        A triangle's coordinates.

    Returns
    -------
    Supports
        The least and greatest of each projection (see :mod:`triclast.kernel.sweep`).

    Examples
    --------
    >>> supports((1, 0, 1, 1, 0, 0))
    (0, 1, 0, 1, 0, 2, 0, 1)
    """
    px, py, qx, qy, rx, ry = c
    pu, qu, ru = px + py, qx + qy, rx + ry
    pw, qw, rw = px - py, qx - qy, rx - ry
    return (
        min(px, qx, rx),
        max(px, qx, rx),
        min(py, qy, ry),
        max(py, qy, ry),
        min(pu, qu, ru),
        max(pu, qu, ru),
        min(pw, qw, rw),
        max(pw, qw, rw),
    )


def shift_supports(s: Supports, dx: int, dy: int) -> Supports:
    """Supports after a translation by (dx, dy).

    Parameters
    ----------
    s : Supports
        A triangle's supports.
    dx, dy : int
        The translation.

    Returns
    -------
    Supports
        The translated triangle's supports (u moves by dx + dy, w by dx - dy).

    Examples
    --------
    >>> c = (1, 0, 1, 1, 0, 0)
    >>> shift_supports(supports(c), 1, 2) == supports(translate(c, 1, 2))
    True
    """
    du, dw = dx + dy, dx - dy
    return (s[0] + dx, s[1] + dx, s[2] + dy, s[3] + dy, s[4] + du, s[5] + du, s[6] + dw, s[7] + dw)


def translate(c: Coords, dx: int, dy: int) -> Coords:
    """Coordinates after a translation by (dx, dy).

    Parameters
    ----------
    c : Coords
        A triangle's coordinates.
    dx, dy : int
        The translation.

    Returns
    -------
    Coords
        Every vertex moved by (dx, dy).

    Examples
    --------
    >>> translate((1, 0, 1, 1, 0, 0), 1, 2)
    (2, 2, 2, 3, 1, 2)
    """
    px, py, qx, qy, rx, ry = c
    return (px + dx, py + dy, qx + dx, qy + dy, rx + dx, ry + dy)


@overload
def scale_coords(c: Coords, bits: int) -> Coords: ...
@overload
def scale_coords(c: Supports, bits: int) -> Supports: ...
def scale_coords(c: tuple[int, ...], bits: int) -> tuple[int, ...]:
    """Coordinates (or supports) re-expressed at a scale *bits* finer (exact).

    Parameters
    ----------
    c : Coords or Supports
        Integers at a scale S.
    bits : int
        How many bits finer (non-negative).

    Returns
    -------
    Coords or Supports
        The same values as integers at the scale S + *bits*.

    Examples
    --------
    >>> scale_coords((1, 0, 1, 1, 0, 0), 2)
    (4, 0, 4, 4, 0, 0)
    """
    return tuple(v << bits for v in c)


def vertices(c: Coords) -> tuple[Point, Point, Point]:
    """((px, py), (qx, qy), (rx, ry)).

    Parameters
    ----------
    c : Coords
        A triangle's coordinates.

    Returns
    -------
    (Point, Point, Point)
        P (the right angle), Q and R.

    Examples
    --------
    >>> vertices((1, 0, 1, 1, 0, 0))
    ((1, 0), (1, 1), (0, 0))
    """
    return ((c[0], c[1]), (c[2], c[3]), (c[4], c[5]))


def split(c: Coords, scale: int) -> tuple[Coords, Coords] | None:
    """The two children (A, B) of MODEL.md R4, or None if M needs one more bit.

    M = (Q + R) / 2 is the foot of the altitude from P; A = (M, P, Q) and
    B = (M, R, P).  Neither child is normalised for wrap-around here.

    Parameters
    ----------
    c : Coords
        The parent's coordinates.
    scale : int
        The scale of *c* (unused by the arithmetic, kept for the signature of the kernels).

    Returns
    -------
    (Coords, Coords) or None
        A and B at the same scale, or None when Q + R is odd.

    Examples
    --------
    >>> split((1, 0, 1, 1, 0, 0), 0) is None
    True
    >>> split((2, 0, 2, 2, 0, 0), 1)
    ((1, 1, 2, 0, 2, 2), (1, 1, 0, 0, 2, 0))
    """
    px, py, qx, qy, rx, ry = c
    sx, sy = qx + rx, qy + ry
    if sx & 1 or sy & 1:
        return None
    mx, my = sx >> 1, sy >> 1
    return (mx, my, px, py, qx, qy), (mx, my, rx, ry, px, py)


def area2(c: Coords) -> int:
    """Twice the (signed, counter-clockwise positive) area.

    Parameters
    ----------
    c : Coords
        A triangle's coordinates.

    Returns
    -------
    int
        2 x the area, in squared units of the coordinates' scale; negative when P, Q, R run clockwise.

    Examples
    --------
    >>> area2((1, 0, 1, 1, 0, 0)), area2((1, 0, 0, 0, 1, 1))
    (1, -1)
    """
    px, py, qx, qy, rx, ry = c
    return (qx - px) * (ry - py) - (qy - py) * (rx - px)


def leg2(c: Coords) -> int:
    """The squared length of the leg PQ.

    Parameters
    ----------
    c : Coords
        A triangle's coordinates.

    Returns
    -------
    int
        PQ², in squared units of the coordinates' scale.

    Examples
    --------
    >>> leg2((1, 0, 1, 1, 0, 0)), leg2((0, 0, 2, 2, -2, 2))
    (1, 8)
    """
    px, py, qx, qy = c[0], c[1], c[2], c[3]
    return (qx - px) ** 2 + (qy - py) ** 2


def generation(c: Coords, scale: int) -> int:
    """r such that the squared leg is 2**-r (MODEL.md R1), for a valid shape.

    Parameters
    ----------
    c : Coords
        A valid triangle's coordinates (:func:`shape_error` is None).
    scale : int
        Their scale S (the coordinates are integers n / 2**S).

    Returns
    -------
    int
        The generation r (negative for a triangle larger than the unit one).

    Examples
    --------
    >>> generation((1, 0, 1, 1, 0, 0), 0), generation((1, 1, 2, 0, 2, 2), 1), generation((0, 0, 1, 1, -1, 1), 0)
    (0, 1, -1)
    """
    l2 = leg2(c)
    return 2 * scale - (l2.bit_length() - 1)


def shape_error(c: Coords) -> str | None:
    """None for a valid model triangle, else the reason it is not one.

    Valid: right angle at P, equal legs, counter-clockwise, and a squared
    leg that is a power of two (which, for dyadic coordinates, forces every
    edge to be horizontal, vertical or at 45 degrees).

    Parameters
    ----------
    c : Coords
        Coordinates to check.

    Returns
    -------
    str or None
        The reason, a phrase that completes "the triangle is not valid: ...".

    Examples
    --------
    >>> shape_error((1, 0, 1, 1, 0, 0)) is None
    True
    >>> shape_error((1, 0, 0, 0, 1, 1))
    'P, Q, R run clockwise (they must run counter-clockwise)'
    """
    px, py, qx, qy, rx, ry = c
    ax, ay, bx, by = qx - px, qy - py, rx - px, ry - py
    la, lb = ax * ax + ay * ay, bx * bx + by * by
    if la == 0 or lb == 0:
        return "it has a zero-length leg"
    if ax * bx + ay * by != 0:
        return "the angle at P is not a right angle"
    if la != lb:
        return "the legs PQ and PR differ in length (not isosceles)"
    if ax * by - ay * bx <= 0:
        return "P, Q, R run clockwise (they must run counter-clockwise)"
    if la & (la - 1):
        return "the squared leg is not a power of two, so it is no generation of the model (R1)"
    return None
