"""Geometry, behind one protocol.

A :class:`~triclast.state.State` holds one kernel (:mod:`.protocol`);
every effect and measure asks it.  The modules here:

- exact building blocks on plain integers at a shared ``2**S``:
  :mod:`.dyadic` (numbers), :mod:`.triangle` (the shape, R1-R4),
  :mod:`.sweep` (R6-R7), :mod:`.contact` (R15, R19), :mod:`.area` (R13),
  :mod:`.support` (R22-R24, the load paths);
- :mod:`.protocol`, the interface a kernel implements;
- :mod:`.exact`, the reference kernel (integers never round, so no epsilon
  and no rounding enters the kinematics, the splits or the areas);
- :mod:`.modes`, the accuracy modes (rational, float-eps, stepping,
  shapely, shapely-float) that show what accuracy costs;
- :mod:`.shapely_kernel`, the design card's engine: Shapely polygons,
  GEOS predicates and distances, every float answer certified against the
  exact kernel (or, as ``shapely-float``, trusted);
- :mod:`.shapely_`, triangles as Shapely polygons (export and checks).

This package imports nothing of triclast above it (bar the error types),
and the exact modules nothing of Shapely or the R-tree (the Shapely kernel
is imported only when a Shapely mode is asked for).
"""

from triclast.kernel.exact import EXACT, ExactKernel
from triclast.kernel.modes import MODES, make_kernel
from triclast.kernel.protocol import Kernel
from triclast.kernel.sweep import DIRECTION_NAMES, DIRECTIONS, D, L, Overlap, R

__all__ = ["Kernel", "ExactKernel", "EXACT", "MODES", "make_kernel", "D", "L", "R", "DIRECTIONS", "DIRECTION_NAMES", "Overlap"]
