"""Fracture under a stress ramp: coordination, Weibull decisions, passes (R15-R18).

The pieces are shared with the implicit-voids model
(:mod:`triclast.effects.implicit`):

- :func:`failure_probability` and :func:`first_stress`, the float64
  formulas of R16 and R17, written exactly as the contract writes them;
- :func:`decide`, one pass's draws (one u per triangle, ascending id);
- :class:`Ramp`, the levels of R18 (the 2 % rule, ``stress *= 1.01``).

:class:`Coordination` keeps the contact graph of R15 for a
:class:`~triclast.state.State` up to date incrementally: the state records
in ``state.changed`` every id that was added, removed or moved, and only
those triangles are tested again (a contact between two triangles depends
on nothing but the two of them).  :class:`Fracture` is the effect a
:class:`~triclast.simulation.Simulation` runs in
:meth:`~triclast.simulation.Simulation.compress`.

Examples
--------
>>> from triclast.state import State
>>> from triclast.effects import Falling, Removal, Replenishment
>>> from triclast.simulation import Simulation
>>> sim = Simulation(State.solid(4, 4), seed=3,
...                  effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3)])
>>> sim.initialise(10)
>>> sim.compress(passes=5)
'passes'
>>> fr = sim.effect("fracture")
>>> fr.passes, fr.history[0]["fractures"], fr.history[0]["first"]
(5, 1, True)
>>> sim.check()
"""

from __future__ import annotations

import math
from fractions import Fraction

from triclast.errors import SceneError
from triclast.kernel.contact import EPS, margin, sqdist_ratio, support_test

__all__ = [
    "Fracture",
    "Coordination",
    "Ramp",
    "effective_c",
    "failure_probability",
    "first_stress",
    "decide",
    "validate_weibull",
    "validate_stops",
]

_ldexp = math.ldexp
_expm1 = math.expm1
_log1p = math.log1p


# --------------------------------------------------------------- Weibull R16
def effective_c(c):
    """C_eff of R16: C when C >= 3, else 10 (a nearly free triangle rarely breaks).

    >>> [effective_c(c) for c in (0, 1, 2, 3, 7)]
    [10, 10, 10, 3, 7]
    """
    return c if c >= 3 else 10


def failure_probability(s, c, r, m, a, s0=1.0):
    """Pf of R16 for a triangle of generation *r* with coordination *c* at stress *s*.

    Computed in float64 exactly as the contract writes it,
    ``x = ldexp((s / s0) ** m / (C_eff - 2) ** a, -r)`` and
    ``Pf = -expm1(-x)``.  Where a power overflows float64 the value is
    taken in logarithms instead, so a huge stress gives 1 and a zero
    stress 0, never NaN.

    Parameters
    ----------
    s : float
        Macroscopic stress (>= 0).
    c : int
        Coordination number C (R15).
    r : int
        Generation ((d / d0)**2 = 2**-r).
    m, a, s0 : float
        Weibull modulus, coordination exponent, reference stress.

    Returns
    -------
    float in [0, 1]

    Examples
    --------
    >>> failure_probability(1.0, 3, 0, 3.0, 3.0)        # x = 1
    0.6321205588285577
    >>> failure_probability(2.0, 4, 1, 3.0, 3.0) == -math.expm1(-math.ldexp(8.0 / 8.0, -1))
    True
    >>> failure_probability(0.0, 3, 0, 3.0, 3.0), failure_probability(1e300, 3, 0, 3.0, 3.0)
    (0.0, 1.0)
    """
    ce = c if c >= 3 else 10
    try:
        x = _ldexp((s / s0) ** m / (ce - 2) ** a, -r)
    except OverflowError:
        x = _x_by_logs(s, ce, r, m, a, s0)
    if x != x:  # inf / inf
        x = _x_by_logs(s, ce, r, m, a, s0)
    return -_expm1(-x)


