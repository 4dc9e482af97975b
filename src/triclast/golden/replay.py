"""Replaying a run from its start and its event log, with every move checked against the geometry."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import NoReturn, Self, cast

from triclast.effects.falling import Falling
from triclast.errors import InvariantError
from triclast.golden.format import Event, frac
from triclast.kernel.sweep import DIRECTION_NAMES
from triclast.state import State

__all__ = ["Replayer"]

_DIR = {name: d for d, name in enumerate(DIRECTION_NAMES)}


class Replayer:
    """Rebuild a run's states from its start and its event log, without any kinematics.

    Removals remove, moves translate by the logged exact drop, rows and
    splits add the logged ids.  Before each move the exact maxfall of the
    triangle in the logged direction is computed and must equal the logged
    drop; it also names the blocker (R9's smallest id, -1 for the floor;
    the floor when it and a triangle end the fall at the same drop).  So a
    replayed log is checked against the geometry at every step.  A split
    gives the vertices of its children (R4, normalised by R3), and when the
    event carries ``vertices`` they must be those.

    Parameters
    ----------
    state : State
        The start of the run (the scene's state before the first event).
    pattern : str
        The sample's pattern (for rows added by replenishment).

    Examples
    --------
    >>> from triclast.scene import build_hand_made
    >>> st = build_hand_made(4, 4, [((2, 3), (2, 4), (1, 3))])
    >>> rp = Replayer(st)
    >>> rp.apply({"k": "move", "id": 0, "dir": "D", "drop": "3/1"})
    {'blocker': -1, 'p': ['2/1', '0/1']}
    >>> rp.apply({"k": "move", "id": 0, "dir": "D", "drop": "1/1"})
    Traceback (most recent call last):
    ...
    triclast.errors.InvariantError: event 1: triangle 0 moves D by 1/1 but its maxfall is 0/1
    """

    def __init__(self, state: State, pattern: str = "/") -> None:
        self.state = state
        self.pattern = pattern
        # the engine's own maxfall and move, on this state alone (no stream, no log)
        self.falling = Falling.detached(state)
        self.index = 0

    def _fail(self, msg: str) -> NoReturn:
        raise InvariantError(f"event {self.index}: {msg}")

    def apply(self, ev: Event) -> Event:
        """Apply one decoded event; returns extra facts ({"blocker", "p"} for a move, {"vertices"} for a split, else {}).

        Parameters
        ----------
        ev : Event
            The next event of the log (its keys checked, :func:`triclast.golden.format.check_events`).

        Returns
        -------
        Event
            A move's ``blocker`` (R9's smallest id, -1 the floor) and ``p``
            (its P after the move), a split's children's ``vertices``; else empty.

        Raises
        ------
        triclast.errors.InvariantError
            The event does not fit the state: a triangle that does not
            exist, a drop that is not the maxfall (R7), ids or vertices that
            are not the ones the rules give (R4, R5).

        Examples
        --------
        >>> from triclast.scene import build_hand_made
        >>> rp = Replayer(build_hand_made(4, 4, [((2, 3), (2, 4), (1, 3))]))
        >>> rp.apply({"k": "split", "id": 0, "children": [1, 2]})["vertices"][0]   # A: P at the hypotenuse midpoint (R4)
        ['3/2', '7/2', '2/1', '3/1', '2/1', '4/1']
        >>> rp.apply({"k": "remove", "id": 0})
        Traceback (most recent call last):
        ...
        triclast.errors.InvariantError: event 1: remove of triangle 0, which does not exist
        """
        st = self.state
        kind = ev["k"]
        info: Event = {}
        try:
            if kind == "remove":
                st.remove(ev["id"])
            elif kind == "move":
                info = self._move(ev)
            elif kind == "add":
                ids = st.add_row(st.H - 1, self.pattern)
                if ids != list(ev["ids"]):
                    self._fail(f"the added row has ids {ids}, the log says {ev['ids']}")
            elif kind == "split":
                tid = ev["id"]
                a, b = st.split(tid, enqueue=False)
                if [a.id, b.id] != list(ev["children"]):
                    self._fail(f"triangle {tid} splits into {a.id}, {b.id}, the log says {ev['children']}")
                kids = [[frac(x) for p in t.vertices() for x in p] for t in (a, b)]
                if "vertices" in ev and [[frac(Fraction(x)) for x in c] for c in ev["vertices"]] != kids:
                    self._fail(f"triangle {tid} splits into A = {kids[0]}, B = {kids[1]}, the log says {ev['vertices']}")
                info = {"vertices": cast("list[list[str | float]]", kids)}
            elif kind == "rest":
                t = st[ev["id"]]
                st.record(t, cast("tuple[int, int, int]", tuple(ev["cons"])))  # [D, L, R]: three ints (check_events)
        except KeyError as exc:
            self._fail(f"{kind} of triangle {exc.args[0]}, which does not exist")
        self.falling.invalidate()
        self.index += 1
        return info

    def _move(self, ev: Event) -> Event:
        st = self.state
        t = st[ev["id"]]
        d = _DIR[ev["dir"]]
        drop = Fraction(ev["drop"])
        while (drop * 2 * st.one).denominator != 1:
            st.rescale(1)
        want2 = int(drop * 2 * st.one)
        got2, blocker = self.falling.maxfall(t, d)
        if got2 != want2:
            self._fail(f"triangle {t.id} moves {ev['dir']} by {frac(drop)} but its maxfall is {frac(Fraction(got2, 2 * st.one))}")
        self.falling.move(t, d, want2)
        st.reindex(t)
        p = t.vertices()[0]
        return {"blocker": blocker, "p": [frac(p[0]), frac(p[1])]}

    def run(self, events: Sequence[Event], stop: int | None = None) -> Self:
        """Apply events[index:stop]; returns self.

        Parameters
        ----------
        events : sequence of Event
            The whole event log; replay goes on from ``index``.
        stop : int or None
            The event to stop before; None: the end of the log.

        Returns
        -------
        Replayer
            Itself, at event *stop* (its ``state`` the state just before it).

        Examples
        --------
        >>> from triclast.scene import build_hand_made
        >>> log = [{"k": "move", "id": 0, "dir": "D", "drop": "3/1"}, {"k": "remove", "id": 0}]
        >>> rp = Replayer(build_hand_made(4, 4, [((2, 3), (2, 4), (1, 3))])).run(log, 1)
        >>> rp.index, rp.state[0].vertices()[0], len(rp.run(log).state)
        (1, (Fraction(2, 1), Fraction(0, 1)), 0)
        """
        stop = len(events) if stop is None else stop
        while self.index < stop:
            self.apply(events[self.index])
        return self


