"""The exact geometry kernel.

Everything exact in triclast is computed here, on plain Python integers:
a coordinate is an integer numerator over a power of two ``2**S`` shared by
the whole state (see :mod:`triclast.kernel.dyadic`).  Integers never round,
so no epsilon and no rounding enters the kinematics, the splits or the
areas.  This package imports nothing else of triclast, and nothing of
Shapely or the R-tree: those are adapters that sit above it.
"""

from triclast.kernel.sweep import D, L, R, DIRECTIONS, DIRECTION_NAMES, Overlap

__all__ = ["D", "L", "R", "DIRECTIONS", "DIRECTION_NAMES", "Overlap"]
