"""The command line: `triclast init` outputs, determinism, and clear errors."""

import json
import subprocess
import sys

import pytest

from triclast.cli import main


def run_cli(*args):
    """Run the command line in a child process on this source tree (what a user's shell sees)."""
    import os
    from pathlib import Path

    import triclast

    env = dict(os.environ, PYTHONPATH=str(Path(triclast.__file__).resolve().parents[1]))
    return subprocess.run([sys.executable, "-m", "triclast", *args], capture_output=True, text=True, env=env)


def test_init_writes_complete_folder(tmp_path):
    out = tmp_path / "run"
    assert main(["init", "--seed", "1", "--iterations", "40", "--nx", "5", "--ny", "5", "--out", str(out), "--quiet", "--tape"]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"run.json", "state.json", "layers.csv", "summary.json", "scene.json", "tape.csv",
            "fig01_solid_array.png", "fig02_loose_sample.png"} <= names
    assert json.loads((out / "run.json").read_text())["status"] == "complete"
    rows = (out / "layers.csv").read_text().splitlines()
    assert len(rows) == 1 + 41 and rows[0].startswith("iteration,triangles,subsample_void_ratio,layer_01")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["iterations"] == 40 and "/" in summary["subsample_void_ratio"]


def test_init_is_byte_identical_for_the_same_seed(tmp_path):
    for name in ("a", "b"):
        assert main(["init", "--seed", "4", "--iterations", "30", "--nx", "4", "--ny", "4", "--out", str(tmp_path / name), "--quiet"]) == 0
    for f in ("state.json", "layers.csv", "scene.json"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes()


def test_init_from_scene_file(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text('[sample]\nnx = 4\nny = 3\npattern = "\\\\"\n[run]\nseed = 2\niterations = 10\n')
    out = tmp_path / "o"
    assert main(["init", str(scene), "--out", str(out), "--quiet"]) == 0
    assert json.loads((out / "scene.json").read_text())["sample"]["pattern"] == "\\"


@pytest.mark.parametrize("args,needle", [
    (["--nx", "1"], "sample.nx must be >= 2"),
    (["--iterations", "-5"], "run.iterations must be >= 0"),
    (["--seed", "zero"], "--seed must be an integer"),
    (["/no/such/scene.toml"], "does not exist"),
])
def test_init_bad_input_one_line_exit_2_no_folder(tmp_path, args, needle):
    out = tmp_path / "never"
    r = run_cli("init", *args, "--out", str(out))
    assert r.returncode == 2
    assert needle in r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_init_unknown_key_names_the_key(tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text("[sample]\nnxx = 4\n")
    r = run_cli("init", str(scene), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "unknown key 'sample.nxx'" in r.stderr


def test_init_refuses_non_empty_folder(tmp_path):
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "keep.txt").write_text("mine")
    r = run_cli("init", "--iterations", "1", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "not empty" in r.stderr
    assert (tmp_path / "x" / "keep.txt").read_text() == "mine"


def test_init_interrupted_between_iterations_keeps_a_whole_state(tmp_path, monkeypatch):
    from triclast.checkpoint import Stopped
    from triclast.io import load_state
    from triclast.simulation import Simulation

    real = Simulation.initialise

    def interrupted(self, n, progress=None):
        real(self, 3)
        raise Stopped("stopped by SIGTERM")  # what StopWhenAsked raises at an iteration's end

    monkeypatch.setattr(Simulation, "initialise", interrupted)
    out = tmp_path / "o"
    assert main(["init", "--iterations", "50", "--nx", "4", "--ny", "4", "--out", str(out), "--quiet"]) == 130
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted" and run["iterations_done"] == 3
    assert "after iteration 3 of 50" in run["error"]
    assert (out / "state.json").exists() and not (out / "summary.json").exists()
    assert len((out / "layers.csv").read_text().splitlines()) == 1 + 4  # iterations 0-3
    load_state(out / "state.json")


def test_init_interrupted_inside_an_iteration_saves_no_state(tmp_path, monkeypatch, capsys):
    from triclast.simulation import Simulation

    real = Simulation.initialise

    def interrupted(self, n, progress=None):
        real(self, 3)
        raise KeyboardInterrupt  # a hard stop: anywhere, half-way through a move

    monkeypatch.setattr(Simulation, "initialise", interrupted)
    out = tmp_path / "o"
    assert main(["init", "--iterations", "50", "--nx", "4", "--ny", "4", "--out", str(out), "--quiet"]) == 130
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted" and "inside iteration 4 of 50" in run["error"]
    assert not (out / "state.json").exists() and not (out / "summary.json").exists()
    assert f"{out} is marked 'interrupted'" in capsys.readouterr().err


def test_init_accuracy_modes_write_exact_states(tmp_path):
    hashes = {}
    for mode in ("exact", "rational", "float-eps", "shapely", "shapely-float"):
        out = tmp_path / mode
        assert main(["init", "--seed", "3", "--iterations", "40", "--nx", "5", "--ny", "5", "--accuracy", mode,
                     "--out", str(out), "--quiet"]) == 0
        summary = json.loads((out / "summary.json").read_text())
        assert summary["accuracy"] == mode == summary["kernel"]["mode"]
        if mode.startswith("shapely"):
            # every sweep was GEOS's, and on integers nothing needed the exact kernel
            assert summary["kernel"]["decisions"]["sweep"] > 0 and summary["kernel"]["fallbacks"] == {}
        hashes[mode] = summary["sha256"]
    # initialisation never leaves the integers, so no mode has anything to round
    assert len(set(hashes.values())) == 1


def test_init_pictures_never_import_matplotlib_in_the_run_and_give_the_same_bytes(tmp_path):
    # figures 1 and 2 are drawn on a bare Figure with the Agg canvas (sample_pictures), in a child forked as the run
    # starts (sample_pictures.Painter): the run's own process never imports matplotlib, pyplot is no part of either;
    # the PNGs are the same bytes run after run
    small = ["--seed", "2", "--iterations", "30", "--nx", "4", "--ny", "4", "--quiet", "--svg"]
    code = ("import sys; from triclast.cli import main; rc = main(sys.argv[1:]); "
            "print(rc, 'matplotlib.pyplot' in sys.modules, 'matplotlib.figure' in sys.modules)")
    import os
    from pathlib import Path

    import triclast

    env = dict(os.environ, PYTHONPATH=str(Path(triclast.__file__).resolve().parents[1]))
    for run in ("a", "b"):
        p = subprocess.run([sys.executable, "-c", code, "init", *small, "--out", str(tmp_path / run)],
                           capture_output=True, text=True, env=env)
        assert p.stdout.split() == ["0", "False", "False"], p.stderr
    for name in ("fig01_solid_array.png", "fig02_loose_sample.png"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name
    for name in ("fig01_solid_array.svg", "fig02_loose_sample.svg"):  # drawn with its PNG, in the same figure
        assert (tmp_path / "a" / name).read_text().rstrip().endswith("</svg>")
    assert {"fig01_solid_array.svg", "fig02_loose_sample.svg"} <= set(json.loads((tmp_path / "a" / "run.json").read_text())["files"])


@pytest.mark.parametrize("triangles, needle", [
    ("[[0, 0, 2, 0, 0, 2]]", "sample.triangles[0] must be a table with keys p, q, r"),
    ("[7]", "sample.triangles[0] must be a table with keys p, q, r"),
    ('"abc"', "sample.triangles must be a list of tables, got str"),
    ("[{p = [1, 0], q = [1, 1]}]", "sample.triangles[0] must be a table with keys p, q, r"),
    ("[{p = [1, 0, 5], q = [1, 1], r = [0, 0]}]", "triangle 0 P must be a pair [x, y]"),
    ('[{p = ["1/3", 0], q = [1, 1], r = [0, 0]}]', "not a dyadic rational"),
    ("[{p = [0, 0], q = [3, 0], r = [0, 2]}]", "not isosceles"),
    ("[{p = [1, 0], q = [1, 1], r = [0, 0]}, {p = [1, 0], q = [1, 1], r = [0, 0]}]", "triangles 0 and 1 overlap"),
])
@pytest.mark.parametrize("pictures", [[], ["--no-pictures"]], ids=["pictures", "no-pictures"])
def test_a_malformed_hand_made_triangle_is_one_line_with_or_without_pictures(tmp_path, capsys, triangles, needle, pictures):
    # the pictures' own check of the coordinates (float64's range, said before the run) reads only what is a
    # triangle table, and leaves the rest to the scene's validation: a row in another form was a traceback there
    scene = tmp_path / "hand.toml"
    scene.write_text(f"[sample]\nwidth = 4\nheight = 4\ntriangles = {triangles}\n[run]\niterations = 2\n")
    out = tmp_path / "o"
    assert main(["init", str(scene), "--out", str(out), "--quiet", *pictures]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("triclast: error: ") and needle in lines[0], err
    assert not out.exists()
