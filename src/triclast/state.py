"""The state of a sample: triangles by id, constraints, the unstable list.

Coordinates are integers at the state's *scale* S (a coordinate n stands
for n / 2**S, see :mod:`triclast.kernel.dyadic`).  When an operation needs
a finer scale, :meth:`State.rescale` doubles every integer; nothing is ever
rounded.

Examples
--------
>>> st = State.solid(2, 1)
>>> len(st), st.scale, [t.id for t in st]
(4, 0, [0, 1, 2, 3])
>>> st[2].vertices()       # lower "/" of the last column, shifted by -W (R3, R5)
((Fraction(0, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1)), (Fraction(-1, 1), Fraction(0, 1)))
"""

from __future__ import annotations

import math
from bisect import bisect_left
from collections import deque
from collections.abc import Iterator
from fractions import Fraction
from typing import TYPE_CHECKING, Self, TypeAlias, cast, overload

from triclast.display import state_svg, tri_svg
from triclast.errors import InvariantError, NoSuchTriangle, PrecisionError, SceneError
from triclast.index import SpatialIndex
from triclast.kernel import dyadic
from triclast.kernel.exact import EXACT
from triclast.kernel.protocol import Kernel
from triclast.kernel.triangle import (
    Coords,
    Supports,
    area2,
    generation,
    scale_coords,
    shape_error,
    shift_supports,
    supports,
    translate,
)

if TYPE_CHECKING:  # Shapely is imported only when a polygon is asked for
    import shapely.geometry

# the type aliases (Pair, Box, Cons, Vertices) are not in __all__: a signature shows what they stand for
__all__ = ["State", "Tri", "FLOOR", "PATTERNS", "MAX_ID", "square_halves", "require_state"]

#: the constraint recorded for a triangle that touches the floor (R9)
FLOOR = -1

#: the two diagonals that split the solid array's squares (R5)
PATTERNS = ("/", "\\")

#: ids are below this: the index holds them as 64-bit integers, and a state adds ids from there on
MAX_ID = 2**62

#: A box ``(x0, y0, x1, y1)`` in the state's numbers (integers at its scale), as :meth:`State.neighbours` takes it.
Box: TypeAlias = tuple[int, int, int, int]
#: The constraints (D, L, R) recorded for a triangle (R9): each a triangle id or :data:`FLOOR`.
Cons: TypeAlias = tuple[int, int, int]
#: A triangle's vertices ``((Px, Py), (Qx, Qy), (Rx, Ry))`` as exact Fractions.
Vertices: TypeAlias = tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction], tuple[Fraction, Fraction]]


def square_halves(i: int, j: int, pattern: str, one: int = 1) -> tuple[Coords, Coords]:
    r"""The two triangles of square [i, i+1] x [j, j+1] split by *pattern* (R5): (lower, upper).

    Parameters
    ----------
    i, j : int
        The square's column and row.
    pattern : {"/", "\\"}
        The diagonal that splits it.
    one : int
        The state's unit, ``2**scale``: the coordinates come at that scale.

    Returns
    -------
    (tuple of 6 int, tuple of 6 int)
        The lower and upper triangles' (Px, Py, Qx, Qy, Rx, Ry), P the right
        angle, counter-clockwise (R2); not yet normalised by R3.

    Raises
    ------
    SceneError
        For a pattern other than "/" and "\\".

    Examples
    --------
    >>> square_halves(0, 0, "/")
    ((1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1))
    >>> square_halves(1, 2, "\\", one=2)
    ((2, 4, 4, 4, 2, 6), (4, 6, 2, 6, 4, 4))
    """
    x0, y0, x1, y1 = i * one, j * one, (i + 1) * one, (j + 1) * one
    if pattern == "/":
        return (x1, y0, x1, y1, x0, y0), (x0, y1, x0, y0, x1, y1)
    if pattern == "\\":
        return (x0, y0, x1, y0, x0, y1), (x1, y1, x0, y1, x1, y0)
    raise SceneError(f"pattern must be '/' or '\\\\', not {pattern!r}")


