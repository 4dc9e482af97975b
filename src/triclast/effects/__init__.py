"""The effects a simulation can switch on, one module each.

An effect reads and writes the :class:`~triclast.state.State` through its
methods and never reaches into another effect; the
:class:`~triclast.simulation.Simulation` calls them in its loop order.
"""

from triclast.effects.falling import Falling
from triclast.effects.fracture import Fracture
from triclast.effects.removal import Removal
from triclast.effects.replenish import Replenishment

__all__ = ["Falling", "Fracture", "Removal", "Replenishment"]
