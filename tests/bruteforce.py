"""An independent brute-force oracle for the robustness tests.

Nothing here calls triclast's kernel (no ``enter2``, no supports, no
R-tree): it works on exact :class:`fractions.Fraction` vertices with
general-purpose computational geometry, so an error in triclast's
four-axis sweep, its candidate search or its wrap-around images cannot be
repeated here.

Two independent ways to get maxfall (MODEL.md R7):

* :func:`maxfall` -- the Minkowski difference ``K = B - T`` (convex hull of
  the nine vertex differences) contains exactly the translations at which
  the interiors overlap; the ray ``s * dir`` is clipped against the open
  hull with Cyrus-Beck, so the first contact is exact and no assumption
  about edge directions is made.  Every image ``B + k W`` whose x range
  the swept triangle can reach is tried.
* :func:`maxfall_bisect` -- exact intersection *areas* (Sutherland-Hodgman
  clipping in Fractions) of the swept region (the hexagon hull of T and
  T + s dir) with every image, and bisection on the drop over the lattice
  ``2**-(S+1)`` in which an exact answer must lie.

:class:`BruteSim` replays the kinematic rule, constraints, vacating and
settling (R8-R12, removal included) on top of :func:`maxfall`, drawing
the same 53-bit integers, so whole runs can be compared.
"""

from __future__ import annotations

import math
from collections import deque
from fractions import Fraction as F

FLOOR = -1
DIRS = ((0, -1), (-1, -1), (1, -1))  # D, L, R per unit of vertical drop (R6)
HALF = 1 << 52  # u < 0.5  <=>  b < 2**52


