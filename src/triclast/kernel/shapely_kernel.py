"""The design card's engine: Shapely polygons, GEOS predicates and distances, certified against the exact kernel.

Every triangle is held as a Shapely 2.x polygon (float64), cached per
state and rebuilt when its coordinates change; the R-tree is the state's
own (``State.index``, wrap-around images included).
The kernel is *native*: the state keeps its exact integers at the shared
``2**S`` and moves, splits and scale refinements are the exact kernel's;
only the geometric **decisions** come from Shapely:

Sweeps (R7)
    The region swept by the falling triangle (the convex hull of T and
    T + S dir, S far enough to cover every overlap window) is tested
    against the candidates' polygons with one vectorised GEOS call,
    ``shapely.relate_pattern(swept, candidates, "T********")``: a candidate
    blocks exactly when its interior meets the interior of the swept
    region, so sliding along an edge and passing a corner (boundaries
    only) do not block.  For each blocking candidate the entry drop is
    computed in float64 from the polygons' coordinates: the first contact
    of two convex polygons moving along a line is the smallest parameter
    at which a vertex of one meets an edge of the other (both ways), and
    for convex shapes whose interiors do meet that is where they start to
    overlap.
Contacts (R15)
    ``shapely.distance`` against the tolerance ``eps * min(d)``, either per
    triangle (:meth:`ShapelyKernel.touching`, vectorised over its R-tree
    candidates) or for a whole update at once
    (:meth:`ShapelyKernel.contacts_of`: one ``STRtree`` query with the
    ``dwithin`` predicate, then one vectorised distance call).

Certification
-------------
With ``certify=True`` (``--accuracy shapely``) every float answer is used
only where it is provably the exact one; any other decision is handed to
the exact kernel (:mod:`triclast.kernel.exact`) for that one pair, and
counted by kind in ``ShapelyKernel.fallbacks``.  So the runs are the
exact kernel's, bit for bit (R20 hashes), and the counts say where
float64 needed help.

The certificate of a pair is a bound on the bits its coordinates span.
Every coordinate is an integer n at the state's scale S; let g be the
lowest set bit among all the integers of the pair (the two triangles, the
image shift and, for a sweep, the swept region's far end) and b the bit
length of the largest.  When ``b - g <= 50`` (and ``S - g``, ``b - S`` stay
within +-500, far from float64's exponent limits):

- every coordinate is a float64 exactly;
- every coordinate difference, and every sum of up to four of them, is a
  multiple of ``2**(g - S)`` below ``2**53`` of those units: exact;
- every edge vector component of a model triangle is 0 or a power of two
  (legs and hypotenuses are horizontal, vertical or at 45 degrees, with
  dyadic lengths), so every product of a difference with an edge
  component is exact, and so is every division by a cross product of an
  edge with a direction (0, or plus or minus a power of two).

Hence GEOS's orientation tests, which decide the DE-9IM pattern
(a fast float filter, then double-double arithmetic), are exact on these
inputs, the float64 entry drop is exact (its integrality at ``2**-(S+1)``
is checked once more before use), and ``shapely.distance`` (GEOS's
point-to-segment distances: an exact numerator, then a division by a power
of two, a square root and a product) is the true distance within a few
units in the last place, 0.0 exactly for touching shapes.  A contact is
then decided in float only when the distance is further than a relative
``2**-40`` from the tolerance (which itself is rounded: eps = 1/10**6 is no
float64); nearer, the exact integer test decides.  Fallback kinds:

``sweep: coordinate beyond float64`` / ``contact: coordinate beyond float64``
    a coordinate of the pair is no float64 at all (deep generations);
``sweep: float arithmetic not exact`` / ``contact: float arithmetic not exact``
    the coordinates are float64s but span more than 50 bits, so a
    difference or a predicate could round;
``contact: distance within rounding of the tolerance``
    the float distance is too close to ``eps * min(d)`` to tell;
``sweep: entry off the grid``, ``sweep: no contact event``
    defensive: the float entry was not a multiple of ``2**-(S+1)``, or
    GEOS said "blocks" but no vertex meets an edge (never seen; would be
    counted, not trusted).

With ``certify=False`` (``--accuracy shapely-float``) the same kernel
trusts every float answer: coordinates are rounded to float64, GEOS
decides on the rounded polygons, entry drops are rounded to the state's
grid and contacts are ``distance <= tolerance`` in float64.  It shows
where plain float64 Shapely geometry departs from the contract.

Examples
--------
>>> from triclast.state import State
>>> from triclast.kernel.exact import EXACT
>>> k = ShapelyKernel()
>>> st = State.solid(2, 2, kernel=k)
>>> t = st[5]                                  # upper row, resting on the lower one
>>> pairs = [(b, ox) for b, ox in st.neighbours((0, 0, 2, 2)) if b is not t]
>>> k.first_contact(st, t, 0, k.candidates(st, t, pairs))
(0, 1)
>>> EXACT.first_contact(st, t, 0, EXACT.candidates(st, t, pairs))
(0, 1)
>>> from triclast.kernel.contact import EPS
>>> sorted(k.touching(st, t, [(st[1], 0), (st[7], 0), (st[0], 0)], EPS))
[1, 7]
>>> k.decisions["sweep"] > 0, sum(k.fallbacks.values())
(True, 0)
"""

