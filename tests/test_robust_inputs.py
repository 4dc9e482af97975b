"""Bad-input fuzzing of the scene loader and the state reader.

Whatever comes in, the answer is a valid object or a TriclastError subclass
with a message; never another exception type and never a silently wrong
scene.  The regression tests at the end are named after what they caught.
"""

import json
import math
from fractions import Fraction as F

import pytest
from hypothesis import given
from hypothesis import strategies as st

from triclast.effects import Falling
from triclast.errors import SceneError, StateFormatError, TriclastError
from triclast.io import load_state, state_from_dict, state_hash, state_to_dict
from triclast.scene import Scene, build_hand_made
from triclast.simulation import Simulation
from triclast.state import FLOOR, State

GOOD = [((1, 0), (1, 1), (0, 0)), ((0, 1), (0, 0), (1, 1))]

weird_scalars = st.one_of(
    st.none(), st.booleans(), st.integers(), st.integers(-(2**2000), 2**2000),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.1, -0.0, 1e308, 5e-324, "0.1", "nan", "inf", "-inf", "1/0", "1/3", "", " ", "0x10", "1e400",
                     "½", "3/4"]),
    st.text(max_size=8), st.binary(max_size=8),
)
weird = st.recursive(weird_scalars,
                     lambda c: st.one_of(st.lists(c, max_size=4), st.dictionaries(st.text(max_size=6), c, max_size=4)),
                     max_leaves=12)


def _only_clear_errors(fn, *args, **kw):
    try:
        return fn(*args, **kw)
    except TriclastError as exc:
        assert str(exc).strip(), "an error without a message"
        return None


@given(weird)
def test_scene_from_dict_fuzz_gives_a_scene_or_a_clear_error(d):
    sc = _only_clear_errors(Scene.from_dict, d)
    if sc is not None:
        _only_clear_errors(sc.build_state)


@given(st.sampled_from(sorted(["sample", "run", "effects", "fracture", "measures"])), st.dictionaries(
    st.sampled_from(["nx", "ny", "pattern", "width", "height", "triangles", "seed", "iterations", "removal", "m", "a",
                     "s0", "eps", "passes", "max_stress", "max_triangles", "layers", "slices", "subsample", "fracture"]),
    weird, max_size=4))
def test_scene_sections_fuzz_with_real_keys(section, body):
    sc = _only_clear_errors(Scene.from_dict, {section: body})
    if sc is not None:
        _only_clear_errors(sc.build_state)


@given(st.lists(st.lists(st.lists(weird_scalars, max_size=3), max_size=4), max_size=3), weird)
def test_build_hand_made_fuzz(tris, ids):
    st_ = _only_clear_errors(build_hand_made, 4, 4, tris, ids=ids if isinstance(ids, list) else None)
    if st_ is not None:
        for t in st_:  # whatever was accepted is a valid model triangle at or above the floor
            assert t.r >= 0 and t.s[2] >= 0


@given(st.binary(max_size=200))
def test_scene_from_toml_random_bytes(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("toml") / "scene.toml"
    p.write_bytes(data)
    _only_clear_errors(Scene.from_toml, p)


@given(st.binary(max_size=300))
def test_load_state_random_bytes(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("state") / "state.json"
    p.write_bytes(data)
    _only_clear_errors(load_state, p)


def _good_state_dict():
    st_ = build_hand_made(4, 4, GOOD)
    return state_to_dict(st_)


@given(st.sampled_from(["width", "height", "next_id", "triangles", "constraints", "unstable", "sha256", "version", "format"]), weird)
def test_state_from_dict_fuzz_one_field(key, value):
    d = _good_state_dict()
    d[key] = value
    _only_clear_errors(state_from_dict, d)


@given(st.integers(0, 1), st.integers(0, 7), weird_scalars)
def test_state_from_dict_fuzz_one_cell(row, col, value):
    d = _good_state_dict()
    d.pop("sha256")
    d["triangles"][row][col] = value
    got = _only_clear_errors(state_from_dict, d)
    if got is not None:  # accepted: then it must say exactly what the dict says
        assert state_hash(got) == state_hash(state_from_dict(json.loads(json.dumps(d))))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 0.1, "0.1", "1/3", "nan", 10**400 + F(1, 3)])
def test_non_finite_or_non_dyadic_coordinates_are_refused(bad):
    with pytest.raises(SceneError):
        build_hand_made(4, 4, [((bad, 0), (1, 1), (0, 0))])


def test_negative_zero_is_zero():
    st_ = build_hand_made(4, 4, [((1, -0.0), (1, 1), (-0.0, 0))])
    assert st_[0].vertices() == ((1, 0), (1, 1), (0, 0))


def test_duplicate_ids_are_refused():
    with pytest.raises(SceneError, match="appears twice"):
        build_hand_made(4, 4, GOOD, ids=[3, 3])
    d = _good_state_dict()
    d["triangles"][1][0] = d["triangles"][0][0]
    with pytest.raises(StateFormatError, match="twice"):
        state_from_dict(d)


def test_overlap_across_the_seam_is_refused_not_silently_accepted():
    with pytest.raises(SceneError, match="overlap"):
        build_hand_made(2, 2, [((1, 0), (1, 1), (0, 0)), ((3, 0), (3, 1), (2, 0))])  # same place, one period apart


# ----------------------------------------------------------- regressions
def test_regression_negative_generation_is_refused():
    # caught: a leg-2 triangle (r = -2) was accepted, and the R-tree (which assumes legs <= 1) then
    # missed its wrap-around image: a triangle fell straight through it to the floor
    with pytest.raises(SceneError, match="generation -2"):
        build_hand_made(4, 4, [((0, 0), (0, 2), (-2, 0)), (("9/4", 1), ("9/4", "5/4"), (2, 1))])


