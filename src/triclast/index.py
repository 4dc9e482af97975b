"""The spatial index: the rtree R-tree of the triangles' boxes, candidates for exact tests, never answers.

Each triangle is inserted once, with the box of its stored position (right
angle vertex in [0, W)); a query box (in the state's own exact numbers) is
looked up at every shift ``j W`` that can reach a stored box, and each hit
is returned as ``(Tri, ox)``, ox = ``j W`` in the state's numbers: the
image ``B + j W`` of triangle B meets the query box.

The R-tree holds float64 boxes.  A triangle whose box float64 holds
exactly (every box of an initialisation, and of a compression until its
coordinates need more than 53 bits) is stored with exactly that box; any
other box is widened outward by one ulp on each side, so that rounding can
only add candidates, never lose one.  While every stored box is exact and
the query's bounds are exact floats too, the R-tree's closed-box test *is*
the exact test, and its hits are the answer; otherwise every candidate is
tested exactly, on the triangle's supports.  Either way a query's answer
is exact (closed boxes: touching boxes meet).  A coordinate beyond
float64's range is clamped to the largest finite float: lower bounds are
rounded down and upper bounds up, both monotone, so two exact boxes that
meet still have meeting float boxes, and the exact test decides as
everywhere (a triangle 10**400 above the floor is held and falls
exactly).  ``rtree`` deletes an entry only when it is given the very box
that was inserted (and silently deletes
nothing otherwise), so the inserted box of every id is kept here.

Examples
--------
>>> from triclast.state import State
>>> st = State.solid(3, 2)
>>> sorted((t.id, ox) for t, ox in st.neighbours((0, 0, 1, 1)))   # boxes meeting the unit square at the origin
[(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (5, -3), (6, 0), (7, 0), (8, 0), (9, 0), (10, 0), (11, -3)]
>>> len(st.index)
12
"""

from __future__ import annotations

import ctypes
import math
import sys
from itertools import repeat
from typing import TYPE_CHECKING, Any, NoReturn, TypeAlias

import rtree
import rtree.core

if TYPE_CHECKING:  # the state imports this module
    from triclast.kernel.triangle import Supports
    from triclast.state import Pair, State, Tri

__all__ = ["SpatialIndex", "widen"]

#: A float64 box ``(x0, y0, x1, y1)`` in real units, as the R-tree holds it.
FloatBox: TypeAlias = tuple[float, float, float, float]

_inf = math.inf
_next = math.nextafter
_MAX = sys.float_info.max


def _exact(n: int, one: int) -> float | None:
    """n / one as a float when float64 holds it exactly, else None (n an integer, one a power of two)."""
    try:
        f = n / one
        return f if f * one == n else None
    except OverflowError:
        return None


def widen(x0: float, y0: float, x1: float, y1: float) -> FloatBox:
    """A float box that surely contains the exact box: each bound one ulp outward.

    Parameters
    ----------
    x0, y0, x1, y1 : float
        The box, each bound the float nearest to an exact bound.

    Returns
    -------
    tuple of 4 float
        ``(x0, y0, x1, y1)`` widened.

    Examples
    --------
    >>> x0, y0, x1, y1 = widen(0.0, 1.0, 2.0, 3.0)
    >>> x0 < 0.0 < 2.0 < x1, y0 == math.nextafter(1.0, 0), y1 == math.nextafter(3.0, 4)
    (True, True, True)
    """
    return (_next(x0, -_inf), _next(y0, -_inf), _next(x1, _inf), _next(y1, _inf))


def _down(n: int, one: int) -> float:
    """A float <= n / one where float64 reaches, clamped to the finite floats (monotone in n)."""
    try:
        x = _next(n / one, -_inf)
    except OverflowError:
        return -_MAX if n < 0 else _MAX
    return x if x > -_MAX else -_MAX


def _up(n: int, one: int) -> float:
    """A float >= n / one where float64 reaches, clamped to the finite floats (monotone in n)."""
    try:
        x = _next(n / one, _inf)
    except OverflowError:
        return -_MAX if n < 0 else _MAX
    return x if x < _MAX else _MAX


_Ids = ctypes.POINTER(ctypes.c_int64)
_P = ctypes.c_void_p