class Tri:
    """One triangle of a state.

    Made by :meth:`State.add` (never by hand: the state indexes it).

    Parameters
    ----------
    tid : int
        Its id.
    r : int
        Its generation (R1).
    c : tuple of 6 int
        (px, py, qx, qy, rx, ry) at the state's scale.
    state : State
        The state that holds it.

    Attributes
    ----------
    id : int
        Its id (R5: never reused).
    r : int
        Generation (R1): the leg is 2**(-r/2).
    c : tuple of 6 int
        (px, py, qx, qy, rx, ry) at the state's scale.
    s : tuple of 8 int
        Supports (see :mod:`triclast.kernel.sweep`).
    cons : tuple of 3 int or None
        Recorded constraints (D, L, R): a triangle id or FLOOR (R9).

    Examples
    --------
    >>> t = State.solid(2, 1)[0]
    >>> t.id, t.r, t.c, t.area, t.cons
    (0, 0, (1, 0, 1, 1, 0, 0), Fraction(1, 2), None)
    """

    __slots__ = ("id", "r", "c", "s", "cons", "_state")

    id: int
    r: int
    c: Coords
    s: Supports
    cons: Cons | None
    _state: State

    def __init__(self, tid: int, r: int, c: Coords, state: State) -> None:
        self.id = tid
        self.r = r
        self.c = c
        self.s = supports(c)
        self.cons = None
        self._state = state

    def __repr__(self) -> str:
        p, q, r = self.vertices()
        return f"<Tri {self.id} r={self.r} P={_pt(p)} Q={_pt(q)} R={_pt(r)}>"

    def _repr_svg_(self) -> str:
        """Jupyter: the triangle in its neighbourhood (see :func:`triclast.display.tri_svg`)."""
        return tri_svg(self)

    def vertices(self) -> Vertices:
        """The vertices P (the right angle), Q, R, counter-clockwise (R2), exact.

        Returns
        -------
        tuple of 3 (Fraction, Fraction)
            ``((Px, Py), (Qx, Qy), (Rx, Ry))`` in d0.

        Examples
        --------
        >>> st = State.solid(2, 1); st.rescale(1)
        >>> st[2].vertices()                       # R3: stored with 0 <= Px < W
        ((Fraction(0, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1)), (Fraction(-1, 1), Fraction(0, 1)))
        """
        sc = self._state.scale
        c = self.c
        f = dyadic.to_fraction
        return ((f(c[0], sc), f(c[1], sc)), (f(c[2], sc), f(c[3], sc)), (f(c[4], sc), f(c[5], sc)))

    @property
    def polygon(self) -> shapely.geometry.Polygon:
        """The Shapely polygon (float64, exact or PrecisionError; see :mod:`triclast.kernel.shapely_`)."""
        from triclast.kernel.shapely_ import polygon

        return polygon(self)

    @property
    def box(self) -> tuple[float, float, float, float]:
        """A float box (x0, y0, x1, y1) in real units that surely contains the triangle (rounded outward).

        For tools that hand triangles to a float library (the Shapely
        kernel's STRtree); the engine's own index files exact integers.
        Raises PrecisionError past float64's range.

        >>> State.solid(2, 1)[0].box == (math.nextafter(0.0, -1), math.nextafter(0.0, -1), math.nextafter(1.0, 2), math.nextafter(1.0, 2))
        True
        """
        s = self.s
        st = self._state
        one = st.one if st.kernel.native else 1
        try:
            return (math.nextafter(s[0] / one, -math.inf), math.nextafter(s[2] / one, -math.inf),
                    math.nextafter(s[1] / one, math.inf), math.nextafter(s[3] / one, math.inf))
        except OverflowError:
            raise PrecisionError(f"triangle {self.id} lies beyond the float64 range (|x|, |y| < 2**1024)") from None

    @property
    def area(self) -> Fraction:
        """Exact area (a Fraction)."""
        return Fraction(area2(self.c), 2 << (2 * self._state.scale))

    @property
    def leg(self) -> float:
        """Leg length d = 2**(-r/2) as a float (the Weibull size, R1)."""
        leg: float = 2.0 ** (-self.r / 2)  # a positive base: a float (typeshed cannot say so)
        return leg

    @property
    def bottom(self) -> Fraction:
        """The lowest y (exact)."""
        return dyadic.to_fraction(self.s[2], self._state.scale)

    @property
    def top(self) -> Fraction:
        """The highest y (exact)."""
        return dyadic.to_fraction(self.s[3], self._state.scale)

    def on_floor(self) -> bool:
        """Whether the triangle touches the floor y = 0 (R7: then it is blocked in all three directions).

        Returns
        -------
        bool
            True when its lowest point is at y = 0.

        Examples
        --------
        >>> st = State.solid(2, 2)
        >>> st[0].on_floor(), st[4].on_floor()
        (True, False)
        """
        return self.s[2] == 0


#: A triangle and the shift ``ox`` (in the state's numbers) of its image, as the index proposes it.
Pair: TypeAlias = tuple[Tri, int]


def _generation(c: Coords) -> int:
    """r of a triangle held in a non-native kernel's numbers (its squared leg is 2**-r exactly)."""
    leg2 = Fraction(c[2] - c[0]) ** 2 + Fraction(c[3] - c[1]) ** 2
    return leg2.denominator.bit_length() - leg2.numerator.bit_length()


@overload
def _shr(v: Coords, bits: int) -> Coords: ...
@overload
def _shr(v: Supports, bits: int) -> Supports: ...
def _shr(v: tuple[int, ...], bits: int) -> tuple[int, ...]:
    """Coordinates (or supports) at a scale *bits* coarser (their trailing bits are zeros)."""
    return tuple(x >> bits for x in v)


def _pt(p: tuple[Fraction, Fraction]) -> str:
    return f"({p[0]},{p[1]})"


