"""Engine-author mistakes as mutant engines, the candidates they write, and the kill matrix (issue 25).

Each :class:`Mutant` is triclast's engine with one rule broken the way an
engine author plausibly breaks it, built here in the tests through the
kernel protocol (a kernel subclass), the effects (subclasses of the
falling, removal, replenishment and fracture effects), the state's
bookkeeping (a :class:`Recording` state subclass) or the stream; a few
formula mistakes of R16-R18 patch the one function that holds the formula
for the length of the run.  It is named after the rule it breaks.

:func:`candidate` runs a mutant on a golden set's scene and stream and
writes what an honest engine author's writer would: ``events.jsonl`` with
every kind, each move's blocker and its own P after the move, each split's
children as the engine made them; ``tape.jsonl`` with every key; and, when
the run finished, ``state.json`` with its bookkeeping.  A run that has
parted from the golden set is stopped at the end of that iteration or pass
(the rest of it is not needed to place the first divergence), and a run the
mutation crashes ends where it crashed.

:func:`first_divergence` finds the true first divergence by plain
comparison, record by record (independently of ``triclast check``): the
earliest golden position at which the candidate's tape or its event log
differs, a draw taken before the event of the same index.  The kill matrix
counts a mutant as caught by a set when ``triclast check`` reports that very
record as the first divergence.

``python tests/mutants.py`` prints the kill matrix; ``python
tests/mutants.py --docs`` writes it into docs/checking-an-engine.md (a test
keeps the page equal to what the catalogue does).
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from unittest import mock

if __name__ == "__main__":  # run as a script: the package from this checkout
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import triclast.effects.fracture as fracture_module
import triclast.effects.weibull as weibull_module
from triclast.effects.falling import Falling
from triclast.effects.fracture import Fracture
from triclast.effects.ramp import Ramp
from triclast.effects.removal import Removal
from triclast.effects.replenish import Replenishment
from triclast.golden.check import DRAW_KEYS_COMPARED
from triclast.golden.format import dumps, encode_event
from triclast.golden.read import Golden
from triclast.golden.record import tape_rows
from triclast.io import state_to_dict
from triclast.kernel.contact import contact_kind, in_contact
from triclast.kernel.exact import ExactKernel
from triclast.kernel.sweep import D, L, R
from triclast.rng import ReplayStream, Stream
from triclast.scene import Scene
from triclast.simulation import Reporter, Simulation
from triclast.state import FLOOR, State

__all__ = ["Mutant", "MUTANTS", "FAITHFUL", "candidate", "first_divergence", "kill_matrix", "matrix_markdown"]

#: a guard on the moves of one application of the rule, far above any suite set's, low enough that a mutant that
#: never settles stops at once
MAX_MOVES = 10_000


# ============================================================== the faithful engine, in pieces to break
def _dyadic(v: int, scale: int) -> str:
    """v / 2**scale as R20's reduced "num/den" (golden.format.frac, without building a Fraction)."""
    if v == 0:
        return "0/1"
    tz = min((v & -v).bit_length() - 1, scale)
    return f"{v >> tz}/{1 << (scale - tz)}"


class Recording(State):
    """A state that remembers, for the candidate's writer, where each move put its triangle and what each split made.

    ``log`` is the simulation's event list; ``p_at[i]`` is P after the move
    logged as event i, ``kids[parent]`` the split's children (R4) as six
    exact numbers each.  Mutants of the bookkeeping override :meth:`shift`,
    :meth:`divide`, :meth:`vacate`, :meth:`pop` or :meth:`add_row`.
    """

    def __init__(self, width: int, height: int, scale: int = 0, kernel=None) -> None:
        super().__init__(width, height, scale, kernel)
        self.log: list | None = None
        self.p_at: dict[int, list[str]] = {}
        self.kids: dict[int, list[list[str]]] = {}
        self.after_split: Callable[[], None] | None = None

    @classmethod
    def of(cls, st: State, kernel=None) -> Recording:
        """A copy of the exact state *st* (bookkeeping kept) whose geometry is *kernel*'s (default *st*'s)."""
        out = cls(st.W, st.H, st.scale, st.kernel if kernel is None else kernel)
        for t in st:
            out.add(t.c, t.r, tid=t.id)
        out.copy_bookkeeping(st)
        return out

    def _exact(self, t) -> list[str]:
        return [_dyadic(v, self.scale) for v in t.c]

    def move(self, t, dx, dy):
        wrapped = self.shift(t, dx, dy)
        if self.log is not None:
            self.p_at[len(self.log)] = self._exact(t)[:2]  # Falling.move logs the move next
        return wrapped

    def shift(self, t, dx, dy):
        return State.move(self, t, dx, dy)

    def split(self, tid, enqueue=True):
        if enqueue and self.after_split is not None:
            # what the previous split vacated settles now, after the fracture effect logged that split (the
            # pass's own settling follows its last split): the log keeps an engine's order, split then its settling
            self.after_split()
        a, b = self.divide(tid, enqueue)
        self.kids[tid] = [self._exact(a), self._exact(b)]
        return a, b

    def divide(self, tid, enqueue):
        return State.split(self, tid, enqueue)


class Observed(Falling):
    """The library's falling effect, remembering for the writer what ends each move (its sweep's blocker, R9).

    ``blocker_at[i]`` is the blocker of the move logged as event i: the one
    maxfall named for that triangle and direction just before the move.
    """

    def __init__(self, max_moves: int = MAX_MOVES) -> None:
        super().__init__(max_moves)
        self.blocker_at: dict[int, int] = {}
        self._last: dict[tuple[int, int], int] = {}

    def maxfall(self, t, d):
        drop2, blocker = super().maxfall(t, d)
        self._last[(t.id, d)] = blocker
        return drop2, blocker

    def move(self, t, d, drop2, trace=None):
        if self.events is not None:
            self.blocker_at[len(self.events)] = self._last[(t.id, d)]
        super().move(t, d, drop2, trace)