def _proto(name: str, *argtypes: type) -> Any:
    """A function of rtree's libspatialindex (``rtree.core.rt``), prototyped with plain addresses.

    ``rt[name]`` is a fresh function pointer into the library rtree
    loaded, so rtree's own (``rt.name``, prototyped with typed pointers and
    a Python error check) stays as rtree made it.
    """
    f = rtree.core.rt[name]
    f.argtypes = argtypes
    f.restype = ctypes.c_int
    return f


class _Tree:
    """A 2D ``rtree.index.Index`` asked through its C library (rtree's ``rtree.core.rt``), ids only.

    ``Index.insert``, ``delete`` and ``intersection`` build two fresh
    ctypes arrays per call, read the index's type and dimension back from
    libspatialindex (a C call each) and hand the hits out one by one
    through a generator; on the small boxes of a settling sample that is
    about 40 % of a query's cost (measured on a 3200-box tree: 23 us
    against 14 us a query of 18 hits, 13 us against 10 a delete and
    insert).  Here two coordinate arrays are kept and filled in place, the
    functions take their addresses as plain integers (no conversion of
    typed pointers per call), a non-zero return is turned into rtree's
    own error by rtree's own check (``rtree.core.check_return``), and the
    hits are read in one slice: a further 15 % of a query (about 9 us
    against 11).  The answers are the Index's (tests/test_index.py compares
    them).
    """

    __slots__ = ("index", "_h", "_mins", "_maxs", "_am", "_aM", "_n", "_an", "_ids", "_aids", "_idsv", "_ins", "_del",
                 "_hits", "_count", "_free")

    def __init__(self, props: rtree.index.Property) -> None:
        self.index = rtree.index.Index(properties=props, interleaved=True)
        self._h = self.index.handle._as_parameter_  # the index's address (ctypes' protocol for a handle)
        self._mins = (ctypes.c_double * 2)()
        self._maxs = (ctypes.c_double * 2)()
        self._am, self._aM = ctypes.addressof(self._mins), ctypes.addressof(self._maxs)
        self._n = ctypes.c_uint64(0)
        self._an = ctypes.addressof(self._n)
        self._ids = _Ids()  # where libspatialindex leaves the address of the hits it allocated
        self._aids = ctypes.addressof(self._ids)
        self._idsv = _P.from_buffer(self._ids)  # the same address, as Index_Free takes it
        u32, i64 = ctypes.c_uint32, ctypes.c_int64
        self._ins = _proto("Index_InsertData", _P, i64, _P, _P, u32, _P, u32)
        self._del = _proto("Index_DeleteData", _P, i64, _P, _P, u32)
        self._hits = _proto("Index_Intersects_id", _P, _P, _P, u32, _P, _P)
        self._count = _proto("Index_Intersects_count", _P, _P, _P, u32, _P)
        self._free = _proto("Index_Free", _P)
        self._free.restype = None

    def _box(self, box: FloatBox) -> None:
        mins, maxs = self._mins, self._maxs
        mins[0], mins[1], maxs[0], maxs[1] = box

    @staticmethod
    def _failed(rc: int, f: Any, args: tuple[object, ...]) -> NoReturn:
        rtree.core.check_return(rc, f, args)  # type: ignore[no-untyped-call]  # raises rtree's RTreeError with libspatialindex's message
        raise AssertionError("unreachable: a non-zero return raises")

    def insert(self, tid: int, box: FloatBox) -> None:
        self._box(box)
        rc = self._ins(self._h, tid, self._am, self._aM, 2, None, 0)
        if rc:
            self._failed(rc, self._ins, (tid, box))

    def delete(self, tid: int, box: FloatBox) -> None:
        self._box(box)
        rc = self._del(self._h, tid, self._am, self._aM, 2)
        if rc:
            self._failed(rc, self._del, (tid, box))

    def intersection(self, box: FloatBox) -> list[int]:
        """The ids of the stored boxes that meet the closed *box* (x0, y0, x1, y1)."""
        mins, maxs = self._mins, self._maxs
        mins[0], mins[1], maxs[0], maxs[1] = box
        rc = self._hits(self._h, self._am, self._aM, 2, self._aids, self._an)
        if rc:
            self._failed(rc, self._hits, (box,))
        try:
            return self._ids[: self._n.value]
        finally:
            self._free(self._idsv)

    def count(self, box: FloatBox) -> int:
        """How many stored boxes meet the closed *box*."""
        self._box(box)
        self._count(self._h, self._am, self._aM, 2, self._an)
        return self._n.value


