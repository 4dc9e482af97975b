"""R17: one pass (coordination at its start, one draw per triangle, splits in id order)."""

from fractions import Fraction

import pytest

from triclast.effects import Falling, Removal, Replenishment
from triclast.effects.coordination import Coordination
from triclast.effects.fracture import Fracture
from triclast.effects.weibull import failure_probability, first_stress
from triclast.errors import SceneError
from triclast.measures import total_area
from triclast.simulation import Simulation
from triclast.state import State

M = A = 3.0


def loose(nx=6, ny=6, iterations=40, seed=2, falling=True, **kw):
    effects = [Removal(), Falling(), Replenishment("/")]
    sim = Simulation(State.solid(nx, ny), seed=seed, effects=effects + [Fracture(m=M, a=A, **kw)], tape=True)
    sim.initialise(iterations)
    if not falling:
        # the same sample, compressed without the falling effect (children stay put)
        sim = Simulation(sim.state, stream=sim.stream, effects=[Fracture(m=M, a=A, **kw)])
    return sim


def fracture_draws(sim, start):
    """[(id, u, outcome)] of the fracture draws on the tape from position *start*."""
    return [(e[3], e[1] * 2.0**-53, e[4]) for e in sim.stream.tape[start:] if e[2] == "fracture"]


def test_first_pass_fractures_exactly_the_weakest():
    sim = loose()
    st = sim.state
    before = {t.id: t.r for t in st}
    c = Coordination(st, incremental=False).update()
    start = len(sim.stream.tape)
    fr = sim.effect("fracture")
    assert fr.stress is None
    ids = fr.run_pass()
    draws = fracture_draws(sim, start)
    assert [d[0] for d in draws] == sorted(before)            # one draw per triangle, ascending id
    stresses = {tid: first_stress(u, c[tid], before[tid], M, A) for tid, u, _ in draws}
    weakest = min(stresses, key=lambda tid: (stresses[tid], tid))
    assert ids == [weakest]
    assert fr.stress == stresses[weakest]
    assert [tid for tid, _, out in draws if out] == [weakest]  # the tape says so too
    assert all(out is False for tid, _, out in draws if tid != weakest)
    sim.settle()
    summary, _ = fr.ramp()
    assert summary["first"] and summary["fractures"] == 1 and summary["n"] == len(before)


def test_first_pass_ties_go_to_the_lowest_id():
    from triclast.effects.weibull import decide
    from triclast.rng import ReplayStream

    stream = ReplayStream([0.25, 0.25, 0.25], tape=True)
    stress, ids = decide(stream, [(3, 0, 4), (5, 0, 4), (8, 0, 4)], None, M, A)
    assert [e[4] for e in stream.tape] == [True, False, False]
    assert ids == [3] and stress == first_stress(0.25, 4, 0, M, A)


def test_fractures_use_the_coordination_at_the_pass_start():
    sim = loose(falling=False, stress=5.0)      # about half of the triangles break
    st = sim.state
    gen = {t.id: t.r for t in st}
    c = Coordination(st, incremental=False).update()
    fr = sim.effect("fracture")
    sim.stream.tape = []
    ids = fr.run_pass()
    draws = fracture_draws(sim, 0)
    expected = [tid for tid, u, _ in draws if u < failure_probability(5.0, c[tid], gen[tid], M, A)]
    assert ids == expected
    assert 5 < len(ids) < len(gen) - 5
    assert [tid for tid, _, out in draws if out] == ids
    # the coordination numbers really changed during the pass, so using
    # any later ones would have decided differently
    after = Coordination(st, incremental=False).update()
    assert any(after.get(tid) != c[tid] for tid in c)


def expected_children(st, parent_vertices):
    """A = (M, P, Q), B = (M, R, P), normalised so that 0 <= Px < W (R4, R3)."""
    p, q, r = parent_vertices
    m = ((q[0] + r[0]) / 2, (q[1] + r[1]) / 2)
    out = []
    for tri in ((m, p, q), (m, r, p)):
        k = tri[0][0] // st.W
        out.append(tuple((x - k * st.W, y) for x, y in tri))
    return out


def test_children_ids_positions_and_order():
    sim = loose(falling=False, stress=3.0)
    st = sim.state
    parents = {t.id: (t.r, t.vertices()) for t in st}
    deps = {tid: sorted(st.dependents.get(tid, ())) for tid in parents}
    next_id = st.next_id
    area = total_area(st)
    fr = sim.effect("fracture")
    ids = fr.run_pass()
    assert len(ids) >= 3
    for k, tid in enumerate(ids):
        a, b = st[next_id + 2 * k], st[next_id + 2 * k + 1]
        r, verts = parents[tid]
        ea, eb = expected_children(st, verts)
        assert a.vertices() == ea and b.vertices() == eb
        assert a.r == b.r == r + 1
        assert tid not in st
    assert st.next_id == next_id + 2 * len(ids)
    assert total_area(st) == area
    # unstable list: for each parent in id order, its dependents (not yet
    # listed) then A, B
    # (a parent split earlier is no longer anyone's dependent)
    listed, order = set(), []
    for k, tid in enumerate(ids):
        for d in deps[tid]:
            if d not in listed and d not in ids[:k]:
                listed.add(d)
                order.append(d)
        for kid in (next_id + 2 * k, next_id + 2 * k + 1):
            listed.add(kid)
            order.append(kid)
    assert list(st.unstable) == order


def test_split_needing_a_bit_rescales_exactly():
    st = State(4, 2)
    st.add((1, 0, 1, 1, 0, 0), 0)              # M = (1/2, 1/2) needs a bit at scale 0
    sim = Simulation(st, seed=0, effects=[Fracture(m=M, a=A)])
    sim.compress(passes=1)
    assert st.scale == 1
    assert [t.vertices() for t in st] == [
        ((Fraction(1, 2), Fraction(1, 2)), (1, 0), (1, 1)),
        ((Fraction(1, 2), Fraction(1, 2)), (0, 0), (1, 0)),
    ]


def test_pass_then_settle_conserves_area_and_rests():
    sim = loose(iterations=60)
    area = total_area(sim.state)
    sim.compress(passes=8)
    assert total_area(sim.state) == area
    sim.check()


def test_protocol_misuse_is_an_error():
    sim = loose(iterations=5)
    fr = sim.effect("fracture")
    with pytest.raises(SceneError):
        fr.ramp()
    fr.run_pass()
    with pytest.raises(SceneError):
        fr.run_pass()
