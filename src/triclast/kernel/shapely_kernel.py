"""The design card's engine: Shapely polygons and GEOS distances, float64 geometry certified against the exact kernel.

Every triangle is held as a Shapely 2.x polygon (float64), cached per
state and rebuilt when its coordinates change; the R-tree is the state's
own (``State.index``, wrap-around images included).
The kernel is *native*: the state keeps its exact integers at the shared
``2**S`` and moves, splits and scale refinements are the exact kernel's;
only the geometric **decisions** are made in float64:

Sweeps (R7), ``sweeps="filter"`` (default)
    The separating-axis sweep of :mod:`triclast.kernel.sweep` on each
    triangle's float64 supports (the extents of its float64 polygon on
    the axes x, y, x + y and x - y), run by the exact kernel's own loop
    (:func:`~triclast.kernel.exact.first_contact_of`): additions,
    subtractions, doublings and comparisons, which float64 does exactly
    on every certified pair, so the float answer *is* the exact one
    there.  The supports are kept per state and brought up to date from
    the state's change notices, and one comparison of the state's bit
    bounds certifies every pair of a sweep at once (the kernel's ``_Floats``);
    when one fragment of fine bits anywhere makes those too wide, the bounds
    of the sweep's own triangles do, and only a sweep near such a fragment
    makes each pair's profile.
    GEOS is not asked: it cannot decide a pair in the time the whole
    float sweep of a candidate set takes (docs/accuracy.md measures both).
Sweeps (R7), ``sweeps="geos"``
    The design card's predicate: the region swept by the falling
    triangle (the convex hull of T and T + S dir, S far enough to cover
    every overlap window) is tested against the candidates' polygons with
    one vectorised GEOS call, ``shapely.relate_pattern(swept, candidates,
    "T********")``: a candidate blocks exactly when its interior meets
    the interior of the swept region, so sliding along an edge and passing
    a corner (boundaries only) do not block.  For each blocking candidate
    the entry drop is computed in float64 from the polygons' coordinates:
    the first contact of two convex polygons moving along a line is the
    smallest parameter at which a vertex of one meets an edge of the other
    (both ways), and for convex shapes whose interiors do meet that is
    where they start to overlap.  Same answers, 3-4 times the cost.
Contacts (R15)
    ``shapely.distance`` against the tolerance ``eps * min(d)``, either per
    triangle (:meth:`ShapelyKernel.touching`, vectorised over its R-tree
    candidates) or for a whole update at once
    (:meth:`ShapelyKernel.contacts_of`: the R-tree's candidates of every
    triangle the update recomputes, found triangle by triangle for a few and
    by one ``STRtree`` query for 64 or more and a sixteenth of the state, then one
    vectorised distance call).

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
image shift and, for a GEOS sweep, the swept region's far end) and b the
bit length of the largest.  When ``b - g <= 50`` (and ``S - g``, ``b - S``
stay within +-500, far from float64's exponent limits):

- every coordinate, and every support (x + y and x - y included), is a
  float64 exactly;
- every coordinate difference, and every sum of up to four of them, is a
  multiple of ``2**(g - S)`` below ``2**53`` of those units: exact (the
  filter's sweep adds and subtracts at most three supports, whose sum
  stays below ``2**(b + 3)``);
- every edge vector component of a model triangle is 0 or a power of two
  (legs and hypotenuses are horizontal, vertical or at 45 degrees, with
  dyadic lengths), so every product of a difference with an edge
  component is exact, and so is every division by a cross product of an
  edge with a direction (0, or plus or minus a power of two).

Hence the filter's sweep is exact, GEOS's orientation tests, which decide
the DE-9IM pattern (a fast float filter, then double-double arithmetic),
are exact on these inputs, the float64 entry drop is exact (its
integrality at the state's grid is checked once more before use), and ``shapely.distance`` (GEOS's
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
    defensive: the float entry was not a multiple of the grid, or
    GEOS said "blocks" but no vertex meets an edge (never seen; would be
    counted, not trusted).

With ``certify=False`` (``--accuracy shapely-float``) the same kernel
trusts every float answer: coordinates and supports are rounded to
float64, the sweep runs on the rounded numbers (or GEOS decides on the
rounded polygons), entry drops are rounded to the state's grid and
contacts are ``distance <= tolerance`` in float64.  It shows where plain
float64 geometry departs from the contract.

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
from triclast.kernel.exact import EXACT, first_contact_of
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
#: contacts_of asks one STRtree query for _SET_MIN triangles or more when len(tids) * _WHOLE_SET >= the state's
#: triangles, the R-tree per triangle otherwise (40x40 loose sample, 2880 triangles: 180 of them cost 24 ms one way
#: and 29 the other, 90 cost 13 and 12, 45 cost 8 and 6)
_WHOLE_SET = 16
_SET_MIN = 64


class _OffGrid(Exception):
    """A certified float entry that is no multiple of the grid (defensive: never seen)."""


def _lowbit(n: int) -> int:
    """Index of the lowest set bit of n > 0 (a huge number for 0: it constrains nothing)."""
    return (n & -n).bit_length() - 1 if n else 1 << 30


class _Img:
    """One image of a triangle: float coordinates, bit profile, and its polygon (built on demand).

    The cache holds a triangle's own image (``ox = 0``), which keeps its
    shifted images in *shifted* (they are rebuilt with it, when the
    triangle's coordinates or the scale change).
    """

    __slots__ = ("c", "scale", "xy", "tz", "bl", "poly", "shifted")

    c: Coords
    scale: int
    xy: tuple[float, ...]
    tz: int
    bl: int
    poly: Polygon | None
    shifted: dict[int, _Img] | None

    def __init__(self, c: Coords, scale: int) -> None:
        self.c = c
        self.scale = scale
        self.xy = _floats_of(c, scale)
        self.tz, self.bl = _profile(c)
        self.poly = None
        self.shifted = None

    @property
    def box(self) -> tuple[float, float, float, float]:
        """(x0, x1, y0, y1) of the float vertices."""
        xy = self.xy
        return min(xy[0], xy[2], xy[4]), max(xy[0], xy[2], xy[4]), min(xy[1], xy[3], xy[5]), max(xy[1], xy[3], xy[5])

    def float64_exact(self, scale: int) -> bool:
        return all(dyadic.float64_exact(v, scale) for v in self.c)


def _to_float(n: int, scale: int) -> float:
    """``n / 2**scale`` rounded to float64, infinite beyond its range (such a pair is never certified)."""
    try:
        return dyadic.to_float(n, scale)
    except OverflowError:
        return _INF if n > 0 else -_INF


def _floats_of(ns: Sequence[int], scale: int) -> tuple[float, ...]:
    """:func:`_to_float` of every integer of *ns* (one division each: correctly rounded)."""
    one = 1 << scale
    try:
        return tuple([n / one for n in ns])
    except OverflowError:  # beyond float64's range (never certified)
        return tuple([_to_float(n, scale) for n in ns])


def _geoms(imgs: Sequence[_Img]) -> npt.NDArray[np.object_]:
    """The polygons of *imgs* as a 1-d numpy object array (what Shapely's vectorised functions take)."""
    out = np.empty(len(imgs), dtype=object)
    out[:] = [im.poly for im in imgs]
    return out


def _profile(c: Sequence[int]) -> tuple[int, int]:
    """(lowest set bit, bit length of the largest magnitude) of six integers *c* (the lowest of 0: 2**30)."""
    # the lowest set bit of an OR is the lowest of any (two's complement keeps it for negative numbers)
    acc = c[0] | c[1] | c[2] | c[3] | c[4] | c[5]
    return ((acc & -acc).bit_length() - 1 if acc else 1 << 30), max(max(c), -min(c)).bit_length()


class _Sup:
    """A triangle as the float filter sweeps it: its float supports and its id (what the exact kernel's loop reads).

    One object per triangle, updated in place when the triangle moves, so
    that a list of them made for one sweep still holds for the next.  *tz*
    and *bl* are its bit profile (:func:`_profile` of its stored integers),
    what :meth:`_Floats.certifies` bounds a sweep with.
    """

    __slots__ = ("s", "id", "tz", "bl")

    s: Supports  # float64 numbers, typed as the reference's (see first_contact_of)
    id: int
    tz: int
    bl: int

    def __init__(self, tid: int) -> None:
        self.id = tid


class _Shifts(dict[int, int]):
    """Image shifts (state units) in real units, float64 (typed as the reference's, see first_contact_of).

    Asking a new one widens the store's bounds.
    """

    def __init__(self, store: _Floats, scale: int) -> None:
        super().__init__()
        self.store = store
        self.scale = scale

    def __missing__(self, ox: int) -> int:
        v = self[ox] = cast(int, _to_float(ox, self.scale))
        self.store.widen(ox)
        return v


class _Floats:
    """The float filter's view of one state: every triangle's float supports and bit profile, by id.

    Kept up to date from the state's own change notices
    (:meth:`~triclast.state.State.watch`: ids added, removed or moved),
    and rebuilt whole when the scale changes (its epoch).  *tz* and *bl*
    bound the bit profile of every triangle (and of every one that was
    here since the rebuild) and of every image shift asked: when they are
    narrow enough, *ok* says that every pair of every sweep is certified
    (see the module docstring).  *last* is the last candidate list made,
    with the R-tree's answer it was made from (see :meth:`ShapelyKernel.candidates`).
    """

    __slots__ = ("watch", "epoch", "scale", "sups", "tz", "bl", "stz", "sbl", "ok", "shifts", "last")

    def __init__(self, state: State) -> None:
        self.watch = state.watch()
        self.epoch = -1
        self.sups: dict[int, _Sup] = {}
        self._rebuild(state.scale)

    def _rebuild(self, scale: int) -> None:
        self.scale = scale
        self.tz, self.bl = 1 << 30, 0
        self.stz, self.sbl = 1 << 30, -1  # the shifts' (sbl < 0: none)
        self.ok = True
        self.shifts = _Shifts(self, scale)
        self.last: tuple[Sequence[Pair], list[tuple[_Sup, int]]] | None = None

    def sync(self, state: State) -> None:
        """Bring the triangles that changed up to date (the caller checks first that something did)."""
        tris = state.tris
        if self.epoch != state.epoch:
            self.epoch = state.epoch
            self.watch.clear()
            self._rebuild(state.scale)
            todo: Sequence[int] = list(tris)
        else:
            todo = list(self.watch)
            self.watch.clear()
        scale = state.scale
        sups = self.sups
        tzmin, blmax = self.tz, self.bl
        for tid in todo:
            t = tris.get(tid)
            if t is None:
                sups.pop(tid, None)
                continue
            sup = sups.get(tid)
            if sup is None:
                sup = sups[tid] = _Sup(tid)
            # the exact supports, each rounded once (exact whenever the pair is certified)
            sup.s = cast(Supports, _floats_of(t.s, scale))
            sup.tz, sup.bl = tz, bl = _profile(t.c)
            if tz < tzmin:
                tzmin = tz
            if bl > blmax:
                blmax = bl
        if tzmin != self.tz or blmax != self.bl:
            self.tz, self.bl = tzmin, blmax
            self._certify()

    def widen(self, ox: int) -> None:
        """Take the image shift *ox* into the bounds."""
        m = -ox if ox < 0 else ox
        self.stz = min(self.stz, _lowbit(m))
        self.sbl = max(self.sbl, m.bit_length())
        self._certify()

    def certifies(self, me: _Sup, floats: Sequence[tuple[_Sup, int]]) -> bool:
        """Whether the bounds of one sweep (*me* against *floats*) certify each of its pairs, when :attr:`ok` does not.

        The state's bounds hold every triangle's bits, so one fragment of
        fine bits anywhere (a deep split, a long settling cascade) makes
        them too wide for every sweep; this sweep's own triangles then
        decide.  Their lowest bit and largest bit length (an image shift
        taken in as :meth:`widen` takes it, carry bit included) bound every
        pair's own profile, so True means that each pair would be
        certified on its own (:meth:`ShapelyKernel._split`), without making
        the pairs' profiles.
        """
        lowest, longest = me.tz, me.bl
        shifted = False
        for f, oxf in floats:
            if f.tz < lowest:
                lowest = f.tz
            if f.bl > longest:
                longest = f.bl
            if oxf:
                shifted = True
        if shifted:
            lowest = min(self.stz, lowest)
            longest = 1 + max(self.sbl, longest)  # the carry of c + ox, as in _certify
        fine, large = self.scale - lowest, longest - self.scale
        return longest - lowest <= SPAN_BITS and fine <= RANGE_BITS and large <= RANGE_BITS

    def _certify(self) -> None:
        lowest, longest, scale = self.tz, self.bl, self.scale
        if self.sbl >= 0:
            lowest = min(lowest, self.stz)
            longest = max(longest, self.sbl) + 1  # |c + ox| < 2 max(|c|, |ox|)
        self.ok = longest - lowest <= SPAN_BITS and scale - lowest <= RANGE_BITS and longest - scale <= RANGE_BITS


class ShapelyCandidates:
    """The candidates of one sweep as the Shapely kernel holds them (see :meth:`ShapelyKernel.candidates`).

    Made by :meth:`filter` or :meth:`geos` (the kernel's two ways of sweeping),
    never by a caller, who only hands them back to the kernel.

    Parameters
    ----------
    t : Tri
        The moving triangle (the subject).
    source : sequence of Pair
        What the R-tree proposed, ``(Tri, ox)``, perhaps with *t* among them.
    pairs : list of Pair, optional
        The same with *t* left out, when the maker has it already.

    Attributes
    ----------
    pairs : list of (Tri, int)
        What the R-tree proposed: a triangle and its image shift (the subject left out).
    ids, oxs : list of int
        Their ids and image shifts.
    sups : list of tuple
        The triangles' exact supports (unshifted), for the exact kernel.
    floats : list of (_Sup, float)
        ``sweeps="filter"``: each candidate's float supports and id, and
        its image shift in float (0 when none), in the order of *pairs*
        (typed as the reference kernel's integers, which the sweep takes).
    imgs : list
        ``sweeps="geos"``: the cached images (float64 vertices ``xy``, bit
        profile, polygon).
    geoms : numpy array of shapely.Polygon
        ``sweeps="geos"``: the candidates' polygons (images shifted).
    box : tuple of 4 numpy arrays
        ``sweeps="geos"``: their boxes (x0, x1, y0, y1), from their float64 vertices.
    tz, bl : numpy arrays of int
        Their bit profiles (lowest set bit, bit length of the largest integer).
    y0 : int
        ``sweeps="geos"``: the lowest bottom of the candidates, the state's
        integer at its scale.
    span, tzmin, blmax : int
        ``sweeps="geos"``: the whole set's bit profile: the widest ``bl - tz``
        of a candidate, the lowest ``tz`` and the highest ``bl``; when they are
        narrow enough every pair is certified at once.

    Examples
    --------
    >>> from triclast.state import State
    >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
    >>> cands = k.candidates(st, st[5], [(st[1], 0), (st[4], 0), (st[5], 0)])
    >>> type(cands).__name__, len(cands), cands.ids, cands.oxs
    ('ShapelyCandidates', 2, [1, 4], [0, 0])
    """

    __slots__ = ("source", "t", "_pairs", "floats", "_tz", "_bl", "imgs", "geoms", "box", "y0", "span", "tzmin",
                 "blmax")

    source: Sequence[Pair]
    t: Tri
    _pairs: list[Pair] | None
    floats: list[tuple[_Sup, int]]
    _tz: npt.NDArray[np.int64] | None
    _bl: npt.NDArray[np.int64] | None
    imgs: list[_Img]
    geoms: npt.NDArray[np.object_]
    box: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]
    y0: int
    span: int
    tzmin: int
    blmax: int

    def __init__(self, t: Tri, source: Sequence[Pair], pairs: list[Pair] | None = None) -> None:
        self.t = t
        self.source = source
        self._pairs = pairs
        self._tz = self._bl = None

    @classmethod
    def filter(cls, t: Tri, pairs: Sequence[Pair], store: _Floats) -> ShapelyCandidates:
        """The candidates as the float filter sweeps them: their float supports, *t* left out.

        Parameters
        ----------
        t : Tri
            The moving triangle.
        pairs : sequence of Pair
            ``(Tri, ox)`` as the R-tree proposed them; a tuple may be handed again
            for the next check with another subject, and its float supports are reused.
        store : _Floats
            The kernel's float supports of the state, up to date.

        Returns
        -------
        ShapelyCandidates
            With ``floats`` set.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)           # sweeps="filter"
        >>> cands = k.candidates(st, st[5], [(st[1], 0), (st[5], 0)])       # made by filter
        >>> len(cands.floats), k.first_contact(st, st[5], 0, cands)
        (1, (0, 1))
        """
        self = cls(t, pairs)
        last = store.last
        if last is not None and last[0] is pairs:
            # the answer the last check had (a shared query, a tuple): its objects follow the triangles' moves
            me = store.sups[t.id]
            self.floats = [f for f in last[1] if f[0] is not me]
            return self
        sups, shifts = store.sups, store.shifts
        if isinstance(pairs, tuple):
            # immutable: it may be handed again for the next check, with another subject left out
            every = [(sups[b.id], ox and shifts[ox]) for b, ox in pairs]
            store.last = (pairs, every)
            mine = sups.get(t.id)
            self.floats = [f for f in every if f[0] is not mine]
        else:
            self.floats = [(sups[b.id], ox and shifts[ox]) for b, ox in pairs if b is not t]
        return self

    @classmethod
    def geos(cls, t: Tri, pairs: list[Pair], imgs: list[_Img]) -> ShapelyCandidates:
        """The candidates as GEOS sweeps them: their cached images and polygons.

        Parameters
        ----------
        t : Tri
            The moving triangle.
        pairs : list of Pair
            ``(Tri, ox)``, *t* left out.
        imgs : list of _Img
            The kernel's cached images of *pairs*, in their order, polygons built.

        Returns
        -------
        ShapelyCandidates
            With ``imgs``, ``geoms``, ``box`` and the bit profiles set.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(sweeps="geos"); st = State.solid(2, 2, kernel=k)
        >>> cands = k.candidates(st, st[5], [(st[1], 0), (st[4], 0)])      # made by geos
        >>> [g.geom_type for g in cands.geoms], k.first_contact(st, st[5], 0, cands)
        (['Polygon', 'Polygon'], (0, 1))
        """
        self = cls(t, pairs, pairs)
        self.imgs = imgs
        self.geoms = _geoms(imgs)
        box = np.array([im.box for im in imgs], dtype=np.float64).reshape(len(imgs), 4)
        self.box = (box[:, 0], box[:, 1], box[:, 2], box[:, 3])    # x0, x1, y0, y1 of each polygon
        self.y0 = min((s[2] for s in self.sups), default=0)
        tz = [im.tz for im in imgs]
        bl = [im.bl for im in imgs]
        self._tz, self._bl = np.array(tz, dtype=np.int64), np.array(bl, dtype=np.int64)
        # the whole set's bit profile: certifies every pair at once when it is narrow enough
        self.span = max((y - x for x, y in zip(tz, bl)), default=0)
        self.tzmin = min(tz, default=0)
        self.blmax = max(bl, default=0)
        return self

    @property
    def pairs(self) -> list[Pair]:
        """The candidates ``(Tri, ox)``, the subject left out."""
        if self._pairs is None:
            t = self.t
            self._pairs = [p for p in self.source if p[0] is not t]
        return self._pairs

    @property
    def ids(self) -> list[int]:
        """The candidates' ids, in the order of :attr:`pairs`."""
        return [b.id for b, _ in self.pairs]

    @property
    def oxs(self) -> list[int]:
        """The candidates' image shifts, in the order of :attr:`pairs`."""
        return [ox for _, ox in self.pairs]

    @property
    def sups(self) -> list[Supports]:
        """The candidates' exact supports (unshifted), in the order of :attr:`pairs`."""
        return [b.s for b, _ in self.pairs]

    def __len__(self) -> int:
        return len(self.floats) if self._pairs is None else len(self._pairs)

    @property
    def tz(self) -> npt.NDArray[np.int64]:
        """The lowest set bit of each candidate (image shift included)."""
        if self._tz is None:
            self._profiles()
        assert self._tz is not None  # set by _profiles
        return self._tz

    @property
    def bl(self) -> npt.NDArray[np.int64]:
        """The bit length of each candidate's largest integer (image shift included)."""
        if self._bl is None:
            self._profiles()
        assert self._bl is not None  # set by _profiles
        return self._bl

    def _profiles(self) -> None:
        tz, bl = [], []
        for b, ox in self.pairs:
            c = b.c
            p = _profile(c if not ox else (c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5]))
            tz.append(p[0])
            bl.append(p[1])
        self._tz, self._bl = np.array(tz, dtype=np.int64), np.array(bl, dtype=np.int64)


