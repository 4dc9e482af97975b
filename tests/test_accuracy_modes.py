"""Accuracy modes (R6-R8 through pluggable kernels): hard cases in every mode, rational == exact.

The exact kernel is the contract.  ``rational`` must agree with it bit for
bit (canonical hashes, R20); ``float-eps`` and ``stepping`` may differ, and
where they must (a gap that is no multiple of the step, a gap below eps)
the tests pin the naive answer they are known to give.
"""

from fractions import Fraction as F

import pytest

from triclast.accuracy import mode_hash, mode_simulation
from triclast.effects import Falling
from triclast.errors import InvariantError, SceneError
from triclast.io import state_hash
from triclast.kernel.exact import EXACT
from triclast.kernel.modes import FloatEpsKernel, RationalKernel, SteppingKernel, make_kernel
from triclast.kernel.sweep import D, L, R
from triclast.rng import ReplayStream
from triclast.scene import build_hand_made
from triclast.simulation import Simulation

#: every mode at a setting that is right on data whose gaps are multiples of 1/4
RIGHT_ON_QUARTERS = [
    EXACT,
    RationalKernel(),
    FloatEpsKernel(1e-9),
    FloatEpsKernel(1e-3),
    SteppingKernel(1 / 4),
    SteppingKernel(1 / 256),
]
IDS = [k.label for k in RIGHT_ON_QUARTERS]

BELOW = ((1, 0), (1, 1), (0, 0))  # lower "/" of square (0, 0)


def sim_in(kernel, width, height, triangles, draws=(), ids=None):
    state = build_hand_made(width, height, triangles, ids=ids).copy(kernel)
    return Simulation(state, stream=ReplayStream(list(draws)), effects=[Falling()], events=True)


def drop(sim, tid, d):
    """maxfall(tid, d) as an exact real drop, and the blocker."""
    f = sim.effect("falling")
    t = sim.state[tid]
    d2, blocker = f.maxfall(t, d)
    return F(d2) / (2 * sim.state.one), blocker


def settle_all(sim):
    for t in sim.state:
        sim.state.push(t.id)
    sim.settle()


@pytest.mark.parametrize("kernel", RIGHT_ON_QUARTERS, ids=IDS)
def test_r7_slide_along_a_hypotenuse_in_every_mode(kernel):
    tris = [((2, 0), (2, 1), (1, 0)), ((2, 1), (2, 2), (1, 1))]
    sim = sim_in(kernel, 4, 4, tris, draws=[0.75])  # R first: blocked, then L
    assert drop(sim, 1, D) == (0, 0)
    assert drop(sim, 1, R) == (0, 0)
    assert drop(sim, 1, L) == (1, -1)  # the whole hypotenuse, down to the floor
    settle_all(sim)
    assert sim.state.exact()[1].vertices() == ((1, 0), (1, 1), (0, 0))


@pytest.mark.parametrize("kernel", RIGHT_ON_QUARTERS, ids=IDS)
def test_r7_corner_on_corner_is_passed_in_every_mode(kernel):
    sim = sim_in(kernel, 4, 4, [BELOW, ((1, 2), (1, 1), (2, 2))])
    assert drop(sim, 1, D) == (1, -1)


@pytest.mark.parametrize("kernel", RIGHT_ON_QUARTERS, ids=IDS)
def test_r3_r7_wrap_around_image_blocks_in_every_mode(kernel):
    # triangle 1 sticks out across x = W = 4 (stored at P.x = 0); below its image at x in [3, 4]
    # stands triangle 0, also stored shifted; P of the faller comes down onto Q of triangle 0
    tris = [((4, 0), (4, 1), (3, 0)), ((4, 2), (4, 3), (3, 2)), ((1, 0), (1, 1), (0, 0))]
    sim = sim_in(kernel, 4, 4, tris)
    assert sim.state.exact()[1].vertices()[0] == (0, 2)
    assert drop(sim, 1, D) == (1, 0)
    # then it slides down the hypotenuse of 0's image (L) to the floor: P goes from (4, 1) to
    # (3, 0), stored as is since P.x = -1 is normalised back into [0, W) (R3)
    sim.state.push(1)
    sim.stream = sim.effect("falling").stream = ReplayStream([0.25])
    sim.settle()
    assert [e[:4] for e in sim.events if e[0] == "move"] == [("move", 1, D, 1), ("move", 1, L, 1)]
    assert sim.state.exact()[1].vertices() == ((3, 0), (3, 1), (2, 0))


@pytest.mark.parametrize("kernel", RIGHT_ON_QUARTERS, ids=IDS)
def test_r2_r7_head_on_diagonal_stop_needs_half_a_unit(kernel):
    # a "\" obstacle with its hypotenuse on u = x + y = 2, a "\" faller with its own on u = 5:
    # moving L (u drops by 2 s) they meet head-on after s = 3/2, half an odd difference (R2)
    tris = [((0, 1), (1, 1), (0, 2)), ((3, 3), (2, 3), (3, 2))]
    sim = sim_in(kernel, 6, 4, tris)
    assert drop(sim, 1, L) == (F(3, 2), 0)