# ------------------------------------------------------------ basic geometry
def cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def hull(points):
    """Convex hull, counter-clockwise, collinear points dropped (Andrew's monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def area(poly):
    s = 0
    for i in range(len(poly)):
        (ax, ay), (bx, by) = poly[i - 1], poly[i]
        s += ax * by - ay * bx
    return F(s) / 2


def clip(subject, clipper):
    """Sutherland-Hodgman: *subject* clipped by the convex CCW polygon *clipper* (exact)."""
    out = list(subject)
    for i in range(len(clipper)):
        a, b = clipper[i - 1], clipper[i]
        inp, out = out, []
        if not inp:
            break
        for j in range(len(inp)):
            p, q = inp[j - 1], inp[j]
            cp, cq = cross(a, b, p), cross(a, b, q)
            if cq >= 0:
                if cp < 0:
                    out.append(_meet(p, q, cp, cq))
                out.append(q)
            elif cp >= 0:
                out.append(_meet(p, q, cp, cq))
    return out


def _meet(p, q, cp, cq):
    t = F(cp) / (cp - cq)
    return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))


def overlap_area(t1, t2):
    """Exact area of the intersection of two convex CCW polygons."""
    poly = clip(t1, t2)
    return area(poly) if len(poly) >= 3 else F(0)


def shift(tri, dx, dy=0):
    return tuple((x + dx, y + dy) for x, y in tri)


def frac_tri(verts):
    return tuple((F(x), F(y)) for x, y in verts)


# ----------------------------------------------------------- maxfall oracle 1
def _ray_interval(tri, other, d):
    """Open interval (lo, hi) of s where T + s dir and B have overlapping interiors, or None."""
    k_pts = hull([(b[0] - t[0], b[1] - t[1]) for b in other for t in tri])
    dx, dy = DIRS[d]
    lo, hi = None, None
    for i in range(len(k_pts)):
        a, b = k_pts[i - 1], k_pts[i]
        ex, ey = b[0] - a[0], b[1] - a[1]
        k = ex * dy - ey * dx  # cross(e, dir)
        c = ex * a[1] - ey * a[0]  # cross(e, a)
        # strictly inside: s * k - c > 0
        if k == 0:
            if c >= 0:
                return None
        elif k > 0:
            v = F(c) / k
            lo = v if lo is None or v > lo else lo
        else:
            v = F(c) / k
            hi = v if hi is None or v < hi else hi
    if lo is not None and hi is not None and lo >= hi:
        return None
    return lo, hi


def _images(tri, other, width, reach):
    """Image shifts k such that other + k W can meet T swept up to *reach* (generous)."""
    tx = [p[0] for p in tri]
    ox = [p[0] for p in other]
    lo = min(tx) - reach - max(ox)
    hi = max(tx) + reach - min(ox)
    return range(math.floor(lo / width) - 1, math.ceil(hi / width) + 2)


class OverlapFound(Exception):
    pass


def maxfall(tri, others, width, d):
    """(s, blocker) for triangle *tri* moving in direction *d* among *others* (R7, R9).

    *others* is a list of (id, vertices); ids of the same triangle as *tri*
    must not be in it.  Raises OverlapFound when interiors already overlap.
    """
    tri = frac_tri(tri)
    floor = min(p[1] for p in tri)
    best, who = floor, FLOOR
    reach = floor if d else 0
    tx0, tx1 = min(p[0] for p in tri) - reach, max(p[0] for p in tri) + reach
    ty1 = max(p[1] for p in tri)
    for oid, other in others:
        other = frac_tri(other)
        ox0, ox1 = min(p[0] for p in other), max(p[0] for p in other)
        if min(p[1] for p in other) >= ty1:
            continue  # above the triangle: a downward sweep cannot reach it
        for k in _images(tri, other, width, reach):
            if ox1 + k * width <= tx0 or ox0 + k * width >= tx1:
                continue  # outside the swept x range (boxes that only touch cannot overlap)
            iv = _ray_interval(tri, shift(other, k * width), d)
            if iv is None:
                continue
            lo, hi = iv
            if hi is not None and hi <= 0:
                continue
            if lo is None or lo < 0:
                raise OverlapFound((oid, k))
            if lo < best or (lo == best and who != FLOOR and oid < who):
                best, who = lo, oid
    return best, who


def overlapping(tris, width):
    """Pairs (a, b, k) whose interiors overlap (including a triangle and its own images)."""
    out = []
    items = [(i, frac_tri(v)) for i, v in tris.items()]
    for n, (a, ta) in enumerate(items):
        for b, tb in items[n:]:
            for k in _images(ta, tb, width, 0):
                if a == b and k == 0:
                    continue
                if overlap_area(ta, shift(tb, k * width)) > 0:
                    out.append((a, b, k))
    return out


# ----------------------------------------------------------- maxfall oracle 2
def swept(tri, d, s):
    dx, dy = DIRS[d]
    return hull(list(tri) + [(x + dx * s, y + dy * s) for x, y in tri])


def blocked_within(tri, others, width, d, s):
    """True when the sweep over [0, s] overlaps an interior (exact areas)."""
    region = swept(tri, d, s)
    for _, other in others:
        other = frac_tri(other)
        for k in _images(tri, other, width, s if d else 0):
            if overlap_area(region, shift(other, k * width)) > 0:
                return True
    return False


def maxfall_bisect(tri, others, width, d, scale):
    """maxfall by exact-area bisection on the lattice 2**-(scale+1) (no blocker)."""
    tri = frac_tri(tri)
    step = F(1, 2 ** (scale + 1))
    floor = min(p[1] for p in tri)
    top = floor / step
    assert top.denominator == 1
    lo, hi = 0, int(top)
    if not blocked_within(tri, others, width, d, hi * step):
        return hi * step
    if blocked_within(tri, others, width, d, F(0)):
        raise OverlapFound(None)
    while hi - lo > 1:  # invariant: lo free, hi blocked
        mid = (lo + hi) // 2
        if blocked_within(tri, others, width, d, mid * step):
            hi = mid
        else:
            lo = mid
    return lo * step


# ------------------------------------------------------- whole-run replica
def normalise(tri, width):
    k = math.floor(tri[0][0] / width)
    return shift(tri, -k * width) if k else tri


class BruteSim:
    """A slow, obvious replica of R8-R12 on exact Fractions.

    Parameters
    ----------
    width : int
    tris : dict id -> vertices (exact or convertible)
    draws : iterable of 53-bit ints, consumed in order
    """

    def __init__(self, width, tris, draws=(), next_id=None):
        self.W = width
        self.tris = {i: normalise(frac_tri(v), width) for i, v in sorted(tris.items())}
        self.cons = {}
        self.unstable = deque()
        self.draws = iter(draws)
        self.drawn = 0
        self.choices = []
        self.moves = []
        self.next_id = next_id if next_id is not None else max(self.tris, default=-1) + 1

    def others(self, tid):
        return [(i, v) for i, v in self.tris.items() if i != tid]

    def maxfall(self, tid, d):
        return maxfall(self.tris[tid], self.others(tid), self.W, d)

    def _draw(self):
        self.drawn += 1
        return next(self.draws)

    def blocked(self, tid):
        t = self.tris[tid]
        if min(p[1] for p in t) == 0:
            return (FLOOR, FLOOR, FLOOR)
        out = []
        for d in range(3):
            s, who = self.maxfall(tid, d)
            if s:
                return None
            out.append(who)
        return tuple(out)

    def _move(self, tid, d, s):
        dx, dy = DIRS[d]
        self.tris[tid] = normalise(shift(self.tris[tid], dx * s, dy * s), self.W)
        self.moves.append((tid, d, s))

    def apply_rule(self, tid):
        while True:
            s, cd = self.maxfall(tid, 0)
            if s:
                self._move(tid, 0, s)
            if min(p[1] for p in self.tris[tid]) == 0:
                return (FLOOR, FLOOR, FLOOR)
            first, other = (1, 2) if self._draw() < HALF else (2, 1)
            s, c1 = self.maxfall(tid, first)
            if s:
                self.choices.append(first)
                self._move(tid, first, s)
            else:
                s, c2 = self.maxfall(tid, other)
                if s:
                    self.choices.append(other)
                    self._move(tid, other, s)
                else:
                    self.choices.append(None)
                    return (cd, c1, c2) if first == 1 else (cd, c2, c1)
            if min(p[1] for p in self.tris[tid]) == 0:
                return (FLOOR, FLOOR, FLOOR)

    def vacate(self, tid):
        for d in sorted(i for i, c in self.cons.items() if tid in c and i in self.tris):
            if d not in self.unstable:
                self.unstable.append(d)

    def push(self, tid):
        if tid not in self.unstable:
            self.unstable.append(tid)

    def settle(self):
        while self.unstable:
            tid = self.unstable.popleft()
            if tid not in self.tris:
                continue
            cons = self.blocked(tid)
            if cons is None:
                self.vacate(tid)
                cons = self.apply_rule(tid)
            self.cons[tid] = cons

    def record_all(self):
        for tid in list(self.tris):
            cons = self.blocked(tid)
            if cons is None:
                self.push(tid)
            else:
                self.cons[tid] = cons

    def remove_one(self):
        n = len(self.tris)
        b = self._draw()
        tid = sorted(self.tris)[(b * n) >> 53]
        self.vacate(tid)
        del self.tris[tid]
        self.cons.pop(tid, None)
        return tid
