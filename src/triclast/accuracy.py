"""Accuracy modes: running a sample in a kernel, and measuring how far it departs from the reference.

A mode is a geometry kernel (:mod:`triclast.kernel.modes`) held by the
state; the one engine runs it (every effect asks ``state.kernel``).  To
compare a mode with the reference, a state is made exact
(:meth:`triclast.state.State.exact`: every float64 and every dyadic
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

from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, NotRequired, TypeAlias, TypedDict

from triclast.io import state_hash
from triclast.kernel.modes import MODES, make_kernel
from triclast.kernel.protocol import Kernel
from triclast.state import State

if TYPE_CHECKING:
    from triclast.rng import Stream
    from triclast.simulation import Event, Simulation

__all__ = [
    "NormalMoveEvent",
    "Invariants",
    "Comparison",
    "KernelSummary",
    "MODES",
    "mode_hash",
    "mode_simulation",
    "normal_event",
    "first_divergence",
    "share_diverged",
    "invariants",
    "void_ratio_difference",
    "mean_coordination",
    "compare_runs",
    "describe_kernel",
]


#: a move event with its drop as an exact real value (:func:`normal_event`)
NormalMoveEvent: TypeAlias = "tuple[str, int, int, Fraction]"


class Invariants(TypedDict):
    """Broken invariants left in a state (:func:`invariants`): overlapping pairs and triangles that could still fall.

    Attributes
    ----------
    overlaps : int
        The pairs of triangles whose interiors overlap (periodic images
        included), counted exactly.
    unstable : int
        The triangles that could still fall in some direction (R7, R11).

    Examples
    --------
    >>> invariants(State.solid(2, 2)) == Invariants(overlaps=0, unstable=0)
    True
    """

    overlaps: int
    unstable: int


class Comparison(TypedDict):
    """The divergence metrics of :func:`compare_runs` (``dc`` only when asked for).

    Attributes
    ----------
    first : int or None
        The index of the first event where the run departs from the
        reference (:func:`first_divergence`); None when the logs are identical.
    events : int
        The number of events in the run's log.
    same_hash : bool
        Whether the two final states have the same canonical hash (R20).
    de : float
        The run's sub-sample void ratio (R13) minus the reference's
        (:func:`void_ratio_difference`).
    overlaps, unstable : int
        The broken invariants left in the run's final state (:class:`Invariants`).
    dc : float, optional
        The run's mean coordination number (R15) minus the reference's, both
        counted exactly on the exported states; only with ``coordination=True``.

    Examples
    --------
    >>> ref = mode_simulation("exact", nx=3, ny=3, events=True); ref.initialise(3)
    >>> run = mode_simulation("rational", nx=3, ny=3, events=True); run.initialise(3)
    >>> set(compare_runs(ref, run)) == set(Comparison.__annotations__) - {"dc"}
    True
    """

    first: int | None
    events: int
    same_hash: bool
    de: float
    overlaps: int
    unstable: int
    dc: NotRequired[float]


class KernelSummary(TypedDict):
    """What a run records of its kernel (:meth:`~triclast.kernel.protocol.Kernel.summary`).

    Attributes
    ----------
    mode : str
        The accuracy mode's name (``"exact"``, ``"shapely"``, ...).
    setting : dict
        The mode's parameters (empty when it has none).
    decisions, fallbacks : dict of str to int, optional
        The Shapely kernel's counts by kind: the decisions it made, and those
        it handed to exact arithmetic because float64 could not decide them
        (:meth:`~triclast.kernel.shapely_kernel.ShapelyKernel.counts`).

    Examples
    --------
    >>> from triclast.kernel.exact import EXACT
    >>> EXACT.summary() == KernelSummary(mode="exact", setting={})
    True
    """

    mode: str
    setting: dict[str, object]
    decisions: NotRequired[dict[str, int]]
    fallbacks: NotRequired[dict[str, int]]


def mode_hash(state: State) -> str:
    """The canonical hash (R20) of a state in any mode (of :meth:`~triclast.state.State.exact`).

    Parameters
    ----------
    state : State
        A state in any kernel's numbers.

    Returns
    -------
    str
        The SHA-256 of its exact state's canonical text.

    Examples
    --------
    >>> from triclast.kernel.modes import RationalKernel
    >>> st = State.solid(3, 2)
    >>> mode_hash(st.copy(RationalKernel())) == mode_hash(st) == state_hash(st)
    True
    """
    return state_hash(state.exact())


# ------------------------------------------------------------ simulations
def mode_simulation(mode: str | Kernel = "exact", *, nx: int = 10, ny: int = 10, pattern: str = "/",
                    state: State | None = None, seed: int = 0, stream: Stream | None = None, eps: float | None = None,
                    h: float | None = None, fracture: Mapping[str, object] | None = None, events: bool = False,
                    tape: bool = False, init: bool = True) -> Simulation:
    r"""A Simulation of the solid array (or of *state*) running in an accuracy mode.

    Parameters
    ----------
    mode : str or Kernel
        ``"exact"`` (default), ``"rational"``, ``"float-eps"``, ``"stepping"``,
        or a kernel object.
    nx, ny : int
        The solid array's size (R5), unless *state* is given.
    pattern : {"/", "\\"}
        The solid array's diagonals, and the replenishment rows' (R12).
    state : State, optional
        A state to start from instead (it is copied into the mode's numbers).
    seed : int
        Seed of the PCG64 stream (R14).
    stream : Stream, optional
        A stream to draw from instead of *seed*'s.
    eps, h : float, optional
        The setting of ``float-eps`` and ``stepping``.
    fracture : dict, optional
        Keyword arguments of :class:`triclast.effects.fracture.Fracture`
        (m, a, ...): adds the fracture effect.
    events, tape : bool
        Keep the event log and the tape of draws, as for
        :class:`~triclast.simulation.Simulation`.
    init : bool
        Add removal and replenishment (the R12 initialisation).

    Returns
    -------
    Simulation
        Falling, and the effects *init* and *fracture* ask for, on the
        mode's state.

    Examples
    --------
    >>> sim = mode_simulation("float-eps", nx=3, ny=3, eps=1e-9, seed=1)
    >>> sim.state.kernel.name, [e.name for e in sim.effects]
    ('float-eps', ['removal', 'falling', 'replenishment'])
    >>> sim.initialise(5); len(sim.state) > 0
    True
    """
    from triclast.effects import build_effects
    from triclast.simulation import Simulation

    kernel = mode if isinstance(mode, Kernel) else make_kernel(mode, eps=eps, h=h)
    if state is None:
        st = State.solid(nx, ny, pattern, kernel=kernel)
    else:
        st = state.copy(kernel)
    names = ["falling"]
    if init:
        names += ["removal", "replenishment"]
    if fracture is not None:
        names.append("fracture")
    effects = build_effects(names, pattern=pattern, fracture=fracture)
    return Simulation(st, seed=seed, stream=stream, effects=effects, events=events, tape=tape)


# ------------------------------------------------------------- divergence
def normal_event(ev: Event) -> Event | NormalMoveEvent:
    """An event with its drop as an exact real value, comparable across modes.

    ``("move", id, dir, drop, scale)`` becomes ``("move", id, dir, drop / 2**scale)``
    (a Fraction; a float64 drop converts exactly); other events are returned as they are.

    Parameters
    ----------
    ev : tuple
        An event of a simulation's log (:attr:`triclast.simulation.Simulation.events`).

    Returns
    -------
    tuple
        The event, a move's drop as a Fraction in real units.

    Examples
    --------
    >>> normal_event(("move", 3, 0, 6, 2)) == normal_event(("move", 3, 0, 1.5, 0))
    True
    >>> normal_event(("remove", 4))
    ('remove', 4)
    """
    if ev[0] == "move":
        return ("move", ev[1], ev[2], Fraction(ev[3]) / (1 << ev[4]))
    return ev


def first_divergence(ref: Sequence[Event], other: Sequence[Event]) -> int | None:
    """Index of the first event where *other* departs from *ref*; None when the logs are identical.

    When one log is a prefix of the other, the divergence is at the end of
    the shorter one (one run did something the other did not).  Moves are
    compared by their exact drop (:func:`normal_event`).

    Parameters
    ----------
    ref : sequence of tuple
        The reference run's event log.
    other : sequence of tuple
        The other run's.

    Returns
    -------
    int or None
        The index, or None.

    Examples
    --------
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


def share_diverged(firsts: Iterable[int | None], n: int) -> float:
    """Share of runs whose first divergence (None = never) comes within the first *n* events.

    Parameters
    ----------
    firsts : iterable of int or None
        Each run's :func:`first_divergence`.
    n : int
        The number of events.

    Returns
    -------
    float
        The share, in [0, 1] (0 for no runs).

    Examples
    --------
    >>> share_diverged([None, 5, 120, 40], 100)
    0.5
    """
    firsts = list(firsts)
    if not firsts:
        return 0.0
    return sum(1 for f in firsts if f is not None and f < n) / len(firsts)


def invariants(state: State) -> Invariants:
    """Broken invariants left in a state: ``{"overlaps": pairs, "unstable": triangles}``.

    Counted exactly on the exported state: pairs of overlapping interiors
    (images included) and triangles that could still fall in some
    direction (R7, R11).

    Parameters
    ----------
    state : State
        A state in any kernel's numbers.

    Returns
    -------
    Invariants
        The two counts.

    Examples
    --------
    >>> st = State(4, 4); _ = st.add((1, 0, 1, 1, 0, 0)); _ = st.add((3, 2, 3, 3, 2, 2))   # the second in the air
    >>> invariants(st)
    {'overlaps': 0, 'unstable': 1}
    """
    from triclast.invariants import overlapping_pairs, unresting

    ex = state.exact()
    return {
        "overlaps": len(overlapping_pairs(ex)),
        "unstable": len({tid for tid, _ in unresting(ex)}),
    }


def void_ratio_difference(state: State, ref: State) -> float:
    """Sub-sample void ratio (R13) of *state* minus that of *ref* (a float; both exact before the subtraction).

    Parameters
    ----------
    state : State
        The state of a run in a mode.
    ref : State
        The reference state.

    Returns
    -------
    float
        The difference, rounded once.

    Examples
    --------
    >>> st = State.solid(2, 10); _ = st.remove(4)
    >>> void_ratio_difference(st, State.solid(2, 10))        # half a unit square of 5 gone: e = 1/19
    0.05263157894736842
    """
    from triclast.measures import subsample_void_ratio

    return float(subsample_void_ratio(state.exact()) - subsample_void_ratio(ref.exact()))


def mean_coordination(state: State, eps: Fraction | int | str | None = None) -> float:
    """Mean exact coordination number (R15) of the exported state.

    Parameters
    ----------
    state : State
        A state in any kernel's numbers.
    eps : Fraction, int or str, optional
        R15's relative tolerance (default 1/10**6).

    Returns
    -------
    float
        The mean C; 0.0 for an empty state.

    Examples
    --------
    >>> mean_coordination(State.solid(3, 2))                 # 7 and 9, six of each
    8.0
    """
    from triclast.effects.coordination import Coordination

    ex = state.exact()
    co = Coordination(ex) if eps is None else Coordination(ex, eps)
    c = co.update()
    return sum(c.values()) / len(c) if c else 0.0


def compare_runs(ref_sim: Simulation, sim: Simulation, coordination: bool = False) -> Comparison:
    """The divergence metrics of *sim* against the reference *ref_sim* (both run with ``events=True``).

    Parameters
    ----------
    ref_sim : Simulation
        The reference run.
    sim : Simulation
        The run in a mode, from the same start and seed.
    coordination : bool
        Also compare the mean coordination numbers.

    Returns
    -------
    Comparison
        ``first`` (index of the first diverging event, None), ``events``
        (length of the log), ``same_hash`` (bool), ``de`` (sub-sample void
        ratio difference), ``overlaps`` and ``unstable`` (broken invariants
        left, see :func:`invariants`); with *coordination*, ``dc`` (mean
        coordination number difference, both counted exactly by R15 on
        the exported states).

    Examples
    --------
    >>> ref = mode_simulation("exact", nx=3, ny=3, seed=4, events=True); ref.initialise(5)
    >>> run = mode_simulation("rational", nx=3, ny=3, seed=4, events=True); run.initialise(5)
    >>> c = compare_runs(ref, run, coordination=True)
    >>> c["first"], c["same_hash"], c["de"], c["dc"], c["events"] == len(ref.events)
    (None, True, 0.0, 0.0, True)
    """
    # both keep events (the caller ran them with events=True)
    assert ref_sim.events is not None and sim.events is not None
    first = first_divergence(ref_sim.events, sim.events)
    events = len(sim.events)
    same_hash = mode_hash(sim.state) == mode_hash(ref_sim.state)
    de = void_ratio_difference(sim.state, ref_sim.state)
    inv = invariants(sim.state)
    out: Comparison = {"first": first, "events": events, "same_hash": same_hash, "de": de,
                       "overlaps": inv["overlaps"], "unstable": inv["unstable"]}
    if coordination:
        out["dc"] = mean_coordination(sim.state) - mean_coordination(ref_sim.state)
    return out


def describe_kernel(summary: KernelSummary | None) -> str:
    """One line for a user on the kernel a run used, from :meth:`~triclast.kernel.protocol.Kernel.summary`.

    Parameters
    ----------
    summary : KernelSummary or None
        What the run recorded (None, or an empty one: the exact kernel).

    Returns
    -------
    str
        The line.

    Examples
    --------
    >>> describe_kernel({"mode": "exact", "setting": {}})
    'the exact kernel (integers over a shared power of two)'
    >>> describe_kernel({"mode": "shapely", "setting": {}, "decisions": {"contact": 5, "sweep": 95},
    ...                  "fallbacks": {"contact: coordinate beyond float64": 2}})
    'accuracy mode shapely: 100 geometric decisions, 2 handed to the exact kernel (2 contact: coordinate beyond float64)'
    """
    if not summary or summary["mode"] == "exact":
        return "the exact kernel (integers over a shared power of two)"
    setting = summary.get("setting") or {}
    text = "accuracy mode " + " ".join([summary["mode"]] + [f"{k}={v}" for k, v in setting.items()])
    if "fallbacks" in summary:
        dec = sum(summary["decisions"].values())
        fb = sum(summary["fallbacks"].values())
        text += f": {dec} geometric decisions, {fb} handed to the exact kernel"
        if fb:
            text += " (" + ", ".join(f"{n} {kind}" for kind, n in summary["fallbacks"].items()) + ")"
    return text
