"""The reference kernel: integers over the state's shared power of two.

Every answer is exact: sweeps are integer subtractions
(:func:`triclast.kernel.sweep.enter2`), contacts integer inequalities
(:func:`triclast.kernel.contact.in_contact`), and an odd doubled drop or
an odd midpoint refines the state's scale by one bit
(:meth:`~triclast.state.State.rescale`) instead of rounding.

The sweep over a candidate set is the hot loop of the whole engine, so
this kernel writes it out once per direction instead of calling
``enter2`` for each candidate (:func:`first_contact_of`): the candidates
are the pairs as the R-tree gave them (:meth:`ExactKernel.candidates`),
and a candidate is passed by on comparisons alone, before any of its
interval is computed, when it cannot change the answer: its overlap
window ends at a drop <= 0 (it lies behind the motion), or, once a drop
has been found, it is met later (one of its lower bounds lies beyond
that drop) or at that drop with a larger id.  A candidate that overlaps
the triangle already is never passed by, so an overlap is still
detected.  The answers are ``enter2``'s, pair for pair, in any order of
the candidates (tests/test_r07_sweep_over_candidates.py checks them
against the pairwise loop).

Examples
--------
>>> from triclast.kernel.triangle import supports
>>> above, below = supports((1, 2, 1, 3, 0, 2)), supports((1, 0, 1, 1, 0, 0))
>>> EXACT.enter2(above, below, 0, 0)           # falls 1 (doubled: 2)
2
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Protocol

from triclast.kernel.contact import Tolerance, in_contact
from triclast.kernel.protocol import Kernel
from triclast.kernel.sweep import Overlap
from triclast.kernel.sweep import enter2 as _enter2
from triclast.kernel.triangle import Coords, Supports, scale_coords
from triclast.kernel.triangle import split as _split

if TYPE_CHECKING:  # the kernel imports nothing of triclast above it at run time
    from triclast.state import Pair, State, Tri

__all__ = ["ExactKernel", "EXACT", "first_contact_of", "Swept"]


class ExactKernel(Kernel):
    """Integers over the state's shared power of two (the reference engine).

    Candidates are the ``(Tri, ox)`` pairs themselves.  It takes no
    parameters: one instance, :data:`EXACT`, serves every state (it caches
    a :class:`~triclast.kernel.contact.Tolerance` per tolerance).  Its methods
    are the :class:`~triclast.kernel.protocol.Kernel` protocol's, answered in
    integers.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> st.kernel is EXACT, EXACT.label
    (True, 'exact')
    >>> EXACT.halve(st, 3), st.scale                   # an odd doubled drop refines the scale by a bit
    (3, 1)
    """

    #: the accuracy mode (:class:`~triclast.kernel.protocol.Kernel`)
    name = "exact"
    #: True: every answer is the contract's (:class:`~triclast.kernel.protocol.Kernel`)
    exact = True
    #: True: it runs on the state's integers at its shared power of two (:class:`~triclast.kernel.protocol.Kernel`)
    native = True
    enter2 = staticmethod(_enter2)

    def __init__(self) -> None:
        self._tolerances: dict[Fraction, Tolerance] = {}

    @staticmethod
    def halve(state: State, drop2: int) -> int:
        # an odd doubled drop is half a unit of the current scale: one more bit
        """The drop from a doubled drop: half of it, or *drop2* itself at a scale one bit finer when it is odd (R8).

        Parameters
        ----------
        state : State
            The state the drop applies to (refined in place when *drop2* is odd).
        drop2 : int
            The doubled drop, in the state's integers.

        Returns
        -------
        int
            The drop, at the state's (possibly refined) scale.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.halve(st, 4), st.scale
        (2, 0)
        >>> EXACT.halve(st, 3), st.scale
        (3, 1)
        """
        if drop2 & 1:
            state.rescale(1)
            return drop2
        return drop2 >> 1

    @staticmethod
    def split(state: State, c: Coords) -> tuple[Coords, Coords]:
        """The children (A, B) of R4, the state's scale refined by one bit when the midpoint of QR needs it.

        Parameters
        ----------
        state : State
            The state the triangle belongs to.
        c : Coords
            The triangle's coordinates at the state's scale.

        Returns
        -------
        (Coords, Coords)
            A = (M, P, Q) and B = (M, R, P), at the state's (possibly refined) scale.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.split(st, (1, 0, 1, 1, 0, 0)), st.scale
        (((1, 1, 2, 0, 2, 2), (1, 1, 0, 0, 2, 0)), 1)
        """
        kids = _split(c, state.scale)
        if kids is None:
            state.rescale(1)
            kids = _split(scale_coords(c, 1), state.scale)
            assert kids is not None  # every sum is even one bit finer
        return kids

    # ---------------------------------------------------------------- sweeps
    @staticmethod
    def candidates(state: State, t: Tri, pairs: Sequence[Pair]) -> Sequence[Pair]:
        """The pairs themselves, *t* among them if proposed: the sweeps pass it by, reading each triangle's supports.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        pairs : sequence of Pair
            ``(Tri, ox)`` as the R-tree proposed them.

        Returns
        -------
        sequence of Pair
            The pairs, the very sequence given.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> pairs = [(st[1], 0), (st[5], 0), (st[4], 2)]
        >>> EXACT.candidates(st, st[5], pairs) is pairs
        True
        """
        # no copy without t: first_contact_of passes t by where it would overlap itself (and its images where
        # they are tested), a test that the sweep's common paths never reach
        return pairs

    @staticmethod
    def first_contact(  # type: ignore[override]  # cands: this kernel's own candidates(), the pairs
        state: State, t: Tri, d: int, cands: Sequence[Pair]
    ) -> tuple[int | None, int | None]:
        """(doubled drop, smallest id at it) of the first candidate *t* meets moving in *d*: :func:`first_contact_of` (R7).

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        d : {0, 1, 2}
            The direction (D, L, R).
        cands : sequence of Pair
            What :meth:`candidates` gave.

        Returns
        -------
        (int or None, int or None)
            The doubled drop and the smallest id blocking at it, or ``(None, None)``.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            *t* overlaps a candidate already.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.first_contact(st, st[5], 0, [(st[0], 0), (st[1], 0)]), EXACT.first_contact(st, st[5], 0, [(st[0], 0)])
        ((0, 1), (2, 0))
        """
        return first_contact_of(t.s, d, cands, t)

    @staticmethod
    def contacts_at(  # type: ignore[override]  # cands: this kernel's own candidates(), the pairs
        state: State, t: Tri, d: int, cands: Sequence[Pair], drop2: int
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
        cands : sequence of Pair
            What :meth:`candidates` gave.
        drop2 : int
            The doubled drop.

        Returns
        -------
        list of (int, int)
            ``(id, ox)`` of the candidates met there.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.contacts_at(st, st[5], 0, [(st[4], 0), (st[0], 0), (st[1], 0)], 0)
        [(1, 0), (4, 0)]
        """
        s = t.s
        return sorted((b.id, ox) for b, ox in cands if b is not t and _enter2(s, b.s, ox, d) == drop2)

    def number(self, n: int, scale: int) -> int:
        """The integer *n* itself: the exact kernel keeps the state's integers (only *scale* 0 is asked of it).

        Parameters
        ----------
        n : int
            The numerator.
        scale : int
            Must be 0.

        Returns
        -------
        int
            *n*.

        Raises
        ------
        ValueError
            A non-zero *scale*.

        Examples
        --------
        >>> EXACT.number(3, 0)
        3
        >>> EXACT.number(3, 1)
        Traceback (most recent call last):
        ...
        ValueError: the exact kernel keeps integers at the state's scale
        """
        if scale:
            raise ValueError("the exact kernel keeps integers at the state's scale")
        return n

    def fraction(self, v: int) -> Fraction:
        """The exact value of an integer, as a Fraction.

        Parameters
        ----------
        v : int
            A number of this kernel.

        Returns
        -------
        fractions.Fraction
            ``Fraction(v)``.

        Examples
        --------
        >>> EXACT.fraction(3)
        Fraction(3, 1)
        """
        return Fraction(v)

    def tolerance(self, eps: Fraction) -> Tolerance:
        """The cached :class:`~triclast.kernel.contact.Tolerance` of *eps*.

        Parameters
        ----------
        eps : fractions.Fraction
            The contact tolerance (R15).

        Returns
        -------
        triclast.kernel.contact.Tolerance
            The same object for the same *eps*, made once.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> tol = EXACT.tolerance(EPS)
        >>> tol is EXACT.tolerance(EPS), tol.margin(0, 0)
        (True, 1)
        """
        tol = self._tolerances.get(eps)
        if tol is None:
            tol = self._tolerances[eps] = Tolerance(eps)
        return tol

    def reach(self, state: State, r: int, eps: Fraction) -> int:
        """How far to grow a triangle's box to find every contact (R15): :meth:`~triclast.kernel.contact.Tolerance.margin`.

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
            The margin, in the state's integers (at least 1).

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.reach(st, 0, EPS), st.rescale(30) or EXACT.reach(st, 0, EPS)
        (1, 1074)
        """
        return self.tolerance(eps).margin(r, state.scale)

    def touching(self, state: State, t: Tri, pairs: Sequence[Pair], eps: Fraction) -> list[int]:
        """The ids among *pairs* in contact with *t* by R15: :func:`~triclast.kernel.contact.in_contact` on cached bounds.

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
        >>> st = State.solid(2, 2)
        >>> EXACT.touching(st, st[5], [(st[1], 0), (st[7], 0), (st[0], 0)], EPS)
        [1, 7]
        """
        bounds = self.tolerance(eps).bounds
        scale = state.scale
        c, s, r = t.c, t.s, t.r
        out: list[int] = []
        for b, ox in pairs:
            br = b.r
            lhs, rhs = bounds(r if r > br else br, scale)
            if in_contact(c, b.c, ox, lhs, rhs, s, b.s):
                out.append(b.id)
        return out


