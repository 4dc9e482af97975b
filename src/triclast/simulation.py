"""The simulation: a state, the effects switched on, and reporters.

Examples
--------
>>> from triclast.state import State
>>> from triclast.effects import Falling, Removal, Replenishment
>>> sim = Simulation(State.solid(4, 4), seed=1,
...                  effects=[Removal(), Falling(), Replenishment("/")])
>>> sim.initialise(20)
>>> sim.iteration, len(sim.state) > 0
(20, True)
>>> sim.check()      # no overlaps, everything resting
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from fractions import Fraction
from typing import TYPE_CHECKING, Literal, TypeAlias, overload

from triclast.effects.base import ORDER as _ORDER
from triclast.effects.ramp import LevelPoint, PassSummary
from triclast.errors import SceneError
from triclast.rng import Stream

if TYPE_CHECKING:
    from triclast.effects import Falling, Fracture, Removal, Replenishment
    from triclast.effects.base import Effect
    from triclast.io import StateDict
    from triclast.state import State

__all__ = ["Simulation", "Reporter", "Event", "MoveEvent", "RestEvent", "RemoveEvent", "AddEvent", "SplitEvent",
           "IterationEvent", "PassEvent", "LevelEvent"]

#: ``("move", id, direction, drop, scale)``: one move of R8, the drop in the state's numbers at that scale
#: (an int over ``2**scale`` for a native kernel; a kernel's own number at scale 0 otherwise)
MoveEvent: TypeAlias = "tuple[Literal['move'], int, int, int | Fraction | float, int]"
#: ``("rest", id, (D, L, R))``: the constraints recorded (R9)
RestEvent: TypeAlias = "tuple[Literal['rest'], int, tuple[int, int, int]]"
#: ``("remove", id)``: the removal of R12 (or one by hand)
RemoveEvent: TypeAlias = "tuple[Literal['remove'], int]"
#: ``("add", ids)``: a fresh row (R12)
AddEvent: TypeAlias = "tuple[Literal['add'], list[int]]"
#: ``("split", id, a, b)``: a fracture's split into the children a and b (R4)
SplitEvent: TypeAlias = "tuple[Literal['split'], int, int, int]"
#: ``("iteration", n)``: the end of initialisation iteration n
IterationEvent: TypeAlias = "tuple[Literal['iteration'], int]"
#: ``("pass", summary)``: the end of a compression pass
PassEvent: TypeAlias = "tuple[Literal['pass'], PassSummary]"
#: ``("level", point)``: a completed level
LevelEvent: TypeAlias = "tuple[Literal['level'], LevelPoint]"
#: one entry of a simulation's ``events`` (its first item names its kind)
Event: TypeAlias = "MoveEvent | RestEvent | RemoveEvent | AddEvent | SplitEvent | IterationEvent | PassEvent | LevelEvent"


class Reporter:
    """Base class of reporters: a consumer that says what it needs.

    Subclasses override the hooks they use.  ``needs`` names the measures
    a reporter asks for (``"layers"``, ``"subsample"``, ``"coordination"``,
    ``"loads"``: the load paths of R22-R25, computed beside the fair share);
    the simulation computes only those.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> class Count(Reporter):
    ...     needs = ("layers",)
    ...     def __init__(self):
    ...         self.calls = []
    ...     def on_start(self, sim):
    ...         self.calls.append("start")
    ...     def on_iteration(self, sim):
    ...         self.calls.append(sim.iteration)
    >>> rep = Count()
    >>> sim = Scene(nx=3, ny=3).build_simulation(reporters=[rep]); sim.initialise(2)
    >>> rep.calls, sim.needs("layers"), sim.needs("loads")
    (['start', 1, 2], True, False)
    """

    #: the measures a reporter asks for ("layers", "subsample", "coordination", "loads", ...)
    needs: tuple[str, ...] = ()

    def on_start(self, sim: Simulation) -> None:
        """Called once, when the simulation starts (after the start's settling, before the first iteration).

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> class Start(Reporter):
        ...     def on_start(self, sim):
        ...         print("start:", len(sim.state), "triangles")
        >>> sim = Scene(nx=3, ny=3).build_simulation(reporters=[Start()])
        >>> sim.initialise(1); sim.initialise(1)        # the run starts once
        start: 18 triangles
        """

    def on_iteration(self, sim: Simulation) -> None:
        """Called at the end of every initialisation iteration (R12), after its removal, settling and rows.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports (``sim.iteration`` is the iteration just ended).

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> class Each(Reporter):
        ...     def on_iteration(self, sim):
        ...         print("iteration", sim.iteration)
        >>> Scene(nx=3, ny=3).build_simulation(reporters=[Each()]).initialise(2)
        iteration 1
        iteration 2
        """

    def on_pass_start(self, sim: Simulation) -> None:
        """Called at the start of every compression pass, before its fracture draws.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> class Before(Reporter):
        ...     def on_pass_start(self, sim):
        ...         print("pass", sim.effect("fracture").passes + 1, "starts with", len(sim.state))
        >>> sim = Scene(nx=3, ny=3, m=3, a=3).build_simulation(reporters=[Before()])
        >>> sim.compress(2)
        pass 1 starts with 18
        pass 2 starts with 19
        'passes'
        """

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        """Called at the end of every compression pass (R17), after its settling and the ramp's step.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : PassSummary
            What the pass did (its stress, fractures, triangles).

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> class After(Reporter):
        ...     def on_pass(self, sim, summary):
        ...         print(summary["pass"], summary["fractures"], summary["level_complete"])
        >>> Scene(nx=3, ny=3, m=3, a=3).build_simulation(reporters=[After()]).compress(2)
        1 1 False
        2 0 True
        'passes'
        """

    def on_level(self, sim: Simulation, point: LevelPoint) -> None:
        """Called after :meth:`on_pass` when the pass completed a stress level (R18).

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        point : LevelPoint
            The compression curve's point of that level.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> class Levels(Reporter):
        ...     def on_level(self, sim, point):
        ...         print("level", point["level"], "after pass", point["pass"], point["triangles"], "triangles")
        >>> Scene(nx=3, ny=3, m=3, a=3).build_simulation(reporters=[Levels()]).compress(3)
        level 0 after pass 2 19 triangles
        level 1 after pass 3 19 triangles
        'passes'
        """

    def on_finish(self, sim: Simulation) -> None:
        """Called once by :meth:`Simulation.finish`, when the run is over.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> class End(Reporter):
        ...     def on_finish(self, sim):
        ...         print("done after", sim.iteration, "iterations")
        >>> sim = Scene(nx=3, ny=3).build_simulation(reporters=[End()]); sim.initialise(3); sim.finish()
        done after 3 iterations
        """


class Simulation:
    """Run only the effects that were added, in the contract's order.

    Parameters
    ----------
    state : State
    seed : int, optional
        Seed of the PCG64 stream (ignored when *stream* is given).
    stream : Stream, optional
    effects : sequence
        Effect objects (removal, falling, replenishment, fracture); each is
        attached to this simulation.  Missing effects are simply not run.
    reporters : sequence of Reporter
    events : bool
        Keep an event log in ``events`` (removals, moves, rests, rows,
        splits, and the end of every iteration, pass and level), with the
        state it starts from in :attr:`events_start`.
    tape : bool
        Record every random draw with its purpose (``stream.tape``); with
        *events* too, :attr:`draw_events` holds for each draw the number of
        events logged before it (the event it belongs to).

    Notes
    -----
    One initialisation iteration (:meth:`initialise`, R12)::

        removal.apply()            # if on: draw u, remove triangle k, vacate it
        falling.settle()           # if on: empty the unstable list (R11)
        replenishment.apply()      # if on: fresh rows while top <= H - 1, settle
        for each reporter: on_iteration(sim)

    One compression pass (:meth:`compress`, R17-R18)::

        for each reporter: on_pass_start(sim)
        fracture.run_pass()        # C at the pass start, one draw per triangle,
                                   # splits in id order (vacate, children listed)
        falling.settle()           # if on
        fracture.ramp()            # level complete when 50 B < n: record, s *= 1.01
        for each reporter: on_pass(sim, summary) [and on_level(sim, point)]

    Examples
    --------
    >>> from triclast.state import State
    >>> from triclast.effects import Falling, Fracture, Removal, Replenishment
    >>> sim = Simulation(State.solid(3, 3), seed=2, events=True,
    ...                  effects=[Fracture(m=3, a=3), Replenishment("/"), Falling(), Removal()])
    >>> [e.name for e in sim.effects]                          # the contract's order, whatever the order given
    ['removal', 'falling', 'replenishment', 'fracture']
    >>> sim.initialise(4); sim.compress(2), sim.iteration, sim.events[-1][0]
    ('passes', 4, 'level')
    """

    def __init__(self, state: State, seed: int = 0, *, stream: Stream | None = None, effects: Iterable[Effect] = (),
                 reporters: Iterable[Reporter] = (), events: bool = False, tape: bool = False) -> None:
        #: the state the effects change
        self.state = state
        #: the PCG64 stream every draw comes from (R14), with its tape when *tape*
        self.stream = stream if stream is not None else Stream(seed, tape=tape)
        log: list[Event] = []
        #: the event log (``("move", id, dir, drop, scale)``, ...), when *events*; None otherwise
        self.events: list[Event] | None = log if events else None
        #: the state the event log starts from (state-file dict), when events are kept
        self.events_start: StateDict | None = None
        #: for each draw, the number of events logged before it (events and tape kept)
        self.draw_events: list[int] | None = None
        if events:
            from triclast.io import state_to_dict

            self.events_start = state_to_dict(state.exact())
            if self.stream.tape is not None:
                at: list[int] = []
                self.draw_events = at
                self.stream.listen(lambda index, b, purpose, subject: at.append(len(log)))
        #: initialisation iterations done (R12)
        self.iteration = 0
        self._effects: dict[str, Effect] = {}
        #: the reporters, called in this order at each hook
        self.reporters = list(reporters)
        self._started = False
        for e in sorted(effects, key=_rank):
            self.add(e)

    def add(self, effect: Effect) -> None:
        """Switch an effect on: attach it to this simulation (its loop runs effects in the contract's order).

        Parameters
        ----------
        effect : Effect
            A removal, falling, replenishment or fracture effect (one of each).

        Returns
        -------
        None

        Raises
        ------
        SceneError
            For an object that is not an effect, or a second effect of a kind.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling, Fracture
        >>> sim = Simulation(State.solid(3, 3), effects=[Falling()])
        >>> sim.add(Fracture(m=3, a=3, max_passes=1)); sim.compress()
        'passes'
        >>> sim.add(Falling())
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: effect 'falling' added twice
        """
        name = getattr(effect, "name", None)
        if name not in _ORDER:
            raise SceneError(f"{effect!r} is not an effect (its name must be one of {', '.join(_ORDER)})")
        if name in self._effects:
            raise SceneError(f"effect {name!r} added twice")
        self._effects[name] = effect
        effect.attach(self)

    @overload
    def effect(self, name: Literal["removal"]) -> Removal | None: ...
    @overload
    def effect(self, name: Literal["falling"]) -> Falling | None: ...
    @overload
    def effect(self, name: Literal["replenishment"]) -> Replenishment | None: ...
    @overload
    def effect(self, name: Literal["fracture"]) -> Fracture | None: ...
    @overload
    def effect(self, name: str) -> Effect | None: ...

    def effect(self, name: str) -> Effect | None:
        """The effect called *name*, or None when it is switched off.

        Parameters
        ----------
        name : str
            ``"removal"``, ``"falling"``, ``"replenishment"`` or ``"fracture"``.

        Returns
        -------
        Effect or None
            The effect.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling
        >>> sim = Simulation(State.solid(3, 3), effects=[Falling()])
        >>> sim.effect("falling").name, sim.effect("fracture")
        ('falling', None)
        """
        return self._effects.get(name)

    @property
    def started(self) -> bool:
        """Whether the run has started (constraints recorded, see :meth:`start` and :meth:`resume`)."""
        return self._started

    @property
    def effects(self) -> list[Effect]:
        """The effects switched on, in the contract's order (removal, falling, replenishment, fracture)."""
        return [self._effects[n] for n in _ORDER if n in self._effects]

    def needs(self, what: str) -> bool:
        """True when some reporter asked for the measure *what* (what the effects compute only then).

        Parameters
        ----------
        what : str
            A measure's name (``"layers"``, ``"loads"``, ...).

        Returns
        -------
        bool
            Whether a reporter's ``needs`` names it.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.reporters import LoadShares
        >>> sim = Simulation(State.solid(3, 3), reporters=[LoadShares()])
        >>> sim.needs("loads"), sim.needs("layers")
        (True, False)
        """
        return any(what in r.needs for r in self.reporters)

    def __repr__(self) -> str:
        from triclast.display import simulation_text

        return simulation_text(self)

    def _repr_svg_(self) -> str:
        """Jupyter: the sample with a summary caption (see :func:`triclast.display.simulation_svg`)."""
        from triclast.display import simulation_svg

        return simulation_svg(self)

    def _start(self) -> None:
        if not self._started:
            self._started = True
            falling = self.effect("falling")
            if falling is not None:
                falling.record_all()
                falling.settle()
            for r in self.reporters:
                r.on_start(self)

    def start(self) -> None:
        """Record the constraints of every triangle (ascending id, R12) and settle anything loose.

        Triangles that hold constraints already (a state read from a file)
        keep them.  :meth:`initialise` and :meth:`compress` start a run that
        has not started.  Reporters get ``on_start``.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling
        >>> sim = Simulation(State.solid(2, 2), effects=[Falling()])
        >>> sim.start(); sim.started, sim.state[4].cons
        (True, (0, 1, 0))
        """
        self._start()

    def resume(self, iteration: int | None = None) -> None:
        """Continue a run from its state as it is: no constraints recorded, nothing settled first.

        A state read back mid-run (a checkpoint, a snapshot an engine
        author wants to step from) carries its recorded constraints and
        unstable list; recording afresh could pick other blockers and change
        what R10 vacates.  Reporters get no ``on_start``.

        Parameters
        ----------
        iteration : int, optional
            The initialisation iterations already done (None keeps the count).

        Returns
        -------
        None

        Raises
        ------
        SceneError
            For an iteration that is not an integer >= 0.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling
        >>> sim = Simulation(State.solid(2, 2), effects=[Falling()])
        >>> sim.resume(iteration=40); sim.started, sim.iteration, sim.state[4].cons
        (True, 40, None)
        """
        if iteration is not None:
            if isinstance(iteration, bool) or not isinstance(iteration, int) or iteration < 0:
                raise SceneError(f"iteration must be a non-negative integer, got {iteration!r}")
            self.iteration = iteration
        self._started = True

    def initialise(self, iterations: int, progress: Callable[[Simulation], object] | None = None) -> None:
        """Run *iterations* initialisation iterations (R12): removal, settling, replenishment, reporters.

        Parameters
        ----------
        iterations : int
            How many (>= 0).
        progress : callable, optional
            Called as ``progress(sim)`` after every iteration.

        Returns
        -------
        None

        Raises
        ------
        SceneError
            For a count that is not an integer >= 0.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling, Removal, Replenishment
        >>> sim = Simulation(State.solid(3, 3), seed=1, effects=[Removal(), Falling(), Replenishment("/")])
        >>> seen = []; sim.initialise(3, progress=lambda s: seen.append(len(s.state)))
        >>> sim.iteration, seen
        (3, [17, 16, 15])
        """
        if not isinstance(iterations, int) or iterations < 0:
            raise SceneError(f"iterations must be a non-negative integer, got {iterations!r}")
        self._start()
        removal = self.effect("removal")
        falling = self.effect("falling")
        replenish = self.effect("replenishment")
        reporters = self.reporters
        for _ in range(iterations):
            if removal is not None:
                removal.apply()
            if falling is not None:
                falling.settle()
            if replenish is not None:
                replenish.apply()
            self.iteration += 1
            if self.events is not None:
                self.events.append(("iteration", self.iteration))
            for r in reporters:
                r.on_iteration(self)
            if progress is not None:
                progress(self)

    def compress(self, passes: int | None = None, progress: Callable[[Simulation], object] | None = None) -> str:
        """Run compression passes (R17-R18) until *passes* ran or a stop rule of the fracture effect holds.

        Parameters
        ----------
        passes : int, optional
            The most passes to run in this call.  None runs until one of
            the fracture effect's stop rules (max_passes, max_stress,
            max_triangles) holds; it is an error when there is none.
        progress : callable, optional
            Called as ``progress(sim)`` after every pass.

        Returns
        -------
        str
            Why the call ended: ``"passes"`` (this call's *passes*, or the
            effect's max_passes), ``"stress"``, ``"triangles"`` or
            ``"empty"`` (see :meth:`triclast.effects.ramp.Ramp.stop_reason`).

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling
        >>> from triclast.effects.fracture import Fracture
        >>> sim = Simulation(State.solid(3, 3), seed=0, effects=[Falling(), Fracture(m=3, a=3, max_triangles=20)])
        >>> sim.compress()
        'triangles'
        >>> len(sim.state) >= 20, sim.effect("fracture").curve[0]["fractures"]
        (True, 1)
        """
        fracture = self.effect("fracture")
        if fracture is None:
            raise SceneError("this simulation has no fracture effect to compress with")
        if passes is not None and (isinstance(passes, bool) or not isinstance(passes, int) or passes < 0):
            raise SceneError(f"passes must be a non-negative integer or None, got {passes!r}")
        if passes is None and not fracture.has_stop_rule():
            raise SceneError("compress() needs a number of passes or a stop rule (max_passes, max_stress, max_triangles)")
        self._start()
        falling = self.effect("falling")
        reporters = self.reporters
        done = 0
        while True:
            reason = fracture.stop_reason()
            if reason is not None:
                return reason
            if passes is not None and done >= passes:
                return "passes"
            for r in reporters:
                r.on_pass_start(self)
            fracture.run_pass()
            if falling is not None:
                falling.settle()
            summary, point = fracture.ramp()
            done += 1
            if self.events is not None:
                self.events.append(("pass", summary))
            for r in reporters:
                r.on_pass(self, summary)
            if point is not None:
                if self.events is not None:
                    self.events.append(("level", point))
                for r in reporters:
                    r.on_level(self, point)
            if progress is not None:
                progress(self)

    def settle(self, strict: bool = True) -> None:
        """Settle the unstable list now (R11).

        Parameters
        ----------
        strict : bool
            Without a falling effect: an error when True, nothing when False.

        Returns
        -------
        None

        Raises
        ------
        SceneError
            When *strict* and there is no falling effect.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling
        >>> sim = Simulation(State.solid(2, 2), effects=[Falling()]); sim.start()
        >>> _ = sim.state.remove(0); sim.state.vacate(0); sim.settle()
        >>> sim.state.unstable, sim.check()
        (deque([]), None)
        >>> Simulation(State.solid(2, 2)).settle()
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: this simulation has no falling effect to settle with
        """
        falling = self.effect("falling")
        if falling is None:
            if strict:
                raise SceneError("this simulation has no falling effect to settle with")
            return
        falling.settle()

    def finish(self) -> None:
        """End the run: every reporter's ``on_finish``.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.state import State
        >>> class End(Reporter):
        ...     def on_finish(self, sim):
        ...         print("finished")
        >>> Simulation(State.solid(2, 2), reporters=[End()]).finish()
        finished
        """
        for r in self.reporters:
            r.on_finish(self)

    def check(self) -> None:
        """Check the invariants: no two interiors overlap, every triangle rests (R7, R11).

        Exact, O(n) queries; resting is checked only with a falling effect.

        Returns
        -------
        None

        Raises
        ------
        InvariantError
            Naming the triangles.

        Examples
        --------
        >>> from triclast.state import State
        >>> from triclast.effects import Falling
        >>> Simulation(State.solid(2, 2), effects=[Falling()]).check()
        >>> st = State(4, 4); _ = st.add((1, 2, 1, 3, 0, 2))           # in the air
        >>> Simulation(st).check()                                      # no falling effect: resting is not asked
        >>> Simulation(st, effects=[Falling()]).check()
        Traceback (most recent call last):
        ...
        triclast.errors.InvariantError: triangle 0 is not blocked in direction D after settling
        """
        from triclast.invariants import check_state

        check_state(self.state.exact(), resting=self.effect("falling") is not None)


def _rank(effect: Effect) -> int:
    name = getattr(effect, "name", None)
    return _ORDER.index(name) if name in _ORDER else len(_ORDER)
