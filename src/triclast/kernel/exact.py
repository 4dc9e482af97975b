"""The reference kernel: integers over the state's shared power of two.

Every answer is exact: sweeps are integer subtractions
(:func:`triclast.kernel.sweep.enter2`), contacts integer inequalities
(:func:`triclast.kernel.contact.in_contact`), and an odd doubled drop or
an odd midpoint refines the state's scale by one bit
(:meth:`~triclast.state.State.rescale`) instead of rounding.

The sweep over a candidate set is the hot loop of the whole engine, so
this kernel writes it out once per direction instead of calling
``enter2`` for each candidate: :meth:`ExactKernel.candidates` shifts each
image once and sorts the set by the candidates' tops, highest first, and
:meth:`ExactKernel.first_contact` runs ``enter2``'s integer arithmetic
inline and stops as soon as no remaining candidate can stop the fall
earlier (a candidate whose top lies lower than the drop found so far
cannot).  Every candidate whose top lies above the triangle's bottom is
still swept, so an overlap is still detected.  The answers are
``enter2``'s, pair for pair (tests/test_r06_r07_maxfall.py checks them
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
from operator import itemgetter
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

    Candidates are the ``(Tri, ox)`` pairs themselves.
    """

    name = "exact"
    exact = True
    native = True
    enter2 = staticmethod(_enter2)

    def __init__(self) -> None:
        self._tolerances: dict[Fraction, Tolerance] = {}

    @staticmethod
    def halve(state: State, drop2: int) -> int:
        # an odd doubled drop is half a unit of the current scale: one more bit
        if drop2 & 1:
            state.rescale(1)
            return drop2
        return drop2 >> 1

    @staticmethod
    def split(state: State, c: Coords) -> tuple[Coords, Coords]:
        kids = _split(c, state.scale)
        if kids is None:
            state.rescale(1)
            kids = _split(scale_coords(c, 1), state.scale)
            assert kids is not None  # every sum is even one bit finer
        return kids

    # ---------------------------------------------------------------- sweeps
    @staticmethod
    def candidates(state: State, t: Tri, pairs: Sequence[Pair]) -> Sequence[Pair]:
        # the pairs as they come, t left out: the sweep reads each triangle's supports itself (a Tri compares
        # by identity, so the search runs in C; most pair lists come without t, and are taken as they are)
        if t in map(_first, pairs):
            return [p for p in pairs if p[0] is not t]
        return pairs

    @staticmethod
    def first_contact(  # type: ignore[override]  # cands: this kernel's own candidates(), the pairs
        state: State, t: Tri, d: int, cands: Sequence[Pair]
    ) -> tuple[int | None, int | None]:
        return first_contact_of(t.s, d, cands)

    @staticmethod
    def contacts_at(  # type: ignore[override]  # cands: this kernel's own candidates(), the pairs
        state: State, t: Tri, d: int, cands: Sequence[Pair], drop2: int
    ) -> list[tuple[int, int]]:
        s = t.s
        return sorted((b.id, ox) for b, ox in cands if _enter2(s, b.s, ox, d) == drop2)

    def number(self, n: int, scale: int) -> int:
        if scale:
            raise ValueError("the exact kernel keeps integers at the state's scale")
        return n

    def fraction(self, v: int) -> Fraction:
        return Fraction(v)

    def tolerance(self, eps: Fraction) -> Tolerance:
        """The cached :class:`~triclast.kernel.contact.Tolerance` of *eps*."""
        tol = self._tolerances.get(eps)
        if tol is None:
            tol = self._tolerances[eps] = Tolerance(eps)
        return tol

    def reach(self, state: State, r: int, eps: Fraction) -> int:
        return self.tolerance(eps).margin(r, state.scale)

    def touching(self, state: State, t: Tri, pairs: Sequence[Pair], eps: Fraction) -> list[int]:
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
    """What the sweep reads of a candidate: its supports and its id (a :class:`~triclast.state.Tri` has both)."""

    @property
    def s(self) -> Supports: ...
    @property
    def id(self) -> int: ...


