"""Accuracy modes: selecting a kernel, running a sample in it, and measuring divergence.

A mode is a geometry kernel (:mod:`triclast.kernel.kernels`) plugged into
the one engine.  The exact kernel runs on an ordinary
:class:`~triclast.state.State` (integers at a shared power of two); the
others hold their own numbers (Fractions or float64) in a
:class:`ModeState`, a state at scale 0 whose coordinates are the kernel's
numbers.  Everything above the kernel (the rule, the candidates, the
constraints, the unstable list, the random stream) is shared.

To compare a mode with the reference, a state is *exported* back to an
exact integer state (:func:`export`: every float64 and every dyadic
Fraction is an integer over a power of two), so the canonical hash (R20),
the exact measures (R13) and the exact invariant checks apply unchanged.

Examples
--------
>>> sims = {m: mode_simulation(m, nx=4, ny=4, seed=2, events=True) for m in ("exact", "rational", "float-eps")}
>>> for s in sims.values():
...     s.initialise(30)
>>> len({mode_hash(s.state) for s in sims.values()})      # all three agree, bit for bit
1
>>> first_divergence(sims["exact"].events, sims["rational"].events) is None
True
"""

from __future__ import annotations

from fractions import Fraction

from triclast.errors import InvariantError, SceneError
from triclast.io import state_hash
from triclast.kernel import dyadic
from triclast.kernel.kernels import EXACT, MODES, Kernel, make_kernel
from triclast.state import State

__all__ = [
    "MODES",
    "ModeState",
    "to_mode_state",
    "export",
    "mode_hash",
    "kernel_of",
    "mode_simulation",
    "normal_event",
    "first_divergence",
    "share_diverged",
    "invariants",
    "void_ratio_difference",
    "compare_runs",
    "add_accuracy_options",
    "kernel_from_args",
]


# ----------------------------------------------------------------- states
class ModeState(State):
    """A state whose coordinates are the numbers of a non-native kernel (scale 0).

    Parameters
    ----------
    width, height : int
    kernel : Kernel
        A kernel with ``native = False`` (rational, float-eps, stepping).

    Notes
    -----
    Only entry of coordinates differs from :class:`~triclast.state.State`:
    :meth:`add` converts them to the kernel's numbers (a fresh row arrives
    as integers).  The scale stays 0; a kernel that needed to refine it
    would be a native one.
    """

    def __init__(self, width, height, kernel):
        if kernel.native:
            raise SceneError(f"the {kernel.name} kernel runs on a plain State, not a ModeState")
        super().__init__(width, height, scale=0)
        self.kernel = kernel
        self._coerce = kernel.coerce

    def add(self, c, r=None, tid=None):
        if r is None:
            r = _generation(c)
        co = self._coerce
        return super().add(tuple(co(v) for v in c), r, tid)

    def rescale(self, bits=1):
        raise InvariantError(f"a {self.kernel.name} state has no scale to refine")

    def compact(self):
        pass

    def __repr__(self):
        return f"<ModeState {self.kernel.label} W={self.W} H={self.H} triangles={len(self)} unstable={len(self.unstable)}>"


def _generation(c):
    leg2 = Fraction(c[2] - c[0]) ** 2 + Fraction(c[3] - c[1]) ** 2
    # leg2 = 2**-r exactly for a model triangle
    return leg2.denominator.bit_length() - leg2.numerator.bit_length()


def kernel_of(state):
    """The kernel a state's coordinates belong to (the exact one for a plain State)."""
    return state.kernel


def _copy_bookkeeping(src, dst):
    dst.next_id = src.next_id
    for t in src:
        if t.cons is not None:
            dst.record(dst[t.id], t.cons)
    for tid in src.unstable:
        dst.push(tid)


