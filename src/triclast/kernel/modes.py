"""The accuracy modes: kernels that show what accuracy costs.

Each is a :class:`~triclast.kernel.protocol.Kernel` that holds its own
numbers in the state (scale 0), run by the same engine as the reference
(:mod:`triclast.kernel.exact`): the rule, the candidates, the constraints,
the unstable list and the random stream are shared; only the arithmetic
of sweeps, moves, splits and contacts differs.

The modes
---------
``exact``
    integers over a shared power of two (the reference engine): never
    rounds, never raises for precision.
``rational``
    every coordinate and every drop a :class:`fractions.Fraction`, and the
    sweep written independently of :func:`~triclast.kernel.sweep.enter2`
    (per axis, the open interval of s in which the projections overlap,
    divided by the axis velocity).  Slow; the reference the others are
    compared with.  It must agree with ``exact`` bit for bit.
``float-eps``
    plain float64 with a tolerance *eps*, the way a typical engine is
    written: gaps below eps count as contact (blocked), overlaps of less
    than eps are forgiven, and sliding is allowed when the overlap
    interval is shorter than eps.
``stepping``
    float64, falling by fixed steps *h*, with an overlap test at every
    step (the way a naive engine is written); a triangle stops one step
    before the first overlapping position.  Contacts are never met
    exactly unless every gap is a multiple of h.
``shapely``
    the design card's engine (:mod:`triclast.kernel.shapely_kernel`):
    Shapely polygons, float64 sweeps on their supports (or GEOS
    predicates, ``sweeps="geos"``) and GEOS distances for the contacts,
    every float answer certified (a doubtful one goes to the exact kernel
    and is counted), so it agrees with ``exact`` bit for bit.
``shapely-float``
    the same kernel trusting every float64 answer.

The floor (y >= 0) stays with the engine in every mode: it is exact.

Examples
--------
>>> from triclast.kernel.triangle import supports
>>> above, below = supports((1, 2, 1, 3, 0, 2)), supports((1, 0, 1, 1, 0, 0))
>>> EXACT.enter2(above, below, 0, 0)
2
>>> rat = RationalKernel()
>>> fa = tuple(rat.number(v, 0) for v in above); fb = tuple(rat.number(v, 0) for v in below)
>>> rat.enter2(fa, fb, 0, 0)
Fraction(2, 1)
>>> FloatEpsKernel(1e-9).enter2(tuple(map(float, above)), tuple(map(float, below)), 0.0, 0)
2.0
>>> SteppingKernel(0.25).enter2(tuple(map(float, above)), tuple(map(float, below)), 0.0, 0)
2.0
>>> SteppingKernel(0.3).enter2(tuple(map(float, above)), tuple(map(float, below)), 0.0, 0)   # 3 steps of 0.3
1.7999999999999998
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import TYPE_CHECKING, TypeAlias, TypeVar, overload

from triclast.choices import MODES
from triclast.kernel.exact import EXACT
from triclast.kernel.protocol import Kernel, Setting
from triclast.kernel.sweep import DISPLACEMENT, Overlap

if TYPE_CHECKING:  # the kernel imports nothing of triclast above it at run time
    from triclast.state import State

# A mode holds its own numbers (Fractions or floats, at scale 0) where the protocol's integers at the state's
# scale stand: its overrides take and give those numbers (hence their ignore[override]), and the engine's
# arithmetic on them is the same.
_Real = TypeVar("_Real", Fraction, float)
_Fractions: TypeAlias = tuple[Fraction, ...]
_Floats: TypeAlias = tuple[float, ...]

__all__ = [
    "RationalKernel",
    "FloatEpsKernel",
    "SteppingKernel",
    "MODES",
    "make_kernel",
    "sqdist",
]


# axis normals (x, y, u = x + y, w = x - y): the velocity of a projection
# per unit of vertical drop in direction d is the normal dotted with the
# displacement; x enters every axis but y with coefficient 1, so an image
# shift ox moves the x, u and w projections alike.
_NORMALS = ((1, 0), (0, 1), (1, 1), (1, -1))
_VEL = tuple(tuple(nx * dx + ny * dy for nx, ny in _NORMALS) for dx, dy in DISPLACEMENT)
_SHIFTS = (1, 0, 1, 1)


# ------------------------------------------------------------- contacts R15
_EDGES = ((0, 1), (1, 2), (2, 0))


def _seg2(px: _Real, py: _Real, ax: _Real, ay: _Real, bx: _Real, by: _Real) -> _Real:
    dx, dy = bx - ax, by - ay
    qx, qy = px - ax, py - ay
    t = qx * dx + qy * dy
    if t <= 0:
        return qx * qx + qy * qy
    l2 = dx * dx + dy * dy
    if t >= l2:
        qx, qy = px - bx, py - by
        return qx * qx + qy * qy
    cr = dx * qy - dy * qx
    return cr * cr / l2


@overload
def sqdist(c1: tuple[Fraction, ...], c2: tuple[Fraction, ...], ox: Fraction | int = 0) -> Fraction: ...
@overload
def sqdist(c1: tuple[float, ...], c2: tuple[float, ...], ox: float = 0) -> float: ...
def sqdist(c1: tuple[_Real, ...], c2: tuple[_Real, ...], ox: _Real | int = 0) -> _Real:
    """Squared distance between two disjoint triangles in the numbers they hold (Fractions or floats).

    The smallest vertex-to-edge distance, both ways (the closest points of
    two convex polygons with disjoint interiors include a vertex).  Exact
    for Fractions, rounded for floats.

    Parameters
    ----------
    c1, c2 : tuple of 6 Fraction or tuple of 6 float
        The two triangles' coordinates, in real units.
    ox : Fraction, int or float
        Shift added to *c2*'s x.

    Returns
    -------
    Fraction or float
        The squared distance, in the numbers of the coordinates.

    Examples
    --------
    >>> sqdist((1.0, 0.0, 1.0, 1.0, 0.0, 0.0), (3.0, 1.0, 3.0, 2.0, 2.0, 1.0))
    1.0
    >>> c1, c2 = RationalKernel().coerce((1, 0, 1, 1, 0, 0)), RationalKernel().coerce((3, 1, 3, 2, 2, 1))
    >>> sqdist(c1, c2, Fraction(-1, 2))                # corner (1, 1) to corner (3/2, 1)
    Fraction(1, 4)
    """
    p1 = ((c1[0], c1[1]), (c1[2], c1[3]), (c1[4], c1[5]))
    p2 = ((c2[0] + ox, c2[1]), (c2[2] + ox, c2[3]), (c2[4] + ox, c2[5]))
    best: _Real | None = None
    for pts, other in ((p1, p2), (p2, p1)):
        for i, j in _EDGES:
            ax, ay = other[i]
            bx, by = other[j]
            for px, py in pts:
                v = _seg2(px, py, ax, ay, bx, by)
                if best is None or v < best:
                    best = v
                    if not best:
                        return best
    return best  # type: ignore[return-value]  # set by the first of the 18 vertex-to-edge pairs


def _midpoint_split(c: tuple[_Real, ...], half: _Real) -> tuple[tuple[_Real, ...], tuple[_Real, ...]]:
    px, py, qx, qy, rx, ry = c
    mx, my = (qx + rx) * half, (qy + ry) * half
    return (mx, my, px, py, qx, qy), (mx, my, rx, ry, px, py)


class RationalKernel(Kernel):
    """Every coordinate and every drop a Fraction; the sweep written per axis.

    The sweep does not share code with :func:`triclast.kernel.sweep.enter2`:
    for each of the four axes it takes the open interval of the drop s in
    which the projections of the moving and the fixed triangle overlap,
    ``((b0 - a1) / v, (b1 - a0) / v)`` for a velocity v != 0 (swapped when
    v < 0), and the interiors overlap on the intersection of the four.  It
    takes no parameters; its methods are the
    :class:`~triclast.kernel.protocol.Kernel` protocol's, on Fractions.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2, kernel=RationalKernel())
    >>> st[0].c[:2], st.scale                         # the state holds Fractions at scale 0
    ((Fraction(1, 1), Fraction(0, 1)), 0)
    >>> st.kernel.halve(st, Fraction(3)), st.kernel.split(st, st[0].c)[0][:2]
    (Fraction(3, 2), (Fraction(1, 2), Fraction(1, 2)))
    """

    #: the accuracy mode (:class:`~triclast.kernel.protocol.Kernel`)
    name = "rational"
    #: True: Fractions give the contract's answers (:class:`~triclast.kernel.protocol.Kernel`)
    exact = True
    _half = Fraction(1, 2)

    def number(self, n: int, scale: int) -> Fraction:  # type: ignore[override]  # the mode's own numbers
        """The exact dyadic ``n / 2**scale`` as a Fraction.

        Parameters
        ----------
        n : int
            The numerator.
        scale : int
            The power of two it is divided by.

        Returns
        -------
        fractions.Fraction
            ``n / 2**scale``.

        Examples
        --------
        >>> RationalKernel().number(3, 2)
        Fraction(3, 4)
        """
        return Fraction(n, 1 << scale)

    def enter2(  # type: ignore[override]  # the mode's own numbers
        self, a: _Fractions, b: _Fractions, ox: Fraction | int, d: int
    ) -> Fraction | None:
        """Doubled drop at which supports *a* moving in *d* first overlap *b* (+ *ox*), on Fractions, axis by axis (R7).

        Parameters
        ----------
        a, b : tuple of 8 Fraction
            The supports of the moving and of the fixed triangle.
        ox : Fraction or int
            Shift added to *b*'s x.
        d : {0, 1, 2}
            The direction (D, L, R).

        Returns
        -------
        fractions.Fraction or None
            The doubled drop, or None when they never meet.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            The interiors overlap already.

        Examples
        --------
        >>> from triclast.kernel.triangle import supports
        >>> k = RationalKernel()
        >>> k.enter2(k.coerce(supports((1, 2, 1, 3, 0, 2))), k.coerce(supports((1, 0, 1, 1, 0, 0))), 0, 0)
        Fraction(2, 1)
        """
        lo: Fraction | None
        hi: Fraction | None
        lo = hi = None
        vel = _VEL[d]
        for k in range(4):
            a0, a1 = a[2 * k], a[2 * k + 1]
            b0, b1 = b[2 * k], b[2 * k + 1]
            if _SHIFTS[k]:
                b0, b1 = b0 + ox, b1 + ox
            v = vel[k]
            if v == 0:
                if not (a0 < b1 and b0 < a1):
                    return None
                continue
            t0, t1 = Fraction(b0 - a1) / v, Fraction(b1 - a0) / v
            if v < 0:
                t0, t1 = t1, t0
            if lo is None or t0 > lo:
                lo = t0
            if hi is None or t1 < hi:
                hi = t1
        assert lo is not None and hi is not None  # y moves in every direction: never None
        if lo >= hi or hi <= 0:
            return None
        if lo < 0:
            raise Overlap()
        return 2 * lo

    def coerce(self, c: tuple[int | Fraction, ...]) -> _Fractions:  # type: ignore[override]  # the mode's own numbers
        """Coordinates entering a state as Fractions.

        Parameters
        ----------
        c : tuple of int or Fraction
            Coordinates (or supports).

        Returns
        -------
        tuple of Fraction
            The same values as Fractions.

        Examples
        --------
        >>> RationalKernel().coerce((1, 0))
        (Fraction(1, 1), Fraction(0, 1))
        """
        return tuple(Fraction(v) for v in c)

    def halve(self, state: State, drop2: Fraction) -> Fraction:  # type: ignore[override]  # the mode's own numbers
        """The drop from a doubled drop: half of it, exactly.

        Parameters
        ----------
        state : State
            The state (its numbers are Fractions at scale 0; it is not changed).
        drop2 : fractions.Fraction
            The doubled drop.

        Returns
        -------
        fractions.Fraction
            *drop2* / 2.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = RationalKernel()
        >>> k.halve(State.solid(2, 2, kernel=k), Fraction(3))
        Fraction(3, 2)
        """
        return drop2 * self._half

    def split(  # type: ignore[override]  # the mode's own numbers
        self, state: State, c: _Fractions
    ) -> tuple[_Fractions, _Fractions]:
        """The children (A, B) of R4 in Fractions: M = (Q + R) / 2, A = (M, P, Q), B = (M, R, P).

        Parameters
        ----------
        state : State
            The state (not changed: Fractions need no finer scale).
        c : tuple of 6 Fraction
            The parent's coordinates.

        Returns
        -------
        (tuple of 6 Fraction, tuple of 6 Fraction)
            A and B, unnormalised.

        Examples
        --------
        >>> from triclast.state import State
        >>> k = RationalKernel()
        >>> a, b = k.split(State.solid(2, 2, kernel=k), k.coerce((1, 0, 1, 1, 0, 0)))
        >>> [str(v) for v in a], [str(v) for v in b]
        (['1/2', '1/2', '1', '0', '1', '1'], ['1/2', '1/2', '0', '0', '1', '0'])
        """
        return _midpoint_split(c, self._half)

    def reach(self, state: State, r: int, eps: Fraction) -> float:  # type: ignore[override]  # the mode's own numbers
        # the box is only a candidate filter: grow it generously (the test itself is exact)
        """How far to grow a triangle's box to find every contact: generously (the test itself is exact).

        Parameters
        ----------
        state : State
            The state.
        r : int
            The triangle's generation.
        eps : fractions.Fraction
            The contact tolerance.

        Returns
        -------
        float
            ``2 eps d + 1e-9``, d = 2**(-r/2), real units.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.state import State
        >>> k = RationalKernel()
        >>> k.reach(State.solid(2, 2, kernel=k), 0, EPS)
        2.001e-06
        """
        g: float = 2 * float(eps) * 2.0 ** (-r / 2) + 1e-9  # a positive base: a float
        return g

    def contact(  # type: ignore[override]  # the mode's own numbers
        self, c1: _Fractions, c2: _Fractions, ox: Fraction | int, r1: int, r2: int, eps: Fraction
    ) -> bool:
        # squared distance <= eps**2 * min(d)**2 with d**2 = 2**-r, all exact
        """R15's test in Fractions: squared distance <= eps**2 * min(d1, d2)**2, exactly.

        Parameters
        ----------
        c1, c2 : tuple of 6 Fraction
            The two triangles' coordinates.
        ox : Fraction or int
            Shift added to *c2*'s x.
        r1, r2 : int
            Their generations.
        eps : fractions.Fraction
            The tolerance.

        Returns
        -------
        bool
            Whether they are in contact.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> k = RationalKernel()
        >>> lower, far = k.coerce((1, 0, 1, 1, 0, 0)), k.coerce((3, 0, 3, 1, 2, 0))
        >>> k.contact(lower, far, 0, 0, 0, EPS), k.contact(lower, far, -1, 0, 0, EPS)
        (False, True)
        """
        rmax = max(r1, r2)
        tol = Fraction(eps) ** 2 * (Fraction(1, 1 << rmax) if rmax >= 0 else (1 << -rmax))
        return sqdist(c1, c2, ox) <= tol


class _FloatKernel(Kernel):
    def coerce(self, c: tuple[int | float, ...]) -> _Floats:  # type: ignore[override]  # the mode's own numbers
        return tuple(float(v) for v in c)

    def number(self, n: int, scale: int) -> float:  # type: ignore[override]  # the mode's own numbers
        v = n / (1 << scale) if scale >= 0 else float(n << -scale)
        if Fraction(v) != Fraction(n, 1 << scale):
            raise ValueError(f"{n}/2**{scale} is not exactly a float64")
        return v

    def halve(self, state: State, drop2: float) -> float:  # type: ignore[override]  # the mode's own numbers
        return drop2 * 0.5

    def split(self, state: State, c: _Floats) -> tuple[_Floats, _Floats]:  # type: ignore[override]  # the mode's own numbers
        return _midpoint_split(c, 0.5)

    #: added to the tolerance of R15 in the contact test
    contact_eps = 0.0

    def reach(self, state: State, r: int, eps: Fraction) -> float:  # type: ignore[override]  # the mode's own numbers
        # the box is only a candidate filter: grow it generously
        g: float = 2 * (float(eps) * 2.0 ** (-r / 2) + self.contact_eps) + 1e-9  # a positive base: a float
        return g

    def contact(self, c1: _Floats, c2: _Floats, ox: float, r1: int, r2: int, eps: Fraction) -> bool:
        tol: float = float(eps) * 2.0 ** (-max(r1, r2) / 2) + self.contact_eps
        return sqdist(c1, c2, ox) <= tol * tol


class FloatEpsKernel(_FloatKernel):
    """float64 with a tolerance *eps* in the blocking tests (a typical engine).

    Parameters
    ----------
    eps : float
        Gaps below eps count as contact, overlaps below eps are forgiven,
        and an overlap window shorter than eps counts as a slide.  In the
        contact test of R15 the tolerance is ``eps_R15 * min(d) + eps``.

    Raises
    ------
    ValueError
        *eps* is negative or not finite.

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> k = FloatEpsKernel(1e-9)
    >>> below = tuple(map(float, supports((1, 0, 1, 1, 0, 0))))
    >>> resting = tuple(map(float, supports((1, 1, 1, 2, 0, 1))))
    >>> gap = tuple(v + 1e-12 if i in (2, 3) else v for i, v in enumerate(resting))     # 1e-12 above
    >>> sunk = tuple(v - 1e-12 if i in (2, 3) else v for i, v in enumerate(resting))    # 1e-12 into it
    >>> k.enter2(gap, below, 0.0, 0), k.enter2(sunk, below, 0.0, 0)                     # both: resting
    (0.0, 0.0)
    >>> k.setting
    {'eps': 1e-09}
    """

    #: the accuracy mode (:class:`~triclast.kernel.protocol.Kernel`)
    name = "float-eps"

    def __init__(self, eps: float = 1e-9) -> None:
        eps = float(eps)
        if not (eps >= 0 and math.isfinite(eps)):
            raise ValueError(f"eps must be a finite number >= 0, got {eps!r}")
        self.eps = eps
        self.contact_eps = eps

    @property
    def label(self) -> str:
        return f"float-eps eps={self.eps:g}"

    @property
    def setting(self) -> Setting:
        return {"eps": self.eps}

    def enter2(  # type: ignore[override]  # the mode's own numbers
        self, a: _Floats, b: _Floats, ox: float, d: int
    ) -> float | None:
        """Doubled drop at which supports *a* moving in *d* first overlap *b* (+ *ox*), in float64 with the tolerance *eps*.

        Gaps below eps count as contact, overlaps below eps are forgiven, and
        an overlap window shorter than eps counts as a slide (drops are doubled,
        so the tolerance on them is 2 eps).

        Parameters
        ----------
        a, b : tuple of 8 float
            The supports of the moving and of the fixed triangle.
        ox : float
            Shift added to *b*'s x.
        d : {0, 1, 2}
            The direction (D, L, R).

        Returns
        -------
        float or None
            The doubled drop, or None when they never meet.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            The interiors overlap by more than eps.

        Examples
        --------
        >>> from triclast.kernel.triangle import supports
        >>> above, below = (tuple(map(float, supports(c))) for c in ((1, 2, 1, 3, 0, 2), (1, 0, 1, 1, 0, 0)))
        >>> FloatEpsKernel(1e-9).enter2(above, below, 0.0, 0)
        2.0
        """
        # written out per direction like the exact sweep, so that the time
        # measured is the price of floats and eps, not of a generic loop;
        # drops are doubled here too, so the tolerance on them is 2 eps
        eps = self.eps
        e2 = eps + eps
        ax0, ax1, ay0, ay1, au0, au1, aw0, aw1 = a
        bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = b
        if ox:
            bx0 += ox
            bx1 += ox
            bu0 += ox
            bu1 += ox
            bw0 += ox
            bw1 += ox
        lo = 2.0 * (ay0 - by1)
        hi = 2.0 * (ay1 - by0)
        if d == 0:
            # closer than eps on the fixed axis: touching, free to slide
            if bx1 <= ax0 + eps or ax1 <= bx0 + eps:
                return None
            t = 2.0 * (au0 - bu1)
            if t > lo:
                lo = t
            t = 2.0 * (au1 - bu0)
            if t < hi:
                hi = t
            t = 2.0 * (bw0 - aw1)
            if t > lo:
                lo = t
            t = 2.0 * (bw1 - aw0)
            if t < hi:
                hi = t
        elif d == 1:
            if bw1 <= aw0 + eps or aw1 <= bw0 + eps:
                return None
            t = 2.0 * (ax0 - bx1)
            if t > lo:
                lo = t
            t = 2.0 * (ax1 - bx0)
            if t < hi:
                hi = t
            t = au0 - bu1
            if t > lo:
                lo = t
            t = au1 - bu0
            if t < hi:
                hi = t
        else:
            if bu1 <= au0 + eps or au1 <= bu0 + eps:
                return None
            t = 2.0 * (bx0 - ax1)
            if t > lo:
                lo = t
            t = 2.0 * (bx1 - ax0)
            if t < hi:
                hi = t
            t = bw0 - aw1
            if t > lo:
                lo = t
            t = bw1 - aw0
            if t < hi:
                hi = t
        if lo >= hi - e2 or hi <= e2:
            return None
        if lo < -e2:
            raise Overlap()
        if lo < e2:
            return 0.0
        return lo


class SteppingKernel(_FloatKernel):
    """float64, falling by fixed steps *h*, an overlap test at every step (a naive engine).

    The moving triangle is tried at drops h, 2h, 3h, ... (each ``k * h``
    in float64) until the first position where its interior overlaps the
    other's, and stops one step before; once it has passed below the other
    triangle there is nothing to meet.  A window of overlap that falls
    between two steps is missed (the triangle tunnels through a corner).

    Parameters
    ----------
    h : float
        The step, a vertical drop (> 0).

    Raises
    ------
    ValueError
        *h* is not a finite positive number.

    Examples
    --------
    >>> from triclast.kernel.triangle import supports
    >>> above = tuple(map(float, supports((1, 2, 1, 3, 0, 2))))
    >>> below = tuple(map(float, supports((1, 0, 1, 1, 0, 0))))
    >>> SteppingKernel(0.25).enter2(above, below, 0.0, 0), SteppingKernel(0.3).enter2(above, below, 0.0, 0)
    (2.0, 1.7999999999999998)
    >>> SteppingKernel(1 / 64).label, SteppingKernel(0.3).label
    ('stepping h=1/64', 'stepping h=0.3')
    """

    #: the accuracy mode (:class:`~triclast.kernel.protocol.Kernel`)
    name = "stepping"

    def __init__(self, h: float = 1 / 16) -> None:
        h = float(h)
        if not (h > 0 and math.isfinite(h)):
            raise ValueError(f"the step h must be a finite number > 0, got {h!r}")
        self.h = h

    @property
    def label(self) -> str:
        f = Fraction(self.h)
        text = f"1/{f.denominator}" if f.numerator == 1 and f.denominator & (f.denominator - 1) == 0 else f"{self.h:g}"
        return f"stepping h={text}"

    @property
    def setting(self) -> Setting:
        return {"h": self.h}

    def enter2(  # type: ignore[override]  # the mode's own numbers
        self, a: _Floats, b: _Floats, ox: float, d: int
    ) -> float | None:
        """Doubled drop of the last step before *a* moving in *d* overlaps *b* (+ *ox*), in steps of *h*.

        Parameters
        ----------
        a, b : tuple of 8 float
            The supports of the moving and of the fixed triangle.
        ox : float
            Shift added to *b*'s x.
        d : {0, 1, 2}
            The direction (D, L, R).

        Returns
        -------
        float or None
            Twice the drop of the last free step, or None when no step overlaps.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            The interiors overlap already.

        Examples
        --------
        >>> from triclast.kernel.triangle import supports
        >>> above, below = (tuple(map(float, supports(c))) for c in ((1, 2, 1, 3, 0, 2), (1, 0, 1, 1, 0, 0)))
        >>> SteppingKernel(0.25).enter2(above, below, 0.0, 0), SteppingKernel(0.3).enter2(above, below, 0.0, 0)
        (2.0, 1.7999999999999998)
        """
        ax0, ax1, ay0, ay1, au0, au1, aw0, aw1 = a
        bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = b
        bx0 += ox
        bx1 += ox
        bu0 += ox
        bu1 += ox
        bw0 += ox
        bw1 += ox
        dx = DISPLACEMENT[d][0]
        # the axis that does not move must overlap, or they never meet
        if d == 0:
            if not (ax0 < bx1 and bx0 < ax1):
                return None
        elif d == 1:
            if not (aw0 < bw1 and bw0 < aw1):
                return None
        elif not (au0 < bu1 and bu0 < au1):
            return None
        du, dw = dx - 1, dx + 1

        def hit(s: float) -> bool:
            x, u, w = dx * s, du * s, dw * s
            return (
                ax0 + x < bx1 and bx0 < ax1 + x
                and ay0 - s < by1 and by0 < ay1 - s
                and au0 + u < bu1 and bu0 < au1 + u
                and aw0 + w < bw1 and bw0 < aw1 + w
            )

        if hit(0.0):
            raise Overlap()
        past = ay1 - by0  # below this drop a lies entirely under b
        h = self.h
        k = 1
        while True:
            s = k * h
            if s >= past:
                return None
            if hit(s):
                return 2.0 * ((k - 1) * h)
            k += 1


def make_kernel(
    mode: str = "exact", *, eps: float | None = None, h: float | None = None, contacts: str | None = None,
    sweeps: str | None = None,
) -> Kernel:
    """The kernel of an accuracy mode.

    Parameters
    ----------
    mode : {"exact", "rational", "float-eps", "stepping", "shapely", "shapely-float"}
        The accuracy mode (:data:`MODES`).
    eps : float, optional
        The tolerance of ``float-eps`` (default 1e-9).
    h : float, optional
        The step of ``stepping`` (default 1/16).
    contacts : {"pass", "triangle"}, optional
        How ``shapely`` and ``shapely-float`` find the contacts of R15
        (default ``"pass"``: one vectorised query per update; see
        :class:`~triclast.kernel.shapely_kernel.ShapelyKernel`).
    sweeps : {"filter", "geos"}, optional
        How they sweep (R7): ``"filter"`` (default) the separating-axis
        sweep on float64 supports, ``"geos"`` GEOS's ``relate_pattern`` on
        the swept region.

    Returns
    -------
    Kernel
        The mode's kernel (:data:`~triclast.kernel.exact.EXACT` itself for ``exact``, a new one otherwise).

    Raises
    ------
    ValueError
        An unknown mode, or a setting of another mode.

    Examples
    --------
    >>> make_kernel("float-eps", eps=1e-6).label, make_kernel("stepping", h=1/64).label
    ('float-eps eps=1e-06', 'stepping h=1/64')
    >>> make_kernel("exact") is EXACT
    True
    >>> make_kernel("shapely").exact, make_kernel("shapely-float").exact
    (True, False)
    >>> make_kernel("exact", sweeps="geos")
    Traceback (most recent call last):
    ...
    ValueError: sweeps is a setting of the shapely modes, not of 'exact'
    """
    if mode in ("shapely", "shapely-float"):
        from triclast.kernel.shapely_kernel import ShapelyKernel

        return ShapelyKernel(certify=mode == "shapely", contacts="pass" if contacts is None else contacts,
                             sweeps="filter" if sweeps is None else sweeps)
    if contacts is not None or sweeps is not None:
        raise ValueError(f"{'contacts' if contacts is not None else 'sweeps'} is a setting of the shapely modes, "
                         f"not of {mode!r}")
    if mode == "exact":
        return EXACT
    if mode == "rational":
        return RationalKernel()
    if mode == "float-eps":
        return FloatEpsKernel(1e-9 if eps is None else eps)
    if mode == "stepping":
        return SteppingKernel(1 / 16 if h is None else h)
    raise ValueError(f"unknown accuracy mode {mode!r} (known: {', '.join(MODES)})")
