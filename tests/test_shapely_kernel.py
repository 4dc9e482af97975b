"""The Shapely kernel (``--accuracy shapely``): GEOS decisions certified against the exact kernel.

Decision by decision (R7 sweeps: every candidate's entry drop, the first
contact and the contacts at a drop; R15 contacts: per triangle and for a
whole set) it must give the exact kernel's answers on random valid scenes,
nudged down to 2**-64; whole runs (R12 initialisation, R17 compression)
must hash alike (R20).  Certification must trigger exactly where float64
cannot be trusted (and count why), and ``shapely-float`` (no
certification) must show the answers plain float64 geometry gives there.
"""

from fractions import Fraction as F

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import strategies as sg
from triclast.accuracy import mode_hash, mode_simulation
from triclast.effects import Falling
from triclast.io import state_hash
from triclast.kernel import shapely_ as adapter
from triclast.kernel.exact import EXACT
from triclast.kernel.modes import MODES, make_kernel
from triclast.kernel.shapely_kernel import (
    CONTACT_COORD,
    CONTACT_TOL,
    SWEEP_BITS,
    SWEEP_COORD,
    SWEEP_EVENT,
    SWEEP_GRID,
    ShapelyKernel,
)
from triclast.kernel.sweep import D, L, Overlap, R
from triclast.scene import build_hand_made
from triclast.state import FLOOR

UPPER = ((0, 1), (0, 0), (1, 1))  # upper "/" of square (0, 0): flat top y = 1
EPSILONS = [F(1, 10**6), F(1, 2**20), F(0), F(1, 8), F(1, 3)]


def everything(state, t):
    """Every other triangle image near enough to matter, as the R-tree proposes them."""
    W = state.Wsc
    return [(b, ox) for b, ox in state.neighbours((-W, 0, 2 * W, state.top() + state.one)) if b is not t]


def exact_enter2(state, t, b, ox, d):
    try:
        return EXACT.enter2(t.s, b.s, ox, d)
    except Overlap:
        return "overlap"


def kernel_enter2(kernel, state, t, b, ox, d):
    try:
        return kernel.enter2_pair(state, t, b, ox, d)
    except Overlap:
        return "overlap"


def assert_no_inconsistency(kernel):
    # GEOS saying "blocks" without a contact event, or an entry off the grid, would be counted here
    assert kernel.fallbacks[SWEEP_EVENT] == 0 and kernel.fallbacks[SWEEP_GRID] == 0, kernel.fallbacks


SWEEPS = ["filter", "geos"]


# ------------------------------------------------------------ R7, R15: decision by decision
@pytest.mark.parametrize("sweeps", SWEEPS)
@given(sg.scenes(max_tris=8), st.sampled_from(EPSILONS), st.randoms(use_true_random=False))
def test_r07_r15_every_decision_agrees_with_the_exact_kernel(sweeps, scene, eps, rnd):
    width, tris = scene
    ex = build_hand_made(width, 8, [sg.to_points(t) for t in tris])
    k = ShapelyKernel(sweeps=sweeps)
    sh = ex.copy(k)
    for t in sh:
        te = ex[t.id]
        pairs = everything(sh, t)
        pairs_e = [(ex[b.id], ox) for b, ox in pairs]
        # a random candidate subset as well as the whole set
        keep = [rnd.random() < 0.5 for _ in pairs]
        for sel in (list(range(len(pairs))), [i for i, kp in enumerate(keep) if kp]):
            ps, pe = [pairs[i] for i in sel], [pairs_e[i] for i in sel]
            cs, ce = k.candidates(sh, t, ps), EXACT.candidates(ex, te, pe)
            for d in (D, L, R):
                got, want = k.first_contact(sh, t, d, cs), EXACT.first_contact(ex, te, d, ce)
                assert got == want, (t.id, d)
                if want[0] is not None:
                    assert k.contacts_at(sh, t, d, cs, want[0]) == EXACT.contacts_at(ex, te, d, ce, want[0])
        for (b, ox), (be, _) in zip(pairs, pairs_e):
            for d in (D, L, R):
                assert kernel_enter2(k, sh, t, b, ox, d) == exact_enter2(ex, te, be, ox, d), (t.id, b.id, ox, d)
        assert sorted(k.touching(sh, t, pairs, eps)) == sorted(EXACT.touching(ex, te, pairs_e, eps)), t.id
    ids = list(sh.tris)
    for mode in ("pass", "triangle"):
        kk = ShapelyKernel(contacts=mode)
        got = {frozenset((a, b)) for a, bs in kk.contacts_of(ex.copy(kk), ids, eps) for b in bs}
        assert got == {frozenset((a, b)) for a, bs in EXACT.contacts_of(ex, ids, eps) for b in bs}, mode
    assert_no_inconsistency(k)