def to_mode_state(state, kernel):
    """A copy of an exact *state* in the numbers of *kernel* (constraints and unstable list kept).

    For the exact kernel a plain copy is returned.

    >>> from triclast.kernel.kernels import RationalKernel
    >>> ms = to_mode_state(State.solid(2, 1), RationalKernel())
    >>> ms[2].c
    (Fraction(0, 1), Fraction(0, 1), Fraction(0, 1), Fraction(1, 1), Fraction(-1, 1), Fraction(0, 1))
    """
    if isinstance(kernel, str):
        kernel = make_kernel(kernel)
    if kernel_of(state) is not EXACT:
        state = export(state)
    if kernel.native:
        out = State(state.W, state.H, scale=state.scale)
        for t in state:
            out.add(t.c, t.r, tid=t.id)
    else:
        out = ModeState(state.W, state.H, kernel)
        sc = state.scale
        num = kernel.number
        for t in state:
            State.add(out, tuple(num(v, sc) for v in t.c), t.r, tid=t.id)
    _copy_bookkeeping(state, out)
    return out


def export(state):
    """The exact integer :class:`~triclast.state.State` holding the same values (a plain state is returned as is).

    Every float64 and every dyadic Fraction is an integer over a power of
    two, so nothing rounds: the exported state is exactly what the mode
    computed, ready for the canonical hash, the exact measures and the
    invariant checks.

    Raises
    ------
    InvariantError
        If a coordinate is not dyadic (no model state can hold it).
    """
    kernel = kernel_of(state)
    if kernel is EXACT or kernel.native:
        return state
    fr = kernel.fraction
    vals = {}
    bits = 0
    for t in state:
        c = tuple(fr(v) for v in t.c)
        for v in c:
            if not dyadic.is_dyadic(v):
                raise InvariantError(f"triangle {t.id} holds the coordinate {v}, which is not dyadic")
            b = dyadic.denominator_bits(v)
            if b > bits:
                bits = b
        vals[t.id] = (t.r, c)
    out = State(state.W, state.H, scale=bits)
    for tid, (r, c) in vals.items():
        out.add(tuple(dyadic.to_scaled(v, bits) for v in c), r, tid=tid)
    _copy_bookkeeping(state, out)
    return out


def mode_hash(state):
    """The canonical hash (R20) of a state in any mode (:func:`triclast.io.state_hash` of :func:`export`)."""
    return state_hash(export(state))


# ------------------------------------------------------------ simulations
def _kernel(mode, eps=None, h=None):
    if isinstance(mode, Kernel):
        return mode
    return make_kernel(mode, eps=eps, h=h)


def mode_simulation(mode="exact", *, nx=10, ny=10, pattern="/", state=None, seed=0, stream=None,
                    eps=None, h=None, fracture=None, events=False, tape=False, init=True):
    """A Simulation of the solid array (or of *state*) running in an accuracy mode.

    Parameters
    ----------
    mode : str or Kernel
        ``"exact"`` (default), ``"rational"``, ``"float-eps"``, ``"stepping"``,
        or a kernel object.
    nx, ny, pattern :
        The solid array (R5), unless *state* is given (an exact state; it is
        copied into the mode's numbers).
    eps, h : float, optional
        The setting of ``float-eps`` and ``stepping``.
    fracture : dict, optional
        Keyword arguments of :class:`triclast.effects.fracture.Fracture`
        (m, a, ...): adds the fracture effect, with the mode's kernel.
    init : bool
        Add removal and replenishment (the R12 initialisation).
    events, tape, seed, stream :
        As for :class:`~triclast.simulation.Simulation`.
    """
    from triclast.effects import Falling, Removal, Replenishment
    from triclast.simulation import Simulation

    kernel = _kernel(mode, eps, h)
    base = state if state is not None else State.solid(nx, ny, pattern)
    st = base if (kernel is EXACT and state is None) else to_mode_state(base, kernel)
    effects = []
    if init:
        effects.append(Removal())
    effects.append(Falling(kernel=kernel))
    if init:
        effects.append(Replenishment(pattern))
    if fracture is not None:
        effects.append(mode_fracture(kernel, **fracture))
    return Simulation(st, seed=seed, stream=stream, effects=effects, events=events, tape=tape)