class SpatialIndex:
    """The wrap-around aware R-tree of one state's triangles (see the module docstring).

    Every state makes its own (``State.index``); it
    proposes, exact tests decide.

    Parameters
    ----------
    state : triclast.state.State
        The state whose numbers (scale, W) the index reads.

    Notes
    -----
    ``insert``/``update`` read the triangle's current supports; between
    two updates of a moving triangle its entry still holds the old box
    (the falling effect updates it once, when the triangle rests).

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(3, 1)
    >>> idx = st.index
    >>> len(idx), 5 in idx, idx.box(0)
    (6, True, (0.0, 0.0, 1.0, 1.0))
    """

    def __init__(self, state: State) -> None:
        self._state = state
        self._native = state.kernel.native
        props = rtree.index.Property()
        props.dimension = 2
        # quadratic splits: a settling triangle is deleted and inserted again every time it comes to rest,
        # and the R*-tree's forced reinsertions make that ten times dearer (measured: ~300 us against ~30)
        props.variant = rtree.index.RT_Quadratic
        props.fill_factor = 0.4
        # small nodes: a query of a few neighbours then tests tens of boxes, not a leaf of a hundred, and
        # inserts and deletes touch small nodes (measured: init 10x10 about 15 % faster than 100, 40x40 a third)
        props.leaf_capacity = 16
        props.index_capacity = 16
        props.near_minimum_overlap_factor = 8  # an R*-tree setting that libspatialindex checks against the capacities
        self._tree = _Tree(props)
        self._boxes: dict[int, FloatBox] = {}  # id -> the float box inserted (what a delete must be given)
        self._tris: dict[int, Tri] = {}  # id -> Tri
        self._rounded: set[int] = set()  # ids whose stored box is rounded outward (not exactly their triangle's box)
        # every stored box lies in [lo, hi] in x (the smallest x0 and largest x1 ever stored): the shifts to look at
        self._lo = _inf
        self._hi = -_inf
        self._w = float(state.W)

    def __len__(self) -> int:
        return len(self._boxes)

    def __contains__(self, tid: object) -> bool:
        return tid in self._boxes

    # ------------------------------------------------------------ numbers
    def _fbox(self, x0: int, y0: int, x1: int, y1: int) -> FloatBox:
        """The float box of exact bounds (the state's numbers), rounded outward (int / int rounds correctly at any size)."""
        one = self._state.one if self._native else 1
        return _down(x0, one), _down(y0, one), _up(x1, one), _up(y1, one)

    def _stored(self, s: Supports) -> tuple[FloatBox, bool]:
        """The float box to store for supports *s*: exactly the triangle's box when float64 holds it, else rounded outward."""
        if self._native:
            one = self._state.one
            box = _exact(s[0], one), _exact(s[2], one), _exact(s[1], one), _exact(s[3], one)
            if None not in box:
                return box, True  # type: ignore[return-value]  # no None in box: every bound is a float
        return self._fbox(s[0], s[2], s[1], s[3]), False

    def box(self, tid: int) -> FloatBox:
        """The box inserted for *tid*.

        Parameters
        ----------
        tid : int
            An indexed triangle.

        Returns
        -------
        tuple of 4 float
            ``(x0, y0, x1, y1)`` in real units: exactly the triangle's box when
            float64 holds it, else rounded outward.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State(2, 1, scale=60)
        >>> _ = st.add((1 << 60, 0, 1 << 60, 1 << 60, 0, 0))
        >>> _ = st.add(((1 << 60) + 1, 1 << 60, (1 << 60) + 1, 1 << 61, 1, 1 << 60))
        >>> st.index.box(0), st.index.box(1)[0] < 2**-60          # the second rounded outward
        ((0.0, 0.0, 1.0, 1.0), True)
        """
        return self._boxes[tid]

    # ------------------------------------------------------------ changes
    def _add(self, tid: int, box: FloatBox, exact: bool) -> None:
        self._tree.insert(tid, box)
        self._boxes[tid] = box
        if not exact:
            self._rounded.add(tid)
        if box[0] < self._lo:
            self._lo = box[0]
        if box[2] > self._hi:
            self._hi = box[2]

    def _drop(self, tid: int) -> None:
        self._tree.delete(tid, self._boxes.pop(tid))
        self._rounded.discard(tid)

    def insert(self, t: Tri) -> None:
        """Insert triangle *t* by its current supports (:meth:`triclast.state.State.add` does).

        Parameters
        ----------
        t : Tri
            A triangle of the index's state, not yet indexed.

        Returns
        -------
        None

        Raises
        ------
        KeyError
            When it is indexed already.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 1)
        >>> st.index.insert(st[0])
        Traceback (most recent call last):
        ...
        KeyError: 'triangle 0 is already indexed'
        """
        tid = t.id
        if tid in self._boxes:
            raise KeyError(f"triangle {tid} is already indexed")
        box, exact = self._stored(t.s)
        self._add(tid, box, exact)
        self._tris[tid] = t

    def delete(self, tid: int) -> None:
        """Forget triangle *tid* (:meth:`triclast.state.State.remove` does).

        Parameters
        ----------
        tid : int
            An indexed triangle.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 1)
        >>> st.index.delete(3); 3 in st.index, len(st.index)
        (False, 3)
        """
        self._drop(tid)
        del self._tris[tid]

    def update(self, t: Tri) -> None:
        """Bring the entry of *t* up to date after it moved (nothing to do when its float box is the same).

        Parameters
        ----------
        t : Tri
            An indexed triangle.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State(4, 4); t = st.add((1, 2, 1, 3, 0, 2))
        >>> _ = st.move(t, 0, -2); st.index.box(t.id)               # not yet
        (0.0, 2.0, 1.0, 3.0)
        >>> st.index.update(t); st.index.box(t.id)
        (0.0, 0.0, 1.0, 1.0)
        """
        box, exact = self._stored(t.s)
        tid = t.id
        if box != self._boxes[tid]:
            self._drop(tid)
            self._add(tid, box, exact)

    # ------------------------------------------------------------ queries
    def shifts(self, x0: float, x1: float) -> range:
        """The shifts j for which [x0 - j W, x1 - j W] can meet a stored box.

        Parameters
        ----------
        x0, x1 : float
            The x bounds of a query box, real units.

        Returns
        -------
        range
            The j to look at (empty for an empty index).

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 1)                     # stored boxes span x in [-1, 2], W = 2
        >>> list(st.index.shifts(0.0, 1.0)), list(st.index.shifts(3.5, 4.0))
        ([-1, 0, 1], [1, 2])
        """
        if not self._boxes:
            return range(0)
        w = self._w
        # the float rounding of these bounds can only add a shift whose query then finds nothing
        return range(math.ceil((x0 - self._hi) / w), math.floor((x1 - self._lo) / w) + 1)

    def query(self, x0: int, y0: int, x1: int, y1: int, exclude: Tri | None = None, below: bool = False) -> list[Pair]:
        """Every ``(Tri, ox)`` whose box, shifted by ox = j W, meets the closed box [x0, x1] x [y0, y1].

        When every stored box is exactly its triangle's box and float64
        holds the query's bounds exactly, the R-tree's closed-box test is
        the exact test (with *below*, the top bound is the float just
        under y1: a box starting below y1 starts at or below it), so its
        hits are taken as they are; otherwise every hit of the outward
        rounded boxes is tested exactly.

        Parameters
        ----------
        x0, y0, x1, y1 : int
            The query box, in the state's numbers.
        exclude : Tri, optional
            A triangle left out.
        below : bool
            Leave out a box that starts at or above y1 (touching the query
            box's top edge from above): it cannot meet anything inside the box
            that moves downwards.

        Returns
        -------
        list of (Tri, int)
            Each hit with ox, the shift of its image in the state's numbers.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> sorted((t.id, ox) for t, ox in st.index.query(2, 0, 2, 0))     # boxes that hold the point (2, 0)
        [(0, 2), (1, 2), (2, 2), (3, 0)]
        >>> sorted({t.id for t, ox in st.index.query(0, 0, 1, 1, below=True)})       # not the row above
        [0, 1, 2, 3]
        """
        if not self._boxes:
            return []
        st = self._state
        tris = self._tris
        hits = self._tree.intersection
        if self._native and not self._rounded:
            one = st.one
            try:
                fx0, fy0, fx1, fy1 = x0 / one, y0 / one, x1 / one, y1 / one
                exact = fx0 * one == x0 and fy0 * one == y0 and fx1 * one == x1 and fy1 * one == y1
            except OverflowError:
                exact = False
            if exact:
                if below:
                    fy1 = _next(fy1, -_inf)
                if fy0 <= fy1:
                    xid = None
                    if exclude is not None:
                        xid = exclude.id
                        if tris.get(xid) is not exclude:  # not this index's triangle: leave out nothing by id
                            xid = None
                    w = self._w
                    j0 = math.ceil((fx0 - self._hi) / w)
                    j1 = math.floor((fx1 - self._lo) / w)
                    pick = tris.__getitem__
                    if j0 == j1 == 0:  # only the stored boxes themselves can meet it: one look-up
                        ids = hits((fx0, fy0, fx1, fy1))
                        if xid is not None and xid in ids:  # each id is stored once
                            ids.remove(xid)
                        return list(zip(map(pick, ids), repeat(0)))
                    W = st.Wsc
                    out: list[Pair] = []
                    for j in range(j0, j1 + 1):
                        ox = j * W
                        qx0, qx1 = _exact(x0 - ox, one), _exact(x1 - ox, one)
                        if qx0 is None or qx1 is None:
                            out += self._filtered(x0, y0, x1, y1, exclude, below, j)
                        else:
                            ids = hits((qx0, fy0, qx1, fy1))
                            if xid is not None and xid in ids:
                                ids.remove(xid)
                            out += zip(map(pick, ids), repeat(ox))
                    return out
        fx0, _, fx1, _ = self._fbox(x0, y0, x1, y1)
        out = []
        for j in self.shifts(fx0, fx1):
            out += self._filtered(x0, y0, x1, y1, exclude, below, j)
        return out

    def _filtered(self, x0: int, y0: int, x1: int, y1: int, exclude: Tri | None, below: bool, j: int) -> list[Pair]:
        """The hits at shift *j* of the outward rounded query box, each tested exactly."""
        st = self._state
        W = st.Wsc if self._native else st.W
        ox = j * W
        qx0, qx1 = x0 - ox, x1 - ox
        tris = self._tris
        out: list[Pair] = []
        add = out.append
        for tid in self._tree.intersection(self._fbox(qx0, y0, qx1, y1)):
            t = tris[tid]
            s = t.s
            # the exact closed-box test: the R-tree's rounded boxes only propose
            if s[0] <= qx1 and s[1] >= qx0 and s[3] >= y0 and (s[2] < y1 if below else s[2] <= y1) and t is not exclude:
                add((t, ox))
        return out

    def reaches_above(self, y: int) -> bool:
        """Whether the top of some indexed triangle lies strictly above *y*.

        Parameters
        ----------
        y : int
            The height, in the state's numbers.

        Returns
        -------
        bool
            True when some triangle reaches above *y*.

        Examples
        --------
        >>> from triclast.state import State
        >>> idx = State.solid(2, 3).index
        >>> idx.reaches_above(2), idx.reaches_above(3)
        (True, False)
        """
        if not self._boxes:
            return False
        if self._native and not self._rounded:
            fy = _exact(y, self._state.one)
            if fy is not None and fy < _MAX:
                # exact boxes: a top above y is a stored top at or above the next float; count them in the R-tree
                return self._tree.count((-_MAX, _next(fy, _inf), _MAX, _MAX)) > 0
        fy = self._fbox(0, y, 0, y)[1]
        tris = self._tris
        for tid in self._tree.intersection((-_MAX, fy, _MAX, _MAX)):
            if tris[tid].s[3] > y:
                return True
        return False
