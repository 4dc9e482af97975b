"""The certified Shapely kernel's contact side (R15) decides as the exact kernel does, on the inputs that catch it when it does not.

Each test names the wrong answer it is there to catch (issue 27: mutants of
kernel/shapely_kernel.py that no earlier test saw); every case is checked
against the exact kernel, with both ways of asking the Shapely kernel:
``contacts="pass"`` (one vectorised GEOS call per update, the default) and
``contacts="triangle"`` (the protocol's loop over :meth:`touching`).  The
numbers the module documents (the 2**-40 margin, the 50-bit span, the
500-bit range, one decision per pair, the fallback kinds) are pinned here
too.  ``bench/shapely_contact_mutants.py`` runs this file against each
mutant (docs/robustness.md).
"""

from __future__ import annotations

import warnings
from fractions import Fraction as F

import pytest

from triclast.accuracy import mode_simulation
from triclast.build import build_hand_made
from triclast.kernel.contact import EPS
from triclast.kernel.exact import EXACT
from triclast.kernel.shapely_kernel import (
    CONTACT_BITS,
    CONTACT_COORD,
    CONTACT_TOL,
    DISTANCE_MARGIN,
    RANGE_BITS,
    SPAN_BITS,
    ShapelyKernel,
)
from triclast.kernel.sweep import Overlap

WAYS = ("pass", "triangle")


def _unit_right(x0: F) -> tuple:
    """A generation-0 triangle with its vertical leg at x = x0 on the floor, pointing left."""
    return (x0, 0), (x0, 1), (x0 - 1, 0)


def _leg_left(x0: F, leg: F) -> tuple:
    """An axis-aligned triangle of leg *leg* with its vertical leg at x = x0 on the floor, pointing right."""
    return (x0, 0), (x0 + leg, 0), (x0, leg)


def _contacts(tris, eps, width=8, height=2, kernel=None):
    """The contact lists of every triangle by *kernel* (default: the exact kernel)."""
    st = build_hand_made(width, height, tris).copy(kernel=kernel or EXACT)
    k = st.kernel
    return sorted(k.contacts_of(st, sorted(st.tris), eps)), k


