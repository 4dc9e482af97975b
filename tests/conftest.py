import pytest

from triclast.effects import Falling, Removal, Replenishment
from triclast.rng import ReplayStream
from triclast.scene import build_hand_made
from triclast.simulation import Simulation


def falling_sim(width, height, triangles, draws=(), ids=None, events=True):
    """A simulation of a hand-made scene with only the falling effect, on scripted draws."""
    state = build_hand_made(width, height, triangles, ids=ids)
    return Simulation(state, stream=ReplayStream(list(draws), tape=True), effects=[Falling()], events=events)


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
import os as _os

from hypothesis import HealthCheck as _HealthCheck
from hypothesis import settings as _settings

_settings.register_profile(
    "ci", max_examples=60, deadline=None, derandomize=True, print_blob=True,
    suppress_health_check=[_HealthCheck.too_slow, _HealthCheck.filter_too_much, _HealthCheck.data_too_large],
)
_settings.register_profile(
    "long", max_examples=3000, deadline=None, print_blob=True,
    suppress_health_check=[_HealthCheck.too_slow, _HealthCheck.filter_too_much, _HealthCheck.data_too_large],
)
_settings.load_profile(_os.environ.get("HYPOTHESIS_PROFILE", "ci"))
