"""``triclast init --resume``: an interrupted initialisation, continued, writes the files of one never interrupted.

Ctrl-C (SIGINT) or SIGTERM stops ``triclast init`` at the end of the
iteration under way (R12 iterations are the unit: a state caught inside one
is no sample of the model); it then writes state.json, layers.csv and a
checkpoint, and ``--resume`` goes on from it with the same draws (R14).
"""

import json
import os
import signal

import pytest

from triclast import checkpoint as ckpt
from triclast.cli import main

SMALL = ["--nx", "4", "--ny", "4", "--iterations", "50", "--seed", "5"]
SAME = ["scene.json", "state.json", "layers.csv"]


def _summary(folder):
    s = json.loads((folder / "summary.json").read_text())
    s.pop("seconds")
    return s


def _signal_at(monkeypatch, iterations, sig=signal.SIGINT):
    """Send *sig* to this process at the end of each iteration in *iterations* (before the stop check)."""
    original = ckpt.StopWhenAsked.on_iteration
    todo = list(iterations)

    def on_iteration(self, sim):
        if todo and sim.iteration == todo[0]:
            todo.pop(0)
            os.kill(os.getpid(), sig)
        return original(self, sim)

    monkeypatch.setattr(ckpt.StopWhenAsked, "on_iteration", on_iteration)


def _same_files(ref, out, names):
    for name in names:
        assert (out / name).read_bytes() == (ref / name).read_bytes(), name
    assert _summary(out) == _summary(ref)
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete" and not (out / ckpt.FILE).exists()
    assert set(run["files"]) == set(json.loads((ref / "run.json").read_text())["files"])
    return run


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_R12_init_stopped_by_a_signal_and_resumed_writes_the_uninterrupted_files(tmp_path, monkeypatch, capsys, sig):
    ref, out = tmp_path / "ref", tmp_path / "out"
    extra = ["--tape", "--no-pictures", "--quiet"]
    assert main(["init", *SMALL, *extra, "--out", str(ref)]) == 0
    _signal_at(monkeypatch, [17], sig)
    assert main(["init", *SMALL, *extra, "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert f"triclast init --out {out} --resume" in err
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted" and run["iterations_done"] == 17 and "--resume" in run["error"]
    assert (out / ckpt.FILE).exists() and not (out / "summary.json").exists()
    monkeypatch.undo()
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0
    run = _same_files(ref, out, SAME + ["tape.csv"])
    assert run["resumed"] == 1 and run["argv"][:3] == ["init", *SMALL[:2]] and run["iterations_done"] == 50


def test_R12_init_stopped_twice_resumed_twice_with_its_pictures(tmp_path, monkeypatch):
    ref, out = tmp_path / "ref", tmp_path / "out"
    assert main(["init", *SMALL, "--quiet", "--out", str(ref)]) == 0
    _signal_at(monkeypatch, [3])
    assert main(["init", *SMALL, "--quiet", "--out", str(out)]) == 130
    monkeypatch.undo()
    _signal_at(monkeypatch, [31])  # the second stop, in the resumed run
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 130
    assert json.loads((out / "run.json").read_text())["iterations_done"] == 31
    monkeypatch.undo()
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0
    run = _same_files(ref, out, SAME + ["fig01_solid_array.png", "fig02_loose_sample.png"])
    assert run["resumed"] == 2


def test_R12_init_resumed_in_the_shapely_kernel_matches_the_uninterrupted_shapely_run(tmp_path, monkeypatch):
    ref, out = tmp_path / "ref", tmp_path / "out"
    extra = ["--accuracy", "shapely", "--no-pictures", "--quiet"]
    assert main(["init", *SMALL, *extra, "--out", str(ref)]) == 0
    _signal_at(monkeypatch, [22])
    assert main(["init", *SMALL, *extra, "--out", str(out)]) == 130
    monkeypatch.undo()
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0
    _same_files(ref, out, SAME)
    assert _summary(out)["accuracy"] == "shapely"


def test_resume_refuses_new_options_a_complete_run_and_a_run_without_checkpoint(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    _signal_at(monkeypatch, [5])
    assert main(["init", *SMALL, "--no-pictures", "--quiet", "--out", str(out)]) == 130
    monkeypatch.undo()
    capsys.readouterr()
    for extra, flag in ((["--seed", "6"], "--seed"), (["--iterations", "80"], "--iterations"), (["--force"], "--force"),
                        (["--accuracy", "rational"], "--accuracy")):
        assert main(["init", "--out", str(out), "--resume", *extra]) == 2
        assert f"drop {flag}" in capsys.readouterr().err
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 2
    assert "is complete: nothing to resume" in capsys.readouterr().err
    # stopped inside an iteration (a second signal, or an iteration that does not end): no checkpoint to go on from
    from triclast.simulation import Simulation

    real = Simulation.initialise

    def hard_stop(self, n, progress=None):
        real(self, 3)
        raise KeyboardInterrupt

    monkeypatch.setattr(Simulation, "initialise", hard_stop)
    other = tmp_path / "other"
    assert main(["init", *SMALL, "--quiet", "--out", str(other)]) == 130
    monkeypatch.undo()
    capsys.readouterr()
    assert main(["init", "--out", str(other), "--resume"]) == 2
    assert f"holds no {ckpt.FILE}" in capsys.readouterr().err


def test_resume_refuses_an_altered_checkpoint_and_another_commands_folder(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    _signal_at(monkeypatch, [5])
    assert main(["init", *SMALL, "--no-pictures", "--quiet", "--out", str(out)]) == 130
    monkeypatch.undo()
    cp = out / ckpt.FILE
    body = json.loads(cp.read_text())
    body["iteration"] = 4
    cp.write_text(json.dumps(body))
    capsys.readouterr()
    assert main(["init", "--out", str(out), "--resume"]) == 2
    assert "do not match its sha256" in capsys.readouterr().err
    paper = tmp_path / "paper"
    assert main(["paper", "--nx", "3", "--ny", "3", "--iterations", "5", "--passes", "2", "--no-fig4",
                 "--quiet", "--out", str(paper)]) == 0
    capsys.readouterr()
    assert main(["init", "--out", str(paper), "--resume"]) == 2
    assert "holds a 'paper' run, not a 'init' run" in capsys.readouterr().err


def test_kernel_counts_add_up_across_a_resume_and_malformed_ones_are_refused():
    from triclast.kernel.shapely_kernel import ShapelyKernel

    k = ShapelyKernel()
    k.decisions["sweep"] += 2
    k.add_counts({"mode": "shapely", "decisions": {"sweep": 3, "contact": 1}, "fallbacks": {"sweep-bits": 1}})
    assert k.counts() == {"decisions": {"contact": 1, "sweep": 5}, "fallbacks": {"sweep-bits": 1}}
    for bad in ({"decisions": [1]}, {"fallbacks": {"x": "1"}}, {"decisions": {"x": True}}):
        with pytest.raises(ValueError):
            k.add_counts(bad)
