"""R13 with R4: the sub-sample's void ratio changes only by solid crossing its bounds (BoundaryFlow),
and the readings of "void ratio of the sub-sample" (VoidRatioReadings)."""

from fractions import Fraction

import pytest

from triclast import measures
from triclast.kernel.area import area_below
from triclast.reporters import BoundaryFlow, GradingHistory, VoidRatioReadings
from triclast.scene import Scene
from triclast.simulation import Reporter


class Lineage(Reporter):
    """An independent bookkeeping of the flow: each triangle's own area above / below the bounds, parents by R4's ids."""

    def __init__(self, lo, hi):
        self.lo, self.hi = lo, hi
        self.rows = []

    def _areas(self, st):
        one = st.one
        return {t.id: (t.r, area_below(t.c, self.hi * st.H * one) / one**2, area_below(t.c, self.lo * st.H * one) / one**2,
                       t.area) for t in st}

    def on_pass_start(self, sim):
        self.before = self._areas(sim.state)
        self.next_id = sim.state.next_id

    def on_pass(self, sim, summary):
        after = self._areas(sim.state)
        gone = sorted(set(self.before) - set(after))  # the fractured triangles, ascending (R17)
        parent = {}
        for k, tid in enumerate(gone):  # R4: A takes the next free id, then B
            parent[self.next_id + 2 * k] = tid
            parent[self.next_id + 2 * k + 1] = tid
        flows = {"in_whole": Fraction(0), "in_fragments": Fraction(0), "out_whole": Fraction(0), "out_fragments": Fraction(0)}
        for tid, (r, below_hi, below_lo, area) in after.items():
            src = tid if tid in self.before else parent[tid]
            _, b_hi, b_lo, b_area = self.before[src]
            share = area / b_area  # a child carries half of its parent
            kind = "whole" if r == 0 else "fragments"
            flows["in_" + kind] += below_hi - b_hi * share
            flows["out_" + kind] += below_lo - b_lo * share
        self.rows.append(flows)


@pytest.fixture(scope="module")
def run():
    sc = Scene(nx=5, ny=6, iterations=60, m=2, a=1, max_triangles=400)
    flow, rd, gh = BoundaryFlow(sc.subsample), VoidRatioReadings(sc.subsample), GradingHistory(sc.subsample)
    lin = Lineage(*sc.subsample)
    sim = sc.build_simulation(reporters=[flow, rd, gh, lin])
    sim.initialise(sc.iterations)
    loose = sim.state.copy()
    sim.compress()
    return sc, sim, loose, flow, rd, gh, lin


def test_R13_R4_window_solid_changes_exactly_by_the_flow(run):
    sc, sim, loose, flow, *_ = run
    sub = measures.subsample(loose)
    assert flow.start["solid"] == measures.covered_area(loose, sub)
    solid = flow.start["solid"]
    for r in flow.rows:
        solid += r["in_top_whole"] + r["in_top_fragments"] - r["out_bottom_whole"] - r["out_bottom_fragments"]
        assert solid == r["solid"]
    assert solid == measures.covered_area(sim.state, measures.subsample(sim.state))
    assert flow.rows[-1]["void_ratio"] == measures.subsample_void_ratio(sim.state)
    assert any(r["in_top_fragments"] > 0 for r in flow.rows)  # the scene does move solid across the bounds


def test_R6_every_move_lowers_so_each_flow_is_non_negative(run):
    flow = run[3]
    for r in flow.rows:
        for k in BoundaryFlow.KEYS:
            assert r[k] >= 0, (r["pass"], k)


def test_flow_by_class_equals_a_lineage_bookkeeping_R4(run):
    flow, lin = run[3], run[6]
    assert len(flow.rows) == len(lin.rows)
    for a, b in zip(flow.rows, lin.rows):
        assert a["in_top_whole"] == b["in_whole"] and a["in_top_fragments"] == b["in_fragments"]
        assert a["out_bottom_whole"] == b["out_whole"] and a["out_bottom_fragments"] == b["out_fragments"]


def test_flow_by_level_sums_the_passes(run):
    flow = run[3]
    levels = flow.by_level()
    assert len(levels) == sum(r["level_complete"] for r in flow.rows)
    assert sum(lv["in_top_fragments"] for lv in levels) <= sum(r["in_top_fragments"] for r in flow.rows)


def test_R13_readings_fixed_is_the_curve_and_whole_lies_below_the_surface(run):
    sc, sim, loose, _, rd, _, _ = run
    curve = sim.effect("fracture").curve
    assert [r["fixed"] for r in rd.rows[1:]] == [p["void_ratio"] for p in curve]
    assert rd.rows[0]["fixed"] == measures.subsample_void_ratio(loose)
    first = rd.rows[0]
    h = measures.surface_height(loose)
    assert first["surface"] == h and first["whole"] == measures.void_ratio_below(loose, h)
    lo, hi = sc.subsample
    win = measures.Region(0, lo * h, loose.W, hi * h)
    assert first["moving"] == measures.void_ratio(loose, win)
    # the surface lies below the highest point (one triangle can hold that up), above the centroid
    assert measures.centroid_height(loose) < h <= first["top"]


def test_grading_history_counts_the_subsample_by_centroid(run):
    sim, gh = run[1], run[5]
    inside, _ = measures.generation_counts(sim.state)
    if sim.effect("fracture").history[-1]["level_complete"]:
        assert gh.rows[-1]["counts"] == inside
    assert gh.rows[0]["counts"] == {0: sum(gh.rows[0]["counts"].values())}


def test_reporters_progress_round_trips(run):
    _, _, _, flow, rd, gh, _ = run
    for rep, cls in ((flow, BoundaryFlow), (rd, VoidRatioReadings), (gh, GradingHistory)):
        back = cls()
        back.restore(rep.progress())
        assert back.rows == rep.rows
    back = BoundaryFlow()
    back.restore(flow.progress())
    assert back.start == flow.start and back.to_csv() == flow.to_csv()