def test_regression_huge_integer_parameter_is_a_scene_error():
    # caught: fracture.m = 10**400 raised OverflowError from float()
    with pytest.raises(SceneError, match=r"fracture\.m"):
        Scene.from_dict({"fracture": {"m": 10**400}})


@pytest.mark.parametrize("bad", [5, "abc", {"p": [1, 0]}])
def test_regression_triangles_not_a_list(bad):
    # caught: sample.triangles = 5 raised TypeError when the state was built
    with pytest.raises(SceneError, match="triangles"):
        Scene.from_dict({"sample": {"width": 4, "height": 4, "triangles": bad}}).build_state()
    with pytest.raises(SceneError):
        build_hand_made(4, 4, None)


def test_regression_huge_coordinates_are_held_exactly():
    # caught: a triangle at y = 10**400 raised OverflowError from the R-tree's float box conversion;
    # then a PrecisionError, as long as the index needed float64 boxes. The index now files exact
    # integers, so the triangle falls to the floor in one exact move (R7, R8).
    y = 10**400
    state = build_hand_made(4, 4, [((1, y), (1, y + 1), (0, y)), ((3, 2), (3, 3), (2, 2))])
    sim = Simulation(state, effects=[Falling()])
    assert sim.effect("falling").maxfall(state[0], 0) == (2 * y, FLOOR)
    sim.start()
    assert state[0].c == (1, 0, 1, 1, 0, 0) and state[1].c == (3, 0, 3, 1, 2, 0)


@pytest.mark.parametrize("cons", [[True, -1, -1], [-1, -7, -1], [99, -1, -1], [-1, -1, 1.0]])
def test_regression_state_constraints_must_name_real_ids(cons):
    # caught: constraints [77, -9, True] were recorded silently; a constraint on an id that never
    # existed means the triangle is never vacated (R10)
    d = _good_state_dict()
    d["constraints"] = {"0": cons}
    with pytest.raises(StateFormatError, match="constraints"):
        state_from_dict(d)


@pytest.mark.parametrize("unstable", [[True], 5, "01", [0.0]])
def test_regression_unstable_list_must_hold_ids(unstable):
    # caught: True was queued as triangle 1, and a non-list raised TypeError
    d = _good_state_dict()
    d["unstable"] = unstable
    with pytest.raises(StateFormatError, match="unstable"):
        state_from_dict(d)


def test_round_trip_of_a_deep_state_is_exact():
    st_ = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((0, 1 + F(1, 2**70)), (0, F(1, 2**70)), (1, 1 + F(1, 2**70)))])
    back = state_from_dict(json.loads(json.dumps(state_to_dict(st_))))
    assert back.scale == 70 and state_hash(back) == state_hash(st_)
    assert State.float64_exact(back) is False


@pytest.mark.parametrize("bad", ["1e2000000", "1e-2000000", "1" * 5000, "1/" + "2" * 5000])
def test_regression_huge_decimal_strings_are_refused_quickly(bad):
    # caught: "1e2000000" made Fraction build a two-million-digit integer (0.6 s) and then failed with
    # Python's int-to-string digit limit, a message that names neither the triangle nor the problem
    with pytest.raises(SceneError, match=r"exponent|too long"):
        build_hand_made(4, 4, [((bad, 0), (1, 1), (0, 0))])
    d = _good_state_dict()
    d.pop("sha256")
    d["triangles"][0][2] = bad
    with pytest.raises(StateFormatError):
        state_from_dict(d)


@pytest.mark.parametrize("key", ["width", "height"])
def test_regression_width_without_triangles_is_refused_not_ignored(key):
    # caught: sample.width = 20 with no sample.triangles ran the default 10 x 10 array without a word
    with pytest.raises(SceneError, match=f"sample.{key} sizes a hand-made sample.*sample.nx"):
        Scene.from_dict({"sample": {key: 20}})


@pytest.mark.parametrize("key", ["nx", "ny"])
def test_regression_nx_beside_hand_made_triangles_is_refused_not_ignored(key, tmp_path, capsys):
    # caught: sample.nx = 7 beside sample.triangles in a scene file was accepted and never used (W is sample.width)
    from triclast.cli import main
    from triclast.scene import load_scene

    hand = "[sample]\nwidth = 4\nheight = 4\ntriangles = [{ p = [1, 0], q = [1, 1], r = [0, 0] }]\n"
    bad = tmp_path / "bad.toml"
    bad.write_text(hand + f"{key} = 7\n")
    with pytest.raises(SceneError, match=rf"sample\.{key} sizes the solid array.*sample\.width and sample\.height"):
        load_scene(bad)
    # the command line's --nx / --ny override says which flag it was, in one line, exit 2
    scene = tmp_path / "hand.toml"
    scene.write_text(hand)
    assert main(["init", str(scene), "--out", str(tmp_path / "o"), "--quiet", f"--{key}", "3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"triclast: error: --{key} sizes the solid array")
    assert not (tmp_path / "o").exists()
    assert load_scene(scene).W == 4  # without nx, ny the file reads as before


@pytest.mark.parametrize("body", ['{"width": ' + "1" * 5000 + "}", "[" * 100000])
def test_regression_json_python_refuses_is_a_state_format_error(tmp_path, body):
    # caught: an integer of 5000 digits raised ValueError (Python's digit limit) and deep nesting
    # RecursionError, as tracebacks, from every reader of JSON files
    from triclast.golden.format import read_jsonl
    p = tmp_path / "state.json"
    p.write_text(body)
    with pytest.raises(StateFormatError, match=r"state\.json"):
        load_state(p)
    p.write_text(body + "\n")
    with pytest.raises(StateFormatError, match="line 1"):
        read_jsonl(p)