class Swept(Protocol):
    """What the sweep reads of a candidate: its supports and its id (a :class:`~triclast.state.Tri` has both).

    A structural type (:class:`typing.Protocol`): any object with the two
    attributes is one, nothing is made of it.

    Parameters
    ----------
    *args, **kwargs
        Not taken: a protocol is not instantiated.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from triclast.kernel.triangle import supports
    >>> below = SimpleNamespace(s=supports((1, 0, 1, 1, 0, 0)), id=7)     # a Swept
    >>> first_contact_of(supports((1, 2, 1, 3, 0, 2)), 0, [(below, 0)])
    (2, 7)
    """

    @property
    def s(self) -> Supports:
        """The candidate's supports ``(x0, x1, y0, y1, u0, u1, w0, w1)``."""

    @property
    def id(self) -> int:
        """The candidate's id: the smallest at a drop is reported."""


def first_contact_of(
    a: Supports, d: int, cands: Iterable[tuple[Swept, int]], me: Swept | None = None
) -> tuple[int | None, int | None]:
    """(doubled drop, smallest id at it) of the first candidate that supports *a* meet moving in *d*; (None, None).

    The exact kernel's sweep over a candidate set (R7; see the module
    docstring).  The arithmetic is additions,
    subtractions, doublings and comparisons, so it is exact on integers
    and on any numbers on which those are exact (the Shapely kernel runs
    it on float64 supports it has certified).

    Parameters
    ----------
    a : Supports
        The moving triangle's supports.
    d : {0, 1, 2}
        The direction (D, L, R; R6).
    cands : iterable of (Swept, int)
        ``(b, ox)``: ``b`` with supports ``b.s`` and an id ``b.id``, ``ox`` the image shift.
    me : Swept, optional
        The moving triangle itself, if *cands* may hold it (or its images): passed by.

    Returns
    -------
    (int or None, int or None)
        The doubled drop ``2 s`` of the first contact and the smallest id met at it,
        or ``(None, None)`` when no candidate is met.

    Raises
    ------
    triclast.kernel.sweep.Overlap
        *a* overlaps a candidate already.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> first_contact_of(st[5].s, 0, [(st[1], 0), (st[0], 0)])    # resting on 1; 0 lies below 1
    (0, 1)
    >>> first_contact_of(st[5].s, 1, [(st[1], 0)])                # sliding down 1's hypotenuse
    (None, None)
    """
    # enter2 (triclast.kernel.sweep) written out per direction; see the module docstring.  Two tests of
    # comparisons alone (no arithmetic: a subtraction makes a fresh int) pass a candidate by before its
    # interval is computed: its window ends at s <= 0 (hi <= 0: it lies wholly behind the motion on one axis),
    # or, once a drop `best` is found, one of its lower bounds lies beyond best (it is met later), or on best
    # while its id is larger (met at best, but not the smallest id).  Each bound is tested as the candidate's
    # support against a threshold set when best changes, so the tests are exact on integers and on certified
    # float64 supports alike (a sum of at most three supports).
    ax0, ax1, ay0, ay1, au0, au1, aw0, aw1 = a
    best: int | None
    bid: int | None
    best = bid = None
    if d == 0:
        # every axis moves by -s or +s: the halved interval lo < s < hi, doubled at the end; the thresholds of
        # its lower bounds on y, u and w against half the drop found
        ys = us = ws = 0
        for b, ox in cands:
            s = b.s
            if ox:
                if b is me or s[1] + ox <= ax0 or ax1 <= s[0] + ox:  # x does not move: must overlap already
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
                bu0 += ox
                bu1 += ox
                bw0 += ox
                bw1 += ox
            else:
                if s[1] <= ax0 or ax1 <= s[0]:
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
            if ay1 <= by0 or au1 <= bu0 or bw1 <= aw0:  # hi <= 0
                continue
            if best is not None and (by1 < ys or bu1 < us or ws < bw0 or (
                    (by1 == ys or bu1 == us or ws == bw0) and b.id > bid)):  # type: ignore[operator]  # bid is set with best
                continue
            lo = ay0 - by1
            hi = ay1 - by0
            v = au0 - bu1
            if v > lo:
                lo = v
            v = au1 - bu0
            if v < hi:
                hi = v
            v = bw0 - aw1
            if v > lo:
                lo = v
            v = bw1 - aw0
            if v < hi:
                hi = v
            if lo >= hi:
                continue
            if lo < 0:
                if b is me:  # t itself: it overlaps only itself
                    continue
                raise Overlap()
            v = lo + lo
            if best is None or v < best or (v == best and b.id < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = v, b.id
                ys, us, ws = ay0 - lo, au0 - lo, aw1 + lo
    elif d == 1:
        # y and x move by -s, u by -2s: the doubled interval; thresholds of the bounds on u, 2 y and 2 x
        us = ys2 = xs2 = 0
        for b, ox in cands:
            s = b.s
            if ox:
                if b is me or s[7] + ox <= aw0 or aw1 <= s[6] + ox:  # w = x - y does not move
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
                bx0 += ox
                bx1 += ox
                bu0 += ox
                bu1 += ox
            else:
                if s[7] <= aw0 or aw1 <= s[6]:
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
            if ay1 <= by0 or ax1 <= bx0 or au1 <= bu0:  # hi <= 0
                continue
            if best is not None:
                y2 = by1 + by1
                x2 = bx1 + bx1
                if bu1 < us or y2 < ys2 or x2 < xs2 or ((bu1 == us or y2 == ys2 or x2 == xs2) and b.id > bid):  # type: ignore[operator]  # bid is set with best
                    continue
            lo = ay0 - by1  # the bounds on y and x halved, doubled once
            v = ax0 - bx1
            if v > lo:
                lo = v
            hi = ay1 - by0
            v = ax1 - bx0
            if v < hi:
                hi = v
            lo += lo
            hi += hi
            v = au0 - bu1
            if v > lo:
                lo = v
            v = au1 - bu0
            if v < hi:
                hi = v
            if lo >= hi:
                continue
            if lo < 0:
                if b is me:  # t itself: it overlaps only itself
                    continue
                raise Overlap()
            if best is None or lo < best or (lo == best and b.id < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, b.id
                us, ys2, xs2 = au0 - lo, 2 * ay0 - lo, 2 * ax0 - lo
    else:
        # y moves by -s, x by +s, w by +2s: the doubled interval; thresholds of the bounds on w, 2 y and 2 x
        ws = ys2 = xs2 = 0
        for b, ox in cands:
            s = b.s
            if ox:
                if b is me or s[5] + ox <= au0 or au1 <= s[4] + ox:  # u = x + y does not move
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
                bx0 += ox
                bx1 += ox
                bw0 += ox
                bw1 += ox
            else:
                if s[5] <= au0 or au1 <= s[4]:
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
            if ay1 <= by0 or bx1 <= ax0 or bw1 <= aw0:  # hi <= 0
                continue
            if best is not None:
                y2 = by1 + by1
                x2 = bx0 + bx0
                if ws < bw0 or y2 < ys2 or xs2 < x2 or ((ws == bw0 or y2 == ys2 or xs2 == x2) and b.id > bid):  # type: ignore[operator]  # bid is set with best
                    continue
            lo = ay0 - by1
            v = bx0 - ax1
            if v > lo:
                lo = v
            hi = ay1 - by0
            v = bx1 - ax0
            if v < hi:
                hi = v
            lo += lo
            hi += hi
            v = bw0 - aw1
            if v > lo:
                lo = v
            v = bw1 - aw0
            if v < hi:
                hi = v
            if lo >= hi:
                continue
            if lo < 0:
                if b is me:  # t itself: it overlaps only itself
                    continue
                raise Overlap()
            if best is None or lo < best or (lo == best and b.id < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, b.id
                ws, ys2, xs2 = aw1 + lo, 2 * ay0 - lo, 2 * ax1 + lo
    return best, bid


#: the reference kernel (one instance serves every state)
EXACT = ExactKernel()
