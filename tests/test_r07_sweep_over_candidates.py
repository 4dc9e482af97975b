"""R7: the exact kernel's sweep over a candidate set gives enter2's answer, pair by pair, in any order.

The sweep (:func:`triclast.kernel.exact.first_contact_of`) passes candidates by on comparisons alone (behind
the motion, met later than the drop found, met at it with a larger id), so the order of the candidates decides
which tests it takes; these tests run it on every triangle of loosened and crushed samples, in both patterns,
with the candidates shuffled, against the pairwise :func:`~triclast.kernel.sweep.enter2` and its smallest id.
"""

import random

import pytest

from conftest import init_sim
from triclast.effects import Falling
from triclast.effects.fracture import Fracture
from triclast.kernel.exact import first_contact_of
from triclast.kernel.sweep import DIRECTIONS, Overlap, enter2
from triclast.simulation import Simulation


def pairwise(a, t, d, cands):
    """The first contact by enter2, one candidate at a time: the smallest doubled drop, the smallest id at it."""
    best = bid = None
    for b, ox in cands:
        if b is t:
            continue
        v = enter2(a, b.s, ox, d)
        if v is not None and (best is None or v < best or (v == best and b.id < bid)):
            best, bid = v, b.id
    return best, bid


def around(st, t, reach):
    """Every (Tri, ox) near t, t and its images among them."""
    s = t.s
    return st.neighbours((s[0] - reach, s[2] - reach, s[1] + reach, s[3] + reach))


def states():
    loose = init_sim(6, 6, seed=0, pattern="/")
    loose.initialise(40)
    yield "loose /", loose.state
    back = init_sim(5, 6, seed=2, pattern="\\")
    back.initialise(40)
    yield "loose \\", back.state
    crushed = init_sim(4, 4, seed=1)
    crushed.initialise(20)
    comp = Simulation(crushed.state, stream=crushed.stream, effects=[Falling(), Fracture(m=3, a=3, max_triangles=90)])
    comp.compress(6)
    yield "crushed", comp.state


@pytest.mark.parametrize("name, st", list(states()), ids=lambda v: v if isinstance(v, str) else "")
def test_r07_sweep_over_shuffled_candidates_is_pairwise_enter2(name, st):
    rng = random.Random(7)
    swept = ties = 0
    for t in st:
        cands = around(st, t, 3 * st.one)
        for d in DIRECTIONS:
            want = pairwise(t.s, t, d, cands)
            for _ in range(4):
                rng.shuffle(cands)
                assert first_contact_of(t.s, d, cands, t) == want, (name, t.id, d)
            swept += 1
            ties += want[0] is not None and sum(enter2(t.s, b.s, ox, d) == want[0] for b, ox in cands if b is not t) > 1
    assert swept == 3 * len(st) and ties > len(st) // 2  # the samples hold ties at the drop found, often


@pytest.mark.parametrize("name, st", list(states()), ids=lambda v: v if isinstance(v, str) else "")
def test_r07_an_overlap_is_found_in_any_order(name, st):
    rng = random.Random(11)
    found = 0
    for t in st:
        s = t.s
        h = s[3] - s[2]
        a = (s[0], s[1], s[2] - h, s[3] - h, s[4] - h, s[5] - h, s[6] + h, s[7] + h)  # t its height lower
        cands = around(st, t, 3 * st.one)
        for d in DIRECTIONS:
            try:
                want = pairwise(a, t, d, cands)
            except Overlap:
                want = Overlap
            for _ in range(3):
                rng.shuffle(cands)
                try:
                    got = first_contact_of(a, d, cands, t)
                except Overlap:
                    got = Overlap
                assert got == want, (name, t.id, d)
            found += want is Overlap
    assert found > len(st)  # most triangles rest on another: lowered, they overlap it (found in every direction)