def _x_by_logs(s, ce, r, m, a, s0):
    if s <= 0:
        return 0.0
    lx = m * math.log(s / s0) - a * math.log(ce - 2) - r * math.log(2.0)
    try:
        return math.exp(lx)
    except OverflowError:
        return math.inf


def first_stress(u, c, r, m, a, s0=1.0):
    """The stress at which a triangle fractures with its draw *u* (R17's first pass).

    ``s = s0 * ((C_eff - 2) ** a * ldexp(-log1p(-u), r)) ** (1 / m)``: the
    inverse of :func:`failure_probability` in *s* (``u < Pf(s)`` for every
    larger stress, up to float rounding).

    Examples
    --------
    >>> s = first_stress(0.5, 4, 2, 3.0, 3.0)
    >>> round(s, 12), round(failure_probability(s, 4, 2, 3.0, 3.0), 12)
    (2.809690478858, 0.5)
    """
    ce = c if c >= 3 else 10
    try:
        return s0 * ((ce - 2) ** a * _ldexp(-_log1p(-u), r)) ** (1 / m)
    except OverflowError:
        return math.inf


def validate_weibull(m, a, s0):
    """(m, a, s0) as floats, or SceneError with the reason (m > 0, a >= 0, s0 > 0, all finite)."""
    out = []
    for name, v, low, strict in (("m", m, 0.0, True), ("a", a, 0.0, False), ("s0", s0, 0.0, True)):
        if isinstance(v, bool) or not isinstance(v, (int, float, Fraction)):
            raise SceneError(f"fracture parameter {name} must be a number, got {v!r}")
        f = float(v)
        if not math.isfinite(f) or (f <= low if strict else f < low):
            rel = ">" if strict else ">="
            raise SceneError(f"fracture parameter {name} must be finite and {rel} {low:g}, got {v!r}")
        out.append(f)
    return tuple(out)


# ------------------------------------------------------------------ pass R17
def decide(stream, items, stress, m, a, s0=1.0):
    """One pass's decisions: one draw per triangle, in the order of *items* (R17).

    Parameters
    ----------
    stream : triclast.rng.Stream
        Draws ``uniform("fracture", id)`` and notes True/False on the tape.
    items : sequence of (id, r, C)
        Every triangle present at the start of the pass, ascending id, with
        its coordination number from the start of the pass.
    stress : float or None
        The stress of the pass; None on the first pass of a compression,
        which takes the smallest :func:`first_stress` over the triangles and
        fractures exactly that triangle (the lowest id on ties).

    Returns
    -------
    (stress, fractured)
        The stress of the pass and the ids that fracture, ascending.

    Examples
    --------
    The first three draws of seed 0 are 0.637, 0.270 and 0.041:

    >>> from triclast.rng import Stream

    >>> items = [(0, 0, 3), (1, 0, 4), (2, 0, 3)]
    >>> decide(Stream(0), items, None, 3.0, 3.0)      # first pass: triangle 2 at s = 0.347
    (0.347151288962625, [2])
    >>> decide(Stream(0), items, 1.2, 3.0, 3.0)       # Pf = 0.82, 0.23, 0.82
    (1.2, [0, 2])
    """
    uniform = stream.uniform
    tape = stream.tape
    if stress is None:
        best = None
        bid = None
        entries = []
        for tid, r, c in items:
            u = uniform("fracture", tid)
            if tape is not None:
                entries.append((tape[-1], tid))
            s = first_stress(u, c, r, m, a, s0)
            if best is None or s < best:
                best, bid = s, tid
        for entry, tid in entries:
            entry.append(tid == bid)
        return best, ([] if bid is None else [bid])
    note = stream.note
    cache = {}
    fractured = []
    for tid, r, c in items:
        u = uniform("fracture", tid)
        key = (c if c >= 3 else 10, r)
        pf = cache.get(key)
        if pf is None:
            pf = cache[key] = failure_probability(stress, c, r, m, a, s0)
        f = u < pf
        if tape is not None:
            note(f)
        if f:
            fractured.append(tid)
    return stress, fractured


