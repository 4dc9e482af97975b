"""Invariants of a state, checked exactly: no overlapping interiors, everything resting (R7, R11)."""

from __future__ import annotations

from triclast.errors import InvariantError
from triclast.kernel.sweep import DIRECTION_NAMES, Overlap, enter2, overlaps
from triclast.state import State

__all__ = ["overlapping_pairs", "unresting", "check_state"]


def overlapping_pairs(state: State, limit: int | None = None) -> list[tuple[int, int, int]]:
    """Pairs (a, b, ox) of triangles (a < b, or a == b with a nonzero image shift) whose interiors overlap (R7 forbids any).

    Exact: the index proposes, the supports decide.

    Parameters
    ----------
    state : State
        A state in the exact kernel's integers.
    limit : int, optional
        Stop after this many pairs (None: all).

    Returns
    -------
    list of (int, int, int)
        Each pair with ox, the shift (state's numbers) of b's image that
        overlaps a.

    Examples
    --------
    >>> st = State.solid(2, 1)
    >>> overlapping_pairs(st)
    []
    >>> _ = st.add((1, 0, 1, 1, 0, 0), r=0)          # a copy of triangle 0 on top of it
    >>> overlapping_pairs(st)
    [(0, 4, 0)]
    """
    out: list[tuple[int, int, int]] = []
    for t in state:
        s = t.s
        for b, ox in state.neighbours((s[0], s[2], s[1], s[3])):
            if (b.id > t.id or (b is t and ox > 0)) and overlaps(s, b.s, ox):
                out.append((t.id, b.id, ox))
                if limit and len(out) >= limit:
                    return out
    return out


def unresting(state: State) -> list[tuple[int, str]]:
    """The triangles that could still fall: each with a direction it is not blocked in (R7, R11).

    Parameters
    ----------
    state : State
        A state in the exact kernel's integers.

    Returns
    -------
    list of (int, str)
        ``(id, "D" | "L" | "R")``, one entry per free direction.

    Examples
    --------
    >>> unresting(State.solid(2, 2))
    []
    >>> st = State(4, 4); _ = st.add((1, 0, 1, 1, 0, 0)); _ = st.add((3, 2, 3, 3, 2, 2))   # the second in the air
    >>> unresting(st)
    [(1, 'D'), (1, 'L'), (1, 'R')]
    """
    out: list[tuple[int, str]] = []
    for t in state:
        s = t.s
        if s[2] == 0:
            continue
        h = max(s[1] - s[0], s[3] - s[2])
        cands = [(b, ox) for b, ox in state.neighbours((s[0] - h, s[2] - h, s[1] + h, s[3])) if b is not t]
        for d in range(3):
            blocked = False
            for b, ox in cands:
                try:
                    if enter2(s, b.s, ox, d) == 0:
                        blocked = True
                        break
                except Overlap:
                    blocked = True
                    break
            if not blocked:
                out.append((t.id, DIRECTION_NAMES[d]))
    return out


def check_state(state: State, resting: bool = True) -> None:
    """Raise :class:`~triclast.errors.InvariantError` when two interiors overlap or (with *resting*) a triangle could fall.

    Parameters
    ----------
    state : State
        A state in the exact kernel's integers.
    resting : bool
        Also check that every triangle rests (R11: after settling).

    Returns
    -------
    None

    Raises
    ------
    InvariantError
        Naming the first two triangles that overlap, or the first that can fall.

    Examples
    --------
    >>> st = State(4, 4); _ = st.add((1, 0, 1, 1, 0, 0)); _ = st.add((3, 2, 3, 3, 2, 2))   # the second in the air
    >>> check_state(st, resting=False)
    >>> check_state(st)
    Traceback (most recent call last):
    ...
    triclast.errors.InvariantError: triangle 1 is not blocked in direction D after settling
    """
    pairs = overlapping_pairs(state, limit=1)
    if pairs:
        a, b, ox = pairs[0]
        raise InvariantError(f"interiors of triangles {a} and {b} overlap")
    if resting:
        bad = unresting(state)
        if bad:
            tid, d = bad[0]
            raise InvariantError(f"triangle {tid} is not blocked in direction {d} after settling")
