"""The spatial index (R3, R7): every image whose box meets a query box, exactly, against a brute force.

The R-tree holds each box exactly when float64 can, else rounded outward
(and then the index filters its hits exactly); a query must return exactly the pairs
(triangle, image shift) whose closed boxes meet the closed query box (the
index filters exactly, on the triangles' supports), whatever the mix of
generations, the scale, the kind of number (exact integers, floats,
Fractions) and the size of the box (a box far larger than the sample is
scanned member by member).
"""

import random
from fractions import Fraction as F

import pytest

from triclast.accuracy import mode_simulation
from triclast.state import State


def brute(st, box, below=False, exclude=None):
    """Every (id, ox) whose box, shifted by ox = j W, meets *box*: all shifts that can matter, tried."""
    x0, y0, x1, y1 = box
    W = st.Wsc
    span = int(abs(x1 - x0) // W) + 4
    jc = int(x0 // W)
    out = set()
    for t in st:
        if t is exclude:
            continue
        s = t.s
        if below and not s[2] < y1:
            continue
        for j in range(jc - span, jc + span + 1):
            ox = j * W
            if s[0] + ox <= x1 and s[1] + ox >= x0 and s[2] <= y1 and s[3] >= y0:
                out.add((t.id, ox))
    return out


def got(st, box, **kw):
    res = st.neighbours(box, **kw)
    pairs = [(t.id, ox) for t, ox in res]
    assert len(pairs) == len(set(pairs)), "a pair returned twice"
    return set(pairs)


def boxes(st, rnd, n=60):
    """Query boxes around triangles (as the falling effect and the contact graph ask) and at random."""
    tris = list(st)
    one = st.one if st.kernel.native else 1
    out = []
    for _ in range(n):
        t = rnd.choice(tris)
        s = t.s
        m = max(s[1] - s[0], s[3] - s[2])
        grow = rnd.choice([0, 1, 2, 8]) * m
        out.append((s[0] - m - grow, s[2] - m - grow, s[1] + m + grow, s[3]))
        if st.kernel.native:
            a, b = sorted(rnd.randrange(-2 * st.Wsc, 3 * st.Wsc) for _ in range(2))
            c, d = sorted(rnd.randrange(-one, (st.H + 2) * one) for _ in range(2))
        else:
            a, b = sorted(rnd.uniform(-2 * st.W, 3 * st.W) for _ in range(2))
            c, d = sorted(rnd.uniform(-1, st.H + 2) for _ in range(2))
        out.append((a, c, b, d))
    return out


@pytest.fixture(scope="module")
def compressed():
    """A 6x6 sample initialised and compressed: fragments of several generations (levels 0-3 and more)."""
    sim = mode_simulation("exact", nx=6, ny=6, seed=1, fracture=dict(m=3, a=3, max_triangles=700))
    sim.initialise(200)
    sim.compress()
    return sim.state


def test_r07_index_query_is_exactly_the_boxes_that_meet_solid_array():
    st = State.solid(7, 4)
    rnd = random.Random(0)
    for box in boxes(st, rnd):
        assert got(st, box) == brute(st, box)


def test_r07_index_query_is_exact_with_fragments_of_every_level(compressed):
    st = compressed
    rnd = random.Random(1)
    for box in boxes(st, rnd, 120):
        assert got(st, box) == brute(st, box)
        t = rnd.choice(list(st))
        assert got(st, box, below=True, exclude=t) == brute(st, box, below=True, exclude=t)


def test_r07_index_follows_moves_splits_and_rescales(compressed):
    st = State.solid(5, 3)
    rnd = random.Random(2)
    for step in range(40):
        t = rnd.choice(list(st))
        if step % 3 == 0:
            st.split(t.id, enqueue=False)
        else:
            st.move(t, rnd.randrange(-3, 4) * st.one, 0)
            st.reindex(t)
        if step % 10 == 9:
            st.rescale(1)
        for box in boxes(st, rnd, 5):
            assert got(st, box) == brute(st, box)


@pytest.mark.parametrize("mode", ["float-eps", "rational"])
def test_r07_index_query_exact_in_a_kernel_of_its_own_numbers(mode):
    sim = mode_simulation(mode, nx=4, ny=4, seed=3, fracture=dict(m=3, a=3, max_triangles=110))
    sim.initialise(40)
    sim.compress()
    st = sim.state
    rnd = random.Random(4)
    for box in boxes(st, rnd, 40):
        assert got(st, box) == brute(st, box)


def test_r07_a_box_far_larger_than_the_sample_is_scanned_not_walked():
    st = State.solid(4, 2)
    huge = (-5 * st.Wsc, -10**30, 6 * st.Wsc, 10**30)  # 2 * 10**30 rows of cells: read member by member
    assert got(st, huge) == brute(st, huge)


def test_r12_reaches_above_is_top_above(compressed):
    for st in (State.solid(6, 3), compressed):
        top = st.top()
        for y in (0, top - 1, top, top + 1, F(top, 2)):
            if isinstance(y, F) and st.kernel.native:
                y = int(y)
            assert st.reaches_above(y) == (top > y)


def _offset_solid(nx, ny, bits, every=1):
    """A solid array at scale *bits* in which every *every*-th triangle is nudged up by 2**-bits (so, for
    bits > 53 with coordinates near 1, its box is no float64: the index stores it rounded outward)."""
    st = State(nx, ny + 2, scale=bits)
    one = st.one
    from triclast.state import square_halves

    k = 0
    for j in range(ny):
        for i in range(nx):
            for c in square_halves(i, j, "/", one):
                lift = 1 if k % every == 0 else 0
                st.add(tuple(v + (lift if n % 2 else 0) for n, v in enumerate(c)), 0)
                k += 1
    return st


def test_r07_below_and_exclude_exact_when_every_box_is_a_float():
    # every box exact: the R-tree's own closed-box test answers, the top bound just under y1 for `below`
    st = State.solid(6, 4)
    assert not st.index._rounded
    rnd = random.Random(5)
    for box in boxes(st, rnd, 80):
        t = rnd.choice(list(st))
        assert got(st, box, below=True, exclude=t) == brute(st, box, below=True, exclude=t)
        assert got(st, box, below=True) == brute(st, box, below=True)


@pytest.mark.parametrize("every", [1, 3])
def test_r07_query_exact_when_boxes_need_more_than_53_bits(every):
    # some (or all) boxes need 61 bits: stored rounded outward, every hit tested exactly; queries whose
    # bounds are no float64 either (a box edge 2**-61 beside a triangle's) must not lose a touching box
    st = _offset_solid(5, 3, 61, every)
    assert st.index._rounded
    rnd = random.Random(6)
    one = st.one
    qs = boxes(st, rnd, 40)
    for t in list(st)[:12]:
        s = t.s
        qs += [(s[0], s[2], s[1], s[3]), (s[1], s[3], s[1] + one, s[3] + 1), (s[0] - one, s[2] - one, s[0] - 1, s[2] - 1)]
    for box in qs:
        t = rnd.choice(list(st))
        assert got(st, box) == brute(st, box)
        assert got(st, box, below=True, exclude=t) == brute(st, box, below=True, exclude=t)


def test_r07_index_goes_back_to_the_floats_answer_when_the_rounded_boxes_leave():
    st = _offset_solid(4, 2, 61, 5)
    rounded = set(st.index._rounded)
    assert rounded
    for tid in rounded:
        st.remove(tid)
    assert not st.index._rounded  # exact again: queries are answered by the R-tree's test alone
    rnd = random.Random(7)
    one = st.one
    qs = boxes(st, rnd, 30)
    for t in list(st)[:10]:
        s = t.s
        # bounds 2**-61 off the triangle's edges: no float64, so these queries are tested exactly
        qs += [(s[0], s[3] + 1, s[1], s[3] + one), (s[0], s[2] - one, s[1], s[2] - 1), (s[1] + 1, s[2], s[1] + one, s[3])]
    for box in qs:
        assert got(st, box, below=True) == brute(st, box, below=True)
        assert got(st, box) == brute(st, box)


def test_r07_the_tree_through_rtrees_c_binding_answers_as_rtrees_index():
    """The index asks libspatialindex through rtree's own C binding: the same hits, counts and deletions as rtree's Index."""
    import rtree

    from triclast.index import _Tree

    props = rtree.index.Property()
    props.dimension = 2
    props.leaf_capacity = 16
    props.index_capacity = 16
    props.near_minimum_overlap_factor = 8
    ours, theirs = _Tree(props), rtree.index.Index(properties=props, interleaved=True)
    rnd = random.Random(7)
    stored = {}
    for step in range(3000):
        if stored and rnd.random() < 0.4:  # delete one, by the very box inserted
            tid = rnd.choice(sorted(stored))
            ours.delete(tid, stored[tid])
            theirs.delete(tid, stored.pop(tid))
        else:
            x, y = rnd.randrange(-50, 50) / 4, rnd.randrange(0, 80) / 4
            box = (x, y, x + rnd.choice([0.5, 1.0, 2.0]), y + rnd.choice([0.0, 0.5, 1.0]))
            ours.insert(step, box)
            theirs.insert(step, box)
            stored[step] = box
        x, y = rnd.uniform(-15, 15), rnd.uniform(-2, 22)
        q = (x, y, x + rnd.choice([0.0, 0.5, 3.0, 40.0]), y + rnd.choice([0.0, 1.0, 30.0]))
        hits = ours.intersection(q)
        assert sorted(hits) == sorted(theirs.intersection(q))
        assert ours.count(q) == theirs.count(q) == len(hits)
        assert ours.count((-1e300, -1e300, 1e300, 1e300)) == len(stored)
    assert ours.intersection((1e6, 1e6, 2e6, 2e6)) == []
