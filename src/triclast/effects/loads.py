"""Load paths (R21-R26): the macroscopic stress carried down through the structure, exactly.

The ``load-paths`` stress rule of the fracture effect
(:class:`~triclast.effects.fracture.Fracture`) replaces the fair share of
R16 (every triangle feels the macroscopic stress s) by a local stress: the
load s W enters at the top of the sample, each triangle exposed from above
taking the part over its exposed width (R24); every triangle passes what
it carries to what it rests on, in proportion to the x-extent of each
supporting contact (R22, R23), down to the floor; the local stress of a
triangle is its load over its width (R26).  Loads are exact rationals
(every extent is dyadic); only the local stress is rounded, once, to
float64.

:class:`LoadPaths` holds the support graph of a state and its loads.  It
asks the state's kernel two questions (:meth:`~triclast.kernel.protocol.Kernel.supports`:
what a triangle rests on and along how much x;
:meth:`~triclast.kernel.protocol.Kernel.above`: which of two triangles
lies above the other) and handles the floor itself.  The support graph is
kept up to date incrementally, like the contact graph of R15: only
triangles that moved, appeared or lost or gained a neighbour below are
asked again.

One update (:meth:`LoadPaths.update`)::

    supports of the triangles that changed (R22)     # the kernel's supports()
    shares q(T -> B) of every changed triangle       # R23
    exposed widths e_T: the upper envelope (R24)    # the kernel's above()
    lambda_T = e_T + sum q(S -> T) lambda_S          # R25, each triangle after all that rest on it
    factor f_T = lambda_T / width_T, float64 once   # R26

Examples
--------
In the solid array every triangle carries its own width: the local stress
is the macroscopic one everywhere.

>>> from triclast.state import State
>>> lp = LoadPaths(State.solid(3, 2))
>>> sorted(set(lp.update().values()))
[1.0]
>>> lp.load[7], lp.load[1], lp.to_floor
(Fraction(1, 1), Fraction(1, 1), Fraction(3, 1))

A block whose bottom edge rests on the apex of a small roof alone
passes it everything it carries (the floor is bare elsewhere):

>>> from triclast.scene import build_hand_made
>>> roof = (("1/2", "1/2"), (0, 0), (1, 0))
>>> block = ((1, "1/2"), (1, "3/2"), (0, "1/2"))
>>> lp = LoadPaths(build_hand_made(4, 2, [roof, block])); f = lp.update()
>>> lp.rests_on[1], lp.exposed, lp.load[0], f[0]
([(0, Fraction(0, 1))], {1: Fraction(1, 1)}, Fraction(1, 1), 1.0)
>>> lp.to_floor, lp.floor_exposed
(Fraction(1, 1), Fraction(3, 1))
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Callable
from fractions import Fraction
from typing import TYPE_CHECKING

from triclast.choices import FAIR_SHARE, LOAD_PATHS, STRESS_RULES
from triclast.errors import InvariantError, SceneError
from triclast.kernel.support import floor_extent
from triclast.kernel.triangle import area2
from triclast.state import FLOOR

if TYPE_CHECKING:
    from triclast.effects.coordination import Coordination
    from triclast.state import Pair, State, Tri

__all__ = ["LoadPaths", "STRESS_RULES", "FAIR_SHARE", "LOAD_PATHS", "validate_stress_rule"]


_ZERO = Fraction(0)
_ONE = Fraction(1)


def validate_stress_rule(rule: object, unit_weight: object = 0.0) -> tuple[str, float]:
    """(rule, unit weight) checked: a rule of :data:`STRESS_RULES`, a finite weight >= 0 (load paths only).

    Parameters
    ----------
    rule : object
        The stress rule of R21, ``"fair-share"`` or ``"load-paths"``.
    unit_weight : object
        The self-weight per unit area (a number >= 0; non-zero only with ``"load-paths"``).

    Returns
    -------
    (str, float)
        The rule and the weight as a float.

    Raises
    ------
    triclast.errors.SceneError
        An unknown rule, a weight that is no finite number >= 0, or a weight under the fair share.

    Examples
    --------
    >>> validate_stress_rule("load-paths", 0.5)
    ('load-paths', 0.5)
    >>> validate_stress_rule("fair", 0)
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: fracture.stress must be 'fair-share' or 'load-paths', got 'fair'
    """
    if rule not in STRESS_RULES:
        raise SceneError(f"fracture.stress must be {' or '.join(repr(r) for r in STRESS_RULES)}, got {rule!r}")
    if isinstance(unit_weight, bool) or not isinstance(unit_weight, (int, float, Fraction)):
        raise SceneError(f"fracture.unit_weight must be a number, got {unit_weight!r}")
    w = float(unit_weight)
    if not (math.isfinite(w) and w >= 0):
        raise SceneError(f"fracture.unit_weight must be finite and >= 0, got {unit_weight!r}")
    if w and rule != LOAD_PATHS:
        raise SceneError("fracture.unit_weight is the self-weight of the load paths: it needs fracture.stress = 'load-paths'")
    return str(rule), w


class LoadPaths:
    """The support graph of a state and the exact loads it carries (R22-R26).

    Parameters
    ----------
    state : State
        The state (its kernel answers every geometric question).
    unit_weight : float
        The self-weight per unit area gamma (stress units per d0; 0, the
        default, leaves weight out).  With gamma > 0 every triangle also
        carries its area and passes it on like the rest (R25).
    incremental : bool
        Ask the kernel again only about triangles that changed (the
        default); False asks about every triangle at every update (for
        checks and benchmarks).
    contacts : Coordination, optional
        The incremental contact graph of R15 of the same state (the
        fracture effect's, brought up to date at the start of each pass):
        every triangle a triangle rests on touches it, so its contacts are
        the candidates, and no R-tree query is needed.  Whenever the graph
        is not current (the state changed since its last update), and
        without it, the state's R-tree proposes them.

    Attributes
    ----------
    rests_on : dict id -> list of (id or FLOOR, Fraction)
        What each triangle rests on (R22), ascending, with the x-extent of
        each contact in d0 (summed over images; 0 for a corner contact).
    shares : dict id -> list of (id or FLOOR, Fraction)
        The fractions of its load each triangle passes on (R23), summing
        to 1; empty for a triangle that rests on nothing.
    exposed : dict id -> Fraction
        Exposed width (d0) of the triangles exposed from above (R24).
    floor_exposed : Fraction
        The width over which no triangle covers the floor.
    load : dict id -> Fraction
        lambda_T (d0): the load carried by each triangle per unit
        macroscopic stress, so that it carries ``s * load[T]`` (R25).
    weight_load : dict id -> Fraction or None
        mu_T (d0 squared): the self-weight carried per unit gamma (None
        when gamma = 0).
    to_floor, hanging : Fraction
        What the floor receives, and what triangles resting on nothing
        keep, per unit stress (d0); ``to_floor + hanging + floor_exposed``
        is W exactly.
    weight_to_floor, weight_hanging : Fraction
        The same for the weight (d0 squared; 0 when gamma = 0).
    factors : dict id -> float
        ``float(load[T] / width_T)`` (R26), correctly rounded.
    weight_terms : dict id -> float
        ``gamma * float(weight_load[T] / width_T)`` (R26; empty when gamma = 0).
    computed, saved : int
        Triangles whose supports were asked of the kernel, and those reused.
    recomputed : int
        Loads computed again, summed over the updates (an incremental
        update takes only the triangles below what changed: everything
        that rests, directly or not, on nothing that changed keeps its load).

    Examples
    --------
    >>> from triclast.state import State
    >>> lp = LoadPaths(State.solid(2, 1), unit_weight=0.5)
    >>> lp.update(), lp.to_floor, lp.weight_to_floor               # two unit squares on the floor
    ({1: 1.0, 3: 1.0, 0: 1.0, 2: 1.0}, Fraction(2, 1), Fraction(2, 1))
    """

    def __init__(self, state: State, unit_weight: float = 0.0, incremental: bool = True,
                 contacts: Coordination | None = None) -> None:
        self.state = state
        self.contacts = contacts
        self.unit_weight = float(unit_weight)
        self.incremental = bool(incremental)
        self.rests_on: dict[int, list[tuple[int, Fraction]]] = {}
        self.shares: dict[int, list[tuple[int, Fraction]]] = {}
        #: id (or FLOOR) -> the ids of the triangles that rest on it (R22): the reverse of ``rests_on``
        self.carried: dict[int, set[int]] = {}
        self.exposed: dict[int, Fraction] = {}
        self.floor_exposed = _ZERO
        self.load: dict[int, Fraction] = {}
        self.weight_load: dict[int, Fraction] | None = None
        self.factors: dict[int, float] = {}
        self.weight_terms: dict[int, float] = {}
        self.computed = 0
        self.saved = 0
        self.recomputed = 0
        self.updates = 0
        # ids added, removed or moved since the last update (None until the first: nothing accumulates before)
        self._changed: set[int] | None = None
        # triangles whose load may have changed since the last update (None: every one)
        self._seeds: set[int] | None = None
        # the triangles resting on nothing (they keep what reaches them)
        self._hangs: set[int] = set()

    def __repr__(self) -> str:
        return f"<LoadPaths {len(self.load)} triangles, to floor {float(self.to_floor):g}, updates {self.updates}>"

    # ------------------------------------------------------------------ update
    def update(self) -> dict[int, float]:
        """Bring supports, exposure and loads up to date with the state; returns the factors {id: f_T} (R26).

        Returns
        -------
        dict of int to float
            The stress factor of every triangle (``factors``).

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2); lp = LoadPaths(st)
        >>> lp.update()[0], lp.computed
        (1.0, 8)
        >>> _ = st.remove(7); f = lp.update()          # the load now enters through 6, exposed
        >>> 7 in f, lp.exposed[6], lp.saved                       # the supports of 7 triangles reused
        (False, Fraction(1, 1), 7)
        """
        self._refresh_supports()
        self._expose()
        self._propagate()
        self.updates += 1
        return self.factors

    def stress_factor(self, tid: int) -> Fraction:
        """lambda_T / width_T, exact: the local stress of *tid* per unit macroscopic stress (R26).

        Parameters
        ----------
        tid : int
            A triangle's id.

        Returns
        -------
        fractions.Fraction
            Its exact stress factor (``factors`` holds it rounded to float64).

        Examples
        --------
        >>> from triclast.scene import build_hand_made
        >>> roof = (("1/2", "1/2"), (0, 0), (1, 0))                 # a small roof on the floor
        >>> block = ((1, "1/2"), (1, "3/2"), (0, "1/2"))             # a unit triangle on its apex
        >>> lp = LoadPaths(build_hand_made(4, 2, [roof, block])); _ = lp.update()
        >>> lp.stress_factor(0), lp.stress_factor(1)
        (Fraction(1, 1), Fraction(1, 1))
        """
        t = self.state[tid]
        return self.load[tid] / self._width(t)

    @property
    def to_floor(self) -> Fraction:
        """What the floor receives from the triangles resting on it, per unit stress (d0)."""
        return self._into(FLOOR, self.load)

    @property
    def hanging(self) -> Fraction:
        """What the triangles resting on nothing keep, per unit stress (d0)."""
        return sum((self.load[t] for t in self._hangs), _ZERO)

    @property
    def weight_to_floor(self) -> Fraction:
        """The weight the floor receives, per unit gamma (d0 squared; 0 without self-weight)."""
        return _ZERO if self.weight_load is None else self._into(FLOOR, self.weight_load)

    @property
    def weight_hanging(self) -> Fraction:
        """The weight the triangles resting on nothing keep, per unit gamma (d0 squared)."""
        mu = self.weight_load
        return _ZERO if mu is None else sum((mu[t] for t in self._hangs), _ZERO)

    def _into(self, tid: int, values: dict[int, Fraction]) -> Fraction:
        """What the triangles resting on *tid* (or FLOOR) pass to it of *values*."""
        total = _ZERO
        shares = self.shares
        for sid in self.carried.get(tid, ()):
            for bid, q in shares[sid]:
                if bid == tid:
                    v = values[sid]
                    if v:
                        total += v if q == 1 else v * q
                    break
        return total

    def _width(self, t: Tri) -> Fraction:
        st = self.state
        fr = st.kernel.fraction
        return (fr(t.s[1]) - fr(t.s[0])) / st.one

    # ---------------------------------------------------------------- supports
    def _refresh_supports(self) -> None:
        st = self.state
        tris = st.tris
        changed = self._changed
        if changed is None or not self.incremental:
            if self.incremental:
                self._changed = st.watch()
            self.rests_on = {}
            self.shares = {}
            self.carried = {tid: set() for tid in tris}
            self.carried[FLOOR] = set()
            self._hangs = set()
            self._seeds = None
            todo = list(tris)
        else:
            self._seeds = set()
            own: set[int] = set()
            fixes: dict[int, set[int]] = {}
            for cid in changed:
                # what rested on cid's old place, and what may rest on its new one, are asked about cid alone
                for x in self.carried.get(cid, ()):
                    fixes.setdefault(x, set()).add(cid)
                t = tris.get(cid)
                if t is None:
                    self._forget(cid)
                    continue
                own.add(cid)
                top = t.s[3]
                # only a triangle whose bottom lies no higher than cid's top can rest on it
                for b, _ in self._touching(t):
                    if b.s[2] <= top:
                        fixes.setdefault(b.id, set()).add(cid)
            changed.clear()
            for tid in sorted(own):
                self._ask(tris[tid])
            fixed = 0
            for tid in sorted(fixes):
                if tid not in own and tid in tris:
                    self._fix(tris[tid], fixes[tid])
                    fixed += 1
            self.computed += len(own) + fixed
            self.saved += len(tris) - len(own) - fixed
            return
        for tid in todo:
            self._ask(tris[tid])
        self.computed += len(todo)
        self.saved += len(tris) - len(todo)

    def _fix(self, x: Tri, cids: set[int]) -> None:
        """Ask again only whether *x* rests on each of *cids* (triangles that changed); its other supports stand."""
        st = self.state
        kern = st.kernel
        fr = kern.fraction
        one = st.one
        wsc = st.Wsc
        tid = x.id
        carried = self.carried
        seeds = self._seeds
        assert seeds is not None  # an incremental update
        rests = dict(self.rests_on.get(tid, ()))
        seeds.update(rests)         # every supporter's share changes with the total
        seeds.add(tid)
        xs = x.s
        for c in cids:
            if rests.pop(c, None) is not None:
                cc = carried.get(c)
                if cc is not None:
                    cc.discard(tid)
            b = st.tris.get(c)
            if b is None or b.s[2] >= xs[3]:
                continue
            bs = b.s
            pairs = [(b, ox) for ox in (0, -wsc, wsc) if bs[0] + ox <= xs[1] and bs[1] + ox >= xs[0]]
            hits = kern.supports(st, x, pairs)
            if hits:
                rests[c] = sum((fr(e) for _, _, e in hits), _ZERO) / one
                carried.setdefault(c, set()).add(tid)
                seeds.add(c)
        ordered = sorted(rests.items())
        self.rests_on[tid] = ordered
        sh = self.shares[tid] = _shares(ordered)
        if sh:
            self._hangs.discard(tid)
        else:
            self._hangs.add(tid)

    def _touching(self, t: Tri, below: bool = False) -> list[Pair]:
        """Candidates that may touch *t*: its R15 contacts (each at the image shifts that reach it), or the R-tree's."""
        st = self.state
        s = t.s
        co = self.contacts
        # the contact graph serves only while it is current: nothing changed since its last update
        if co is None or co.adj is None or not co.incremental or st.changed:
            return st.neighbours((s[0], s[2], s[1], s[3]), exclude=t, below=below)
        tris = st.tris
        wsc = st.Wsc
        x0, x1, top = s[0], s[1], s[3]
        out: list[Pair] = []
        for bid in co.adj.get(t.id, ()):
            b = tris[bid]
            bs = b.s
            if below and bs[2] >= top:
                continue
            # P.x of both lies in [0, W) and legs are at most 1 < W: the images within one period suffice
            for ox in (0, -wsc, wsc):
                if bs[0] + ox <= x1 and bs[1] + ox >= x0:
                    out.append((b, ox))
        return out

    def _forget(self, tid: int) -> None:
        seeds = self._seeds
        for bid, _ in self.rests_on.pop(tid, ()):
            c = self.carried.get(bid)
            if c is not None:
                c.discard(tid)
            if seeds is not None:
                seeds.add(bid)     # it no longer receives what tid carried
        self.shares.pop(tid, None)
        self.carried.pop(tid, None)
        self._hangs.discard(tid)
        for d in (self.load, self.factors, self.weight_terms, self.exposed):
            d.pop(tid, None)
        if self.weight_load is not None:
            self.weight_load.pop(tid, None)

    def _ask(self, t: Tri) -> None:
        st = self.state
        kern = st.kernel
        fr = kern.fraction
        one = st.one
        tid = t.id
        carried = self.carried
        seeds = self._seeds
        for bid, _ in self.rests_on.get(tid, ()):
            c = carried.get(bid)
            if c is not None:
                c.discard(tid)
            if seeds is not None:
                seeds.add(bid)
        if seeds is not None:
            seeds.add(tid)
        s = t.s
        ext: dict[int, int] = {}
        # a supporter touches t's box from below: a box starting at or above t's top cannot
        for bid, _, e in kern.supports(st, t, self._touching(t, below=True)):
            ext[bid] = ext.get(bid, 0) + e
        fe = floor_extent(t.c, s)
        if fe is not None:
            ext[FLOOR] = fe
        rests = sorted(ext.items())
        self.rests_on[tid] = [(bid, fr(e) / one) for bid, e in rests] if not kern.native else [
            (bid, Fraction(e, one)) for bid, e in rests]
        for bid, _ in rests:
            c = carried.get(bid)
            if c is None:
                carried[bid] = {tid}
            else:
                c.add(tid)
            if seeds is not None:
                seeds.add(bid)
        carried.setdefault(tid, set())
        sh = self.shares[tid] = _shares(rests) if kern.native else _shares([(bid, fr(e)) for bid, e in rests])
        if sh:
            self._hangs.discard(tid)
        else:
            self._hangs.add(tid)

    # ----------------------------------------------------------------- exposure
    def _expose(self) -> None:
        """The upper envelope of the sample over [0, W): who is exposed from above, over how much x (R24).

        Triangles are taken in descending order of their tops; each takes
        the parts of its x-range (every image, cut to [0, W)) where it lies
        above the triangle holding them so far (the kernel's ``above``),
        or that nothing holds yet.  Once every x is held and the next top
        is no higher than the lowest bottom of a holder, no triangle left
        can lie above a holder: the envelope is complete.
        """
        st = self.state
        kern = st.kernel
        above = kern.above
        wsc = st.Wsc
        # the envelope: breakpoints xs[0] = 0 < ... and, for the piece [xs[k], xs[k+1]), its holder (Tri, ox) or None
        xs: list[int] = [0]
        held: list[tuple[Tri, int] | None] = [None]
        bare = wsc                  # the length no triangle holds yet
        low: int | None = None      # the lowest bottom of any triangle that has held a piece (a bound on the holders')

        def lies_above(lower: Tri, upper: Tri, rel: int) -> bool:
            return above(st, lower, upper, rel)

        for t in sorted(st.tris.values(), key=_top, reverse=True):
            if not bare and low is not None and t.s[3] <= low:
                break
            x0, x1 = t.s[0], t.s[1]
            # every image whose open x-range meets (0, W): x1 + k W > 0 and x0 + k W < W
            k = _first_image(x1, wsc)
            while x0 + k * wsc < wsc:
                ox = k * wsc
                a = x0 + ox if x0 + ox > 0 else 0
                b = x1 + ox if x1 + ox < wsc else wsc
                if b > a:
                    took, bare_taken = _insert(xs, held, a, b, wsc, t, ox, lies_above)
                    bare -= bare_taken
                    if took and (low is None or t.s[2] < low):
                        low = t.s[2]
                k += 1
        fr = kern.fraction
        one = st.one
        exposed: dict[int, Fraction] = {}
        floor_bare = _ZERO
        ends = xs[1:] + [wsc]
        for x, e, h in zip(xs, ends, held):
            w = fr(e - x) / one
            if h is None:
                floor_bare += w
            else:
                tid = h[0].id
                exposed[tid] = exposed.get(tid, _ZERO) + w
        seeds = self._seeds
        if seeds is not None:
            old = self.exposed
            seeds.update(tid for tid in old.keys() ^ exposed.keys())
            seeds.update(tid for tid, e in exposed.items() if old.get(tid) != e)
        self.exposed = exposed
        self.floor_exposed = floor_bare

    # -------------------------------------------------------------- propagation
    def _propagate(self) -> None:
        """lambda (and mu) of the triangles whose load may have changed, each after all that rest on it (R25).

        A full update takes every triangle; an incremental one the seeds
        (triangles that changed, whose exposure changed, or that gained or
        lost something resting on them) and everything below them along
        the shares: nothing else can change.  Each load is pulled from
        what rests on it, in Kahn's order over those triangles.
        """
        st = self.state
        tris = st.tris
        shares = self.shares
        carried = self.carried
        exposed = self.exposed
        weighted = self.unit_weight > 0
        load = self.load
        mu = self.weight_load if weighted and self.weight_load is not None else {}
        seeds = self._seeds
        if seeds is None:
            todo: set[int] | dict[int, Tri] = tris
            load = self.load = {}
            mu = {}
            self.factors, self.weight_terms = {}, {}
        else:
            # the seeds and everything below them
            todo = {tid for tid in seeds if tid in tris}
            stack = list(todo)
            while stack:
                for bid, _ in shares[stack.pop()]:
                    if bid != FLOOR and bid not in todo:
                        todo.add(bid)
                        stack.append(bid)
        waiting = dict.fromkeys(todo, 0)
        for tid in todo:
            for bid, _ in shares[tid]:
                if bid in waiting:
                    waiting[bid] += 1
        queue = [tid for tid, n in waiting.items() if n == 0]
        area = None
        if weighted:
            fr = st.kernel.fraction
            one2 = 2 * st.one * st.one

            def area(t: Tri) -> Fraction:
                return fr(area2(t.c)) / one2

        i = 0
        while i < len(queue):
            tid = queue[i]
            i += 1
            lam = exposed.get(tid, _ZERO)
            m = area(tris[tid]) if area is not None else _ZERO
            for sid in carried.get(tid, ()):
                for bid, q in shares[sid]:
                    if bid == tid:
                        v = load[sid]
                        if v:
                            lam += v if q == 1 else v * q
                        if area is not None:
                            w = mu[sid]
                            m += w if q == 1 else w * q
                        break
            load[tid] = lam
            if area is not None:
                mu[tid] = m
            for bid, _ in shares[tid]:
                n = waiting.get(bid)
                if n is not None:
                    n -= 1
                    waiting[bid] = n
                    if n == 0:
                        queue.append(bid)
        if len(queue) != len(waiting):
            # R25's proof says this cannot happen (docs/model.md); say so loudly if it ever does
            stuck = sorted(tid for tid, n in waiting.items() if n > 0)
            raise InvariantError(f"load paths: triangles {stuck[:10]} rest on one another in a cycle")
        self.recomputed += len(queue)
        self.weight_load = mu if weighted else None
        factors = self.factors
        terms = self.weight_terms
        gamma = self.unit_weight
        one = st.one
        native = st.kernel.native
        for tid in queue:
            t = tris[tid]
            lam = load[tid]
            # lambda / width, correctly rounded: an integer division when the kernel holds integers
            if not lam:
                factors[tid] = 0.0
            elif native:
                factors[tid] = (lam.numerator * one) / (lam.denominator * (t.s[1] - t.s[0]))
            else:
                factors[tid] = float(lam / self._width(t))
            if weighted:
                terms[tid] = gamma * float(mu[tid] / self._width(t))

    # ------------------------------------------------------------------ checks
    def balance(self) -> Fraction:
        """What entered at the top minus what reached the floor or hangs, per unit stress (0 exactly: conservation).

        Returns
        -------
        fractions.Fraction
            0 for a correct update.

        Examples
        --------
        >>> from triclast.state import State
        >>> lp = LoadPaths(State.solid(4, 3)); _ = lp.update(); lp.balance()
        Fraction(0, 1)
        """
        entered = sum(self.exposed.values(), _ZERO)
        return entered - self.to_floor - self.hanging


