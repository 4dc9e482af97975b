"""Replenishment with fresh rows at the top of the sample (R12)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from triclast.errors import RunawayError, SceneError
from triclast.state import PATTERNS

if TYPE_CHECKING:
    from triclast.simulation import Event, Simulation
    from triclast.state import State

__all__ = ["Replenishment"]


class Replenishment:
    r"""While the highest point is <= H - 1, add a row in [0, W] x [H - 1, H] and settle.

    Parameters
    ----------
    pattern : {"/", "\\"}
        How the fresh squares are split (the sample's pattern, R5).

    Raises
    ------
    triclast.errors.SceneError
        An unknown pattern.

    Examples
    --------
    >>> from triclast.effects.falling import Falling
    >>> from triclast.simulation import Simulation
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> for tid in (4, 5, 6, 7):                       # the top row gone: the top is at H - 1
    ...     _ = st.remove(tid)
    >>> rep = Simulation(st, seed=1, effects=[Falling(), Replenishment()]).effect("replenishment")
    >>> rep.apply(), len(st), st.top() // st.one
    (1, 8, 2)
    """

    #: the effect's name, in a scene and in :meth:`~triclast.simulation.Simulation.effect` (:class:`~triclast.effects.base.Effect`)
    name = "replenishment"

    def __init__(self, pattern: str = "/") -> None:
        if pattern not in PATTERNS:
            raise SceneError(f"pattern must be '/' or '\\\\', not {pattern!r}")
        self.pattern = pattern
        #: the state it adds rows to (None until :meth:`attach`)
        self.state: State = None  # type: ignore[assignment]  # None until attach(), which Simulation.add calls at once
        #: the simulation it is attached to (None until :meth:`attach`)
        self.sim: Simulation = None  # type: ignore[assignment]  # as state
        #: the event log it appends to (None when none is kept)
        self.events: list[Event] | None = None
        self.rows = 0

    def attach(self, sim: Simulation) -> None:
        r"""Take the simulation (it settles the fresh rows through it), its state and its event log (called once).

        Parameters
        ----------
        sim : Simulation
            The simulation.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> sim = Simulation(State.solid(2, 2), seed=1)
        >>> rep = Replenishment("\\"); rep.attach(sim); rep.state is sim.state
        True
        """
        self.sim = sim
        self.state = sim.state
        self.events = sim.events

    def apply(self) -> int:
        """Add rows until the top exceeds H - 1; returns the number of rows added.

        Each row's triangles go on the unstable list and settle (R11) before
        the top is tested again (R12).

        Returns
        -------
        int
            Rows added (0 when the top is already above H - 1).

        Raises
        ------
        triclast.errors.RunawayError
            More than H rows in one call: the kernel lets triangles pass through each other.

        Examples
        --------
        >>> from triclast.effects.falling import Falling
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> sim = Simulation(State.solid(2, 2), seed=1, effects=[Falling(), Replenishment()])
        >>> sim.effect("replenishment").apply()            # the solid array reaches H already
        0
        """
        st = self.state
        added = 0
        while not st.reaches_above((st.H - 1) * st.one):  # top() <= H - 1, read from the index's top rows
            ids = st.add_row(st.H - 1, self.pattern)
            for tid in ids:
                st.push(tid)
            if self.events is not None:
                self.events.append(("add", ids))
            # each row settles before the next test of the top (R12), if falling is on
            self.sim.settle(strict=False)
            added += 1
            self.rows += 1
            # Rows stop once the top passes H - 1: every triangle then lies in [0, H - 1],
            # which holds an area of W (H - 1) at most, and each row adds W.  More than H
            # rows means triangles passed through each other (a kernel that forgives
            # overlaps): an error, not an endless loop.
            if added > st.H:
                raise RunawayError(f"replenishment added {added} rows in one iteration and the top is still below "
                                   f"H - 1 = {st.H - 1}: the geometry lets triangles pass through each other "
                                   f"(accuracy mode {st.kernel.name})")
        return added