def mode_fracture(kernel, **kw):
    """The fracture effect (R15-R18) for a kernel.

    The exact kernel gets :class:`triclast.effects.fracture.Fracture`
    itself; another kernel gets the same effect with only its splits (R4)
    and its contact test (R15) done in the kernel's numbers: the passes,
    the draws, the Weibull decisions and the ramp are shared.
    """
    from triclast.effects.fracture import Fracture

    if kernel is EXACT or kernel.native:
        return Fracture(**kw)
    return _mode_classes()[1](kernel, **kw)


_CLASSES = []


def _mode_classes():
    """(ModeCoordination, ModeFracture), built on first use (the fracture effect is optional)."""
    if _CLASSES:
        return _CLASSES
    from triclast.effects.fracture import Coordination, Fracture

    class ModeCoordination(Coordination):
        """The contact graph of R15 with each pair decided by a kernel's :meth:`~triclast.kernel.kernels.Kernel.contact`."""

        def __init__(self, state, eps, incremental=True, *, kernel):
            super().__init__(state, eps, incremental)
            self.kernel = kernel
            self._feps = float(self.eps)
            self._reach = {}

        def _grow(self, r):
            g = self._reach.get(r)
            if g is None:
                # the box is only a candidate filter: grow it generously
                g = self._reach[r] = 2 * (self._feps * 2.0 ** (-r / 2) + getattr(self.kernel, "contact_eps", 0.0)) + 1e-9
            return g

        def _compute(self, todo):
            st = self.state
            adj = self.adj
            contact = self.kernel.contact
            eps = self.eps
            done = set()
            for tid in todo:
                t = st.tris[tid]
                s = t.s
                g = self._grow(t.r)
                mine = adj[tid]
                for b, ox in st.neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g)):
                    if b is t or b.id in done:
                        continue
                    if contact(t.c, b.c, ox, t.r, b.r, eps):
                        mine.add(b.id)
                        adj[b.id].add(tid)
                done.add(tid)

    class ModeFracture(Fracture):
        """:class:`~triclast.effects.fracture.Fracture` with a kernel's splits and contacts."""

        def __init__(self, kernel, **kw):
            super().__init__(**kw)
            self.kernel = kernel

        def attach(self, sim):
            super().attach(sim)
            self.contacts = ModeCoordination(sim.state, self.eps, self.incremental, kernel=self.kernel)

        def _measure(self, stress, by_generation):
            from triclast.measures import subsample_void_ratio

            return {"void_ratio": subsample_void_ratio(export(self.state))}

    _CLASSES.extend((ModeCoordination, ModeFracture))
    return _CLASSES


# ------------------------------------------------------------- divergence
def normal_event(ev):
    """An event with its drop as an exact real value, comparable across modes.

    ``("move", id, dir, drop, scale)`` becomes ``("move", id, dir, drop / 2**scale)``
    (a Fraction; a float64 drop converts exactly); other events are returned as they are.

    >>> normal_event(("move", 3, 0, 6, 2)) == normal_event(("move", 3, 0, 1.5, 0))
    True
    """
    if ev[0] == "move":
        return ("move", ev[1], ev[2], Fraction(ev[3]) / (1 << ev[4]))
    return ev


def first_divergence(ref, other):
    """Index of the first event where *other* departs from *ref*; None when the logs are identical.

    When one log is a prefix of the other, the divergence is at the end of
    the shorter one (one run did something the other did not).

    >>> a = [("remove", 1), ("move", 2, 0, 4, 0), ("rest", 2, (-1, -1, -1))]
    >>> first_divergence(a, list(a)) is None
    True
    >>> first_divergence(a, [("remove", 1), ("move", 2, 0, 3.0, 0), ("rest", 2, (-1, -1, -1))])
    1
    >>> first_divergence(a, a[:2])
    2
    """
    n = min(len(ref), len(other))
    for i in range(n):
        x, y = ref[i], other[i]
        if x != y and normal_event(x) != normal_event(y):
            return i
    return None if len(ref) == len(other) else n