def first_contact_of(a: Supports, d: int, cands: Iterable[tuple[Swept, int]]) -> tuple[int | None, int | None]:
    """(doubled drop, smallest id at it) of the first candidate that supports *a* meet moving in *d*; (None, None).

    The exact kernel's sweep over a candidate set (see the module
    docstring): *cands* are ``(b, ox)``, ``b`` with supports ``b.s`` and
    an id ``b.id``, ``ox`` the image shift.  The arithmetic is additions,
    subtractions, doublings and comparisons, so it is exact on integers
    and on any numbers on which those are exact (the Shapely kernel runs
    it on float64 supports it has certified).  Raises
    :class:`~triclast.kernel.sweep.Overlap` when *a* overlaps a candidate.

    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> first_contact_of(st[5].s, 0, [(st[1], 0), (st[0], 0)])    # resting on 1; 0 lies below 1
    (0, 1)
    """
    # enter2 (triclast.kernel.sweep) written out per direction; see the module docstring
    ax0, ax1, ay0, ay1, au0, au1, aw0, aw1 = a
    best: int | None
    bid: int | None
    best = bid = None
    stop: float = _NEVER  # a candidate with 2 * top < stop cannot meet t before the drop found so far
    if d == 0:
        for b, ox in cands:
            s = b.s
            if ox:
                if s[1] + ox <= ax0 or ax1 <= s[0] + ox or 2 * s[3] < stop:  # x does not move: must overlap already
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
                bu0 += ox
                bu1 += ox
                bw0 += ox
                bw1 += ox
            else:
                if s[1] <= ax0 or ax1 <= s[0] or 2 * s[3] < stop:
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
            # every axis moves by -s or +s: the halved interval, doubled at the end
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
            if lo >= hi or hi <= 0:
                continue
            if lo < 0:
                raise Overlap()
            lo += lo
            if best is None or lo < best or (lo == best and b.id < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, b.id
                stop = 2 * ay0 - lo
    elif d == 1:
        for b, ox in cands:
            s = b.s
            if ox:
                if s[7] + ox <= aw0 or aw1 <= s[6] + ox or 2 * s[3] < stop:  # w = x - y does not move
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
                bx0 += ox
                bx1 += ox
                bu0 += ox
                bu1 += ox
            else:
                if s[7] <= aw0 or aw1 <= s[6] or 2 * s[3] < stop:
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
            lo = 2 * (ay0 - by1)
            hi = 2 * (ay1 - by0)
            v = 2 * (ax0 - bx1)  # x moves by -s
            if v > lo:
                lo = v
            v = 2 * (ax1 - bx0)
            if v < hi:
                hi = v
            v = au0 - bu1  # u moves by -2s
            if v > lo:
                lo = v
            v = au1 - bu0
            if v < hi:
                hi = v
            if lo >= hi or hi <= 0:
                continue
            if lo < 0:
                raise Overlap()
            if best is None or lo < best or (lo == best and b.id < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, b.id
                stop = 2 * ay0 - lo
    else:
        for b, ox in cands:
            s = b.s
            if ox:
                if s[5] + ox <= au0 or au1 <= s[4] + ox or 2 * s[3] < stop:  # u = x + y does not move
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
                bx0 += ox
                bx1 += ox
                bw0 += ox
                bw1 += ox
            else:
                if s[5] <= au0 or au1 <= s[4] or 2 * s[3] < stop:
                    continue
                bx0, bx1, by0, by1, bu0, bu1, bw0, bw1 = s
            lo = 2 * (ay0 - by1)
            hi = 2 * (ay1 - by0)
            v = 2 * (bx0 - ax1)  # x moves by +s
            if v > lo:
                lo = v
            v = 2 * (bx1 - ax0)
            if v < hi:
                hi = v
            v = bw0 - aw1  # w moves by +2s
            if v > lo:
                lo = v
            v = bw1 - aw0
            if v < hi:
                hi = v
            if lo >= hi or hi <= 0:
                continue
            if lo < 0:
                raise Overlap()
            if best is None or lo < best or (lo == best and b.id < bid):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, b.id
                stop = 2 * ay0 - lo
    return best, bid


_first = itemgetter(0)
_NEVER = float("-inf")  # no candidate is skipped before a first contact is found

#: the reference kernel (one instance serves every state)
EXACT = ExactKernel()
