import os as _os

import pytest
from hypothesis import HealthCheck as _HealthCheck
from hypothesis import settings as _settings

from triclast.effects import Falling, Removal, Replenishment
from triclast.rng import ReplayStream
from triclast.scene import build_hand_made
from triclast.simulation import Simulation


def falling_sim(width, height, triangles, draws=(), ids=None, events=True, kernel=None):
    """A simulation of a hand-made scene with only the falling effect, on scripted draws (in *kernel*, default exact)."""
    state = build_hand_made(width, height, triangles, ids=ids)
    if kernel is not None:
        state = state.copy(kernel)
    return Simulation(state, stream=ReplayStream(list(draws), tape=True), effects=[Falling()], events=events)


#: the kernels whose answers must be the contract's (the hard cases run in each)
CERTIFIED = ("exact", "shapely")


@pytest.fixture(params=CERTIFIED)
def kernel(request):
    """A certified kernel (exact, or Shapely certified against it); a Shapely one must never have doubted itself."""
    from triclast.kernel.modes import make_kernel

    k = make_kernel(request.param)
    yield k
    if k.name == "shapely":
        from triclast.kernel.shapely_kernel import SWEEP_EVENT, SWEEP_GRID

        # GEOS and the float entry disagreeing would be counted here: it must not happen
        assert k.fallbacks[SWEEP_EVENT] == 0 and k.fallbacks[SWEEP_GRID] == 0, k.fallbacks


def coords(sim, tid):
    """Vertices of triangle *tid* as tuples of Fractions."""
    return sim.state[tid].vertices()


@pytest.fixture
def make_falling():
    return falling_sim


def init_sim(nx=10, ny=10, seed=0, pattern="/", events=False, tape=False):
    from triclast.state import State

    return Simulation(State.solid(nx, ny, pattern), seed=seed,
                      effects=[Removal(), Falling(), Replenishment(pattern)], events=events, tape=tape)


# --- hypothesis profiles (robustness suite, docs/robustness.md) ---------------
# "ci" (default) keeps the whole suite fast; HYPOTHESIS_PROFILE=long runs many more examples.

_settings.register_profile(
    "ci", max_examples=60, deadline=None, derandomize=True, print_blob=True,
    suppress_health_check=[_HealthCheck.too_slow, _HealthCheck.filter_too_much, _HealthCheck.data_too_large],
)
_settings.register_profile(
    "long", max_examples=3000, deadline=None, print_blob=True,
    suppress_health_check=[_HealthCheck.too_slow, _HealthCheck.filter_too_much, _HealthCheck.data_too_large],
)
_settings.load_profile(_os.environ.get("HYPOTHESIS_PROFILE", "ci"))
