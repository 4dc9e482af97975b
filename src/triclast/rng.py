"""The contract random stream (MODEL.md R14) and the draw tape.

One stream of uniform doubles feeds every decision, in the order the rules
draw them.  The reference generator is numpy's PCG64 bit generator; each
draw takes the next 64-bit output ``raw`` and uses ``b = raw >> 11`` (53
bits), ``u = b * 2**-53``, which is what ``numpy.random.Generator.random``
returns.  Raw outputs are fetched in blocks for speed; the stream is the
same.

Examples
--------
>>> s = Stream(0)
>>> u = s.uniform("diagonal", 7)
>>> import numpy as np
>>> u == np.random.Generator(np.random.PCG64(0)).random()
True
>>> Stream(0, tape=True).uniform("remove", None) == u
True
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TypeAlias, TypedDict

import numpy as np

from triclast.errors import SceneError

# TapeRow and Listener are not in __all__: a signature shows what they stand for
__all__ = ["Stream", "ReplayStream", "Draw", "PURPOSES", "PCG64State", "Snapshot"]

_BLOCK = 1024
_SCALE = 2.0**-53

#: the decisions a draw can feed
PURPOSES = ("remove", "diagonal", "fracture")

#: One entry of a stream's tape: ``[index, b, purpose, subject]``, then the decision the draw fed (appended by
#: the engine: an id, a direction, True/False or None) and, for a fracture draw, a dict of what decided it.
TapeRow: TypeAlias = list[object]
#: A listener of :meth:`Stream.listen`: called as ``fn(index, b, purpose, subject)`` after every draw.
Listener: TypeAlias = Callable[[int, int, str, "int | None"], object]


class PCG64State(TypedDict):
    """The PCG64 state a run records: ``{"state": int, "inc": int}`` (128-bit integers; the increment odd).

    Attributes
    ----------
    state : int
        The bit generator's 128-bit state.
    inc : int
        Its increment, an odd 128-bit integer.

    Examples
    --------
    >>> st = Stream(0).initial_state
    >>> sorted(st) == sorted(PCG64State.__annotations__), st["inc"] % 2
    (True, 1)
    """

    state: int
    inc: int


class Snapshot(TypedDict):
    """What :meth:`Stream.snapshot` gives: the initial PCG64 state (None for a replayed stream) and the draws taken.

    Attributes
    ----------
    pcg64 : PCG64State or None
        The stream's state before its first draw; None for a
        :class:`ReplayStream`, which has none.
    drawn : int
        The number of draws taken so far (R14).

    Examples
    --------
    >>> ReplayStream([0.5]).snapshot() == Snapshot(pcg64=None, drawn=0)
    True
    """

    pcg64: PCG64State | None
    drawn: int


class Draw(tuple[int, int, str, "int | None", object]):
    """One recorded draw: (index, b, purpose, subject, outcome), with a name for each field.

    Parameters
    ----------
    iterable : iterable
        The five fields: the draw's index in the stream, the 53-bit integer
        b, its purpose (one of :data:`PURPOSES`), its subject (an id, or
        None), the decision it fed.

    Examples
    --------
    >>> d = Draw((4, 2**52, "diagonal", 7, "L"))
    >>> d.index, d.u, d.purpose, d.subject, d == (4, 2**52, "diagonal", 7, "L")
    (4, 0.5, 'diagonal', 7, True)
    """

    __slots__ = ()

    @property
    def index(self) -> int:  # type: ignore[override]  # a record's field on purpose, shadowing tuple.index
        """The draw's index in the stream."""
        return self[0]

    @property
    def bits(self) -> int:
        """The 53-bit integer b."""
        return self[1]

    @property
    def u(self) -> float:
        """The uniform double b / 2**53."""
        return self[1] * _SCALE

    @property
    def purpose(self) -> str:
        """What the draw decides (one of :data:`PURPOSES`)."""
        return self[2]

    @property
    def subject(self) -> int | None:
        """The id the draw decides about (None for a removal)."""
        return self[3]


