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

from triclast.errors import SceneError
>>> u == np.random.Generator(np.random.PCG64(0)).random()
True
>>> Stream(0, tape=True).uniform("remove", None) == u
True
"""

from __future__ import annotations

import numpy as np

from triclast.errors import SceneError

__all__ = ["Stream", "ReplayStream", "Draw", "PURPOSES"]

_BLOCK = 1024
_SCALE = 2.0**-53

#: the decisions a draw can feed
PURPOSES = ("remove", "diagonal", "fracture")


class Draw(tuple):
    """One recorded draw: (index, b, purpose, subject, outcome)."""

    __slots__ = ()

    index = property(lambda self: self[0])
    bits = property(lambda self: self[1])
    u = property(lambda self: self[1] * _SCALE)
    purpose = property(lambda self: self[2])
    subject = property(lambda self: self[3])


class Stream:
    """The single stream of uniform doubles of a run.

    Parameters
    ----------
    seed : int or None
        Seed for ``numpy.random.PCG64`` (through its SeedSequence).
    state : dict, optional
        Start instead from a PCG64 state ``{"state": int, "inc": int}``
        (as recorded in a run's files), with ``drawn`` draws already taken.
    tape : bool
        Record every draw as ``[index, b, purpose, subject]`` in
        ``tape``; the decision it fed is appended by the engine, and
        for a fracture draw what decided it (``{"c", "r", "pf"}``, or
        ``{"c", "r", "s"}`` on the first pass).
    """

    def __init__(self, seed=0, *, state=None, drawn=0, tape=False):
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise SceneError(f"seed must be a non-negative integer, got {seed!r}")
        self._bitgen = np.random.PCG64(seed)
        if state is not None:
            st = self._bitgen.state
            st["state"] = {"state": int(state["state"]), "inc": int(state["inc"])}
            st["has_uint32"] = 0
            st["uinteger"] = 0
            self._bitgen.state = st
        st = self._bitgen.state["state"]
        self.initial_state = {"state": int(st["state"]), "inc": int(st["inc"])}
        self.seed = seed
        self.drawn = 0
        self._buf = []
        self._pos = 0
        self.tape = [] if tape else None
        self._listeners = []
        if drawn:
            self._bitgen.advance(drawn)
            self.drawn = drawn

    def _next_bits(self):
        if self._pos == len(self._buf):
            raw = self._bitgen.random_raw(_BLOCK)
            self._buf = (raw >> np.uint64(11)).tolist()
            self._pos = 0
        b = self._buf[self._pos]
        self._pos += 1
        self.drawn += 1
        return b

    def bits(self, purpose, subject):
        """The next 53-bit integer b (u = b / 2**53), recorded on the tape and told to the listeners."""
        b = self._next_bits()
        if self.tape is not None:
            self.tape.append([self.drawn - 1, b, purpose, subject])
        if self._listeners:
            for fn in self._listeners:
                fn(self.drawn - 1, b, purpose, subject)
        return b

    def listen(self, fn):
        """Call ``fn(index, b, purpose, subject)`` after every draw; returns *fn*.

        The public hook for whoever needs to know when a draw happens (the
        golden recorder stamps each draw with the event it belongs to):
        nothing patches the stream.

        >>> s = Stream(0); seen = []
        >>> _ = s.listen(lambda i, b, purpose, subject: seen.append((i, purpose)))
        >>> _ = s.uniform("diagonal", 3); seen
        [(0, 'diagonal')]
        """
        self._listeners.append(fn)
        return fn

    def unlisten(self, fn):
        """Stop calling *fn* (see :meth:`listen`)."""
        self._listeners.remove(fn)

    def uniform(self, purpose, subject):
        """The next u in [0, 1), recorded on the tape."""
        return self.bits(purpose, subject) * _SCALE

    def note(self, outcome, facts=None):
        """Attach the decision the last draw fed to its tape entry (and *facts*, a dict of what decided it)."""
        if self.tape is not None:
            self.tape[-1].append(outcome)
            if facts is not None:
                self.tape[-1].append(facts)

    def snapshot(self):
        """What a saved state needs to resume the stream: initial state and draws taken."""
        return {"pcg64": dict(self.initial_state), "drawn": self.drawn}


class ReplayStream(Stream):
    """A stream that replays given draws instead of generating them.

    *values* are 53-bit integers b (or floats u in [0, 1) that are exact
    multiples of 2**-53).  Used to replay a golden tape and, in tests, to
    script decisions.  Running out of values raises SceneError.

    >>> s = ReplayStream([0.25, 0.75])
    >>> s.uniform("diagonal", 1), s.uniform("diagonal", 1)
    (0.25, 0.75)
    """

    def __init__(self, values, *, tape=False):
        self.initial_state = None
        self.seed = None
        self.drawn = 0
        self.tape = [] if tape else None
        self._listeners = []
        bits = []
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

    def _next_bits(self):
        if self.drawn >= len(self._values):
            raise SceneError(f"the scripted stream ran out: the run asked for draw {self.drawn + 1} of {len(self._values)}")
        b = self._values[self.drawn]
        self.drawn += 1
        return b

    def snapshot(self):
        return {"pcg64": None, "drawn": self.drawn}
