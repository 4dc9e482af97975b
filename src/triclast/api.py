"""A small convenience layer for notebooks: build, switch effects on, step.

Everything here is a thin wrapper over :class:`~triclast.state.State`,
:class:`~triclast.simulation.Simulation` and the effects; the names are
exported from :mod:`triclast` itself.

- build: :func:`solid`, :func:`hand_made` (with recorded constraints, an
  unstable list and a next id if you give them), :func:`new_simulation`;
- step: :func:`remove_one` (one removal), :func:`enqueue` (put a triangle
  on the unstable list), :func:`fall_one` (one entry of the unstable list,
  R11), :func:`move_one` (one move of R8, by hand), :func:`split_one` (one
  split of R4, by hand), :func:`settle`, :func:`iterate` (N initialisation
  iterations, R12), :func:`one_pass` and :func:`compress` (fracture
  passes, R17-R18).

Every step takes the :class:`~triclast.simulation.Simulation` (its
effects and its random stream); a :class:`~triclast.state.State` given
instead is refused with a TypeError that says how to make one.

A simulation whose state holds no recorded constraints (a fresh solid
array, a hand-made state) is *started* by the first step that needs it:
the constraints of every triangle are recorded and anything loose settles
(R12).  A state that holds recorded constraints (read from a file, or
hand-made with them) is taken as it is: operations apply to it exactly as
loaded, and nothing settles until you call :func:`settle` (see
:meth:`triclast.simulation.Simulation.resume`).

Diagnostics are :mod:`triclast.diagnostics`, drawing :mod:`triclast.plot`.

Examples
--------
>>> import triclast
>>> sim = triclast.new_simulation(triclast.solid(4, 4), seed=2)
>>> triclast.remove_one(sim), list(sim.state.unstable)   # R10 lists what rested on it
(8, [16, 18])
>>> print(triclast.fall_one(sim))                        # R11, one entry of the list
triangle 16 does not move; it rests on D 9, L 9, R 9
>>> triclast.settle(sim), triclast.iterate(sim, 5).iteration
(0, 5)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Final, Literal, TypeAlias

# imported by triclast before this module (no cycle); here for the signatures the API reference shows
from triclast.effects.base import Effect
from triclast.errors import NoSuchTriangle, SceneError
from triclast.kernel.sweep import DIRECTION_NAMES
from triclast.scene import Scene
from triclast.simulation import Reporter, Simulation
from triclast.state import State

if TYPE_CHECKING:
    from triclast.diagnostics import Sweep
    from triclast.effects import Falling
    from triclast.effects.falling import Trace
    from triclast.effects.ramp import PassSummary
    from triclast.scene import HandTriangle
    from triclast.state import Tri

__all__ = [
    "solid",
    "hand_made",
    "new_simulation",
    "remove_one",
    "enqueue",
    "fall_one",
    "move_one",
    "split_one",
    "Fall",
    "settle",
    "iterate",
    "one_pass",
    "compress",
    "EFFECTS",
    "ExactPoint",
    "Unset",
]

#: the effect names :func:`new_simulation` understands, in the order a simulation runs them
EFFECTS = ("removal", "falling", "replenishment", "fracture")

# the parameters numpydoc reads off an Enum's signature are every Enum's (a member's lookup), not this class's
class Unset(Enum):  # numpydoc ignore=PR01
    """The default of :func:`new_simulation`'s *seed*, *effects* and *fracture*: not given (None is a value).

    Its one member is ``Unset.UNSET``; the parameters numpydoc would ask
    for are those of every ``Enum`` (a member's lookup), not this class's.

    Examples
    --------
    >>> Unset("unset") is Unset.UNSET, new_simulation(solid(2, 2), seed=Unset.UNSET).stream.seed
    (True, 0)
    """

    #: not given
    UNSET = "unset"


_UNSET: Final = Unset.UNSET

#: an exact point (x, y)
ExactPoint: TypeAlias = "tuple[Fraction, Fraction]"


def solid(nx: int = 10, ny: int = 10, pattern: str = "/") -> State:
    r"""The solid array of R5: nx x ny unit squares, each split in two by *pattern*.

    Parameters
    ----------
    nx, ny : int
        Squares across (W, >= 2) and up (H, >= 1).
    pattern : {"/", "\\"}
        The squares' diagonal.

    Returns
    -------
    State
        ``2 nx ny`` triangles, ids row by row from the bottom.

    Examples
    --------
    >>> st = solid(3, 2)
    >>> len(st), st.W, st.H
    (12, 3, 2)
    """
    from triclast.state import State

    return State.solid(nx, ny, pattern)


def hand_made(width: int, height: int, triangles: Sequence[HandTriangle], ids: Sequence[int] | None = None, *,
              constraints: Mapping[int | str, Sequence[int]] | None = None, unstable: Sequence[int] | None = None,
              next_id: int | None = None) -> State:
    """A state from triangles given by hand, each ((Px, Py), (Qx, Qy), (Rx, Ry)).

    Coordinates may be ints, Fractions, dyadic decimals ("0.75") or
    "num/den" strings; every triangle and every pair is checked (see
    :func:`triclast.scene.build_hand_made`).

    Parameters
    ----------
    width, height : int
        W (the period in x, >= 2) and H (the sample height).
    triangles : sequence of ((x, y), (x, y), (x, y))
        P (the right angle), Q, R of each, counter-clockwise (R2).
    ids : sequence of int, optional
        Their ids (default 0, 1, 2, ... in the order given).
    constraints : dict id -> (D, L, R), optional
        Recorded constraints (R9; FLOOR = -1), as a run would have left
        them: a simulation then takes the state as it is (see the module
        docstring) instead of recording them afresh.
    unstable : list of int, optional
        The unstable list, first to be taken first (R11).
    next_id : int, optional
        The id the next new triangle takes (default one above the largest).

    Returns
    -------
    State
        The state, at the scale its coordinates need.

    Raises
    ------
    SceneError
        For a triangle that is not the model's, two that overlap, or
        bookkeeping that names no triangle.

    Examples
    --------
    >>> st = hand_made(4, 3, [((2, 0), (2, 1), (1, 0)), (("5/2", 2), ("5/2", 3), ("3/2", 2))])
    >>> len(st), st.scale, st[1].vertices()[0]
    (2, 1, (Fraction(5, 2), Fraction(2, 1)))
    >>> st = hand_made(4, 3, [((2, 0), (2, 1), (1, 0))], constraints={0: (-1, -1, -1)}, next_id=7)
    >>> st[0].cons, st.next_id
    ((-1, -1, -1), 7)
    """
    from triclast.scene import build_hand_made, set_bookkeeping

    state = build_hand_made(width, height, triangles, ids=ids)
    set_bookkeeping(state, constraints=constraints, unstable=unstable, next_id=next_id)
    return state


def new_simulation(sample: State | Scene | str | Path | Mapping[str, object] | None = None, *,
                   seed: int | Literal[Unset.UNSET] = _UNSET,
                   effects: Sequence[str | Effect] | Literal[Unset.UNSET] = _UNSET,
                   fracture: Mapping[str, object] | Literal[Unset.UNSET] | None = _UNSET, pattern: str = "/",
                   draws: Iterable[float | int] | None = None, reporters: Sequence[Reporter] = (), events: bool = True,
                   tape: bool = False) -> Simulation:
    """A simulation of a state or a scene, with the effects you switch on.

    Parameters
    ----------
    sample : State, Scene, str, Path, dict or None
        A state (used as it is: the simulation changes it), a
        :class:`~triclast.scene.Scene`, a scene file (TOML) or a scene as
        a dict; None is the default 10 x 10 solid array.  A scene brings
        its own seed and effects: giving *seed*, *effects* or *fracture*
        with one is an error.
    seed : int
        Seed of the contract stream (R14), default 0.
    effects : sequence of str or effect objects
        Any of "removal", "falling", "replenishment", "fracture" (or
        effect instances); they always run in the contract's order.
        Default removal, falling and replenishment.
    fracture : dict, optional
        Keyword arguments of :class:`~triclast.effects.fracture.Fracture`
        (m, a, s0, eps, max_passes, max_stress, max_triangles); m and a
        default to the scene defaults.
    pattern : {"/", "\\\\"}
        The split pattern of replenishment rows.
    draws : sequence of float or int, optional
        Script the random draws instead of seeding the stream (floats u
        that are multiples of 2**-53, or 53-bit integers): handy to force
        a diagonal choice in a hand-made scene.
    reporters : sequence of Reporter
        E.g. :class:`triclast.reporters.LayerProfile` to record the
        porosity profile after every iteration.
    events, tape : bool
        Keep the event log (moves, rests, removals; on by default here,
        :func:`fall_one` reports moves from it) and the tape of draws.

    Returns
    -------
    Simulation

    Examples
    --------
    >>> sim = new_simulation(solid(3, 3), seed=4)
    >>> [e.name for e in sim.effects]
    ['removal', 'falling', 'replenishment']
    >>> sim = new_simulation(hand_made(4, 4, [((2, 2), (2, 3), (1, 2))]), effects=["falling"], draws=[0.75])
    >>> sim.state.push(0); settle(sim)
    1
    >>> sim.state[0].vertices()
    ((Fraction(2, 1), Fraction(0, 1)), (Fraction(2, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1)))
    """
    from triclast.effects import make_effect
    from triclast.rng import ReplayStream
    from triclast.scene import DEFAULT_A, DEFAULT_M, Scene, load_scene
    from triclast.simulation import Simulation
    from triclast.state import State

    if sample is None:
        sample = State.solid(10, 10, pattern)
    if isinstance(sample, (str, Path)):
        sample = load_scene(sample)
    if isinstance(sample, dict):
        sample = Scene.from_dict(sample)
    if isinstance(sample, Scene):
        given = [k for k, v in (("seed", seed), ("effects", effects), ("fracture", fracture)) if v is not _UNSET]
        if given:
            raise SceneError(f"a scene brings its own seed and effects: set {', '.join(given)} in the scene, not here")
        if draws is not None:
            raise SceneError("draws= scripts a hand-built simulation; a scene brings its own seed")
        return sample.build_simulation(events=events, tape=tape, reporters=reporters)
    if not isinstance(sample, State):
        raise SceneError(f"new_simulation() needs a State, a Scene, a scene file or a dict, got {type(sample).__name__}")
    seed = 0 if seed is _UNSET else seed
    effects = ("removal", "falling", "replenishment") if effects is _UNSET else effects
    fracture = {} if fracture is _UNSET or fracture is None else fracture
    if isinstance(effects, str) or not isinstance(effects, (list, tuple)):
        raise SceneError(f"effects must be a list of names, got {effects!r}")
    if not isinstance(fracture, dict):
        raise SceneError(f"fracture must be a dict of Fracture's keyword arguments, got {fracture!r}")
    if draws is not None and (isinstance(draws, (str, bytes)) or not hasattr(draws, "__iter__")):
        raise SceneError(f"draws must be a list of floats u or 53-bit integers, got {draws!r}")
    if fracture and not any(e == "fracture" or getattr(e, "name", None) == "fracture" for e in effects):
        # parameters of an effect that is not there would be ignored: a user who set m = -1 would never hear of it
        raise SceneError(f"fracture= sets the parameters of the fracture effect, which is not among effects {list(effects)!r}: "
                         "add 'fracture' to effects or drop fracture=")
    kw = {"m": DEFAULT_M, "a": DEFAULT_A, **fracture}
    objs = [e if not isinstance(e, str) else make_effect(e, pattern=pattern, fracture=kw) for e in effects]
    stream = ReplayStream(list(draws), tape=tape) if draws is not None else None
    return Simulation(sample, seed=seed, stream=stream, effects=objs, reporters=reporters, events=events, tape=tape)


@dataclass
class Fall:
    """What one application of the kinematic rule did (see :func:`fall_one`).

    Parameters
    ----------
    id : int
        The triangle.
    start, end : tuple of 3 points
        P, Q, R before and after, exact Fractions.
    moves : list of (str, Fraction)
        Each move as (direction "D", "L" or "R", vertical drop s).
    constraints : tuple of 3 int
        What was recorded (D, L, R), FLOOR = -1 (R9).
    draws : int
        Random draws the rule took (one per diagonal decision, R8).

    Examples
    --------
    >>> f = Fall(1, ((1, 2), (1, 3), (0, 2)), ((0, 0), (0, 1), (-1, 0)),
    ...          [("D", Fraction(1)), ("L", Fraction(1))], (-1, -1, -1), 1)
    >>> f.drop
    Fraction(2, 1)
    """

    id: int
    start: tuple[ExactPoint, ExactPoint, ExactPoint]
    end: tuple[ExactPoint, ExactPoint, ExactPoint]
    moves: list[tuple[str, Fraction]]
    constraints: tuple[int, int, int]
    draws: int

    @property
    def drop(self) -> Fraction:
        """Total vertical drop (a Fraction)."""
        return sum((s for _, s in self.moves), Fraction(0))

    def __str__(self) -> str:
        from triclast.diagnostics import _who, fmt_point

        cons = ", ".join(f"{n} {_who(c)}" for n, c in zip(DIRECTION_NAMES, self.constraints))
        if not self.moves:
            return f"triangle {self.id} does not move; it rests on {cons}"
        path = ", ".join(f"{d} {s}" for d, s in self.moves)
        return (f"triangle {self.id} moves {path}: P {fmt_point(self.start[0])} -> {fmt_point(self.end[0])}; "
                f"it rests on {cons}")


def _falling(sim: Simulation) -> Falling:
    f = sim.effect("falling")
    if f is None:
        raise SceneError("this simulation has no falling effect")
    return f


def fall_one(sim: Simulation, tid: int | None = None) -> Fall | None:
    """Process one entry of the unstable list exactly as R11 does; or apply the rule to *tid* now.

    Parameters
    ----------
    sim : Simulation
        It needs the falling effect.
    tid : int, optional
        None takes the first entry of the unstable list (skipping ids that
        no longer exist, as R11 does).  An id applies R11's step to that
        triangle at once, out of the contract's order (by hand): it stays
        on the unstable list if it was there.

    Returns
    -------
    Fall or None
        None when the unstable list is empty.

    Examples
    --------
    A triangle above another's hypotenuse: it drops 1 onto the top corner,
    u = 0.75 >= 0.5 tries R first (blocked by that corner), then L slides
    it down the slope to the floor.

    >>> sim = new_simulation(hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((1, 2), (1, 3), (0, 2))]),
    ...                      effects=["falling"], draws=[0.75])
    >>> sim.state.push(1)
    >>> f = fall_one(sim); f.moves, f.constraints, f.draws
    ([('D', Fraction(1, 1)), ('L', Fraction(1, 1))], (-1, -1, -1), 1)
    >>> print(f)
    triangle 1 moves D 1, L 1: P (1, 2) -> (0, 0); it rests on D the floor, L the floor, R the floor
    >>> fall_one(sim) is None
    True
    """
    _need_simulation(sim, "fall_one")
    falling = _falling(sim)
    st = sim.state
    if tid is None:
        while st.unstable:
            tid = st.pop()
            if tid in st:
                break
        else:
            return None
    t = _existing(sim, tid)
    start = t.vertices()
    drawn = sim.stream.drawn
    trace: Trace = []
    # a hand step may follow hand moves the effect's candidate cache has not seen
    falling.invalidate()
    try:
        cons = falling.step(t, trace)
    finally:
        falling.invalidate()
    # a float drop (the float-eps kernel) raises TypeError here, as it always has
    moves = [(DIRECTION_NAMES[d], Fraction(drop, 1 << scale)) for d, drop, scale in trace]
    return Fall(tid, start, t.vertices(), moves, cons, sim.stream.drawn - drawn)


def _begin(sim: Simulation) -> None:
    """Start a simulation that has not started (fresh state), or take a loaded state as it is (see the module docstring)."""
    if not sim.started:
        if any(t.cons is not None for t in sim.state):
            sim.resume()
        else:
            sim.start()


def _need_simulation(sim: object, name: str) -> None:
    # a step works on a simulation (its effects, its random stream); a notebook hands it a state often enough
    if isinstance(sim, Simulation):
        return
    if isinstance(sim, State):
        raise TypeError(f"{name} takes a Simulation, not a State: make one with triclast.new_simulation(state)")
    raise TypeError(f"{name} takes a Simulation (triclast.new_simulation), got {type(sim).__name__}")


def _existing(sim: Simulation, tid: object) -> Tri:
    if isinstance(tid, bool) or not isinstance(tid, int) or tid not in sim.state:
        raise NoSuchTriangle(f"there is no triangle {tid!r} in this state")
    return sim.state[tid]


def _logged_falling(sim: Simulation) -> Falling:
    """The simulation's falling effect, or a detached one (a hand move needs the engine's step either way)."""
    from triclast.effects.falling import Falling

    f = sim.effect("falling")
    return f if f is not None else Falling.detached(sim.state)


def move_one(sim: Simulation, tid: int, direction: str | int) -> Sweep:
    """Drop *tid* by its maxfall in one direction (one move of R8, by hand; no draw, nothing recorded).

    Walking the kinematic rule by hand, with :func:`triclast.diagnostics.sweep`
    to see what each move will meet, is how to follow a fall you do not
    understand; :func:`fall_one` then shows what the engine does.

    Parameters
    ----------
    sim : Simulation
    tid : int
    direction : {"D", "L", "R"}

    Returns
    -------
    Sweep
        The sweep that was carried out (drop, blockers, contact points).

    Examples
    --------
    >>> sim = new_simulation(hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((1, 2), (1, 3), (0, 2))]), effects=["falling"])
    >>> str(move_one(sim, 1, "D")), str(move_one(sim, 1, "L"))
    ('D: falls 1 to 0 at (1, 1)', 'L: falls 1 to the floor at (-1, 0)-(0, 0)')
    >>> sim.state[1].vertices()[0]                  # P, normalised into [0, W) (R3)
    (Fraction(0, 1), Fraction(0, 1))
    """
    _need_simulation(sim, "move_one")
    from triclast.diagnostics import direction_index, sweep

    st = sim.state
    t = _existing(sim, tid)
    d = direction_index(direction)
    sw = sweep(sim, tid, d)
    if sw.drop:
        falling = _logged_falling(sim)
        # the sweep's drop is exact: at the state's scale it is an integer number of half units
        while (sw.drop * 2 * st.one).denominator != 1:
            st.rescale(1)
        falling.move(t, d, int(sw.drop * 2 * st.one))
        st.reindex(t)
        falling.invalidate()
    return sw


def enqueue(sim: Simulation, tid: int) -> None:
    """Append *tid* to the unstable list (R11) unless it is on it already; nothing falls until you settle.

    Parameters
    ----------
    sim : Simulation
        The simulation (started first if it has not started).
    tid : int
        The triangle.

    Returns
    -------
    None

    Raises
    ------
    NoSuchTriangle
        When the state holds no triangle *tid*.

    Examples
    --------
    >>> sim = new_simulation(hand_made(4, 4, [((2, 2), (2, 3), (1, 2))]), effects=["falling"], draws=[0.75])
    >>> enqueue(sim, 0); list(sim.state.unstable)
    [0]
    """
    _need_simulation(sim, "enqueue")
    _existing(sim, tid)
    _begin(sim)
    sim.state.push(tid)


def split_one(sim: Simulation, tid: int) -> tuple[int, int]:
    """Split *tid* in two (R4) as a fracture does (R17): vacate it, add A then B, list them unstable.

    Nothing falls until you settle.  Like :func:`remove_one`, it starts a
    simulation whose state holds no recorded constraints yet.

    Parameters
    ----------
    sim : Simulation
        The simulation.
    tid : int
        The triangle.

    Returns
    -------
    (int, int)
        The ids of the children A = (M, P, Q) and B = (M, R, P).

    Raises
    ------
    NoSuchTriangle
        When the state holds no triangle *tid*.

    Examples
    --------
    >>> sim = new_simulation(solid(2, 1), effects=["falling"])
    >>> split_one(sim, 1), list(sim.state.unstable)
    ((4, 5), [4, 5])
    >>> sim.state[4].vertices(), sim.state[4].r
    (((Fraction(1, 2), Fraction(1, 2)), (Fraction(0, 1), Fraction(1, 1)), (Fraction(0, 1), Fraction(0, 1))), 1)
    """
    _need_simulation(sim, "split_one")
    _existing(sim, tid)
    _begin(sim)
    a, b = sim.state.split(tid)
    if sim.events is not None:
        sim.events.append(("split", tid, a.id, b.id))
    f = sim.effect("falling")
    if f is not None:
        f.invalidate()
    return a.id, b.id


def remove_one(sim: Simulation, tid: int | None = None) -> int | None:
    """One removal: the random one of R12 (a draw), or triangle *tid* by hand (no draw).

    Either way the removed triangle is vacated first (R10): whatever
    rested on it goes on the unstable list.  Nothing falls until you
    settle.  A simulation whose state holds no recorded constraints starts
    first (as R12 does: the constraints of every triangle are recorded and
    anything loose settles); a loaded state is taken as it is.

    Parameters
    ----------
    sim : Simulation
        The simulation (a random removal needs its removal effect).
    tid : int, optional
        The triangle to remove; None draws one as R12 does.

    Returns
    -------
    int or None
        The id removed (None for an empty sample).

    Raises
    ------
    SceneError
        For a random removal without a removal effect.
    NoSuchTriangle
        When the state holds no triangle *tid*.

    Examples
    --------
    Triangle 10 recorded 4, whose top corner pokes into its lower edge
    (R9 records the smallest of its blockers, 4 and 5):

    >>> sim = new_simulation(solid(3, 3), seed=0)
    >>> remove_one(sim, 4), list(sim.state.unstable)
    (4, [10])
    """
    _need_simulation(sim, "remove_one")
    st = sim.state
    if tid is None:
        removal = sim.effect("removal")
        if removal is None:
            raise SceneError("this simulation has no removal effect: give the id to remove")
        _begin(sim)
        return removal.apply()
    _existing(sim, tid)
    _begin(sim)
    st.vacate(tid)
    st.remove(tid)
    if sim.events is not None:
        sim.events.append(("remove", tid))
    f = sim.effect("falling")
    if f is not None:
        f.invalidate()
    return tid


def settle(sim: Simulation) -> int:
    """Settle the unstable list (R11); returns the number of moves made.

    Parameters
    ----------
    sim : Simulation
        The simulation (it needs the falling effect).

    Returns
    -------
    int
        The moves of R8 made.

    Raises
    ------
    SceneError
        Without a falling effect.

    Examples
    --------
    A triangle held above another's hypotenuse: D onto its corner, then
    L (u = 0.25 < 0.5) down the slope to the floor, two moves.

    >>> sim = new_simulation(hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((1, 2), (1, 3), (0, 2))]),
    ...                      effects=["falling"], draws=[0.25])
    >>> settle(sim), len(sim.state.unstable), sim.state[1].vertices()[0]
    (2, 0, (Fraction(0, 1), Fraction(0, 1)))
    """
    _need_simulation(sim, "settle")
    falling = _falling(sim)
    before = falling.moves
    _begin(sim)
    sim.settle()
    return falling.moves - before


def iterate(sim: Simulation, n: int = 1) -> Simulation:
    """Run *n* initialisation iterations (R12: removal, settle, replenishment); returns *sim*.

    Parameters
    ----------
    sim : Simulation
        The simulation.
    n : int
        How many.

    Returns
    -------
    Simulation
        *sim*, to chain.

    Examples
    --------
    >>> iterate(new_simulation(solid(4, 4), seed=1), 10).iteration
    10
    """
    _need_simulation(sim, "iterate")
    sim.initialise(n)
    return sim


def one_pass(sim: Simulation) -> PassSummary:
    """One fracture pass (R17), settled and booked (R18); returns its summary.

    Parameters
    ----------
    sim : Simulation
        The simulation (it needs the fracture effect).

    Returns
    -------
    PassSummary
        ``pass``, ``stress``, ``n``, ``fractures``, ``triangles``,
        ``level_complete`` and ``first``.

    Examples
    --------
    >>> sim = new_simulation(solid(3, 3), seed=0, effects=["falling", "fracture"])
    >>> s = one_pass(sim); s["pass"], s["first"], s["fractures"], s["triangles"]
    (1, True, 1, 19)
    """
    _need_simulation(sim, "one_pass")
    sim.compress(passes=1)
    fracture = sim.effect("fracture")
    assert fracture is not None  # compress() raised without one
    return fracture.history[-1]


def compress(sim: Simulation, passes: int | None = None) -> str:
    """Run fracture passes until *passes* ran or a stop rule holds; returns why it stopped.

    Parameters
    ----------
    sim : Simulation
        The simulation (it needs the fracture effect).
    passes : int, optional
        The most passes to run; None runs until a stop rule of the fracture
        effect holds.

    Returns
    -------
    str
        ``"passes"``, ``"stress"``, ``"triangles"`` or ``"empty"``
        (:meth:`triclast.simulation.Simulation.compress`).

    Examples
    --------
    >>> sim = new_simulation(solid(3, 3), seed=0, effects=["falling", "fracture"], fracture={"max_triangles": 30})
    >>> compress(sim), len(sim.state) >= 30
    ('triangles', True)
    """
    _need_simulation(sim, "compress")
    return sim.compress(passes=passes)
