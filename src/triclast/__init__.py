"""triclast: the reference-exact statistical fracture model of a granular aggregate with explicit voids.

Robertson & Bolton's 2D model (extending McDowell, Bolton & Robertson 1996):
rigid right-isosceles triangles in a sample periodic in x with a floor,
random removal and a kinematic rule to make a loose packing, then Weibull
fracture under a stress ramp.  Every coordinate is an exact dyadic
rational; see docs/model.md for the contract (MODEL.md version 1).

The public names below are imported on first use (PEP 562): ``import
triclast`` alone loads no engine, so that the command line can parse its
options, and ``triclast init`` start its picture painter, before the engine
and numpy are loaded (docs/performance.md, issue 28).

>>> import triclast
>>> triclast.State.solid(2, 1).W
2
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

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

if TYPE_CHECKING:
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
    from triclast.scene import Scene, load_scene
    from triclast.simulation import Reporter, Simulation
    from triclast.state import FLOOR, State, Tri

#: the version of triclast (:data:`triclast.contract.VERSION`), as pip and ``triclast --version`` name it
__version__ = VERSION

#: where each public name that is imported on first use is defined
_LAZY = {
    **dict.fromkeys(["compress", "enqueue", "fall_one", "hand_made", "iterate", "move_one", "new_simulation",
                     "one_pass", "remove_one", "settle", "solid", "split_one"], "triclast.api"),
    "Scene": "triclast.scene",
    "load_scene": "triclast.scene",
    "Reporter": "triclast.simulation",
    "Simulation": "triclast.simulation",
    "FLOOR": "triclast.state",
    "State": "triclast.state",
    "Tri": "triclast.state",
}


def __getattr__(name: str) -> object:
    # PEP 562: a public name's module is imported when the name is first asked for, then the name is bound here
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'triclast' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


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