# ------------------------------------------------------------------ ramp R18
class Ramp:
    """Levels of the stress ramp (R18), shared by the explicit and implicit models.

    A level is complete after a pass in which ``50 B < n`` (fewer than 2 %
    of the n triangles present at the pass start fractured); its point of
    the compression curve is recorded and the stress is multiplied by 1.01
    (one float64 multiplication).

    Parameters
    ----------
    stress : float or None
        None until the first pass of a compression fixes it (R17).

    Examples
    --------
    >>> rp = Ramp(2.0)
    >>> rp.end_pass(2.0, 100, [0, 0], 102)[0]["level_complete"]     # 50 * 2 == 100: not < 100
    False
    >>> summary, point = rp.end_pass(2.0, 102, [1], 103)
    >>> point["fractures"], point["by_generation"], point["passes"], rp.stress == 2.0 * 1.01
    (3, {0: 2, 1: 1}, 2, True)
    """

    def __init__(self, stress=None):
        self.stress = stress
        self.passes = 0
        self.level = 0
        self.fractures = 0
        self.curve = []
        self._reset()

    def _reset(self):
        self.level_passes = 0
        self.level_fractures = 0
        self.level_by_generation = {}

    def end_pass(self, stress, n, generations, triangles, first=False, measure=None):
        """Book a finished pass; returns (summary, point or None).

        Parameters
        ----------
        stress : float
            The stress the pass ran at.
        n : int
            Triangles present at the start of the pass.
        generations : sequence of int
            The generation of each triangle that fractured.
        triangles : int
            Triangles present after the pass.
        measure : callable, optional
            ``measure(stress, by_generation)`` -> dict of extra fields of
            a completed level's point (e.g. the void ratio).
        """
        b = len(generations)
        self.passes += 1
        self.level_passes += 1
        self.level_fractures += b
        self.fractures += b
        by = self.level_by_generation
        for r in generations:
            by[r] = by.get(r, 0) + 1
        complete = 50 * b < n
        summary = {
            "pass": self.passes,
            "level": self.level,
            "stress": stress,
            "n": n,
            "fractures": b,
            "triangles": triangles,
            "level_complete": complete,
            "first": first,
        }
        point = None
        if complete:
            by_gen = dict(sorted(by.items()))
            point = {"level": self.level, "pass": self.passes, "stress": stress}
            if measure is not None:
                point.update(measure(stress, by_gen))
            point.update(
                {
                    "triangles": triangles,
                    "fractures": self.level_fractures,
                    "by_generation": by_gen,
                    "passes": self.level_passes,
                }
            )
            self.curve.append(point)
            self.level += 1
            self._reset()
            self.stress = stress * 1.01
        else:
            self.stress = stress
        return summary, point

    def to_dict(self):
        """The ramp's progress as JSON-ready data (exact: Fractions as 'num/den', floats round-trip).

        >>> rp = Ramp(2.0); _ = rp.end_pass(2.0, 102, [1], 103)
        >>> Ramp.from_dict(rp.to_dict()).to_dict() == rp.to_dict()
        True
        """
        return {
            "stress": self.stress,
            "passes": self.passes,
            "level": self.level,
            "fractures": self.fractures,
            "level_passes": self.level_passes,
            "level_fractures": self.level_fractures,
            "level_by_generation": [[r, c] for r, c in sorted(self.level_by_generation.items())],
            "curve": [encode_point(p) for p in self.curve],
        }

    @classmethod
    def from_dict(cls, d):
        """The ramp :meth:`to_dict` wrote (``KeyError``/``TypeError``/``ValueError`` on a malformed one)."""
        stress = d["stress"]
        rp = cls(None if stress is None else float(stress))
        for k in ("passes", "level", "fractures", "level_passes", "level_fractures"):
            v = d[k]
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"ramp {k} must be a non-negative integer, got {v!r}")
            setattr(rp, k, v)
        rp.level_by_generation = {int(r): int(c) for r, c in d["level_by_generation"]}
        rp.curve = [decode_point(p) for p in d["curve"]]
        return rp

    def stop_reason(self, n, max_passes=None, max_stress=None, max_triangles=None):
        """Why a run must stop before its next pass, or None.

        ``"passes"`` (max_passes passes done), ``"stress"`` (the stress of
        the next pass would exceed max_stress), ``"triangles"`` (at least
        max_triangles triangles), ``"empty"`` (nothing left to fracture).
        """
        if n == 0:
            return "empty"
        if max_passes is not None and self.passes >= max_passes:
            return "passes"
        if max_stress is not None and self.stress is not None and self.stress > max_stress:
            return "stress"
        if max_triangles is not None and n >= max_triangles:
            return "triangles"
        return None


