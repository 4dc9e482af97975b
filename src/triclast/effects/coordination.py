"""The contact graph of R15, kept up to date incrementally, through the state's kernel."""

from __future__ import annotations

from fractions import Fraction

from triclast.kernel.contact import EPS
from triclast.state import State

__all__ = ["Coordination"]


class Coordination:
    """The contact graph of R15 over a state, kept up to date incrementally.

    A pair is in contact when its distance is at most ``eps * min(d1,
    d2)`` over every wrap-around image; the floor is no triangle.  Every
    pair is decided by the state's kernel
    (:meth:`~triclast.kernel.protocol.Kernel.contacts_of`; for the exact
    kernel the integer test :func:`triclast.kernel.contact.in_contact`
    among the candidates the R-tree proposes for the box grown by the
    kernel's :meth:`~triclast.kernel.protocol.Kernel.reach`).

    Only triangles listed in ``state.changed`` (added, removed or moved
    since the last :meth:`update`) are tested again: their old links are
    dropped and their new ones found, from both ends.

    Parameters
    ----------
    state : State
    eps : Fraction
        The relative tolerance (exact).
    incremental : bool
        False recomputes every triangle at every update (for checks and
        benchmarks).

    Attributes
    ----------
    adj : dict id -> set of ids
        The neighbours in contact.
    computed, saved : int
        Triangles whose contacts were computed, and those whose cached
        coordination number was reused, summed over the updates.

    Examples
    --------
    In the solid array corners count too: the lower half of the first
    square touches 2 triangles along its edges (the floor is none) and 5
    more at its corners.

    >>> from triclast.state import State

    >>> st = State.solid(3, 2)
    >>> co = Coordination(st)
    >>> c = co.update(); c[0], c[1]
    (7, 9)
    >>> st.remove(1) and None           # only triangle 1 changed: one removal
    >>> c = co.update(); c[0], co.computed, co.saved
    (6, 12, 11)
    """

    def __init__(self, state: State, eps: Fraction | int | str = EPS, incremental: bool = True) -> None:
        self.state = state
        self.eps = Fraction(eps)
        self.incremental = incremental
        self.adj: dict[int, set[int]] | None = None
        self.computed = 0
        self.saved = 0
        self.updates = 0
        if incremental:
            state.track_changes()

    def invalidate(self) -> None:
        """Forget everything: the next update recomputes every triangle.

        Examples
        --------
        >>> from triclast.state import State
        >>> co = Coordination(State.solid(3, 2)); _ = co.update()
        >>> co.invalidate(); co.adj is None
        True
        >>> co.update()[0], co.computed                    # every triangle twice
        (7, 24)
        """
        self.adj = None

    def numbers(self) -> dict[int, int]:
        """{id: C} from the current graph (call :meth:`update` first).

        Returns
        -------
        dict of int to int
            The coordination number C of R15 of every triangle.

        Examples
        --------
        >>> from triclast.state import State
        >>> co = Coordination(State.solid(3, 2)); _ = co.update()
        >>> co.numbers()[0], co.numbers()[1]
        (7, 9)
        """
        assert self.adj is not None, "call update() first"
        return {tid: len(s) for tid, s in self.adj.items()}

    def update(self) -> dict[int, int]:
        """Bring the graph up to date with the state; returns {id: C}.

        Only the triangles the state lists as changed are decided again
        (all of them on the first update, or when not *incremental*).

        Returns
        -------
        dict of int to int
            The coordination number C of R15 of every triangle.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(3, 2); co = Coordination(st)
        >>> co.update()[0], co.computed
        (7, 12)
        >>> st.remove(1) and None
        >>> co.update()[0], co.computed, co.saved            # one triangle decided again
        (6, 12, 11)
        """
        st = self.state
        tris = st.tris
        if not self.incremental:
            # a graph of its own: the state's change record belongs to the incremental consumer
            adj: dict[int, set[int]] = {tid: set() for tid in tris}
            self.adj = adj
            todo = list(tris)
        elif self.adj is None:
            adj = {tid: set() for tid in tris}
            self.adj = adj
            todo = list(tris)
            st.track_changes().clear()
        else:
            changed = st.changed
            assert changed is not None  # incremental: __init__ asked the state to track its changes
            adj = self.adj
            for tid in changed:
                old = adj.pop(tid, None)
                if old:
                    for nb in old:
                        s = adj.get(nb)
                        if s is not None:
                            s.discard(tid)
            todo = sorted(tid for tid in changed if tid in tris)
            for tid in todo:
                adj[tid] = set()
            changed.clear()
            if len(adj) != len(tris):
                # something changed the state without telling state.changed
                self.adj = None
                return self.update()
        self._compute(todo)
        self.updates += 1
        self.computed += len(todo)
        self.saved += len(tris) - len(todo)
        return {tid: len(s) for tid, s in adj.items()}

    def _compute(self, todo: list[int]) -> None:
        st = self.state
        adj = self.adj
        assert adj is not None  # update() made it
        # the kernel finds the contacts of the whole set (per triangle, or in one query)
        for tid, ids in st.kernel.contacts_of(st, todo, self.eps):
            mine = adj[tid]
            for bid in ids:
                mine.add(bid)
                adj[bid].add(tid)
