"""Exactness beyond float64: the state carries more bits, adapters refuse to round (R2, Exactness).

Also the bit-depth study of docs/robustness.md: ``python tests/test_robust_precision.py``
prints how many fractional bits the coordinates need after N iterations
(and compression passes) for several seeds.
"""

import sys
from fractions import Fraction as F

import pytest
from hypothesis import given
from hypothesis import strategies as st

from conftest import falling_sim, init_sim
from triclast.errors import PrecisionError
from triclast.kernel import dyadic
from triclast.scene import build_hand_made

UPPER = ((0, 1), (0, 0), (1, 1))


def _independent_float64_exact(n, scale):
    value = F(n, 2**scale)
    try:
        return F(float(value)) == value
    except OverflowError:
        return False


@given(st.integers(-(2**70), 2**70), st.integers(0, 1200))
def test_float64_exact_agrees_with_a_round_trip_through_float(n, scale):
    assert dyadic.float64_exact(n, scale) == _independent_float64_exact(n, scale)


@pytest.mark.parametrize(
    "n, scale, want",
    [((1 << 53) - 1, 0, True), ((1 << 53) + 1, 0, False), (1, 1074, True), (1, 1075, False), (3, 1075, False),
     ((1 << 1024) - (1 << 971), 0, True), (1 << 1024, 0, False), (-1, 0, True), (0, 5000, True)],
)
def test_float64_exact_at_the_edges(n, scale, want):
    assert dyadic.float64_exact(n, scale) is want
    assert _independent_float64_exact(n, scale) is want


def test_state_float64_exact_turns_false_when_a_coordinate_needs_54_bits():
    ok = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((0, 1 + F(1, 2**52)), (0, F(1, 2**52)), (1, 1 + F(1, 2**52)))])
    assert ok.float64_exact()
    bad = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((0, 1 + F(1, 2**53)), (0, F(1, 2**53)), (1, 1 + F(1, 2**53)))])
    assert not bad.float64_exact()


@pytest.mark.parametrize("bits", [1000, 1023, 1074, 1075, 1100, 1500])
def test_regression_index_boxes_past_float64_exponent_range(bits):
    # caught: at scale S > ~1000 the R-tree box n * 2.0**-S overflowed (OverflowError) or, past
    # S = 1074, 2.0**-S was 0.0 and every box collapsed to the origin. The exact state carries
    # the bits; the boxes are now divided correctly rounded and widened, so a gap of 2**-S is a gap.
    ulp = F(1, 2**bits)
    sim = falling_sim(4, 4, [UPPER, ((1, 1 + ulp), (1, 2 + ulp), (0, 1 + ulp))], draws=[0.5])
    assert sim.state.scale == bits and not sim.state.float64_exact()
    d2, who = sim.effect("falling").maxfall(sim.state[1], 0)
    assert (F(d2, 2 * sim.state.one), who) == (ulp, 0)
    sim.start()
    sim.check()
    assert sim.state[1].vertices() == ((1, 1), (1, 2), (0, 1))
    # a neighbour query at that scale still finds the wrap-around image of a triangle across x = 0
    img = [(b.id, ox) for b, ox in sim.state.neighbours((sim.state.Wsc * 4 - 1, 0, sim.state.Wsc * 4, 1))]
    assert any(b == 0 for b, _ in img)


def test_precision_error_is_a_triclast_error_and_an_arithmetic_error():
    from triclast.errors import TriclastError

    assert issubclass(PrecisionError, TriclastError) and issubclass(PrecisionError, ArithmeticError)


# ------------------------------------------------------------ bit depth study
def bits_after_init(seed, iterations, nx=10, ny=10):
    sim = init_sim(nx, ny, seed=seed)
    sim.initialise(iterations)
    return sim.state.bits_needed(), sim.state.scale, sim


def test_initialisation_stays_on_integers():
    # MODEL.md's measurement: the initialisation never leaves the integers (bits_needed == 0)
    for seed in (0, 1, 2):
        need, scale, sim = bits_after_init(seed, 150, 6, 6)
        assert need == 0 and sim.state.float64_exact()
        sim.check()


def _compress_bits(seed, iterations, passes, nx=6, ny=6):
    from triclast.effects import Falling, Removal, Replenishment
    from triclast.effects.fracture import Fracture
    from triclast.simulation import Simulation
    from triclast.state import State

    sim = Simulation(State.solid(nx, ny), seed=seed, effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3)])
    sim.initialise(iterations)
    out = []
    for _ in range(passes):
        sim.compress(passes=1)
        out.append((len(sim.state), sim.state.bits_needed(), sim.state.scale, sim.state.float64_exact()))
    return out, sim


def test_r04_r17_compression_stays_exact_and_splits_conserve_area():
    pytest.importorskip("triclast.effects.fracture")
    from triclast.effects import Falling
    from triclast.effects.fracture import Fracture
    from triclast.simulation import Simulation
    from triclast.state import State

    sim = Simulation(State.solid(4, 4), seed=3, effects=[Falling(), Fracture(m=3, a=3)])
    area0 = sum((t.area for t in sim.state), F(0))
    n0 = len(sim.state)
    for _ in range(12):
        sim.compress(passes=1)
        assert sum((t.area for t in sim.state), F(0)) == area0  # splits and falls conserve area exactly
        assert sim.state.bits_needed() <= sim.state.scale
    assert len(sim.state) > n0  # something did split
    sim.check()


if __name__ == "__main__":  # the study in docs/robustness.md
    iters = [int(a) for a in sys.argv[1:]] or [200, 1000]
    print("initialisation, 10 x 10: seed, iterations, bits_needed, scale")
    for seed in range(4):
        for n in iters:
            need, scale, _ = bits_after_init(seed, n)
            print(seed, n, need, scale, flush=True)
    print("compression, 10 x 10 after 200 iterations, m = a = 3: seed, pass, triangles, bits_needed, scale, float64_exact")
    for seed in range(3):
        out, _ = _compress_bits(seed, 200, 150, 10, 10)
        for p, row in enumerate(out, 1):
            if p % 10 == 0 or p == 1:
                print(seed, p, *row, flush=True)