def encode_point(p):
    """A compression-curve point (or pass summary) as JSON: Fractions 'num/den', {int: int} as pairs."""
    out = {}
    for k, v in p.items():
        if isinstance(v, Fraction):
            v = {"fraction": f"{v.numerator}/{v.denominator}"}
        elif isinstance(v, dict):
            v = {"pairs": [[a, b] for a, b in v.items()]}
        out[k] = v
    return out


def decode_point(p):
    """The inverse of :func:`encode_point`."""
    out = {}
    for k, v in p.items():
        if isinstance(v, dict) and set(v) == {"fraction"}:
            v = Fraction(v["fraction"])
        elif isinstance(v, dict) and set(v) == {"pairs"}:
            v = {int(a): int(b) for a, b in v["pairs"]}
        out[k] = v
    return out


def validate_stops(max_passes, max_stress, max_triangles):
    """Check the stop rules (SceneError on a bad one); returns them."""
    if max_passes is not None and (isinstance(max_passes, bool) or not isinstance(max_passes, int) or max_passes < 0):
        raise SceneError(f"max_passes must be a non-negative integer or None, got {max_passes!r}")
    if max_stress is not None:
        if isinstance(max_stress, bool) or not isinstance(max_stress, (int, float, Fraction)) or not float(max_stress) > 0:
            raise SceneError(f"max_stress must be a positive number or None, got {max_stress!r}")
        max_stress = float(max_stress)
    if max_triangles is not None and (
        isinstance(max_triangles, bool) or not isinstance(max_triangles, int) or max_triangles < 1
    ):
        raise SceneError(f"max_triangles must be a positive integer or None, got {max_triangles!r}")
    return max_passes, max_stress, max_triangles


