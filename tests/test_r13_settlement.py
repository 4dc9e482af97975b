"""R13 and R4 for the whole sample: its settlement (centroid height, a surface one stray triangle cannot hold up,
the void ratio below that surface), the sub-sample's own fractures, and the stated yield rule."""

from fractions import Fraction

import pytest

from triclast import measures
from triclast.reporters import Settlement, SubsampleFractures, VoidRatioReadings
from triclast.scene import Scene
from triclast.simulation import Reporter
from triclast.state import State, square_halves


def stray(st, i, y):
    """The lower half of square column i, lifted so that its base lies at height *y* (a scaled integer)."""
    c, _ = square_halves(i, 0, "/", st.one)
    return (c[0], c[1] + y, c[2], c[3] + y, c[4], c[5] + y)


def test_R13_surface_of_a_solid_array_is_its_height_and_a_missing_half_square_lowers_it_by_its_area_over_W():
    st = State.solid(6, 4)
    assert measures.surface_height(st) == 4
    st.remove(max(st.ids()))
    assert measures.surface_height(st) == 4 - Fraction(1, 2) / 6


def test_R13_one_triangle_resting_on_a_flat_top_raises_the_surface_by_its_area_over_W_the_top_by_its_leg():
    st = State.solid(6, 4)
    st.add(stray(st, 2, 4 * st.one))
    assert Fraction(st.top(), st.one) == 5
    assert measures.surface_height(st) == 4 + Fraction(1, 2) / 6


