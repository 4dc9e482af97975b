"""The reference kernel: integers over the state's shared power of two.

Every answer is exact: sweeps are integer subtractions
(:func:`triclast.kernel.sweep.enter2`), contacts integer inequalities
(:func:`triclast.kernel.contact.in_contact`), and an odd doubled drop or
an odd midpoint refines the state's scale by one bit
(:meth:`~triclast.state.State.rescale`) instead of rounding.  Plugging
this kernel in costs the engine nothing: the loops of
:class:`~triclast.kernel.protocol.Kernel` run on ``enter2`` itself.

Examples
--------
>>> from triclast.kernel.triangle import supports
>>> above, below = supports((1, 2, 1, 3, 0, 2)), supports((1, 0, 1, 1, 0, 0))
>>> EXACT.enter2(above, below, 0, 0)           # falls 1 (doubled: 2)
2
"""

from __future__ import annotations

from fractions import Fraction

from triclast.kernel.contact import Tolerance, in_contact
from triclast.kernel.protocol import Kernel
from triclast.kernel.sweep import enter2 as _enter2
from triclast.kernel.triangle import split as _split

__all__ = ["ExactKernel", "EXACT"]


class ExactKernel(Kernel):
    """Integers over the state's shared power of two (the reference engine)."""

    name = "exact"
    exact = True
    native = True
    enter2 = staticmethod(_enter2)

    def __init__(self):
        self._tolerances = {}

    @staticmethod
    def halve(state, drop2):
        # an odd doubled drop is half a unit of the current scale: one more bit
        if drop2 & 1:
            state.rescale(1)
            return drop2
        return drop2 >> 1

    @staticmethod
    def split(state, c):
        kids = _split(c, state.scale)
        if kids is None:
            state.rescale(1)
            kids = _split(tuple(v << 1 for v in c), state.scale)
        return kids

    def number(self, n, scale):
        if scale:
            raise ValueError("the exact kernel keeps integers at the state's scale")
        return n

    def fraction(self, v):
        return Fraction(v)

    def tolerance(self, eps):
        """The cached :class:`~triclast.kernel.contact.Tolerance` of *eps*."""
        tol = self._tolerances.get(eps)
        if tol is None:
            tol = self._tolerances[eps] = Tolerance(eps)
        return tol

    def reach(self, state, r, eps):
        return self.tolerance(eps).margin(r, state.scale)

    def touching(self, state, t, pairs, eps):
        bounds = self.tolerance(eps).bounds
        scale = state.scale
        c, s, r = t.c, t.s, t.r
        out = []
        for b, ox in pairs:
            br = b.r
            lhs, rhs = bounds(r if r > br else br, scale)
            if in_contact(c, b.c, ox, lhs, rhs, s, b.s):
                out.append(b.id)
        return out


#: the reference kernel (one instance serves every state)
EXACT = ExactKernel()