class Stream:
    """The single stream of uniform doubles of a run (R14).

    Parameters
    ----------
    seed : int or None
        Seed for ``numpy.random.PCG64`` (through its SeedSequence).
    state : dict, optional
        Start instead from a PCG64 state ``{"state": int, "inc": int}``
        (as recorded in a run's files).
    drawn : int
        The draws already taken from that state: the stream starts after
        them (PCG64's ``advance``).
    tape : bool
        Record every draw as ``[index, b, purpose, subject]`` in
        ``tape``; the decision it fed is appended by the engine, and
        for a fracture draw what decided it (``{"c", "r", "pf"}``, or
        ``{"c", "r", "s"}`` on the first pass).

    Examples
    --------
    >>> a = Stream(5); us = [a.uniform("remove", None) for _ in range(3)]
    >>> b = Stream(state=Stream(5).initial_state, drawn=2)
    >>> b.uniform("remove", None) == us[2], b.drawn
    (True, 3)
    """

    def __init__(self, seed: int | np.integer | None = 0, *, state: Mapping[str, int] | None = None, drawn: int = 0,
                 tape: bool = False) -> None:
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise SceneError(f"seed must be a non-negative integer, got {seed!r}")
        self._bitgen = np.random.PCG64(seed)
        if state is not None:
            st = self._bitgen.state
            st["state"] = {"state": int(state["state"]), "inc": int(state["inc"])}
            st["has_uint32"] = 0
            st["uinteger"] = 0
            self._bitgen.state = st
        cur = self._bitgen.state["state"]
        #: the PCG64 state before the stream's first draw (what a file records, R14); None for a ReplayStream
        self.initial_state: PCG64State | None = {"state": int(cur["state"]), "inc": int(cur["inc"])}
        self.seed = seed
        self.drawn = 0
        self._buf: list[int] = []
        self._pos = 0
        self.tape: list[TapeRow] | None = [] if tape else None
        self._listeners: list[Listener] = []
        if drawn:
            self._bitgen.advance(drawn)
            self.drawn = drawn

    def _next_bits(self) -> int:
        if self._pos == len(self._buf):
            raw = self._bitgen.random_raw(_BLOCK)
            self._buf = (raw >> np.uint64(11)).tolist()
            self._pos = 0
        b = self._buf[self._pos]
        self._pos += 1
        self.drawn += 1
        return b

    def bits(self, purpose: str, subject: int | None) -> int:
        """The next 53-bit integer b (u = b / 2**53), recorded on the tape and told to the listeners.

        Parameters
        ----------
        purpose : str
            What the draw decides (one of :data:`PURPOSES`).
        subject : int or None
            The id it decides about (None for a removal).

        Returns
        -------
        int
            b, ``raw >> 11`` of the next 64-bit PCG64 output.

        Examples
        --------
        >>> import numpy as np
        >>> s = Stream(0, tape=True)
        >>> s.bits("remove", None) == int(np.random.PCG64(0).random_raw()) >> 11, s.tape[0][2:]
        (True, ['remove', None])
        """
        b = self._next_bits()
        if self.tape is not None:
            self.tape.append([self.drawn - 1, b, purpose, subject])
        if self._listeners:
            for fn in self._listeners:
                fn(self.drawn - 1, b, purpose, subject)
        return b

    def listen(self, fn: Listener) -> Listener:
        """Call ``fn(index, b, purpose, subject)`` after every draw; returns *fn*.

        The public hook for whoever needs to know when a draw happens (the
        golden recorder stamps each draw with the event it belongs to):
        nothing patches the stream.

        Parameters
        ----------
        fn : callable
            The listener.

        Returns
        -------
        callable
            *fn* (to hand to :meth:`unlisten`).

        Examples
        --------
        >>> s = Stream(0); seen = []
        >>> _ = s.listen(lambda i, b, purpose, subject: seen.append((i, purpose)))
        >>> _ = s.uniform("diagonal", 3); seen
        [(0, 'diagonal')]
        """
        self._listeners.append(fn)
        return fn

    def unlisten(self, fn: Listener) -> None:
        """Stop calling *fn* (see :meth:`listen`).

        Parameters
        ----------
        fn : callable
            A listener :meth:`listen` took.

        Returns
        -------
        None

        Examples
        --------
        >>> s = Stream(0); seen = []
        >>> fn = s.listen(lambda *draw: seen.append(draw[0]))
        >>> _ = s.uniform("remove", None); s.unlisten(fn); _ = s.uniform("remove", None); seen
        [0]
        """
        self._listeners.remove(fn)

    def uniform(self, purpose: str, subject: int | None) -> float:
        """The next u in [0, 1), recorded on the tape: what ``numpy.random.Generator.random`` returns (R14).

        Parameters
        ----------
        purpose : str
            What the draw decides (one of :data:`PURPOSES`).
        subject : int or None
            The id it decides about (None for a removal).

        Returns
        -------
        float
            u = b * 2**-53.

        Examples
        --------
        >>> import numpy as np
        >>> s, g = Stream(3), np.random.Generator(np.random.PCG64(3))
        >>> [s.uniform("fracture", k) for k in range(3)] == [g.random() for _ in range(3)]
        True
        """
        return self.bits(purpose, subject) * _SCALE

    def note(self, outcome: object, facts: dict[str, object] | None = None) -> None:
        """Attach the decision the last draw fed to its tape entry (and *facts*, what decided it); nothing without a tape.

        Parameters
        ----------
        outcome : object
            The decision (an id, a direction, True/False or None).
        facts : dict, optional
            What decided it (a fracture draw's ``{"c", "r", "pf"}``).

        Returns
        -------
        None

        Examples
        --------
        >>> s = Stream(0, tape=True); _ = s.uniform("fracture", 4)
        >>> s.note(True, {"c": 3, "r": 0, "pf": 0.5}); s.tape[0][2:]
        ['fracture', 4, True, {'c': 3, 'r': 0, 'pf': 0.5}]
        """
        if self.tape is not None:
            self.tape[-1].append(outcome)
            if facts is not None:
                self.tape[-1].append(facts)

    def snapshot(self) -> Snapshot:
        """What a saved state needs to resume the stream: initial state and draws taken.

        Returns
        -------
        Snapshot
            ``{"pcg64": {"state", "inc"}, "drawn": n}``; ``Stream(state=...,
            drawn=n)`` goes on from there.

        Examples
        --------
        >>> s = Stream(1); _ = s.uniform("remove", None)
        >>> snap = s.snapshot(); snap["drawn"]
        1
        >>> Stream(state=snap["pcg64"], drawn=snap["drawn"]).uniform("remove", None) == s.uniform("remove", None)
        True
        """
        assert self.initial_state is not None  # set by __init__ (a ReplayStream has its own snapshot)
        return {"pcg64": self.initial_state.copy(), "drawn": self.drawn}


