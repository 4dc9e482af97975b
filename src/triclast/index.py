"""The spatial index: the rtree R-tree of the triangles' boxes, candidates for exact tests, never answers.

Each triangle is inserted once, with the box of its stored position (right
angle vertex in [0, W)); a query box (in the state's own exact numbers) is
looked up at every shift ``j W`` that can reach a stored box, and each hit
is returned as ``(Tri, ox)``, ox = ``j W`` in the state's numbers: the
image ``B + j W`` of triangle B meets the query box.

The R-tree holds float64 boxes, widened outward by one ulp on each side so
that rounding can only add candidates, never lose one; every candidate is
then tested exactly, on the triangle's supports, so a query's answer is
exact (closed boxes: touching boxes meet).  A coordinate beyond float64's
range is clamped to the largest finite float: lower bounds are rounded
down and upper bounds up, both monotone, so two exact boxes that meet
still have meeting float boxes, and the exact test decides as everywhere
(a triangle 10**400 above the floor is held and falls exactly).  ``rtree`` deletes an entry only
when it is given the very box that was inserted (and silently deletes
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

import math
import sys

import rtree

__all__ = ["SpatialIndex", "widen"]

_inf = math.inf
_next = math.nextafter
_MAX = sys.float_info.max


def widen(x0, y0, x1, y1):
    """A float box that surely contains the exact box (one ulp outward)."""
    return (_next(x0, -_inf), _next(y0, -_inf), _next(x1, _inf), _next(y1, _inf))


def _down(n, one):
    """A float <= n / one where float64 reaches, clamped to the finite floats (monotone in n)."""
    try:
        x = _next(n / one, -_inf)
    except OverflowError:
        return -_MAX if n < 0 else _MAX
    return x if x > -_MAX else -_MAX


def _up(n, one):
    """A float >= n / one where float64 reaches, clamped to the finite floats (monotone in n)."""
    try:
        x = _next(n / one, _inf)
    except OverflowError:
        return -_MAX if n < 0 else _MAX
    return x if x < _MAX else _MAX


class SpatialIndex:
    """The wrap-around aware R-tree of one state's triangles (see the module docstring).

    Parameters
    ----------
    state : triclast.state.State
        The state whose numbers (scale, W) the index reads.

    Notes
    -----
    ``insert``/``update`` read the triangle's current supports; between
    two updates of a moving triangle its entry still holds the old box
    (the falling effect updates it once, when the triangle rests).
    """

    def __init__(self, state):
        self._state = state
        self._native = state.kernel.native
        props = rtree.index.Property()
        props.dimension = 2
        # quadratic splits: a settling triangle is deleted and inserted again every time it comes to rest,
        # and the R*-tree's forced reinsertions make that ten times dearer (measured: ~300 us against ~30)
        props.variant = rtree.index.RT_Quadratic
        props.fill_factor = 0.4
        self._tree = rtree.index.Index(properties=props, interleaved=True)
        self._boxes = {}  # id -> the float box inserted (what a delete must be given)
        self._tris = {}  # id -> Tri
        self._reach = 1.0  # how far (real units) a stored box may stick out of [0, W]: its widest side

    def __len__(self):
        return len(self._boxes)

    def __contains__(self, tid):
        return tid in self._boxes

    # ------------------------------------------------------------ numbers
    def _fbox(self, x0, y0, x1, y1):
        """The float box of exact bounds (the state's numbers), rounded outward (int / int rounds correctly at any size)."""
        one = self._state.one if self._native else 1
        return _down(x0, one), _down(y0, one), _up(x1, one), _up(y1, one)

    def box(self, tid):
        """The box inserted for *tid* (real units, float, rounded outward)."""
        return self._boxes[tid]

    # ------------------------------------------------------------ changes
    def insert(self, t):
        """Insert triangle *t* by its current supports."""
        tid = t.id
        if tid in self._boxes:
            raise KeyError(f"triangle {tid} is already indexed")
        s = t.s
        box = self._fbox(s[0], s[2], s[1], s[3])
        self._tree.insert(tid, box)
        self._boxes[tid] = box
        self._tris[tid] = t
        side = max(box[2] - box[0], box[3] - box[1])
        if side > self._reach:
            self._reach = side

    def delete(self, tid):
        """Forget triangle *tid*."""
        self._tree.delete(tid, self._boxes.pop(tid))
        del self._tris[tid]

    def update(self, t):
        """Bring the entry of *t* up to date after it moved (nothing to do when its float box is the same)."""
        s = t.s
        box = self._fbox(s[0], s[2], s[1], s[3])
        old = self._boxes[t.id]
        if box != old:
            self._tree.delete(t.id, old)
            self._tree.insert(t.id, box)
            self._boxes[t.id] = box

    # ------------------------------------------------------------ queries
    def shifts(self, x0, x1):
        """The shifts j for which [x0 - j W, x1 - j W] (real units, floats) can meet a stored box."""
        w = float(self._state.W)
        reach = self._reach
        return range(math.ceil((x0 - w - reach) / w), math.floor((x1 + reach) / w) + 1)

    def query(self, x0, y0, x1, y1, exclude=None, below=False):
        """Every ``(Tri, ox)`` whose box, shifted by ox = j W, meets the closed box [x0, x1] x [y0, y1].

        The box is in the state's numbers.  With *below*, a box that starts
        at or above y1 (touching the query box's top edge from above) is left
        out: it cannot meet anything inside the box that moves downwards.
        *exclude*, a triangle, is left out.
        """
        if not self._boxes:
            return []
        st = self._state
        W = st.Wsc if self._native else st.W
        fx0, fy0, fx1, fy1 = self._fbox(x0, y0, x1, y1)
        w = float(st.W)
        tris = self._tris
        hits = self._tree.intersection
        out = []
        add = out.append
        for j in self.shifts(fx0, fx1):
            ox = j * W
            off = j * w
            qx0, qx1 = x0 - ox, x1 - ox
            for tid in hits((fx0 - off, fy0, fx1 - off, fy1) if j else (fx0, fy0, fx1, fy1)):
                t = tris[tid]
                s = t.s
                # the exact closed-box test: the R-tree's rounded boxes only propose
                if s[0] <= qx1 and s[1] >= qx0 and s[3] >= y0 and (s[2] < y1 if below else s[2] <= y1) and t is not exclude:
                    add((t, ox))
        return out

    def reaches_above(self, y):
        """True when the top of some indexed triangle lies strictly above *y* (state numbers)."""
        if not self._boxes:
            return False
        fy = self._fbox(0, y, 0, y)[1]
        tris = self._tris
        for tid in self._tree.intersection((-_MAX, fy, _MAX, _MAX)):
            if tris[tid].s[3] > y:
                return True
        return False
