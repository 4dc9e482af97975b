"""triclast: the reference-exact statistical fracture model of a granular aggregate with explicit voids.

Robertson & Bolton's 2D model (extending McDowell, Bolton & Robertson 1996):
rigid right-isosceles triangles in a sample periodic in x with a floor,
random removal and a kinematic rule to make a loose packing, then Weibull
fracture under a stress ramp.  Every coordinate is an exact dyadic
rational; see docs/model.md for the contract (MODEL.md version 1).
"""

from triclast.api import (
    compress,
    enqueue,
    fall_one,
    hand_made,
    iterate,
    move_one,
    new_simulation,
    one_pass,
    remove_one,
    settle,
    solid,
    split_one,
)
from triclast.contract import CONTRACT_VERSION, VERSION
from triclast.errors import (
    InvariantError,
    NoSuchTriangle,
    OutputError,
    PrecisionError,
    RunawayError,
    SceneError,
    StateFormatError,
    TriclastError,
)
from triclast.scene import Scene, load_scene
from triclast.simulation import Reporter, Simulation
from triclast.state import FLOOR, State, Tri

#: the version of triclast (:data:`triclast.contract.VERSION`), as pip and ``triclast --version`` name it
__version__ = VERSION

__all__ = [
    "__version__",
    "CONTRACT_VERSION",
    "State",
    "Tri",
    "FLOOR",
    "Simulation",
    "Reporter",
    "TriclastError",
    "SceneError",
    "NoSuchTriangle",
    "OutputError",
    "StateFormatError",
    "PrecisionError",
    "InvariantError",
    "RunawayError",
    "Scene",
    "load_scene",
    "solid",
    "hand_made",
    "new_simulation",
    "remove_one",
    "enqueue",
    "fall_one",
    "move_one",
    "split_one",
    "settle",
    "iterate",
    "one_pass",
    "compress",
]