def test_R13_one_stray_triangle_on_a_loose_sample_holds_up_the_top_not_the_surface():
    sim = Scene(nx=10, ny=10, iterations=300, fracture=False).build_simulation()
    sim.initialise(300)
    st = sim.state
    before_top, before = Fraction(st.top(), st.one), measures.surface_height(st)
    highest = max(st, key=lambda t: t.top)
    i = int(highest.c[0] // st.one) % st.W
    st.add(stray(st, i, st.top()))  # on the highest point: nothing else reaches above it
    assert Fraction(st.top(), st.one) - before_top == 1
    # the raise is its area plus the void it roofs over, over W: well under a tenth of d0 on W = 10
    rise = measures.surface_height(st) - before
    assert 0 < rise <= Fraction(1, 10)


def test_R13_surface_wraps_around_in_x():
    st = State(4, 3)
    st.add(square_halves(3, 0, "/", st.one)[0])
    shifted = State(4, 3, scale=1)
    # the same half-square moved half a leg to the right: it now sticks out across x = W
    c2, _ = square_halves(3, 0, "/", shifted.one)
    shifted.add((c2[0] + 1, c2[1], c2[2] + 1, c2[3], c2[4] + 1, c2[5]))
    assert measures.surface_height(st) == measures.surface_height(shifted) == Fraction(1, 2) / 4


def test_R4_a_split_keeps_the_centroid_height_and_the_surface():
    st = State.solid(4, 3)
    st.remove(max(st.ids()))
    before = measures.centroid_height(st), measures.surface_height(st)
    st.split(min(st.ids()))
    st.split(max(st.ids()))
    assert (measures.centroid_height(st), measures.surface_height(st)) == before
    assert measures.centroid_height(State.solid(4, 3)) == Fraction(3, 2)


def test_R13_void_ratio_below_a_height_counts_the_voids_under_it_only():
    st = State.solid(4, 3)
    assert measures.void_ratio_below(st, 3) == 0
    assert measures.void_ratio_below(st, 4) == Fraction(4, 12)
    st.remove(0)
    assert measures.void_ratio_below(st, 3) == Fraction(1, 2) / Fraction(23, 2)
    assert measures.void_ratio_below(State(4, 3), 2) is None


class SplitLog(Reporter):
    """The sub-sample's fractures by another path: the simulation's split events and the centroids at the pass start."""

    def __init__(self, lo, hi):
        self.lo, self.hi = lo, hi
        self.levels, self.acc = [], {}

    def on_pass_start(self, sim):
        st = sim.state
        self.mark = len(sim.events)
        self.centroid_y = {t.id: (t.r, Fraction(t.c[1] + t.c[3] + t.c[5], 3 * st.one)) for t in st}

    def on_pass(self, sim, summary):
        H = sim.state.H
        for ev in sim.events[self.mark:]:
            if ev[0] == "split":
                r, y = self.centroid_y[ev[1]]
                if self.lo * H <= y < self.hi * H:
                    self.acc[r] = self.acc.get(r, 0) + 1
        if summary["level_complete"]:
            self.levels.append(dict(sorted(self.acc.items())))
            self.acc = {}


@pytest.fixture(scope="module")
def run():
    sc = Scene(nx=5, ny=6, iterations=60, m=2, a=1, max_triangles=400)
    settle, rd, sf = Settlement(), VoidRatioReadings(sc.subsample), SubsampleFractures(sc.subsample)
    log = SplitLog(*sc.subsample)
    sim = sc.build_simulation(reporters=[settle, rd, sf, log], events=True)
    sim.initialise(sc.iterations)
    sim.compress()
    return sc, sim, settle, rd, sf, log


def test_R6_R4_the_centroid_never_rises_in_a_compression(run):
    _, sim, settle, *_ = run
    cs = [r["centroid"] for r in settle.rows]
    assert len(settle.rows) == sim.effect("fracture").passes + 1 and settle.rows[0]["pass"] == 0
    assert all(b <= a for a, b in zip(cs, cs[1:])) and cs[-1] < cs[0]
    last = settle.rows[-1]
    assert last["surface"] == measures.surface_height(sim.state) and last["centroid"] == measures.centroid_height(sim.state)
    assert last["whole"] == measures.void_ratio_below(sim.state, last["surface"])


def test_R13_readings_moving_and_whole_follow_the_surface(run):
    sc, sim, settle, rd, *_ = run
    m = rd.measure(sim.state)
    h = measures.surface_height(sim.state)
    assert m["surface"] == h and m["whole"] == measures.void_ratio_below(sim.state, h)
    lo, hi = sc.subsample
    assert m["moving"] == measures.void_ratio(sim.state, measures.Region(0, lo * h, sim.state.W, hi * h))
    assert m["top"] == Fraction(sim.state.top(), sim.state.one) and m["fixed"] == measures.subsample_void_ratio(sim.state)
    # every level's reading is the state after that level's last pass, as the settlement recorded it
    after = {r["pass"]: r for r in settle.rows}
    assert len(rd.rows) > 3
    for r in rd.rows:
        assert (r["surface"], r["whole"]) == (after[r["pass"]]["surface"], after[r["pass"]]["whole"])


def test_R17_subsample_fractures_are_the_splits_of_the_windows_triangles(run):
    _, sim, _, _, sf, log = run
    curve = sim.effect("fracture").curve
    assert [r["by_generation"] for r in sf.rows] == log.levels
    assert len(sf.rows) == len(curve)
    assert all(r["fractures"] <= p["fractures"] for r, p in zip(sf.rows, curve))
    assert 0 < sum(r["fractures"] for r in sf.rows) < sum(p["fractures"] for p in curve)


def test_settlement_and_subsample_fractures_progress_round_trips(run):
    _, _, settle, _, sf, _ = run
    back = Settlement()
    back.restore(settle.progress())
    assert back.rows == settle.rows and back.to_csv() == settle.to_csv()
    sf._pending = {3: 2}
    back = SubsampleFractures()
    back.restore(sf.progress())
    assert back.rows == sf.rows and back._pending == {3: 2}
    sf._pending = {}


def test_yield_is_the_first_pass_at_which_the_fractures_reach_the_share_of_the_initial_triangles(run):
    _, sim, *_ = run
    hist = sim.effect("fracture").history
    n0 = hist[0]["n"]
    for share in measures.YIELD_SHARES:
        y = measures.yield_point(hist, share)
        k = y["pass"] - 1
        total = sum(h["fractures"] for h in hist[:k + 1])
        assert total == y["fractures"] and total >= share * n0 > total - hist[k]["fractures"]
        assert y["stress"] == hist[k]["stress"]
    ys = [measures.yield_point(hist, s)["stress"] for s in measures.YIELD_SHARES]
    assert ys == sorted(ys)
    assert measures.yield_point(hist, Fraction(1, 100)) != measures.yield_point(hist, Fraction(25, 100))
    assert measures.yield_point(hist, 100) is None


def brute_surface(st):
    """(1/W) ∫ top(x) dx by the definition: at the midpoint of every interval between vertex abscissae, the highest
    covered point over every image of every triangle (exact Fractions)."""
    one, w = st.one, st.W
    tris = [[(Fraction(c[i] + off * w * one, one), Fraction(c[i + 1], one)) for i in (0, 2, 4)]
            for c in (t.c for t in st) for off in (-1, 0, 1)]
    xs = sorted({Fraction(0), Fraction(w)} | {x for tri in tris for x, _ in tri if 0 < x < w})
    total = Fraction(0)
    for a, b in zip(xs, xs[1:]):
        m = (a + b) / 2
        best = Fraction(0)
        for tri in tris:
            for (x1, y1), (x2, y2) in zip(tri, tri[1:] + tri[:1]):
                if min(x1, x2) < m < max(x1, x2):
                    best = max(best, y1 + (y2 - y1) * (m - x1) / (x2 - x1))
        total += (b - a) * best
    return total / w


def test_R13_surface_is_the_mean_of_the_highest_solid_by_its_definition(run):
    # a compressed sample: fragments of many generations, triangles across x = W, a rough surface
    _, sim, *_ = run
    assert measures.surface_height(sim.state) == brute_surface(sim.state)
    loose = Scene(nx=4, ny=5, iterations=40, fracture=False).build_simulation()
    loose.initialise(40)
    assert measures.surface_height(loose.state) == brute_surface(loose.state)


def _centroid_in_python_integers(st):
    # the definition itself, sum(area * centroid y) / sum(area), in Python integers and Fractions: no int64 anywhere
    num = den = 0
    for t in st:
        c = t.c
        a2 = abs((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]))
        num += a2 * (c[1] + c[3] + c[5])
        den += a2
    return Fraction(num, 3 * den * st.one)


