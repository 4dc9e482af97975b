"""Diagnostics: one triangle, its neighbours, why it cannot fall, its contacts.

Everything here is exact and read-only: the answers are Fractions and
ids, computed by the engine itself (:meth:`triclast.effects.falling.Falling.sweep`
for falls, :class:`triclast.effects.coordination.Coordination` and
:mod:`triclast.kernel.contact` for the contacts of R15), and nothing in
the state or the simulation changes when you ask.  Every function takes
a :class:`~triclast.state.State` or a
:class:`~triclast.simulation.Simulation` (its state is used).

Examples
--------
A triangle resting with its right-angle corner on the top of another's
hypotenuse (``hand_made`` ids are 0, 1 in the order given):

>>> from triclast.scene import build_hand_made
>>> st = build_hand_made(4, 4, [((2, 0), (2, 1), (1, 0)), ((2, 1), (2, 2), (1, 1))])
>>> print(why_blocked(st, 1))
triangle 1 can fall: D blocked by 0; L falls 1 to the floor; R blocked by 0
>>> [str(s) for s in sweeps(st, 1)]
['D: blocked by 0 at (2, 1)', 'L: falls 1 to the floor at (0, 0)-(1, 0)', 'R: blocked by 0 at (2, 1)']
>>> [(c.id, c.kind) for c in contacts(st, 1)]
[(0, 'corner-corner')]
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from triclast import plot
from triclast.effects.coordination import Coordination
from triclast.effects.falling import Falling
from triclast.errors import NoSuchTriangle, SceneError
from triclast.kernel.contact import EPS, contact_kind, margin, sqdist_ratio
from triclast.kernel.sweep import DIRECTION_NAMES, DISPLACEMENT
from triclast.simulation import Simulation
from triclast.state import FLOOR, State, Tri

if TYPE_CHECKING:
    # matplotlib is imported when a picture is drawn; the pictures' signatures spell these out in full
    import fractions

    import matplotlib.axes

__all__ = [
    "TriangleInfo",
    "Sweep",
    "Contact",
    "Neighbour",
    "triangle",
    "constraints",
    "dependents",
    "neighbours",
    "sweep",
    "sweeps",
    "why_blocked",
    "contacts",
    "coordination",
    "coordination_numbers",
    "contact_graph",
    "describe",
    "fmt_point",
    "direction_index",
    "triangle_of",
    "draw_sweep",
    "draw_contacts",
]

#: an exact point (x, y) in real units
Point = tuple[Fraction, Fraction]

#: a point at a scale (integers over a power of two the caller knows)
_IPoint = tuple[int, int]


# ------------------------------------------------------------------ helpers
def _state(obj: State | Simulation) -> State:
    return obj if isinstance(obj, State) else obj.state


def _eps(obj: State | Simulation, eps: Fraction | int | str | None) -> Fraction:
    """The tolerance asked for (checked: a number in [0, 1)), else the simulation's fracture eps, else R15's default."""
    if eps is not None:
        if isinstance(eps, bool) or not isinstance(eps, (Fraction, int, str, float)):
            raise TypeError(f"eps must be a Fraction, an int or a 'num/den' string, not {type(eps).__name__}")
        try:
            e = Fraction(repr(eps)) if isinstance(eps, float) else Fraction(eps)
        except (ValueError, ZeroDivisionError):
            raise SceneError(f"eps must be a number or 'num/den', got {eps!r}"[:200]) from None
        if not 0 <= e < 1:
            raise SceneError(f"eps is R15's relative contact tolerance, a number in [0, 1), got {eps!r}")
        return e
    effect = getattr(obj, "effect", None)
    fr = effect("fracture") if effect is not None else None
    return getattr(fr, "eps", EPS) if fr is not None else EPS


def direction_index(d: str | int) -> int:
    """The index of a direction of R6: 0, 1, 2 for "D", "L", "R" (any case), or the number itself.

    Parameters
    ----------
    d : str or int
        "D", "L", "R" (any case), or 0, 1, 2.

    Returns
    -------
    int
        0, 1 or 2.

    Raises
    ------
    SceneError
        For anything else.

    Examples
    --------
    >>> direction_index("l"), direction_index(2)
    (1, 2)
    """
    if isinstance(d, str):
        if d.upper() in DIRECTION_NAMES:
            return DIRECTION_NAMES.index(d.upper())
    elif not isinstance(d, bool) and d in (0, 1, 2):
        return d
    raise SceneError(f"direction must be one of D, L, R (or 0, 1, 2), got {d!r}")


def triangle_of(state: State, tid: int) -> Tri:
    """``state[tid]``, or NoSuchTriangle naming the id.

    Parameters
    ----------
    state : State
        The state.
    tid : int
        The triangle's id.

    Returns
    -------
    Tri
        The triangle.

    Raises
    ------
    NoSuchTriangle
        When the state holds no triangle *tid*.

    Examples
    --------
    >>> from triclast.state import State
    >>> triangle_of(State.solid(2, 1), 3).c
    (1, 1, 1, 0, 2, 1)
    >>> triangle_of(State.solid(2, 1), 9)
    Traceback (most recent call last):
    ...
    triclast.errors.NoSuchTriangle: there is no triangle 9 in this state
    """
    try:
        return state[tid]
    except (KeyError, TypeError):
        raise NoSuchTriangle(f"there is no triangle {tid!r} in this state") from None


def _fq(v: Fraction) -> str:
    return str(v.numerator) if v.denominator == 1 else f"{v.numerator}/{v.denominator}"


def fmt_point(p: Sequence[Fraction | int]) -> str:
    """A point of exact Fractions as short text (integers without a denominator).

    Parameters
    ----------
    p : sequence of Fraction or int
        (x, y).

    Returns
    -------
    str
        ``"(x, y)"``, each coordinate as ``num/den`` or an integer.

    Examples
    --------
    >>> fmt_point((Fraction(1, 2), Fraction(3)))
    '(1/2, 3)'
    """
    return f"({_fq(Fraction(p[0]))}, {_fq(Fraction(p[1]))})"


def _who(b: int) -> str:
    return "the floor" if b == FLOOR else str(b)


def _pts(c: Sequence[int], ox: int = 0, oy: int = 0) -> list[_IPoint]:
    return [(c[0] + ox, c[1] + oy), (c[2] + ox, c[3] + oy), (c[4] + ox, c[5] + oy)]


def _on_segment(p: _IPoint, a: _IPoint, b: _IPoint) -> bool:
    cr = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    if cr:
        return False
    dot = (p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])
    return 0 <= dot <= (b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2


def _touching_set(p1: Sequence[_IPoint], p2: Sequence[_IPoint]) -> tuple[_IPoint, ...]:
    """The common points of two closed triangles whose interiors are disjoint: () or 1 or 2 end points.

    Their intersection is convex, and a proper crossing of two edges would
    make the interiors overlap, so its end points are vertices of one lying
    on the boundary of the other.
    """
    found: list[_IPoint] = []
    for pts, other in ((p1, p2), (p2, p1)):
        edges = ((other[0], other[1]), (other[1], other[2]), (other[2], other[0]))
        for p in pts:
            if p not in found and any(_on_segment(p, a, b) for a, b in edges):
                found.append(p)
    if len(found) <= 2:
        return tuple(sorted(found))
    # collinear points of one segment: keep its two ends
    found.sort()
    return (found[0], found[-1])


def _frac_pts(points: Iterable[_IPoint], den: int) -> tuple[Point, ...]:
    return tuple((Fraction(x, den), Fraction(y, den)) for x, y in points)


# ------------------------------------------------------------ one triangle
@dataclass(frozen=True)
class TriangleInfo:
    """What a state knows about one triangle (:func:`triangle` makes it).

    Parameters
    ----------
    id, r : int
        Id and generation (R1).
    leg : float
        Leg length ``2**(-r/2)``.
    vertices : tuple of 3 points
        P, Q, R as exact Fractions (R2, normalised by R3).
    area : Fraction
        Its exact area.
    constraints : dict or None
        ``{"D": id, "L": id, "R": id}`` as recorded (R9), FLOOR (-1) for the
        floor; None while the triangle has not rested yet.
    dependents : tuple of int
        The triangles that recorded this one as a constraint: they go on
        the unstable list when it leaves (R10).
    unstable : bool
        Whether it waits on the unstable list (R11).

    Examples
    --------
    >>> from triclast.state import State
    >>> info = triangle(State.solid(2, 1), 0)
    >>> info.id, info.area, info.constraints, info.unstable
    (0, Fraction(1, 2), None, False)
    """

    id: int
    r: int
    leg: float
    vertices: tuple[Point, Point, Point]
    area: Fraction
    constraints: dict[str, int] | None
    dependents: tuple[int, ...]
    unstable: bool

    def __str__(self) -> str:
        p, q, r = (fmt_point(v) for v in self.vertices)
        cons = "not recorded" if self.constraints is None else ", ".join(
            f"{k} {_who(v)}" for k, v in self.constraints.items())
        deps = ", ".join(map(str, self.dependents)) or "none"
        flag = " (on the unstable list)" if self.unstable else ""
        return (f"triangle {self.id}{flag}: generation {self.r}, leg {self.leg:g}, area {_fq(self.area)}, "
                f"P={p} Q={q} R={r}; constraints: {cons}; recorded by: {deps}")


def triangle(obj: State | Simulation, tid: int) -> TriangleInfo:
    """Everything the state records about triangle *tid*.

    Parameters
    ----------
    obj : State or Simulation
    tid : int

    Returns
    -------
    TriangleInfo

    Examples
    --------
    >>> from triclast.state import State
    >>> from triclast.effects import Falling
    >>> from triclast.simulation import Simulation
    >>> sim = Simulation(State.solid(2, 2), effects=[Falling()]); sim.start()
    >>> print(triangle(sim, 1))  # doctest: +NORMALIZE_WHITESPACE
    triangle 1: generation 0, leg 1, area 1/2, P=(0, 1) Q=(0, 0) R=(1, 1); constraints: D the floor, L the floor,
    R the floor; recorded by: 4, 5, 6, 7
    """
    st = _state(obj)
    t = triangle_of(st, tid)
    cons = None if t.cons is None else dict(zip(DIRECTION_NAMES, t.cons))
    return TriangleInfo(t.id, t.r, t.leg, t.vertices(), t.area, cons, dependents(st, tid), tid in st.queued)


def constraints(obj: State | Simulation, tid: int) -> dict[str, int] | None:
    """The recorded constraints of *tid* (R9).

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state is read.
    tid : int
        The triangle.

    Returns
    -------
    dict of str to int, or None
        ``{"D": id, "L": id, "R": id}``, FLOOR (-1) for the floor; None while
        nothing is recorded.

    Examples
    --------
    >>> from triclast.state import State, FLOOR
    >>> from triclast.effects import Falling
    >>> from triclast.simulation import Simulation
    >>> sim = Simulation(State.solid(2, 2), effects=[Falling()]); sim.start()
    >>> constraints(sim, 0) == {"D": FLOOR, "L": FLOOR, "R": FLOOR}, constraints(sim, 4)
    (True, {'D': 0, 'L': 1, 'R': 0})
    """
    t = triangle_of(_state(obj), tid)
    return None if t.cons is None else dict(zip(DIRECTION_NAMES, t.cons))


def dependents(obj: State | Simulation, tid: int) -> tuple[int, ...]:
    """Ids (ascending) of the triangles that recorded *tid* as a constraint: those R10 vacates.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state is read.
    tid : int
        The triangle.

    Returns
    -------
    tuple of int
        The dependents, ascending.

    Examples
    --------
    >>> from triclast.state import State
    >>> from triclast.effects import Falling
    >>> from triclast.simulation import Simulation
    >>> sim = Simulation(State.solid(2, 2), effects=[Falling()]); sim.start()
    >>> dependents(sim, 0), dependents(sim, 7)
    ((4, 6), ())
    """
    st = _state(obj)
    triangle_of(st, tid)
    return tuple(sorted(st.dependents.get(tid, ())))


# --------------------------------------------------------------- neighbours
@dataclass(frozen=True)
class Neighbour:
    """Another triangle (or one of its images) near a triangle (:func:`neighbours`).

    Parameters
    ----------
    id : int
        The other triangle.
    image : int
        k of the image ``B + k W`` that is near (0 for the stored position).
    sqdist : Fraction
        Exact squared distance in real units.

    Examples
    --------
    >>> from triclast.state import State
    >>> neighbours(State.solid(2, 2), 0, within=1)[-1]       # the farthest: an image shifted by W
    Neighbour(id=5, image=1, sqdist=Fraction(1, 1))
    """

    id: int
    image: int
    sqdist: Fraction


def neighbours(obj: State | Simulation, tid: int, within: Fraction | int | str = 0) -> list[Neighbour]:
    """The triangles (and images) at distance <= *within* of *tid*, nearest first, exact.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state is read.
    tid : int
        The triangle.
    within : number
        A distance in real units (exact: ints, Fractions or 'num/den');
        the default 0 lists the triangles that touch *tid*.

    Returns
    -------
    list of Neighbour
        Sorted by squared distance, then id, then image.

    Raises
    ------
    ValueError
        For a negative *within*.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 1)            # 4 triangles in a row of two squares
    >>> [(n.id, n.image, n.sqdist) for n in neighbours(st, 0)]
    [(1, 0, Fraction(0, 1)), (2, 0, Fraction(0, 1)), (2, 1, Fraction(0, 1)), (3, 0, Fraction(0, 1))]

    Triangle 2 touches 0 twice, corner to corner: at (0, 0), and through its
    image shifted by W at (1, 0).
    """
    st = _state(obj)
    t = triangle_of(st, tid)
    lim = Fraction(within)
    if lim < 0:
        raise ValueError(f"within must be >= 0, got {within!r}")
    one = st.one
    g = -(-lim.numerator * one // lim.denominator) + 1
    s = t.s
    wsc = st.Wsc
    out: list[Neighbour] = []
    lim2 = lim * lim * one * one
    for b, ox in st.neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g)):
        if b is t:
            continue
        num, den = sqdist_ratio(t.c, b.c, ox)
        if num * lim2.denominator <= lim2.numerator * den:
            out.append(Neighbour(b.id, ox // wsc, Fraction(num, den * one * one)))
    out.sort(key=lambda n: (n.sqdist, n.id, n.image))
    return out


# ------------------------------------------------------------------- sweeps
@dataclass(frozen=True)
class Sweep:
    """One direction of R7 for one triangle: how far it can fall and what stops it (:func:`sweep`).

    Parameters
    ----------
    id : int
        The falling triangle.
    direction : str
        "D", "L" or "R" (R6).
    drop : Fraction
        maxfall: the largest vertical drop s without overlapping (R7).
    blocker : int
        What R9 records for this direction: FLOOR, or the smallest id that
        stops the fall.
    blockers : tuple of int
        Every obstacle that stops it at that drop (FLOOR first, then ids
        ascending): all of them touch the triangle once it has fallen.
    end : tuple of 3 points
        P, Q, R after falling *drop* (not normalised into [0, W)).
    contacts : tuple of (int, int, tuple of points)
        For each obstacle: (id or FLOOR, image k, the common points of the
        two closed shapes at the end of the fall, as 1 point or the 2 ends
        of a segment).

    Examples
    --------
    >>> from triclast.state import State
    >>> s = sweep(State.solid(2, 2), 4, "D")
    >>> s.drop, s.blocked, s.blocker, str(s)
    (Fraction(0, 1), True, 0, 'D: blocked by 0 (also 1) at (1, 1)')
    """

    id: int
    direction: str
    drop: Fraction
    blocker: int
    blockers: tuple[int, ...]
    end: tuple[Point, ...]
    contacts: tuple[tuple[int, int, tuple[Point, ...]], ...]

    @property
    def blocked(self) -> bool:
        """True when the triangle cannot move at all in this direction (maxfall = 0)."""
        return self.drop == 0

    def __str__(self) -> str:
        if self.blocker == FLOOR:
            pts = [pt for b, _, pt in self.contacts if b == FLOOR]
        else:
            pts = [pt for b, _, pt in self.contacts if b == self.blocker]
        where = " at " + "-".join(fmt_point(p) for p in pts[0]) if pts and pts[0] else ""
        others = [b for b in self.blockers if b != self.blocker]
        also = f" (also {', '.join(_who(b) for b in others)})" if others else ""
        if self.blocked:
            return f"{self.direction}: blocked by {_who(self.blocker)}{also}{where}"
        return f"{self.direction}: falls {_fq(self.drop)} to {_who(self.blocker)}{also}{where}"


def sweep(obj: State | Simulation, tid: int, direction: str | int) -> Sweep:
    """maxfall of *tid* in one direction (R7), every obstacle that ends it and where they touch.

    The drop and the recorded blocker are those of
    :meth:`~triclast.effects.falling.Falling.maxfall`; the other obstacles
    at the same drop and the contact points are found with the same exact
    sweep (the state's kernel, :meth:`~triclast.effects.falling.Falling.sweep`).

    Parameters
    ----------
    obj : State or Simulation
    tid : int
    direction : {"D", "L", "R"} or {0, 1, 2}

    Returns
    -------
    Sweep

    Examples
    --------
    Two supports under one falling triangle, both reached after a drop of
    2: the smaller id is recorded (R9), the other is listed too.

    >>> from triclast.scene import build_hand_made
    >>> st = build_hand_made(4, 6, [((1, 1), (1, 0), (2, 1)), ((2, 0), (2, 1), (1, 0)), ((2, 3), (2, 4), (1, 3))])
    >>> s = sweep(st, 2, "D")
    >>> s.drop, s.blocker, s.blockers
    (Fraction(2, 1), 0, (0, 1))
    >>> print(s)
    D: falls 2 to 0 (also 1) at (1, 1)-(2, 1)
    """
    st = _state(obj)
    t = triangle_of(st, tid)
    d = direction_index(direction)
    # a fresh effect: a simulation's own one keeps a candidate cache we must not disturb
    res = Falling.detached(st).sweep(t, d)
    drop2 = res.drop2
    dx, dy = DISPLACEMENT[d]
    den = 2 * st.one
    # work at twice the scale: a diagonal drop may be half an odd number of units
    moved = tuple(2 * v for v in t.c)
    moved = (moved[0] + dx * drop2, moved[1] + dy * drop2, moved[2] + dx * drop2, moved[3] + dy * drop2,
             moved[4] + dx * drop2, moved[5] + dy * drop2)
    mp = _pts(moved)
    found: list[tuple[int, int, tuple[Point, ...]]] = []
    if res.floor:
        ys = sorted(p for p in mp if p[1] == 0)
        found.append((FLOOR, 0, _frac_pts((ys[0], ys[-1]) if len(ys) > 1 else ys, den)))
    for bid, ox in res.blockers:
        bp = _pts(tuple(2 * v for v in st[bid].c), 2 * ox)
        found.append((bid, ox // st.Wsc, _frac_pts(_touching_set(mp, bp), den)))
    ids: list[int] = []
    for b, _, _ in found:
        if b not in ids:
            ids.append(b)
    end = _frac_pts(mp, den)
    return Sweep(t.id, DIRECTION_NAMES[d], Fraction(drop2, den), res.blocker, tuple(ids), end, tuple(found))


def sweeps(obj: State | Simulation, tid: int) -> tuple[Sweep, ...]:
    """The three sweeps of *tid*, in the order D, L, R (see :func:`sweep`).

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state is read.
    tid : int
        The triangle.

    Returns
    -------
    tuple of 3 Sweep
        D, L and R.

    Examples
    --------
    >>> from triclast.state import State
    >>> [s.blocker for s in sweeps(State.solid(2, 2), 5)]    # upper row: rests on the lower row
    [1, 3, 1]
    """
    return tuple(sweep(obj, tid, d) for d in (0, 1, 2))


def why_blocked(obj: State | Simulation, tid: int) -> str:
    """A one-line explanation of whether *tid* can fall and what blocks it in each direction.

    A triangle rests (R11) when it is blocked in all three directions; the
    line then lists the constraints R9 records.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state is read.
    tid : int
        The triangle.

    Returns
    -------
    str
        "triangle N rests: ..." or "triangle N can fall: ...", a clause per
        direction (or "it touches the floor", R7).

    Examples
    --------
    >>> from triclast.state import State
    >>> print(why_blocked(State.solid(2, 2), 5))
    triangle 5 rests: D blocked by 1 (also 4); L blocked by 3 (also 6); R blocked by 1 (also 4, 7)
    >>> print(why_blocked(State.solid(2, 2), 0))
    triangle 0 rests: it touches the floor
    """
    st = _state(obj)
    t = triangle_of(st, tid)
    if t.on_floor():
        return f"triangle {tid} rests: it touches the floor"
    parts: list[str] = []
    ok = True
    for s in sweeps(st, tid):
        ok = ok and s.blocked
        if s.blocked:
            others = [b for b in s.blockers if b != s.blocker]
            also = f" (also {', '.join(_who(b) for b in others)})" if others else ""
            parts.append(f"{s.direction} blocked by {_who(s.blocker)}{also}")
        else:
            parts.append(f"{s.direction} falls {_fq(s.drop)} to {_who(s.blocker)}")
    return f"triangle {tid} {'rests' if ok else 'can fall'}: " + "; ".join(parts)


# ----------------------------------------------------------------- contacts
@dataclass(frozen=True)
class Contact:
    """One coordination contact of R15 (:func:`contacts`).

    Parameters
    ----------
    id : int
        The other triangle.
    image : int
        k of the image ``B + k W`` in contact.
    kind : str
        "edge-edge", "edge-corner" or "corner-corner"
        (:func:`triclast.kernel.contact.contact_kind`).
    sqdist : Fraction
        Exact squared distance in real units (0 when they touch).

    Examples
    --------
    >>> from triclast.state import State
    >>> contacts(State.solid(2, 1), 0)[0]
    Contact(id=1, image=0, kind='edge-edge', sqdist=Fraction(0, 1))
    """

    id: int
    image: int
    kind: str
    sqdist: Fraction


def _contact_candidates(st: State, t: Tri, eps: Fraction) -> list[tuple[Tri, int]]:
    g = margin(t.r, st.scale, eps)
    s = t.s
    return st.neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g))


def contacts(obj: State | Simulation, tid: int, eps: Fraction | int | str | None = None) -> list[Contact]:
    """The contacts of *tid* that R15 counts, with their kind; the floor is not one.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state (and fracture eps) is read.
    tid : int
        The triangle.
    eps : Fraction, int or str, optional
        The relative tolerance; default the simulation's fracture eps, or
        R15's 1/10**6.

    Returns
    -------
    list of Contact
        Sorted by id then image; a triangle touching through two images
        appears twice but counts once in :func:`coordination`.

    Examples
    --------
    >>> from triclast.state import State
    >>> [(c.id, c.kind) for c in contacts(State.solid(3, 2), 0)]  # doctest: +NORMALIZE_WHITESPACE
    [(1, 'edge-edge'), (2, 'corner-corner'), (3, 'edge-edge'), (4, 'corner-corner'), (6, 'corner-corner'),
     (8, 'corner-corner'), (9, 'corner-corner')]
    """
    st = _state(obj)
    t = triangle_of(st, tid)
    e = _eps(obj, eps)
    out: list[Contact] = []
    sc = st.scale
    norm = st.one * st.one
    for b, ox in _contact_candidates(st, t, e):
        if b is t:
            continue
        kind = contact_kind(t.c, b.c, ox, t.r, b.r, sc, e)
        if kind is not None:
            num, den = sqdist_ratio(t.c, b.c, ox)
            out.append(Contact(b.id, ox // st.Wsc, kind, Fraction(num, den * norm)))
    out.sort(key=lambda c: (c.id, c.image))
    return out


def coordination(obj: State | Simulation, tid: int, eps: Fraction | int | str | None = None) -> int:
    """R15's coordination number C of *tid*: distinct other triangles in contact.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state (and fracture eps) is read.
    tid : int
        The triangle.
    eps : Fraction, int or str, optional
        The relative tolerance (see :func:`contacts`).

    Returns
    -------
    int
        C (R16 uses C_eff = C if C >= 3, else 10).

    Examples
    --------
    >>> from triclast.state import State
    >>> coordination(State.solid(3, 2), 0), coordination(State.solid(3, 2), 1)
    (7, 9)
    """
    return len({c.id for c in contacts(obj, tid, eps)})


def coordination_numbers(obj: State | Simulation, eps: Fraction | int | str | None = None) -> dict[int, int]:
    """{id: C} for every triangle (R15), computed afresh and exactly.

    This never touches a simulation's own contact cache (its
    ``state.changed`` bookkeeping), so it is safe to call between passes.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state (and fracture eps) is read.
    eps : Fraction, int or str, optional
        The relative tolerance (see :func:`contacts`).

    Returns
    -------
    dict of int to int
        C of every triangle, by id.

    Examples
    --------
    >>> from triclast.state import State
    >>> sorted(set(coordination_numbers(State.solid(3, 2)).values()))
    [7, 9]
    """
    st = _state(obj)
    # a fresh graph: the simulation's own incremental one is left alone
    return Coordination(st, _eps(obj, eps), incremental=False).update()


def contact_graph(obj: State | Simulation, eps: Fraction | int | str | None = None) -> list[tuple[int, int, int, str]]:
    """Every contact of R15 once: a list of (a, b, image, kind) with a < b.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state (and fracture eps) is read.
    eps : Fraction, int or str, optional
        The relative tolerance (see :func:`contacts`).

    Returns
    -------
    list of (int, int, int, str)
        Sorted; *image* is the k of the image ``b + k W`` in contact with a.

    Examples
    --------
    >>> from triclast.state import State
    >>> g = contact_graph(State.solid(2, 1))
    >>> len(g), g[0]
    (8, (0, 1, 0, 'edge-edge'))
    >>> from collections import Counter
    >>> sorted(Counter(k for *_, k in g).items())
    [('corner-corner', 4), ('edge-edge', 4)]
    """
    st = _state(obj)
    e = _eps(obj, eps)
    sc = st.scale
    out: list[tuple[int, int, int, str]] = []
    for t in st:
        for b, ox in _contact_candidates(st, t, e):
            if b.id <= t.id:
                continue
            kind = contact_kind(t.c, b.c, ox, t.r, b.r, sc, e)
            if kind is not None:
                out.append((t.id, b.id, ox // st.Wsc, kind))
    out.sort()
    return out


# ------------------------------------------------------------------ summary
def describe(obj: State | Simulation, tid: int, eps: Fraction | int | str | None = None) -> str:
    """A printable report on *tid*: what is recorded, each sweep, each contact.

    Parameters
    ----------
    obj : State or Simulation
        The state, or the simulation whose state is read.
    tid : int
        The triangle.
    eps : Fraction, int or str, optional
        The relative tolerance of the contacts (see :func:`contacts`).

    Returns
    -------
    str
        Several lines: :class:`TriangleInfo`, the three sweeps, the contacts.

    Examples
    --------
    >>> from triclast.scene import build_hand_made
    >>> st = build_hand_made(4, 4, [((2, 0), (2, 1), (1, 0)), ((2, 1), (2, 2), (1, 1))])
    >>> print(describe(st, 1))
    triangle 1: generation 0, leg 1, area 1/2, P=(2, 1) Q=(2, 2) R=(1, 1); constraints: not recorded; recorded by: none
      D: blocked by 0 at (2, 1)
      L: falls 1 to the floor at (0, 0)-(1, 0)
      R: blocked by 0 at (2, 1)
      contacts (C = 1): 0 corner-corner
    """
    info = triangle(obj, tid)
    lines = [str(info)]
    for s in sweeps(obj, tid):
        lines.append(f"  {s}")
    cs = contacts(obj, tid, eps)
    n = len({c.id for c in cs})
    body = ", ".join(f"{c.id}{'' if c.image == 0 else f'[{c.image:+d}W]'} {c.kind}" for c in cs) or "none"
    lines.append(f"  contacts (C = {n}): {body}")
    return "\n".join(lines)


# ------------------------------------------------------------ pictures
_DIR_COLOURS = ("tab:blue", "tab:orange", "tab:green")
_KIND_COLOURS = {"edge-edge": "tab:blue", "edge-corner": "tab:orange", "corner-corner": "tab:green"}


def _window_polys(state: State, x0: float, y0: float, x1: float, y1: float) -> list[tuple[Tri, npt.NDArray[np.float64]]]:
    """[(Tri, float vertices)] of every triangle image meeting the window (any x, images included)."""
    one = state.one
    inv = 1.0 / one
    box = (math.floor(x0 * one) - 1, math.floor(y0 * one) - 1, math.ceil(x1 * one) + 1, math.ceil(y1 * one) + 1)
    out: list[tuple[Tri, npt.NDArray[np.float64]]] = []
    for t, ox in state.neighbours(box):
        c = t.c
        xy = np.array([[c[0] + ox, c[1]], [c[2] + ox, c[3]], [c[4] + ox, c[5]]], dtype=float) * inv
        out.append((t, xy))
    return out


def _frac_xy(points: Iterable[Sequence[Fraction]]) -> npt.NDArray[np.float64]:
    return np.array([[float(x), float(y)] for x, y in points])


def _hull(points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Convex hull (counter-clockwise) of a few float points: the region a straight sweep covers."""
    pts = sorted(set(map(tuple, points)))
    if len(pts) <= 2:
        return np.array(pts)

    def half(seq: Iterable[tuple[float, ...]]) -> list[tuple[float, ...]]:
        h: list[tuple[float, ...]] = []
        for p in seq:
            while len(h) >= 2 and (h[-1][0] - h[-2][0]) * (p[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (p[0] - h[-2][0]) <= 0:
                h.pop()
            h.append(p)
        return h

    lo, hi = half(pts), half(reversed(pts))
    return np.array(lo[:-1] + hi[:-1])


def draw_sweep(state: State | Simulation, tid: int, direction: str | int | None = None, ax: matplotlib.axes.Axes | None = None,
               zoom: bool = True, labels: bool = True) -> matplotlib.axes.Axes:
    """One triangle's sweep in each direction (R7): the path, the end, every blocker, the contact points.

    For each direction the swept region is shaded, the end position drawn
    dashed, the triangles that end the fall are filled red (darker: the
    one R9 records) and the common points at the end of the fall are
    marked: a dot for a point contact, a thick stroke for a segment.

    Parameters
    ----------
    state : State or Simulation
        The state, or the simulation whose state is drawn.
    tid : int
        The triangle.
    direction : {"D", "L", "R"}, optional
        One direction only; default all three.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on; default a new figure's.
    zoom : bool
        Frame the triangle's neighbourhood (the whole sample otherwise).
    labels : bool
        Write ids in the window.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, labelled x/d0 and y/d0.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.scene import build_hand_made
    >>> st = build_hand_made(4, 4, [((2, 0), (2, 1), (1, 0)), ((2, 1), (2, 2), (1, 1))])
    >>> ax = draw_sweep(st, 1)
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['D: blocked by 0 at (2, 1)', 'L: falls 1 to the floor at (0, 0)-(1, 0)', 'R: blocked by 0 at (2, 1)']
    >>> ax.get_xlabel(), ax.get_ylabel()   # lengths in d0
    ('$x/d_0$', '$y/d_0$')
    """
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Polygon


    state = _state(state)
    ax = plot.axes(ax)
    t = state[tid]
    found = sweeps(state, tid) if direction is None else (sweep(state, tid, direction),)
    start = _frac_xy(t.vertices())
    pts = [start] + [_frac_xy(s.end) for s in found]
    allxy = np.vstack(pts)
    if zoom:
        g = max(0.5, t.leg)
        x0, x1 = allxy[:, 0].min() - g, allxy[:, 0].max() + g
        y0, y1 = max(0.0, allxy[:, 1].min() - g), allxy[:, 1].max() + g
    else:
        x0, x1, y0, y1 = 0.0, float(state.W), 0.0, max(state.H, state.top() / state.one)
    win = _window_polys(state, x0, y0, x1, y1)
    # an empty (0, 3, 2) array is an empty vertex set to matplotlib; its stubs want a Sequence
    ax.add_collection(PolyCollection([xy for b, xy in win if b is not t] or np.zeros((0, 3, 2)),  # type: ignore[arg-type]
                                     facecolors="0.85", edgecolors="0.3", linewidths=0.5))
    w = state.W
    for s in found:
        d = "DLR".index(s.direction)
        col = _DIR_COLOURS[d]
        end = _frac_xy(s.end)
        for bid, k, _ in s.contacts:
            if bid == FLOOR:
                continue
            b = state[bid]
            bxy = _frac_xy(b.vertices()) + [k * w, 0.0]
            strong = bid == s.blocker
            ax.add_patch(Polygon(bxy, closed=True, fc="tab:red", alpha=0.75 if strong else 0.35, ec="k", lw=0.8))
        if s.drop:
            ax.add_patch(Polygon(_hull(np.vstack([start, end])), closed=True, fc=col, alpha=0.12, ec="none"))
        ax.add_patch(Polygon(end, closed=True, fc="none", ec=col, lw=1.4, ls="--", label=str(s)))
        for _, _, cp in s.contacts:
            xy = _frac_xy(cp)
            if len(xy) == 1:
                ax.plot(xy[:, 0], xy[:, 1], "o", ms=7, mfc=col, mec="k", zorder=5)
            elif len(xy) == 2:
                ax.plot(xy[:, 0], xy[:, 1], "-", lw=4, color=col, solid_capstyle="round", zorder=5)
    ax.add_patch(Polygon(start, closed=True, fc="gold", ec="k", lw=1.2, zorder=4))
    if labels:
        for b, xy in win:
            cx, cy = xy.mean(axis=0)
            if x0 <= cx <= x1 and y0 <= cy <= y1:
                ax.text(cx, cy, str(b.id), ha="center", va="center", fontsize=8, zorder=6,
                        fontweight="bold" if b is t else "normal")
    if y0 <= 0:
        ax.axhline(0, color="sienna", lw=2.5)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0 - (0.05 if y0 <= 0 else 0), y1)
    ax.set_aspect("equal")
    ax.set_xlabel(plot.X_LABEL)  # lengths in d0, as every picture of a sample
    ax.set_ylabel(plot.Y_LABEL)
    ax.legend(fontsize=7, loc="upper right")
    import textwrap

    title = why_blocked(state, tid) if direction is None else f"triangle {tid}, {found[0].direction}"
    ax.set_title("\n".join(textwrap.wrap(title, 60)), fontsize=8)
    return ax


def draw_contacts(state: State | Simulation, ax: matplotlib.axes.Axes | None = None,
                  eps: fractions.Fraction | int | str | None = None, show_sample: bool = True,
                  labels: bool = False) -> matplotlib.axes.Axes:
    """The contacts of R15 as a graph: a node per triangle, an edge per contact, coloured by kind.

    Nodes sit at the centroids and are shaded by the coordination number
    C; an edge through the wrap-around is drawn on both sides of the seam.

    Parameters
    ----------
    state : State or Simulation
        The state, or the simulation whose state (and fracture eps) is drawn.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on; default a new figure's.
    eps : Fraction, optional
        The tolerance (default the simulation's, or 1/10**6).
    show_sample : bool
        Draw the triangles faintly underneath.
    labels : bool
        Write C next to each node.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from triclast.state import State
    >>> ax = draw_contacts(State.solid(2, 1))
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['edge-edge (4)', 'corner-corner (4)']
    """
    from matplotlib.collections import LineCollection


    obj = state
    state = _state(state)
    ax = plot.axes(ax)
    if show_sample:
        plot.draw_sample(state, ax=ax, color_by=None, edgecolor="0.6", linewidth=0.3, frame=False)
        for coll in ax.collections:
            coll.set_alpha(0.35)
    w = state.W
    one = 3 * state.one  # int / int is correctly rounded at any scale (1.0 / 2**S overflows past S = 1023)
    cen = {t.id: np.array([(t.c[0] + t.c[2] + t.c[4]) / one, (t.c[1] + t.c[3] + t.c[5]) / one]) for t in state}
    graph = contact_graph(obj, eps)
    for kind in ("edge-edge", "edge-corner", "corner-corner"):
        segs = []
        for a, b, k, kd in graph:
            if kd != kind:
                continue
            pa, pb = cen[a], cen[b] + [k * w, 0.0]
            for shift in (-w, 0, w):
                segs.append([pa + [shift, 0.0], pb + [shift, 0.0]])
        n = sum(1 for *_, kd in graph if kd == kind)
        if n:
            ax.add_collection(LineCollection(segs, colors=_KIND_COLOURS[kind], linewidths=1.2, label=f"{kind} ({n})"))
    cs = coordination_numbers(obj, eps)
    xy = np.array([cen[i] for i in cs]) if cs else np.zeros((0, 2))
    vals = np.array([cs[i] for i in cs], dtype=float)
    xy_in = xy.copy()
    if len(xy_in):
        xy_in[:, 0] %= w
    sc = ax.scatter(xy_in[:, 0], xy_in[:, 1], c=vals, cmap="plasma", s=14, zorder=3, edgecolors="k", linewidths=0.3)
    if labels:
        for (x, y), c in zip(xy_in, vals):
            ax.text(x, y, f" {int(c)}", fontsize=6, va="bottom")
    ax.figure.colorbar(sc, ax=ax, label="coordination number C", shrink=0.6)
    ax.set_xlim(0, w)
    ax.set_ylim(0, max(state.H, state.top() / state.one))
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    return ax