def entry_float(txy: Sequence[float], bxy: Sequence[float], dx: float, limit: float = _INF) -> float:
    """First-contact drop (real units, float64) of T moving along (dx, -1) against B, or *limit* when none is below it.

    ``txy`` and ``bxy`` are the six float coordinates of each.  The first
    contact of two convex polygons moving along a line is the smallest s
    at which a vertex of one meets an edge of the other: p + s v on the
    edge a + tau e of B, or q - s v on an edge of T, 0 <= tau <= 1; with
    w = p - a, ``s = cross(w, e) / cross(e, v)`` and ``tau = cross(w, v) /
    cross(e, v)`` (v the vertex's motion relative to the edge).  Edges
    parallel to v are skipped: their end points are end points of edges
    that are not.  Events at or beyond *limit* are not looked at.

    Parameters
    ----------
    txy, bxy : sequence of float
        The six coordinates ``(px, py, qx, qy, rx, ry)`` of the moving T and the fixed B.
    dx : float
        The motion's x per unit of drop: 0 (D), -1 (L) or 1 (R) (R6).
    limit : float
        Events at or beyond it are not looked at.

    Returns
    -------
    float
        The drop s of the first contact, or *limit* (``inf`` by default) when there is none below it.

    Examples
    --------
    >>> T, B = (1.0, 2.0, 1.0, 3.0, 0.0, 2.0), (1.0, 0.0, 1.0, 1.0, 0.0, 0.0)
    >>> entry_float(T, B, 0), entry_float(T, B, 0, limit=0.5), entry_float(T, B, -1)   # falls 1; none moving left
    (1.0, 0.5, inf)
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
    sweeps : {"filter", "geos"}
        How it sweeps (R7): ``"filter"`` (default) the separating-axis sweep
        on float64 supports, ``"geos"`` GEOS's ``relate_pattern`` on the
        swept region (see the module docstring).

    Attributes
    ----------
    decisions : collections.Counter
        Pairs decided, by kind (``"sweep"``, ``"contact"``, ``"load"``).
    fallbacks : collections.Counter
        Decisions handed to the exact kernel, by reason (see the module docstring).

    Raises
    ------
    ValueError
        *contacts* or *sweeps* is none of its values.

    Examples
    --------
    >>> ShapelyKernel().label, ShapelyKernel(certify=False).label, ShapelyKernel(sweeps="geos").setting
    ('shapely', 'shapely-float', {'sweeps': 'geos'})
    >>> ShapelyKernel(contacts="all")
    Traceback (most recent call last):
    ...
    ValueError: contacts must be 'pass' or 'triangle', got 'all'
    """

    #: True: it runs on the state's exact integers at its shared power of two (:class:`~triclast.kernel.protocol.Kernel`)
    native = True

    def __init__(self, certify: bool = True, contacts: str = "pass", sweeps: str = "filter") -> None:
        if contacts not in ("pass", "triangle"):
            raise ValueError(f"contacts must be 'pass' or 'triangle', got {contacts!r}")
        if sweeps not in ("filter", "geos"):
            raise ValueError(f"sweeps must be 'filter' or 'geos', got {sweeps!r}")
        self.certify = bool(certify)
        self.contacts = contacts
        self.sweeps = sweeps
        self.name = "shapely" if self.certify else "shapely-float"
        self.exact = self.certify
        self.decisions: Counter[str] = Counter()
        self.fallbacks: Counter[str] = Counter()
        self._caches: weakref.WeakKeyDictionary[State, dict[int, _Img]] = weakref.WeakKeyDictionary()
        self._stores: weakref.WeakKeyDictionary[State, _Floats] = weakref.WeakKeyDictionary()
        self._hot: tuple[weakref.ref[State], _Floats] | None = None  # the state asked last, and its store

    # ------------------------------------------------------------ description
    @property
    def label(self) -> str:
        return " ".join([self.name] + [f"{k}={v}" for k, v in self.setting.items()])

    @property
    def setting(self) -> Setting:
        out: Setting = {}
        if self.contacts != "pass":
            out["contacts"] = self.contacts
        if self.sweeps != "filter":
            out["sweeps"] = self.sweeps
        return out

    def counts(self) -> dict[str, dict[str, int]]:
        """``{"decisions": {...}, "fallbacks": {...}}``: what the kernel decided and what it handed to exact.

        Returns
        -------
        dict of str to dict of str to int
            ``decisions`` and ``fallbacks`` as plain dicts, sorted by kind.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> k.enter2_pair(st, st[5], st[1], 0, 0)
        0
        >>> k.counts()
        {'decisions': {'sweep': 1}, 'fallbacks': {}}
        """
        return {"decisions": dict(sorted(self.decisions.items())), "fallbacks": dict(sorted(self.fallbacks.items()))}

    def add_counts(self, summary: Mapping[str, object]) -> None:
        """Add the counts of an earlier part of the run, as :meth:`summary` gave them (a checkpoint keeps them).

        Parameters
        ----------
        summary : mapping of str to object
            An earlier :meth:`summary`: its ``decisions`` and ``fallbacks`` map kinds to integers.

        Raises
        ------
        ValueError
            A part that maps a kind to something else than an integer.

        Examples
        --------
        >>> k = ShapelyKernel()
        >>> k.add_counts({"mode": "shapely", "decisions": {"sweep": 5}, "fallbacks": {"sweep: float arithmetic not exact": 1}})
        >>> k.counts()
        {'decisions': {'sweep': 5}, 'fallbacks': {'sweep: float arithmetic not exact': 1}}
        """
        for name, counter in (("decisions", self.decisions), ("fallbacks", self.fallbacks)):
            part = summary.get(name, {})
            if not isinstance(part, Mapping) or not all(isinstance(v, int) and not isinstance(v, bool) for v in part.values()):
                raise ValueError(f"kernel counts {name!r} must map kinds to integers, got {part!r}")
            counter.update({str(k): v for k, v in part.items()})

    def summary(self) -> dict[str, object]:
        """What a run's summary records of its kernel: the mode, its setting and :meth:`counts`.

        Returns
        -------
        dict of str to object
            ``mode``, ``setting``, ``decisions`` and ``fallbacks``.

        Examples
        --------
        >>> ShapelyKernel(contacts="triangle").summary()
        {'mode': 'shapely', 'setting': {'contacts': 'triangle'}, 'decisions': {}, 'fallbacks': {}}
        """
        out = super().summary()
        out.update(self.counts())
        return out

    # ---------------------------------------------------------------- numbers
    #: the exact kernel's :meth:`~triclast.kernel.exact.ExactKernel.number`: the state's numbers are its integers
    number = EXACT.number
    #: the exact kernel's :meth:`~triclast.kernel.exact.ExactKernel.fraction`
    fraction = EXACT.fraction
    halve = staticmethod(EXACT.halve)
    split = staticmethod(EXACT.split)

    def reach(self, state: State, r: int, eps: Fraction) -> int:
        """How far to grow a triangle's box to find every contact: the exact kernel's margin (R15).

        Parameters
        ----------
        state : State
            The state (its scale).
        r : int
            The triangle's generation.
        eps : fractions.Fraction
            The contact tolerance.

        Returns
        -------
        int
            The margin, in the state's integers.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> ShapelyKernel().reach(st, 0, EPS) == EXACT.reach(st, 0, EPS) == 1
        True
        """
        return EXACT.reach(state, r, eps)

    # ----------------------------------------------------------------- cache
    def _cache(self, state: State) -> dict[int, _Img]:
        cache = self._caches.get(state)
        if cache is None:
            cache = self._caches[state] = {}
        return cache

    def _floats(self, state: State) -> _Floats:
        """The float filter's view of *state*, up to date."""
        hot = self._hot
        if hot is not None and hot[0]() is state:
            store = hot[1]
        else:
            found = self._stores.get(state)
            store = self._stores[state] = _Floats(state) if found is None else found
            self._hot = (weakref.ref(state), store)
        if store.watch or store.epoch != state.epoch:
            store.sync(state)
        return store

    def _image(self, cache: dict[int, _Img], state: State, b: Tri, ox: int) -> _Img:
        """The cached image of *b* shifted by *ox* (rebuilt when b's coordinates or the scale changed)."""
        c = b.c
        im = cache.get(b.id)
        if im is None or im.c is not c or im.scale != state.scale:
            if len(cache) > 2 * len(state.tris) + 64:
                for tid in [tid for tid in cache if tid not in state.tris]:
                    del cache[tid]
            im = cache[b.id] = _Img(c, state.scale)
        if not ox:
            return im
        shifted = im.shifted
        if shifted is None:
            shifted = im.shifted = {}
        img = shifted.get(ox)
        if img is None:
            img = shifted[ox] = _Img((c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5]), state.scale)
        return img

    def _images(self, cache: dict[int, _Img], state: State, pairs: Sequence[Pair]) -> list[_Img]:
        """The cached images of *pairs* ``(Tri, ox)``, as :meth:`_image` gives them one by one."""
        scale = state.scale
        image = self._image
        out: list[_Img] = []
        for b, ox in pairs:
            # the common case inline: the triangle's own image, cached, and the triangle has not moved
            im = cache.get(b.id)
            out.append(im if im is not None and not ox and im.c is b.c and im.scale == scale else image(cache, state, b, ox))
        return out

    @staticmethod
    def _polygons(imgs: Sequence[_Img]) -> None:
        """Build the missing polygons of *imgs* in one vectorised call."""
        todo = [im for im in imgs if im.poly is None]
        if todo:
            todo = list(dict.fromkeys(todo))  # an image may be listed more than once (one per pair)
            ring = np.array([im.xy for im in todo], dtype=np.float64).reshape(len(todo), 3, 2)
            # an array of rings gives an array of polygons (the stubs cannot tell it from one ring)
            polys = cast("npt.NDArray[np.object_]", shapely.polygons(ring))
            for im, p in zip(todo, polys.tolist()):
                im.poly = p

    def polygon(self, state: State, t: Tri, ox: int = 0) -> Polygon:
        """The kernel's (cached) polygon of *t* shifted by *ox* state units.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The triangle.
        ox : int
            The image shift, state units.

        Returns
        -------
        shapely.Polygon
            Its float64 polygon, in real units.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 1, kernel=k)
        >>> k.polygon(st, st[2]).wkt                       # stored across the seam (R3)
        'POLYGON ((0 0, 0 1, -1 0, 0 0))'
        >>> k.polygon(st, st[2], 2).wkt
        'POLYGON ((2 0, 2 1, 1 0, 2 0))'
        """
        im = self._image(self._cache(state), state, t, ox)
        self._polygons([im])
        assert im.poly is not None  # built just now
        return im.poly

    # ----------------------------------------------------------------- sweeps
    def candidates(self, state: State, t: Tri, pairs: Sequence[Pair]) -> ShapelyCandidates:
        """The candidates of a sweep of *t*, in the form this kernel's *sweeps* setting sweeps (R7).

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        pairs : sequence of Pair
            ``(Tri, ox)`` as the R-tree proposed them (*t* is left out).

        Returns
        -------
        ShapelyCandidates
            By :meth:`ShapelyCandidates.filter` (``sweeps="filter"``) or :meth:`ShapelyCandidates.geos`.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> k.candidates(st, st[5], [(st[1], 0), (st[4], 0), (st[5], 0)]).ids
        [1, 4]
        """
        if self.sweeps == "filter":
            return ShapelyCandidates.filter(t, pairs, self._floats(state))
        pairs = [p for p in pairs if p[0] is not t]
        imgs = self._images(self._cache(state), state, pairs)
        self._polygons(imgs)
        return ShapelyCandidates.geos(t, pairs, imgs)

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

    # the float filter (sweeps="filter")
    def _grid(self, state: State, v: float) -> int:
        """A doubled drop *v* of the filter (real units, float64) as an integer at the state's scale.

        Raises :class:`_OffGrid` when a certified drop is no multiple of the
        grid (defensive: it never is); the uncertified kernel takes the
        nearest point of the grid.
        """
        sc = state.scale
        try:
            w = math.ldexp(v, sc)
        except OverflowError:
            w = _INF
        if w != _INF and w.is_integer():
            return int(w)
        if self.certify:
            self.fallbacks[SWEEP_GRID] += 1
            raise _OffGrid()
        num, den = v.as_integer_ratio()
        q, rem = divmod(num << sc, den)
        return q + (2 * rem >= den)

    def _split(self, state: State, t: Tri, d: int, cands: ShapelyCandidates, store: _Floats
               ) -> tuple[list[bool], list[tuple[int, int, int]]]:
        """Which candidates the filter may decide, and ``(doubled drop, id, ox)`` of the exact kernel for the others.

        Asked only when neither the state's bounds nor the sweep's own
        (:meth:`_Floats.certifies`) certify every pair at once: each pair's
        own bit profile decides (see the module docstring).  *store* is
        up to date: the profiles it keeps are those of the stored
        integers, so only an image's is made here.
        """
        scale = state.scale
        me = store.sups[t.id]
        tz, bl = me.tz, me.bl
        texact: bool | None = None
        sure: list[bool] = []
        exact: list[tuple[int, int, int]] = []
        for (b, ox), (f, _) in zip(cands.pairs, cands.floats):
            if ox:
                c = b.c
                gz, gl = _profile((c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5]))
            else:
                gz, gl = f.tz, f.bl
            g = min(tz, gz)
            top = max(bl, gl)
            ok = top - g <= SPAN_BITS and scale - g <= RANGE_BITS and top - scale <= RANGE_BITS
            sure.append(ok)
            if ok:
                continue
            if texact is None:
                texact = all(dyadic.float64_exact(v, scale) for v in t.c)
            c = b.c
            bexact = all(dyadic.float64_exact(v, scale) for v in (c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5]))
            self.fallbacks[SWEEP_COORD if not (texact and bexact) else SWEEP_BITS] += 1
            lo = enter2(t.s, b.s, ox, d)
            if lo is not None:
                exact.append((lo, b.id, ox))
        return sure, exact

    def first_contact(  # type: ignore[override]  # cands: this kernel's own candidates()
        self, state: State, t: Tri, d: int, cands: ShapelyCandidates
    ) -> tuple[int | None, int | None]:
        """(doubled drop, smallest id at it) of the first candidate *t* meets moving in *d*; (None, None) if none (R7).

        Certified (``certify=True``), a pair whose floats cannot decide exactly
        goes to the exact kernel and is counted in ``fallbacks``.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        d : {0, 1, 2}
            The direction (D, L, R).
        cands : ShapelyCandidates
            What :meth:`candidates` made.

        Returns
        -------
        (int or None, int or None)
            The doubled drop, in the state's integers, and the smallest id blocking at it.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            *t* overlaps a candidate already.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> t = st[5]
        >>> k.first_contact(st, t, 0, k.candidates(st, t, [(st[0], 0), (st[1], 0)]))     # resting on 1
        (0, 1)
        >>> k.first_contact(st, t, 0, k.candidates(st, t, [(st[0], 0)]))                 # 0 lies a unit lower
        (2, 0)
        """
        if self.sweeps == "geos":
            return self._first_contact_geos(state, t, d, cands) if len(cands) else (None, None)
        floats = cands.floats
        if not floats:
            return None, None
        self.decisions["sweep"] += len(floats)
        # the store of the state asked last, up to date (what _floats does, written out: this is the hot loop)
        hot = self._hot
        store = hot[1] if hot is not None and hot[0]() is state else self._floats(state)
        if store.watch or store.epoch != state.epoch:
            store.sync(state)
        exact: list[tuple[int, int, int]] = []
        me = store.sups[t.id]
        if store.ok or (self.certify and store.certifies(me, floats)):
            # every pair certified: the drop is exact, a multiple of 2**-S in range
            v, bid = first_contact_of(me.s, d, floats)
            if v is None:
                return None, None
            w = math.ldexp(v, state.scale)
            if w.is_integer():
                return int(w), bid
        elif not self.certify:
            v, bid = first_contact_of(me.s, d, floats)
        else:
            sure, exact = self._split(state, t, d, cands, store)
            v, bid = first_contact_of(me.s, d, [f for f, ok in zip(floats, sure) if ok])
        best: int | None = None
        if v is not None:
            try:
                best = self._grid(state, v)
            except _OffGrid:
                return EXACT.first_contact(state, t, d, cands.pairs)
        for lo, cid, _ in exact:
            if best is None or lo < best or (lo == best and cid < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, cid
        return best, bid

    def contacts_at(  # type: ignore[override]  # cands: this kernel's own candidates()
        self, state: State, t: Tri, d: int, cands: ShapelyCandidates, drop2: int
    ) -> list[tuple[int, int]]:
        """Every candidate ``(id, ox)`` that *t* meets at exactly the doubled drop *drop2*, ascending.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        d : {0, 1, 2}
            The direction (D, L, R).
        cands : ShapelyCandidates
            What :meth:`candidates` made.
        drop2 : int
            The doubled drop, in the state's integers.

        Returns
        -------
        list of (int, int)
            ``(id, ox)`` of the candidates met there.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> t = st[5]
        >>> k.contacts_at(st, t, 0, k.candidates(st, t, [(st[0], 0), (st[1], 0), (st[4], 0)]), 0)
        [(1, 0), (4, 0)]
        """
        n = len(cands)
        if not n:
            return []
        if self.sweeps == "geos":
            return self._contacts_at_geos(state, t, d, cands, drop2)
        self.decisions["sweep"] += n
        store = self._floats(state)
        me = store.sups[t.id]
        scale = state.scale
        out: list[tuple[int, int]] = []
        if self.certify:
            sure: list[bool] = [True] * n
            exact: list[tuple[int, int, int]] = []
            if not store.ok and not store.certifies(me, cands.floats):
                sure, exact = self._split(state, t, d, cands, store)
            out = [(cid, ox) for _, cid, ox in exact if _ == drop2]
            # a certified entry is exact, so it can equal drop2 only when float64 holds drop2
            if dyadic.float64_exact(drop2, scale):
                v = dyadic.to_float(drop2, scale)
                out += [(f.id, ox) for (f, oxf), (_, ox), ok in zip(cands.floats, cands.pairs, sure)
                        if ok and enter2(me.s, f.s, oxf, d) == v]
        else:
            for (f, oxf), (_, ox) in zip(cands.floats, cands.pairs):
                lo = enter2(me.s, f.s, oxf, d)
                if lo is not None and self._grid(state, lo) == drop2:
                    out.append((f.id, ox))
        return sorted(out)

    # GEOS (sweeps="geos")
    def _first_contact_geos(self, state: State, t: Tri, d: int, cands: ShapelyCandidates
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

    def _contacts_at_geos(self, state: State, t: Tri, d: int, cands: ShapelyCandidates, drop2: int
                          ) -> list[tuple[int, int]]:
        pre = self._prepare(state, t, d, cands)
        if pre is None:
            return []
        out = [(cid, ox) for lo, cid, ox in pre[0] if lo == drop2]
        return sorted(out + self._scan(state, t, d, cands, pre, None, None, target=drop2))

    def enter2_pair(self, state: State, t: Tri, b: Tri, ox: int, d: int) -> int | None:
        """The doubled drop at which *t* moving in *d* meets *b* (+ *ox*), or None, by this kernel (a tool, for checks).

        Parameters
        ----------
        state : State
            The state both belong to.
        t, b : Tri
            The moving and the fixed triangle.
        ox : int
            The image shift added to *b*'s x.
        d : {0, 1, 2}
            The direction (D, L, R).

        Returns
        -------
        int or None
            The doubled drop, or None when they never meet.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> k.enter2_pair(st, st[5], st[1], 0, 0), k.enter2_pair(st, st[5], st[0], 0, 0)   # resting; 1 below that
        (0, 2)
        >>> k.enter2_pair(st, st[5], st[1], 0, 1) is None                                 # slides along 1's hypotenuse
        True
        """
        return self.first_contact(state, t, d, self.candidates(state, t, [(b, ox)]))[0]

    # --------------------------------------------------------------- contacts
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
            if self.certify:
                # GEOS's point-to-segment distance divides by the segment's squared length, which underflows
                # to 0 for an edge shorter than about 2**-537: x/0 ("divide by zero encountered in distance",
                # a 2**-600 fragment beside a unit triangle) and 0/0 (NaN: "invalid value", two such fragments),
                # and wrong finite values besides.  Every such pair has a coordinate finer than 2**-500: outside
                # the 500-bit range, so never certified (a certified pair's edges are at least 2**-500 long,
                # their squares at least 2**-1000), and the exact test decides it; no such value is used, so no
                # warning is due
                with np.errstate(invalid="ignore", divide="ignore"):
                    dist = shapely.distance(_geoms(left), _geoms(right))
            else:
                dist = shapely.distance(_geoms(left), _geoms(right))  # shapely-float uses every value: it may warn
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
        # a NaN distance (GEOS on fragments finer than about 2**-536) is neither yes nor no: the exact test decides it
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
        """Not answered pair by pair: the Shapely kernel decides contacts on a state.

        Parameters
        ----------
        c1, c2 : Coords
            Two triangles' coordinates.
        ox : int
            The image shift added to *c2*'s x.
        r1, r2 : int
            Their generations.
        eps : fractions.Fraction
            The tolerance.

        Raises
        ------
        NotImplementedError
            Always: use :meth:`touching` or :meth:`contacts_of`.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> ShapelyKernel().contact((1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1), 0, 0, 0, EPS)
        Traceback (most recent call last):
        ...
        NotImplementedError: the Shapely kernel decides contacts on a state: use touching or contacts_of
        """
        raise NotImplementedError("the Shapely kernel decides contacts on a state: use touching or contacts_of")

    def touching(self, state: State, t: Tri, pairs: Sequence[Pair], eps: Fraction) -> list[int]:
        """The ids among *pairs* (``(Tri, ox)``) in contact with *t* by R15, by ``shapely.distance``.

        One vectorised distance call; certified, a distance within rounding of
        the tolerance (or of coordinates float64 cannot hold) is decided by the
        exact test and counted.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The triangle.
        pairs : sequence of Pair
            ``(Tri, ox)`` candidates.
        eps : fractions.Fraction
            The tolerance.

        Returns
        -------
        list of int
            The ids in contact, in the order of *pairs*.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(2, 2, kernel=k)
        >>> k.touching(st, st[5], [(st[1], 0), (st[7], 0), (st[0], 0)], EPS), k.decisions["contact"]
        ([1, 7], 3)
        """
        if not pairs:
            return []
        cache = self._cache(state)
        me = self._image(cache, state, t, 0)
        right = self._images(cache, state, pairs)
        left = [me] * len(right)
        got = self._decide(state, eps, left, right, np.full(len(right), t.r), np.array([b.r for b, _ in pairs]),
                           [ox for _, ox in pairs], [(t, b) for b, _ in pairs])
        return [b.id for (b, _), yes in zip(pairs, got) if yes]

    def contacts_of(self, state: State, tids: Sequence[int], eps: Fraction) -> Contacts:
        """The contacts of R15 of the triangles *tids* (ascending ids): ``[(tid, [ids in contact]), ...]``.

        ``contacts="pass"``: the R-tree's candidates of every triangle (boxes
        grown by :meth:`reach`), decided in one vectorised call; a pair of two
        triangles of *tids* is listed once, from the first of them.  For 64
        triangles or more and a sixteenth of the state the same pairs come from one
        ``STRtree`` query (the per-triangle queries would cost more than the
        rest of the count); the order of the ids may differ, not the pairs.
        ``contacts="triangle"``: the protocol's loop over :meth:`touching`.

        Parameters
        ----------
        state : State
            The state.
        tids : sequence of int
            The triangles, ascending ids.
        eps : fractions.Fraction
            The tolerance.

        Returns
        -------
        Contacts
            One ``(tid, ids)`` per triangle of *tids* (an id may repeat: two images in contact).

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> k = ShapelyKernel(); st = State.solid(3, 1, kernel=k)
        >>> [(tid, sorted(ids)) for tid, ids in k.contacts_of(st, [0, 1], EPS)]
        [(0, [1, 2, 3, 4]), (1, [3, 4, 5])]
        >>> [(tid, sorted(ids)) for tid, ids in EXACT.contacts_of(st, [0, 1], EPS)]
        [(0, [1, 2, 3, 4]), (1, [3, 4, 5])]
        """
        if self.contacts == "triangle":
            return super().contacts_of(state, tids, eps)
        if not tids:
            return []
        if len(tids) >= _SET_MIN and len(tids) * _WHOLE_SET >= len(state.tris):
            return self._contacts_of_set(state, tids, eps)
        # the protocol's candidates (the state's R-tree, each box grown by reach), decided in one vectorised call
        tris = state.tris
        cache = self._cache(state)
        neighbours = state.neighbours
        done: set[int] = set()
        left: list[_Img] = []
        rl: list[int] = []
        owner: list[Tri] = []
        pairs: list[Pair] = []
        for tid in tids:
            a = tris[tid]
            s, r = a.s, a.r
            g = EXACT.reach(state, r, eps)
            # a pair between two of tids was decided from the first of them
            mine = [(b, ox) for b, ox in neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g)) if b is not a and b.id not in done]
            done.add(tid)
            if mine:
                k = len(mine)
                left += [self._image(cache, state, a, 0)] * k
                rl += [r] * k
                owner += [a] * k
                pairs += mine
        right = self._images(cache, state, pairs)
        rr = [b.r for b, _ in pairs]
        oxs = [ox for _, ox in pairs]
        tp = list(zip(owner, [b for b, _ in pairs]))
        got = self._decide(state, eps, left, right, np.array(rl, dtype=np.int64), np.array(rr, dtype=np.int64), oxs, tp)
        found: dict[int, list[int]] = {}
        for (a, b), yes in zip(tp, got):
            if yes:
                found.setdefault(a.id, []).append(b.id)
        return [(tid, found.get(tid, [])) for tid in tids]

    def _contacts_of_set(self, state: State, tids: Sequence[int], eps: Fraction) -> Contacts:
        """:meth:`contacts_of` for a large share of the state: the same pairs, found by one ``STRtree`` query.

        The per-triangle R-tree queries cost more in Python than the rest of
        the count; one query of every grown box against a tree of every
        triangle's float polygon finds a superset of the pairs (float
        rounding is monotone, so a closed box that meets another exactly
        still meets it in floats), and each hit is then tested exactly, as
        the R-tree query does: the pairs, their decisions and their counts are
        the R-tree path's own.
        """
        tris = state.tris
        cache = self._cache(state)
        allt = list(tris.values())
        prim = self._images(cache, state, [(b, 0) for b in allt])
        self._polygons(prim)
        tree = shapely.STRtree(_geoms(prim))
        wsc = state.Wsc
        lo = min(b.s[0] for b in allt)
        hi = max(b.s[1] for b in allt)
        order = {tid: k for k, tid in enumerate(tids)}
        qa: list[Tri] = []
        qbox: list[tuple[int, int, int, int]] = []
        qox: list[int] = []
        reach: dict[int, int] = {}
        for tid in tids:
            a = tris[tid]
            s = a.s
            g = reach.get(a.r)
            if g is None:
                g = reach[a.r] = EXACT.reach(state, a.r, eps)
            x0, y0, x1, y1 = s[0] - g, s[2] - g, s[1] + g, s[3] + g
            # the shifts ox = j W whose image of some stored box can meet [x0, x1] (exact integer bounds)
            for j in range(-((hi - x0) // wsc), (x1 - lo) // wsc + 1):
                ox = j * wsc
                qa.append(a)
                qbox.append((x0 - ox, y0, x1 - ox, y1))
                qox.append(ox)
        fb = np.array([_floats_of(q, state.scale) for q in qbox], dtype=np.float64).reshape(len(qbox), 4)
        qi, ti = tree.query(shapely.box(fb[:, 0], fb[:, 1], fb[:, 2], fb[:, 3]))
        # the R-tree path's pairs among the hits: not a itself, not a pair decided from its first triangle,
        # and the exact closed boxes meet (int64 when the state's integers fit, Python integers otherwise)
        pos = {b.id: k for k, b in enumerate(allt)}
        late = len(tids)
        a_pos = np.array([pos[t.id] for t in qa], dtype=np.int64)
        a_ord = np.array([order[t.id] for t in qa], dtype=np.int64)
        b_ord = np.array([order.get(t.id, late) for t in allt], dtype=np.int64)
        sb = [t.s[:4] for t in allt]
        try:
            S, Q = np.array(sb, dtype=np.int64), np.array(qbox, dtype=np.int64)
        except OverflowError:
            S, Q = np.array(sb, dtype=object), np.array(qbox, dtype=object)
        S, Q = S.reshape(len(sb), 4), Q.reshape(len(qbox), 4)
        Sb, Qa = S[ti], Q[qi]
        keep = ((a_pos[qi] != ti) & (b_ord[ti] >= a_ord[qi]) & (Sb[:, 0] <= Qa[:, 2]) & (Sb[:, 1] >= Qa[:, 0])
                & (Sb[:, 2] <= Qa[:, 3]) & (Sb[:, 3] >= Qa[:, 1]))
        qk, tk = qi[keep], ti[keep]
        gen = np.array([t.r for t in allt], dtype=np.int64)
        left = [prim[i] for i in a_pos[qk].tolist()]
        oxs = [qox[q] for q in qk.tolist()]
        owner = [qa[q] for q in qk.tolist()]
        tkl = tk.tolist()
        others = [allt[i] for i in tkl]
        right = [self._image(cache, state, t, ox) if ox else prim[i] for t, i, ox in zip(others, tkl, oxs)]
        tp = list(zip(owner, others))
        got = self._decide(state, eps, left, right, gen[a_pos[qk]], gen[tk], oxs, tp)
        found: dict[int, list[int]] = {}
        for k in np.flatnonzero(got).tolist():
            a, b = tp[k]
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

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The triangle borne.
        pairs : sequence of Pair
            ``(Tri, ox)`` candidates, *t* left out.

        Returns
        -------
        list of (int, int, int)
            ``(id, ox, extent)`` of each bearer, extents in the state's integers.

        Examples
        --------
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
        where = {(b.id, ox): b for b, ox in cands.pairs}
        cache = self._cache(state)
        me = self._image(cache, state, t, 0)
        met = [(where[h], h[1]) for h in hits]
        imgs = self._images(cache, state, met)
        self._polygons([me, *imgs])
        got = shapely.intersection(me.poly, _geoms(imgs)).tolist()
        self.decisions["load"] += len(hits)
        scale = state.scale
        out: list[tuple[int, int, int]] = []
        for (bid, ox), (b, _), im, g in zip(hits, met, imgs, got):
            e = self._extent(state, me, im, g)
            if e is None:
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

        Parameters
        ----------
        state : State
            The state both belong to.
        t, b : Tri
            The lower and the upper triangle.
        ox : int
            The image shift added to *b*'s x.

        Returns
        -------
        bool
            Whether *b* (+ *ox*) lies above *t*.

        Examples
        --------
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
