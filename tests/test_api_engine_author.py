"""The engine author's API: load a state as a run left it, step it by hand, settle once, read full sweeps.

An engine author reproduces one step of a run: a state with its recorded
constraints (R9), its unstable list (R11) and its next id (R5), one
operation (a removal, a split, a triangle put on the list), then one
settling.  None of that may be disturbed by the simulation starting
itself: recording constraints afresh could pick other blockers and change
what R10 vacates, and settling the list first would change the order.
"""

import pytest

import triclast
from triclast import diagnostics
from triclast.effects.falling import Falling
from triclast.errors import NoSuchTriangle, SceneError
from triclast.io import state_from_dict, state_hash, state_to_dict
from triclast.kernel.sweep import D, L, R
from triclast.state import FLOOR


def loaded_2x2(unstable=()):
    """The solid 2 x 2 array as a started run leaves it, read back from its state file, with *unstable* listed."""
    sim = triclast.new_simulation(triclast.solid(2, 2), effects=["falling"])
    sim.start()
    d = state_to_dict(sim.state)
    d["unstable"] = list(unstable)
    del d["sha256"]  # the hash covers the triangles only; edit the bookkeeping freely
    return state_from_dict(d), d


def test_r09_r11_a_loaded_state_keeps_its_constraints_unstable_list_and_next_id():
    st, d = loaded_2x2(unstable=[7])
    assert {str(t.id): list(t.cons) for t in st} == d["constraints"]
    assert list(st.unstable) == [7] and st.next_id == 8
    # hand_made gives the same bookkeeping by hand
    hm = triclast.hand_made(2, 2, [t.vertices() for t in st], constraints={t.id: t.cons for t in st},
                            unstable=[7], next_id=12)
    assert [t.cons for t in hm] == [t.cons for t in st] and list(hm.unstable) == [7] and hm.next_id == 12


def test_r10_a_removal_on_a_loaded_state_vacates_without_settling_the_list_first():
    st, _ = loaded_2x2(unstable=[7])
    sim = triclast.new_simulation(st, effects=["falling"], draws=[0.25] * 8)
    assert triclast.remove_one(sim, 1) == 1
    # 7 waited first and was not settled by a start; then 1's dependents in ascending id, 7 not twice (R10)
    assert list(st.unstable) == [7, 4, 5, 6]
    assert sim.started and st[4].cons == (0, 1, 0)  # nothing recorded afresh
    triclast.settle(sim)
    assert not st.unstable
    sim.check()
    # what settling recorded is what each sweep says now (R9: the smallest blocker, FLOOR for the floor)
    for tid in (4, 5, 6, 7):
        assert st[tid].cons == tuple(s.blocker for s in diagnostics.sweeps(st, tid))


def test_r10_a_fresh_state_still_starts_first_as_r12_does():
    sim = triclast.new_simulation(triclast.solid(2, 2), effects=["falling"])
    triclast.remove_one(sim, 1)
    # constraints were recorded at the start, so 1's dependents are listed
    assert list(sim.state.unstable) == [4, 5, 6, 7]


def test_r04_r17_split_and_enqueue_then_one_settle_on_a_loaded_state():
    st, _ = loaded_2x2()
    sim = triclast.new_simulation(st, effects=["falling"], draws=[0.75] * 16)
    triclast.enqueue(sim, 6)
    a, b = triclast.split_one(sim, 3)
    assert (a, b) == (8, 9) and st.next_id == 10
    # 6 first (enqueued), then 3's dependents 5, 7 (R10), then the children A, B (R17)
    assert list(st.unstable) == [6, 5, 7, 8, 9]
    triclast.settle(sim)
    assert not st.unstable
    sim.check()
    with pytest.raises(NoSuchTriangle):
        triclast.enqueue(sim, 3)  # split: gone