class Rule(Observed):
    """R8-R11 written out plainly (the tests' own kinematic rule and step), with hooks a mutant of R8-R11 overrides.

    Unmutated, its decisions and draws are the library's: a test keeps it
    equal to every golden set.
    """

    def go(self, t, d, drop2, blocker) -> None:
        self.move(t, d, drop2)

    def sides(self, t) -> tuple[int, int]:
        """R8 step 3: draw u, first = L if u < 0.5 else R."""
        u = self.stream.uniform("diagonal", t.id)
        return (L, R) if u < 0.5 else (R, L)

    def diagonal(self, t) -> tuple[int, int, int, int] | None:
        """Step 3 (and 4's 'neither moved'): None when a diagonal moved T, else the blockers (first, c1, other, c2)."""
        first, other = self.sides(t)
        drop2, c1 = self.maxfall(t, first)
        if drop2:
            self.stream.note(first)
            self.go(t, first, drop2, c1)
            return None
        drop2, c2 = self.maxfall(t, other)
        if drop2:
            self.stream.note(other)
            self.go(t, other, drop2, c2)
            return None
        self.stream.note(None)
        return first, c1, other, c2

    def apply_rule(self, t, trace=None, known=None):
        moves = 0
        while True:
            drop2, cd = self.maxfall(t, D)
            if drop2:
                self.go(t, D, drop2, cd)
                cd = self.maxfall(t, D)[1]
            if t.s[2] == 0:
                cons = (FLOOR, FLOOR, FLOOR)
                break
            stuck = self.diagonal(t)
            if stuck is not None:
                first, c1, _other, c2 = stuck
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

    def vacates_first(self) -> bool:
        return True

    def step(self, t, trace=None, after=None):
        st = self.state
        cons = self.blocked(t)
        if cons is None:
            if self.vacates_first():
                st.vacate(t.id)
            cons = self.apply_rule(t)
        st.record(t, cons)
        self.events.append(("rest", t.id, cons))
        return cons


# ============================================================== the catalogue
@dataclass(frozen=True)
class Mutant:
    """One engine-author mistake: the rule it breaks, what the author did, and the pieces of the engine that do it."""

    name: str
    rule: str
    mistake: str
    kernel: type[ExactKernel] | None = None
    state: type[Recording] = Recording
    falling: type[Observed] = Observed
    removal: type[Removal] = Removal
    replenishment: type[Replenishment] = Replenishment
    fracture: type[Fracture] = Fracture
    eps: Fraction = Fraction(1)
    stream: Callable[[Golden], Stream] | None = None
    patches: tuple[tuple[object, str, object], ...] = ()
    #: "compression": the mistake is in a part of the engine only compression runs (splits, contacts, the Weibull
    #: law, the ramp), so its initialisation is the faithful one and its run starts from the golden set's state after
    #: the last iteration, the records before it being the golden set's (work shared by every such mutant);
    #: "initialisation": only the initialisation runs it (removal, fresh rows), so a run that is still the golden
    #: set's at the end of the last iteration is the golden set's to the end
    phase: str = "run"


# ------------------------------------------------------------ R14: the stream
_MULT = 0x2360ED051FC65DA44385DF649FCCF645
_M128 = (1 << 128) - 1


def _pcg(state: int, inc: int, n: int, output_first: bool = False) -> list[int]:
    """n draws b of PCG64 (XSL-RR) in plain integers; *output_first*: the output of the state before the step."""
    out = []
    for _ in range(n):
        if not output_first:
            state = (state * _MULT + inc) & _M128
        hi, lo = state >> 64, state & ((1 << 64) - 1)
        x, rot = hi ^ lo, hi >> 58
        out.append((((x >> rot) | (x << (64 - rot))) & ((1 << 64) - 1)) >> 11)
        if output_first:
            state = (state * _MULT + inc) & _M128
    return out


def _own_pcg(output_first: bool = False, double_inc: bool = False) -> Callable[[Golden], Stream]:
    def make(g: Golden) -> Stream:
        p = g.manifest["pcg64"]
        if p["state"] is None:  # a scripted set: the engine reads the tape, whatever its own generator does
            return _tape_stream(g)
        inc = int(p["inc"])
        if double_inc:
            inc = (2 * inc + 1) & _M128  # the PCG paper's seeding of a stream number, applied to numpy's increment
        return ReplayStream(_pcg(int(p["state"]), inc, len(g.draws) + 4096, output_first), tape=True)

    return make


def _tape_stream(g: Golden) -> Stream:
    # the golden set's draws, then any numbers: a candidate that parts may ask for more than the tape holds
    return ReplayStream(g.draws.bits() + _pcg(1, 1, 4096), tape=True)


# ------------------------------------------------------------ R3, R7, R9: the sweeps
class NoImageSweeps(ExactKernel):
    """Falls ignore the images across the seam (only ox = 0 candidates)."""

    def candidates(self, state, t, pairs):
        # the protocol's candidates() leaves t out itself (the pairs may hold it)
        return [(b, ox) for b, ox in pairs if ox == 0 and b is not t]


class TouchingBlocks(ExactKernel):
    """A triangle touching another (distance 0) is taken as blocked in every direction."""

    def first_contact(self, state, t, d, cands):
        touching = [b.id for b, ox in cands if in_contact(t.c, b.c, ox, 1, 0, t.s, b.s)]  # distance 0
        if touching:
            return 0, min(touching)
        return super().first_contact(state, t, d, cands)


class ShortFallBlocked(ExactKernel):
    """A fall of at most 1/8 onto another triangle counts as blocked (a float engine's epsilon, too large)."""

    def first_contact(self, state, t, d, cands):
        drop2, blocker = super().first_contact(state, t, d, cands)
        if drop2 is not None and 0 < drop2 <= state.one // 4:
            return 0, blocker
        return drop2, blocker


class LargestBlocker(ExactKernel):
    """R9 records the largest id among the triangles that stop a fall, not the smallest."""

    def first_contact(self, state, t, d, cands):
        drop2, blocker = super().first_contact(state, t, d, cands)
        if drop2 is None:
            return drop2, blocker
        return drop2, max(i for i, _ in self.contacts_at(state, t, d, cands, drop2))


