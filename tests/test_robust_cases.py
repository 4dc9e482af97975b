"""Hard cases as named hand-made scenes with exact expectations (R3, R6-R11, R15).

Every expected value below was worked out by hand from the geometry in the
comment next to it (and is cross-checked by the brute-force oracle where
noted); nothing is read back from triclast.
"""

from fractions import Fraction as F

import pytest

import bruteforce as bf
from conftest import falling_sim
from triclast.kernel.contact import within
from triclast.kernel.sweep import D, L, R
from triclast.state import FLOOR

# the unit supports, by the R5 names of square (0, 0)
LOWER = ((1, 0), (1, 1), (0, 0))  # lower "/": below the diagonal y = x, flat bottom, vertical leg x = 1
UPPER = ((0, 1), (0, 0), (1, 1))  # upper "/": above the diagonal, flat top y = 1


def drop(sim, tid, d):
    d2, who = sim.effect("falling").maxfall(sim.state[tid], d)
    return F(d2, 2 * sim.state.one), who


def upper_slash(qx, qy, leg):
    """An upper-"/" shape with its bottom vertex Q at (qx, qy): hypotenuse Q-R at 45 degrees."""
    return ((qx, qy + leg), (qx, qy), (qx + leg, qy + leg))


def lower_slash(rx, ry, leg):
    """A lower-"/" shape with its left vertex R at (rx, ry): flat bottom."""
    return ((rx + leg, ry), (rx + leg, ry + leg), (rx, ry))


def vee(px, py, a):
    """An odd-generation triangle standing on its right-angle vertex P (legs (a, a) and (-a, a))."""
    return ((px, py), (px + a, py + a), (px - a, py + a))


def settle_all(sim):
    sim.start()
    sim.check()
    return {t.id: t.vertices() for t in sim.state}


def exact(tri):
    return tuple((F(x), F(y)) for x, y in tri)


# ------------------------------------------------------------------ sliding
@pytest.mark.parametrize("u", [0.25, 0.75])
def test_r07_slide_on_a_hypotenuse_runs_to_its_end(u, kernel):
    # half-leg slider with its hypotenuse flush on LOWER's (shifted to x in [1, 2]) at Q = (3/2, 1/2):
    # D is blocked, R pushes into the support, L slides the remaining 1/2 to the floor.
    sup = ((2, 0), (2, 1), (1, 0))
    sim = falling_sim(4, 4, [sup, upper_slash(F(3, 2), F(1, 2), F(1, 2))], draws=[u], kernel=kernel)
    assert drop(sim, 1, D) == (0, 0)
    assert drop(sim, 1, R) == (0, 0)
    assert drop(sim, 1, L) == (F(1, 2), FLOOR)
    out = settle_all(sim)
    assert out[1] == exact(upper_slash(1, 0, F(1, 2)))
    assert sim.state[1].cons == (FLOOR, FLOOR, FLOOR)
    assert [e[4] for e in sim.stream.tape] == [L]  # whichever it tried first, it went L


def test_r07_triangle_against_a_vertical_edge_falls_past_it(kernel):
    # a unit lower-"\" pressed against LOWER's vertical leg x = 1, its bottom at y = 1/2
    t = ((1, F(1, 2)), (2, F(1, 2)), (1, F(3, 2)))
    sim = falling_sim(4, 4, [LOWER, t], kernel=kernel)
    assert drop(sim, 1, D) == (F(1, 2), FLOOR)
    assert settle_all(sim)[1] == exact(((1, 0), (2, 0), (1, 1)))


def test_r07_chain_of_slides_across_three_triangles(kernel):
    # hypotenuses of LOWER (0,0)-(1,1) and of C (1,1)-(2,2) are collinear; C rests on B's flat top.
    # The slider on C's hypotenuse slides in ONE L move of 3/2 past the joint (1, 1) down to (0, 0);
    # B (upper "/" of square (1, 0)) only touches it along y = 1 at the joint.
    b = ((1, 1), (1, 0), (2, 1))
    c = ((2, 1), (2, 2), (1, 1))
    s = upper_slash(F(3, 2), F(3, 2), F(1, 2))
    sim = falling_sim(4, 4, [LOWER, b, c, s], draws=[0.9], kernel=kernel)
    assert drop(sim, 3, L) == (F(3, 2), FLOOR)
    out = settle_all(sim)
    assert out[3] == exact(upper_slash(0, 0, F(1, 2)))
    moves = [e for e in sim.events if e[0] == "move"]
    assert [(e[1], e[2]) for e in moves] == [(3, L)]