@pytest.mark.parametrize("bits", [4, 16, 19, 20, 22, 24])
def test_R13_the_centroid_stays_exact_when_fine_fragments_refine_the_scale(bits):
    # a 20 x 20 solid array with one fragment of leg 2**-bits on its top: its coordinates (20 * 2**bits) fit the
    # int64 path of the measures, but twice a unit triangle's area (2**(2 bits)) times its three heights (up to
    # 60 * 2**bits) does not from about 19 bits on.  The figure-9 size study's 20 x 20 seed 11 crossed it at pass
    # 206: its settlement.csv centroid fell from 8.93 to 3.30 d0 in one pass while its surface moved by 0.003 d0
    st = State.solid(20, 20)
    st.rescale(bits)
    leg = 1  # 2**-bits d0
    st.add((0, 20 * st.one, leg, 20 * st.one, 0, 20 * st.one + leg))
    assert st.scale == bits
    exact = _centroid_in_python_integers(st)
    assert measures.centroid_height(st) == exact
    assert measures.settlement(st)["centroid"] == exact == Settlement.measure(st)["centroid"]
    assert 10 < exact < 10 + Fraction(1, 100)  # the array's 10, raised a hair by the fragment


def _settlement_by_definition(st):
    # top, surface, centroid and whole void ratio from their definitions, in Python integers and Fractions only
    from triclast.kernel.area import area_below

    h = brute_surface(st)
    s = sum((area_below(t.c, h * st.one) for t in st), Fraction(0)) / (st.one * st.one)
    return {"top": Fraction(max(t.c[i] for t in st for i in (1, 3, 5)), st.one), "surface": h,
            "centroid": _centroid_in_python_integers(st), "whole": (st.W * h - s) / s}


# an 8 x 8 array puts the measures' switches at powers of two: coordinates enter int64 (_coords) up to 24 bits, the
# surface's envelope stays in int64 up to 53 bits (3 W one + top < 2**59) and runs on Python integers from 54 on, and
# the centroid's products pass 2**63 from 20 bits on
@pytest.mark.parametrize("bits", [4, 19, 20, 24, 25, 53, 54, 60, 64])
def test_R13_the_settlement_stays_exact_on_both_sides_of_every_switch_of_the_measures(bits):
    # one fragment of leg 2**-bits on the top, one unit off the grid of whole d0 (x = 3 + 2**-bits): past 53 bits
    # its abscissae are no float64, the way a searchsorted through floats lost it (the surface came out as 8 and the
    # whole void ratio as 0, the fragment not seen)
    st = State.solid(8, 8)
    st.rescale(bits)
    x, y = 3 * st.one + 1, 8 * st.one
    st.add((x, y, x + 1, y, x, y + 1))
    assert st.scale == bits
    exact = _settlement_by_definition(st)
    assert exact["surface"] == 8 + Fraction(1, 2 * 8 * st.one * st.one)  # the fragment's area over W
    assert measures.surface_height(st) == exact["surface"]
    assert measures.centroid_height(st) == exact["centroid"]
    assert measures.settlement(st) == exact
    assert Settlement.measure(st) == exact
    from triclast.kernel.area import area_below

    # a height beyond int64 at the scale too: the int64 heights of the triangles are compared with it as integers
    heights = [exact["surface"], Fraction(8), 8 + Fraction(1, 2 * st.one), Fraction(9), Fraction(2**70)]
    assert measures.solid_below_each(st, heights) == [
        sum((area_below(t.c, h * st.one) for t in st), Fraction(0)) / (st.one * st.one) for h in heights]


def test_R13_the_surface_sees_a_fragment_whose_height_float64_ties_with_the_surface_below_it():
    # past 2**53 the envelope stops early once every interval is at least as high as the next triangle in order of
    # height.  Ordered through float64, the 2**61-high top row, 33 fragments just below it and one fragment of
    # 2**-60 on it (x in [2**-60, 2**-59], abscissae float64 holds) tie; the row and 32 fragments fill the first
    # 64, the 33rd (below the row) passed the test and the one on top was never looked at: the surface came out as 2
    st = State.solid(32, 2)
    st.rescale(60)
    one, h = st.one, 2 * st.one
    lowers = [t for t in st if t.c[3] == h and t.c[1] == t.c[5] == h - one]  # top-row halves with one vertex at h
    assert len(lowers) == 32
    for t in lowers:
        st.remove(t.id)
    for t in lowers:  # a fragment of 2**-60 in the corner each lower half left: its highest point 2**-60 below h
        cx = t.c[0]
        st.add((cx, h - 1, cx, h, cx - 1, h - 1))
    st.add((one, h - 3, one, h - 2, one - 1, h - 3))
    st.add((1, h, 2, h, 1, h + 1))
    assert measures.surface_height(st) == brute_surface(st)