@pytest.mark.parametrize("sweeps", SWEEPS)
@settings(max_examples=30)
@given(sg.scenes(max_tris=8, nudge=False), st.sampled_from(EPSILONS[:3]))
def test_shapely_float_is_right_where_nothing_needed_certifying(sweeps, scene, eps):
    # on a grid of 1/8 with eps far from every gap, every coordinate, difference and distance is
    # exact or far from the tolerance: the uncertified kernel gives the exact answers too
    width, tris = scene
    ex = build_hand_made(width, 8, [sg.to_points(t) for t in tris])
    k = make_kernel("shapely-float", sweeps=sweeps)
    fl = ex.copy(k)
    for t in fl:
        te = ex[t.id]
        pairs = everything(fl, t)
        pairs_e = [(ex[b.id], ox) for b, ox in pairs]
        cs, ce = k.candidates(fl, t, pairs), EXACT.candidates(ex, te, pairs_e)
        for d in (D, L, R):
            assert k.first_contact(fl, t, d, cs) == EXACT.first_contact(ex, te, d, ce)
        assert sorted(k.touching(fl, t, pairs, eps)) == sorted(EXACT.touching(ex, te, pairs_e, eps))
    assert not k.fallbacks  # it never asks


# ------------------------------------------------------------ certification, and what float64 alone does
def one_gap(bits, kernel, at=0):
    ulp = F(1, 2**bits)
    tris = [((at, 1), (at, 0), (at + 1, 1)), ((at + 1, 1 + ulp), (at + 1, 2 + ulp), (at, 1 + ulp))]
    st_ = build_hand_made(max(4, 2 * at + 2), 4, tris).copy(kernel)
    f = Falling.detached(st_)
    d2, who = f.maxfall(st_[1], D)
    return F(d2, 2 * st_.one), who


@pytest.mark.parametrize("sweeps", SWEEPS)
@pytest.mark.parametrize("bits, kind", [(20, None), (46, None), (50, SWEEP_BITS), (53, SWEEP_COORD), (60, SWEEP_COORD),
                                        (1100, SWEEP_COORD)])
def test_r07_an_ulp_gap_falls_back_where_float64_cannot_be_trusted(bits, kind, sweeps):
    k = make_kernel("shapely", sweeps=sweeps)
    assert one_gap(bits, k) == (F(1, 2**bits), 0)
    if kind is None:
        assert not k.fallbacks
    else:
        assert k.fallbacks[kind] >= 1 and set(k.fallbacks) == {kind}


@pytest.mark.parametrize("sweeps", SWEEPS)
def test_r07_far_from_the_origin_the_span_decides_not_the_gap(sweeps):
    # 2**-40 above a flat top at x = 2**12: each coordinate is a float64, but together they span
    # 53 bits, so a difference could round: the decision goes to exact
    k = make_kernel("shapely", sweeps=sweeps)
    assert one_gap(40, k, at=2**12) == (F(1, 2**40), 0)
    assert k.fallbacks[SWEEP_BITS] >= 1 and not k.fallbacks[SWEEP_COORD]


@pytest.mark.parametrize("sweeps", SWEEPS)
@pytest.mark.parametrize("bits", [53, 60, 200])
def test_shapely_float_takes_a_gap_below_float64_for_a_contact(bits, sweeps):
    # 1 + 2**-bits rounds to 1: the faller's polygon sits flush on the flat top and cannot fall
    assert one_gap(bits, make_kernel("shapely-float", sweeps=sweeps)) == (0, 0)
    assert one_gap(bits, make_kernel("exact")) == (F(1, 2**bits), 0)


def test_r15_a_distance_equal_to_the_tolerance_goes_to_the_exact_test():
    # a gap of exactly eps: the float distance equals the float tolerance, which the kernel
    # cannot tell from a gap an ulp either side; the exact test counts it (<=)
    k = make_kernel("shapely")
    eps = F(1, 2**20)
    st_ = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((1 + eps, 0), (2 + eps, 0), (1 + eps, 1))]).copy(k)
    assert k.touching(st_, st_[0], [(st_[1], 0)], eps) == [1]
    assert k.fallbacks == {CONTACT_TOL: 1}
    assert k.touching(st_, st_[0], [(st_[1], 0)], eps * F(1023, 1024)) == []  # far enough to trust
    assert k.fallbacks == {CONTACT_TOL: 1}


def test_r15_contact_of_fragments_beyond_float64_is_decided_exactly():
    # two generation-120 fragments (leg 2**-60) 2**-90 apart: below the tolerance 1e-6 * 2**-60,
    # but no float64 can hold the coordinates, so the exact test decides (and counts it)
    leg = F(1, 2**60)
    gap = F(1, 2**90)
    a = ((F(1, 2) + leg, F(1, 2)), (F(1, 2) + leg, F(1, 2) + leg), (F(1, 2), F(1, 2)))
    b = ((F(1, 2) + leg + gap, F(1, 2)), (F(1, 2) + 2 * leg + gap, F(1, 2)), (F(1, 2) + leg + gap, F(1, 2) + leg))
    k = make_kernel("shapely")
    st_ = build_hand_made(4, 4, [a, b]).copy(k)
    assert st_[0].r == 120
    assert k.touching(st_, st_[0], [(st_[1], 0)], F(1, 10**6)) == [1]
    assert k.fallbacks[CONTACT_COORD] == 1
    ex = st_.copy(EXACT)
    assert EXACT.touching(ex, ex[0], [(ex[1], 0)], F(1, 10**6)) == [1]
    # shapely-float: 1/2 + 2**-60 + 2**-90 rounds onto 1/2 + 2**-60, so it meets the same answer
    # for the wrong reason (distance 0), and with the tolerance below an ulp it cannot tell 2**-50 either
    fl = make_kernel("shapely-float")
    st2 = build_hand_made(4, 4, [a, tuple((x + F(1, 2**50), y) for x, y in b)]).copy(fl)
    assert fl.touching(st2, st2[0], [(st2[1], 0)], F(1, 10**6)) == []


