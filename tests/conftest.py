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
