"""Falling: maxfall, the kinematic rule, constraints and settling (R7-R11).

This is the hot loop of triclast.  The exact decisions are made by
:func:`triclast.kernel.sweep.enter2` on integers; the R-tree only proposes
candidates.  During one application of the rule only the falling triangle
moves, so the candidates of one query are reused for every sweep whose
swept box stays inside the queried box.
"""

from __future__ import annotations

from triclast.errors import InvariantError, RunawayError, SceneError
from triclast.kernel.sweep import D, DISPLACEMENT, L, R, Overlap
from triclast.state import FLOOR

__all__ = ["Falling", "MAX_MOVES"]

#: guard on the moves of one application of the rule (R8)
MAX_MOVES = 10**6


class Falling:
    """The falling effect: settles the unstable list (R11).

    Parameters
    ----------
    max_moves : int
        Guard on the moves of one application of the kinematic rule.
    kernel : triclast.kernel.kernels.Kernel, optional
        The geometry kernel (the accuracy mode, see
        :mod:`triclast.kernel.kernels`); default the state's own
        (``state.kernel``), else the exact kernel.  Only the arithmetic is
        plugged in: the rule, the candidates and the settling are the same
        in every mode.

    Notes
    -----
    Drops are handled doubled (``2 s``, see :mod:`triclast.kernel.sweep`);
    an odd doubled drop refines the state's scale by one bit first.
    """

    name = "falling"

    def __init__(self, max_moves=MAX_MOVES, kernel=None):
        self.max_moves = max_moves
        self.kernel = kernel
        self._enter = None
        self._halve = None
        self.state = None
        self.stream = None
        self.events = None
        self.moves = 0
        self._ct = None
        self._cbox = None
        self._cands = ()
        self._cepoch = -1

    def attach(self, sim):
        self.state = sim.state
        own = sim.state.kernel
        if self.kernel is None:
            self.kernel = own
        elif self.kernel.native != own.native or (not own.native and type(self.kernel) is not type(own)):
            raise SceneError(f"the {self.kernel.label} kernel cannot run on a state that holds {own.name} coordinates")
        self._enter = self.kernel.enter2
        self._halve = self.kernel.halve
        self.stream = sim.stream
        self.events = sim.events

    # -------------------------------------------------------- candidate cache
    def _query(self, t, box):
        self._ct = t
        self._cbox = box
        self._cepoch = self.state.epoch
        self._cands = [(b.s, b.id, ox) for b, ox in self.state.neighbours(box) if b is not t]

    def _covered(self, t, d):
        """Doubled drop up to which the cached candidates are complete for *t*, d; -1 if none."""
        if self._ct is not t or self._cepoch != self.state.epoch:
            return -1
        cx0, cy0, cx1, cy1 = self._cbox
        x0, x1, y0, y1 = t.s[0], t.s[1], t.s[2], t.s[3]
        if y1 > cy1:
            return -1
        dep = y0 - cy0
        if d == D:
            if x0 < cx0 or x1 > cx1:
                return -1
        elif d == L:
            if x1 > cx1:
                return -1
            if x0 - cx0 < dep:
                dep = x0 - cx0
        else:
            if x0 < cx0:
                return -1
            if cx1 - x1 < dep:
                dep = cx1 - x1
        return 2 * dep if dep >= 0 else -1

    def invalidate(self):
        """Forget cached candidates (after anything but the falling triangle moved)."""
        self._ct = None

    # ------------------------------------------------------------- maxfall R7
    def maxfall(self, t, d):
        """Doubled maxfall of *t* in direction *d*, and the blocker (R7, R9).

        Returns
        -------
        drop2 : int
            ``2 * maxfall(t, d)`` in scaled units.
        blocker : int
            FLOOR if the floor ends the fall, else the smallest id among the
            triangles that stop it (they block it once it has fallen).
        """
        s = t.s
        floor2 = 2 * s[2]
        if floor2 == 0:
            return 0, FLOOR
        margin = max(s[1] - s[0], s[3] - s[2])
        depth = margin
        while True:
            cov = self._covered(t, d)
            if cov < 0:
                x0, x1, y0, y1 = s[0], s[1], s[2], s[3]
                if d == D:
                    box = (x0 - margin, y0 - depth, x1 + margin, y1)
                elif d == L:
                    box = (x0 - max(depth, margin), y0 - depth, x1 + margin, y1)
                else:
                    box = (x0 - margin, y0 - depth, x1 + max(depth, margin), y1)
                self._query(t, box)
                cov = self._covered(t, d)
            tbest = None
            tbid = None
            enter2 = self._enter
            try:
                for bs, bid, ox in self._cands:
                    lo = enter2(s, bs, ox, d)
                    if lo is not None and (tbest is None or lo < tbest or (lo == tbest and bid < tbid)):
                        tbest, tbid = lo, bid
            except Overlap:
                self._overlap(t)
            if tbest is None or floor2 <= tbest:
                best, blocker = floor2, FLOOR
            else:
                best, blocker = tbest, tbid
            if best <= cov:
                return best, blocker
            # ceil(best / 2), written so that it also holds for a kernel whose drops are not integers
            depth = min(max(4 * depth, cov // 2 + 1), -(-best // 2))
            self._ct = None

    def _overlap(self, t):
        st = self.state
        for b, ox in st.neighbours((t.s[0], t.s[2], t.s[1], t.s[3])):
            if b is not t:
                try:
                    self._enter(t.s, b.s, ox, D)
                except Overlap:
                    raise InvariantError(f"triangles {t.id} and {b.id} overlap: the state is not a valid packing") from None
        raise InvariantError(f"triangle {t.id} overlaps another triangle")

    def blocked(self, t):
        """The constraints (D, L, R) if *t* is blocked in all three directions, else None."""
        if t.s[2] == 0:
            return (FLOOR, FLOOR, FLOOR)
        cons = []
        for d in (D, L, R):
            drop2, blocker = self.maxfall(t, d)
            if drop2:
                return None
            cons.append(blocker)
        return tuple(cons)

    # ------------------------------------------------------- kinematic rule R8
    def _move(self, t, d, drop2):
        st = self.state
        drop = self._halve(st, drop2)
        dx, dy = DISPLACEMENT[d]
        if st.move(t, dx * drop, dy * drop):
            self._ct = None
        self.moves += 1
        if self.events is not None:
            self.events.append(("move", t.id, d, drop, st.scale))

    def apply_rule(self, t):
        """Apply the kinematic rule (R8) to *t*; returns its constraints (D, L, R)."""
        stream = self.stream
        moves = 0
        while True:
            drop2, cd = self.maxfall(t, D)
            if drop2:
                self._move(t, D, drop2)
                moves += 1
                if moves > self.max_moves:
                    self._runaway(t)
            if t.s[2] == 0:
                cons = (FLOOR, FLOOR, FLOOR)
                break
            u = stream.uniform("diagonal", t.id)
            first, other = (L, R) if u < 0.5 else (R, L)
            drop2, c1 = self.maxfall(t, first)
            if drop2:
                stream.note(first)
                self._move(t, first, drop2)
            else:
                drop2, c2 = self.maxfall(t, other)
                if drop2:
                    stream.note(other)
                    self._move(t, other, drop2)
                else:
                    stream.note(None)
                    cons = (cd, c1, c2) if first == L else (cd, c2, c1)
                    break
            moves += 1
            if moves > self.max_moves:
                self._runaway(t)
            if t.s[2] == 0:
                cons = (FLOOR, FLOOR, FLOOR)
                break
        self.state.reindex(t)
        return cons

    def _runaway(self, t):
        self.state.reindex(t)
        raise RunawayError(f"triangle {t.id} made more than {self.max_moves} moves in one application of the rule (R8 guard)")

    # ------------------------------------------------------------ settling R11
    def settle(self):
        """Empty the unstable list (R11)."""
        st = self.state
        tris = st.tris
        ev = self.events
        while st.unstable:
            tid = st.pop()
            t = tris.get(tid)
            if t is None:
                continue
            cons = self.blocked(t)
            if cons is None:
                st.vacate(tid)
                cons = self.apply_rule(t)
            st.record(t, cons)
            if ev is not None:
                ev.append(("rest", tid, cons))
        self._ct = None

    def record_all(self):
        """Record constraints of every triangle in ascending id order (start of R12).

        Triangles that already hold constraints (a state read back from a
        file) or wait on the unstable list keep what they have, so that a
        resumed run vacates exactly as the uninterrupted one would.
        """
        st = self.state
        for t in list(st):
            if t.cons is not None or t.id in st.queued:
                continue
            cons = self.blocked(t)
            if cons is None:
                st.push(t.id)
            else:
                st.record(t, cons)
        self._ct = None
