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
    (``pairs``: ``(Tri, ox)``, ``ox`` the image shift, *t* itself left out)
    in whatever form the kernel sweeps fastest; ``first_contact(state, t,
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

The floor (y >= 0) is not asked: it is exact in every kernel, and the
falling effect handles it itself.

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
>>> cands = EXACT.candidates(st, t, [(b, ox) for b, ox in st.neighbours((0, 0, 2, 2)) if b is not t])
>>> EXACT.first_contact(st, t, 0, cands)      # blocked at once, by triangle 1
(0, 1)
>>> from triclast.kernel.contact import EPS
>>> sorted(EXACT.touching(st, t, [(st[1], 0), (st[7], 0), (st[0], 0)], EPS))
[1, 7]
"""

from __future__ import annotations

from fractions import Fraction

__all__ = ["Kernel"]


class Kernel:
    """The interface every geometry kernel implements (see the module docstring).

    Subclasses give ``enter2`` (the pairwise sweep) and ``contact`` (the
    pairwise R15 test) in their numbers, and ``halve``/``split``/``number``;
    the loops over candidates are written once, here, so that every kernel
    runs the same decisions in the same order.  A kernel whose natural unit
    is a whole candidate set (a vectorised kernel) overrides
    ``candidates``/``first_contact``/``touching`` instead.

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
    """

    name = "?"
    exact = False
    native = False

    # ------------------------------------------------------------ description
    @property
    def label(self):
        """A short text naming the mode and its setting, e.g. ``float-eps eps=1e-06``."""
        return self.name

    @property
    def setting(self):
        """The mode's parameter as a dict (empty when it has none)."""
        return {}

    def __repr__(self):
        return f"<{type(self).__name__} {self.label}>"

    def summary(self):
        """What a run's summary records of its kernel: ``{"mode": name, "setting": {...}}`` (a kernel may add counts).

        >>> from triclast.kernel.exact import EXACT
        >>> EXACT.summary()
        {'mode': 'exact', 'setting': {}}
        """
        return {"mode": self.name, "setting": self.setting}

    # ---------------------------------------------------------------- numbers
    def number(self, n, scale):
        """The exact dyadic ``n / 2**scale`` as a kernel number (ValueError when it cannot be held exactly)."""
        raise NotImplementedError

    def fraction(self, v):
        """The exact value of a kernel number (every float64 and int is a dyadic rational)."""
        return Fraction(v)

    def coerce(self, c):
        """Coordinates entering a state (integers at its scale) as kernel numbers."""
        return c

    # ----------------------------------------------------------------- sweeps
    def enter2(self, a, b, ox, d):
        """Doubled drop at which supports *a* moving in *d* first overlap *b* (+ox); None; or raise Overlap."""
        raise NotImplementedError

    def candidates(self, state, t, pairs):
        """What :meth:`first_contact` sweeps against: ``[(supports, id, ox)]`` of the pairs."""
        return [(b.s, b.id, ox) for b, ox in pairs]

    def first_contact(self, state, t, d, cands):
        """(doubled drop, smallest id at it) of the first candidate *t* meets moving in *d*; (None, None) if none.

        Raises :class:`~triclast.kernel.sweep.Overlap` when *t* overlaps a
        candidate already.
        """
        s = t.s
        enter2 = self.enter2
        best = bid = None
        for bs, cid, ox in cands:
            lo = enter2(s, bs, ox, d)
            if lo is not None and (best is None or lo < best or (lo == best and cid < bid)):
                best, bid = lo, cid
        return best, bid

    def contacts_at(self, state, t, d, cands, drop2):
        """Every candidate ``(id, ox)`` that *t* meets at exactly the doubled drop *drop2*, ascending."""
        s = t.s
        return sorted((cid, ox) for bs, cid, ox in cands if self.enter2(s, bs, ox, d) == drop2)

    def halve(self, state, drop2):
        """The drop in the state's numbers from a doubled drop."""
        raise NotImplementedError

    def split(self, state, c):
        """The children (A, B) of R4 of coordinates *c*, unnormalised."""
        raise NotImplementedError

    # --------------------------------------------------------------- contacts
    def reach(self, state, r, eps):
        """How far to grow the box of a triangle of generation *r* to find every contact (state units)."""
        raise NotImplementedError

    def contact(self, c1, c2, ox, r1, r2, eps):
        """R15's pairwise test in this kernel's arithmetic: distance <= eps * min(d1, d2)."""
        raise NotImplementedError

    def touching(self, state, t, pairs, eps):
        """The ids among *pairs* (``(Tri, ox)``) in contact with *t* by R15."""
        contact = self.contact
        c, r = t.c, t.r
        return [b.id for b, ox in pairs if contact(c, b.c, ox, r, b.r, eps)]

    def contacts_of(self, state, tids, eps):
        """The contacts of R15 of the triangles *tids* (ascending ids): ``[(tid, [ids in contact]), ...]``.

        A pair of two triangles of *tids* is listed once, from the first
        of them; an id may repeat (two images in contact).  The default
        asks :meth:`touching` for each triangle, on the R-tree's
        candidates in its box grown by :meth:`reach`; a kernel that
        decides a whole update at once (one vectorised query) overrides
        this.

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
        done = set()
        out = []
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
