"""Checkpoints: an interrupted paper run, resumed, writes the same files as one never interrupted.

Ctrl-C (SIGINT) and SIGTERM are sent as real signals to this process (or to
a child process); the run must stop at a safe point, say so in run.json,
and ``triclast paper --resume`` must continue it to byte-identical data.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from triclast import checkpoint as ckpt
from triclast.cli import main
from triclast.scene import Scene

SMALL = ["--nx", "4", "--ny", "4", "--iterations", "60", "--m", "3", "--a", "3", "--max-triangles", "150",
         "--fig4-iterations", "200", "--fig4-period", "100", "--quiet"]
#: files whose bytes do not depend on timing
DATA = ["scene.json", "state_loose.json", "layers.csv", "fig04_periods.csv", "implicit_compression.csv",
        "compression.csv", "state_final.json", "grading.csv", "slices.csv", "layers_final.csv",
        "implicit_grading.csv", "implicit_grading_history.csv", "flow.csv", "readings.csv", "grading_history.csv",
        "work_equation.csv", "fractal_history.csv", "slices_full.csv", "settlement.csv", "subsample_fractures.csv",
        "slices_1d0.csv"]
#: summary fields that measure the machine or the cache's work, not the run
TIMING = ("seconds", "coordination_computed", "coordination_saved")


def _summary(folder):
    s = json.loads((folder / "summary.json").read_text())
    s.pop("seconds")
    for k in TIMING:
        s["final"].pop(k, None)
    if s.get("fig4"):
        s["fig4"].pop("seconds")
    return s


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "paper"
    assert main(["paper", "--out", str(out)] + SMALL) == 0
    return out


def _same_as(reference, out):
    for name in DATA:
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    assert _summary(out) == _summary(reference)
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete" and run["resumed"] == 1
    assert run["argv"][:3] == ["paper", "--out", str(out)] and "--resume" not in run["argv"]
    assert not (out / "checkpoint.json").exists()
    assert set(run["files"]) == set(json.loads((reference / "run.json").read_text())["files"])


def _signal_at_pass(monkeypatch, k, sig):
    """Send *sig* to this process from inside the compression, just before pass k's checkpoint check."""
    original = ckpt.Checkpointer.on_pass

    def on_pass(self, sim, summary):
        if summary["pass"] == k:
            os.kill(os.getpid(), sig)
        return original(self, sim, summary)

    monkeypatch.setattr(ckpt.Checkpointer, "on_pass", on_pass)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_in_compression_stops_after_the_pass_and_resume_matches(reference, tmp_path, monkeypatch, capsys, sig):
    out = tmp_path / "paper"
    _signal_at_pass(monkeypatch, 7, sig)
    assert main(["paper", "--out", str(out), "--checkpoint-every", "1000"] + SMALL) == 130
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted"
    cp = ckpt.load(out / "checkpoint.json")
    assert cp["fracture"]["ramp"]["passes"] == 7  # the pass under way finished, then the checkpoint was written
    # figure 4's study may still be on the second core: it is taken after the compression then
    assert set(cp["stages"]) >= {"init", "implicit"}
    assert not (out / "compression.csv").exists() and not (out / "state_final.json").exists()
    monkeypatch.undo()
    assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 0
    _same_as(reference, out)


def test_shapely_paper_interrupted_and_resumed_writes_the_exact_kernels_data(reference, tmp_path, monkeypatch):
    # the certified Shapely kernel gives the exact kernel's run (R20), and a resumed run keeps its kernel
    out = tmp_path / "paper"
    _signal_at_pass(monkeypatch, 5, signal.SIGINT)
    assert main(["paper", "--out", str(out), "--accuracy", "shapely", "--checkpoint-every", "1000"] + SMALL) == 130
    assert ckpt.load(out / "checkpoint.json")["options"]["accuracy"] == {"mode": "shapely"}
    monkeypatch.undo()
    assert main(["paper", "--out", str(out), "--resume", "--quiet", "--accuracy", "rational"]) == 2  # not an option of a resume
    assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 0
    for name in DATA:
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    got, want = _summary(out), _summary(reference)
    kernel = got.pop("kernel")
    assert kernel["mode"] == "shapely" and want.pop("kernel") == {"mode": "exact", "setting": {}}
    assert got == want
    assert "accuracy mode shapely" in (out / "report.md").read_text()
    # the checkpoint carried the kernel's counts: the resumed run counts the falls of the whole run; its
    # contact decisions are work, like c_computed (the coordination cache is rebuilt once after a resume)
    full = tmp_path / "full"
    assert main(["paper", "--out", str(full), "--accuracy", "shapely"] + SMALL) == 0
    whole = json.loads((full / "summary.json").read_text())["kernel"]
    assert kernel["decisions"]["sweep"] == whole["decisions"]["sweep"] > 0
    assert kernel["decisions"]["contact"] >= whole["decisions"]["contact"] > 0
    assert kernel["fallbacks"] == whole["fallbacks"]