@pytest.mark.parametrize("kernel", RIGHT_ON_QUARTERS, ids=IDS)
def test_r8_the_rule_lands_where_exact_does(kernel):
    # a little pile: the faller comes down on a corner, then slides; every gap is a whole unit
    tris = [BELOW, ((0, 1), (0, 0), (1, 1)), ((2, 0), (2, 1), (1, 0)), ((2, 3), (2, 4), (1, 3))]
    ref = sim_in(EXACT, 5, 5, tris, draws=[0.75, 0.25, 0.75, 0.25])
    sim = sim_in(kernel, 5, 5, tris, draws=[0.75, 0.25, 0.75, 0.25])
    settle_all(ref)
    settle_all(sim)
    assert mode_hash(sim.state) == state_hash(ref.state)
    assert [e[:3] for e in sim.events] == [e[:3] for e in ref.events]


def test_stepping_stops_a_step_short_of_a_gap_that_is_no_multiple_of_h():
    # a flat top at y = 1 and a faller whose bottom edge is 3/8 above it
    tris = [((0, 1), (0, 0), (1, 1)), ((1, F(11, 8)), (1, F(19, 8)), (0, F(11, 8)))]
    assert drop(sim_in(EXACT, 4, 4, tris), 1, D) == (F(3, 8), 0)
    assert drop(sim_in(SteppingKernel(1 / 4), 4, 4, tris), 1, D) == (F(1, 4), 0)
    assert drop(sim_in(SteppingKernel(1 / 8), 4, 4, tris), 1, D) == (F(3, 8), 0)


def test_float_eps_takes_a_gap_below_eps_for_a_contact():
    gap = F(1, 2**12)  # 2.4e-4
    tris = [((0, 1), (0, 0), (1, 1)), ((1, 1 + gap), (1, 2 + gap), (0, 1 + gap))]
    assert drop(sim_in(EXACT, 4, 4, tris), 1, D) == (gap, 0)
    assert drop(sim_in(FloatEpsKernel(1e-9), 4, 4, tris), 1, D) == (gap, 0)
    assert drop(sim_in(FloatEpsKernel(1e-3), 4, 4, tris), 1, D) == (0, 0)


def test_mode_state_holds_the_kernels_numbers():
    st = build_hand_made(4, 4, [BELOW]).copy(FloatEpsKernel())
    assert st.kernel.name == "float-eps" and all(type(v) is float for v in st[0].c)
    assert state_hash(st.exact()) == state_hash(build_hand_made(4, 4, [BELOW]))
    row = st.add_row(3, "/")  # a fresh row arrives as integers
    assert all(type(v) is float for v in st[row[0]].c)


def test_effects_take_the_kernel_of_the_state_they_attach_to():
    # a state holds one kernel; an effect cannot bring another (the old mismatch cannot be written)
    st = build_hand_made(4, 4, [BELOW]).copy(RationalKernel())
    sim = Simulation(st, effects=[Falling()])
    assert sim.effect("falling").kernel is st.kernel
    with pytest.raises(InvariantError):
        st.rescale(1)  # a state of Fractions has no scale to refine
    with pytest.raises(SceneError):
        Falling(max_moves=-1)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_r20_rational_agrees_with_exact_on_random_initialisations(seed):
    ex = mode_simulation("exact", nx=5, ny=5, seed=seed, events=True)
    ra = mode_simulation("rational", nx=5, ny=5, seed=seed, events=True)
    ex.initialise(60)
    ra.initialise(60)
    assert mode_hash(ra.state) == state_hash(ex.state)
    assert ra.stream.drawn == ex.stream.drawn


@pytest.mark.parametrize("seed", [4, 5])
def test_r20_rational_agrees_with_exact_through_compression(seed):
    hashes = {}
    for mode in ("exact", "rational"):
        sim = mode_simulation(mode, nx=4, ny=4, seed=seed, fracture=dict(m=3, a=3))
        sim.initialise(20)
        sim.compress(40)
        hashes[mode] = mode_hash(sim.state)
        # the splits went below the integers, so the exact engine had to refine its scale
        if mode == "exact":
            assert sim.state.scale > 0
    assert hashes["rational"] == hashes["exact"]


def test_make_kernel_rejects_unknown_modes_and_bad_settings():
    with pytest.raises(ValueError):
        make_kernel("double")
    with pytest.raises(ValueError):
        make_kernel("stepping", h=0)
    with pytest.raises(ValueError):
        make_kernel("float-eps", eps=-1)
