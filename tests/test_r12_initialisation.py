"""R12: removal index, replenishment trigger, and the loose sample's invariants."""

from fractions import Fraction as F

import pytest

from conftest import init_sim
from triclast.effects import Falling, Removal, Replenishment
from triclast.io import state_hash
from triclast.measures import total_area
from triclast.rng import ReplayStream
from triclast.simulation import Simulation
from triclast.state import State


def test_r12_removal_index_is_exact_floor_not_float_product():
    # b chosen so that u * n rounds up to 2.0 in float while floor(b n / 2**53) = 1
    n = 3
    b = (2 * 2**53 - 1) // 3
    assert (2 * 2**53 - 1) % 3 == 0
    assert int(b * 2.0**-53 * n) == 2  # what the float product would pick
    st = State.solid(3, 1)
    for tid in (3, 4, 5):
        st.remove(tid)
    sim = Simulation(st, stream=ReplayStream([b]), effects=[Removal()])
    removed = sim.effect("removal").apply()
    assert removed == 1  # position k = 1 of the ascending ids [0, 1, 2]


def _replenish_sim(state):
    return Simulation(state, stream=ReplayStream([]), effects=[Falling(), Replenishment("/")])


def test_r12_replenishes_exactly_when_top_is_at_most_h_minus_1():
    st = State.solid(3, 2)
    for tid in range(6, 12):  # the whole top row
        st.remove(tid)
    sim = _replenish_sim(st)
    sim.start()
    assert sim.effect("replenishment").apply() == 1
    assert [t.id for t in sim.state][-6:] == list(range(12, 18))
    assert total_area(sim.state) == 6
    sim.check()


def test_r12_no_row_while_any_point_is_above_h_minus_1():
    st = State.solid(3, 2)
    for tid in range(6, 11):  # leave one triangle of the top row: top stays at 2 > 1
        st.remove(tid)
    sim = _replenish_sim(st)
    sim.start()
    assert sim.effect("replenishment").apply() == 0
    assert len(sim.state) == 7


def test_r12_fresh_rows_split_with_the_sample_pattern():
    st = State.solid(2, 2, "\\")
    for tid in range(4, 8):
        st.remove(tid)
    sim = Simulation(st, stream=ReplayStream([]), effects=[Falling(), Replenishment("\\")])
    sim.start()
    sim.effect("replenishment").apply()
    new = [sim.state[t].vertices() for t in (8, 9)]
    assert new[0] == ((0, 1), (1, 1), (0, 2)) and new[1] == ((1, 2), (0, 2), (1, 1))


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_r12_invariants_after_random_runs(seed):
    """No overlap (checked by Shapely on the exact coordinates), all resting, areas add up."""
    from shapely.geometry import Polygon

    sim = init_sim(6, 6, seed=seed)
    sim.initialise(150)
    st = sim.state
    sim.check()
    assert st.float64_exact()
    polys = {}
    for t in st:
        for k in (-1, 0, 1):
            polys[(t.id, k)] = Polygon([(float(x) + k * st.W, float(y)) for x, y in t.vertices()])
    items = list(polys.items())
    for i, ((ida, _ka), pa) in enumerate(items):
        for (idb, _kb), pb in items[i + 1:]:
            if ida != idb:
                assert pa.intersection(pb).area == 0, (ida, idb)
    assert total_area(st) == F(len(st), 2)
    covered = sum(F(p.area) for (tid, k), p in polys.items() if k == 0)
    assert covered == total_area(st)


def test_r12_same_seed_same_hash_different_seeds_differ():
    hashes = []
    for seed in (0, 0, 1):
        sim = init_sim(5, 5, seed=seed)
        sim.initialise(80)
        hashes.append(state_hash(sim.state))
    assert hashes[0] == hashes[1] != hashes[2]


def test_r12_resume_from_saved_state_matches_uninterrupted(tmp_path):
    from triclast.io import load_state, save_state

    whole = init_sim(5, 5, seed=7)
    whole.initialise(60)
    first = init_sim(5, 5, seed=7)
    first.initialise(25)
    save_state(tmp_path / "s.json", first.state, first.stream)
    state, stream = load_state(tmp_path / "s.json", with_stream=True)
    second = Simulation(state, stream=stream, effects=[Removal(), Falling(), Replenishment("/")])
    second.initialise(35)
    assert state_hash(second.state) == state_hash(whole.state)
    assert second.stream.drawn == whole.stream.drawn


def _site_shape(vertices):
    """A triangle's vertices relative to the corner of its unit square, or None when it is not half of one."""
    xs, ys = [v[0] for v in vertices], [v[1] for v in vertices]
    x0, y0 = min(xs), min(ys)
    if any(F(c).denominator != 1 for c in xs + ys) or max(xs) - x0 != 1 or max(ys) - y0 != 1:
        return None
    return (x0, y0), frozenset((x - x0, y - y0) for x, y in vertices)


@pytest.mark.parametrize("pattern", ["/", "\\"])
def test_r12_the_loose_sample_is_the_solid_array_with_vacancies(pattern):
    """Removal and falls of whole triangles leave every triangle on a site of the solid array: every void is an
    empty half-square, and the sub-sample's e0 is its vacant sites over its occupied ones (docs/paper.md, 'What
    figure 9 needs')."""
    from triclast.measures import subsample, subsample_void_ratio

    solid_shapes = {_site_shape(t.vertices())[1] for t in State.solid(10, 10, pattern)}
    assert len(solid_shapes) == 2  # the two halves of a square the pattern cuts
    for seed in range(3):
        sim = init_sim(10, 10, seed=seed, pattern=pattern)
        sim.initialise(1000)
        st = sim.state
        sites = set()
        for t in st:
            site = _site_shape(t.vertices())
            assert site is not None and site[1] in solid_shapes, (seed, t.id, t.vertices())
            (x0, y0), shape = site
            sites.add((x0 % st.W, y0, shape))
        assert len(sites) == len(st)  # no two on one site
        sub = subsample(st)
        assert sub.y0.denominator == sub.y1.denominator == 1  # the 10 x 10 window's bounds are whole rows
        inside = 2 * st.W * (sub.y1 - sub.y0)
        occupied = sum(1 for _x, y, _s in sites if sub.y0 <= y < sub.y1)
        assert 0 < inside - occupied < inside
        assert subsample_void_ratio(st) == F(inside - occupied, occupied)