def test_sigterm_before_the_compression_stops_at_once_and_resume_skips_finished_stages(reference, tmp_path, monkeypatch):
    import triclast.paper.implicit_voids as implicit_voids
    from triclast.reporters import LayerProfile

    out = tmp_path / "paper"
    real = implicit_voids.stage
    monkeypatch.setattr(implicit_voids, "stage", lambda *a, **k: os.kill(os.getpid(), signal.SIGTERM))
    # --serial: the stages finish in their written order (a second process may still be on figure 4's study)
    assert main(["paper", "--out", str(out), "--serial"] + SMALL) == 130
    assert json.loads((out / "run.json").read_text())["status"] == "interrupted"
    assert set(ckpt.load(out / "checkpoint.json")["stages"]) == {"init", "fig4"}
    calls = []
    monkeypatch.setattr(implicit_voids, "stage", lambda *a, **k: calls.append(1) or real(*a, **k))
    monkeypatch.setattr(LayerProfile, "on_iteration", lambda *a: pytest.fail("a finished stage ran again"))
    assert main(["paper", "--out", str(out), "--resume", "--quiet", "--serial"]) == 0
    assert calls == [1]
    _same_as(reference, out)


def test_periodic_checkpoints_are_written_between_passes(tmp_path, monkeypatch):
    seen = []
    original = ckpt.save

    def save(path, sim, **kw):
        seen.append(sim.effect("fracture").passes)
        return original(path, sim, **kw)

    monkeypatch.setattr(ckpt, "save", save)
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out), "--no-fig4", "--checkpoint-every", "0"] + SMALL) == 0
    passes = json.loads((out / "summary.json").read_text())["final"]["passes"]
    # after init, after the implicit model, then after every pass
    assert seen == [0, 0] + list(range(1, passes + 1))
    assert not (out / "checkpoint.json").exists()


def test_real_ctrl_c_on_a_child_process_then_resume(reference, tmp_path):
    out = tmp_path / "paper"
    cmd = [sys.executable, "-m", "triclast", "paper", "--out", str(out), "--checkpoint-every", "0"] + SMALL
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1] / "src"))
    child = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and child.poll() is None:
        try:
            passes = json.loads((out / "checkpoint.json").read_text())["fracture"]["ramp"]["passes"]
        except (OSError, ValueError, KeyError, TypeError):
            passes = 0
        if passes >= 3:
            child.send_signal(signal.SIGINT)
            break
        time.sleep(0.005)
    _, err = child.communicate(timeout=120)
    if child.returncode == 0:
        pytest.skip("the child finished before the signal arrived")
    assert child.returncode == 130, err
    assert "interrupted" in err and "--resume" in err and "Traceback" not in err
    assert json.loads((out / "run.json").read_text())["status"] == "interrupted"
    assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 0
    _same_as(reference, out)


def test_resume_refuses_what_it_cannot_continue(reference, tmp_path, capsys):
    assert main(["paper", "--out", str(reference), "--resume"]) == 2
    assert "complete: nothing to resume" in capsys.readouterr().err
    assert main(["paper", "--out", str(tmp_path / "nothing"), "--resume"]) == 2
    assert "no run to resume" in capsys.readouterr().err
    assert main(["paper", "--out", str(tmp_path), "--resume", "--nx", "5"]) == 2
    assert "drop --nx" in capsys.readouterr().err
    assert main(["paper", "--out", str(tmp_path), "--checkpoint-every", "-1"]) == 2
    assert "--checkpoint-every" in capsys.readouterr().err
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "run.json").write_text(json.dumps({"status": "interrupted", "command": "paper", "argv": []}))
    assert main(["paper", "--out", str(bad), "--resume"]) == 2
    assert "holds no checkpoint.json" in capsys.readouterr().err
    (bad / "checkpoint.json").write_text('{"format": "triclast-checkpoint", "version": 7}')
    assert main(["paper", "--out", str(bad), "--resume"]) == 2
    assert "checkpoint version 7 is not supported" in capsys.readouterr().err
    (bad / "checkpoint.json").write_text('{"format": "triclast-checkpoint", "ver')
    assert main(["paper", "--out", str(bad), "--resume"]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_checkpoint_round_trip_continues_the_compression_exactly(tmp_path):
    scene = Scene.from_dict({"sample": {"nx": 4, "ny": 4}, "run": {"iterations": 40}, "effects": {"fracture": True},
                             "fracture": {"m": 3, "a": 3, "max_triangles": 120}})
    whole = scene.build_simulation()
    whole.initialise(40)
    whole.compress()
    part = scene.build_simulation()
    part.initialise(40)
    part.compress(passes=5)
    ckpt.save(tmp_path / "c.json", part, command="test", scene=scene)
    back = ckpt.resume_simulation(ckpt.load(tmp_path / "c.json"), scene)
    back.compress()
    fw, fb = whole.effect("fracture"), back.effect("fracture")
    from triclast.io import state_hash

    assert state_hash(back.state) == state_hash(whole.state)
    assert fb.curve == fw.curve and fb.history == fw.history and fb.stress == fw.stress
    assert back.stream.drawn == whole.stream.drawn and back.stream.initial_state == whole.stream.initial_state


def test_sigterm_marks_an_init_folder_interrupted(tmp_path):
    out = tmp_path / "init"
    cmd = [sys.executable, "-m", "triclast", "init", "--iterations", "100000", "--nx", "20", "--ny", "20",
           "--out", str(out), "--quiet"]
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1] / "src"))
    child = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (out / "run.json").exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.3)
    child.send_signal(signal.SIGTERM)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 130, err
    assert json.loads((out / "run.json").read_text())["status"] == "interrupted"
    assert "Traceback" not in err
    # stopped between two iterations: the saved state is whole (it loads with full validation, and rests)
    from triclast.invariants import check_state
    from triclast.io import load_state

    state = load_state(out / "state.json")
    assert not state.unstable
    check_state(state, resting=True)
