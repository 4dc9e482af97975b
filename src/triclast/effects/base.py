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
    :class:`~triclast.simulation.Simulation`.  A structural type
    (:class:`typing.Protocol`): nothing is made of it.

    Parameters
    ----------
    *args, **kwargs
        Not taken: a protocol is not instantiated.

    Examples
    --------
    >>> from triclast.simulation import Simulation
    >>> from triclast.state import State
    >>> hosts = [Simulation(State.solid(2, 2), seed=1), Detached(State.solid(2, 2))]
    >>> [(len(h.state), h.stream is None) for h in hosts]
    [(8, False), (8, True)]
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
    """The protocol of an effect: a name and an attach hook.

    A structural type (:class:`typing.Protocol`): the effects of
    :mod:`triclast.effects` are Effects without deriving from it.

    Parameters
    ----------
    *args, **kwargs
        Not taken: a protocol is not instantiated.

    Attributes
    ----------
    name : str
        The effect's name, in a scene and in
        :meth:`~triclast.simulation.Simulation.effect`: ``"removal"``,
        ``"falling"``, ``"replenishment"``, ``"fracture"``.

    Examples
    --------
    >>> from triclast.effects import build_effects
    >>> [(e.name, callable(e.attach)) for e in build_effects(["removal", "falling"])]
    [('removal', True), ('falling', True)]
    """

    name: str

    def attach(self, sim: Simulation) -> None:
        """Take the state, the stream and the event log from *sim* (called once).

        Parameters
        ----------
        sim : Simulation
            The host (a :class:`Detached` one for the effects that run without a simulation).

        Examples
        --------
        >>> from triclast.effects.falling import Falling
        >>> from triclast.state import State
        >>> f = Falling(); host = Detached(State.solid(2, 2))
        >>> f.attach(host); f.state is host.state
        True
        """


@dataclass
class Detached:
    """A host for an effect outside a simulation: a state, no stream, no event log.

    Parameters
    ----------
    state : State
        The state the effect reads and writes.
    stream : None
        A detached effect draws nothing (a draw raises AttributeError).
    events : None
        No event log is kept.

    Examples
    --------
    >>> from triclast.effects.falling import Falling
    >>> from triclast.state import State
    >>> host = Detached(State.solid(2, 2)); f = Falling(); f.attach(host)
    >>> f.maxfall(host.state[5], 0), host.events
    ((0, 1), None)
    """

    state: State
    stream: None = None
    events: None = None

    def effect(self, name: str) -> None:
        """No effect is switched on in a detached host.

        Parameters
        ----------
        name : str
            An effect's name.

        Returns
        -------
        None
            Always.

        Examples
        --------
        >>> from triclast.state import State
        >>> Detached(State.solid(2, 2)).effect("fracture") is None
        True
        """
        return None