# ------------------------------------------------------------ contacts R15
class Coordination:
    """The contact graph of R15 over a state, kept up to date incrementally.

    A pair is in contact when its exact squared distance is at most
    ``eps**2 * min(d1, d2)**2`` (:func:`triclast.kernel.contact.within`),
    over every wrap-around image; the floor is no triangle.  Candidates
    come from the R-tree (``state.neighbours``, the box grown by the
    tolerance rounded outward); the supports decide nearly every pair
    (:func:`~triclast.kernel.contact.support_test`) and the exact
    vertex-to-edge distances the rest.

    Only triangles listed in ``state.changed`` (added, removed or moved
    since the last :meth:`update`) are tested again: their old links are
    dropped and their new ones found, from both ends.

    Parameters
    ----------
    state : State
    eps : Fraction
        The relative tolerance (exact).
    incremental : bool
        False recomputes every triangle at every update (for checks and
        benchmarks).

    Attributes
    ----------
    adj : dict id -> set of ids
        The neighbours in contact.
    computed, saved : int
        Triangles whose contacts were computed, and those whose cached
        coordination number was reused, summed over the updates.

    Examples
    --------
    In the solid array corners count too: the lower half of the first
    square touches 2 triangles along its edges (the floor is none) and 5
    more at its corners.

    >>> from triclast.state import State

    >>> st = State.solid(3, 2)
    >>> co = Coordination(st)
    >>> c = co.update(); c[0], c[1]
    (7, 9)
    >>> st.remove(1) and None           # only triangle 1 changed: one removal
    >>> c = co.update(); c[0], co.computed, co.saved
    (6, 12, 11)
    """

    def __init__(self, state, eps=EPS, incremental=True):
        self.state = state
        self.eps = Fraction(eps)
        self.incremental = incremental
        self.adj = None
        self.computed = 0
        self.saved = 0
        self.updates = 0
        p, q = self.eps.numerator, self.eps.denominator
        self._p2, self._q2 = p * p, q * q
        self._margins = {}
        self._bounds = {}

    def invalidate(self):
        """Forget everything: the next update recomputes every triangle."""
        self.adj = None

    def numbers(self):
        """{id: C} from the current graph (call :meth:`update` first)."""
        return {tid: len(s) for tid, s in self.adj.items()}

    def update(self):
        """Bring the graph up to date with the state; returns {id: C}."""
        st = self.state
        tris = st.tris
        changed = st.changed
        if self.adj is None or not self.incremental:
            adj = self.adj = {tid: set() for tid in tris}
            todo = list(tris)
        else:
            adj = self.adj
            for tid in changed:
                old = adj.pop(tid, None)
                if old:
                    for nb in old:
                        s = adj.get(nb)
                        if s is not None:
                            s.discard(tid)
            todo = sorted(tid for tid in changed if tid in tris)
            for tid in todo:
                adj[tid] = set()
            if len(adj) != len(tris):
                # something changed the state without telling state.changed
                st.changed = set()
                self.adj = None
                return self.update()
        changed.clear()
        self._compute(todo)
        self.updates += 1
        self.computed += len(todo)
        self.saved += len(tris) - len(todo)
        return {tid: len(s) for tid, s in adj.items()}

    def _margin(self, r, scale):
        key = (r, scale)
        g = self._margins.get(key)
        if g is None:
            g = self._margins[key] = margin(r, scale, self.eps)
        return g

    def _bound(self, rmax, scale):
        key = (rmax, scale)
        b = self._bounds.get(key)
        if b is None:
            lhs, rhs = self._q2, self._p2 << (2 * scale)
            if rmax >= 0:
                lhs <<= rmax
            else:
                rhs <<= -rmax
            b = self._bounds[key] = (lhs, rhs)
        return b

    def _compute(self, todo):
        st = self.state
        scale = st.scale
        adj = self.adj
        neighbours = st.neighbours
        done = set()
        for tid in todo:
            t = st.tris[tid]
            s = t.s
            g = self._margin(t.r, scale)
            mine = adj[tid]
            tr = t.r
            for b, ox in neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g)):
                bid = b.id
                # a pair between two recomputed triangles was decided from the first of them
                if b is t or bid in done:
                    continue
                br = b.r
                lhs, rhs = self._bound(tr if tr > br else br, scale)
                hit = support_test(t.c, b.c, ox, lhs, rhs, s, b.s)
                if hit is None:
                    num, den = sqdist_ratio(t.c, b.c, ox)
                    hit = num * lhs <= den * rhs
                if hit:
                    mine.add(bid)
                    adj[bid].add(tid)
            done.add(tid)