# ------------------------------------------------------------------ corners
def test_r07_vertex_on_vertex_passes_in_every_direction(kernel):
    # T's bottom vertex Q sits on LOWER's top corner (1, 1); T lies right of x = 1 and above y = x
    t = upper_slash(1, 1, 1)
    sim = falling_sim(4, 4, [LOWER, t], kernel=kernel)
    assert drop(sim, 1, D) == (1, FLOOR)  # slides down LOWER's vertical leg
    assert drop(sim, 1, L) == (1, FLOOR)  # slides down LOWER's hypotenuse
    assert drop(sim, 1, R) == (1, FLOOR)  # leaves the corner


def test_r07_vertex_on_edge_rests(kernel):
    # a generation-1 vee standing with P in the middle of UPPER's flat top: blocked all ways by 0
    sim = falling_sim(4, 4, [UPPER, vee(F(1, 2), 1, F(1, 2))], kernel=kernel)
    assert [drop(sim, 1, d) for d in (D, L, R)] == [(0, 0), (0, 0), (0, 0)]
    out = settle_all(sim)
    assert sim.state[1].cons == (0, 0, 0)
    assert out[1] == exact(vee(F(1, 2), 1, F(1, 2)))


def test_r07_vertex_at_the_end_of_an_edge_passes_the_corner_diagonally(kernel):
    # the vee's P is exactly UPPER's corner (1, 1): D and L cut into UPPER, but moving R its leg
    # P-R lies on the line x + y = 2 through the corner, so it slides past the corner to the floor
    sim = falling_sim(4, 4, [UPPER, vee(1, 1, F(1, 2))], draws=[0.125], kernel=kernel)
    assert drop(sim, 1, D) == (0, 0)
    assert drop(sim, 1, L) == (0, 0)
    assert drop(sim, 1, R) == (1, FLOOR)
    assert settle_all(sim)[1] == exact(vee(2, 0, F(1, 2)))


def test_r07_diagonal_fall_past_a_corner_touching_only_at_it(kernel):
    # T's left vertex R touches LOWER's corner (1, 1) from the right and above; falling R it
    # passes the corner (touching it at s = 0 only) and lands on the floor
    t = lower_slash(1, 1, F(1, 2))
    sim = falling_sim(4, 4, [LOWER, t], kernel=kernel)
    assert drop(sim, 1, R) == (1, FLOOR)
    assert drop(sim, 1, D) == (1, FLOOR)


# ------------------------------------------------------------------- gaps
@pytest.mark.parametrize("bits", [1, 20, 52, 53, 60, 64, 200])
def test_r07_gap_of_one_unit_in_the_last_place_is_a_gap(bits, kernel):
    ulp = F(1, 2**bits)
    sim = falling_sim(4, 4, [UPPER, lower_slash(0, 1 + ulp, 1)], draws=[0.5], kernel=kernel)
    assert sim.state.scale == bits
    assert drop(sim, 1, D) == (ulp, 0)
    settle_all(sim)
    assert sim.state[1].vertices() == exact(lower_slash(0, 1, 1))
    assert sim.state[1].cons == (0, 0, 0)


def test_r07_zero_gap_is_contact(kernel):
    sim = falling_sim(4, 4, [UPPER, lower_slash(0, 1, 1)], kernel=kernel)
    assert [drop(sim, 1, d) for d in (D, L, R)] == [(0, 0), (0, 0), (0, 0)]


@pytest.mark.parametrize("r2", [0, 8])
def test_r15_contact_exactly_at_the_tolerance(r2):
    # two unit legs side by side at a horizontal gap g; eps * min(d) with d**2 = 2**-r
    S = 64
    one = 1 << S
    a = (one, 0, one, one, 0, 0)
    for g, eps, want in [
        (1 << (S - 20), F(1, 2**20), True),  # exactly at the tolerance: counts
        ((1 << (S - 20)) + 1, F(1, 2**20), False),  # one unit in the last place more: does not
        (1 << (S - 20), F(1, 10**6), r2 == 0),  # 2**-20 < 1e-6, but > 1e-6 / 16
    ]:
        b = (one + g, 0, 2 * one + g, 0, one + g, one)
        if r2 == 8 and eps == F(1, 2**20):
            want = False  # the smaller triangle shrinks the tolerance 16 times
        assert within(a, b, 0, 0, r2, S, eps=eps) is want, (g, eps)