class ReplayStream(Stream):
    """A stream that replays given draws instead of generating them.

    Used to replay a golden tape and, in tests, to script decisions.
    Running out of values raises SceneError.

    Parameters
    ----------
    values : iterable of int or float
        53-bit integers b, or floats u in [0, 1) that are exact multiples of
        2**-53.
    tape : bool
        Record the draws on a tape, as :class:`Stream` does.

    Examples
    --------
    >>> s = ReplayStream([0.25, 0.75])
    >>> s.uniform("diagonal", 1), s.uniform("diagonal", 1)
    (0.25, 0.75)
    >>> s.uniform("diagonal", 1)
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: the scripted stream ran out: the run asked for draw 3 of 2
    """

    def __init__(self, values: Iterable[int | float | np.integer], *, tape: bool = False) -> None:
        self.initial_state = None
        self.seed = None
        self.drawn = 0
        self.tape = [] if tape else None
        self._listeners = []
        bits: list[int] = []
        for v in values:
            if isinstance(v, float):
                b = v * 2.0**53
                if not (0 <= v < 1) or b != int(b):
                    raise SceneError(f"draw {v!r} is not a multiple of 2**-53 in [0, 1)")
                v = int(b)
            elif isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 0 <= v < 2**53:
                raise SceneError(f"draw {v!r} is neither a float u in [0, 1) nor a 53-bit integer b")
            bits.append(int(v))
        self._values = bits

    def _next_bits(self) -> int:
        if self.drawn >= len(self._values):
            raise SceneError(f"the scripted stream ran out: the run asked for draw {self.drawn + 1} of {len(self._values)}")
        b = self._values[self.drawn]
        self.drawn += 1
        return b

    def snapshot(self) -> Snapshot:
        """The draws taken; a replayed stream has no PCG64 state to record.

        Returns
        -------
        Snapshot
            ``{"pcg64": None, "drawn": n}``.

        Examples
        --------
        >>> s = ReplayStream([0.5, 0.25]); _ = s.uniform("remove", None)
        >>> s.snapshot()
        {'pcg64': None, 'drawn': 1}
        """
        return {"pcg64": None, "drawn": self.drawn}
