"""Every value validated where it enters (issue 27): what was accepted although wrong, the tracebacks, the hangs.

Each test is one item of the issue, named after it: "accepted although
wrong" (a wrong value that ran, exit 0), "traceback" (a user's mistake
that ended in one), "hang" (a mistake said only after work, or never).
Each asserts the one-line refusal and that nothing ran.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import sys
from fractions import Fraction
from pathlib import Path

import pytest

import triclast
from triclast import checkpoint as ckpt
from triclast import diagnostics, io, plot
from triclast.cli import main
from triclast.errors import SceneError, StateFormatError
from triclast.scene import Scene, load_scene
from triclast.state import State


def _refused(capsys, *needles):
    err = capsys.readouterr().err
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith("triclast: error: ") and "Traceback" not in err, err
    for n in needles:
        assert n in lines[0], lines[0]
    assert len(lines[0]) < 400, "an error line names what is wrong, it does not echo the input"
    return lines[0]


def _scene(tmp_path, name, text):
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return str(p)


SMALL = "[sample]\nnx = 3\nny = 3\n"


# ------------------------------------------------------------ accepted although wrong 4: one scene validator
@pytest.mark.parametrize("text, needle", [
    (SMALL + "[run]\niterations = 1.5\n", "run.iterations must be an integer, got 1.5"),
    (SMALL + "[run]\niterations = 3\n[effects]\nfracture = \"yes\"\n", "effects.fracture must be true or false, got 'yes'"),
])
@pytest.mark.parametrize("cmd", [["init"], ["init", "--iterations", "2"], ["golden"], ["paper", "--no-fig4", "--iterations", "2"],
                                 ["ensemble", "--seeds", "0:1", "--param", "passes=1"]])
def test_4_a_scene_file_is_refused_the_same_way_by_every_command(tmp_path, capsys, text, needle, cmd):
    path = _scene(tmp_path, "s", text)
    argv = [cmd[0], path, *cmd[1:], "--out", str(tmp_path / "o"), "--quiet"]
    assert main(argv) == 2
    _refused(capsys, needle)
    assert not (tmp_path / "o").exists()


def test_4_an_option_replaces_a_valid_value_of_the_file():
    sc = Scene.from_dict({"run": {"iterations": 7}}, iterations=3)
    assert sc.iterations == 3
    with pytest.raises(SceneError, match=r"run\.iterations must be an integer"):
        Scene.from_dict({"run": {"iterations": 1.5}}, iterations=3)


# ------------------------------------------------------------ accepted although wrong 5: empty list items
@pytest.mark.parametrize("argv, needle", [
    (["calibrate", "--a", ""], "--a: no values"),
    (["calibrate", "--m", "", "--a", ""], "--m: no values"),
    (["calibrate", "--m", "1,,2"], "--m: an empty value in '1,,2'"),
    (["ensemble", "--seeds", "0:2", "--param", "m=1,,2", "--param", "passes=1"], "--param m: an empty value"),
    (["ensemble", "--seeds", "0:2", "--param", "m=1,2,", "--param", "passes=1"], "--param m: an empty value"),
    (["paper", "--seeds", "1,,2"], "--seeds: an empty value"),
    (["paper", "--snapshots", "1,,2", "--no-fig4"], "--snapshots: an empty value"),
])
def test_5_an_empty_item_of_a_list_is_refused_not_dropped(tmp_path, capsys, argv, needle):
    assert main([*argv, "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, needle)
    assert not (tmp_path / "o").exists()


# ------------------------------------------------------------ accepted although wrong 6: checkpoints by their meaning
@pytest.fixture(scope="module")
def interrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("ck") / "p"
    original = ckpt.Checkpointer.on_pass

    def on_pass(self, sim, summary):
        if summary["pass"] == 12:
            os.kill(os.getpid(), signal.SIGTERM)
        return original(self, sim, summary)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ckpt.Checkpointer, "on_pass", on_pass)
        assert main(["paper", "--out", str(out), "--nx", "4", "--ny", "4", "--iterations", "20", "--no-fig4", "--passes", "40",
                     "--checkpoint-every", "1000", "--quiet"]) == 130
    return out


def _nan_ramp(d):
    d["fracture"]["ramp"]["stress"] = float("nan")


def _nan_pass(d):
    d["fracture"]["history"][-1]["stress"] = float("nan")


def _another_stream(d):
    d["state"]["rng"]["drawn"] = 10**18


def _negative_draws(d):
    d["state"]["rng"]["drawn"] = -5


def _curve_cut(d):
    d["fracture"]["ramp"]["curve"] = d["fracture"]["ramp"]["curve"][:3]


def _curve_cut_and_level(d):
    _curve_cut(d)
    d["fracture"]["ramp"]["level"] = 3


def _history_cut(d):
    d["fracture"]["history"].pop()
    d["fracture"]["ramp"]["passes"] -= 1


def _iteration_beyond(d):
    d["iteration"] = d["scene"]["run"]["iterations"] + 1


@pytest.mark.parametrize("edit, needle", [
    (_nan_ramp, "stress ramp stands at nan"), (_nan_pass, "ran at the stress nan"),
    (_another_stream, "not where the stream stood"), (_negative_draws, "rng.drawn must be the number of draws"),
    (_curve_cut, "the curve holds 3 points"), (_curve_cut_and_level, "the curve holds 3 points"),
    (_history_cut, "completed levels"), (_iteration_beyond, "is not one of the scene's 20 iterations"),
])
def test_6_a_checkpoint_edited_and_rehashed_is_refused_by_its_meaning(interrupted, tmp_path, capsys, edit, needle):
    out = tmp_path / "p"
    shutil.copytree(interrupted, out)
    d = json.loads((out / "checkpoint.json").read_text())
    edit(d)
    d["sha256"] = ckpt.body_hash(d)
    (out / "checkpoint.json").write_text(json.dumps(d))
    before = sorted(p.name for p in out.iterdir())
    assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 2
    _refused(capsys, needle)
    assert sorted(p.name for p in out.iterdir()) == before and json.loads((out / "run.json").read_text())["status"] == "interrupted"


def test_6_the_untouched_checkpoint_resumes(interrupted, tmp_path):
    out = tmp_path / "p"
    shutil.copytree(interrupted, out)
    assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 0


# ------------------------------------------------------------ accepted although wrong 7: the API
def test_7_fracture_parameters_without_the_fracture_effect_are_refused():
    for kw in ({"m": -1}, {"zz": 1}):
        with pytest.raises(SceneError, match="fracture= sets the parameters of the fracture effect"):
            triclast.new_simulation(triclast.solid(3, 3), effects=["falling"], fracture=kw)


def test_7_draw_sample_refuses_an_unknown_colouring():
    with pytest.raises(SceneError, match="color_by must be one of 'generation', 'size', 'load', None"):
        plot.draw_sample(triclast.solid(3, 3), color_by="bogus")


def _state_file(tmp_path, edit):
    sim = triclast.new_simulation(triclast.solid(3, 3))
    d = io.state_to_dict(sim.state, sim.stream)
    edit(d)
    p = tmp_path / "s.json"
    p.write_text(json.dumps(d))
    return p


def test_7_load_state_refuses_a_negative_count_of_draws(tmp_path):
    p = _state_file(tmp_path, lambda d: d["rng"].update(drawn=-5))
    with pytest.raises(StateFormatError, match=r"rng\.drawn must be the number of draws taken"):
        io.load_state(p, with_stream=True)


def test_7_load_state_refuses_an_unstable_id_never_used(tmp_path):
    p = _state_file(tmp_path, lambda d: d.update(unstable=[999]))
    with pytest.raises(StateFormatError, match="names triangle 999, an id never used"):
        io.load_state(p)
    # an id once used and gone (removed, split) is one R11 skips: a run leaves such states
    p = _state_file(tmp_path, lambda d: (d["triangles"].pop(0), d.pop("sha256"), d.update(unstable=[0])))
    assert list(io.load_state(p).unstable) == [0]


@pytest.mark.parametrize("c, err, needle", [
    ((1, 1, 1, 1, 1, 1), SceneError, "zero-length leg"),
    ((1, 0, 0, 0, 1, 1), SceneError, "clockwise"),
    ((2, 0, 2, 2, 0, 0), SceneError, "longer than 1"),
    ((1, -1, 1, 0, 0, -1), SceneError, "below the floor"),
    ((Fraction(1), 0, 1, 1, 0, 0), TypeError, "coordinates are integers"),
    ((1.0, 0, 1, 1, 0, 0), TypeError, "coordinates are integers"),
    ((1, 0, 1, 1), TypeError, "six integer coordinates"),
])
def test_7_state_add_by_hand_refuses_what_is_no_triangle(c, err, needle):
    st = State(4, 4)
    with pytest.raises(err, match=needle):
        st.add(c)
    assert len(st) == 0
    assert st.add((1, 0, 1, 1, 0, 0)).id == 0


# ------------------------------------------------------------ traceback 1: every kernel paper --help offers runs paper
def _paper_modes():
    from triclast.cli import build_parser

    parser = build_parser("paper")[0]
    sub = next(a for a in parser._actions if a.dest == "command").choices["paper"]
    return list(next(a for a in sub._actions if a.dest == "accuracy").choices)


@pytest.mark.parametrize("mode", _paper_modes())
def test_1_every_kernel_paper_offers_runs_paper(tmp_path, capsys, mode):
    out = tmp_path / "o"
    code = main(["paper", "--accuracy", mode, "--no-fig4", "--nx", "4", "--ny", "4", "--iterations", "12", "--passes", "3",
                 "--out", str(out), "--quiet"])
    assert code == 0, capsys.readouterr().err
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["final"]["passes"] == 3


def test_1_paper_holds_the_float_eps_tolerance_and_step_to_inits_limits(tmp_path, capsys):
    assert main(["paper", "--accuracy", "float-eps", "--accuracy-eps", "0.5", "--no-fig4", "--out", str(tmp_path / "o")]) == 2
    _refused(capsys, "--accuracy-eps 0.5 is a tolerance close to a triangle's size", "--no-size-limit")
    assert main(["paper", "--accuracy", "stepping", "--step", "1/1099511627776", "--no-fig4", "--out", str(tmp_path / "o")]) == 2
    _refused(capsys, "--step", "--no-size-limit")
    assert not (tmp_path / "o").exists()


# ------------------------------------------------------------ tracebacks 2, 6: hand-made triangles out of range
@pytest.mark.parametrize("y", [2**1100, 2**1024])
def test_2_a_coordinate_beyond_float64_is_refused_before_the_run_that_would_draw_it(tmp_path, capsys, y):
    text = (f"[sample]\nwidth = 4\nheight = 4\ntriangles = [{{p = [1, {y}], q = [1, {y + 1}], r = [0, {y}]}}]\n"
            "[run]\niterations = 2\n[effects]\nreplenishment = false\nremoval = false\n")
    scene = _scene(tmp_path, "s", text)
    assert main(["init", scene, "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, "beyond float64's range", "--no-pictures")
    assert not (tmp_path / "o").exists()
    # the engine holds it exactly: without pictures it falls to the floor
    assert main(["init", scene, "--out", str(tmp_path / "o"), "--quiet", "--no-pictures"]) == 0
    st = io.load_state(tmp_path / "o" / "state.json")
    assert st[0].vertices()[0] == (1, 0)


def test_2_drawing_or_exporting_a_triangle_beyond_float64_is_a_precision_error():
    from triclast.errors import PrecisionError
    from triclast.scene import build_hand_made

    st = build_hand_made(4, 4, [((1, 2**1100), (1, 2**1100 + 1), (0, 2**1100))])
    with pytest.raises(PrecisionError, match="cannot be drawn"):
        plot.draw_sample(st)


def test_6_an_id_too_large_for_the_index_is_refused(tmp_path, capsys):
    text = f"[sample]\nwidth = 4\nheight = 4\ntriangles = [{{p = [1, 0], q = [1, 1], r = [0, 0], id = {2**70}}}]\n"
    assert main(["init", _scene(tmp_path, "s", text), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, "ids must be below 2**62")
    # the largest id allowed runs
    text = f"[sample]\nwidth = 4\nheight = 4\ntriangles = [{{p = [1, 0], q = [1, 1], r = [0, 0], id = {2**62 - 1000}}}]\n"
    text += "[run]\niterations = 2\n"
    assert main(["init", _scene(tmp_path, "s", text), "--out", str(tmp_path / "o"), "--quiet", "--no-pictures"]) == 0


def test_6_a_deeply_nested_scene_file_is_refused(tmp_path, capsys):
    assert main(["init", _scene(tmp_path, "s", "[sample]\nnx = " + "[" * 50000 + "]" * 50000 + "\n"),
                 "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, "nests arrays or tables too deeply")


# ------------------------------------------------------------ traceback 3: scipy missing
def test_3_check_ensemble_without_scipy_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "scipy", None)
    for side in ("ref", "cand"):
        for k in range(2):
            (tmp_path / side / f"r{k}").mkdir(parents=True)
            (tmp_path / side / f"r{k}" / "curves.json").write_text("{}")
    assert main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "cand"), "--out", str(tmp_path / "o")]) == 2
    _refused(capsys, "pip install 'triclast[stats]'")


# ------------------------------------------------------------ traceback 4: an ensemble of single-pass runs plots
def test_4_an_ensemble_of_one_pass_runs_draws_its_plots(tmp_path, capsys):
    out = tmp_path / "e"
    scene = _scene(tmp_path, "s", "[sample]\nnx = 4\nny = 4\n")
    assert main(["ensemble", scene, "--seeds", "0:3", "--jobs", "1", "--param", "iterations=3", "--param", "passes=1",
                 "--out", str(out), "--quiet"]) == 0, capsys.readouterr().err
    assert "Traceback" not in capsys.readouterr().err
    assert {p.name for p in (out / "plots").iterdir()} >= {"compression.png", "grading.png"}


# ------------------------------------------------------------ traceback 5: huge seed ranges
@pytest.mark.parametrize("cmd", [["paper", "--no-fig4"], ["ensemble"], ["calibrate"], ["golden", "paper-20"]])
def test_5_a_huge_seed_range_is_refused_in_one_line(tmp_path, capsys, cmd):
    assert main([*cmd, "--seeds", "0:99999999999999999999999", "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, "99999999999999999999999 seeds, more than")


# ------------------------------------------------------------ traceback 7: the API
def test_7_api_errors_name_the_argument():
    with pytest.raises(SceneError, match="eps is R15's relative contact tolerance"):
        diagnostics.contacts(triclast.solid(3, 3), 0, eps=-1)
    with pytest.raises(SceneError, match=r"x\.bogus has the suffix \.bogus"):
        plot.save(plot.draw_sample(triclast.solid(3, 3)), "x.bogus")
    with pytest.raises(SceneError, match="scale must be an integer >= 0"):
        State(4, 4, scale=-3)
    with pytest.raises(TypeError, match=r"load_scene\(path\): path must be"):
        load_scene(123)
    with pytest.raises(TypeError, match=r"load_state\(path\): path must be"):
        io.load_state(None)


def test_7_plot_save_writes_nothing_for_an_unknown_format(tmp_path):
    ax = plot.draw_sample(triclast.solid(3, 3))
    with pytest.raises(SceneError):
        plot.save(ax, tmp_path / "x.bogus")
    assert not any(tmp_path.iterdir())


# ------------------------------------------------------------ hang 1: hand-made sizes held to the solid array's limit
@pytest.mark.parametrize("width, height", [(10**9, 4), (60000, 1), (4, 10**9)])
def test_1_a_hand_made_sample_is_held_to_the_solid_arrays_limit(tmp_path, capsys, width, height):
    text = (f"[sample]\nwidth = {width}\nheight = {height}\ntriangles = [{{p = [1, 0], q = [1, 1], r = [0, 0]}}]\n"
            "[run]\niterations = 5\n")
    assert main(["init", _scene(tmp_path, "s", text), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, "refilled by replenishment", "--no-size-limit")


def test_1_without_replenishment_a_wide_hand_made_sample_is_no_size_problem():
    from triclast.scene import size_problem

    tri = {"p": [1, 0], "q": [1, 1], "r": [0, 0]}
    assert size_problem(Scene(width=60000, height=1, triangles=[tri], replenishment=False)) is None


# ------------------------------------------------------------ hang 4: said before the work, and said short
def test_4_a_scheduler_without_dask_is_said_before_seed_a_runs(tmp_path, capsys, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name in ("dask", "distributed") else real(name, *a))
    assert main(["paper", "--seeds", "0:2", "--scheduler", "local", "--no-fig4", "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _refused(capsys, "pip install 'triclast[dask]'")
    assert not (tmp_path / "o").exists()


def test_4_resume_refuses_jobs_on_a_run_without_seeds(interrupted, tmp_path, capsys):
    out = tmp_path / "p"
    shutil.copytree(interrupted, out)
    for extra in (["--jobs", "2"], ["--scheduler", "local"]):
        assert main(["paper", "--out", str(out), "--resume", "--quiet", *extra]) == 2
        _refused(capsys, "was started without --seeds")


def test_4_a_huge_value_is_named_not_echoed(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text('[sample]\npattern = "' + "x" * 2_000_000 + '"\n')
    assert main(["init", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    line = _refused(capsys, "sample.pattern must be", "(2000002 characters)")
    assert len(line) < 200


def test_golden_list_into_a_closed_pipe_is_quiet(tmp_path):
    import subprocess

    src = str(Path(triclast.__file__).resolve().parents[1])
    p = subprocess.run(f"{sys.executable} -m triclast golden --list | head -1", shell=True, capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=src), timeout=120)
    assert p.stdout.count("\n") == 1 and "error" not in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_hang_3_a_fifo_as_the_candidate_itself_is_named_as_one(tmp_path, capsys):
    gold = tmp_path / "g"
    assert main(["golden", "paper-20", "--iterations", "2", "--passes", "1", "--out", str(gold), "--quiet"]) == 0
    fifo = tmp_path / "cand"
    os.mkfifo(fifo)
    assert main(["check", str(gold), str(fifo), "--no-picture", "--out", str(tmp_path / "rep"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [err[0]] and "cand: is a FIFO, not a candidate folder" in err[0]