from __future__ import annotations

import math
import struct
import weakref
from collections import Counter
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, TypeAlias, cast, overload

import numpy as np
import numpy.typing as npt
import shapely
from shapely.geometry import Polygon

from triclast.kernel import dyadic
from triclast.kernel.contact import in_contact
from triclast.kernel.exact import EXACT
from triclast.kernel.protocol import Contacts, Kernel, Setting
from triclast.kernel.support import contact_extent, lies_above
from triclast.kernel.sweep import DISPLACEMENT, Overlap, enter2
from triclast.kernel.triangle import Coords, Supports

if TYPE_CHECKING:  # the kernel imports nothing of triclast above it at run time
    from triclast.state import Pair, State, Tri

# what _prepare hands _scan: (exact answers (drop2, id, ox), (lower bound, index) in order, T's float
# coordinates, the direction's dx, the sweep's length)
_Prepared: TypeAlias = "tuple[list[tuple[int, int, int]], list[tuple[float, int]], tuple[float, ...], int, float]"

__all__ = ["ShapelyKernel", "ShapelyCandidates", "FALLBACK_KINDS", "LOAD_KINDS", "SPAN_BITS", "RANGE_BITS",
           "DISTANCE_MARGIN"]

#: largest span (bit length of the largest integer minus the lowest set bit) a certified pair may have
SPAN_BITS = 50
#: how far the finest unit and the largest magnitude of a certified pair may be from 1 (powers of two)
RANGE_BITS = 500
#: a float distance within this relative margin of the tolerance goes to the exact test
DISTANCE_MARGIN = 2.0**-40

SWEEP_COORD = "sweep: coordinate beyond float64"
SWEEP_BITS = "sweep: float arithmetic not exact"
SWEEP_GRID = "sweep: entry off the grid"
SWEEP_EVENT = "sweep: no contact event"
CONTACT_COORD = "contact: coordinate beyond float64"
CONTACT_BITS = "contact: float arithmetic not exact"
CONTACT_TOL = "contact: distance within rounding of the tolerance"

LOAD_COORD = "load: coordinate beyond float64"
LOAD_BITS = "load: float arithmetic not exact"
LOAD_VERTEX = "load: contact off the vertices"
#: the fallback kinds of the load paths (R22-R24; :meth:`ShapelyKernel.supports`, :meth:`ShapelyKernel.above`)
LOAD_KINDS = (LOAD_COORD, LOAD_BITS, LOAD_VERTEX)

#: every fallback kind, in the order tables show them
FALLBACK_KINDS = (SWEEP_COORD, SWEEP_BITS, SWEEP_GRID, SWEEP_EVENT, CONTACT_COORD, CONTACT_BITS, CONTACT_TOL, *LOAD_KINDS)

_II = "T********"
#: candidates GEOS is asked about per call (in ascending lower bound of their entry)
_CHUNK = 4
_INF = math.inf
_SQRT_HALF = math.sqrt(0.5)


def _lowbit(n: int) -> int:
    """Index of the lowest set bit of n > 0 (a huge number for 0: it constrains nothing)."""
    return (n & -n).bit_length() - 1 if n else 1 << 30


class _Img:
    """One image of a triangle: float coordinates, bit profile, and its polygon (built on demand)."""

    __slots__ = ("c", "xy", "box", "tz", "bl", "poly")

    c: Coords
    xy: tuple[float, ...]
    box: tuple[float, float, float, float]
    tz: int
    bl: int
    poly: Polygon | None

    def __init__(self, c: Coords, scale: int) -> None:
        self.c = c
        xy = self.xy = tuple(dyadic.to_float(v, scale) for v in c)
        self.box = (min(xy[0], xy[2], xy[4]), max(xy[0], xy[2], xy[4]), min(xy[1], xy[3], xy[5]), max(xy[1], xy[3], xy[5]))
        acc = 0
        top = 0
        for v in c:
            a = -v if v < 0 else v
            acc |= a
            if a > top:
                top = a
        self.tz = _lowbit(acc)
        self.bl = top.bit_length()
        self.poly = None

    def float64_exact(self, scale: int) -> bool:
        return all(dyadic.float64_exact(v, scale) for v in self.c)


def _geoms(imgs: Sequence[_Img]) -> npt.NDArray[np.object_]:
    """The polygons of *imgs* as a 1-d numpy object array (what Shapely's vectorised functions take)."""
    out = np.empty(len(imgs), dtype=object)
    out[:] = [im.poly for im in imgs]
    return out


class _Entry:
    __slots__ = ("c", "scale", "imgs")

    c: Coords
    scale: int
    imgs: dict[int, _Img]

    def __init__(self, c: Coords, scale: int) -> None:
        self.c = c
        self.scale = scale
        self.imgs = {}


