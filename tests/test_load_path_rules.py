"""The load paths' rules (R22-R24) where no earlier test held them: each test fails on a mutant that passed the rest.

bench/load_path_mutants.py runs the load paths' mutants (effects/loads.py,
kernel/support.py, the kernels' ``supports`` and ``above``) against the
doctests, tests/test_r21_r27_load_paths.py, the load-path golden sets in
both kernels and the golden load tests; the mutants those let through are
the reason for each test here (docs/robustness.md lists them).  Every
answer of the certified Shapely kernel is checked against the exact
kernel's, and its fallbacks where the documented bounds decide.
"""

from __future__ import annotations

from fractions import Fraction as F

import pytest

from triclast.build import build_hand_made
from triclast.effects.loads import LoadPaths
from triclast.kernel.exact import EXACT, ExactKernel
from triclast.kernel.shapely_kernel import LOAD_BITS, LOAD_COORD, SPAN_BITS, ShapelyKernel
from triclast.scene import Scene
from triclast.state import FLOOR, State


def flat_top(x: F, y: F, leg: F = F(1)) -> tuple:
    """An axis-aligned triangle with its flat top at height *y* from *x* to *x* + *leg* (right angle top left)."""
    return (x, y), (x, y - leg), (x + leg, y)


def flat_bottom(x: F, y: F, leg: F = F(1)) -> tuple:
    """An axis-aligned triangle with its flat bottom at height *y* from *x* to *x* + *leg* (right angle bottom left)."""
    return (x, y), (x + leg, y), (x, y + leg)


def both(width: int, tris: list) -> tuple:
    """The hand-made state in the exact kernel and in a fresh certified Shapely kernel: (exact state, shapely state, kernel)."""
    k = ShapelyKernel()
    ex = build_hand_made(width, 4, tris)
    return ex, ex.copy(k), k


def test_r24_above_is_certified_with_the_reach_and_its_carry_within_50_bits():
    assert SPAN_BITS == 50
    # b's flat bottom 2**-k above t's flat top at height 1: the pair's coordinates span k + 2 bits (the
    # largest below 4, the finest 2**-k), and GEOS sweeps t up by the reach b.y1 - t.y0 + 2**-k (just below
    # 3: k + 2 bits) to the region's top near 3, one bit more for the carry of the sum: k + 3 in all.
    # So k = 47 is certified and k = 48 goes to the exact comparison, counted.
    for k, certified in ((47, True), (48, False)):
        gap = F(1, 2**k)
        ex, st, kern = both(16, [flat_top(F(2), F(1)), flat_bottom(F(2), 1 + gap)])
        assert kern.above(st, st[0], st[1], 0) is EXACT.above(ex, ex[0], ex[1], 0) is True
        assert dict(kern.fallbacks) == ({} if certified else {LOAD_BITS: 1}), (k, kern.fallbacks)


def test_r24_above_sweeps_one_unit_past_the_upper_triangles_top_and_certifies_that_reach():
    # the reach is b.y1 - t.y0 plus one unit of the grid: with b's top at 2 - 2**-48 over t's bottom at 0, that is
    # exactly 2: 50 bits at the scale 2**-48 and one more for the carry of the sum, 51, so GEOS is not trusted
    # (the coordinates alone span 49 bits)
    top = 2 - F(1, 2**48)
    ex, st, kern = both(4, [flat_top(F(0), F(1, 2), F(1, 2)), flat_top(F(0), top)])
    assert st.scale == 48
    assert kern.above(st, st[0], st[1], 0) is EXACT.above(ex, ex[0], ex[1], 0) is True
    assert dict(kern.fallbacks) == {LOAD_BITS: 1}


