"""Building a State by hand: triangles checked one by one and pair by pair, and a run's bookkeeping.

:func:`build_hand_made` is what a scene's ``sample.triangles`` and a state
file's triangles go through (:func:`triclast.hand_made` and
:func:`triclast.io.state_from_dict` call it); :func:`set_bookkeeping` gives
the state the recorded constraints, unstable list and next id a run leaves.
Both sit below :mod:`triclast.scene` and :mod:`triclast.io`, which re-use
them, so that reading a state file never needs the scene machinery.

Examples
--------
>>> st = build_hand_made(4, 2, [((1, 0), (1, 1), (0, 0))])
>>> len(st), st[0].r
(1, 0)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction

from triclast.errors import SceneError, shown
from triclast.kernel import dyadic
from triclast.kernel.sweep import overlaps
from triclast.kernel.triangle import generation, shape_error
from triclast.state import MAX_ID, State

__all__ = ["build_hand_made", "set_bookkeeping", "Coordinate", "Point", "HandTriangle"]

#: one coordinate as a user writes it: an int, a Fraction, a dyadic decimal or a 'num/den' string (float: a dyadic one)
Coordinate = int | Fraction | float | str

#: a point [x, y]
Point = Sequence[Coordinate]

#: a hand-made triangle (P, Q, R), each a point [x, y] (every part checked by :func:`build_hand_made`)
HandTriangle = Sequence[object]


def _point(name: str, p: object) -> tuple[Fraction, Fraction]:
    if not isinstance(p, (list, tuple)) or len(p) != 2:
        raise SceneError(f"{name} must be a pair [x, y], got {shown(p)}")
    try:
        return dyadic.parse(p[0]), dyadic.parse(p[1])
    except ValueError as exc:
        raise SceneError(f"{name}: {exc}") from None


def _is_id(v: object, lowest: int = 0) -> bool:
    # bool is an int in Python: True would silently stand for triangle 1
    return isinstance(v, int) and not isinstance(v, bool) and v >= lowest


def set_bookkeeping(state: State, *, constraints: Mapping[int | str, Sequence[int]] | None = None,
                    unstable: Sequence[int] | None = None, next_id: int | None = None) -> None:
    """Give a state the bookkeeping a run leaves: recorded constraints, the unstable list, the next id.

    Parameters
    ----------
    state : State
        Changed in place.
    constraints : dict id -> (D, L, R), optional
        Ids may be ints or their decimal strings (as in a state file);
        each constraint is FLOOR (-1) or an id below the next id (R9).
    unstable : list of int, optional
        First to be taken first (R11); an id need not exist any more (a
        triangle removed or split: R11 skips it), but it must have been
        used (below the next id).
    next_id : int, optional
        At least one above every id in use (ids are never reused, R5).

    Raises
    ------
    SceneError
        Naming what is wrong.

    Examples
    --------
    >>> st = build_hand_made(4, 2, [((1, 0), (1, 1), (0, 0))])
    >>> set_bookkeeping(st, constraints={"0": [-1, -1, -1]}, unstable=[0], next_id=3)
    >>> st[0].cons, list(st.unstable), st.next_id
    ((-1, -1, -1), [0], 3)
    """
    if next_id is not None:
        if not _is_id(next_id) or next_id < state.next_id:
            raise SceneError(f"next_id {shown(next_id)} is below an id in use (it must be at least {state.next_id})")
        if next_id > MAX_ID:
            raise SceneError(f"next_id {shown(next_id)} is too large: ids must be below 2**62")
        state.next_id = next_id
    if constraints is not None:
        if not isinstance(constraints, dict):
            raise SceneError("constraints must be a mapping id -> [D, L, R]")
        for key, val in constraints.items():
            try:
                tid = int(key)
            except (TypeError, ValueError):
                raise SceneError(f"constraint key {key!r} is not an id") from None
            if tid not in state:
                raise SceneError(f"constraints name triangle {key}, which is not in the state")
            if not isinstance(val, (list, tuple)) or len(val) != 3 or not all(_is_id(v, -1) for v in val):
                raise SceneError(f"bad constraints for triangle {key}: {val!r} (three ids, -1 for the floor)")
            if any(v >= state.next_id for v in val):
                raise SceneError(f"constraints of triangle {key} name an id never used ({list(val)})")
            state.record(state[tid], tuple(val))
    if unstable is not None:
        if not isinstance(unstable, (list, tuple)):
            raise SceneError("unstable must be a list of ids")
        for tid in unstable:
            if not _is_id(tid):
                raise SceneError(f"the unstable list holds {shown(tid)}, not an id")
            if tid >= state.next_id:
                # an id of a triangle removed or split is skipped (R11); one never used would be taken by a
                # triangle added later, which would then be moved out of the contract's order
                raise SceneError(f"the unstable list names triangle {tid}, an id never used (ids so far are below {state.next_id})")
            state.push(tid)


def build_hand_made(width: int, height: int, triangles: Sequence[HandTriangle], ids: Sequence[int] | None = None,
                    generations: Sequence[int] | None = None, validate: bool = True) -> State:
    """A State from a list of triangles ((Px, Py), (Qx, Qy), (Rx, Ry)).

    Coordinates may be ints, 'num/den' strings, dyadic decimals or
    Fractions.  Each triangle is checked (right isosceles with the right
    angle at P, counter-clockwise, a generation of the model, dyadic,
    y >= 0) and so is every pair (no overlapping interiors, images across
    the wrap-around included); an error names the triangle or the pair.
    The right-angle vertex is normalised into [0, W) (R3).

    Parameters
    ----------
    width, height : int
        The sample's W (at least 2) and H (at least 1), in d0.
    triangles : sequence of (P, Q, R)
        Each point a pair [x, y]; P is the right-angle vertex.
    ids : sequence of int, optional
        The triangles' ids (distinct, >= 0); default 0, 1, 2, ... in the
        order given.
    generations : sequence of int, optional
        Each triangle's generation r, checked against its leg.
    validate : bool
        Check every pair for overlapping interiors (a state file written by
        triclast skips it only when it was checked already).

    Returns
    -------
    State
        At the scale of the finest coordinate given, no bookkeeping (see
        :func:`set_bookkeeping`).

    Raises
    ------
    SceneError
        Naming the triangle or pair that is wrong, and how.

    Examples
    --------
    >>> st = build_hand_made(4, 2, [((1, 0), (1, 1), (0, 0)), ("3/2", 0, "3/2", "1/2", 1, 0)])
    Traceback (most recent call last):
      ...
    triclast.errors.SceneError: triangle 1 must be three points (P, Q, R)
    >>> st = build_hand_made(4, 2, [((1, 0), (1, 1), (0, 0)), (("3/2", 0), ("3/2", "1/2"), (1, 0))])
    >>> [(t.id, t.r) for t in st], st.scale
    ([(0, 0), (1, 2)], 1)
    """
    if isinstance(width, bool) or not isinstance(width, int) or width < 2:
        raise SceneError(f"width must be an integer >= 2 (R3), got {shown(width)}")
    if isinstance(height, bool) or not isinstance(height, int) or height < 1:
        raise SceneError(f"height must be an integer >= 1, got {shown(height)}")
    if not isinstance(triangles, (list, tuple)):
        raise SceneError(f"triangles must be a list of (P, Q, R), got {type(triangles).__name__}")
    if ids is not None:
        if not isinstance(ids, (list, tuple)):
            raise SceneError(f"ids must be a list of integers, got {type(ids).__name__}")
        if len(ids) != len(triangles):
            raise SceneError("ids and triangles differ in number")
        seen = set()
        for i in ids:
            if isinstance(i, bool) or not isinstance(i, int) or i < 0:
                raise SceneError(f"triangle id {shown(i)} is not a non-negative integer")
            if i >= MAX_ID:
                raise SceneError(f"triangle id {shown(i)} is too large: ids must be below 2**62 (the index holds them as 64-bit integers)")
            if i in seen:
                raise SceneError(f"triangle id {i} appears twice")
            seen.add(i)
    exact = []
    for k, tri in enumerate(triangles):
        name = f"triangle {ids[k] if ids is not None else k}"
        if not isinstance(tri, (list, tuple)) or len(tri) != 3:
            raise SceneError(f"{name} must be three points (P, Q, R)")
        exact.append([_point(f"{name} {v}", p) for v, p in zip("PQR", tri)])
    bits = 0
    for pts in exact:
        for x, y in pts:
            bits = max(bits, dyadic.denominator_bits(x), dyadic.denominator_bits(y))
    state = State(width, height, scale=bits)
    order = sorted(range(len(exact)), key=lambda k: ids[k]) if ids is not None else range(len(exact))
    for k in order:
        name = f"triangle {ids[k] if ids is not None else k}"
        (px, py), (qx, qy), (rx, ry) = ((dyadic.to_scaled(x, bits), dyadic.to_scaled(y, bits)) for x, y in exact[k])
        c = (px, py, qx, qy, rx, ry)
        why = shape_error(c)
        if why:
            raise SceneError(f"{name}: {why}")
        if min(c[1], c[3], c[5]) < 0:
            raise SceneError(f"{name}: it reaches below the floor y = 0")
        r = generation(c, bits)
        if r < 0:
            # R1: legs are 2**(-r/2) <= 1; the R-tree's wrap-around images rely on it too
            raise SceneError(f"{name}: its legs are longer than 1 (generation {r}); the model's triangles have r >= 0 (R1)")
        if generations is not None and generations[k] != r:
            raise SceneError(f"{name}: generation {generations[k]} does not match its leg (generation {r})")
        state.add(c, r, tid=ids[k] if ids is not None else None)
    if validate:
        for t in state:
            s = t.s
            for b, ox in state.neighbours((s[0], s[2], s[1], s[3])):
                if (b.id > t.id or (b is t and ox > 0)) and overlaps(s, b.s, ox):
                    if b is t:
                        raise SceneError(f"triangle {t.id} overlaps its own wrap-around image (W is too small)")
                    raise SceneError(f"triangles {t.id} and {b.id} overlap (their interiors intersect)")
    state.compact()
    return state
