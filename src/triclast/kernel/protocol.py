"""The kernel protocol: everything an effect may ask of geometry.

A :class:`~triclast.state.State` holds one kernel (``state.kernel``), chosen
once when the state is made; every effect, measure and tool asks that
kernel and nothing else, the way a HOOMD-blue operation builds its backend
once in its attach hook.  A new kernel is a new class implementing this
protocol, never a subclass of an effect or an override of one.

What a kernel answers
---------------------
Numbers
    ``number(n, scale)`` turns the exact dyadic ``n / 2**scale`` into the
    kernel's own number (raising ``ValueError`` when it cannot hold it
    exactly), ``fraction(v)`` gives a kernel number's exact value back,
    ``coerce(c)`` turns the integer coordinates of a fresh row into kernel
    numbers.  A *native* kernel keeps the state's integers at its shared
    power of two (``number`` and ``coerce`` are the identity).
Sweeps (R7)
    ``candidates(state, t, pairs)`` prepares what the R-tree proposed
    (``pairs``: ``(Tri, ox)``, ``ox`` the image shift; *t* itself, if it
    is among them, is left out) in whatever form the kernel sweeps
    fastest (the falling effect hands one tuple to consecutive resting
    checks that share a query, so a kernel may keep what it made of a
    tuple for the next call with the same one); ``first_contact(state, t,
    d, cands)`` is the smallest doubled drop at which *t*, moving in
    direction *d*, starts to overlap a candidate, with the smallest id at
    that drop, or ``(None, None)``; it raises
    :class:`~triclast.kernel.sweep.Overlap` when *t* overlaps a candidate
    already.  ``contacts_at(state, t, d, cands, drop2)`` lists every
    candidate ``(id, ox)`` met at exactly that drop (tools, not the hot
    loop).  Drops are doubled (``2 s``): see :mod:`triclast.kernel.sweep`.
Moves and splits (R4, R8)
    ``halve(state, drop2)`` is the drop itself in the state's numbers (a
    native kernel refines the state's scale by a bit when the doubled drop
    is odd); ``split(state, c)`` the children ``(A, B)`` of R4,
    unnormalised (refining the scale when the midpoint needs a bit).
Contacts (R15)
    ``reach(state, r, eps)`` is how far to grow a triangle's box so that
    the R-tree proposes every triangle within the tolerance;
    ``touching(state, t, pairs, eps)`` the ids among ``pairs`` in contact
    with *t* (distance <= ``eps * min(d_t, d_b)``); ``contacts_of(state,
    tids, eps)`` every contact of a set of triangles at once (the default
    asks ``touching`` per triangle; a vectorised kernel answers the whole
    set in one query).

Loads (R22-R24, the ``load-paths`` stress rule)
    ``supports(state, t, pairs)`` the candidates ``(id, ox, extent)``
    among *pairs* that *t* rests on (each blocks *t* in D at drop 0), with
    the x-extent of each contact in the kernel's numbers (0 for a corner);
    ``above(state, t, b, ox)`` whether *b* (+ *ox*) lies above *t* over
    their common x-range.  See :mod:`triclast.kernel.support`.

The floor (y >= 0) is not asked: it is exact in every kernel, and the
falling and load effects handle it themselves.

Attributes a kernel carries: ``name`` (the accuracy mode), ``exact`` (its
answers are the contract's: certified), ``native`` (it runs on the state's
integers), ``label`` and ``setting`` (its parameter, for tables).

Examples
--------
The protocol's default sweep loops the kernel's pairwise ``enter2``; the
exact kernel is that loop on integers:

>>> from triclast.kernel.exact import EXACT
>>> from triclast.state import State
>>> st = State.solid(2, 2)
>>> t = st[5]                                  # upper row, resting on the lower one
>>> cands = EXACT.candidates(st, t, st.neighbours((0, 0, 2, 2)))       # t itself is left out
>>> EXACT.first_contact(st, t, 0, cands)      # blocked at once, by triangle 1
(0, 1)
>>> from triclast.kernel.contact import EPS
>>> sorted(EXACT.touching(st, t, [(st[1], 0), (st[7], 0), (st[0], 0)], EPS))
[1, 7]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, TypeAlias, cast

from triclast.kernel.support import contact_extent, lies_above
from triclast.kernel.triangle import Coords, Supports

if TYPE_CHECKING:  # the kernel imports nothing of triclast above it at run time
    from triclast.state import Pair, State, Tri

# Contacts and Setting are not in __all__: a signature shows what they stand for
__all__ = ["Kernel", "Candidates"]

#: What a kernel's :meth:`~Kernel.candidates` prepares and its :meth:`~Kernel.first_contact` and
#: :meth:`~Kernel.contacts_at` read back: each kernel's own form (the ``(Tri, ox)`` pairs themselves for the
#: exact kernel, ``(supports, id, ox)`` triples for the pairwise default, a
#: :class:`~triclast.kernel.shapely_kernel.ShapelyCandidates` for the Shapely kernel), opaque to callers,
#: who only hand it back to the kernel that made it.
Candidates: TypeAlias = object
#: The contacts of R15 of a set of triangles, as :meth:`Kernel.contacts_of` lists them:
#: ``[(tid, [ids in contact]), ...]``.
Contacts: TypeAlias = list[tuple[int, list[int]]]
#: A mode's parameters, as :attr:`Kernel.setting` gives them (``{"eps": 1e-09}``, ``{"contacts": "triangle"}``; empty when it has none).
Setting: TypeAlias = dict[str, float | str]
# the candidates of the pairwise default (candidates() below)
_Triples: TypeAlias = list[tuple[Supports, int, int]]


class Kernel:
    """The interface every geometry kernel implements (see the module docstring).

    Subclasses give ``enter2`` (the pairwise sweep) and ``contact`` (the
    pairwise R15 test) in their numbers, and ``halve``/``split``/``number``;
    the loops over candidates are written once, here, so that every kernel
    runs the same decisions in the same order.  A kernel whose natural unit
    is a whole candidate set (a vectorised kernel) overrides
    ``candidates``/``first_contact``/``touching`` instead.  A kernel takes
    no parameters here: its subclasses say what they are set with.

    Attributes
    ----------
    name : str
        The accuracy mode (``"exact"``, ``"rational"``, ...).
    exact : bool
        True when every answer is the contract's (no rounding, or rounding
        certified not to matter).
    native : bool
        True when the kernel runs on the state's integers at its shared
        power of two; False when the state holds the kernel's own numbers
        at scale 0.

    Examples
    --------
    >>> from triclast.kernel.exact import EXACT
    >>> from triclast.kernel.modes import make_kernel
    >>> isinstance(EXACT, Kernel), (EXACT.name, EXACT.exact, EXACT.native)
    (True, ('exact', True, True))
    >>> k = make_kernel("float-eps", eps=1e-6)
    >>> k.exact, k.native, k.label
    (False, False, 'float-eps eps=1e-06')
    """

    name: str = "?"
    exact: bool = False
    native: bool = False

    # ------------------------------------------------------------ description
    @property
    def label(self) -> str:
        """A short text naming the mode and its setting, e.g. ``float-eps eps=1e-06``."""
        return self.name

    @property
    def setting(self) -> Setting:
        """The mode's parameter as a dict (empty when it has none)."""
        return {}

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.label}>"

    def summary(self) -> dict[str, object]:
        """What a run's summary records of its kernel: ``{"mode": name, "setting": {...}}`` (a kernel may add counts).

        Returns
        -------
        dict of str to object
            ``mode`` (``name``), ``setting`` (:attr:`setting`) and whatever counts the kernel keeps.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> EXACT.summary()
        {'mode': 'exact', 'setting': {}}
        """
        return {"mode": self.name, "setting": self.setting}

    def add_counts(self, summary: Mapping[str, object]) -> None:
        """Add the counts of an earlier part of the run, as :meth:`summary` gave them (a checkpoint keeps them).

        A resumed run's summary then counts the whole run, as an
        uninterrupted one does.  A kernel that counts nothing ignores them.

        Parameters
        ----------
        summary : mapping of str to object
            An earlier :meth:`summary` of a kernel of the same mode.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> EXACT.add_counts({"mode": "exact", "setting": {}})
        >>> EXACT.summary()                                # the exact kernel counts nothing
        {'mode': 'exact', 'setting': {}}
        """

    # ---------------------------------------------------------------- numbers
    def number(self, n: int, scale: int) -> int:
        """The exact dyadic ``n / 2**scale`` as a kernel number.

        Parameters
        ----------
        n : int
            The numerator.
        scale : int
            The power of two it is divided by.

        Returns
        -------
        int or kernel number
            The value in the kernel's numbers (a native kernel: the integer at the state's scale).

        Raises
        ------
        ValueError
            The kernel cannot hold the value exactly.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.kernel.modes import make_kernel
        >>> EXACT.number(3, 0), make_kernel("rational").number(3, 2), make_kernel("float-eps").number(3, 2)
        (3, Fraction(3, 4), 0.75)
        """
        raise NotImplementedError

    def fraction(self, v: int) -> Fraction:
        """The exact value of a kernel number (every float64 and int is a dyadic rational).

        Parameters
        ----------
        v : int or kernel number
            A number of this kernel.

        Returns
        -------
        fractions.Fraction
            Its exact value.

        Examples
        --------
        >>> from triclast.kernel.modes import make_kernel
        >>> make_kernel("float-eps").fraction(0.1)
        Fraction(3602879701896397, 36028797018963968)
        """
        return Fraction(v)

    def coerce(self, c: Coords) -> Coords:
        """Coordinates entering a state (integers at its scale) as kernel numbers.

        Parameters
        ----------
        c : Coords
            A triangle's coordinates.

        Returns
        -------
        Coords
            The same coordinates in the kernel's numbers (a native kernel: unchanged).

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.kernel.modes import make_kernel
        >>> EXACT.coerce((1, 0, 1, 1, 0, 0)), make_kernel("float-eps").coerce((1, 0, 1, 1, 0, 0))
        ((1, 0, 1, 1, 0, 0), (1.0, 0.0, 1.0, 1.0, 0.0, 0.0))
        """
        return c

    # ----------------------------------------------------------------- sweeps
    def enter2(self, a: Supports, b: Supports, ox: int, d: int) -> int | None:
        """Doubled drop at which supports *a* moving in *d* first overlap *b* (+ox) (R7).

        Parameters
        ----------
        a, b : Supports
            The supports of the moving and of the fixed triangle, in the kernel's numbers.
        ox : int
            The image shift added to *b*'s x.
        d : {0, 1, 2}
            The direction (``D``, ``L``, ``R`` of :mod:`triclast.kernel.sweep`).

        Returns
        -------
        int or kernel number or None
            The doubled drop ``2 s``, or None when they never meet.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            The interiors overlap already.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.kernel.triangle import supports
        >>> above, below = supports((1, 2, 1, 3, 0, 2)), supports((1, 0, 1, 1, 0, 0))
        >>> EXACT.enter2(above, below, 0, 0)               # falls 1 (doubled: 2)
        2
        """
        raise NotImplementedError

    def candidates(self, state: State, t: Tri, pairs: Sequence[Pair]) -> Candidates:
        """What :meth:`first_contact` sweeps against: ``[(supports, id, ox)]`` of the pairs (*t* left out).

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
        Candidates
            The kernel's own form of them, to hand back to :meth:`first_contact` or :meth:`contacts_at`.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> Kernel.candidates(EXACT, st, st[5], [(st[1], 0), (st[5], 0)])     # the default's triples
        [((0, 1, 0, 1, 0, 2, -1, 0), 1, 0)]
        """
        return [(b.s, b.id, ox) for b, ox in pairs if b is not t]

    def first_contact(self, state: State, t: Tri, d: int, cands: Candidates) -> tuple[int | None, int | None]:
        """(doubled drop, smallest id at it) of the first candidate *t* meets moving in *d*; (None, None) if none (R7).

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        d : {0, 1, 2}
            The direction (D, L, R).
        cands : Candidates
            What :meth:`candidates` made of the proposed pairs.

        Returns
        -------
        (int or None, int or None)
            The doubled drop and the smallest id blocking at it.

        Raises
        ------
        triclast.kernel.sweep.Overlap
            *t* overlaps a candidate already.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> t = st[5]                                      # upper row, resting on the lower one
        >>> EXACT.first_contact(st, t, 0, EXACT.candidates(st, t, [(st[1], 0), (st[4], 0)]))
        (0, 1)
        """
        s = t.s
        enter2 = self.enter2
        best: int | None
        bid: int | None
        best = bid = None
        # the default's own candidates (the type of Candidates cannot say which kernel made them)
        for bs, cid, ox in cast(_Triples, cands):
            lo = enter2(s, bs, ox, d)
            if lo is not None and (best is None or lo < best or (lo == best and cid < bid)):  # type: ignore[operator]  # bid is set with best
                best, bid = lo, cid
        return best, bid

    def contacts_at(self, state: State, t: Tri, d: int, cands: Candidates, drop2: int) -> list[tuple[int, int]]:
        """Every candidate ``(id, ox)`` that *t* meets at exactly the doubled drop *drop2*, ascending.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The moving triangle.
        d : {0, 1, 2}
            The direction (D, L, R).
        cands : Candidates
            What :meth:`candidates` made of the proposed pairs.
        drop2 : int or kernel number
            The doubled drop.

        Returns
        -------
        list of (int, int)
            ``(id, ox)`` of the candidates met there.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> t = st[5]
        >>> EXACT.contacts_at(st, t, 0, EXACT.candidates(st, t, st.neighbours((0, 0, 2, 2))), 0)
        [(1, 0), (4, 0)]
        """
        s = t.s
        # the default's own candidates, as in first_contact
        return sorted((cid, ox) for bs, cid, ox in cast(_Triples, cands) if self.enter2(s, bs, ox, d) == drop2)

    def halve(self, state: State, drop2: int) -> int:
        """The drop in the state's numbers from a doubled drop (R8).

        A native kernel refines the state's scale by one bit when *drop2* is odd.

        Parameters
        ----------
        state : State
            The state the drop applies to.
        drop2 : int or kernel number
            The doubled drop.

        Returns
        -------
        int or kernel number
            The drop, at the state's (possibly refined) scale.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.halve(st, 4), st.scale
        (2, 0)
        >>> EXACT.halve(st, 3), st.scale                  # 3/2: one more bit
        (3, 1)
        """
        raise NotImplementedError

    def split(self, state: State, c: Coords) -> tuple[Coords, Coords]:
        """The children (A, B) of R4 of coordinates *c*, unnormalised.

        A native kernel refines the state's scale by one bit when the midpoint needs it.

        Parameters
        ----------
        state : State
            The state the triangle belongs to.
        c : Coords
            The triangle's coordinates.

        Returns
        -------
        (Coords, Coords)
            A = (M, P, Q) and B = (M, R, P), M the midpoint of QR.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.split(st, (1, 0, 1, 1, 0, 0)), st.scale
        (((1, 1, 2, 0, 2, 2), (1, 1, 0, 0, 2, 0)), 1)
        """
        raise NotImplementedError

    # --------------------------------------------------------------- contacts
    def reach(self, state: State, r: int, eps: Fraction) -> int:
        """How far to grow the box of a triangle of generation *r* to find every contact (state units, R15).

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
        int or float
            The margin, in the state's units (never less than the tolerance's reach).

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> EXACT.reach(State.solid(2, 2), 0, EPS)
        1
        """
        raise NotImplementedError

    def contact(self, c1: Coords, c2: Coords, ox: int, r1: int, r2: int, eps: Fraction) -> bool:
        """R15's pairwise test in this kernel's arithmetic: distance <= eps * min(d1, d2).

        Parameters
        ----------
        c1, c2 : Coords
            The two triangles' coordinates in the kernel's numbers.
        ox : int
            The image shift added to *c2*'s x.
        r1, r2 : int
            Their generations (d = 2**(-r/2)).
        eps : fractions.Fraction
            The tolerance.

        Returns
        -------
        bool
            Whether they are in contact.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.kernel.modes import make_kernel
        >>> k = make_kernel("rational")
        >>> lower, far = k.coerce((1, 0, 1, 1, 0, 0)), k.coerce((3, 0, 3, 1, 2, 0))
        >>> k.contact(lower, far, 0, 0, 0, EPS), k.contact(lower, far, -1, 0, 0, EPS)
        (False, True)
        """
        raise NotImplementedError

    def touching(self, state: State, t: Tri, pairs: Sequence[Pair], eps: Fraction) -> list[int]:
        """The ids among *pairs* (``(Tri, ox)``) in contact with *t* by R15.

        Parameters
        ----------
        state : State
            The state *t* belongs to.
        t : Tri
            The triangle.
        pairs : sequence of Pair
            ``(Tri, ox)`` candidates (from a box grown by :meth:`reach`).
        eps : fractions.Fraction
            The tolerance.

        Returns
        -------
        list of int
            The ids in contact, in the order of *pairs*.

        Examples
        --------
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.touching(st, st[5], [(st[1], 0), (st[7], 0), (st[0], 0)], EPS)
        [1, 7]
        """
        contact = self.contact
        c, r = t.c, t.r
        return [b.id for b, ox in pairs if contact(c, b.c, ox, r, b.r, eps)]

    def contacts_of(self, state: State, tids: Sequence[int], eps: Fraction) -> Contacts:
        """The contacts of R15 of the triangles *tids* (ascending ids): ``[(tid, [ids in contact]), ...]``.

        A pair of two triangles of *tids* is listed once, from the first
        of them; an id may repeat (two images in contact).  The default
        asks :meth:`touching` for each triangle, on the R-tree's
        candidates in its box grown by :meth:`reach`; a kernel that
        decides a whole update at once (one vectorised query) overrides
        this.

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
            One ``(tid, ids)`` per triangle of *tids*.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.kernel.contact import EPS
        >>> from triclast.state import State
        >>> st = State.solid(3, 1)
        >>> [(tid, sorted(ids)) for tid, ids in EXACT.contacts_of(st, [0, 1], EPS)]
        [(0, [1, 2, 3, 4]), (1, [3, 4, 5])]
        """
        tris = state.tris
        reach = self.reach
        touching = self.touching
        neighbours = state.neighbours
        done: set[int] = set()
        out: Contacts = []
        for tid in tids:
            t = tris[tid]
            s = t.s
            g = reach(state, t.r, eps)
            # a pair between two of tids was decided from the first of them
            pairs = [(b, ox) for b, ox in neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g))
                     if b is not t and b.id not in done]
            out.append((tid, touching(state, t, pairs, eps)))
            done.add(tid)
        return out

    # ------------------------------------------------------------------ loads
    def supports(self, state: State, t: Tri, pairs: Sequence[Pair]) -> list[tuple[int, int, int]]:
        """What *t* rests on among *pairs* (R22): ``(id, ox, extent)``, ascending ``(id, ox)``.

        A candidate bears *t* when it blocks *t* in direction D at drop 0
        (:meth:`contacts_at` at drop 0: they touch and *t* cannot move down
        at all); *extent* is the length of the contact's projection on x,
        in this kernel's numbers (0 for a corner contact; see
        :func:`triclast.kernel.support.contact_extent`).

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
            ``(id, ox, extent)`` of each bearer.

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> t = st[5]                              # upper half of square (0, 1)
        >>> pairs = [(b, ox) for b, ox in st.neighbours((0, 1, 1, 2)) if b is not t]
        >>> EXACT.supports(st, t, pairs)           # its diagonal on 4, its corner Q on 1's top edge
        [(1, 0, 0), (4, 0, 1)]
        """
        by = {(b.id, ox): b for b, ox in pairs}
        out: list[tuple[int, int, int]] = []
        for bid, ox in self.contacts_at(state, t, 0, self.candidates(state, t, pairs), 0):
            b = by[(bid, ox)]
            out.append((bid, ox, contact_extent(t.c, t.s, b.c, b.s, ox)))
        return out

    def above(self, state: State, t: Tri, b: Tri, ox: int) -> bool:
        """True when *b* shifted by *ox* lies above *t* over their common x-range (their open x-ranges overlap).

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
            Whether *b* (+ *ox*) lies above *t* (R22-R24's order of loads).

        Examples
        --------
        >>> from triclast.kernel.exact import EXACT
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> EXACT.above(st, st[0], st[1], 0), EXACT.above(st, st[1], st[0], 0), EXACT.above(st, st[1], st[5], 0)
        (True, False, True)
        """
        return lies_above(t.s, b.s, ox)