# ------------------------------------------------------------ R2, R4: splits and coordinates
def _float64(v: int, one: int) -> int:
    return int(Fraction(float(Fraction(v, one))) * one)


class Float64Midpoints(ExactKernel):
    """The children's coordinates (M = (Q + R) / 2 among them) rounded to float64."""

    def split(self, state, c):
        kids = super().split(state, c)
        return tuple(tuple(_float64(v, state.one) for v in k) for k in kids)


class SwappedChildren(ExactKernel):
    """R4's children swapped: B = (M, R, P) takes the first id, A the second."""

    def split(self, state, c):
        a, b = super().split(state, c)
        return b, a


class Float64AfterFall(Recording):
    """Coordinates rounded to float64 after every move."""

    def shift(self, t, dx, dy):
        wrapped = State.move(self, t, dx, dy)
        self.replace(t, tuple(_float64(v, self.one) for v in t.c))
        return wrapped


class ChildrenBFirst(Recording):
    """A split's children listed on the unstable list B first (R4: A then B)."""

    def divide(self, tid, enqueue):
        if not enqueue:
            return State.split(self, tid, enqueue)
        self.vacate(tid)
        a, b = State.split(self, tid, enqueue=False)
        self.push(b.id)
        self.push(a.id)
        return a, b


class SettleEachSplit(Recording):
    """The unstable list settled after each split, not once after all the splits of the pass (R17)."""


# ------------------------------------------------------------ R10, R11: the unstable list
class DescendingVacate(Recording):
    """R10's vacated triangles appended in descending id order."""

    def vacate(self, tid):
        deps = self.dependents.get(tid)
        for d in sorted(deps or (), reverse=True):
            if d not in self.queued:
                self.queued.add(d)
                self.unstable.append(d)


class DuplicateVacate(Recording):
    """R10 appends a vacated triangle even when it is already on the unstable list."""

    def vacate(self, tid):
        for d in sorted(self.dependents.get(tid) or ()):
            self.queued.add(d)
            self.unstable.append(d)


class LastInFirstOut(Recording):
    """The unstable list as a stack (R11: first in, first out)."""

    def pop(self):
        tid = self.unstable.pop()
        self.queued.discard(tid)
        return tid


class NoVacateBeforeRule(Rule):
    """R11: a triangle about to apply the rule is not vacated first."""

    def vacates_first(self):
        return False


class EverythingUnstableAtStart(Observed):
    """At the start every triangle goes on the unstable list, the blocked ones too (R11, R12: they are recorded)."""

    def record_all(self):
        for t in list(self.state):
            if t.cons is None:
                self.state.push(t.id)


# ------------------------------------------------------------ R8: the kinematic rule
class RightBeforeLeft(Rule):
    """R8 step 3 with the sides the other way round: R first when u < 0.5."""

    def sides(self, t):
        u = self.stream.uniform("diagonal", t.id)
        return (R, L) if u < 0.5 else (L, R)


class DrawOnlyWhenBothFree(Rule):
    """u is drawn only when both diagonals are free; with one free it is taken without a draw."""

    def diagonal(self, t):
        dl, cl = self.maxfall(t, L)
        dr, cr = self.maxfall(t, R)
        if dl and dr:
            return super().diagonal(t)
        if dl or dr:
            d, drop2, c = (L, dl, cl) if dl else (R, dr, cr)
            self.go(t, d, drop2, c)
            return None
        return L, cl, R, cr


class NoSecondDiagonal(Rule):
    """R8 step 3 stops when the first diagonal is blocked, without trying the other."""

    def diagonal(self, t):
        first, other = self.sides(t)
        drop2, c1 = self.maxfall(t, first)
        if drop2:
            self.stream.note(first)
            self.go(t, first, drop2, c1)
            return None
        self.stream.note(None)
        return first, c1, other, self.maxfall(t, other)[1]


class DrawOnTheFloor(Rule):
    """R8 step 2 skipped: a triangle on the floor after its fall still draws its u (and stops)."""

    def apply_rule(self, t, trace=None, known=None):
        drop2, cd = self.maxfall(t, D)
        if drop2:
            self.go(t, D, drop2, cd)
        if t.s[2] == 0:
            self.stream.uniform("diagonal", t.id)
            self.stream.note(None)
            self.state.reindex(t)
            return FLOOR, FLOOR, FLOOR
        return super().apply_rule(t, trace, known)


class DiagonalFirst(Rule):
    """The diagonals tried before the fall straight down (R8: D first)."""

    def apply_rule(self, t, trace=None, known=None):
        moves = 0
        while t.s[2] > 0 and moves <= self.max_moves:
            moves += 1
            stuck = self.diagonal(t)
            if stuck is None:
                continue
            drop2, cd = self.maxfall(t, D)
            if drop2:
                self.go(t, D, drop2, cd)
                continue
            first, c1, _other, c2 = stuck
            self.state.reindex(t)
            return (cd, c1, c2) if first == L else (cd, c2, c1)
        self.state.reindex(t)
        return FLOOR, FLOOR, FLOOR


class OneRound(Rule):
    """R8 step 4 read as 'stop': after a diagonal move the triangle does not go back to step 1."""

    def apply_rule(self, t, trace=None, known=None):
        drop2, cd = self.maxfall(t, D)
        if drop2:
            self.go(t, D, drop2, cd)
        if t.s[2] == 0:
            self.state.reindex(t)
            return FLOOR, FLOOR, FLOOR
        stuck = self.diagonal(t)
        self.state.reindex(t)
        if stuck is not None:
            first, c1, _other, c2 = stuck
            cd = self.maxfall(t, D)[1]
            return (cd, c1, c2) if first == L else (cd, c2, c1)
        if t.s[2] == 0:
            return FLOOR, FLOOR, FLOOR
        return self.maxfall(t, D)[1], self.maxfall(t, L)[1], self.maxfall(t, R)[1]