@pytest.mark.parametrize("k", [46, 60])
def test_r22_an_extent_across_the_seam_is_the_images_also_when_float64_cannot_tell(k):
    # W = 16: t's flat bottom over [31/2 + 2**-k, 33/2 + 2**-k] at height 1 rests on the image (ox = +W) of b,
    # stored over [0, 1] with its flat top at 1; the contact is [16, 33/2 + 2**-k], an x-extent of 1/2 + 2**-k.
    # Its coordinates need k + 5 bits (46: beyond the span; 60: beyond float64), so the extent is the exact one
    # of the image, counted
    d = F(1, 2**k)
    ex, st, kern = both(16, [flat_top(F(0), F(1)), flat_bottom(F(31, 2) + d, F(1))])
    got = kern.supports(st, st[1], [(st[0], st.Wsc)])
    assert got == EXACT.supports(ex, ex[1], [(ex[0], ex.Wsc)]) == [(0, st.Wsc, int((F(1, 2) + d) * st.one))]
    assert kern.fallbacks[LOAD_BITS if k == 46 else LOAD_COORD] == 1, kern.fallbacks


def test_r22_a_contact_geos_gives_off_the_vertices_is_never_trusted():
    # defensive, asked directly: GEOS's intersection of two touching triangles is their common vertex or the
    # overlap of two collinear edges, ends that are vertices of the two; a contact with an end anywhere else
    # (here a segment of the right length on the grid, a quarter off) goes to the exact extent, counted
    import shapely

    from triclast.kernel.shapely_kernel import LOAD_VERTEX

    ex, st, kern = both(16, [flat_top(F(2), F(1)), flat_bottom(F(2), F(1))])
    cache = kern._cache(st)
    me, im = kern._image(cache, st, st[1], 0), kern._image(cache, st, st[0], 0)
    assert kern._extent(st, me, im, shapely.LineString([(2, 1), (3, 1)])) == st.one        # the true contact
    assert kern._extent(st, me, im, shapely.LineString([(2.25, 1), (3.25, 1)])) is None    # ends off the vertices
    assert dict(kern.fallbacks) == {LOAD_VERTEX: 1}
    assert kern.supports(st, st[1], [(st[0], 0)]) == EXACT.supports(ex, ex[1], [(ex[0], 0)]) == [(0, 0, st.one)]


def test_r23_a_triangle_on_corners_alone_passes_the_floor_its_equal_share(kernel):
    # a 'v' of hypotenuse 1 (on top) stands on its apex at (1/2, 0) and leans its left face on the top corner of a
    # small flat-topped piece at (1/4, 1/4): two corner contacts and no face, so each takes half (R23), the floor too
    v = ((F(1, 2), F(0)), (F(1), F(1, 2)), (F(0), F(1, 2)))
    piece = flat_top(F(0), F(1, 4), F(1, 4))
    st = build_hand_made(3, 2, [v, piece]).copy(kernel)
    lp = LoadPaths(st)
    lp.update()
    assert lp.rests_on[0] == [(FLOOR, 0), (1, 0)] and lp.shares[0] == [(FLOOR, F(1, 2)), (1, F(1, 2))]
    assert lp.exposed == {0: 1} and lp.load[0] == 1 and lp.load[1] == F(1, 2)     # the piece lies under the 'v'
    # the floor receives half the 'v' and all of the piece: 1/2 + 1/2, and W = 3 is accounted for exactly
    assert lp.to_floor == 1 and lp.floor_exposed == 2 and lp.balance() == 0


class _CountingAbove(ExactKernel):
    """The exact kernel, counting the pairs R24's envelope asks about."""

    def __init__(self) -> None:
        super().__init__()
        self.asked: list[tuple[int, int]] = []

    def above(self, state, t, b, ox):
        self.asked.append((t.id, b.id))
        return super().above(state, t, b, ox)


@pytest.mark.parametrize("pattern", ["/", "\\"])
def test_r24_the_envelope_stops_below_the_top_row_of_a_solid_array(pattern):
    # the envelope takes the triangles in descending tops and stops once every x is held and the next top is no
    # higher than the lowest bottom of a holder: in a solid array, only the top row's triangles are ever compared
    kern = _CountingAbove()
    st = State.solid(10, 10, pattern, kernel=kern)
    lp = LoadPaths(st)
    lp.update()
    top_row = {t.id for t in st if t.s[3] == 10 * st.one}
    assert kern.asked and {i for pair in kern.asked for i in pair} <= top_row
    assert sum(lp.exposed.values()) == 10 and set(lp.exposed) <= top_row


