"""Random removal, the first half of an initialisation iteration (R12)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from triclast.effects.base import Host
    from triclast.rng import Stream
    from triclast.simulation import Event
    from triclast.state import State

__all__ = ["Removal"]


class Removal:
    """Remove one triangle chosen uniformly, and vacate it (R12, R10).

    The index is ``k = (b n) >> 53`` for the draw's 53-bit integer b, which
    is ``floor(u n)`` computed exactly (the float product can round up).
    It takes no parameters; ``removed`` counts the triangles it removed.

    Examples
    --------
    >>> from triclast.simulation import Simulation
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> removal = Simulation(st, seed=1, effects=[Removal()]).effect("removal")
    >>> removal.apply(), len(st), removal.removed
    (4, 7, 1)
    """

    #: the effect's name, in a scene and in :meth:`~triclast.simulation.Simulation.effect` (:class:`~triclast.effects.base.Effect`)
    name = "removal"

    def __init__(self) -> None:
        #: the state it removes from (None until :meth:`attach`)
        self.state: State = None  # type: ignore[assignment]  # None until attach(), which Simulation.add calls at once
        #: the stream of R14 it draws from (None until :meth:`attach`)
        self.stream: Stream | None = None
        #: the event log it appends to (None when none is kept)
        self.events: list[Event] | None = None
        self.removed = 0

    def attach(self, sim: Host) -> None:
        """Take the state, the stream and the event log from the host (called once).

        Parameters
        ----------
        sim : Host
            A :class:`~triclast.simulation.Simulation` (a detached host has no stream to draw from).

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> sim = Simulation(State.solid(2, 2), seed=1)
        >>> r = Removal(); r.attach(sim); r.stream is sim.stream
        True
        """
        self.state = sim.state
        self.stream = sim.stream
        self.events = sim.events

    def apply(self) -> int | None:
        """Remove one triangle; returns its id (None for an empty sample).

        The removed triangle is vacated first (R10): what rested on it goes on the unstable list.

        Returns
        -------
        int or None
            The id removed.

        Examples
        --------
        >>> from triclast.simulation import Simulation
        >>> from triclast.state import State
        >>> from triclast.effects.falling import Falling
        >>> st = State.solid(2, 2); Falling.detached(st).record_all()     # every triangle's constraints (R9)
        >>> removal = Simulation(st, seed=3, effects=[Removal()], events=True).effect("removal")
        >>> removal.apply(), removal.events, list(st.unstable)            # 4 and 6 were blocked by 0
        (0, [('remove', 0)], [4, 6])
        """
        st = self.state
        n = len(st)
        if n == 0:
            return None
        # None only on a detached host, where a draw raises AttributeError (effects.base.Detached)
        stream: Stream = self.stream  # type: ignore[assignment]
        b = stream.bits("remove", n)
        k = (b * n) >> 53
        tid = st.nth_id(k)
        stream.note(tid)
        st.vacate(tid)
        st.remove(tid)
        self.removed += 1
        if self.events is not None:
            self.events.append(("remove", tid))
        return tid
