"""The fracture effect: passes at a ramped stress (R15-R18).

A pass computes C for every triangle from the state at its start
(:class:`~triclast.effects.coordination.Coordination`, through the state's
kernel), draws one u per triangle in ascending id
(:func:`~triclast.effects.weibull.decide`), splits what broke (R4, R10,
:meth:`~triclast.state.State.split`), and after settling books the pass on
the ramp (:class:`~triclast.effects.ramp.Ramp`, R18).
:class:`Fracture` is the effect a :class:`~triclast.simulation.Simulation`
runs in :meth:`~triclast.simulation.Simulation.compress`.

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
from typing import TYPE_CHECKING, TypedDict, cast

from triclast.effects.coordination import Coordination
from triclast.effects.loads import FAIR_SHARE, LOAD_PATHS, LoadPaths, validate_stress_rule
from triclast.effects.ramp import (
    LevelMeasure,
    LevelPoint,
    PassSummary,
    Ramp,
    RampDict,
    decode_point,
    encode_point,
    validate_stops,
)
from triclast.effects.weibull import decide, validate_weibull
from triclast.errors import SceneError
from triclast.kernel.contact import EPS

if TYPE_CHECKING:
    from triclast.rng import Stream
    from triclast.simulation import Event, Simulation
    from triclast.state import State

__all__ = ["Fracture", "FractureProgress"]


class FractureProgress(TypedDict):
    """What :meth:`Fracture.progress` gives a checkpoint (JSON-ready) and :meth:`Fracture.restore` reads back (a :class:`typing.TypedDict`).

    Attributes
    ----------
    ramp : RampDict
        The ramp's progress (:meth:`~triclast.effects.ramp.Ramp.to_dict`).
    history : list of dict
        Every pass summary so far, :func:`~triclast.effects.ramp.encode_point` of each.
    c_computed, c_saved : int
        The coordination numbers computed and reused so far.

    Examples
    --------
    >>> from triclast.simulation import Simulation
    >>> from triclast.state import State
    >>> fr = Fracture(m=3, a=3); sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])
    >>> _ = fr.run_pass(); _ = fr.ramp()
    >>> p: FractureProgress = fr.progress()
    >>> sorted(p), p["ramp"]["passes"], p["c_computed"]
    (['c_computed', 'c_saved', 'history', 'ramp'], 1, 16)
    """

    ramp: RampDict
    history: list[dict[str, object]]
    c_computed: int
    c_saved: int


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
    stress_rule : {"fair-share", "load-paths"}
        What stress a triangle feels (R21): the macroscopic stress itself
        (the default, R16 as written), or its local stress, the load it
        carries down the load paths over its width (R22-R27,
        :mod:`triclast.effects.loads`).
    unit_weight : float
        Self-weight per unit area of the load paths (default 0: none).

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
    loads : LoadPaths or None
        The load paths at the start of the last pass: made when the stress
        rule is ``load-paths``, or when a reporter needs ``"loads"`` (then
        computed beside the fair share, deciding nothing).
    fractured : list of int
        The ids that fractured in the last pass.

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

    #: the effect's name, in a scene and in :meth:`~triclast.simulation.Simulation.effect` (:class:`~triclast.effects.base.Effect`)
    name = "fracture"

    def __init__(
        self,
        m: float,
        a: float,
        s0: float = 1.0,
        eps: Fraction | int | str = EPS,
        *,
        max_passes: int | None = None,
        max_stress: float | None = None,
        max_triangles: int | None = None,
        stress: float | None = None,
        incremental: bool = True,
        stress_rule: str = FAIR_SHARE,
        unit_weight: float = 0.0,
    ) -> None:
        self.m, self.a, self.s0 = validate_weibull(m, a, s0)
        self.stress_rule, self.unit_weight = validate_stress_rule(stress_rule, unit_weight)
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
        #: the state whose triangles it fractures (None until :meth:`attach`)
        self.state: State = None  # type: ignore[assignment]  # None until attach(), which Simulation.add calls at once
        #: the stream of R14 it draws its fracture stresses from (None until :meth:`attach`)
        self.stream: Stream = None  # type: ignore[assignment]  # as state
        #: the event log it appends to (None when none is kept)
        self.events: list[Event] | None = None
        #: the simulation it is attached to (None until :meth:`attach`)
        self.sim: Simulation | None = None
        #: the coordination numbers of R15 it reads, cached between passes (None until :meth:`attach`)
        self.contacts: Coordination | None = None
        self.coordination: dict[int, int] = {}
        self.history: list[PassSummary] = []
        self.loads: LoadPaths | None = None
        self.fractured: list[int] = []
        self._pending: tuple[float | None, int, list[int], bool] | None = None

    def __repr__(self) -> str:
        rule = "" if self.stress_rule == FAIR_SHARE else f" {self.stress_rule}"
        return (f"<Fracture m={self.m:g} a={self.a:g} s0={self.s0:g} eps={self.eps}{rule} passes={self.passes} "
                f"stress={self.stress}>")

    def attach(self, sim: Simulation) -> None:
        """Take the simulation, its state, stream and event log; make the contact graph (and the load paths under ``load-paths``).

        Parameters
        ----------
        sim : Simulation
            The simulation (called once, when the effect is added).

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3, stress_rule="load-paths")
        >>> sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])      # add() attaches it
        >>> fr.state is sim.state, fr.contacts is not None, fr.loads is not None
        (True, True, True)
        """
        self.sim = sim
        self.state = sim.state
        self.stream = sim.stream
        self.events = sim.events
        self.contacts = Coordination(sim.state, self.eps, self.incremental)
        if self.stress_rule == LOAD_PATHS:
            self.loads = LoadPaths(sim.state, self.unit_weight, self.incremental, self.contacts)

    # ------------------------------------------------------------- progress
    @property
    def stress(self) -> float | None:
        """The stress of the next pass (None before the first pass)."""
        return self._ramp.stress

    @stress.setter
    def stress(self, value: float | None) -> None:
        if value is not None:
            if isinstance(value, bool) or not isinstance(value, (int, float, Fraction)):
                raise SceneError(f"stress must be a number, got {value!r}")
            value = float(value)
            if not (math.isfinite(value) and value > 0):
                raise SceneError(f"stress must be finite and > 0, got {value!r}")
        self._ramp.stress = value

    @property
    def passes(self) -> int:
        """Passes run in this compression."""
        return self._ramp.passes

    @property
    def level(self) -> int:
        """Completed levels (the index of the current one)."""
        return self._ramp.level

    @property
    def curve(self) -> list[LevelPoint]:
        """The compression curve: one point per completed level (R18)."""
        return self._ramp.curve

    @property
    def fractures(self) -> int:
        """Fractures in this compression."""
        return self._ramp.fractures

    @property
    def c_computed(self) -> int:
        """Coordination numbers computed (triangles whose contacts were tested)."""
        return self.contacts.computed if self.contacts else 0

    @property
    def c_saved(self) -> int:
        """Coordination numbers reused from the cache instead of computed."""
        return self.contacts.saved if self.contacts else 0

    def stop_reason(self) -> str | None:
        """Why the compression must stop before another pass, or None (:meth:`~triclast.effects.ramp.Ramp.stop_reason`).

        Returns
        -------
        {"passes", "stress", "triangles", "empty"} or None
            The stop rule that holds.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3, max_passes=1); sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])
        >>> fr.stop_reason()
        >>> _ = fr.run_pass(); _ = fr.ramp(); fr.stop_reason()
        'passes'
        """
        return self._ramp.stop_reason(len(self.state), self.max_passes, self.max_stress, self.max_triangles)

    def has_stop_rule(self) -> bool:
        """Whether any of the three stop rules (passes, stress, triangles) is set.

        Returns
        -------
        bool
            False when only an empty sample would stop the compression.

        Examples
        --------
        >>> Fracture(m=3, a=3).has_stop_rule(), Fracture(m=3, a=3, max_stress=2.0).has_stop_rule()
        (False, True)
        """
        return self.max_passes is not None or self.max_stress is not None or self.max_triangles is not None

    # ------------------------------------------------------------ checkpoint
    def progress(self) -> FractureProgress:
        """What a checkpoint needs to continue this compression (between passes only).

        The coordination cache is not part of it: C is exact, so a resumed
        run recomputes every C once at its first pass and finds the same
        numbers (only :attr:`c_computed` and :attr:`c_saved`, counts of
        work done, differ from an uninterrupted run).

        Returns
        -------
        FractureProgress
            The ramp, the pass history and the counts, JSON-ready.

        Raises
        ------
        triclast.errors.SceneError
            A pass is half done (:meth:`run_pass` without :meth:`ramp`).

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3); sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])
        >>> _ = fr.run_pass(); _ = fr.ramp()
        >>> p = fr.progress(); p["ramp"]["passes"], p["history"][0]["fractures"]
        (1, 1)
        """
        if self._pending is not None:
            raise SceneError("a pass is half done (run_pass without ramp); checkpoint between passes")
        return {
            "ramp": self._ramp.to_dict(),
            "history": [encode_point(h) for h in self.history],
            "c_computed": self.c_computed,
            "c_saved": self.c_saved,
        }

    def restore(self, progress: FractureProgress) -> None:
        """Continue the compression :meth:`progress` described (call after attaching).

        Parameters
        ----------
        progress : FractureProgress
            What :meth:`progress` gave (read back from a checkpoint).

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3); _ = Simulation(State.solid(4, 2), seed=0, effects=[fr])
        >>> _ = fr.run_pass(); _ = fr.ramp()
        >>> again = Fracture(m=3, a=3); _ = Simulation(State.solid(4, 2), seed=0, effects=[again])
        >>> again.restore(fr.progress())
        >>> again.passes, again.stress == fr.stress, again.history == fr.history
        (1, True, True)
        """
        self._ramp = Ramp.from_dict(progress["ramp"])
        # a checkpoint's history is what progress() wrote of PassSummaries (the file's hash vouches for it)
        self.history = [cast(PassSummary, decode_point(h)) for h in progress["history"]]
        if self.contacts is not None:
            self.contacts.computed = int(progress["c_computed"])
            self.contacts.saved = int(progress["c_saved"])

    # ----------------------------------------------------------------- pass
    def update_coordination(self) -> dict[int, int]:
        """C of every triangle from the current state (R15); returns {id: C}.

        Returns
        -------
        dict of int to int
            The coordination numbers, also kept as ``coordination``.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3); _ = Simulation(State.solid(4, 2), seed=0, effects=[fr])
        >>> c = fr.update_coordination(); c[0], len(c)
        (7, 16)
        """
        assert self.contacts is not None  # attach() made it
        self.coordination = self.contacts.update()
        return self.coordination

    def update_loads(self) -> LoadPaths | None:
        """The load paths from the current state (R22-R26), when the rule or a reporter asks for them; else None.

        Returns
        -------
        LoadPaths or None
            The load paths, brought up to date.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fair = Fracture(m=3, a=3); _ = Simulation(State.solid(4, 2), seed=0, effects=[fair])
        >>> paths = Fracture(m=3, a=3, stress_rule="load-paths"); _ = Simulation(State.solid(4, 2), seed=0, effects=[paths])
        >>> fair.update_loads(), paths.update_loads()
        (None, <LoadPaths 16 triangles, to floor 4, updates 1>)
        """
        if self.loads is None:
            if self.sim is None or not self.sim.needs("loads"):
                return None
            self.loads = LoadPaths(self.state, self.unit_weight, self.incremental, self.contacts)
        self.loads.update()
        return self.loads

    def run_pass(self) -> list[int]:
        """Decide and split one pass (R17); the caller settles, then calls :meth:`ramp`.

        Returns
        -------
        list of int
            The ids that fractured, ascending.

        Raises
        ------
        triclast.errors.SceneError
            The previous pass has not been booked.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3); sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])
        >>> fr.run_pass(), len(sim.state)                  # the first pass breaks the weakest triangle (R17)
        ([11], 17)
        """
        if self._pending is not None:
            raise SceneError("the previous pass has not been booked: call ramp() after settling")
        st = self.state
        coord = self.update_coordination()
        tris = st.tris
        items = [(tid, t.r, coord[tid]) for tid, t in tris.items()]
        n = len(items)
        first = self.stress is None
        local: list[tuple[float, float, Fraction]] | None = None
        loads = self.update_loads()
        if loads is not None and self.stress_rule == LOAD_PATHS:
            factors, terms, lam = loads.factors, loads.weight_terms, loads.load
            local = [(factors[tid], terms.get(tid, 0.0), lam[tid]) for tid in tris]
        stress, ids = decide(self.stream, items, self.stress, self.m, self.a, self.s0, local)
        self.fractured = ids
        self._ramp.stress = stress
        gens = [tris[tid].r for tid in ids]
        for tid in ids:
            self._split(tid)
        self._pending = (stress, n, gens, first)
        return ids

    def _split(self, tid: int) -> None:
        a, b = self.state.split(tid)
        if self.events is not None:
            self.events.append(("split", tid, a.id, b.id))

    def ramp(self) -> tuple[PassSummary, LevelPoint | None]:
        """Book the pass after settling (R18); returns (summary, point or None).

        The summary holds ``pass`` (1, 2, ...), ``level``, ``stress``, ``n``
        (triangles at the pass start), ``fractures`` (B), ``triangles``
        (after settling), ``level_complete`` and ``first``; ``coordination``
        ({C: count}) too when a reporter needs it.  The point of a
        completed level holds ``level``, ``pass``, ``stress``,
        ``void_ratio`` (exact Fraction, the sub-sample after the pass),
        ``triangles``, ``fractures``, ``by_generation`` ({r: count},
        r the generation that broke) and ``passes`` (in the level).

        Returns
        -------
        summary : PassSummary
            The pass's summary, also appended to ``history``.
        point : LevelPoint or None
            The compression curve's point when the pass completes a level.

        Raises
        ------
        triclast.errors.SceneError
            No pass to book (:meth:`run_pass` first).

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> fr = Fracture(m=3, a=3); sim = Simulation(State.solid(4, 2), seed=0, effects=[fr])
        >>> _ = fr.run_pass(); summary, point = fr.ramp()
        >>> summary["fractures"], summary["first"], summary["level_complete"], point
        (1, True, False, None)
        """
        if self._pending is None:
            raise SceneError("no pass to book: call run_pass() first")
        stress, n, gens, first = self._pending
        self._pending = None
        summary, point = self._ramp.end_pass(stress, n, gens, len(self.state), first, self._measure)
        if self.sim is not None and self.sim.needs("coordination"):
            hist: dict[int, int] = {}
            for c in self.coordination.values():
                hist[c] = hist.get(c, 0) + 1
            summary["coordination"] = dict(sorted(hist.items()))
        self.history.append(summary)
        return summary, point

    def _measure(self, stress: float, by_generation: dict[int, int]) -> LevelMeasure:
        from triclast.measures import subsample_void_ratio

        return {"void_ratio": subsample_void_ratio(self.state.exact())}