def _top(t: Tri) -> int:
    return t.s[3]


def _first_image(x1: int, wsc: int) -> int:
    """The smallest k with x1 + k W > 0."""
    return -(x1 // wsc) if x1 % wsc else 1 - x1 // wsc


def _insert(xs: list[int], held: list[tuple[Tri, int] | None], a: int, b: int, wsc: int, t: Tri, ox: int,
            above: Callable[[Tri, Tri, int], bool]) -> tuple[bool, int]:
    """Let the image *t* + *ox* take the pieces of [a, b) where it lies above the holder, or that nothing holds.

    Returns (whether it took any piece, the length it took that nothing held).
    """
    # split the envelope at a and b, so that [a, b) is a run of whole pieces
    for x in (a, b):
        if 0 < x < wsc:
            k = bisect_right(xs, x) - 1
            if xs[k] != x:
                xs.insert(k + 1, x)
                held.insert(k + 1, held[k])
    lo = bisect_right(xs, a) - 1
    hi = bisect_right(xs, b) - 1 if b < wsc else len(xs)
    took = False
    bare = 0
    for k in range(lo, hi):
        h = held[k]
        if h is None:
            bare += (xs[k + 1] if k + 1 < len(xs) else wsc) - xs[k]
            held[k] = (t, ox)
            took = True
        elif h[0] is not t and above(h[0], t, ox - h[1]):
            held[k] = (t, ox)
            took = True
    # merge neighbours with the same holder, so that the envelope stays as short as the surface
    k = max(lo, 1)
    end = min(hi + 1, len(xs))
    while k < end:
        if held[k] == held[k - 1]:
            del xs[k]
            del held[k]
            end -= 1
        else:
            k += 1
    return took, bare


def _shares(rests: list[tuple[int, int]] | list[tuple[int, Fraction]]) -> list[tuple[int, Fraction]]:
    """R23: fractions m / M of the contacts of positive extent; equal fractions when all are corners.

    >>> _shares([(-1, 1), (3, 2), (5, 0)])
    [(-1, Fraction(1, 3)), (3, Fraction(2, 3))]
    >>> _shares([(3, 0), (5, 0)])
    [(3, Fraction(1, 2)), (5, Fraction(1, 2))]
    """
    if not rests:
        return []
    if len(rests) == 1:
        return [(rests[0][0], _ONE)]
    total = sum(m for _, m in rests)
    if total:
        return [(bid, Fraction(m, total)) for bid, m in rests if m]
    q = Fraction(1, len(rests))
    return [(bid, q) for bid, _ in rests]