def kernel_contacts(kernel, width, tris, eps):
    """Ids in contact with triangle 0 (R15) by *kernel*: per triangle and for the whole set (they must agree)."""
    from triclast.scene import build_hand_made

    st = build_hand_made(width, 4, tris).copy(kernel)
    t = st[0]
    g = kernel.reach(st, t.r, eps)
    s = t.s
    pairs = [(b, ox) for b, ox in st.neighbours((s[0] - g, s[2] - g, s[1] + g, s[3] + g)) if b is not t]
    one = sorted(set(kernel.touching(st, t, pairs, eps)))
    assert one == sorted({b for a, bs in kernel.contacts_of(st, [0], eps) for b in bs})
    return one


@pytest.mark.parametrize("r2", [0, 8])
def test_r15_kernel_decides_a_contact_exactly_at_the_tolerance(r2, kernel):
    # the same gaps as above, decided by a kernel on a state: a float distance equal to the
    # tolerance, and a gap one unit of 2**-64 wider, must come out as the exact test says
    leg = F(1) if r2 == 0 else F(1, 16)
    a = ((1, 0), (1, 1), (0, 0))
    for g, eps, want in [
        (F(1, 2**20), F(1, 2**20), r2 == 0),
        (F(1, 2**20) + F(1, 2**64), F(1, 2**20), False),
        (F(1, 2**20), F(1, 10**6), r2 == 0),
    ]:
        b = ((1 + g, 0), (1 + g + leg, 0), (1 + g, leg))
        assert kernel_contacts(kernel, 4, [a, b], eps) == ([1] if want else []), (g, eps)


@pytest.mark.parametrize("nudge, eps, want", [(0, F(1, 10**6), True), (0, 0, True), (F(1, 2**30), F(1, 10**6), True),
                                              (F(1, 2**30), 0, False)])
def test_r15_kernel_contact_through_the_image_across_the_seam(nudge, eps, want, kernel):
    # a generation-1 triangle whose hypotenuse lies on x = W = 4; c's leg on x = 0 meets it only
    # through c's image shifted by +W (edge on edge), or is 2**-30 away from it
    a = ((F(7, 2), F(1, 2)), (4, 0), (4, 1))
    c = ((nudge, 0), (1 + nudge, 0), (nudge, 1))
    assert kernel_contacts(kernel, 4, [a, c], eps) == ([1] if want else [])


# ------------------------------------------------------------ wrap-around
def test_r03_straddling_triangle_falls_onto_the_image_across_the_seam(kernel):
    # T spans x in [-1/2, 1/2] (stored with P.x = 1/2); A's flat top y = 1 is under its right half,
    # B's flat top y = 2 (x in [3, 4], image [-1, 0]) under its left half: B's image stops it first
    t = ((F(1, 2), 3), (F(1, 2), 4), (F(-1, 2), 3))
    b = ((3, 2), (3, 1), (4, 2))
    sim = falling_sim(4, 6, [UPPER, b, t], kernel=kernel)
    assert drop(sim, 2, D) == (1, 1)
    sim2 = falling_sim(4, 6, [UPPER, t], kernel=kernel)
    assert drop(sim2, 1, D) == (2, 0)


@pytest.mark.parametrize("off", [F(1, 2), F(1, 4)])
def test_r03_large_width_slide_against_a_support_stored_across_the_seam(off, kernel):
    # W = 2**10: LOWER's copy in the last column is stored with P.x = 0 (R3), its body in [-1, 0];
    # the half-leg slider on its hypotenuse (straddling x = W when off = 1/4) meets it only through
    # the image +W, and slides L along it onto the floor
    w = 2**10
    sup = ((w, 0), (w, 1), (w - 1, 0))
    s = upper_slash(w - off, 1 - off, F(1, 2))
    sim = falling_sim(w, 4, [sup, s], draws=[0.6], kernel=kernel)
    assert sim.state[0].vertices()[0] == (0, 0)
    assert drop(sim, 1, D) == (0, 0)
    assert drop(sim, 1, L) == (1 - off, FLOOR)
    out = settle_all(sim)
    assert out[1] == exact(upper_slash(w - 1, 0, F(1, 2)))
    assert 0 <= sim.state[1].vertices()[0][0] < w


