"""R1-R5: generations, the (P, Q, R) convention, the domain, splits, the solid array."""

from fractions import Fraction as F

import pytest

from triclast.errors import SceneError
from triclast.kernel.triangle import area2, generation, split
from triclast.scene import build_hand_made
from triclast.state import State


def test_r1_generation_from_leg():
    st = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((2, 0), ("5/2", "1/2"), ("3/2", "1/2"))])
    assert [t.r for t in st] == [0, 1]
    assert st[1].leg == pytest.approx(2 ** -0.5)


def test_r2_counter_clockwise_right_angle_at_p_required():
    with pytest.raises(SceneError, match="clockwise"):
        build_hand_made(4, 4, [((1, 0), (0, 0), (1, 1))])
    with pytest.raises(SceneError, match="right angle"):
        build_hand_made(4, 4, [((0, 0), (1, 0), (1, 1))])


def test_r3_right_angle_vertex_normalised_into_period():
    st = build_hand_made(4, 4, [((5, 0), (5, 1), (4, 0))])
    (px, py), _, (rx, ry) = st[0].vertices()
    assert (px, py, rx, ry) == (1, 0, 0, 0)
    st = build_hand_made(4, 4, [((0, 0), (0, 1), (-1, 0))])  # sticks out to the left: kept as is
    assert st[0].vertices()[2] == (-1, 0)


def test_r4_split_children_and_ids():
    st = State.solid(2, 1)
    parent = st[0]
    ids_before = st.next_id
    st.rescale(1)
    a, b = split(parent.c, st.scale)
    ta, tb = st.add(a), st.add(b)
    assert (ta.id, tb.id) == (ids_before, ids_before + 1)
    # M = (Q + R)/2 = (1/2, 1/2); A = (M, P, Q), B = (M, R, P)
    assert ta.vertices() == ((F(1, 2), F(1, 2)), (F(1), F(0)), (F(1), F(1)))
    assert tb.vertices() == ((F(1, 2), F(1, 2)), (F(0), F(0)), (F(1), F(0)))
    assert ta.r == tb.r == 1
    assert area2(a) + area2(b) == area2(parent.c)
    assert generation(a, st.scale) == 1


def test_r5_solid_array_slash_ids_and_vertices():
    st = State.solid(3, 2, "/")
    assert len(st) == 12
    v = {t.id: t.vertices() for t in st}
    # square (0, 0): lower then upper
    assert v[0] == ((1, 0), (1, 1), (0, 0))
    assert v[1] == ((0, 1), (0, 0), (1, 1))
    # last column lower: P = (3, 0) normalised to (0, 0), R = (-1, 0)
    assert v[4] == ((0, 0), (0, 1), (-1, 0))
    # second row starts at id 2 * nx
    assert v[6] == ((1, 1), (1, 2), (0, 1))


def test_r5_solid_array_backslash():
    st = State.solid(2, 1, "\\")
    v = [t.vertices() for t in st]
    assert v[0] == ((0, 0), (1, 0), (0, 1))
    assert v[1] == ((1, 1), (0, 1), (1, 0))
    assert v[3] == ((0, 1), (-1, 1), (0, 0))  # upper of the last column, P = (2, 1) -> (0, 1)


@pytest.mark.parametrize("pattern", ["/", "\\"])
@pytest.mark.parametrize("nx,ny", [(2, 1), (3, 4), (10, 10)])
def test_r5_solid_array_tiles_exactly(pattern, nx, ny):
    from triclast.invariants import overlapping_pairs
    from triclast.measures import total_area

    st = State.solid(nx, ny, pattern)
    assert total_area(st) == nx * ny
    assert overlapping_pairs(st) == []


def test_solid_array_rejects_bad_sizes():
    with pytest.raises(SceneError, match="nx"):
        State.solid(1, 3)
    with pytest.raises(SceneError, match="ny"):
        State.solid(3, 0)
