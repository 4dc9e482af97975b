"""What an effect is, and how a tool runs one without a simulation.

An effect is an object with a ``name`` (one of :data:`ORDER`) and an
``attach(sim)`` hook.  :class:`~triclast.simulation.Simulation` calls
``attach`` once, in the contract's order, when the effect is added; there
the effect takes what it needs from the simulation (``sim.state``, and
through it ``state.kernel``, the one geometry it may ask; ``sim.stream``;
``sim.events``) and nothing else.  An effect reads and writes the state
through the state's methods and never reaches into another effect; the
simulation calls it in its loop (see :class:`~triclast.simulation.Simulation`).

A tool that needs one engine step (a replayer checking a logged drop, a
picture of a sweep) does not copy the step: it attaches the effect to a
:class:`Detached` host, a state with no stream and no event log, and calls
the effect's own method.

Examples
--------
>>> from triclast.effects.falling import Falling
>>> from triclast.state import State
>>> f = Falling.detached(State.solid(2, 2))
>>> f.maxfall(f.state[5], 0)          # blocked at once by triangle 1
(0, 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from triclast.rng import Stream
    from triclast.simulation import Event, Simulation
    from triclast.state import State

__all__ = ["Effect", "Host", "Detached", "ORDER"]

#: the effects a simulation can switch on, in the order its loop runs them
ORDER = ("removal", "falling", "replenishment", "fracture")


class Host(Protocol):
    """What an effect may take from its host: a :class:`~triclast.simulation.Simulation` or a :class:`Detached` one.

    An effect that runs detached (removal, falling) accepts any host in its
    ``attach``; one that needs more of its simulation (replenishment
    settles through it, fracture asks what its reporters need) takes a
    :class:`~triclast.simulation.Simulation`.
    """

    @property
    def state(self) -> State:
        """The state the effect reads and writes."""

    @property
    def stream(self) -> Stream | None:
        """The stream of R14 (None on a detached host: it draws nothing)."""

    @property
    def events(self) -> list[Event] | None:
        """The event log (None when none is kept)."""


class Effect(Protocol):
    """The protocol of an effect: a name and an attach hook."""

    name: str

    def attach(self, sim: Simulation) -> None:
        """Take the state, the stream and the event log from *sim* (called once)."""


@dataclass
class Detached:
    """A host for an effect outside a simulation: a state, no stream, no event log.

    Attributes
    ----------
    state : State
    stream : None
        A detached effect draws nothing (a draw raises AttributeError).
    events : None
    """

    state: State
    stream: None = None
    events: None = None

    def effect(self, name: str) -> None:
        """No effect is switched on in a detached host."""
        return None