# ------------------------------------------------------------ whole runs: R20
@pytest.mark.parametrize("seed, sweeps", [(0, "filter"), (1, "filter"), (2, "geos"), (3, "geos")])
def test_r20_shapely_initialisation_hashes_like_exact(seed, sweeps):
    ex = mode_simulation("exact", nx=5, ny=5, seed=seed, events=True)
    sh = mode_simulation(make_kernel("shapely", sweeps=sweeps), nx=5, ny=5, seed=seed, events=True)
    for s in (ex, sh):
        s.initialise(60)
    assert mode_hash(sh.state) == state_hash(ex.state) and sh.events == ex.events
    assert not sh.state.kernel.fallbacks


@pytest.mark.parametrize("seed, contacts, sweeps", [(4, "pass", "filter"), (5, "triangle", "filter"), (6, "pass", "geos")])
def test_r20_shapely_compression_hashes_like_exact(seed, contacts, sweeps):
    out = {}
    for mode in ("exact", "shapely"):
        kernel = make_kernel(mode, contacts=contacts, sweeps=sweeps) if mode == "shapely" else make_kernel(mode)
        sim = mode_simulation(kernel, nx=4, ny=4, seed=seed, fracture=dict(m=3, a=3))
        sim.initialise(20)
        sim.compress(40)
        out[mode] = (mode_hash(sim.state), sim.effect("fracture").coordination, sim.stream.drawn)
    assert out["shapely"] == out["exact"]
    assert sim.state.scale > 0  # the splits left the integers


@pytest.mark.parametrize("sweeps", SWEEPS)
def test_the_kernel_follows_the_state_through_moves_and_rescales(sweeps):
    # a "\\" faller meets a "\\" obstacle head-on after 3/2 moving L: the move refines the scale
    # from 2**0 to 2**-1 (R2), and every cached polygon and float support must follow, then the rule settles it
    tris = [((0, 1), (1, 1), (0, 2)), ((3, 3), (2, 3), (3, 2))]
    k = make_kernel("shapely", sweeps=sweeps)
    st_ = build_hand_made(6, 4, tris).copy(k)
    fall = Falling.detached(st_)
    d2, who = fall.maxfall(st_[1], L)
    assert (F(d2, 2 * st_.one), who) == (F(3, 2), 0)
    fall.move(st_[1], L, d2)
    assert st_.scale == 1
    for t in st_:
        # the cached polygon is the one the adapter builds, independently, from the moved coordinates
        assert k.polygon(st_, t).equals_exact(adapter.polygon(t), 0)
    ref = build_hand_made(6, 4, tris)
    fr = Falling.detached(ref)
    fr.move(ref[1], L, fr.maxfall(ref[1], L)[0])
    assert state_hash(st_) == state_hash(ref)
    # flush on the obstacle's hypotenuse now: blocked moving D and L, free to slide R down it
    assert [fall.maxfall(st_[1], d) for d in (D, L, R)] == [fr.maxfall(ref[1], d) for d in (D, L, R)]
    assert fall.maxfall(st_[1], D) == (0, 0) and fall.maxfall(st_[1], R)[0] > 0


def test_modes_and_settings():
    assert {"shapely", "shapely-float"} <= set(MODES)
    assert make_kernel("shapely").label == "shapely" and make_kernel("shapely-float").label == "shapely-float"
    assert make_kernel("shapely", contacts="triangle").setting == {"contacts": "triangle"}
    assert make_kernel("shapely", sweeps="geos").setting == {"sweeps": "geos"}
    assert make_kernel("shapely", sweeps="geos", contacts="triangle").label == "shapely contacts=triangle sweeps=geos"
    assert make_kernel("shapely").native and make_kernel("shapely").exact and not make_kernel("shapely-float").exact
    with pytest.raises(ValueError):
        make_kernel("shapely", contacts="all")
    with pytest.raises(ValueError):
        make_kernel("exact", contacts="pass")
    with pytest.raises(ValueError):
        make_kernel("shapely", sweeps="numpy")
    with pytest.raises(ValueError):
        make_kernel("exact", sweeps="filter")


def test_r07_blocked_by_the_floor_is_the_engines_not_the_kernels():
    k = make_kernel("shapely")
    st_ = build_hand_made(4, 4, [UPPER]).copy(k)
    f = Falling.detached(st_)
    assert f.maxfall(st_[0], L) == (0, FLOOR) and not k.decisions
