"""Random removal, the first half of an initialisation iteration (R12)."""

from __future__ import annotations

__all__ = ["Removal"]


class Removal:
    """Remove one triangle chosen uniformly, and vacate it (R12, R10).

    The index is ``k = (b n) >> 53`` for the draw's 53-bit integer b, which
    is ``floor(u n)`` computed exactly (the float product can round up).
    """

    name = "removal"

    def __init__(self):
        self.state = None
        self.stream = None
        self.events = None
        self.removed = 0

    def attach(self, sim):
        self.state = sim.state
        self.stream = sim.stream
        self.events = sim.events

    def apply(self):
        """Remove one triangle; returns its id (None for an empty sample)."""
        st = self.state
        n = len(st)
        if n == 0:
            return None
        b = self.stream.bits("remove", n)
        k = (b * n) >> 53
        tid = st.nth_id(k)
        self.stream.note(tid)
        st.vacate(tid)
        st.remove(tid)
        self.removed += 1
        if self.events is not None:
            self.events.append(("remove", tid))
        return tid