def test_r07_r09_a_sweeps_full_answer_names_every_blocker_the_floor_and_the_images():
    # one row of two squares, W = 2: triangle 3 (upper half of the second square) stands on the floor,
    # and triangle 2, stored across the seam at x in [-1, 0], touches it through its image 2 + W
    st = triclast.solid(2, 1)
    f = Falling.detached(st)
    down = f.sweep(st[3], D)
    assert (down.drop2, down.blocker, down.floor) == (0, FLOOR, True)
    assert down.blockers == ((2, 2),)  # (id, image shift ox = +W in state units)
    right = f.sweep(st[3], R)
    assert right.blockers == ((1, 2), (2, 2))  # every triangle met at the drop, ascending
    # a fall to the floor: the flag, and no triangle among the blockers
    lone = triclast.hand_made(4, 4, [((2, 2), (2, 3), (1, 2))])
    fall = Falling.detached(lone).sweep(lone[0], D)
    assert (fall.drop2, fall.blocker, fall.floor, fall.blockers) == (4, FLOOR, True, ())
    # the diagnostics' Sweep is built from this answer (exact drop, images as k of k W)
    sw = diagnostics.sweep(lone, 0, "D")
    assert sw.drop == 2 and sw.blocker == FLOOR and sw.blockers == (FLOOR,)
    assert [(b, k) for b, k, _ in diagnostics.sweep(st, 3, "D").contacts] == [(FLOOR, 0), (2, 1)]


def test_the_detached_sweep_leaves_a_simulations_state_and_cache_alone():
    sim = triclast.new_simulation(triclast.solid(3, 3), seed=1)
    triclast.iterate(sim, 5)
    before = state_hash(sim.state)
    for t in list(sim.state)[:10]:
        for d in (D, L, R):
            Falling.detached(sim.state).sweep(t, d)
    assert state_hash(sim.state) == before
    triclast.iterate(sim, 5)  # and the run goes on as if nothing had been asked
    ref = triclast.new_simulation(triclast.solid(3, 3), seed=1)
    triclast.iterate(ref, 10)
    assert state_hash(sim.state) == state_hash(ref.state)


def test_bookkeeping_errors_name_what_is_wrong():
    tri = [((1, 0), (1, 1), (0, 0))]
    with pytest.raises(SceneError, match="next_id"):
        triclast.hand_made(4, 2, tri, next_id=0)
    with pytest.raises(SceneError, match="never used"):
        triclast.hand_made(4, 2, tri, constraints={0: (5, -1, -1)})
    with pytest.raises(SceneError, match="not in the state"):
        triclast.hand_made(4, 2, tri, constraints={3: (-1, -1, -1)})
    with pytest.raises(SceneError, match="not an id"):
        triclast.hand_made(4, 2, tri, unstable=["x"])


@pytest.mark.parametrize("step, args", [
    ("remove_one", ()), ("enqueue", (0,)), ("fall_one", ()), ("move_one", (0, "D")), ("split_one", (0,)),
    ("settle", ()), ("iterate", (1,)), ("one_pass", ()), ("compress", (1,)),
])
def test_a_step_given_a_state_says_to_make_a_simulation_of_it(step, args):
    # the steps work on a simulation (its effects and random stream): a state given instead (what a notebook
    # holds after triclast.solid) was an AttributeError from inside the step
    state = triclast.solid(3, 3)
    before = triclast.io.state_hash(state)
    with pytest.raises(TypeError, match=rf"^{step} takes a Simulation, not a State: make one with "
                                        r"triclast\.new_simulation\(state\)$"):
        getattr(triclast, step)(state, *args)
    with pytest.raises(TypeError, match=rf"^{step} takes a Simulation \(triclast\.new_simulation\), got dict$"):
        getattr(triclast, step)({}, *args)
    assert triclast.io.state_hash(state) == before


def test_a_function_of_a_state_given_its_simulation_says_to_give_the_state():
    # draw_sample, state_hash, state_to_dict, save_state: what a notebook cell holds is often the simulation
    from triclast import io, plot

    sim = triclast.new_simulation(triclast.solid(3, 3))
    for name, call in [("draw_sample", plot.draw_sample), ("state_hash", io.state_hash), ("state_to_dict", io.state_to_dict)]:
        with pytest.raises(TypeError, match=rf"^{name} takes a State, got a Simulation: give it its \.state$"):
            call(sim)
        with pytest.raises(TypeError, match=rf"^{name} takes a State, got NoneType$"):
            call(None)
    with pytest.raises(TypeError, match=r"^save_state takes the path first: save_state\(path, state\)$"):
        io.save_state(sim.state, "state.json")
    with pytest.raises(TypeError, match=r"^save_state takes a State, got a Simulation"):
        io.save_state("state.json", sim)
