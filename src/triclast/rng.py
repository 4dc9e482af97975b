"""The contract random stream (MODEL.md R14) and the draw tape.

One stream of uniform doubles feeds every decision, in the order the rules
draw them.  The reference generator is numpy's PCG64 bit generator; each
draw takes the next 64-bit output ``raw`` and uses ``b = raw >> 11`` (53
bits), ``u = b * 2**-53``, which is what ``numpy.random.Generator.random``
returns.

The generator is written out here in integers (PCG64's 128-bit LCG step
and XSL-RR output, and numpy's SeedSequence for an integer seed), so a
short run never imports numpy, which costs more than a thousand
iterations; a stream that has drawn many numbers hands its state to
numpy's PCG64 and fetches raw outputs in blocks from then on.  Both give
numpy's stream, number for number (tests/test_r13_r14_measures_and_stream.py
checks seeds, states, advances and the hand-over against numpy).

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

from triclast.errors import SceneError

__all__ = ["Stream", "ReplayStream", "Draw", "PURPOSES", "pcg64_seed_state", "pcg64_advance"]

_BLOCK = 1024
_SCALE = 2.0**-53
#: draws made in Python before the stream moves to numpy's blocks (about numpy's import time)
SWITCH = 1 << 17

_M32 = 0xFFFFFFFF
_M64 = (1 << 64) - 1
_M128 = (1 << 128) - 1
#: PCG64's multiplier (numpy's PCG_DEFAULT_MULTIPLIER_128)
MULTIPLIER = 0x2360ED051FC65DA44385DF649FCCF645


def pcg64_seed_state(seed):
    """The PCG64 (state, inc) that ``numpy.random.PCG64(seed)`` starts from, for an integer seed >= 0.

    numpy's SeedSequence (pool of four 32-bit words, its hashmix and mix),
    four 64-bit words of it, then PCG's setseq seeding.

    >>> import numpy as np
    >>> st = np.random.PCG64(7).state["state"]
    >>> pcg64_seed_state(7) == (st["state"], st["inc"])
    True
    """
    ent = [seed & _M32]
    n = seed >> 32
    while n:
        ent.append(n & _M32)
        n >>= 32
    h = 0x43B0D7E5

    def hashmix(v):
        nonlocal h
        v = (v ^ h) & _M32
        h = (h * 0x931E8875) & _M32
        v = (v * h) & _M32
        return v ^ (v >> 16)

    def mix(x, y):
        r = (0xCA01F9DD * x - 0x4973F715 * y) & _M32
        return r ^ (r >> 16)

    pool = [hashmix(ent[i] if i < len(ent) else 0) for i in range(4)]
    for i in range(4):
        for j in range(4):
            if i != j:
                pool[j] = mix(pool[j], hashmix(pool[i]))
    for i in range(4, len(ent)):
        for j in range(4):
            pool[j] = mix(pool[j], hashmix(ent[i]))
    hb = 0x8B51F9DD
    words = []
    for i in range(8):
        v = pool[i % 4] ^ hb
        hb = (hb * 0x58F38DED) & _M32
        v = (v * hb) & _M32
        words.append(v ^ (v >> 16))
    w = [words[2 * i] | (words[2 * i + 1] << 32) for i in range(4)]
    initstate, initseq = (w[0] << 64) | w[1], (w[2] << 64) | w[3]
    inc = ((initseq << 1) | 1) & _M128
    st = (inc + initstate) & _M128  # state 0, one step, plus initstate
    return (st * MULTIPLIER + inc) & _M128, inc


def pcg64_advance(state, inc, delta):
    """The PCG64 state *delta* steps on (what ``PCG64.advance(delta)`` does), in O(log delta)."""
    am, ap, cm, cp = 1, 0, MULTIPLIER, inc
    while delta > 0:
        if delta & 1:
            am = (am * cm) & _M128
            ap = (ap * cm + cp) & _M128
        cp = ((cm + 1) * cp) & _M128
        cm = (cm * cm) & _M128
        delta >>= 1
    return (am * state + ap) & _M128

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
        :attr:`tape`; the decision it fed is appended by the engine, and
        for a fracture draw what decided it (``{"c", "r", "pf"}``, or
        ``{"c", "r", "s"}`` on the first pass).
    """

    def __init__(self, seed=0, *, state=None, drawn=0, tape=False):
        self._np = None  # numpy's PCG64 once the stream has moved to it
        if state is not None:
            s, inc = int(state["state"]), int(state["inc"])
            if not (0 <= s <= _M128 and 0 <= inc <= _M128 and inc & 1):
                # let numpy say what it thinks of such a state
                import numpy as np

                bg = np.random.PCG64(seed)
                st = bg.state
                st["state"] = {"state": s, "inc": inc}
                st["has_uint32"] = 0
                st["uinteger"] = 0
                bg.state = st
                st = bg.state["state"]
                s, inc = int(st["state"]), int(st["inc"])
        elif isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0:
            s, inc = pcg64_seed_state(seed)
        else:
            # anything but a plain seed (None: fresh entropy; a sequence): numpy's own SeedSequence
            import numpy as np

            st = np.random.PCG64(seed).state["state"]
            s, inc = int(st["state"]), int(st["inc"])
        self._s = s
        self._inc = inc
        self.initial_state = {"state": s, "inc": inc}
        self.seed = seed
        self.drawn = 0
        self._mine = 0  # draws made here, in Python
        self._buf = []
        self._pos = 0
        self.tape = [] if tape else None
        self._listeners = []
        if drawn:
            self._s = pcg64_advance(s, inc, drawn)
            self.drawn = drawn

    def _next_bits(self):
        if self._np is None:
            if self._mine < SWITCH:
                # one PCG64 step and its XSL-RR output, b = raw >> 11
                s = self._s = (self._s * MULTIPLIER + self._inc) & _M128
                x = ((s >> 64) ^ s) & _M64
                r = s >> 122
                self._mine += 1
                self.drawn += 1
                return (((x >> r) | (x << (64 - r))) & _M64) >> 11
            self._to_numpy()
        if self._pos == len(self._buf):
            import numpy as np

            raw = self._np.random_raw(_BLOCK)
            self._buf = (raw >> np.uint64(11)).tolist()
            self._pos = 0
        b = self._buf[self._pos]
        self._pos += 1
        self.drawn += 1
        return b

    def _to_numpy(self):
        """Hand the current state to numpy's PCG64 and draw in blocks from now on."""
        import numpy as np

        bg = np.random.PCG64(0)
        st = bg.state
        st["state"] = {"state": self._s, "inc": self._inc}
        st["has_uint32"] = 0
        st["uinteger"] = 0
        bg.state = st
        self._np = bg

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
                    raise ValueError(f"{v!r} is not a multiple of 2**-53 in [0, 1)")
                v = int(b)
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