class ShapelyCandidates:
    """The candidates of one sweep as the Shapely kernel holds them (see :meth:`ShapelyKernel.candidates`).

    Attributes
    ----------
    pairs : list of (Tri, int)
        What the R-tree proposed: a triangle and its image shift.
    ids, oxs : list of int
    imgs : list
        The cached images (float64 vertices ``xy``, bit profile, polygon).
    geoms : numpy array of shapely.Polygon
        The candidates' polygons (images shifted).
    box : tuple of 4 numpy arrays
        Their boxes (x0, x1, y0, y1), from their float64 vertices.
    tz, bl : numpy arrays of int
        Their bit profiles (lowest set bit, bit length of the largest integer).
    """

    __slots__ = ("pairs", "ids", "oxs", "sups", "imgs", "geoms", "box", "y0", "span", "tzmin", "blmax")

    pairs: list[Pair]
    ids: list[int]
    oxs: list[int]
    sups: list[Supports]
    imgs: list[_Img]
    geoms: npt.NDArray[np.object_]
    box: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]
    y0: int
    span: int
    tzmin: int
    blmax: int

    def __init__(self, pairs: list[Pair], imgs: list[_Img]) -> None:
        self.pairs = pairs
        self.ids = [b.id for b, _ in pairs]
        self.oxs = [ox for _, ox in pairs]
        self.sups = [b.s for b, _ in pairs]
        self.imgs = imgs
        self.geoms = _geoms(imgs)
        box = np.array([im.box for im in imgs], dtype=np.float64).reshape(len(imgs), 4)
        self.box = (box[:, 0], box[:, 1], box[:, 2], box[:, 3])    # x0, x1, y0, y1 of each polygon
        tz = [im.tz for im in imgs]
        bl = [im.bl for im in imgs]
        # the whole set's bit profile: certifies every pair at once when it is narrow enough
        self.span = max((y - x for x, y in zip(tz, bl)), default=0)
        self.tzmin = min(tz, default=0)
        self.blmax = max(bl, default=0)
        self.y0 = min((s[2] for s in self.sups), default=0)

    def __len__(self) -> int:
        return len(self.pairs)

    @property
    def tz(self) -> npt.NDArray[np.int64]:
        """The lowest set bit of each candidate."""
        return np.array([im.tz for im in self.imgs], dtype=np.int64)

    @property
    def bl(self) -> npt.NDArray[np.int64]:
        """The bit length of each candidate's largest integer."""
        return np.array([im.bl for im in self.imgs], dtype=np.int64)


def entry_float(txy: Sequence[float], bxy: Sequence[float], dx: float, limit: float = _INF) -> float:
    """First-contact drop (real units, float64) of T moving along (dx, -1) against B; inf: no contact below *limit*.

    ``txy`` and ``bxy`` are the six float coordinates of each.  The first
    contact of two convex polygons moving along a line is the smallest s
    at which a vertex of one meets an edge of the other: p + s v on the
    edge a + tau e of B, or q - s v on an edge of T, 0 <= tau <= 1; with
    w = p - a, ``s = cross(w, e) / cross(e, v)`` and ``tau = cross(w, v) /
    cross(e, v)`` (v the vertex's motion relative to the edge).  Edges
    parallel to v are skipped: their end points are end points of edges
    that are not.  Events at or beyond *limit* are not looked at.

    >>> entry_float((1.0, 2.0, 1.0, 3.0, 0.0, 2.0), (1.0, 0.0, 1.0, 1.0, 0.0, 0.0), 0)   # falls 1
    1.0
    """
    best = limit
    for pts, edg, vx, vy in ((txy, bxy, dx, -1), (bxy, txy, -dx, 1)):
        for j in (0, 2, 4):
            ax, ay = edg[j], edg[j + 1]
            k = j + 2 if j < 4 else 0
            ex, ey = edg[k] - ax, edg[k + 1] - ay
            den = ex * vy - ey * vx
            if not den:
                continue
            for i in (0, 2, 4):
                wx, wy = pts[i] - ax, pts[i + 1] - ay
                t = (wx * ey - wy * ex) / den
                if t < best:
                    tau = (wx * vy - wy * vx) / den
                    if 0.0 <= tau <= 1.0:
                        best = t
    return best