def test_r03_long_diagonal_fall_meets_an_image_four_periods_away(kernel):
    # W = 2: a quarter-size flat-bottomed T at height 8 falling L crosses the seam four times and
    # lands flush on B (flat top y = 1/2 over x in [1, 3/2]) through B's image k = -4
    t = lower_slash(F(1, 2), 8, F(1, 2))
    b = ((1, F(1, 2)), (1, 0), (F(3, 2), F(1, 2)))
    sim = falling_sim(2, 10, [UPPER, b, t], kernel=kernel)
    assert drop(sim, 2, L) == (F(15, 2), 1)
    assert drop(sim, 2, D) == (7, 0)  # straight down it lands on UPPER's flat top
    assert bf.maxfall(t, [(0, UPPER), (1, b)], 2, L) == (F(15, 2), 1)


def test_r04_split_across_the_seam_is_normalised_and_exact(kernel):
    from triclast.scene import build_hand_made

    st = build_hand_made(2, 2, [((0, 0), (0, 1), (-1, 0))]).copy(kernel)  # straddles x = 0
    parent = st[0]
    a, b = kernel.split(st, parent.c)  # the midpoint needs one more bit: the kernel refines the scale
    assert st.scale == 1
    ta, tb = st.add(a, parent.r + 1), st.add(b, parent.r + 1)
    st.remove(0)
    for t in (ta, tb):
        assert 0 <= t.vertices()[0][0] < 2
    assert ta.area + tb.area == F(1, 2)
    # the children, brought back next to each other, tile the parent exactly (R4)
    pa = exact(((0, 0), (0, 1), (-1, 0)))
    kids = [bf.normalise(t.vertices(), 2) for t in (ta, tb)]
    got = sum(bf.overlap_area(pa, bf.shift(kid, k * 2)) for kid in kids for k in (-1, 0))
    assert got == F(1, 2)


def test_r15_contact_across_the_seam_counts():
    # a: vertical leg on x = W (body in [W-1, W]); c: vertical leg on x = 0 (body in [0, 1]).
    # They touch only through c's image shifted by +W; one unit in the last place apart they do
    # not touch but are within the default tolerance.
    W, S = 4, 30
    one = 1 << S
    a = (W * one, 0, W * one, one, W * one - one, 0)
    c = (0, 0, one, 0, 0, one)
    assert within(a, c, 0, 0, 0, S) is False
    assert within(a, c, W * one, 0, 0, S) is True
    assert within(a, c, W * one, 0, 0, S, eps=0) is True  # distance 0
    c1 = tuple(v + 1 if k % 2 == 0 else v for k, v in enumerate(c))  # 2**-30 to the right
    assert within(a, c1, W * one, 0, 0, S) is True
    assert within(a, c1, W * one, 0, 0, S, eps=0) is False


# ------------------------------------------------------------------- depth
def deep_fragment(r, at=(0, 0)):
    """A generation-r fragment: split the unit LOWER r times, always keeping child A."""
    pts = [F(v) for p in LOWER for v in p]
    for _ in range(r):
        px, py, qx, qy, rx, ry = pts
        mx, my = (qx + rx) / 2, (qy + ry) / 2
        pts = [mx, my, px, py, qx, qy]
    return tuple((pts[i] + at[0], pts[i + 1] + at[1]) for i in (0, 2, 4))


@pytest.mark.parametrize("r", [30, 40, 50, 51, 60])
def test_r01_deep_fragment_falls_and_lands_exactly(r, kernel):
    frag = deep_fragment(r, at=(1, 3))
    sim = falling_sim(4, 6, [UPPER, frag], draws=[0.25] * 8, kernel=kernel)
    st = sim.state
    assert st[1].r == r
    low = min(p[1] for p in exact(frag))
    out = settle_all(sim)
    # from (1, 3) + fragment it falls and comes to rest; the oracle replays the same rule exactly
    brute = bf.BruteSim(4, {0: UPPER, 1: frag}, [int(0.25 * 2**53)] * 8)
    brute.record_all()
    brute.settle()
    assert out == brute.tris
    assert min(p[1] for p in out[1]) < low