class State:
    """Triangles by id, their constraints, the unstable list, and the kernel that does their geometry.

    Parameters
    ----------
    width, height : int
        W (the period in x, >= 2) and H (the sample height of R12/R13).
    scale : int
        Initial number of fractional bits S.
    kernel : triclast.kernel.protocol.Kernel, optional
        The geometry every effect asks (default the exact kernel).  A
        native kernel keeps integers at the shared scale; another keeps its
        own numbers at scale 0 (the accuracy modes, :mod:`triclast.kernel.modes`).

    Attributes
    ----------
    kernel : Kernel
        Chosen once, here: effects attach to it, they never bring their own.
    tris : dict of int to Tri
        The triangles by id, in the order they were added (iterating the
        state goes through them).
    dependents : dict of int to set of int
        The reverse of the recorded constraints (R9): a triangle's id to the
        ids of the triangles that recorded it as a blocker, what
        :meth:`vacate` reads (R10).
    unstable : collections.deque of int
        The unstable list of R11, the first to be taken first (:meth:`pop`).
    queued : set of int
        The ids on the unstable list, so that none is listed twice.

    Examples
    --------
    >>> st = State(4, 3, scale=1)
    >>> t = st.add((2, 0, 2, 2, 0, 0))            # P = (1, 0), Q = (1, 1), R = (0, 0) at scale 2**-1
    >>> len(st), t.id, t.r, t.area, st
    (1, 0, 0, Fraction(1, 2), <State W=4 H=3 triangles=1 scale=2^-1 unstable=0>)
    """

    def __init__(self, width: int, height: int, scale: int = 0, kernel: Kernel | None = None) -> None:
        if isinstance(width, bool) or not isinstance(width, int) or width < 2:
            raise SceneError(f"width W must be an integer >= 2 (R3), got {width!r}"[:200])
        if isinstance(height, bool) or not isinstance(height, int) or height < 1:
            raise SceneError(f"height H must be an integer >= 1, got {height!r}"[:200])
        if isinstance(scale, bool) or not isinstance(scale, int) or scale < 0:
            raise SceneError(f"scale must be an integer >= 0 (coordinates are integers over 2**scale), got {scale!r}"[:200])
        self.kernel: Kernel = EXACT if kernel is None else kernel
        if not self.kernel.native and scale:
            raise SceneError(f"a {self.kernel.name} state holds its own numbers at scale 0, not 2^-{scale}")
        self.W = width
        self.H = height
        self.scale = scale
        self.one = 1 << scale
        self.Wsc = width << scale
        self.tris: dict[int, Tri] = {}
        self.next_id = 0
        self.dependents: dict[int, set[int]] = {}
        self.unstable: deque[int] = deque()
        self.queued: set[int] = set()
        self.index = SpatialIndex(self)
        # ascending ids, kept up to date once something asked for the k-th (the removal of R12)
        self._order: list[int] | None = None
        #: bumped by every rescale: integers held outside the state are stale
        self.epoch = 0
        #: ids added, removed or moved since a consumer last cleared it (cached contacts);
        #: None until a consumer asks for it (:meth:`track_changes`), so a run without one keeps nothing
        self.changed: set[int] | None = None
        #: every set that receives changed ids: :attr:`changed` and the sets handed out by :meth:`watch`
        self._sinks: tuple[set[int], ...] = ()

    # ------------------------------------------------------------------ access
    def __len__(self) -> int:
        return len(self.tris)

    def __iter__(self) -> Iterator[Tri]:
        return iter(self.tris.values())

    def __getitem__(self, tid: int) -> Tri:
        try:
            return self.tris[tid]
        except (KeyError, TypeError):
            raise NoSuchTriangle(f"there is no triangle {tid!r} in this state") from None

    def __contains__(self, tid: object) -> bool:
        return tid in self.tris

    def ids(self) -> list[int]:
        """The ids in ascending order (new ids are always the largest, so dict order is id order).

        Returns
        -------
        list of int
            Every triangle's id.

        Examples
        --------
        >>> st = State.solid(2, 1); _ = st.split(1)
        >>> st.ids()
        [0, 2, 3, 4, 5]
        """
        return list(self.tris)

    def __repr__(self) -> str:
        kind = f"scale=2^-{self.scale}" if self.kernel.native else self.kernel.label
        return f"<State W={self.W} H={self.H} triangles={len(self)} {kind} unstable={len(self.unstable)}>"

    def _repr_svg_(self) -> str:
        """Jupyter: the sample as SVG, size-capped (see :func:`triclast.display.state_svg`)."""
        return state_svg(self)

    # ---------------------------------------------------------------- building
    @classmethod
    def solid(cls, nx: int = 10, ny: int = 10, pattern: str = "/", kernel: Kernel | None = None) -> Self:
        r"""The solid array of R5: nx x ny unit squares, each split by *pattern*; ids row by row from the bottom.

        Parameters
        ----------
        nx, ny : int
            Squares across (W = nx, >= 2) and up (H = ny, >= 1).
        pattern : {"/", "\\"}
            The diagonal of every square (R5).
        kernel : triclast.kernel.protocol.Kernel, optional
            The kernel of the state (default exact).

        Returns
        -------
        State
            ``2 nx ny`` triangles of generation 0, no constraints recorded.

        Examples
        --------
        >>> st = State.solid(3, 2, "\\")
        >>> len(st), st.W, st.H, st[0].c, st[1].c
        (12, 3, 2, (0, 0, 1, 0, 0, 1), (1, 1, 0, 1, 1, 0))
        """
        if not isinstance(nx, int) or nx < 2:
            raise SceneError(f"nx must be an integer >= 2, got {nx!r}")
        if not isinstance(ny, int) or ny < 1:
            raise SceneError(f"ny must be an integer >= 1, got {ny!r}")
        st = cls(nx, ny, kernel=kernel)
        for j in range(ny):
            st.add_row(j, pattern)
        return st

    def add_row(self, j: int, pattern: str) -> list[int]:
        r"""Add the 2 W triangles of row [0, W] x [j, j+1] (R5's order, R12's replenishment).

        Parameters
        ----------
        j : int
            The row (its bottom at y = j).
        pattern : {"/", "\\"}
            The diagonal of its squares.

        Returns
        -------
        list of int
            The new triangles' ids, in order.

        Examples
        --------
        >>> st = State.solid(2, 1)
        >>> st.add_row(1, "/"), st.top()
        ([4, 5, 6, 7], 2)
        """
        ids = []
        for i in range(self.W):
            for c in square_halves(i, j, pattern, self.one):
                ids.append(self.add(c, 0).id)
        return ids

    def add(self, c: Coords, r: int | None = None, tid: int | None = None) -> Tri:
        """Add a triangle with coordinates *c* at the current scale; returns it.

        It is normalised (R3), indexed, and takes the next free id unless
        *tid* is given (which must be >= every id used so far).  Integer
        coordinates enter a non-native kernel's state as its own numbers.

        Without *r* (the way to build a state by hand) the coordinates are
        checked first: six integers (``n / 2**scale``: for fractions, use
        :func:`triclast.hand_made`), a triangle of the model (right
        isosceles, counter-clockwise, a leg of 2**(-r/2)) above the floor;
        TypeError or SceneError otherwise.  With *r* the caller (a split, a
        replenishment row) vouches for them.

        Parameters
        ----------
        c : tuple of 6 int
            (Px, Py, Qx, Qy, Rx, Ry) at the state's scale, P the right angle,
            counter-clockwise (R2).
        r : int, optional
            Its generation, when the caller vouches for *c*; None checks *c*
            and computes it.
        tid : int, optional
            Its id (a state read from a file); None takes the next free one.

        Returns
        -------
        Tri
            The new triangle.

        Raises
        ------
        TypeError, SceneError
            For coordinates that are not a triangle of the model, or an id
            below one used already.

        Examples
        --------
        >>> st = State(4, 4)
        >>> st.add((5, 0, 5, 1, 4, 0)).c                      # R3: shifted by -W
        (1, 0, 1, 1, 0, 0)
        >>> st.add((1, 1, 1, 1, 1, 1))
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: State.add: it has a zero-length leg
        """
        kernel = self.kernel
        if r is None:
            self._check_new(c, tid)
        if not kernel.native:
            c = kernel.coerce(c)
        if tid is None:
            tid = self.next_id
        elif tid < self.next_id:
            raise SceneError(f"triangle id {tid} is not above every id used so far ({self.next_id - 1}); ids are never reused")
        self.next_id = tid + 1
        if r is None:
            r = generation(c, self.scale) if kernel.native else _generation(c)
        k = c[0] // self.Wsc
        if k:
            c = translate(c, -k * self.Wsc, 0)
        t = Tri(tid, r, c, self)
        self.tris[tid] = t
        self.index.insert(t)
        if self._order is not None:
            self._order.append(tid)
        for w in self._sinks:
            w.add(tid)
        return t

    def _check_new(self, c: object, tid: object) -> None:
        """What :meth:`add` checks of a triangle given by hand (no generation)."""
        if not isinstance(c, (tuple, list)) or len(c) != 6:
            raise TypeError(f"State.add: c must be six integer coordinates (Px, Py, Qx, Qy, Rx, Ry), got {c!r}"[:300])
        bad = [v for v in c if isinstance(v, bool) or not isinstance(v, int)]
        if bad:
            raise TypeError(f"State.add: coordinates are integers n (the point n / 2**scale), got {type(bad[0]).__name__} "
                            f"{bad[0]!r}; for fractions build the state with triclast.hand_made"[:300])
        if tid is not None and (isinstance(tid, bool) or not isinstance(tid, int) or not 0 <= tid < MAX_ID):
            raise SceneError(f"State.add: tid must be an integer id in [0, 2**62), got {tid!r}"[:300])
        if self.kernel.native:
            why = shape_error(cast(Coords, tuple(c)))
            if why:
                raise SceneError(f"State.add: {why}")
            if min(c[1], c[3], c[5]) < 0:
                raise SceneError("State.add: it reaches below the floor y = 0")
            if generation(cast(Coords, tuple(c)), self.scale) < 0:
                raise SceneError("State.add: its legs are longer than 1; the model's triangles have r >= 0 (R1)")

    def split(self, tid: int, enqueue: bool = True) -> tuple[Tri, Tri]:
        """Replace *tid* by its children as a fracture does (R4, R10, R17); returns (A, B).

        The parent is vacated and removed, the children A = (M, P, Q) and
        B = (M, R, P) take the next two ids and are appended to the
        unstable list in that order.  The scale is refined first when the
        midpoint M needs one more bit.

        Parameters
        ----------
        tid : int
            The triangle to split.
        enqueue : bool
            False for a replay of a logged split: nothing is vacated or listed,
            only the triangles change.

        Returns
        -------
        (Tri, Tri)
            The children A and B, of generation r + 1.

        Examples
        --------
        >>> st = State.solid(2, 1)
        >>> a, b = st.split(0)
        >>> (a.id, b.id, a.r), a.area + b.area, list(st.unstable), st.scale
        ((4, 5, 1), Fraction(1, 2), [4, 5], 1)
        """
        t = self.tris[tid]
        kids = self.kernel.split(self, t.c)
        if enqueue:
            self.vacate(tid)
        self.remove(tid)
        a = self.add(kids[0], t.r + 1)
        b = self.add(kids[1], t.r + 1)
        if enqueue:
            self.push(a.id)
            self.push(b.id)
        return a, b

    def remove(self, tid: int) -> Tri:
        """Remove a triangle (the caller vacates it first, R10).

        Parameters
        ----------
        tid : int
            Its id.

        Returns
        -------
        Tri
            The removed triangle.

        Examples
        --------
        >>> st = State.solid(2, 1)
        >>> st.remove(1).id, st.ids(), 1 in st
        (1, [0, 2, 3], False)
        """
        t = self.tris.pop(tid)
        self.index.delete(tid)
        order = self._order
        if order is not None:
            del order[bisect_left(order, tid)]
        for w in self._sinks:
            w.add(tid)
        self._unrecord(t)
        self.dependents.pop(tid, None)
        return t

    # ---------------------------------------------------------------- geometry
    def reindex(self, t: Tri) -> None:
        """Bring the R-tree entry of *t* up to date after moves.

        Parameters
        ----------
        t : Tri
            A triangle of this state that :meth:`move` moved.

        Returns
        -------
        None

        Examples
        --------
        >>> st = State(4, 4); t = st.add((1, 2, 1, 3, 0, 2))
        >>> _ = st.move(t, 0, -2); st.reindex(t)
        >>> [u.id for u, ox in st.neighbours((0, 0, 1, 1))]
        [0]
        """
        self.index.update(t)

    def move(self, t: Tri, dx: int, dy: int) -> bool:
        """Translate *t* by (dx, dy) and normalise it (R3).

        The R-tree is not touched: call :meth:`reindex` when the triangle
        has finished moving.

        Parameters
        ----------
        t : Tri
            A triangle of this state.
        dx, dy : int
            The displacement, at the state's scale.

        Returns
        -------
        bool
            True if the move wrapped it around x (R3's shift by a multiple of W).

        Examples
        --------
        >>> st = State(4, 4); t = st.add((1, 2, 1, 3, 0, 2))
        >>> st.move(t, -2, -2), t.c
        (True, (3, 0, 3, 1, 2, 0))
        """
        c = translate(t.c, dx, dy)
        k = c[0] // self.Wsc
        if k:
            dx -= k * self.Wsc
            c = translate(c, -k * self.Wsc, 0)
        t.c = c
        t.s = shift_supports(t.s, dx, dy)
        for w in self._sinks:
            w.add(t.id)
        return k != 0

    def replace(self, t: Tri, c: Coords) -> None:
        """Give *t* new coordinates (normalised by R3, re-indexed).

        Parameters
        ----------
        t : Tri
            A triangle of this state.
        c : tuple of 6 int
            Its new coordinates at the state's scale (the caller vouches for them).

        Returns
        -------
        None

        Examples
        --------
        >>> st = State(4, 4); t = st.add((1, 0, 1, 1, 0, 0))
        >>> st.replace(t, (6, 1, 6, 2, 5, 1)); t.c, st.top()
        ((2, 1, 2, 2, 1, 1), 2)
        """
        k = c[0] // self.Wsc
        if k:
            c = translate(c, -k * self.Wsc, 0)
        t.c = c
        t.s = supports(c)
        self.reindex(t)
        for w in self._sinks:
            w.add(t.id)

    def rescale(self, bits: int = 1) -> None:
        """Refine the scale by *bits*: every integer is multiplied by 2**bits (exact; :attr:`epoch` is bumped).

        Parameters
        ----------
        bits : int
            The fractional bits to add.

        Returns
        -------
        None

        Raises
        ------
        InvariantError
            For a state in a non-native kernel's numbers (it has no scale).

        Examples
        --------
        >>> st = State.solid(2, 1); st.rescale(2)
        >>> st.scale, st[0].c, st[0].area, st.epoch
        (2, (4, 0, 4, 4, 0, 0), Fraction(1, 2), 1)
        """
        if not self.kernel.native:
            raise InvariantError(f"a {self.kernel.name} state has no scale to refine")
        self.scale += bits
        self.one <<= bits
        self.Wsc <<= bits
        for t in self.tris.values():
            t.c = scale_coords(t.c, bits)
            t.s = scale_coords(t.s, bits)
        self.epoch += 1

    def track_changes(self) -> set[int]:
        """Start (or keep) recording in :attr:`changed` the ids added, removed or moved; returns the set.

        A consumer that caches per-triangle answers (the incremental
        contact graph of R15) reads and clears it; nothing is recorded
        while no consumer asked.

        Returns
        -------
        set of int
            :attr:`changed` (the same set at every call).

        Examples
        --------
        >>> st = State.solid(2, 1)
        >>> changed = st.track_changes(); _ = st.remove(3)
        >>> changed, st.track_changes() is changed
        ({3}, True)
        """
        if self.changed is None:
            self.changed = set()
            self._sinks += (self.changed,)
        return self.changed

    def watch(self) -> set[int]:
        """A new set that receives, from now on, the ids added, removed or moved (the caller clears it).

        For a consumer of its own (the incremental layer profile), so that
        it does not share :attr:`changed` with the contact graph.

        Returns
        -------
        set of int
            The set, empty now.

        Examples
        --------
        >>> st = State.solid(2, 1); seen = st.watch()
        >>> _ = st.remove(1); st.move(st[2], 0, 1)
        False
        >>> sorted(seen), st.changed
        ([1, 2], None)
        """
        w: set[int] = set()
        self._sinks += (w,)
        return w

    def unwatch(self, w: set[int]) -> None:
        """Stop filling the set *w* handed out by :meth:`watch`.

        Parameters
        ----------
        w : set of int
            The set :meth:`watch` returned.

        Returns
        -------
        None

        Examples
        --------
        >>> st = State.solid(2, 1); seen = st.watch()
        >>> st.unwatch(seen); _ = st.remove(0)
        >>> seen
        set()
        """
        self._sinks = tuple(x for x in self._sinks if x is not w)

    def float64_exact(self) -> bool:
        """Whether every coordinate is exactly a float64 (what a float library can be handed without rounding).

        Returns
        -------
        bool
            True when each coordinate's integer over 2**scale fits float64's
            53-bit significand and its exponent range.

        Examples
        --------
        >>> st = State(2, 1, scale=60)
        >>> _ = st.add((1 << 60, 0, 1 << 60, 1 << 60, 0, 0)); st.float64_exact()
        True
        >>> _ = st.add(((1 << 60) + 1, 1 << 60, (1 << 60) + 1, 1 << 61, 1, 1 << 60)); st.float64_exact()
        False
        """
        if not self.kernel.native:
            return self.exact().float64_exact()
        sc = self.scale
        return all(dyadic.float64_exact(v, sc) for t in self.tris.values() for v in t.c)

    def bits_needed(self) -> int:
        """The number of fractional bits the coordinates really use (<= ``scale``).

        Returns
        -------
        int
            The smallest scale that holds every coordinate as an integer.

        Examples
        --------
        >>> st = State.solid(2, 1); st.rescale(3)
        >>> st.scale, st.bits_needed()
        (3, 0)
        >>> _ = st.split(0); st.bits_needed()
        1
        """
        acc = 0
        for t in self.tris.values():
            for v in t.c:
                acc |= v
        if acc == 0:
            return 0
        tz = (acc & -acc).bit_length() - 1
        return max(0, self.scale - tz)

    def compact(self) -> None:
        """Drop trailing zero bits common to all coordinates (the scale as small as possible; :attr:`epoch` bumped).

        Nothing changes for a state in a non-native kernel's numbers.

        Returns
        -------
        None

        Examples
        --------
        >>> st = State.solid(2, 1); st.rescale(3); st.compact()
        >>> st.scale, st[0].c
        (0, (1, 0, 1, 1, 0, 0))
        """
        if not self.kernel.native:
            return
        excess = self.scale - self.bits_needed()
        if excess > 0:
            self.scale -= excess
            self.one >>= excess
            self.Wsc >>= excess
            for t in self.tris.values():
                t.c = _shr(t.c, excess)
                t.s = _shr(t.s, excess)
            self.epoch += 1

    def top(self) -> int:
        """The highest point of all triangles (R12's replenishment asks it).

        Returns
        -------
        int
            Its y at the state's scale; 0 for an empty sample.

        Examples
        --------
        >>> State.solid(2, 3).top(), State(2, 3).top()
        (3, 0)
        """
        return max((t.s[3] for t in self.tris.values()), default=0)

    def reaches_above(self, y: int) -> bool:
        """Whether the highest point of some triangle lies strictly above *y*, i.e. ``top() > y``.

        Reads only the top rows of the index, so a check after every
        iteration (R12's replenishment) does not cost O(n).

        Parameters
        ----------
        y : int
            The height, at the state's scale.

        Returns
        -------
        bool
            True when some triangle reaches above *y*.

        Examples
        --------
        >>> st = State.solid(3, 2)
        >>> st.reaches_above(1), st.reaches_above(2), st.top()
        (True, False, 2)
        """
        return self.index.reaches_above(y)

    def nth_id(self, k: int) -> int:
        """The id at position *k* of the ascending-id list (R12's removal), without building the list each time.

        Parameters
        ----------
        k : int
            The position, 0 <= k < len(state).

        Returns
        -------
        int
            The id.

        Examples
        --------
        >>> st = State.solid(3, 2); _ = st.remove(1), st.remove(4)
        >>> st.nth_id(0), st.nth_id(1), st.nth_id(3), st.ids()[3]
        (0, 2, 5, 5)
        """
        order = self._order
        if order is None:
            order = self._order = list(self.tris)
        return order[k]

    def neighbours(self, box: Box, exclude: Tri | None = None, below: bool = False) -> list[Pair]:
        """(Tri, ox) for every image whose box meets the closed box *box*, in the state's numbers.

        The index proposes; exact tests decide (see :mod:`triclast.index`).

        Parameters
        ----------
        box : (int, int, int, int)
            (x0, y0, x1, y1) at the state's scale.
        exclude : Tri, optional
            A triangle left out (all its images).
        below : bool
            Leave out the boxes that start at or above the top of *box* (nothing
            there can meet a triangle inside *box* that falls).

        Returns
        -------
        list of (Tri, int)
            Each candidate with ox, its image's shift in x at the state's scale.

        Examples
        --------
        >>> st = State.solid(2, 2)
        >>> sorted((t.id, ox) for t, ox in st.neighbours((0, 0, 1, 1), exclude=st[0], below=True))
        [(1, 0), (2, 0), (2, 2), (3, -2), (3, 0)]
        >>> len(st.neighbours((0, 0, 1, 1), exclude=st[0]))          # the second row's boxes touch y = 1
        11
        """
        return self.index.query(box[0], box[1], box[2], box[3], exclude, below)

    # ------------------------------------------------------------- constraints
    def record(self, t: Tri, cons: Cons) -> None:
        """Record the constraints (D, L, R) of *t* (R9), keeping the reverse map that vacating reads (R10).

        Parameters
        ----------
        t : Tri
            A triangle of this state.
        cons : (int, int, int)
            Its blocker in each direction: a triangle id or :data:`FLOOR`.

        Returns
        -------
        None

        Examples
        --------
        >>> st = State.solid(2, 2)
        >>> st.record(st[4], (0, 1, FLOOR))
        >>> st[4].cons, st.dependents[0], st.dependents[1]
        ((0, 1, -1), {4}, {4})
        """
        old = t.cons
        if old == cons:
            return
        deps = self.dependents
        tid = t.id
        # a constraint named twice is discarded or added twice: sets make that harmless
        if old is not None:
            for c in old:
                if c != FLOOR and c not in cons:  # one named again is added back just below
                    s = deps.get(c)
                    if s is not None:
                        s.discard(tid)
        for c in cons:
            if c != FLOOR:
                s = deps.get(c)
                if s is None:
                    deps[c] = {tid}
                else:
                    s.add(tid)
        t.cons = cons

    def _unrecord(self, t: Tri) -> None:
        if t.cons is not None:
            for c in set(t.cons):
                if c != FLOOR:
                    s = self.dependents.get(c)
                    if s is not None:
                        s.discard(t.id)
            t.cons = None

    def vacate(self, tid: int) -> None:
        """R10: append every triangle that recorded *tid*, not already listed, to the unstable list in ascending id order.

        Parameters
        ----------
        tid : int
            The triangle removed, split or about to move.

        Returns
        -------
        None

        Examples
        --------
        >>> st = State.solid(2, 2)
        >>> st.record(st[6], (0, 0, 0)); st.record(st[5], (0, 1, 1))
        >>> st.vacate(0); st.vacate(0); list(st.unstable)
        [5, 6]
        """
        deps = self.dependents.get(tid)
        if not deps:
            return
        queued = self.queued
        for d in sorted(deps):
            if d not in queued:
                queued.add(d)
                self.unstable.append(d)

    def push(self, tid: int) -> None:
        """Append *tid* to the unstable list (R11) unless it is already on it.

        Parameters
        ----------
        tid : int
            The triangle.

        Returns
        -------
        None

        Examples
        --------
        >>> st = State.solid(2, 1)
        >>> st.push(3); st.push(1); st.push(3); list(st.unstable)
        [3, 1]
        """
        if tid not in self.queued:
            self.queued.add(tid)
            self.unstable.append(tid)

    def pop(self) -> int:
        """Take the first id off the unstable list (R11: first in, first out).

        Returns
        -------
        int
            The id.

        Examples
        --------
        >>> st = State.solid(2, 1); st.push(3); st.push(1)
        >>> st.pop(), list(st.unstable)
        (3, [1])
        """
        tid = self.unstable.popleft()
        self.queued.discard(tid)
        return tid

    # ------------------------------------------------------------------ export
    def exact(self) -> State:
        """This state in exact integers at a shared power of two (itself when its kernel is native).

        Every float64 and every dyadic Fraction is an integer over a power
        of two, so nothing rounds: the exact state is what the kernel
        computed, ready for the canonical hash, the exact measures and the
        invariant checks.  Constraints, the unstable list and next id are kept.

        Returns
        -------
        State
            A state in the exact kernel (this one when its kernel is native).

        Raises
        ------
        InvariantError
            If a coordinate is not dyadic (no model state can hold it).

        Examples
        --------
        >>> from triclast.kernel.modes import RationalKernel
        >>> st = State.solid(2, 1)
        >>> st.exact() is st
        True
        >>> half = st.copy(RationalKernel()); _ = half.split(0)
        >>> ex = half.exact(); ex.scale, ex.kernel.native, ex[4].c
        (1, True, (1, 1, 2, 0, 2, 2))
        """
        if self.kernel.native:
            return self
        fr = self.kernel.fraction
        vals: dict[int, tuple[int, tuple[Fraction, ...]]] = {}
        bits = 0
        for t in self:
            c = tuple(fr(v) for v in t.c)
            for v in c:
                if not dyadic.is_dyadic(v):
                    raise InvariantError(f"triangle {t.id} holds the coordinate {v}, which is not dyadic")
                bits = max(bits, dyadic.denominator_bits(v))
            vals[t.id] = (t.r, c)
        out = State(self.W, self.H, scale=bits)
        for tid, (r, c) in vals.items():
            # six numbers in, six out (a length a type cannot follow through a generator)
            out.add(cast(Coords, tuple(dyadic.to_scaled(v, bits) for v in c)), r, tid=tid)
        out.copy_bookkeeping(self)
        return out

    def copy(self, kernel: Kernel | None = None) -> State:
        """A copy of this state (constraints, unstable list and next id kept), in *kernel*'s numbers.

        Parameters
        ----------
        kernel : triclast.kernel.protocol.Kernel, optional
            The copy's kernel; None keeps this state's.

        Returns
        -------
        State
            The copy: changing it leaves this state as it is.

        Examples
        --------
        >>> from triclast.kernel.modes import RationalKernel
        >>> State.solid(2, 1).copy(RationalKernel())[2].c
        (Fraction(0, 1), Fraction(0, 1), Fraction(0, 1), Fraction(1, 1), Fraction(-1, 1), Fraction(0, 1))
        """
        kernel = self.kernel if kernel is None else kernel
        src = self.exact()
        if kernel.native:
            out = State(src.W, src.H, scale=src.scale, kernel=kernel)
            for t in src:
                out.add(t.c, t.r, tid=t.id)
        else:
            out = State(src.W, src.H, kernel=kernel)
            sc = src.scale
            num = kernel.number
            for t in src:
                # six numbers in, six out, as in exact()
                out.add(cast(Coords, tuple(num(v, sc) for v in t.c)), t.r, tid=t.id)
        out.copy_bookkeeping(src)
        return out

    def copy_bookkeeping(self, src: State) -> None:
        """Take *src*'s next id, recorded constraints and unstable list (the same ids).

        Parameters
        ----------
        src : State
            A state holding the same triangle ids.

        Returns
        -------
        None

        Examples
        --------
        >>> src = State.solid(2, 1); src.record(src[1], (0, 0, 0)); src.push(3)
        >>> dst = State(2, 1)
        >>> for t in src:
        ...     _ = dst.add(t.c, t.r, tid=t.id)
        >>> dst.copy_bookkeeping(src); dst[1].cons, list(dst.unstable), dst.next_id
        ((0, 0, 0), [3], 4)
        """
        self.next_id = src.next_id
        for t in src:
            if t.cons is not None:
                self.record(self[t.id], t.cons)
        for tid in src.unstable:
            self.push(tid)

    def exact_vertices(self) -> dict[int, tuple[int, Vertices]]:
        """Every triangle's generation and exact vertices, by id.

        Returns
        -------
        dict of int to (int, tuple)
            ``{id: (r, ((Px, Py), (Qx, Qy), (Rx, Ry)))}`` with exact Fractions.

        Examples
        --------
        >>> State.solid(2, 1).exact_vertices()[0]
        (0, ((Fraction(1, 1), Fraction(0, 1)), (Fraction(1, 1), Fraction(1, 1)), (Fraction(0, 1), Fraction(0, 1))))
        """
        return {t.id: (t.r, t.vertices()) for t in self}


def require_state(obj: object, name: str) -> State:
    """*obj*, when it is a :class:`State`; else a TypeError naming *name* and what to give it.

    A notebook often holds the simulation where a function wants its
    state: the error says ``sim.state``.

    Parameters
    ----------
    obj : object
        What the caller was given.
    name : str
        The caller's name, for the message.

    Returns
    -------
    State
        *obj* itself.

    Raises
    ------
    TypeError
        *obj* is not a State.

    Examples
    --------
    >>> require_state(State.solid(2, 1), "draw_sample").W
    2
    >>> require_state("state.json", "draw_sample")
    Traceback (most recent call last):
    ...
    TypeError: draw_sample takes a State, got str
    """
    if isinstance(obj, State):
        return obj
    if isinstance(getattr(obj, "state", None), State):
        raise TypeError(f"{name} takes a State, got a {type(obj).__name__}: give it its .state")
    raise TypeError(f"{name} takes a State, got {type(obj).__name__}")
