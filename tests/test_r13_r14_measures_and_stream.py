"""R13 measures (exact), R14 the stream, R20 the canonical hash and state files."""

import json
from fractions import Fraction as F

import numpy as np
import pytest

from conftest import init_sim
from triclast.errors import StateFormatError
from triclast.io import canonical_text, load_state, save_state, state_from_dict, state_hash, state_to_dict
from triclast.measures import (
    Region,
    covered_area,
    generation_counts,
    in_region_by_centroid,
    layer_porosities,
    porosity,
    slice_porosities,
    void_ratio,
)
from triclast.rng import Stream
from triclast.scene import build_hand_made
from triclast.state import State


def test_r13_layers_of_a_known_state():
    st = State.solid(2, 2)
    st.remove(0)  # lower "/" of square (0,0): area 1/2 below y = 1, of which 3/8 below y = 1/2
    assert layer_porosities(st, 4) == [F(3, 8) / 1, F(1, 8) / 1, F(0), F(0)]


def test_r13_region_across_the_seam_counts_images():
    # the last column's lower "/" is stored at P.x = 0 sticking out to x = -1
    st = State.solid(3, 1)
    seam = Region(F(5, 2), 0, 3, 1)  # right edge of the sample: covered by images only
    assert covered_area(st, seam) == F(1, 2)
    assert porosity(st, seam) == 0
    st.remove(4)  # that triangle: lower "/" of square (2,0)
    # region x in [5/2, 3]: the lower "/" covered y <= x - 2 there: area 3/8 of the 1/2
    assert covered_area(st, seam) == F(1, 2) - F(3, 8)
    assert void_ratio(st, seam) == F(3, 8) / F(1, 8)


def test_r13_centroid_region_wraps_with_the_period():
    # x wraps (R3): a region by centroid across the seam, or a whole period starting anywhere, counts as it covers
    st = State.solid(2, 2)
    ids = lambda x0, x1: [t.id for t in in_region_by_centroid(st, Region(x0, 0, x1, 1))]  # noqa: E731
    assert ids(0, 2) == ids(F(1, 2), F(5, 2)) == ids(-1, 1) == ids(0, 5) == [0, 1, 2, 3]
    assert ids(-1, 0) == ids(1, 2) == [2, 3]  # [-1, 0) is [1, 2) one period to the left
    assert ids(F(-1, 2), F(1, 2)) == [1, 2]  # centroid x 1/3 (triangle 1), and -1/3 (triangle 2, stored across x = 0)
    assert generation_counts(st, Region(F(1, 2), 0, F(5, 2), 1))[0] == {0: 4}


def test_r13_subsample_and_slices_exact():
    sim = init_sim(6, 6, seed=3)
    sim.initialise(40)
    st = sim.state
    sl = slice_porosities(st, 6)
    full = porosity(st, Region(0, F(6, 10), 6, F(36, 10)))
    assert sum(sl) / 6 == full  # equal slices average to the whole band exactly


def test_r14_stream_is_numpy_generator_random():
    s = Stream(12345)
    g = np.random.Generator(np.random.PCG64(12345))
    assert [s.uniform("x", None) for _ in range(2000)] == [g.random() for _ in range(2000)]


def test_r14_initial_state_recorded_and_resumable():
    s = Stream(3)
    st = np.random.PCG64(3).state["state"]
    assert s.initial_state == {"state": st["state"], "inc": st["inc"]}
    for _ in range(10):
        s.uniform("x", None)
    t = Stream(state=s.initial_state, drawn=10)
    assert t.uniform("x", None) == s.uniform("x", None)


def test_r14_tape_lists_draws_in_order_with_purpose():
    sim = init_sim(4, 4, seed=1, tape=True)
    sim.initialise(5)
    tape = sim.stream.tape
    assert [row[0] for row in tape] == list(range(len(tape)))
    assert tape[0][2] == "remove"
    assert {row[2] for row in tape} <= {"remove", "diagonal"}
    assert sum(row[2] == "remove" for row in tape) == 5


def test_r20_canonical_hash_example():
    st = State(2, 1)
    st.add((1, 0, 1, 1, 0, 0))
    assert canonical_text(st) == "0 0 1/1 0/1 1/1 1/1 0/1 0/1\n"
    import hashlib

    assert state_hash(st) == hashlib.sha256(b"0 0 1/1 0/1 1/1 1/1 0/1 0/1\n").hexdigest()


def test_r20_hash_independent_of_scale():
    a = build_hand_made(4, 4, [(("1/2", 0), ("1/2", 1), ("-1/2", 0))])
    b = build_hand_made(4, 4, [(("1/2", 0), ("1/2", 1), ("-1/2", 0))])
    b.rescale(5)
    assert state_hash(a) == state_hash(b)
    assert "1/2 0/1 1/2 1/1 -1/2 0/1" in canonical_text(a)


def test_state_file_round_trip_exact(tmp_path):
    sim = init_sim(5, 5, seed=2)
    sim.initialise(30)
    sim.state.rescale(40)  # coordinates with many bits still round-trip
    path = tmp_path / "state.json"
    save_state(path, sim.state, sim.stream)
    back, stream = load_state(path, with_stream=True)
    assert canonical_text(back) == canonical_text(sim.state)
    assert {t.id: t.cons for t in back} == {t.id: t.cons for t in sim.state}
    assert stream.drawn == sim.stream.drawn


@pytest.mark.parametrize("mutate,message", [
    (lambda d: d.update(version=99), "version 99"),
    (lambda d: d.pop("triangles"), "missing key 'triangles'"),
    (lambda d: d.update(format="other"), "not a triclast state"),
    (lambda d: d["triangles"][0].__setitem__(2, "1/3"), "not a dyadic"),
    (lambda d: d["triangles"][1].__setitem__(0, d["triangles"][0][0]), "appears twice"),
    (lambda d: d.update(sha256="0" * 64), "hash does not match"),
])
def test_state_file_errors_are_clear(mutate, message):
    d = state_to_dict(State.solid(2, 2))
    mutate(d)
    with pytest.raises(StateFormatError, match=message):
        state_from_dict(json.loads(json.dumps(d)))


def test_truncated_state_file(tmp_path):
    p = tmp_path / "s.json"
    save_state(p, State.solid(2, 2))
    p.write_text(p.read_text()[:100])
    with pytest.raises(StateFormatError, match="not valid JSON"):
        load_state(p)
