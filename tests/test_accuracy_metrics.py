"""The benchmark's divergence metrics, on cases whose divergence is known because it was injected.

A saboteur kernel (the exact kernel that halves the drop of one chosen
move) gives a run whose first diverging event is known beforehand: the
chosen move of the reference log.  Void-ratio differences and broken
invariants are checked on states built by hand (R13, R7, R11).
"""

from fractions import Fraction as F

import pytest

from triclast.accuracy import (
    compare_runs,
    first_divergence,
    invariants,
    mode_simulation,
    normal_event,
    share_diverged,
    void_ratio_difference,
)
from triclast.kernel.exact import ExactKernel
from triclast.kernel.modes import FloatEpsKernel
from triclast.scene import build_hand_made
from triclast.state import State


class Saboteur(ExactKernel):
    """The exact kernel, except that move number *k* (0-based) drops half as far."""

    def __init__(self, k):
        super().__init__()
        self.k = k
        self.calls = 0

    def halve(self, state, drop2):
        n = self.calls
        self.calls += 1
        if n == self.k:
            # one bit finer, drop2 is the doubled value of half the drop: still exact
            state.rescale(1)
        return ExactKernel.halve(state, drop2)


def reference(seed=0, n=40):
    sim = mode_simulation("exact", nx=5, ny=5, seed=seed, events=True)
    sim.initialise(n)
    return sim


def moves_of(ref):
    """[(move number, event index)] of every move of the reference log."""
    return [(k, i) for k, i in enumerate(i for i, ev in enumerate(ref.events) if ev[0] == "move")]


def test_an_injected_divergence_is_found_at_the_event_it_was_injected():
    ref = reference()
    candidates = moves_of(ref)
    assert len(candidates) >= 3
    for k, index in candidates[:: max(1, len(candidates) // 3)][:3]:
        sab = mode_simulation(Saboteur(k), nx=5, ny=5, seed=0, events=True)
        sab.initialise(40)
        got = compare_runs(ref, sab)
        assert got["first"] == index
        # a shortened drop leaves the triangle loose, and the rule takes it on down: the sample
        # stays a valid packing whatever happens afterwards
        assert got["overlaps"] == 0 and got["unstable"] == 0


def test_share_diverged_counts_injected_runs_within_n_events():
    ref = reference()
    cands = moves_of(ref)
    picks = [cands[0], cands[len(cands) // 2], cands[-1]]
    firsts = [None]  # one clean run
    for k, _ in picks:
        sab = mode_simulation(Saboteur(k), nx=5, ny=5, seed=0, events=True)
        sab.initialise(40)
        firsts.append(first_divergence(ref.events, sab.events))
    assert firsts[1:] == [i for _, i in picks]
    n = picks[1][1] + 1  # the first two injected runs diverge within n events, the third later
    expect = 2 / 4 if picks[2][1] >= n else 3 / 4
    assert share_diverged(firsts, n) == expect
    assert share_diverged(firsts, 0) == 0.0


def test_first_divergence_ignores_representation_and_sees_values():
    a = [("remove", 3), ("move", 4, 0, 2, 1), ("rest", 4, (-1, -1, -1))]
    same_value = [("remove", 3), ("move", 4, 0, 1.0, 0), ("rest", 4, (-1, -1, -1))]
    assert normal_event(a[1]) == ("move", 4, 0, F(1))
    assert first_divergence(a, same_value) is None
    assert first_divergence(a, [("remove", 3), ("move", 4, 0, 1.0 + 2**-52, 0)] + a[2:]) == 1
    assert first_divergence(a, a[:1] + [("move", 4, 1, 2, 1)] + a[2:]) == 1  # direction
    assert first_divergence(a, a[:2] + [("rest", 4, (0, -1, -1))]) == 2  # constraints
    assert first_divergence(a, a + [("remove", 5)]) == 3  # one run went on


def test_r13_void_ratio_difference_of_a_known_removal():
    solid = State.solid(10, 10)
    holed = State.solid(10, 10)
    holed.remove(2 * 10 * 2)  # lower half of square (0, 2): inside the sub-sample [0,10] x [1,6]
    # sub-sample area 50, covered 49.5: e = 0.5 / 49.5
    assert void_ratio_difference(holed, solid) == pytest.approx(1 / 99, rel=1e-15)
    assert void_ratio_difference(holed.copy(FloatEpsKernel()), solid) == pytest.approx(1 / 99, rel=1e-15)
    assert void_ratio_difference(solid, solid) == 0.0


def test_r7_r11_invariants_count_overlaps_and_loose_triangles():
    lower = ((1, 0), (1, 1), (0, 0))
    overlapping = build_hand_made(4, 4, [lower, ((1, F(1, 2)), (1, F(3, 2)), (0, F(1, 2)))], validate=False)
    loose = build_hand_made(4, 4, [lower, ((3, 2), (3, 3), (2, 2))])
    # an overlapping triangle counts as blocked, not as loose: it is one broken invariant, not two
    assert invariants(overlapping) == {"overlaps": 1, "unstable": 0}
    assert invariants(loose) == {"overlaps": 0, "unstable": 1}
    assert invariants(loose.copy(FloatEpsKernel())) == {"overlaps": 0, "unstable": 1}
    assert invariants(State.solid(3, 3)) == {"overlaps": 0, "unstable": 0}


def test_export_is_exact_for_floats_that_left_the_grid():
    st = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0))]).copy(FloatEpsKernel())
    t = st[0]
    st.move(t, 0.1, 0.0)  # 0.1 is a float64, hence a dyadic rational with 55 fractional bits
    st.reindex(t)
    ex = st.exact()
    assert ex[0].vertices()[0][0] == F(1.1) == F(1 + 0.1)
    # R.x = 0 + 0.1 is the float 0.1 itself, the finest coordinate: 55 fractional bits
    assert ex[0].vertices()[2][0] == F(0.1)
    assert ex.scale == F(0.1).denominator.bit_length() - 1 == 55