# ---------------------------------------------------------------- the effect
class Fracture:
    """The fracture effect: passes at a ramped stress (R15-R18).

    Parameters
    ----------
    m : float
        Weibull modulus (> 0).  There is no default: the calibration is
        open (MODEL.md R18a).
    a : float
        Coordination exponent (>= 0).
    s0 : float
        Reference stress (> 0).
    eps : Fraction, int or str
        The contact tolerance of R15, exact (default 1/10**6).
    max_passes : int, optional
        Stop after this many passes of the compression.
    max_stress : float, optional
        Stop when the next pass's stress would exceed this.
    max_triangles : int, optional
        Stop when the sample holds at least this many triangles.
    stress : float, optional
        Resume a compression at this stress (no first pass).  None (the
        default) lets the first pass find it (R17).
    incremental : bool
        Reuse the contacts of unchanged triangles (the default); False
        recomputes them all at every pass.

    Attributes
    ----------
    history : list of dict
        The summary of every pass (see :meth:`ramp`).
    curve : list of dict
        The compression curve: one point per completed level.
    coordination : dict id -> int
        C of every triangle at the start of the last pass.
    c_computed, c_saved : int
        Coordination numbers computed, and reused from the cache.

    Notes
    -----
    The first pass's stress is 0 only if its smallest draw is exactly
    u = 0 (probability 2**-53 a draw); the ramp then stays at 0, as the
    contract's formulas say, until a stop rule ends the run.

    Examples
    --------
    A solid 4 x 2 array without falling: the first pass breaks the weakest
    triangle; with 16 triangles one fracture is more than 2 %, so the
    second pass runs at the same stress, breaks nothing and completes the
    level.

    >>> from triclast.state import State
    >>> from triclast.simulation import Simulation
    >>> fr = Fracture(m=3, a=3, max_passes=2)
    >>> sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])
    >>> sim.compress(), len(sim.state)
    ('passes', 17)
    >>> [(s["fractures"], s["level_complete"]) for s in fr.history]
    [(1, False), (0, True)]
    >>> point = fr.curve[0]
    >>> point["fractures"], point["passes"], fr.stress == point["stress"] * 1.01
    (1, 2, True)
    """

    name = "fracture"

    def __init__(
        self,
        m,
        a,
        s0=1.0,
        eps=EPS,
        *,
        max_passes=None,
        max_stress=None,
        max_triangles=None,
        stress=None,
        incremental=True,
    ):
        self.m, self.a, self.s0 = validate_weibull(m, a, s0)
        try:
            self.eps = Fraction(eps)
        except (TypeError, ValueError):
            raise SceneError(f"fracture eps must be an exact rational such as '1/1000000', got {eps!r}") from None
        if not 0 <= self.eps < 1:
            raise SceneError(f"fracture eps must be in [0, 1), got {self.eps}")
        self.max_passes, self.max_stress, self.max_triangles = validate_stops(max_passes, max_stress, max_triangles)
        self.incremental = bool(incremental)
        self._ramp = Ramp()
        if stress is not None:
            self.stress = stress
        self.state = None
        self.stream = None
        self.events = None
        self.sim = None
        self.contacts = None
        self.coordination = {}
        self.history = []
        self._pending = None

    def __repr__(self):
        return f"<Fracture m={self.m:g} a={self.a:g} s0={self.s0:g} eps={self.eps} passes={self.passes} stress={self.stress}>"

    def attach(self, sim):
        self.sim = sim
        self.state = sim.state
        self.stream = sim.stream
        self.events = sim.events
        self.contacts = Coordination(sim.state, self.eps, self.incremental)

    # ------------------------------------------------------------- progress
    @property
    def stress(self):
        """The stress of the next pass (None before the first pass)."""
        return self._ramp.stress

    @stress.setter
    def stress(self, value):
        if value is not None:
            if isinstance(value, bool) or not isinstance(value, (int, float, Fraction)):
                raise SceneError(f"stress must be a number, got {value!r}")
            value = float(value)
            if not (math.isfinite(value) and value > 0):
                raise SceneError(f"stress must be finite and > 0, got {value!r}")
        self._ramp.stress = value

    @property
    def passes(self):
        """Passes run in this compression."""
        return self._ramp.passes

    @property
    def level(self):
        """Completed levels (the index of the current one)."""
        return self._ramp.level

    @property
    def curve(self):
        return self._ramp.curve

    @property
    def fractures(self):
        """Fractures in this compression."""
        return self._ramp.fractures

    @property
    def c_computed(self):
        """Coordination numbers computed (triangles whose contacts were tested)."""
        return self.contacts.computed if self.contacts else 0

    @property
    def c_saved(self):
        """Coordination numbers reused from the cache instead of computed."""
        return self.contacts.saved if self.contacts else 0

    def stop_reason(self):
        """Why the compression must stop before another pass, or None (see :meth:`Ramp.stop_reason`)."""
        return self._ramp.stop_reason(len(self.state), self.max_passes, self.max_stress, self.max_triangles)

    def has_stop_rule(self):
        return self.max_passes is not None or self.max_stress is not None or self.max_triangles is not None

    # ------------------------------------------------------------ checkpoint
    def progress(self):
        """What a checkpoint needs to continue this compression (between passes only).

        The coordination cache is not part of it: C is exact, so a resumed
        run recomputes every C once at its first pass and finds the same
        numbers (only :attr:`c_computed` and :attr:`c_saved`, counts of
        work done, differ from an uninterrupted run).
        """
        if self._pending is not None:
            raise SceneError("a pass is half done (run_pass without ramp); checkpoint between passes")
        return {
            "ramp": self._ramp.to_dict(),
            "history": [encode_point(h) for h in self.history],
            "c_computed": self.c_computed,
            "c_saved": self.c_saved,
        }

    def restore(self, progress):
        """Continue the compression :meth:`progress` described (call after attaching)."""
        self._ramp = Ramp.from_dict(progress["ramp"])
        self.history = [decode_point(h) for h in progress["history"]]
        if self.contacts is not None:
            self.contacts.computed = int(progress["c_computed"])
            self.contacts.saved = int(progress["c_saved"])

    # ----------------------------------------------------------------- pass
    def update_coordination(self):
        """C of every triangle from the current state (R15); returns {id: C}."""
        self.coordination = self.contacts.update()
        return self.coordination

    def run_pass(self):
        """Decide and split one pass (R17); the caller settles, then calls :meth:`ramp`.

        Returns
        -------
        list of int
            The ids that fractured, ascending.
        """
        if self._pending is not None:
            raise SceneError("the previous pass has not been booked: call ramp() after settling")
        st = self.state
        coord = self.update_coordination()
        tris = st.tris
        items = [(tid, t.r, coord[tid]) for tid, t in tris.items()]
        n = len(items)
        first = self.stress is None
        stress, ids = decide(self.stream, items, self.stress, self.m, self.a, self.s0)
        self._ramp.stress = stress
        gens = [tris[tid].r for tid in ids]
        for tid in ids:
            self._split(tid)
        self._pending = (stress, n, gens, first)
        return ids

    def _split(self, tid):
        a, b = self.state.split(tid)
        if self.events is not None:
            self.events.append(("split", tid, a.id, b.id))

    def ramp(self):
        """Book the pass after settling (R18); returns (summary, point or None).

        The summary holds ``pass`` (1, 2, ...), ``level``, ``stress``, ``n``
        (triangles at the pass start), ``fractures`` (B), ``triangles``
        (after settling), ``level_complete`` and ``first``; ``coordination``
        ({C: count}) too when a reporter needs it.  The point of a
        completed level holds ``level``, ``pass``, ``stress``,
        ``void_ratio`` (exact Fraction, the sub-sample after the pass),
        ``triangles``, ``fractures``, ``by_generation`` ({r: count},
        r the generation that broke) and ``passes`` (in the level).
        """
        if self._pending is None:
            raise SceneError("no pass to book: call run_pass() first")
        stress, n, gens, first = self._pending
        self._pending = None
        summary, point = self._ramp.end_pass(stress, n, gens, len(self.state), first, self._measure)
        if self.sim is not None and self.sim.needs("coordination"):
            hist = {}
            for c in self.coordination.values():
                hist[c] = hist.get(c, 0) + 1
            summary["coordination"] = dict(sorted(hist.items()))
        self.history.append(summary)
        return summary, point

    def _measure(self, stress, by_generation):
        from triclast.measures import subsample_void_ratio

        return {"void_ratio": subsample_void_ratio(self.state)}