class ShapelyKernel(Kernel):
    """Shapely polygons and GEOS answers on the state's exact integers, certified or not.

    Parameters
    ----------
    certify : bool
        True (``shapely``): a float answer that could be wrong goes to the
        exact kernel, and is counted in ``fallbacks``; the runs are
        the exact kernel's bit for bit.  False (``shapely-float``): every
        float answer is trusted.
    contacts : {"pass", "triangle"}
        How a contact update (R15) asks GEOS: ``"pass"`` (default) one
        ``STRtree`` ``dwithin`` query and one vectorised distance call for
        every triangle the update recomputes; ``"triangle"`` one
        vectorised distance call per triangle, on the R-tree's candidates.

    Attributes
    ----------
    decisions : collections.Counter
        Pairs decided, by kind (``"sweep"``, ``"contact"``).
    fallbacks : collections.Counter
        Decisions handed to the exact kernel, by reason (see the module docstring).
    """

    native = True

    def __init__(self, certify: bool = True, contacts: str = "pass") -> None:
        if contacts not in ("pass", "triangle"):
            raise ValueError(f"contacts must be 'pass' or 'triangle', got {contacts!r}")
        self.certify = bool(certify)
        self.contacts = contacts
        self.name = "shapely" if self.certify else "shapely-float"
        self.exact = self.certify
        self.decisions: Counter[str] = Counter()
        self.fallbacks: Counter[str] = Counter()
        self._caches: weakref.WeakKeyDictionary[State, dict[int, _Entry]] = weakref.WeakKeyDictionary()

    # ------------------------------------------------------------ description
    @property
    def label(self) -> str:
        return self.name if self.contacts == "pass" else f"{self.name} contacts=triangle"

    @property
    def setting(self) -> Setting:
        return {} if self.contacts == "pass" else {"contacts": self.contacts}

    def counts(self) -> dict[str, dict[str, int]]:
        """``{"decisions": {...}, "fallbacks": {...}}``: what the kernel decided and what it handed to exact."""
        return {"decisions": dict(sorted(self.decisions.items())), "fallbacks": dict(sorted(self.fallbacks.items()))}

    def add_counts(self, summary: Mapping[str, object]) -> None:
        for name, counter in (("decisions", self.decisions), ("fallbacks", self.fallbacks)):
            part = summary.get(name, {})
            if not isinstance(part, Mapping) or not all(isinstance(v, int) and not isinstance(v, bool) for v in part.values()):
                raise ValueError(f"kernel counts {name!r} must map kinds to integers, got {part!r}")
            counter.update({str(k): v for k, v in part.items()})

    def summary(self) -> dict[str, object]:
        out = super().summary()
        out.update(self.counts())
        return out

    # ---------------------------------------------------------------- numbers
    number = EXACT.number
    fraction = EXACT.fraction
    halve = staticmethod(EXACT.halve)
    split = staticmethod(EXACT.split)

    def reach(self, state: State, r: int, eps: Fraction) -> int:
        return EXACT.reach(state, r, eps)

    # ----------------------------------------------------------------- cache
    def _cache(self, state: State) -> dict[int, _Entry]:
        cache = self._caches.get(state)
        if cache is None:
            cache = self._caches[state] = {}
        return cache

    def _image(self, cache: dict[int, _Entry], state: State, b: Tri, ox: int) -> _Img:
        """The cached image of *b* shifted by *ox* (rebuilt when b's coordinates or the scale changed)."""
        c = b.c
        e = cache.get(b.id)
        if e is None or e.c is not c or e.scale != state.scale:
            if len(cache) > 2 * len(state.tris) + 64:
                for tid in [tid for tid in cache if tid not in state.tris]:
                    del cache[tid]
            e = cache[b.id] = _Entry(c, state.scale)
        im = e.imgs.get(ox)
        if im is None:
            cc = c if not ox else (c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5])
            im = e.imgs[ox] = _Img(cc, state.scale)
        return im

    @staticmethod
    def _polygons(imgs: Sequence[_Img]) -> None:
        """Build the missing polygons of *imgs* in one vectorised call."""
        todo = [im for im in imgs if im.poly is None]
        if todo:
            ring = np.array([im.xy for im in todo], dtype=np.float64).reshape(len(todo), 3, 2)
            # an array of rings gives an array of polygons (the stubs cannot tell it from one ring)
            polys = cast("npt.NDArray[np.object_]", shapely.polygons(ring))
            for im, p in zip(todo, polys.tolist()):
                im.poly = p

    def polygon(self, state: State, t: Tri, ox: int = 0) -> Polygon:
        """The kernel's (cached) polygon of *t* shifted by *ox* state units.

        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 1, kernel=k)
        >>> k.polygon(st, st[2]).wkt                       # stored across the seam (R3)
        'POLYGON ((0 0, 0 1, -1 0, 0 0))'
        """
        im = self._image(self._cache(state), state, t, ox)
        self._polygons([im])
        assert im.poly is not None  # built just now
        return im.poly

    # ----------------------------------------------------------------- sweeps
    def candidates(self, state: State, t: Tri, pairs: Sequence[Pair]) -> ShapelyCandidates:
        cache = self._cache(state)
        scale = state.scale
        imgs: list[_Img] = []
        for b, ox in pairs:
            # the common case inline: the image is cached and its triangle has not moved
            e = cache.get(b.id)
            im = e.imgs.get(ox) if e is not None and e.c is b.c and e.scale == scale else None
            imgs.append(im if im is not None else self._image(cache, state, b, ox))
        self._polygons(imgs)
        return ShapelyCandidates(list(pairs), imgs)

    def _swept(self, txy: Sequence[float], dx: int, s: float) -> shapely.Geometry:
        """The region T sweeps moving by s' (dx, -1) for s' in [0, s]: a convex polygon (float64).

        It is the Minkowski sum of T with the segment: walking T counter-
        clockwise, a vertex between two back-facing edges stays, one
        between two front-facing edges is moved, and a vertex where they
        change gives both (the sides parallel to the motion start there).
        """
        wx, wy = dx * s, -s
        p = ((txy[0], txy[1]), (txy[2], txy[3]), (txy[4], txy[5]))
        front: list[bool] = []
        for i in range(3):
            ax, ay = p[i]
            bx, by = p[(i + 1) % 3]
            # outward normal of a counter-clockwise edge (ey, -ex), dotted with the motion
            front.append((by - ay) * wx - (bx - ax) * wy > 0)
        out: list[tuple[float, float]] = []
        for i in range(3):
            fp, fn = front[i - 1], front[i]
            x, y = p[i]
            if not fp and not fn:
                out.append((x, y))
            elif fp and fn:
                out.append((x + wx, y + wy))
            elif fn:
                out.append((x, y))
                out.append((x + wx, y + wy))
            else:
                out.append((x + wx, y + wy))
                out.append((x, y))
        # as WKB (little-endian polygon, one closed ring): the doubles go in bit for bit, and it is
        # cheaper than building the polygon from a coordinate array
        n = len(out) + 1
        return shapely.from_wkb(struct.pack(f"<BIII{2 * n}d", 1, 3, 1, n, *[v for p in out for v in p], *out[0]))

    def _prepare(self, state: State, t: Tri, d: int, cands: ShapelyCandidates) -> _Prepared | None:
        """What a sweep needs: the exact answers of the uncertified candidates, and the others in order.

        Returns ``(exact, order, txy, dx, sf)``: *exact* the ``(doubled drop,
        id, ox)`` the exact kernel gave for the candidates whose float
        answer could not be certified; *order* ``(lower bound, index)`` of
        the certified candidates whose boxes meet the swept region's box,
        in ascending lower bound of their entry drop (real units); T's
        float coordinates, the direction's dx and the sweep's length; or
        None when nothing can be met.
        """
        n = len(cands)
        if not n:
            return None
        c, ts = t.c, t.s
        # every overlap window ends before T's top passes the lowest candidate's bottom
        su = ts[3] - cands.y0
        if su <= 0:
            return None
        self.decisions["sweep"] += n
        scale = state.scale
        dx = DISPLACEMENT[d][0]
        exact: list[tuple[int, int, int]] = []
        idx: npt.NDArray[np.intp] | None = None
        if self.certify:
            acc, top = su, 0
            for v in c:
                a = -v if v < 0 else v
                acc |= a
                if a > top:
                    top = a
            tz, bl = _lowbit(acc), (top + su).bit_length()
            g = tz if tz < cands.tzmin else cands.tzmin
            b = bl if bl > cands.blmax else cands.blmax
            if not (max(cands.span, cands.blmax - tz, bl - cands.tzmin, bl - tz) <= SPAN_BITS
                    and scale - g <= RANGE_BITS and b - scale <= RANGE_BITS):
                gs = np.minimum(cands.tz, tz)
                bs = np.maximum(cands.bl, bl)
                ok = (bs - gs <= SPAN_BITS) & (scale - gs <= RANGE_BITS) & (bs - scale <= RANGE_BITS)
                texact = all(dyadic.float64_exact(v, scale) for v in c)
                sups, ids, oxs = cands.sups, cands.ids, cands.oxs
                for i in np.flatnonzero(~ok).tolist():
                    self.fallbacks[SWEEP_COORD if not (texact and cands.imgs[i].float64_exact(scale)) else SWEEP_BITS] += 1
                    lo = enter2(ts, sups[i], oxs[i], d)
                    if lo is not None:
                        exact.append((lo, ids[i], oxs[i]))
                idx = np.flatnonzero(ok)
        txy = tuple(dyadic.to_float(v, scale) for v in c)
        sf = dyadic.to_float(su, scale)
        # the swept region's box: only candidates whose boxes overlap it (open) can meet its interior
        tx0, tx1 = min(txy[0], txy[2], txy[4]), max(txy[0], txy[2], txy[4])
        ty0, ty1 = min(txy[1], txy[3], txy[5]), max(txy[1], txy[3], txy[5])
        x0, x1 = (tx0 - sf, tx1) if dx < 0 else (tx0, tx1 + sf) if dx > 0 else (tx0, tx1)
        bx0, bx1, by0, by1 = cands.box
        near = (bx0 < x1) & (bx1 > x0) & (by0 < ty1) & (by1 > ty0 - sf)
        idx = np.flatnonzero(near) if idx is None else idx[near[idx]]
        # a lower bound of each entry drop: T's bottom must pass B's top (and, moving
        # diagonally, T's trailing side B's far side)
        lb = ty0 - by1[idx]
        if dx < 0:
            lb = np.maximum(lb, tx0 - bx1[idx])
        elif dx > 0:
            lb = np.maximum(lb, bx0[idx] - tx1)
        return exact, sorted(zip(lb.tolist(), idx.tolist())), txy, dx, sf

    @overload
    def _scan(self, state: State, t: Tri, d: int, cands: ShapelyCandidates, pre: _Prepared, best: int | None,
              bid: int | None, target: None = None) -> tuple[int | None, int | None]: ...
    @overload
    def _scan(self, state: State, t: Tri, d: int, cands: ShapelyCandidates, pre: _Prepared, best: int | None,
              bid: int | None, target: int) -> list[tuple[int, int]]: ...
    def _scan(self, state: State, t: Tri, d: int, cands: ShapelyCandidates, pre: _Prepared, best: int | None,
              bid: int | None, target: int | None = None) -> tuple[int | None, int | None] | list[tuple[int, int]]:
        """Ask GEOS about the candidates in ascending lower bound, a few at a time, while one can still count.

        Without *target*: the smallest doubled drop and id (starting from
        *best*, *bid*).  With *target*: the ``(id, ox)`` met at exactly that
        doubled drop.
        """
        exact, order, txy, dx, sf = pre
        sh = state.scale + 1
        if target is not None:
            bound = math.nextafter(dyadic.to_float(target, sh), _INF)
            found: list[tuple[int, int]] = []
        else:
            bound = _INF if best is None else math.nextafter(dyadic.to_float(best, sh), _INF)
        sweep: shapely.Geometry | None = None
        geoms, ids = cands.geoms, cands.ids
        k, n = 0, len(order)
        while k < n and order[k][0] <= bound:
            j = min(n, k + _CHUNK)
            chunk = order[k:j]
            k = j
            if sweep is None:
                sweep = self._swept(txy, dx, sf)
            hits = shapely.relate_pattern(sweep, geoms[[i for _, i in chunk]], _II).tolist()
            for (lb, i), hit in zip(chunk, hits):
                if not hit or lb > bound:
                    continue
                lo = self._entry(state, t, d, cands, i, txy, dx, math.nextafter(bound, _INF))
                if lo is None:
                    continue
                if target is not None:
                    if lo == target:
                        found.append((ids[i], cands.oxs[i]))
                    continue
                cid = ids[i]
                if best is None or lo < best or (lo == best and cid < bid):  # type: ignore[operator]  # bid is set with best
                    best, bid = lo, cid
                    bound = math.nextafter(dyadic.to_float(best, sh), _INF)
        return found if target is not None else (best, bid)

    def _entry(self, state: State, t: Tri, d: int, cands: ShapelyCandidates, i: int, txy: Sequence[float], dx: int,
               limit: float) -> int | None:
        """The doubled drop at which *t* meets blocking candidate *i*, or None if not below *limit* (real units)."""
        s = entry_float(txy, cands.imgs[i].xy, dx, limit)
        if s >= limit:
            if limit != _INF or not self.certify:
                return None
            # GEOS said the interiors meet, yet no vertex meets an edge: do not trust either
            self.fallbacks[SWEEP_EVENT] += 1
            return enter2(t.s, cands.sups[i], cands.oxs[i], d)
        if s < 0:
            raise Overlap()
        sh = state.scale + 1
        v = math.ldexp(s, sh) if sh < 1000 else _INF
        if v != _INF and v.is_integer():
            return int(v)
        num, den = s.as_integer_ratio()
        q, rem = divmod(num << sh, den)
        if rem and self.certify:
            self.fallbacks[SWEEP_GRID] += 1
            return enter2(t.s, cands.sups[i], cands.oxs[i], d)
        return q + (2 * rem >= den)  # shapely-float: the nearest point of the grid

    def first_contact(  # type: ignore[override]  # cands: this kernel's own candidates()
        self, state: State, t: Tri, d: int, cands: ShapelyCandidates
    ) -> tuple[int | None, int | None]:
        pre = self._prepare(state, t, d, cands)
        if pre is None:
            return None, None
        best: int | None
        bid: int | None
        best = bid = None
        for lo, cid, _ in pre[0]:
            if best is None or lo < best or (lo == best and cid < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, cid
        return self._scan(state, t, d, cands, pre, best, bid)

    def contacts_at(  # type: ignore[override]  # cands: this kernel's own candidates()
        self, state: State, t: Tri, d: int, cands: ShapelyCandidates, drop2: int
    ) -> list[tuple[int, int]]:
        pre = self._prepare(state, t, d, cands)
        if pre is None:
            return []
        out = [(cid, ox) for lo, cid, ox in pre[0] if lo == drop2]
        return sorted(out + self._scan(state, t, d, cands, pre, None, None, target=drop2))

    def enter2_pair(self, state: State, t: Tri, b: Tri, ox: int, d: int) -> int | None:
        """The doubled drop at which *t* moving in *d* meets *b* (+ *ox*), or None, by this kernel (a tool, for checks).

        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> k.enter2_pair(st, st[5], st[1], 0, 0), k.enter2_pair(st, st[5], st[0], 0, 0)   # resting; 1 below that
        (0, 2)
        >>> k.enter2_pair(st, st[5], st[1], 0, 1) is None                                 # slides along 1's hypotenuse
        True
        """
        return self.first_contact(state, t, d, self.candidates(state, t, [(b, ox)]))[0]

    # --------------------------------------------------------------- contacts
    @staticmethod
    def _tolerance(eps: Fraction, rmax: int) -> float:
        """eps * 2**(-rmax/2) in float64 (rounded: eps = 1/10**6 is no float)."""
        t = math.ldexp(float(eps), -(rmax >> 1))
        return t * _SQRT_HALF if rmax & 1 else t

    def _decide(self, state: State, eps: Fraction, left: Sequence[_Img], right: Sequence[_Img],
                rl: npt.NDArray[np.int64], rr: npt.NDArray[np.int64], oxs: Sequence[int],
                tri_pairs: Sequence[tuple[Tri, Tri]], dist: npt.NDArray[np.float64] | None = None) -> list[bool]:
        """Contact decisions of image pairs (float answers where certified, exact otherwise); a bool list.

        *left*, *right*: the _Img of each side; *rl*, *rr*: generations;
        *oxs*: the shift of the right triangle relative to the left one's
        stored position (for the exact test); *tri_pairs*: (Tri, Tri).
        """
        n = len(left)
        if not n:
            return []
        self.decisions["contact"] += n
        if dist is None:
            self._polygons(left)
            self._polygons(right)
            dist = shapely.distance(_geoms(left), _geoms(right))
        rmax = np.maximum(rl, rr)
        tol = np.ldexp(float(eps), -(rmax >> 1)) * np.where(rmax & 1, _SQRT_HALF, 1.0)
        if not self.certify:
            trusted: list[bool] = (dist <= tol).tolist()
            return trusted
        yes = dist <= tol * (1 - DISTANCE_MARGIN)
        no = dist > tol * (1 + DISTANCE_MARGIN)
        scale = state.scale
        tz = np.minimum([im.tz for im in left], [im.tz for im in right])
        bl = np.maximum([im.bl for im in left], [im.bl for im in right])
        cert = (bl - tz <= SPAN_BITS) & (scale - tz <= RANGE_BITS) & (bl - scale <= RANGE_BITS)
        sure = cert & (yes | no)
        out: list[bool] = yes.tolist()
        if not sure.all():
            bounds = EXACT.tolerance(eps).bounds
            for i in np.flatnonzero(~sure).tolist():
                a, b = tri_pairs[i]
                if not cert[i]:
                    fe = left[i].float64_exact(scale) and right[i].float64_exact(scale)
                    self.fallbacks[CONTACT_BITS if fe else CONTACT_COORD] += 1
                else:
                    self.fallbacks[CONTACT_TOL] += 1
                lhs, rhs = bounds(max(a.r, b.r), scale)
                out[i] = in_contact(a.c, b.c, oxs[i], lhs, rhs, a.s, b.s)
        return out

    def contact(self, c1: Coords, c2: Coords, ox: int, r1: int, r2: int, eps: Fraction) -> bool:
        raise NotImplementedError("the Shapely kernel decides contacts on a state: use touching or contacts_of")

    def touching(self, state: State, t: Tri, pairs: Sequence[Pair], eps: Fraction) -> list[int]:
        if not pairs:
            return []
        cache = self._cache(state)
        me = self._image(cache, state, t, 0)
        right = [self._image(cache, state, b, ox) for b, ox in pairs]
        left = [me] * len(right)
        got = self._decide(state, eps, left, right, np.full(len(right), t.r), np.array([b.r for b, _ in pairs]),
                           [ox for _, ox in pairs], [(t, b) for b, _ in pairs])
        return [b.id for (b, _), yes in zip(pairs, got) if yes]

    def contacts_of(self, state: State, tids: Sequence[int], eps: Fraction) -> Contacts:
        if self.contacts == "triangle":
            return super().contacts_of(state, tids, eps)
        tris = state.tris
        if not tids:
            return []
        cache = self._cache(state)
        allt = list(tris.values())
        prim = [self._image(cache, state, b, 0) for b in allt]
        self._polygons(prim)
        tree = shapely.STRtree(_geoms(prim))
        wsc = state.Wsc
        index = state.index
        rmin = min(b.r for b in allt)
        # the largest tolerance, widened by far more than the rounding of any coordinate and distance,
        # so that the query cannot miss a pair the exact test would count
        big = max(state.W, dyadic.to_float(state.top(), state.scale)) + 2.0 ** max(0, (1 - rmin) // 2) + 2
        reach = self._tolerance(eps, rmin) * (1 + 2.0**-20) + 2.0**-40 * big
        qimgs: list[_Img] = []
        qtri: list[Tri] = []
        qshift: list[int] = []
        for tid in tids:
            a = tris[tid]
            x0, x1 = a.box[0] - reach, a.box[2] + reach
            for j in index.shifts(x0, x1):
                # a shifted by -j W meets b exactly when b shifted by +j W meets a
                qimgs.append(self._image(cache, state, a, -j * wsc))
                qtri.append(a)
                qshift.append(j * wsc)
        self._polygons(qimgs)
        qi, ti = tree.query(_geoms(qimgs), predicate="dwithin", distance=reach)
        recomputed = set(tids)
        order = {tid: k for k, tid in enumerate(tids)}
        left: list[_Img] = []
        right: list[_Img] = []
        rl: list[int] = []
        rr: list[int] = []
        oxs: list[int] = []
        tp: list[tuple[Tri, Tri]] = []
        for q, i in zip(qi.tolist(), ti.tolist()):
            a, b = qtri[q], allt[i]
            if a is b:
                continue
            if b.id in recomputed and order[b.id] < order[a.id]:
                continue  # decided from b (the first of the two)
            left.append(qimgs[q])
            right.append(prim[i])
            rl.append(a.r)
            rr.append(b.r)
            oxs.append(qshift[q])
            tp.append((a, b))
        got = self._decide(state, eps, left, right, np.array(rl, dtype=np.int64), np.array(rr, dtype=np.int64), oxs, tp)
        found: dict[int, list[int]] = {}
        for (a, b), yes in zip(tp, got):
            if yes:
                found.setdefault(a.id, []).append(b.id)
        return [(tid, found.get(tid, [])) for tid in tids]

    # ------------------------------------------------------------------ loads
    def _certified(self, state: State, imgs: Sequence[_Img], extra: int = 0) -> str | None:
        """None when the pair's floats are exact and their arithmetic too (the sweep's certificate), else the fallback kind.

        *extra* is a further integer the float computation uses (the
        upward reach of :meth:`above`).
        """
        tz = min(min(im.tz for im in imgs), _lowbit(extra))
        bl = max(max(im.bl for im in imgs), extra.bit_length()) + (1 if extra else 0)
        scale = state.scale
        if bl - tz <= SPAN_BITS and scale - tz <= RANGE_BITS and bl - scale <= RANGE_BITS:
            return None
        return LOAD_BITS if all(im.float64_exact(scale) for im in imgs) else LOAD_COORD

    def supports(self, state: State, t: Tri, pairs: Sequence[Pair]) -> list[tuple[int, int, int]]:
        """What *t* rests on among *pairs* (R22), decided by GEOS: ``(id, ox, extent)``.

        The candidates that block *t* in D at drop 0 are this kernel's
        :meth:`contacts_at` (certified sweeps).  The contact of each is
        ``shapely.intersection`` of the two polygons (touching triangles
        meet in a point or a segment), and its extent the x-extent of that
        geometry.  Under the sweep's certificate every coordinate is a
        float64 and every difference of two exact, and the intersection of
        two touching triangles has vertices of the two for its ends (checked
        exactly); otherwise the exact extent is taken, and counted.

        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> t = st[5]
        >>> pairs = [(b, ox) for b, ox in st.neighbours((0, 1, 1, 2)) if b is not t]
        >>> k.supports(st, t, pairs), k.decisions["load"], sum(k.fallbacks.values())
        ([(1, 0, 0), (4, 0, 1)], 2, 0)
        """
        if not pairs:
            return []
        cands = self.candidates(state, t, pairs)
        hits = self.contacts_at(state, t, 0, cands, 0)
        if not hits:
            return []
        where = {(b.id, ox): i for i, (b, ox) in enumerate(cands.pairs)}
        cache = self._cache(state)
        me = self._image(cache, state, t, 0)
        idx = [where[h] for h in hits]
        imgs = [cands.imgs[i] for i in idx]
        self._polygons([me])
        got = shapely.intersection(me.poly, cands.geoms[idx]).tolist()
        self.decisions["load"] += len(hits)
        scale = state.scale
        out: list[tuple[int, int, int]] = []
        for (bid, ox), i, im, g in zip(hits, idx, imgs, got):
            e = self._extent(state, me, im, g)
            if e is None:
                b = cands.pairs[i][0]
                e = contact_extent(t.c, t.s, b.c, b.s, ox)
            elif not self.certify:
                e = round(math.ldexp(e, scale))
            out.append((bid, ox, int(e)))
        return out

    def _extent(self, state: State, me: _Img, im: _Img, g: shapely.Geometry) -> float | int | None:
        """The x-extent of the contact *g* of *me* and *im*, or None to fall back to the exact one.

        An integer at the state's scale when certified, a float when trusted (``shapely-float``).
        """
        xy = shapely.get_coordinates(g).tolist()
        if not self.certify:
            return (max(p[0] for p in xy) - min(p[0] for p in xy)) if xy else 0.0
        why = self._certified(state, (me, im))
        if why is None:
            verts = {(me.xy[j], me.xy[j + 1]) for j in (0, 2, 4)} | {(im.xy[j], im.xy[j + 1]) for j in (0, 2, 4)}
            if xy and all((p[0], p[1]) in verts for p in xy):
                ext = max(p[0] for p in xy) - min(p[0] for p in xy)   # a difference of two exact floats: exact
                v = math.ldexp(ext, state.scale)
                if v.is_integer():
                    return int(v)
            why = LOAD_VERTEX
        self.fallbacks[why] += 1
        return None

    def above(self, state: State, t: Tri, b: Tri, ox: int) -> bool:
        """True when *b* (+ *ox*) lies above *t*, decided by GEOS: *b*'s interior meets the region *t* sweeps moving up.

        The region is *t* swept up past *b*'s top (``_swept`` with an
        upward motion); ``relate_pattern(region, b, "T********")`` is exact
        under the sweep's certificate, and the exact comparison of
        :func:`~triclast.kernel.support.lies_above` decides otherwise.

        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> k.above(st, st[0], st[1], 0), k.above(st, st[1], st[0], 0), k.above(st, st[1], st[5], 0)
        (True, False, True)
        """
        self.decisions["load"] += 1
        cache = self._cache(state)
        me = self._image(cache, state, t, 0)
        im = self._image(cache, state, b, ox)
        reach = b.s[3] - t.s[2] + 1
        if reach <= 0:
            return False
        if self.certify:
            why = self._certified(state, (me, im), reach)
            if why is not None:
                self.fallbacks[why] += 1
                return lies_above(t.s, b.s, ox)
        self._polygons([im])
        region = self._swept(me.xy, 0, -dyadic.to_float(reach, state.scale))
        return bool(shapely.relate_pattern(region, im.poly, _II))