# ------------------------------------------------------------ R12: removal and replenishment
class FloatFloorRemoval(Removal):
    """k = floor(u * n) computed in float64 (R12: exactly, as (b n) >> 53)."""

    def apply(self):
        st = self.state
        n = len(st)
        if n == 0:
            return None
        u = self.stream.uniform("remove", n)
        tid = st.nth_id(int(u * n))
        return self._remove(tid)

    def _remove(self, tid):
        self.stream.note(tid)
        self.state.vacate(tid)
        self.state.remove(tid)
        self.removed += 1
        self.events.append(("remove", tid))
        return tid


class RemoveById(FloatFloorRemoval):
    """The triangle removed is the one whose id is k (or the next id up), not the k-th of the ascending ids."""

    def apply(self):
        st = self.state
        n = len(st)
        if n == 0:
            return None
        k = (self.stream.bits("remove", n) * n) >> 53
        ids = st.ids()
        return self._remove(next((i for i in ids if i >= k), ids[-1]))


class NoVacateOnRemoval(FloatFloorRemoval):
    """The removed triangle is not vacated (R10): what rested on it stays where it was."""

    def apply(self):
        st = self.state
        n = len(st)
        if n == 0:
            return None
        tid = st.nth_id((self.stream.bits("remove", n) * n) >> 53)
        self.stream.note(tid)
        st.remove(tid)
        self.removed += 1
        self.events.append(("remove", tid))
        return tid


class StrictReplenishment(Replenishment):
    """Fresh rows while the top is below H - 1 (R12: at most H - 1)."""

    def apply(self):
        st = self.state
        added = 0
        while st.top() < (st.H - 1) * st.one and added <= st.H:
            self._row()
            added += 1
        return added

    def _row(self):
        st = self.state
        ids = st.add_row(st.H - 1, self.pattern)
        for tid in ids:
            st.push(tid)
        self.events.append(("add", ids))
        self.sim.settle(strict=False)
        self.rows += 1


class OneRowPerIteration(StrictReplenishment):
    """At most one fresh row per iteration (R12: rows until the top passes H - 1)."""

    def apply(self):
        if not self.state.reaches_above((self.state.H - 1) * self.state.one):
            self._row()
            return 1
        return 0


class UpperFirstRows(Recording):
    """A fresh row's squares split upper half first (R5: lower, then upper)."""

    def add_row(self, j, pattern):
        from triclast.state import square_halves

        ids = []
        for i in range(self.W):
            lower, upper = square_halves(i, j, pattern, self.one)
            ids += [self.add(upper, 0).id, self.add(lower, 0).id]
        return ids


# ------------------------------------------------------------ R15: the coordination number
class _Contacts(ExactKernel):
    def generation(self, r: int, br: int) -> int:
        """The generation whose size sets the tolerance of a pair (R15: the smaller size, the larger r)."""
        return r if r > br else br

    def touching(self, state, t, pairs, eps):
        bounds = self.tolerance(eps).bounds
        out = []
        for b, ox in pairs:
            if self.keep(state, t, b, ox, eps):
                lhs, rhs = bounds(self.generation(t.r, b.r), state.scale)
                if in_contact(t.c, b.c, ox, lhs, rhs, t.s, b.s):
                    out.append(b.id)
        return out

    def keep(self, state, t, b, ox, eps) -> bool:
        return True


class LargerSizeTolerance(_Contacts):
    """R15's tolerance taken from the larger of the two sizes (eps * max(d) instead of min(d))."""

    def generation(self, r, br):
        return r if r < br else br

    def reach(self, state, r, eps):
        # a small triangle's partner may be a large one: the search box of the largest size (generation 0)
        return super().reach(state, 0, eps)


class LegNotSquared(_Contacts):
    """R15's tolerance eps * d**2 (d**2 = 2**-r taken for the leg d itself)."""

    def generation(self, r, br):
        return 2 * (r if r > br else br)


class NoImageContacts(_Contacts):
    """Contacts across the seam not counted (only ox = 0)."""

    def keep(self, state, t, b, ox, eps):
        return ox == 0


class EdgeContactsOnly(_Contacts):
    """Only edge-edge contacts counted (R15: edge-corner and corner-corner too)."""

    def keep(self, state, t, b, ox, eps):
        return contact_kind(t.c, b.c, ox, t.r, b.r, state.scale, eps) == "edge-edge"


class FloorCounts(Fracture):
    """The floor counted as a contact of the triangles on it (R15: it does not count)."""

    def update_coordination(self):
        coord = super().update_coordination()
        tris = self.state.tris
        for tid in coord:
            if tris[tid].s[2] == 0:
                coord[tid] += 1
        return coord


# ------------------------------------------------------------ R16, R17, R18: the formulas
def _pf_ceff_from_two(s, c, r, m, a, s0=1.0):
    ce = c if c >= 2 else 10
    x = math.ldexp((s / s0) ** m / (ce - 2) ** a, -r) if ce > 2 else math.inf
    return -math.expm1(-x)


def _s_ceff_from_two(u, c, r, m, a, s0=1.0):
    ce = c if c >= 2 else 10
    try:
        return s0 * ((ce - 2) ** a * math.ldexp(-math.log1p(-u), r)) ** (1 / m)
    except OverflowError:
        return math.inf


def _pf_size_not_squared(s, c, r, m, a, s0=1.0):
    ce = c if c >= 3 else 10
    return -math.expm1(-((s / s0) ** m / (ce - 2) ** a * 2.0 ** (-r / 2)))


def _s_size_not_squared(u, c, r, m, a, s0=1.0):
    ce = c if c >= 3 else 10
    try:
        return s0 * ((ce - 2) ** a * -math.log1p(-u) * 2.0 ** (r / 2)) ** (1 / m)
    except OverflowError:
        return math.inf


def _descending_splits(*args, **kw):
    stress, ids = weibull_module.decide(*args, **kw)
    return stress, sorted(ids, reverse=True)