def share_diverged(firsts, n):
    """Share of runs whose first divergence (None = never) comes within the first *n* events.

    >>> share_diverged([None, 5, 120, 40], 100)
    0.5
    """
    firsts = list(firsts)
    if not firsts:
        return 0.0
    return sum(1 for f in firsts if f is not None and f < n) / len(firsts)


def invariants(state):
    """Broken invariants left in a state: ``{"overlaps": pairs, "unstable": triangles}``.

    Counted exactly on the exported state: pairs of overlapping interiors
    (images included) and triangles that could still fall in some
    direction (R7, R11).
    """
    from triclast.checks import overlapping_pairs, unresting

    ex = export(state)
    return {
        "overlaps": len(overlapping_pairs(ex)),
        "unstable": len({tid for tid, _ in unresting(ex)}),
    }


def void_ratio_difference(state, ref):
    """Sub-sample void ratio (R13) of *state* minus that of *ref* (a float; both exact before the subtraction)."""
    from triclast.measures import subsample_void_ratio

    return float(subsample_void_ratio(export(state)) - subsample_void_ratio(export(ref)))


def mean_coordination(state, eps=None):
    """Mean exact coordination number (R15) of the exported state."""
    from triclast.effects.fracture import Coordination

    ex = export(state)
    co = Coordination(ex) if eps is None else Coordination(ex, eps)
    c = co.update()
    return sum(c.values()) / len(c) if c else 0.0


def compare_runs(ref_sim, sim, coordination=False):
    """The divergence metrics of *sim* against the reference *ref_sim* (both run with ``events=True``).

    Returns
    -------
    dict
        ``first`` (index of the first diverging event, None), ``events``
        (length of the log), ``same_hash`` (bool), ``de`` (sub-sample void
        ratio difference), ``overlaps`` and ``unstable`` (broken invariants
        left, see :func:`invariants`); with *coordination*, ``dc`` (mean
        coordination number difference, both counted exactly by R15 on
        the exported states).
    """
    out = {
        "first": first_divergence(ref_sim.events, sim.events),
        "events": len(sim.events),
        "same_hash": mode_hash(sim.state) == mode_hash(ref_sim.state),
        "de": void_ratio_difference(sim.state, ref_sim.state),
    }
    out.update(invariants(sim.state))
    if coordination:
        out["dc"] = mean_coordination(sim.state) - mean_coordination(ref_sim.state)
    return out


# -------------------------------------------------------------- the CLI
def add_accuracy_options(p):
    """Add ``--accuracy MODE``, ``--eps`` and ``--step`` to an argparse parser."""
    g = p.add_argument_group("accuracy")
    g.add_argument("--accuracy", choices=MODES, default="exact",
                   help="geometry kernel: exact (default), rational (slow reference), float-eps, stepping")
    g.add_argument("--eps", type=float, default=None, help="tolerance of --accuracy float-eps (default 1e-9)")
    g.add_argument("--step", type=str, default=None, help="step h of --accuracy stepping, e.g. 1/64 (default 1/16)")


def kernel_from_args(args):
    """The kernel selected by :func:`add_accuracy_options`."""
    h = None
    if getattr(args, "step", None) is not None:
        try:
            h = float(Fraction(args.step))
        except (ValueError, ZeroDivisionError):
            raise SceneError(f"--step must be a number such as 1/64, got {args.step!r}") from None
    try:
        return make_kernel(args.accuracy, eps=args.eps, h=h)
    except ValueError as exc:
        raise SceneError(str(exc)) from None