def test_r01_generation_50_slider_runs_down_the_hypotenuse_exactly(kernel):
    leg = F(1, 2**25)  # generation 50
    x = F(1, 2) + F(1, 2**40)
    sim = falling_sim(4, 4, [LOWER, upper_slash(x, x, leg)], draws=[0.0], kernel=kernel)
    assert sim.state[1].r == 50
    assert drop(sim, 1, L) == (x, FLOOR)
    assert settle_all(sim)[1] == exact(upper_slash(0, 0, leg))


def test_r02_cascade_of_deep_fragments_settles_like_the_oracle(kernel):
    frags = [deep_fragment(r, at=(F(k, 4) + F(1, 2**20), 1 + F(k, 2))) for k, r in enumerate((30, 41, 50, 33, 47))]
    tris = [UPPER, LOWER_SHIFT] + frags
    draws = [int(v * 2**53) for v in (0.1, 0.9, 0.4, 0.6, 0.2, 0.7, 0.3, 0.8) * 10]
    sim = falling_sim(3, 6, tris, draws=[b for b in draws], kernel=kernel)
    out = settle_all(sim)
    brute = bf.BruteSim(3, dict(enumerate(tris)), draws)
    brute.record_all()
    brute.settle()
    assert out == brute.tris
    assert {t.id: t.cons for t in sim.state} == brute.cons


LOWER_SHIFT = ((2, 0), (2, 1), (1, 0))


def test_r02_head_on_diagonal_stop_adds_exactly_one_bit_at_depth(kernel):
    # at scale 60 a fragment moving R stops head-on against a 45-degree edge with an odd gap in
    # x - y: the drop is half a unit in the last place, so the scale becomes 61, nothing rounds
    ulp = F(1, 2**60)
    sup = ((4, 1), (4, 2), (3, 1))  # lower "/": hypotenuse (3,1)-(4,2) on the line x - y = 2
    t = ((1 + ulp, 3), (1 + ulp, 2), (2 + ulp, 3))  # upper "/": its P-Q leg on x = 1 + ulp
    sim = falling_sim(6, 6, [sup, t], kernel=kernel)
    assert sim.state.scale == 60
    fall = sim.effect("falling")
    d2, who = fall.maxfall(sim.state[1], R)
    # gap in x - y between Q (x - y = -1 + ulp) and the support's line x - y = 2 is 3 - ulp
    assert (F(d2, 2 * sim.state.one), who) == ((3 - ulp) / 2, 0)
    fall.move(sim.state[1], R, d2)
    assert sim.state.scale == 61
    s = (3 - ulp) / 2
    assert sim.state[1].vertices() == exact(((1 + ulp + s, 3 - s), (1 + ulp + s, 2 - s), (2 + ulp + s, 3 - s)))


# ------------------------------------------------------------------- scale
def test_r03_coordinates_near_2_pow_20_with_tiny_fragments(kernel):
    big = 2**20
    w = 2**21
    leg = F(1, 2**25)
    x = big + F(1, 2) + F(1, 2**40)
    sup = ((big + 1, 0), (big + 1, 1), (big, 0))
    sim = falling_sim(w, 4, [sup, upper_slash(x, x - big, leg)], draws=[0.7], kernel=kernel)
    assert not sim.state.float64_exact()  # 2**20 + 2**-40 + ... needs more than 53 bits
    assert drop(sim, 1, L) == (x - big, FLOOR)
    assert settle_all(sim)[1] == exact(upper_slash(big, 0, leg))


def test_r07_ulp_gap_near_2_pow_20_is_below_the_float_box_resolution_but_still_a_gap(kernel):
    # at x = 2**20 a float64 ulp is 2**-32: the R-tree boxes of the two cannot tell a 2**-60 gap,
    # the exact sweep must
    big = 2**20
    ulp = F(1, 2**60)
    top = ((big, 1), (big, 0), (big + 1, 1))
    t = lower_slash(big, 1 + ulp, F(1, 2**20))
    sim = falling_sim(2**21, 4, [top, t], kernel=kernel)
    assert drop(sim, 1, D) == (ulp, 0)
    t2 = lower_slash(big + 1 + ulp, F(1, 2), F(1, 2**20))  # ulp to the right of top's corner column
    sim2 = falling_sim(2**21, 4, [top, t2], kernel=kernel)
    assert drop(sim2, 1, D) == (F(1, 2), FLOOR)