class LimitCompletes(Ramp):
    """R18's test as 50 B <= n: a pass at exactly 2 % completes the level."""

    def end_pass(self, stress, n, generations, triangles, first=False, measure=None):
        at_limit = 50 * len(generations) == n
        summary, point = super().end_pass(stress, n + at_limit, generations, triangles, first, measure)
        summary["n"] = n
        return summary, point


class ChildGeneration(Ramp):
    """by_generation counts the fractures of a level by the children's generation (r + 1), not the broken triangle's."""

    def end_pass(self, stress, n, generations, triangles, first=False, measure=None):
        summary, point = super().end_pass(stress, n, generations, triangles, first, measure)
        if point is not None:
            point["by_generation"] = {r + 1: k for r, k in point["by_generation"].items()}
        return summary, point


class StressAfterIncrease(Ramp):
    """A level's point records the stress already multiplied by 1.01 (the next level's)."""

    def end_pass(self, stress, n, generations, triangles, first=False, measure=None):
        summary, point = super().end_pass(stress, n, generations, triangles, first, measure)
        if point is not None:
            point["stress"] = self.stress
        return summary, point


class TenPercentRamp(Ramp):
    """The stress multiplied by 1.1 after a level (R18: by 1.01)."""

    def end_pass(self, stress, n, generations, triangles, first=False, measure=None):
        summary, point = super().end_pass(stress, n, generations, triangles, first, measure)
        if point is not None:
            self.stress = stress * 1.1
        return summary, point


def _ramp(cls: type[Ramp]) -> tuple[tuple[object, str, object], ...]:
    return ((fracture_module, "Ramp", cls),)


FAITHFUL = Mutant("faithful", "-", "none: the tests' own engine, which every set must find in agreement")

_C = "compression"
_I = "initialisation"
_CEFF = ((weibull_module, "failure_probability", _pf_ceff_from_two), (weibull_module, "first_stress", _s_ceff_from_two))
_SIZE = ((weibull_module, "failure_probability", _pf_size_not_squared), (weibull_module, "first_stress", _s_size_not_squared))

MUTANTS: tuple[Mutant, ...] = (
    Mutant("R2-float64-after-fall", "R2", "coordinates rounded to float64 after every move", state=Float64AfterFall),
    Mutant("R3-no-images-in-falls", "R3", "falls ignore the images across the seam", kernel=NoImageSweeps),
    Mutant("R4-children-swapped", "R4", "B takes the first id and A the second", kernel=SwappedChildren, phase=_C),
    Mutant("R4-midpoint-float64", "R4", "the children's coordinates rounded to float64", kernel=Float64Midpoints, phase=_C),
    Mutant("R4-children-queued-B-first", "R4", "the children go on the unstable list B first", state=ChildrenBFirst, phase=_C),
    Mutant("R5-fresh-row-upper-first", "R5", "a fresh row's squares split upper half first", state=UpperFirstRows, phase=_I),
    Mutant("R7-touching-blocks", "R7", "a triangle touching another is taken as blocked", kernel=TouchingBlocks),
    Mutant("R7-short-fall-blocked", "R7", "a fall of at most 1/8 onto a triangle is taken as blocked", kernel=ShortFallBlocked),
    Mutant("R8-right-before-left", "R8", "R is tried first when u < 0.5", falling=RightBeforeLeft),
    Mutant("R8-draw-only-if-both-free", "R8", "u is drawn only when both diagonals are free", falling=DrawOnlyWhenBothFree),
    Mutant("R8-no-second-diagonal", "R8", "the other diagonal is not tried when the first is blocked", falling=NoSecondDiagonal),
    Mutant("R8-draw-on-the-floor", "R8", "a triangle on the floor after its fall still draws u", falling=DrawOnTheFloor),
    Mutant("R8-diagonal-before-down", "R8", "the diagonals are tried before the fall straight down", falling=DiagonalFirst),
    Mutant("R8-one-round", "R8", "after a diagonal move the triangle stops instead of falling again", falling=OneRound),
    Mutant("R9-largest-blocker", "R9", "the largest id among the blockers is recorded", kernel=LargestBlocker),
    Mutant("R10-descending-vacate", "R10", "vacated triangles are appended in descending id", state=DescendingVacate),
    Mutant("R10-duplicates-listed", "R10", "a vacated triangle is appended again when already listed", state=DuplicateVacate),
    Mutant("R10-no-vacate-before-rule", "R10", "a triangle is not vacated before it applies the rule", falling=NoVacateBeforeRule),
    Mutant("R11-last-in-first-out", "R11", "the unstable list is a stack", state=LastInFirstOut),
    Mutant("R11-blocked-listed-at-start", "R11", "at the start the blocked triangles go on the unstable list too",
           falling=EverythingUnstableAtStart),
    Mutant("R12-float-floor", "R12", "k = floor(u * n) in float64", removal=FloatFloorRemoval, phase=_I),
    Mutant("R12-remove-by-id", "R12", "the triangle whose id is k is removed, not the k-th", removal=RemoveById, phase=_I),
    Mutant("R12-no-vacate-on-removal", "R12", "a removed triangle is not vacated", removal=NoVacateOnRemoval, phase=_I),
    Mutant("R12-replenish-strict", "R12", "fresh rows while the top is below H - 1, not at most H - 1",
           replenishment=StrictReplenishment, phase=_I),
    Mutant("R12-one-row-per-iteration", "R12", "at most one fresh row an iteration", replenishment=OneRowPerIteration,
           phase=_I),
    Mutant("R14-output-before-step", "R14", "PCG64's output taken from the state before the step",
           stream=_own_pcg(output_first=True)),
    Mutant("R14-increment-doubled", "R14", "golden.json's inc used as a stream number (2 inc + 1)",
           stream=_own_pcg(double_inc=True)),
    Mutant("R15-tolerance-tenfold", "R15", "the contact tolerance 1e-5 instead of 1e-6", eps=Fraction(10), phase=_C),
    Mutant("R15-larger-size", "R15", "the tolerance scaled by the larger size, not the smaller", kernel=LargerSizeTolerance,
           phase=_C),
    Mutant("R15-leg-not-squared", "R15", "the tolerance eps * d**2 instead of eps * d", kernel=LegNotSquared, phase=_C),
    Mutant("R15-no-images", "R15", "contacts across the seam not counted", kernel=NoImageContacts, phase=_C),
    Mutant("R15-edges-only", "R15", "only edge-edge contacts counted", kernel=EdgeContactsOnly, phase=_C),
    Mutant("R15-floor-counts", "R15", "the floor counted as a contact", fracture=FloorCounts, phase=_C),
    Mutant("R16-ceff-from-two", "R16", "C_eff = C already for C = 2 (R16: for C >= 3)", patches=_CEFF, phase=_C),
    Mutant("R16-size-not-squared", "R16", "(d/d0) in the Weibull law instead of (d/d0)**2", patches=_SIZE, phase=_C),
    Mutant("R17-descending-splits", "R17", "the fractured triangles split in descending id",
           patches=((fracture_module, "decide", _descending_splits),), phase=_C),
    Mutant("R17-settle-each-split", "R17", "the sample settles after each split, not once after the pass's splits",
           state=SettleEachSplit, phase=_C),
    Mutant("R18-limit-completes", "R18", "a level completes when 50 B <= n (R18: 50 B < n)", patches=_ramp(LimitCompletes),
           phase=_C),
    Mutant("R18-children-generation", "R18", "by_generation by the children's generation", patches=_ramp(ChildGeneration),
           phase=_C),
    Mutant("R18-stress-after-increase", "R18", "a level's point records the next level's stress",
           patches=_ramp(StressAfterIncrease), phase=_C),
    Mutant("R18-ten-percent-ramp", "R18", "the stress multiplied by 1.1 after a level", patches=_ramp(TenPercentRamp), phase=_C),
)


