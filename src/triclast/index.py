"""The R-tree adapter: candidates for exact tests, never answers.

Each triangle is inserted once, with the box of its stored position (right
angle vertex in [0, W)); a query box is looked up at every shift ``j W``
that can reach a stored box, and each hit is returned as ``(id, j)``: the
image ``B + j W`` of triangle B meets the query box.

Boxes are float64, widened outward by one ulp on each side so that
rounding can only add candidates, never lose one.  ``rtree`` deletes an
entry only when it is given the very box that was inserted (and silently
deletes nothing otherwise), so the inserted box of every id is kept here.
"""

from __future__ import annotations

import math

import rtree

__all__ = ["SpatialIndex"]

_inf = math.inf
_next = math.nextafter


def widen(x0, y0, x1, y1):
    """A float box that surely contains the exact box (one ulp outward)."""
    return (_next(x0, -_inf), _next(y0, -_inf), _next(x1, _inf), _next(y1, _inf))


class SpatialIndex:
    """Wrap-around aware R-tree of triangle boxes.

    Parameters
    ----------
    width : int
        The period W of the domain in x.
    reach : float
        How far a stored box may stick out of [0, W] (a triangle's vertices
        lie within one unit of its right-angle vertex).
    """

    def __init__(self, width, reach=1.0):
        props = rtree.index.Property()
        props.dimension = 2
        self._tree = rtree.index.Index(properties=props, interleaved=True)
        self._boxes = {}
        self.width = float(width)
        self._lo = -reach
        self._hi = width + reach

    def __len__(self):
        return len(self._boxes)

    def __contains__(self, tid):
        return tid in self._boxes

    def box(self, tid):
        """The box inserted for *tid* (what a delete must be given)."""
        return self._boxes[tid]

    def insert(self, tid, box):
        if tid in self._boxes:
            raise KeyError(f"triangle {tid} is already indexed")
        self._tree.insert(tid, box)
        self._boxes[tid] = box

    def delete(self, tid):
        self._tree.delete(tid, self._boxes.pop(tid))

    def update(self, tid, box):
        old = self._boxes[tid]
        if old != box:
            self._tree.delete(tid, old)
            self._tree.insert(tid, box)
            self._boxes[tid] = box

    def extend_reach(self, reach):
        """Allow stored boxes to stick out of [0, W] by *reach* (legs longer than 1)."""
        if reach > self._hi - self.width:
            self._lo = -reach
            self._hi = self.width + reach

    def shifts(self, x0, x1):
        """The shifts j for which [x0 - jW, x1 - jW] can meet a stored box."""
        w = self.width
        return range(math.ceil((x0 - self._hi) / w), math.floor((x1 - self._lo) / w) + 1)

    def query(self, box):
        """All (id, j) such that the image of id shifted by +jW meets *box*."""
        x0, y0, x1, y1 = box
        w = self.width
        tree = self._tree
        out = []
        for j in self.shifts(x0, x1):
            if j:
                off = j * w
                for tid in tree.intersection(widen(x0 - off, y0, x1 - off, y1)):
                    out.append((tid, j))
            else:
                for tid in tree.intersection(box):
                    out.append((tid, 0))
        return out