def _same_as_a_full_update(lp: LoadPaths) -> None:
    full = LoadPaths(lp.state, unit_weight=lp.unit_weight, incremental=False)
    full.update()
    assert lp.rests_on == full.rests_on and lp.shares == full.shares and lp.exposed == full.exposed
    assert lp.load == full.load and lp.weight_load == full.weight_load and lp.factors == full.factors


def test_r23_r25_a_face_replacing_corners_takes_the_load_off_the_corners_it_leaves():
    # a unit block rests on the apexes of two small roofs at its ends (corners alone, half each).  A flat-topped
    # piece moves in under the block's middle, touching neither roof: its top face bears the block, which now
    # passes everything to it (R23).  The roofs, no longer among the block's shares and touching nothing that
    # changed, must drop to nothing at the next (incremental) update
    h = F(1, 8)
    roofs = [((x + h, h), (x, F(0)), (x + 2 * h, F(0))) for x in (F(0), F(3, 4))]
    block = ((F(1), h), (F(1), h + 1), (F(0), h))
    piece = flat_top(F(2), h, h)
    st = build_hand_made(4, 3, [*roofs, block, piece])
    lp = LoadPaths(st)
    lp.update()
    assert lp.shares[2] == [(0, F(1, 2)), (1, F(1, 2))] and lp.load[0] == lp.load[1] == F(1, 2)
    st.move(st[3], -3 * st.one // 2, 0)
    st.reindex(st[3])
    lp.update()
    assert lp.shares[2] == [(3, 1)] and lp.load[3] == 1
    assert lp.load[0] == lp.load[1] == 0
    _same_as_a_full_update(lp)


@pytest.mark.parametrize("unit_weight", [0.0, 0.5])
def test_r24_r25_removing_triangles_one_by_one_the_incremental_loads_are_the_full_ones(unit_weight):
    # a loose sample (R12), then every third triangle removed in turn with nothing falling: buried triangles whose
    # supporters lose their load, top ones whose removal uncovers triangles they did not rest on (voids, overhangs)
    sc = Scene.from_dict({"sample": {"nx": 6, "ny": 6}, "run": {"iterations": 150, "seed": 3}})
    sim = sc.build_simulation()
    sim.initialise(sc.iterations)
    st = sim.state
    lp = LoadPaths(st, unit_weight=unit_weight)
    lp.update()
    for tid in sorted(st.tris)[::3]:
        st.remove(tid)
        lp.update()
        _same_as_a_full_update(lp)
        assert lp.balance() == 0


def test_r24_a_triangle_uncovered_by_a_removal_takes_the_load_over_its_new_exposed_width():
    # a block rests on a unit pillar's top and overhangs half of a small triangle on the floor that it does not
    # touch; the block removed, the small triangle's exposed width grows from 1/4 to its whole 1/2, and so does
    # its load (R24): nothing it rests on or bears changed, only what lies above it
    pillar = [((F(1), F(0)), (F(1), F(1)), (F(0), F(0))), ((F(0), F(1)), (F(0), F(0)), (F(1), F(1)))]
    block = ((F(1, 2), F(1)), (F(3, 2), F(1)), (F(1, 2), F(2)))
    small = flat_bottom(F(5, 4), F(0), F(1, 2))
    st = build_hand_made(3, 3, [*pillar, block, small])
    lp = LoadPaths(st)
    lp.update()
    assert lp.exposed[3] == lp.load[3] == F(1, 4) and lp.shares[2] == [(1, 1)]
    st.remove(2)
    lp.update()
    assert lp.exposed[3] == lp.load[3] == F(1, 2) and lp.stress_factor(3) == 1
    _same_as_a_full_update(lp)