# ============================================================== running a mutant and writing its candidate
class _Parted(Exception):
    """Raised at the end of an iteration or pass once the run has parted from the golden set."""


class _Tripwire(Reporter):
    """Stops the run at the end of the first iteration or pass after a record that differs from the golden set's."""

    def __init__(self, g: Golden, writer: _Writer) -> None:
        self.g = g
        self.writer = writer
        self.keys = _draw_keys(g)
        self.seen = (0, 0)

    def _check(self, sim: Simulation) -> None:
        # Stopping is safe once the prefix already shows the first divergence as triclast check will place it:
        # a differing draw, or a differing event when every kind golden logged up to it is among the kinds the
        # candidate has logged so far (the checker compares the kinds a candidate logs; kinds only get added)
        events, draws = self.writer.records(sim)
        ge, gd = self.g.events, self.g.draws.rows
        de, dd = self.seen
        if len(draws) > len(gd) or any(_differ(draws[j], gd[j], self.keys) for j in range(dd, len(draws))):
            raise _Parted
        for i in range(de, len(events)):
            if i >= len(ge) or events[i] != ge[i]:
                kinds = {e["k"] for e in events}
                if {e["k"] for e in ge[: i + 1]} <= kinds:
                    raise _Parted
                return  # not yet: keep running, and look at this event again next time
            de = i + 1
        self.seen = (de, len(draws))

    def on_iteration(self, sim):
        self._check(sim)

    def on_pass(self, sim, summary):
        self._check(sim)


class _Writer:
    """The records of a mutant's run as its candidate files give them (encoded once, as the run goes).

    A run started from a golden state (a compression-phase mutant) begins
    with the golden set's own records before it (*events*, *draws*): its
    event and draw numbers continue from there.
    """

    def __init__(self, st: Recording, falling: Observed | None, events: Sequence[dict] = (), draws: Sequence[dict] = ()) -> None:
        self.st = st
        self.falling = falling
        self.events: list[dict] = list(events)
        self.draws: list[dict] = list(draws)
        self.e0, self.d0 = len(self.events), len(self.draws)

    def _rows(self, sim: Simulation, a: int, b: int) -> list[dict]:
        rows = tape_rows(sim.stream.tape[a:b], [e + self.e0 for e in sim.draw_events[a:b]])
        return rows

    def records(self, sim: Simulation) -> tuple[list[dict], list[dict]]:
        log = sim.events
        for i in range(len(self.events) - self.e0, len(log)):
            ev = dict(encode_event(log[i]))
            if ev["k"] == "move":
                if self.falling is not None and i in self.falling.blocker_at:
                    ev["blocker"] = self.falling.blocker_at[i]
                ev["p"] = self.st.p_at[i]
            elif ev["k"] == "split":
                ev["vertices"] = self.st.kids[ev["id"]]
            self.events.append(ev)
        tape = sim.stream.tape
        done = len(self.draws) - self.d0
        # the last draw's decision may not be noted yet: encode it when the next draw or event comes
        upto = len(tape) if len(tape) and len(tape[-1]) > 4 else len(tape) - 1
        if upto > done:
            self.draws += self._rows(sim, done, upto)
        return self.events, self.draws

    def flush(self, sim: Simulation) -> tuple[list[dict], list[dict]]:
        self.records(sim)
        done = len(self.draws) - self.d0
        if done < len(sim.stream.tape):
            self.draws += self._rows(sim, done, len(sim.stream.tape))
        return self.events, self.draws


@contextlib.contextmanager
def _patched(patches: Sequence[tuple[object, str, object]]) -> Iterator[None]:
    with contextlib.ExitStack() as stack:
        for obj, name, value in patches:
            stack.enter_context(mock.patch.object(obj, name, value))
        yield


#: the exact start states of the golden sets, and their states after the last iteration, by (path, resumed)
_BASES: dict[tuple[Path, bool], State] = {}


def _resumes(mutant: Mutant, g: Golden) -> bool:
    """Whether the mutant's run starts from the golden state after the last iteration (see Mutant.phase)."""
    return mutant.phase == "compression" and g.scene.iterations > 0 and mutant.stream is None


