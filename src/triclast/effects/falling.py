"""Falling: maxfall, the kinematic rule, constraints and settling (R7-R11).

This is the hot loop of triclast.  The decisions are the state's kernel's
(:meth:`~triclast.kernel.protocol.Kernel.first_contact`; for the exact
kernel, :func:`triclast.kernel.sweep.enter2` on integers); the R-tree only
proposes candidates.  During one application of the rule only the falling
triangle moves, so the candidates of one query are reused for every sweep
whose swept box stays inside the queried box.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, NoReturn, Self, TypeAlias, cast

from triclast.effects.base import Detached
from triclast.errors import InvariantError, RunawayError, SceneError
from triclast.kernel.sweep import DISPLACEMENT, D, L, Overlap, R
from triclast.state import FLOOR

if TYPE_CHECKING:
    from triclast.effects.base import Host
    from triclast.kernel.protocol import Kernel
    from triclast.rng import Stream
    from triclast.simulation import Event
    from triclast.state import State, Tri

__all__ = ["Falling", "SweepResult", "MAX_MOVES", "Drop2", "Box", "Sweeps", "Trace"]

#: a (doubled) drop or a coordinate: an int at the state's scale.  Typed, like the kernel protocol
#: (:mod:`triclast.kernel.protocol`), in the reference kernel's integers; an accuracy mode's kernel keeps its
#: own numbers (Fractions, floats at scale 0) in the same places
Drop2: TypeAlias = int

#: a box (x0, y0, x1, y1) in the state's numbers
Box: TypeAlias = "tuple[Drop2, Drop2, Drop2, Drop2]"

#: the sweeps done at a triangle's position: {direction: (doubled drop, blocker)}
Sweeps: TypeAlias = "dict[int, tuple[Drop2, int]]"

#: what :meth:`Falling.apply_rule` appends for every move: (direction, drop, scale)
Trace: TypeAlias = "list[tuple[int, Drop2, int]]"

#: guard on the moves of one application of the rule (R8)
MAX_MOVES = 10**6


@dataclass(frozen=True)
class SweepResult:
    """The full answer of one sweep (R7, R9): what :meth:`Falling.sweep` returns.

    Parameters
    ----------
    drop2 : int or kernel number
        Twice maxfall, in the state's units.
    blocker : int
        What R9 records: FLOOR, or the smallest id that stops the fall.
    floor : bool
        Whether the floor ends the fall (the triangle then touches y = 0).
    blockers : tuple of (int, int)
        Every triangle image ``(id, ox)`` met at exactly that drop, ascending
        (ox the image shift in state units).

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
    >>> r = Falling.detached(st).sweep(st[4], 0)          # falls a unit onto the floor
    >>> r.drop2, r.blocker == FLOOR, r.floor, r.blockers
    (2, True, True, ())
    """

    drop2: Drop2
    blocker: int
    floor: bool
    blockers: tuple[tuple[int, int], ...]


class Falling:
    """The falling effect: settles the unstable list (R11).

    Its geometry is the state's kernel (``state.kernel``): only the
    arithmetic differs between kernels; the rule, the candidates and the
    settling are the same.

    Parameters
    ----------
    max_moves : int
        Guard on the moves of one application of the kinematic rule.

    Raises
    ------
    triclast.errors.SceneError
        *max_moves* is no non-negative integer.

    Notes
    -----
    Drops are handled doubled (``2 s``, see :mod:`triclast.kernel.sweep`);
    an odd doubled drop refines the state's scale by one bit first.

    Examples
    --------
    With the square under it removed, triangle 4 falls a unit to the floor,
    and triangle 5, put on the unstable list, comes to rest in its place:

    >>> from triclast.simulation import Simulation
    >>> from triclast.state import State
    >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
    >>> sim = Simulation(st, seed=1, effects=[Falling()])
    >>> st.push(4); st.push(5); sim.effect("falling").settle()
    >>> st[4], st[5]
    (<Tri 4 r=0 P=(1,0) Q=(1,1) R=(0,0)>, <Tri 5 r=0 P=(0,1) Q=(0,0) R=(1,1)>)
    """

    #: the effect's name, in a scene and in :meth:`~triclast.simulation.Simulation.effect` (:class:`~triclast.effects.base.Effect`)
    name = "falling"

    def __init__(self, max_moves: int = MAX_MOVES) -> None:
        if isinstance(max_moves, bool) or not isinstance(max_moves, int) or max_moves < 0:
            raise SceneError(f"max_moves must be a non-negative integer, got {max_moves!r}")
        self.max_moves = max_moves
        #: the state's kernel, which decides every sweep (None until :meth:`attach`)
        self.kernel: Kernel = None  # type: ignore[assignment]  # None until attach(), which every user calls at once
        #: the state whose triangles it moves (None until :meth:`attach`)
        self.state: State = None  # type: ignore[assignment]  # as kernel
        #: the stream it draws from (R14): which diagonal it tries first (R8); None until :meth:`attach`, or on a detached host
        self.stream: Stream | None = None
        #: the event log it appends to (None when none is kept)
        self.events: list[Event] | None = None
        self.moves = 0
        # the candidate cache: its subject, the box queried, what the kernel prepared (opaque here), the
        # state's epoch then, and the whole query when it is shared (see _adopt)
        self._ct: Tri | None = None
        self._cbox: Box = None  # type: ignore[assignment]  # read only while _ct is set, which sets it too
        self._cands: object = ()
        self._cepoch = -1
        self._call: tuple[tuple[Tri, int], ...] | None = None

    def attach(self, sim: Host) -> None:
        """Take the state, its kernel, the stream and the event log from the host (called once).

        Parameters
        ----------
        sim : Host
            A :class:`~triclast.simulation.Simulation` or a :class:`~triclast.effects.base.Detached` host.

        Examples
        --------
        >>> from triclast.effects.base import Detached
        >>> from triclast.state import State
        >>> f = Falling(); f.attach(Detached(State.solid(2, 2)))
        >>> f.kernel.name, f.stream is None
        ('exact', True)
        """
        self.state = sim.state
        self.kernel = sim.state.kernel
        self.stream = sim.stream
        self.events = sim.events

    @classmethod
    def detached(cls, state: State, max_moves: int = MAX_MOVES) -> Self:
        """A falling effect on *state* alone (no stream, no event log), for tools.

        Its maxfall, sweeps and moves are the engine's; it keeps its own
        candidate cache, so a simulation's effect is left undisturbed.  It draws
        nothing: :meth:`apply_rule` needs a simulation's stream.

        Parameters
        ----------
        state : State
            The state.
        max_moves : int
            The R8 guard.

        Returns
        -------
        Falling
            Attached to a :class:`~triclast.effects.base.Detached` host.

        Examples
        --------
        >>> from triclast.state import State
        >>> f = Falling.detached(State.solid(2, 2))
        >>> f.maxfall(f.state[5], 0), f.events is None
        ((0, 1), True)
        """
        f = cls(max_moves)
        f.attach(Detached(state))
        return f

    # -------------------------------------------------------- candidate cache
    def _query(self, t: Tri, box: Box, shared: bool = False) -> None:
        st = self.state
        self._ct = t
        self._cbox = box
        self._cepoch = st.epoch
        # every direction moves down: a triangle starting at or above the box's top cannot meet one inside it
        pairs: Sequence[tuple[Tri, int]]
        if shared:
            # kept whole (t included: the kernel leaves it out) for the next resting checks (see _adopt); a tuple,
            # so that a kernel may keep what it made of it for them
            pairs = self._call = tuple(st.neighbours(box, below=True))
        else:
            self._call = None
            pairs = st.neighbours(box, t, below=True)
        self._cands = self.kernel.candidates(st, t, pairs)

    def _adopt(self, t: Tri) -> None:
        """Take over the shared candidates (:meth:`_query` with *shared*) for *t*.

        They are every triangle whose box met the shared box when it was
        queried; since then only triangles among them have moved (a move of
        any other, or a wrap-around, forgets them: :meth:`move`), so they
        still hold every triangle that meets any box inside the shared one,
        each at its current position.
        """
        pairs = self._call
        if pairs is not None and self._ct is not t and self._cepoch == self.state.epoch:
            self._ct = t
            self._cands = self.kernel.candidates(self.state, t, pairs)

    def _covered(self, t: Tri, d: int) -> Drop2:
        """Doubled drop up to which the cached candidates are complete for *t*, d; -1 if none.

        Up to that drop *t*'s box stays inside the queried box.
        """
        if self._ct is not t or self._cepoch != self.state.epoch:
            return -1
        cx0, cy0, cx1, cy1 = self._cbox
        s = t.s
        x0, x1, y0, y1 = s[0], s[1], s[2], s[3]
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

    def invalidate(self) -> None:
        """Forget cached candidates (after anything but the falling triangle moved).

        Examples
        --------
        >>> from triclast.state import State
        >>> f = Falling.detached(State.solid(2, 2))
        >>> f.maxfall(f.state[5], 0)
        (0, 1)
        >>> f.invalidate(); f.maxfall(f.state[5], 0)        # the same answer, from a fresh query
        (0, 1)
        """
        self._ct = None
        self._call = None

    # ------------------------------------------------------------- maxfall R7
    def maxfall(self, t: Tri, d: int) -> tuple[Drop2, int]:
        """Doubled maxfall of *t* in direction *d*, and the blocker (R7, R9).

        Parameters
        ----------
        t : Tri
            A triangle of the effect's state.
        d : {D, L, R}
            The direction (R6).

        Returns
        -------
        drop2 : int
            ``2 * maxfall(t, d)`` in scaled units.
        blocker : int
            FLOOR if the floor ends the fall, else the smallest id among the
            triangles that stop it (they block it once it has fallen).

        Raises
        ------
        triclast.errors.InvariantError
            *t* overlaps another triangle (the state is no valid packing).

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> f = Falling.detached(st)
        >>> f.maxfall(st[4], D), f.maxfall(st[5], D), f.maxfall(st[3], L)
        ((2, -1), (0, 4), (0, -1))
        """
        s = t.s
        floor2 = 2 * s[2]
        if floor2 == 0:
            return 0, FLOOR
        depth = 0  # the margin of a query, set by the first one (most calls find the cached candidates enough)
        tries = 0  # the passes that did not settle it
        own = False  # whether the cached candidates come from a query of this call
        while True:
            cov = self._covered(t, d)
            if cov < 0:
                # the box swept by a fall of up to depth in d: no margin on a side the fall does not move to
                x0, x1, y0, y1 = s[0], s[1], s[2], s[3]
                if not own:
                    depth = x1 - x0 if x1 - x0 > y1 - y0 else y1 - y0  # the larger side of t's box
                if d == D:
                    box = (x0, y0 - depth, x1, y1)
                elif d == L:
                    box = (x0 - depth, y0 - depth, x1, y1)
                else:
                    box = (x0, y0 - depth, x1 + depth, y1)
                self._query(t, box)
                own = True
                cov = self._covered(t, d)
            try:
                tbest, tbid = self.kernel.first_contact(self.state, t, d, self._cands)
            except Overlap:
                self._overlap(t)
            if tbest is None or floor2 <= tbest:
                best, blocker = floor2, FLOOR
            else:
                best, blocker = tbest, tbid  # type: ignore[assignment]  # first_contact gives an id with every drop
            if best <= cov:
                return best, blocker
            if own:
                # ceil(best / 2), written so that it also holds for a kernel whose drops are not integers
                depth = min(max(4 * depth, cov // 2 + 1), -(-best // 2))
            self._ct = None
            tries += 1
            if tries == 1:
                # depth at least quadruples per widening until it covers the floor: log4(floor2) + 2
                # widenings always suffice; the bound only trips on a bug (or a mutant) that stops it growing
                passes = int(floor2).bit_length() + 8
            if tries >= passes:
                raise InvariantError(f"maxfall of triangle {t.id} did not converge (candidate box stopped growing)")

    def _overlap(self, t: Tri) -> NoReturn:
        st = self.state
        kernel = self.kernel
        for b, ox in st.neighbours((t.s[0], t.s[2], t.s[1], t.s[3])):
            if b is not t:
                try:
                    kernel.first_contact(st, t, D, kernel.candidates(st, t, [(b, ox)]))
                except Overlap:
                    raise InvariantError(f"triangles {t.id} and {b.id} overlap: the state is not a valid packing") from None
        raise InvariantError(f"triangle {t.id} overlaps another triangle")

    def sweep(self, t: Tri, d: int) -> SweepResult:
        """The full answer of a sweep of *t* in *d*: drop, recorded blocker, floor, every blocker (R7, R9).

        Parameters
        ----------
        t : Tri
            A triangle of the effect's state.
        d : {D, L, R}
            The direction (R6).

        Returns
        -------
        SweepResult
            :meth:`maxfall`'s drop and blocker, whether the floor ends the fall,
            and every triangle image met at that drop.

        Examples
        --------
        >>> from triclast.state import State
        >>> f = Falling.detached(State.solid(2, 2))
        >>> f.sweep(f.state[5], 0)
        SweepResult(drop2=0, blocker=1, floor=False, blockers=((1, 0), (4, 0)))
        """
        drop2, blocker = self.maxfall(t, d)
        st = self.state
        s = t.s
        dx = DISPLACEMENT[d][0]
        # every triangle the fall can reach lies in the box swept down to drop2
        if st.kernel.native:
            reach = (drop2 + 1) // 2 + 1
        else:
            # a mode's own numbers (typed as the reference's integers, see Drop2) halve exactly
            reach = cast(int, drop2 / 2 + 1)
        box = (s[0] - (reach if dx < 0 else 1), s[2] - reach, s[1] + (reach if dx > 0 else 1), s[3] + 1)
        kernel = self.kernel
        cands = kernel.candidates(st, t, [(b, ox) for b, ox in st.neighbours(box) if b is not t])
        hits = kernel.contacts_at(st, t, d, cands, drop2)
        return SweepResult(drop2, blocker, 2 * s[2] == drop2, tuple(hits))

    def blocked(self, t: Tri) -> tuple[int, int, int] | None:
        """The constraints (D, L, R) if *t* is blocked in all three directions, else None.

        Parameters
        ----------
        t : Tri
            A triangle of the effect's state.

        Returns
        -------
        (int, int, int) or None
            The blockers of R9 in the three directions (FLOOR for a triangle on
            the floor), or None when *t* can move in one of them.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> f = Falling.detached(st)
        >>> f.blocked(st[4]) is None, f.blocked(st[5]), f.blocked(st[2]) == (FLOOR, FLOOR, FLOOR)
        (True, (4, 3, 4), True)
        """
        return self._blocked(t)[0]

    def _blocked(self, t: Tri, after: Tri | None = None) -> tuple[tuple[int, int, int] | None, Sweeps | None]:
        """(constraints or None, the sweeps done: {direction: (drop2, blocker)}) at *t*'s position.

        *after*, the triangle whose resting check comes next, if known: when
        it lies beside *t*, one query serves both checks (see :meth:`_adopt`:
        between them only *t* can move).
        """
        s = t.s
        if s[2] == 0:
            return (FLOOR, FLOOR, FLOOR), None
        self._adopt(t)
        if after is not None and self._covered(t, D) < 0:
            # a blocked check needs the triangles touching t's box, a fall straight down those below it: the
            # box of maxfall's first query (D), joined with the next check's when the two lie side by side
            a = after.s
            m = max(s[1] - s[0], s[3] - s[2])
            n = max(a[1] - a[0], a[3] - a[2])
            if -2 * m <= a[0] - s[0] <= 2 * m and -m <= a[2] - s[2] <= m and a[2] > 0:
                self._query(t, (min(s[0], a[0]), min(s[2] - m, a[2] - n), max(s[1], a[1]), max(s[3], a[3])), shared=True)
        known: Sweeps = {}
        for d in (D, L, R):
            drop2, blocker = known[d] = self.maxfall(t, d)
            if drop2:
                return None, known
        return (known[D][1], known[L][1], known[R][1]), known

    # ------------------------------------------------------- kinematic rule R8
    def move(self, t: Tri, d: int, drop2: Drop2, trace: Trace | None = None) -> None:
        """Move *t* by the doubled drop *drop2* in direction *d* (one move of R8), normalised by R3.

        The drop is the kernel's (:meth:`~triclast.kernel.protocol.Kernel.halve`:
        an odd doubled drop refines an exact state's scale first).  The
        move is logged when the host keeps an event log; the R-tree entry
        is brought up to date by :meth:`~triclast.state.State.reindex` (the rule does it once,
        when the triangle rests).

        Parameters
        ----------
        t : Tri
            The triangle moved.
        d : {D, L, R}
            The direction (R6).
        drop2 : int or kernel number
            The doubled drop.
        trace : list, optional
            Receives ``(direction, drop, scale)``.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> f = Falling.detached(st); trace = []
        >>> f.move(st[4], D, 2, trace); st.reindex(st[4])
        >>> st[4], trace, f.moves
        (<Tri 4 r=0 P=(1,0) Q=(1,1) R=(0,0)>, [(0, 1, 0)], 1)
        """
        st = self.state
        drop = self.kernel.halve(st, drop2)
        dx, dy = DISPLACEMENT[d]
        if t is not self._ct:
            self.invalidate()  # cached candidates are complete only while their own subject alone moves
        if st.move(t, dx * drop, dy * drop):
            self.invalidate()  # a wrap-around changes the image shifts of the cached pairs
        self.moves += 1
        if self.events is not None:
            self.events.append(("move", t.id, d, drop, st.scale))
        if trace is not None:
            trace.append((d, drop, st.scale))

    def apply_rule(self, t: Tri, trace: Trace | None = None, known: Sweeps | None = None) -> tuple[int, int, int]:
        """Apply the kinematic rule (R8) to *t*; returns its constraints (D, L, R).

        Down as far as it goes, then 45 degrees left or right (the first tried
        drawn from the stream, R14), until blocked in all three directions or on
        the floor; the triangle's R-tree entry is brought up to date at the end.

        Parameters
        ----------
        t : Tri
            The triangle, vacated (R10).
        trace : list, optional
            Receives ``(direction, drop, scale)`` for every move.
        known : Sweeps, optional
            Sweeps already done at *t*'s position, ``{direction: (drop2, blocker)}``
            (what :meth:`step`'s resting check found), so that they are not done twice.

        Returns
        -------
        (int, int, int)
            The constraints of R9 where it rests.

        Raises
        ------
        triclast.errors.RunawayError
            More than ``max_moves`` moves (R8 guard).

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> f = Simulation(st, seed=1, effects=[Falling()]).effect("falling"); trace = []
        >>> f.apply_rule(st[4], trace) == (FLOOR, FLOOR, FLOOR), trace
        (True, [(0, 1, 0)])
        """
        # None only on a detached host, where a draw raises AttributeError (effects.base.Detached)
        stream: Stream = self.stream  # type: ignore[assignment]
        maxfall = self.maxfall
        moves = 0
        # A sweep's answer is reused only while nothing has moved since it was made, and after a
        # move by maxfall(d) the triangle touches what stopped it: maxfall(d) is then 0, with the
        # same smallest blocker (the candidates met at exactly that drop are the ones met at 0).
        sweeps: Sweeps = dict(known) if known else {}

        def sweep(d: int) -> tuple[Drop2, int]:
            r = sweeps.get(d)
            if r is None:
                r = sweeps[d] = maxfall(t, d)
            return r

        while True:
            drop2, cd = sweep(D)
            if drop2:
                self.move(t, D, drop2, trace)
                sweeps = {D: (0, cd)}
                moves += 1
                if moves > self.max_moves:
                    self._runaway(t)
            if t.s[2] == 0:
                cons = (FLOOR, FLOOR, FLOOR)
                break
            u = stream.uniform("diagonal", t.id)
            first, other = (L, R) if u < 0.5 else (R, L)
            drop2, c1 = sweep(first)
            if drop2:
                stream.note(first)
                self.move(t, first, drop2, trace)
                sweeps = {first: (0, c1)}
            else:
                drop2, c2 = sweep(other)
                if drop2:
                    stream.note(other)
                    self.move(t, other, drop2, trace)
                    sweeps = {other: (0, c2)}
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

    def _runaway(self, t: Tri) -> NoReturn:
        self.state.reindex(t)
        raise RunawayError(f"triangle {t.id} made more than {self.max_moves} moves in one application of the rule (R8 guard)")

    # ------------------------------------------------------------ settling R11
    def settle(self) -> None:
        """Empty the unstable list (R11): :meth:`step` for each triangle taken off it, first in first out.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> f = Simulation(st, seed=1, effects=[Falling()]).effect("falling")
        >>> st.push(4); st.push(5); f.settle()            # 4 falls a unit, then 5 onto it
        >>> list(st.unstable), st[5], f.moves
        ([], <Tri 5 r=0 P=(0,1) Q=(0,0) R=(1,1)>, 2)
        """
        st = self.state
        tris = st.tris
        unstable = st.unstable
        try:
            while unstable:
                t = tris.get(st.pop())
                if t is not None:
                    self.step(t, after=tris.get(unstable[0]) if unstable else None)
        finally:
            self.invalidate()  # what happens next (removals, splits, fresh rows) moves other triangles

    def step(self, t: Tri, trace: Trace | None = None, after: Tri | None = None) -> tuple[int, int, int]:
        """R11's step for *t*, taken off the unstable list.

        Record its constraints if it is blocked in all three directions, else
        vacate it (R10) and apply the rule (:meth:`apply_rule`).

        Parameters
        ----------
        t : Tri
            The triangle taken off the unstable list.
        trace : list, optional
            As in :meth:`apply_rule`.
        after : Tri, optional
            The triangle next on the unstable list (its resting check may share this one's query).

        Returns
        -------
        (int, int, int)
            The constraints recorded.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> sim = Simulation(st, seed=1, effects=[Falling()], events=True)
        >>> sim.effect("falling").step(st[4]) == (FLOOR, FLOOR, FLOOR), sim.events
        (True, [('move', 4, 0, 1, 0), ('rest', 4, (-1, -1, -1))])
        """
        st = self.state
        cons, known = self._blocked(t, after)
        if cons is None:
            st.vacate(t.id)  # changes no position: the resting check's sweeps still hold
            cons = self.apply_rule(t, trace, known)
        st.record(t, cons)
        if self.events is not None:
            self.events.append(("rest", t.id, cons))
        return cons

    def record_all(self) -> None:
        """Record constraints of every triangle in ascending id order (start of R12).

        A triangle blocked in all three directions gets its constraints; any
        other goes on the unstable list.  Triangles that already hold
        constraints (a state read back from a file) or wait on the unstable
        list keep what they have, so that a resumed run vacates exactly as the
        uninterrupted one would.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); _ = st.remove(0); _ = st.remove(1)
        >>> Falling.detached(st).record_all()
        >>> list(st.unstable), st[5].cons
        ([4], (4, 3, 4))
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
        self.invalidate()