def _padding(width):
    """At least 64 triangles of whole unit squares from y = 10 up, far from any case: a state that large takes
    contacts="pass"'s one-query path (a few triangles take its R-tree path)."""
    rows = -(-32 // width)
    return [t for j in range(10, 10 + rows) for i in range(width)
            for t in (((i, j), (i + 1, j), (i, j + 1)), ((i + 1, j + 1), (i, j + 1), (i + 1, j)))]


def _agree(tris, eps, width=8, height=2):
    """The exact kernel's contacts, checked equal to both Shapely ways, each case alone and beside the padding
    (both paths of contacts="pass"); returns them and the pass kernel's fallbacks (the padding adds none)."""
    want, _ = _contacts(tris, eps, width, height)
    seen = {}
    for way in WAYS:
        got, k = _contacts(tris, eps, width, height, ShapelyKernel(contacts=way))
        assert got == want, f"contacts={way!r}: {got} against the exact {want}"
        seen[way] = k
    n = len(tris)
    padded = tris + _padding(width)
    for way in WAYS:
        got, k = _contacts(padded, eps, width, height, ShapelyKernel(contacts=way))
        mine = [(tid, sorted(b for b in bs if b < n)) for tid, bs in got if tid < n]
        assert mine == [(tid, sorted(bs)) for tid, bs in want], f"contacts={way!r} beside the padding: {mine}"
        assert k.fallbacks == seen["pass"].fallbacks, (way, k.fallbacks)
    return want, seen["pass"].fallbacks


def _pair(found):
    """Whether triangles 0 and 1 were found in contact (from either side)."""
    d = dict(found)
    return 1 in d.get(0, []) or 0 in d.get(1, [])


# ------------------------------------------------------------- tiny fragments (GEOS NaN and wrong zeros)
@pytest.mark.parametrize("e", [536, 540, 560, 600, 1100, 1200])
@pytest.mark.parametrize("step, touching", [(F(1, 4), True), (F(1, 2), False)])
def test_r15_fragments_finer_than_2_to_the_minus_536_are_decided_exactly(e, step, touching):
    # legs u = 2**-e (generation 2e), hypotenuse facing hypotenuse, B's right angle at (u + step u) on the
    # diagonal: their distance is sqrt(2) step u, their boxes overlap (a candidate pair either way); eps 1/2,
    # the tolerance u/2.  GEOS gives NaN distances from about 2**-536 on, 0.0 for the pair 0.71 u apart at
    # 2**-536, and the coordinates are subnormal or zero beyond 2**-1022: the pair must reach the exact test,
    # neither dropped nor decided by those floats
    u = F(1, 2**e)
    x = u + step * u
    found, fallbacks = _agree([((0, 0), (u, 0), (0, u)), ((x, x), (x - u, x), (x, x - u))], F(1, 2))
    assert _pair(found) is touching
    # beyond the 500-bit range: never a float answer; coordinates below 2**-1074 (with their gaps) are no float64 at all
    assert fallbacks[CONTACT_COORD if e > 1000 else CONTACT_BITS] == 1 and sum(fallbacks.values()) == 1


def test_r15_geos_nan_distances_of_tiny_fragments_warn_no_user():
    # GEOS gives NaN distances for fragments finer than about 2**-536 (numpy: "invalid value encountered in
    # distance"); the certified kernel never uses one (outside the 500-bit range the exact test decides), so a
    # compression pass through them, or their contacts asked at eps 1/2, must warn nobody.  shapely-float does
    # take the NaN (as "no contact") and still says so
    u = F(1, 2**600)
    x = u + u / 4
    tris = [((0, 0), (u, 0), (0, u)), ((x, x), (x - u, x), (x, x - u)), _leg_left(F(2), F(1))]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sim = mode_simulation(ShapelyKernel(), state=build_hand_made(8, 2, tris), init=False, fracture=dict(m=3, a=3))
        sim.compress(1)
        assert sim.state.kernel.fallbacks[CONTACT_BITS] > 0  # GEOS was asked about the pair, then the exact test
        found, _ = _agree(tris[:2], F(1, 2))
        assert _pair(found)
    with pytest.warns(RuntimeWarning, match="invalid value encountered in distance"):
        _contacts(tris[:2], F(1, 2), kernel=ShapelyKernel(certify=False))


@pytest.mark.parametrize("y0", [F(0), F(1, 2)], ids=["on-the-floor", "halfway-up"])
@pytest.mark.parametrize("eps, touching", [(F(1, 2), True), (EPS, False)], ids=["eps-1/2", "eps-1e-6"])
def test_r15_geos_divisions_by_zero_beside_a_unit_triangle_warn_no_user(y0, eps, touching):
    # a fragment of leg u = 2**-600 u/2 to the right of a unit triangle's vertical leg (x = 0), on the floor or
    # halfway up it: GEOS's point-to-segment distance divides by the fragment's squared edge lengths, which
    # underflow to 0 (numpy: "divide by zero encountered in distance"), and its answers are wrong (0.0, or the
    # unit triangle's 0.71 the other way round).  The pair spans more than 500 bits, so the exact test decides
    # it (in contact at eps 1/2, whose tolerance for the fragment is u/2, not at 1e-6) and nobody is warned;
    # shapely-float takes GEOS's answer and still says so
    u = F(1, 2**600)
    tris = [((0, 0), (0, 1), (-1, 0)), ((u / 2, y0), (3 * u / 2, y0), (u / 2, y0 + u))]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found, fallbacks = _agree(tris, eps)
    assert _pair(found) is touching
    assert fallbacks[CONTACT_BITS if y0 == 0 else CONTACT_COORD] == 1 and sum(fallbacks.values()) == 1
    with pytest.warns(RuntimeWarning) as seen:  # GEOS's NaNs too ("invalid value")
        _contacts(tris, eps, kernel=ShapelyKernel(certify=False))
    assert "divide by zero encountered in distance" in {str(w.message) for w in seen}


# ------------------------------------------------------------------------------ the query's reach
def test_r15_a_gap_just_below_the_default_eps_is_found():
    # the largest multiple of 2**-60 not above 1e-6 (no float64 holds 1e-6; a reach of the float tolerance,
    # unwidened, falls short of it at x = 2)
    g = F(int(EPS * 2**60), 2**60)
    assert g <= EPS < g + F(1, 2**60)
    found, _ = _agree([_unit_right(F(2)), _leg_left(2 + g, F(1))], EPS)
    assert _pair(found)


def test_r15_the_reach_is_each_triangles_own_not_the_finest_generations():
    # two unit triangles 1/16 apart, eps 1/8 (their tolerance): a contact; a generation-6 triangle far off
    # would shrink a reach taken at the state's largest generation below 1/16
    tris = [_unit_right(F(1)), _leg_left(1 + F(1, 16), F(1)), _leg_left(F(5), F(1, 8))]
    found, _ = _agree(tris, F(1, 8))
    assert _pair(found) and dict(found)[2] == []


def test_r15_a_box_beyond_the_reach_by_less_than_float64_resolves_is_no_candidate():
    # two unit triangles 1/8 + 2**-60 apart, eps 1/8: the reach is exactly 1/8, so their grown boxes do not meet,
    # but in float64 1 + 1/8 + 2**-60 is 1 + 1/8 and the float boxes do: neither path may ask about the pair
    # (asked, its distance at the tolerance would be handed to the exact test and counted)
    gap = F(1, 8) + F(1, 2**60)
    st = build_hand_made(8, 2, [_unit_right(F(1)), _leg_left(1 + gap, F(1))])
    assert F(EXACT.reach(st, 0, F(1, 8)), st.one) == F(1, 8) and float(1 + gap) == 1.125
    found, fallbacks = _agree([_unit_right(F(1)), _leg_left(1 + gap, F(1))], F(1, 8))
    assert not _pair(found) and sum(fallbacks.values()) == 0


# ------------------------------------------------------------------------------ the tolerance
def _gen1_pair(gap: F) -> list:
    # two generation-1 triangles (legs sqrt(1/2), hypotenuse on the floor) whose nearest points are
    # the corners (1, 0) and (1 + gap, 0)
    h = F(1, 2)
    return [((h, h), (0, 0), (1, 0)), ((1 + gap + h, h), (1 + gap, 0), (2 + gap, 0))]


@pytest.mark.parametrize("gap, touching", [(F(3, 16), False), (F(11, 64), True)])
def test_r15_odd_generations_take_eps_times_sqrt_half(gap, touching):
    # eps 1/4: the tolerance of generation 1 is 1/4 * sqrt(1/2) = 0.1768; 3/16 = 0.1875 is beyond it (but
    # within eps itself), 11/64 = 0.1719 within
    tris = _gen1_pair(gap)
    found, _ = _agree(tris, F(1, 4))
    assert _pair(found) is touching
    # and on an explicit pair, through touching()
    for k in (EXACT, ShapelyKernel()):
        st = build_hand_made(8, 2, tris).copy(kernel=k)
        assert (k.touching(st, st[0], [(st[1], 0)], F(1, 4)) == [1]) is touching


@pytest.mark.parametrize("gap, touching", [(F(1, 16), True), (F(1, 16) + F(1, 2**60), False)])
def test_r15_a_pair_takes_the_tolerance_of_its_finer_triangle(gap, touching):
    # a unit triangle and a generation-6 one (leg 1/8), eps 1/2: the tolerance is 1/2 * 1/8 = 1/16, the unit
    # triangle's reach 1/2 (a candidate pair either way); the float distance is within 2**-40 of the
    # tolerance (or its coordinates no float64), so the exact test decides, with the generation-6 bounds
    found, fallbacks = _agree([_unit_right(F(1)), _leg_left(1 + gap, F(1, 8))], F(1, 2))
    assert _pair(found) is touching
    assert sum(fallbacks.values()) == 1


@pytest.mark.parametrize("r", [0, 2, 4, 8, 10, 20])
def test_r15_a_gap_exactly_at_a_large_tolerance_is_a_contact_and_a_hair_beyond_is_not(r):
    # eps 1/4 at generation r (even: axis-aligned legs 2**(-r/2)): the tolerance itself is in contact
    # (distance <= tolerance, decided by the exact test), a 2**-50 relative step beyond it is not
    leg = F(1, 2 ** (r // 2))
    tol = F(1, 4) * leg
    for gap, touching in ((tol, True), (tol * (1 + F(1, 2**50)), False)):
        found, fallbacks = _agree([((leg, 0), (leg, leg), (0, 0)), _leg_left(leg + gap, leg)], F(1, 4))
        assert _pair(found) is touching
        assert sum(fallbacks.values()) == touching  # beyond the tolerance the pair is beyond the query's reach too


# ------------------------------------------------------------------------------ the seam
@pytest.mark.parametrize("gap, touching", [(F(1, 8), True), (F(1, 8) + F(1, 2**45), False)])
def test_r15_the_exact_fallback_across_the_seam_takes_the_image_shift(gap, touching):
    # W = 4: a unit triangle at x in [0, 1] and one ending at x = 4 - gap, in contact only through the
    # wrap-around (R3); at the tolerance (eps 1/8) the float distance is too close to tell
    w = 4
    tris = [_leg_left(F(0), F(1)), ((w - gap, 0), (w - gap, 1), (w - gap - 1, 0))]
    found, fallbacks = _agree(tris, F(1, 8), width=w)
    assert _pair(found) is touching
    assert fallbacks[CONTACT_TOL] == touching  # beyond the tolerance the pair is beyond the query's reach too


# ------------------------------------------------------------------------------ the documented numbers
def test_the_distance_margin_is_2_to_the_minus_40_relative():
    assert DISTANCE_MARGIN == 2.0**-40
    # a unit triangle (its reach eps = 1/8) and a generation-2 one (leg 1/2): the pair's tolerance is 1/16,
    # so gaps on both sides of it are candidates
    tol = F(1, 16)
    cases = [(tol * (1 + F(1, 2**41)), False, True), (tol * (1 + F(1, 2**38)), False, False),
             (tol * (1 - F(1, 2**41)), True, True), (tol * (1 - F(1, 2**38)), True, False)]
    for gap, touching, exact in cases:
        found, fallbacks = _agree([_unit_right(F(1)), _leg_left(1 + gap, F(1, 2))], F(1, 8))
        assert _pair(found) is touching
        assert sum(fallbacks.values()) == fallbacks[CONTACT_TOL] == exact, (gap, fallbacks)


def test_the_certified_span_is_50_bits():
    assert SPAN_BITS == 50
    # the largest coordinate below 4 (bit length S + 2 at scale S), the finest bit 2**-k: a span of k + 2
    for k, certified in ((48, True), (49, False)):
        gap = F(1, 16) + F(1, 2**k)  # well within the tolerance 1/8
        found, fallbacks = _agree([_unit_right(F(1)), _leg_left(1 + gap, F(1))], F(1, 8))
        assert _pair(found)
        assert fallbacks[CONTACT_BITS] == (0 if certified else 1), (k, fallbacks)


def test_the_certified_range_is_500_bits():
    assert RANGE_BITS == 500
    # a unit-leg pair, its gap's finest bit 2**-k with k - 1 past the range: the exact test decides
    for e, certified in ((498, True), (499, False)):
        u = F(1, 2**e)
        tris = [((u, 0), (u, u), (0, 0)), _leg_left(u + u / 4, u)]
        found, fallbacks = _agree(tris, F(1, 2))
        assert _pair(found)
        assert fallbacks[CONTACT_BITS] + fallbacks[CONTACT_COORD] == (0 if certified else 1), (e, fallbacks)


def test_one_contact_decision_per_pair_of_an_update():
    k = ShapelyKernel()
    tris = [_unit_right(F(1)), _leg_left(F(1), F(1)), _unit_right(F(5)), _leg_left(F(5), F(1)), _leg_left(F(3), F(1, 4))]
    st = build_hand_made(8, 2, tris).copy(kernel=k)
    k.contacts_of(st, sorted(st.tris), F(1, 8))
    # 0-1 and 2-3, each once (not again from the other side); 4 has no candidate within reach
    assert k.decisions["contact"] == 2
    assert sum(k.fallbacks.values()) == 0


# ------------------------------------------------------------------------------ the rest of the kernel's answers
@pytest.mark.parametrize("ox", [-8, 8, 16])
def test_polygon_is_shifted_by_ox(ox):
    k = ShapelyKernel()
    st = build_hand_made(8, 2, [_leg_left(F(1), F(1))]).copy(kernel=k)
    shift = ox / 2**st.scale
    x0, y0, x1, y1 = k.polygon(st, st[0]).bounds
    assert k.polygon(st, st[0], ox).bounds == (x0 + shift, y0, x1 + shift, y1)


@pytest.mark.parametrize("sweeps", ["filter", "geos"])
@pytest.mark.parametrize("d", [0, 1, 2])
def test_r7_an_overlapping_pair_raises_overlap_not_a_drop_of_0(sweeps, d):
    k = ShapelyKernel(sweeps=sweeps)
    st = build_hand_made(8, 3, [_unit_right(F(2)), ((F(3, 2), F(1, 4)), (F(3, 2), F(5, 4)), (F(1, 2), F(1, 4)))],
                         validate=False).copy(kernel=k)
    t, b = st[1], st[0]
    with pytest.raises(Overlap):
        EXACT.first_contact(st, t, d, EXACT.candidates(st, t, [(b, 0)]))
    with pytest.raises(Overlap):
        k.first_contact(st, t, d, k.candidates(st, t, [(b, 0)]))


# ------------------------------------------------------------------------------ the defensive fallbacks
def test_a_geos_hit_without_a_contact_event_goes_to_the_exact_sweep_and_is_counted():
    # never seen in a run (GEOS and the vertex-edge events agree on certified inputs), so asked directly:
    # a candidate beside the fall, not in its way, handed to the entry computation as if GEOS had said "blocks"
    import math

    from triclast.kernel.shapely_kernel import SWEEP_EVENT

    k = ShapelyKernel(sweeps="geos")
    st = build_hand_made(8, 2, [_leg_left(F(1), F(1)), _leg_left(F(4), F(1))]).copy(kernel=k)
    t, b = st[0], st[1]
    cands = k.candidates(st, t, [(b, 0)])
    txy = k._image(k._cache(st), st, t, 0).xy
    assert k._entry(st, t, 0, cands, 0, txy, 0, math.inf) is None  # the exact sweep's answer: b never blocks a fall D
    assert k.fallbacks[SWEEP_EVENT] == 1 and sum(k.fallbacks.values()) == 1


def test_an_entry_off_the_grid_is_never_trusted_when_certified():
    from triclast.kernel.shapely_kernel import SWEEP_GRID, _OffGrid

    st = build_hand_made(8, 2, [_leg_left(F(1), F(1))])
    k = ShapelyKernel()
    with pytest.raises(_OffGrid):
        k._grid(st, 2.0 ** -(st.scale + 2))
    assert k.fallbacks[SWEEP_GRID] == 1
    assert k._grid(st, 2.0 ** -st.scale) == 1 and k.fallbacks[SWEEP_GRID] == 1  # on the grid: taken as it is
    assert ShapelyKernel(certify=False)._grid(st, 3 * 2.0 ** -(st.scale + 2)) == 1  # uncertified: the nearest point


# ------------------------------------------------------------------------------ the two paths of contacts="pass"
def _compressed_sample():
    """A 6 x 6 loose sample crushed for a few passes: fragments of several generations, pairs across the seam."""
    sim = mode_simulation("exact", nx=6, ny=6, seed=3, fracture=dict(m=3, a=3))
    sim.initialise(8)
    sim.compress(4)
    return sim.state


def _deep_pair_state():
    """Fragments of leg 2**-600 at the seam: integers far beyond int64, decisions beyond float64."""
    u = F(1, 2**600)
    x = u + u / 4
    return build_hand_made(8, 2, [((0, 0), (u, 0), (0, u)), ((x, x), (x - u, x), (x, x - u)),
                                  ((8 - u / 8, 0), (8 - u / 8, u), (8 - u / 8 - u, 0))])


@pytest.mark.parametrize("make", [_compressed_sample, _deep_pair_state])
def test_r15_the_one_query_and_the_r_tree_paths_ask_the_same_pairs(make):
    # contacts="pass" asks one STRtree query for a large share of the state and the R-tree triangle by triangle
    # for a few; both must decide exactly the pairs the protocol's loop (contacts="triangle") decides: the same
    # contacts, the same number of decisions, the same fallbacks (a float hit the exact boxes do not confirm,
    # a missed shift or a pair asked from both sides would show here)
    base = make()
    n = len(base.tris)
    ids = sorted(base.tris)
    for tids in (ids, ids[:: max(1, n // 2)][:2], ids[-1:]):
        got = {}
        for way in WAYS:
            k = ShapelyKernel(contacts=way)
            st = base.copy(kernel=k)
            found = sorted((tid, sorted(bs)) for tid, bs in k.contacts_of(st, tids, F(1, 2) if make is _deep_pair_state else EPS))
            got[way] = (found, dict(k.decisions), dict(k.fallbacks))
        want = sorted((tid, sorted(bs)) for tid, bs in EXACT.contacts_of(base, tids, F(1, 2) if make is _deep_pair_state else EPS))
        assert got["pass"] == got["triangle"], (len(tids), n)
        assert got["pass"][0] == want
        assert got["pass"][1]["contact"] > 0