def build(mutant: Mutant, g: Golden) -> tuple[Simulation, _Writer]:
    """The mutant's simulation of the golden set's scene, on the golden set's stream (or the mutant's own)."""
    from triclast.golden.format import step_label
    from triclast.io import state_from_dict

    sc: Scene = g.scene
    kernel = mutant.kernel() if mutant.kernel else None
    snap = g.snapshots[step_label("i", sc.iterations)] if _resumes(mutant, g) else None
    key = (g.path, snap is not None)
    base = _BASES.get(key)
    if base is None:
        # the scene's start, or the golden state after the last iteration: built once for every mutant
        base = _BASES[key] = sc.build_state() if snap is None else state_from_dict(snap.data, where="snapshot", validate=False)
    st = mutant.state.of(base, kernel)
    effects = []
    falling = None
    for name in sc.effect_names:
        if name == "removal":
            effects.append(mutant.removal())
        elif name == "falling":
            falling = mutant.falling()
            effects.append(falling)
        elif name == "replenishment":
            effects.append(mutant.replenishment(sc.pattern))
        elif name == "fracture":
            kw = dict(sc.fracture_parameters())
            kw["eps"] = Fraction(kw["eps"]) * mutant.eps
            effects.append(mutant.fracture(**kw))
    drawn = snap.draws if snap is not None else 0
    if mutant.stream is not None:
        stream = mutant.stream(g)
    elif g.manifest["pcg64"]["state"] is None:
        stream = _tape_stream(g)
        stream.drawn = drawn
    else:
        stream = Stream(state=g.pcg64, drawn=drawn, tape=True)
    if snap is None:
        writer = _Writer(st, falling)
    else:
        writer = _Writer(st, falling, g.events[: snap.event], g.draws.rows[: snap.draws])
    sim = Simulation(st, stream=stream, effects=effects, events=True, tape=True, reporters=[_Tripwire(g, writer)])
    if snap is not None:
        sim.resume(iteration=sc.iterations)
    st.log = sim.events
    if mutant.state is SettleEachSplit:
        st.after_split = lambda: sim.settle(strict=False)
    return sim, writer


_LINE = json.JSONEncoder(separators=(",", ":"))


def _still_golden(g: Golden, events: list[dict], draws: list[dict]) -> bool:
    """Whether records that end with the last iteration are exactly the golden set's up to there."""
    from triclast.golden.format import step_label

    snap = g.snapshots[step_label("i", g.scene.iterations)]
    return events == g.events[: snap.event] and draws == g.draws.rows[: snap.draws]


def _golden_files(g: Golden, out: Path) -> Path:
    """The candidate files of a run that is the golden set's: its event log, tape and final state."""
    out.mkdir(parents=True)
    for rel in ("events.jsonl", "tape.jsonl", "state.json"):
        (out / rel).write_text((g.path / rel).read_text())
    return out


def _jsonl(path: Path) -> list[dict] | None:
    return json.loads("[" + ",".join(path.read_text().splitlines()) + "]") if path.exists() else None


def candidate(mutant: Mutant, g: Golden, out: Path) -> tuple[Path, str, bool]:
    """Run *mutant* on the golden set *g*'s scene and stream and write its candidate folder *out*.

    Returns (*out*, the exception that ended the run or "", whether its
    files are the golden set's own).  The folder holds events.jsonl and
    tape.jsonl when the run logged any, and state.json when it finished.
    A run whose every record and final state are the golden set's has the
    golden set's files, copied rather than encoded again.
    """
    crash = ""
    with _patched(mutant.patches):
        sim, writer = build(mutant, g)
        finished = False
        try:
            if not _resumes(mutant, g):
                sim.initialise(g.scene.iterations)
            if mutant.phase == "initialisation" and _still_golden(g, *writer.flush(sim)):
                return _golden_files(g, out), "", True
            fr = sim.effect("fracture")
            if fr is not None and fr.has_stop_rule():
                sim.compress()
            finished = True
        except _Parted:
            pass
        except Exception as exc:  # a mutation may crash the engine anywhere: its files end there
            crash = f"{type(exc).__name__}: {exc}"
        events, draws = writer.flush(sim)
    if finished and events == g.events and draws == g.draws.rows:
        stream = sim.stream if sim.stream.initial_state is not None else None
        if dumps(state_to_dict(sim.state.exact(), stream)) == (g.path / "state.json").read_text():
            return _golden_files(g, out), crash, True
    out.mkdir(parents=True)
    line = _LINE.encode  # one encoder for every line: dumps_line's format (golden.format), made once
    if events:
        (out / "events.jsonl").write_text("".join(line(e) + "\n" for e in events))
    if draws:
        (out / "tape.jsonl").write_text("".join(line(r) + "\n" for r in draws))
    if finished:
        stream = sim.stream if sim.stream.initial_state is not None else None
        (out / "state.json").write_text(dumps(state_to_dict(sim.state.exact(), stream)))
    return out, crash, False


# ============================================================== the true first divergence
def _draw_keys(g: Golden) -> tuple[str, ...]:
    return DRAW_KEYS_COMPARED + (("load",) if any("load" in r for r in g.draws.rows) else ())


def _differ(c: dict, g: dict, keys: Sequence[str]) -> bool:
    if c == g:  # the usual case, at C speed
        return False
    return any(c.get(k) != g.get(k) for k in keys if k in c or k in g)


