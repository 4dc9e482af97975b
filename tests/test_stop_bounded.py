"""A stop costs the same whatever the run's length (issue 27, hang 2): checkpoints do not grow with the run's history.

``triclast init`` writes its layer profile and its tape as journals while it
runs (:class:`triclast.checkpoint.Journal`); a stop by SIGTERM writes the
state, links layers.csv (tape.csv) to the journal and writes a checkpoint
that names how far each journal goes.  So the checkpoint of a run stopped
after 300 iterations is as small as one after 10, the run's memory lets go
of what it wrote, and a resume cuts off whatever was written after the
checkpoint and verifies the rest.  (How long a stop takes is measured by
bench/sigterm_stop.py and given in docs/cli.md, not timed here.)
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import triclast
from triclast import checkpoint as ckpt
from triclast.cli import main
from triclast.errors import StateFormatError
from triclast.interrupts import Interrupts

SRC = str(Path(triclast.__file__).resolve().parents[1])
ARGS = ["--nx", "4", "--ny", "4", "--iterations", "400", "--seed", "3", "--tape", "--no-pictures", "--quiet"]


def _stop_at(monkeypatch, n):
    original = ckpt.StopWhenAsked.on_iteration

    def on_iteration(self, sim):
        if sim.iteration == n:
            os.kill(os.getpid(), signal.SIGTERM)
        return original(self, sim)

    monkeypatch.setattr(ckpt.StopWhenAsked, "on_iteration", on_iteration)


def _stopped(tmp_path, monkeypatch, n):
    out = tmp_path / f"stop{n}"
    with monkeypatch.context() as mp:
        _stop_at(mp, n)
        assert main(["init", *ARGS, "--out", str(out)]) == 130
    return out


def test_the_checkpoint_does_not_grow_with_the_iterations(tmp_path, monkeypatch):
    early, late = _stopped(tmp_path, monkeypatch, 10), _stopped(tmp_path, monkeypatch, 300)
    a, b = (json.loads((d / ckpt.FILE).read_text()) for d in (early, late))
    assert set(a["stages"]) == {"journals", "seconds"} and set(a["stages"]["journals"]) == {"layers.csv", "tape.csv"}
    # the state differs by a few triangles; 290 more rows of profile and hundreds of draws are not in it
    grown = (late / ckpt.FILE).stat().st_size - (early / ckpt.FILE).stat().st_size
    rows = len((late / "layers.csv").read_text()) - len((early / "layers.csv").read_text())
    assert grown < rows / 20, (grown, rows)
    # what the stop left: the profile and tape through the stop's iteration, as whole files
    assert len((late / "layers.csv").read_text().splitlines()) == 1 + 301
    assert b["stages"]["journals"]["layers.csv"]["bytes"] == (late / "layers.csv").stat().st_size


def test_a_stopped_run_resumes_to_the_uninterrupted_files(tmp_path, monkeypatch):
    ref = tmp_path / "ref"
    assert main(["init", *ARGS, "--out", str(ref)]) == 0
    out = _stopped(tmp_path, monkeypatch, 150)
    snapshot = (out / "layers.csv").read_bytes()
    with monkeypatch.context() as mp:  # stopped again after the resume: the first stop's files stay as they were
        _stop_at(mp, 250)
        assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 130
    assert (out / "layers.csv").read_bytes() != snapshot  # the second stop's profile, through iteration 250
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0
    for name in ("state.json", "layers.csv", "tape.csv"):
        assert (out / name).read_bytes() == (ref / name).read_bytes(), name
    assert not any(p.name.endswith(".part") for p in out.iterdir())
    assert not any(f.endswith(".part") for f in json.loads((out / "run.json").read_text())["files"])


def test_a_hard_stop_after_a_resume_leaves_the_first_stops_files_whole(tmp_path, monkeypatch):
    out = _stopped(tmp_path, monkeypatch, 100)
    layers, state = (out / "layers.csv").read_bytes(), (out / "state.json").read_bytes()
    original = ckpt.StopWhenAsked.on_iteration

    def hard(self, sim):
        if sim.iteration == 180:
            raise KeyboardInterrupt  # a second signal: inside the run, no checkpoint
        return original(self, sim)

    with monkeypatch.context() as mp:
        mp.setattr(ckpt.StopWhenAsked, "on_iteration", hard)
        assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 130
    # the journal went on to iteration 180, but layers.csv is still the one that goes with state.json
    assert (out / "layers.csv").read_bytes() == layers and (out / "state.json").read_bytes() == state
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0


@pytest.mark.parametrize("edit", ["append", "truncate", "change"])
def test_a_journal_that_is_not_what_the_checkpoint_recorded_is_refused(tmp_path, monkeypatch, capsys, edit):
    out = _stopped(tmp_path, monkeypatch, 50)
    part = out / "layers.csv.part"
    text = part.read_bytes()
    (out / "layers.csv").unlink()  # (a link to the journal: edited through either name)
    if edit == "append":
        part.write_bytes(text + b"999,1,0.5\n")  # written after the checkpoint: cut off, not refused
        assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 0
        return
    part.write_bytes(text[:-10] if edit == "truncate" else text.replace(b"0.", b"1.", 1))
    assert main(["init", "--out", str(out), "--resume", "--quiet"]) == 2
    assert "does not hold what the checkpoint recorded" in capsys.readouterr().err


def test_journal_reopen_checks_and_cuts_back(tmp_path):
    j = ckpt.Journal.create(tmp_path / "j.part", "head\n")
    j.write("a\n")
    at = j.position()
    j.write("b\n")
    j.close()
    with pytest.raises(StateFormatError, match="does not hold what the checkpoint recorded"):
        ckpt.Journal.reopen(tmp_path / "j.part", {"bytes": at["bytes"], "sha256": "0" * 64})
    j = ckpt.Journal.reopen(tmp_path / "j.part", at)
    assert (tmp_path / "j.part").read_text() == "head\na\n"
    j.write("c\n")
    assert j.finish(tmp_path / "j.txt").read_text() == "head\na\nc\n" and not (tmp_path / "j.part").exists()


def test_the_run_lets_go_of_what_it_wrote(tmp_path):
    # the profile's rows and the tape's draws are written, then dropped: memory bounded as the checkpoint is
    from triclast.commands.init_run import Journals
    from triclast.reporters import LayerProfile
    from triclast.runfolder import RunFolder
    from triclast.scene import Scene

    prof = LayerProfile(4)
    sim = Scene(nx=3, ny=3, iterations=30).build_simulation(reporters=[prof], tape=True)
    with RunFolder(tmp_path / "r", command="example", argv=[]) as folder:
        journals = Journals(folder, prof, sim.stream)
        sim.reporters.append(journals)
        sim.initialise(30)
        assert prof.rows == [] and sim.stream.tape == []
        journals.finish()
    assert len((tmp_path / "r" / "layers.csv").read_text().splitlines()) == 1 + 31


def test_sigterm_to_a_long_init_stops_and_resumes(tmp_path):
    out = tmp_path / "o"
    p = subprocess.Popen([sys.executable, "-m", "triclast", "init", "--iterations", str(10**9), "--out", str(out), "--quiet",
                          "--no-pictures", "--tape"], env=dict(os.environ, PYTHONPATH=SRC), stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (out / "layers.csv.part").exists():
            time.sleep(0.05)
        time.sleep(2)
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130 and "Traceback" not in err, err
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted" and (out / ckpt.FILE).exists()
    done = run["iterations_done"]
    assert len((out / "layers.csv").read_text().splitlines()) == 1 + done + 1
    cp = ckpt.load(out / ckpt.FILE)
    assert cp["iteration"] == done and cp["stages"]["journals"]["tape.csv"]["bytes"] == (out / "tape.csv").stat().st_size


def test_a_signal_that_lands_in_a_finalizer_still_stops_the_run():
    # a handler runs between any two bytecodes of the main thread, the garbage collector's weakref callbacks
    # and __del__ methods included, where Python prints its KeyboardInterrupt as "Exception ignored" and
    # drops it: the run then went on to the end (seen with SIGTERM to a paper --seeds --jobs 2's process group)
    import weakref

    class Held:
        pass

    def callback(ref):
        os.kill(os.getpid(), signal.SIGTERM)  # the handler runs here, inside the callback

    seen: list[object] = []
    hook = sys.unraisablehook
    sys.unraisablehook = seen.append
    try:
        with pytest.raises(KeyboardInterrupt, match="SIGTERM"):
            with Interrupts():
                held = Held()
                ref = weakref.ref(held, callback)
                del held  # the callback runs
                end = time.monotonic() + 10
                while time.monotonic() < end:  # the run going on: the stop lands within it
                    pass
                pytest.fail(f"the stop was dropped ({ref})")
    finally:
        sys.unraisablehook = hook
    assert seen == []  # nothing printed as "Exception ignored"