def first_divergence(g: Golden, events: Sequence[dict] | None, draws: Sequence[dict] | None,
                     final: dict | None = None) -> tuple[str, int, int | None] | None:
    """(file, golden event, entry) of the earliest record where the candidate's files differ from the golden set's.

    Plain comparison of what the candidate gives (None: a file it does not
    give): the tape draw by draw (the keys ``triclast check`` compares); the
    event log entry by entry against golden's events of the kinds the
    candidate logs (every key), as docs/checking-an-engine.md says the
    checker compares them; the final state *final* (its canonical hash and
    the bookkeeping both give: next id, constraints, unstable list, draws
    taken).  A file
    that ends before the golden set's differs where it ends.  A draw belongs
    to the golden event it was taken before; at one golden event the draw
    comes first.  None when they agree.
    """
    keys = _draw_keys(g)
    grows, gev = g.draws.rows, g.events
    found: list[tuple[int, int, int, str]] = []
    for j in range(max(len(draws), len(grows)) if draws is not None else 0):
        if j >= len(grows):
            found.append((len(gev), 1, j, "tape"))
        elif j >= len(draws) or _differ(draws[j], grows[j], keys):
            found.append((grows[j]["event"], 1, j, "tape"))
        else:
            continue
        break
    if events is not None:
        kinds = {e["k"] for e in events}
        gsel = [(i, e) for i, e in enumerate(gev) if e["k"] in kinds]
        for j in range(max(len(events), len(gsel))):
            if j >= len(gsel):
                found.append((len(gev), 2, j, "events"))
            elif j >= len(events) or events[j] != gsel[j][1]:
                found.append((gsel[j][0], 2, j, "events"))
            else:
                continue
            break
    if final is not None:
        gf = g.final.data
        books = [(k, final.get(k), gf.get(k)) for k in ("next_id", "constraints", "unstable") if k in final and k in gf]
        books.append(("drawn", (final.get("rng") or {}).get("drawn"), (gf.get("rng") or {}).get("drawn")))
        if final.get("sha256") != gf["sha256"] or any(a != b for k, a, b in books if a is not None and b is not None):
            found.append((len(gev), 4, -1, "final state"))
    if not found:
        return None
    event, _, index, where = min(found)
    return where, event, (None if where == "final state" else index)


# ============================================================== the kill matrix
@dataclass
class Cell:
    """One mutant on one set: the true first divergence (None: it ran as golden) and the checker's first."""

    truth: tuple[str, int, int | None] | None
    status: str
    first: tuple[str, int, int | None] | None
    what: str = ""
    #: the exception that ended the mutant's run early, if one did ("TypeError: ..."), else ""
    crash: str = ""
    #: the verdict's order hint (the same triangles in another order), "" when it gives none
    order: str = ""
    #: the verdict's hint (what else the divergence says), "" when it gives none
    hint: str = ""

    @property
    def caught(self) -> bool:
        return self.truth is not None and self.status == "diverge" and self.first == self.truth


@dataclass
class Matrix:
    sets: list[str]
    cells: dict[str, dict[str, Cell]] = field(default_factory=dict)


def kill_matrix(goldens: dict[str, Golden], root: Path, mutants: Sequence[Mutant] = (FAITHFUL, *MUTANTS)) -> Matrix:
    """Every mutant's candidate for every golden set, written under *root* and checked: the matrix of cells."""
    from triclast.golden import check

    m = Matrix(list(goldens))
    for mu in mutants:
        row = m.cells[mu.name] = {}
        for name, g in goldens.items():
            folder, crash, same = candidate(mu, g, root / mu.name / name)
            if same and mu is not FAITHFUL:  # the golden set's own files: the faithful engine's verdict, checked below
                row[name] = Cell(None, "agree", None, "", crash)
                continue
            if not any(folder.iterdir()):  # the engine crashed before it wrote anything: nothing to check
                row[name] = Cell(None, "nothing written", None, crash=crash)
                continue
            ev = _jsonl(folder / "events.jsonl")
            dr = _jsonl(folder / "tape.jsonl")
            final = json.loads((folder / "state.json").read_text()) if (folder / "state.json").exists() else None
            truth = first_divergence(g, ev, dr, final)
            rep = check.compare(g, check.load_candidate(folder))
            first = (rep.first.where, rep.first.event, rep.first.index) if rep.first else None
            row[name] = Cell(truth, rep.status, first, rep.first.what if rep.first else "", crash,
                             str(rep.first.context.get("order", "")) if rep.first else "",
                             str(rep.first.context.get("hint", "")) if rep.first else "")
    return m


def matrix_markdown(m: Matrix) -> str:
    """The kill matrix as docs/checking-an-engine.md shows it: sets numbered, one row per mutant."""
    head = "| mutant | rule broken | " + " | ".join(str(k + 1) for k in range(len(m.sets))) + " | sets |"
    rows = [head, "|---|---|" + "---|" * len(m.sets) + "---|"]
    catalogue = {mu.name: mu for mu in MUTANTS}
    for name, row in m.cells.items():
        if name not in catalogue:
            continue
        marks = ["x" if row[s].caught else "." for s in m.sets]
        rows.append(f"| `{name}` | {catalogue[name].mistake} | " + " | ".join(marks) + f" | {marks.count('x')} |")
    legend = ", ".join(f"{k + 1} `{s}`" for k, s in enumerate(m.sets))
    return ("\n".join(rows) + "\n\n" + f"Sets: {legend}.  x: `triclast check` reports the mutant's true first "
            "divergence as the first; .: the mutant's files equal the golden set's (the mistake never shows there).\n")


MARK_BEGIN = "<!-- kill matrix: generated by tests/mutants.py (tests/test_golden_mutants.py keeps it equal) -->\n"
MARK_END = "<!-- end of the kill matrix -->\n"


def _goldens(root: Path) -> dict[str, Golden]:
    from triclast import golden
    from triclast.golden import suite

    out = {}
    for name in suite.names():
        suite.generate(name, root / name)
        out[name] = golden.load(root / name)
    return out


def main(argv: Sequence[str]) -> int:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        m = kill_matrix(_goldens(Path(tmp) / "goldens"), Path(tmp) / "candidates")
    text = matrix_markdown(m)
    if "--docs" in argv:
        doc = Path(__file__).resolve().parents[1] / "docs" / "checking-an-engine.md"
        page = doc.read_text()
        a, b = page.index(MARK_BEGIN) + len(MARK_BEGIN), page.index(MARK_END)
        doc.write_text(page[:a] + text + page[b:])
    else:
        print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
