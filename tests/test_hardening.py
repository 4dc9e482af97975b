"""Regression tests of issue 13: every hostile input or condition ends cleanly, nothing a user wrote is lost.

One test per root cause; tests/test_hostile_corpus.py drives the whole
corpus of bad inputs through the same code.
"""

import json
import os
import signal
import socket
import time
import warnings
from fractions import Fraction
from pathlib import Path

import pytest

import triclast
from triclast import checkpoint as ckpt
from triclast import golden
from triclast.cli import main
from triclast.errors import OutputError, RunawayError, SceneError, StateFormatError
from triclast.interrupts import Interrupts
from triclast.io import UMASK, write_atomic
from triclast.runfolder import RunFolder, owned_entries, read_status
from triclast.scene import Scene

SMALL = ["--nx", "3", "--ny", "3", "--iterations", "4", "--quiet"]


# ------------------------------------------------- one writer of output folders
def test_force_refuses_a_folder_holding_a_users_files_and_leaves_it_whole(tmp_path, capsys):
    d = tmp_path / "d"
    d.mkdir()
    (d / "thesis.tex").write_text("x")
    (d / ".git").mkdir()
    for cmd in (["init"], ["paper", "--no-fig4", "--passes", "1"]):
        assert main(cmd + SMALL + ["--out", str(d), "--force"]) == 2
        assert "holds files triclast did not write (.git, thesis.tex)" in capsys.readouterr().err
    assert golden.generate is not None
    with pytest.raises(SceneError, match="did not write"):
        golden.generate(Scene(nx=3, ny=3, iterations=2, fracture=False), d, force=True)
    assert sorted(p.name for p in d.iterdir()) == [".git", "thesis.tex"] and (d / "thesis.tex").read_text() == "x"


def test_force_never_takes_an_empty_path_for_the_current_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "keep.txt").write_text("mine")
    for cmd in (["init"] + SMALL, ["golden", "slide-hypotenuse", "--quiet"]):
        assert main(cmd + ["--out", "", "--force"]) == 2
        assert "--out is empty" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["keep.txt"]


def test_force_replaces_exactly_what_an_earlier_run_wrote(tmp_path):
    out = tmp_path / "o"
    assert main(["init", "--svg"] + SMALL + ["--out", str(out)]) == 0
    svg = {p.name for p in out.glob("*.svg")}
    assert svg
    owned, foreign = owned_entries(out)
    assert not foreign and set(owned) == {p.name for p in out.iterdir()}
    assert main(["init"] + SMALL + ["--out", str(out), "--force"]) == 0
    assert not any(out.glob("*.svg"))  # the old run's files went, the new run's are there
    assert read_status(out) == "complete"
    (out / "notes.md").write_text("my notes on this run")
    assert main(["init"] + SMALL + ["--out", str(out), "--force"]) == 2
    assert (out / "notes.md").read_text() == "my notes on this run"


@pytest.mark.parametrize("entries, owned", [
    ([".run.json.f40c8c9c0c93.tmp"], True),                                  # stopped while it wrote its first run.json
    ([".run.json.f40c8c9c0c93.tmp", ".state.json.0123456789ab.tmp"], True),  # and one file more
    ([".golden.json.f40c8c9c0c93.tmp"], True),
    ([".notes.0123456789ab.tmp"], False),     # a name like triclast's, but no manifest being written: not claimed
    ([".run.json.f40c8c9c0c93.tmp", "mine.txt"], False),  # the user's file is never claimed
])
def test_force_claims_the_temporary_files_of_a_run_stopped_before_its_first_run_json(tmp_path, entries, owned):
    # found by CI: an ensemble stopped by SIGTERM left a task folder holding only `.run.json.<12 hex>.tmp` (its
    # worker ended while writing the task's first run.json), and the rerun refused the folder as "holding files
    # triclast did not write".  Before any manifest exists, the manifest's own temporary file says triclast began it
    from triclast.runfolder import clear_output

    out = tmp_path / "task"
    out.mkdir()
    for name in entries:
        (out / name).write_text("x")
    if owned:
        assert sorted(clear_output(out, force=True)) == sorted(entries)
    else:
        with pytest.raises(SceneError, match="did not write"):
            clear_output(out, force=True)
        assert sorted(p.name for p in out.iterdir()) == sorted(entries)


def test_force_replaces_a_golden_set_and_its_snapshots(tmp_path):
    sc = Scene(nx=3, ny=3, iterations=4, fracture=False)
    golden.generate(sc, tmp_path / "g")
    golden.generate(sc.replace(seed=3), tmp_path / "g", force=True)
    assert json.loads((tmp_path / "g" / "golden.json").read_text())["seed"] == 3
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary folder left


def test_a_file_is_listed_in_run_json_before_it_is_written(tmp_path):
    with RunFolder(tmp_path / "o", command="t", argv=[]) as folder:
        path = folder.file("big.csv")
        listed = json.loads((tmp_path / "o" / "run.json").read_text())
        assert listed["files"] == ["big.csv"] and listed["status"] == "running" and not path.exists()
        assert listed["pid"] == os.getpid() and listed["host"] == socket.gethostname()


def test_read_status_reports_a_dead_process_as_died(tmp_path):
    (tmp_path / "run.json").write_text(json.dumps({"status": "running", "pid": 2**22 + 7, "host": socket.gethostname()}))
    assert read_status(tmp_path) == "died"
    (tmp_path / "run.json").write_text(json.dumps({"status": "running", "pid": os.getpid(), "host": socket.gethostname()}))
    assert read_status(tmp_path) == "running"
    (tmp_path / "run.json").write_text(json.dumps({"status": "running", "pid": 1, "host": "another-machine"}))
    assert read_status(tmp_path) == "running"  # another host's process cannot be asked


# ------------------------------------------------------------------ OS errors
@pytest.mark.parametrize("where", ["afile/sub/x.json", "n" * 300, "/proc/version/x.json", "/proc/triclast.json"])
def test_every_os_error_writing_output_is_one_line_naming_the_path(tmp_path, where):
    (tmp_path / "afile").write_text("a file")
    path = tmp_path / where if not where.startswith("/") else where
    with pytest.raises(OutputError) as info:
        write_atomic(path, "x")
    msg = str(info.value)
    assert msg.startswith("cannot ") and "\n" not in msg
    assert any(str(p) in msg for p in (path, *Path(path).parents) if str(p) not in ("/", "."))


def test_output_files_get_the_users_umask_not_0600(tmp_path):
    write_atomic(tmp_path / "a.txt", "x")
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o666 & ~UMASK
    if UMASK == 0o022:
        assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o644


def test_golden_suite_into_a_file_is_one_line(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    assert main(["golden", "--suite", str(tmp_path / "f"), "--quiet"]) == 2
    assert "is not a folder" in capsys.readouterr().err
    assert main(["check", str(tmp_path / "f"), str(tmp_path / "f"), "--out", str(tmp_path / "f")]) == 2


# -------------------------------------------------- tracebacks of legal options
@pytest.mark.parametrize("stop", [["--passes", "0"], ["--max-triangles", "1"]])
def test_paper_that_never_reaches_a_stress_writes_its_report(tmp_path, stop):
    out = tmp_path / "p"
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert main(["paper", "--no-fig4", "--nx", "4", "--ny", "4", "--iterations", "50", *stop, "--out", str(out),
                     "--quiet"]) == 0
    # a figure with nothing to label draws no empty legend (matplotlib warned of one)
    assert not [w for w in seen if "legend" in str(w.message)], [str(w.message) for w in seen]
    assert "not reached (no pass ran)" in (out / "report.md").read_text() or stop[0] == "--max-triangles"
    assert read_status(out) == "complete"


def test_a_weibull_modulus_so_small_that_the_first_stress_is_zero_is_refused():
    from triclast.effects.weibull import decide
    from triclast.implicit import ImplicitModel
    from triclast.rng import Stream

    with pytest.raises(SceneError, match=r"fracture\.m"):
        Scene(m=1e-300)
    with pytest.raises(SceneError, match="first pass's stress"):
        decide(Stream(0), [(0, 0, 3), (1, 0, 3)], None, 1e-300, 3.0)
    model = ImplicitModel(4, 4, m=1e-300, a=3, K=0.1, e0=1.0)
    with pytest.raises(SceneError, match="first pass's stress"):
        model.run(passes=2)


def test_a_fragment_of_leg_2_to_the_minus_3000_is_drawn_as_a_dot(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    e = Fraction(1, 2**3000)
    st = triclast.hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((2 + e, 0), (2 + e, e), (2, 0))])
    ax = plot.draw_sample(st)
    assert "1 triangle too small for float64 here" in ax.get_legend().get_texts()[0].get_text()
    plot.save(ax, tmp_path / "tiny.png")
    assert (tmp_path / "tiny.png").stat().st_size > 0
    svg = st._repr_svg_()
    assert "<svg" in svg


# ------------------------------------------------------- hangs and signals
def test_sizes_beyond_the_machine_are_refused_up_front_and_a_flag_lifts_the_limit(tmp_path, capsys):
    t0 = time.perf_counter()
    assert main(["init", "--nx", "99999999999999999999", "--out", str(tmp_path / "o")]) == 2
    assert "--no-size-limit" in capsys.readouterr().err and time.perf_counter() - t0 < 30  # refused before any work, not after hours
    assert not (tmp_path / "o").exists()
    from argparse import Namespace

    from triclast.commands.common import check_size

    big = Scene(nx=40, ny=700)  # 56000 triangles
    with pytest.raises(SceneError, match="more than the 50000"):
        check_size(big, Namespace(no_size_limit=False))
    check_size(big, Namespace(no_size_limit=True))  # the flag lifts it
    from triclast.cli import build_parser

    args = build_parser()[0].parse_args(["init", "--nx", "40", "--ny", "700", "--no-size-limit", "--out", "x"])
    assert args.no_size_limit


def test_dask_local_cluster_of_zero_workers_is_refused():
    from triclast.ensemble import make_executor

    with pytest.raises(SceneError, match="N >= 1"):
        make_executor(scheduler="local:0")


def test_a_kernel_that_lets_triangles_pass_through_each_other_stops_with_an_error():
    from triclast.kernel.modes import make_kernel

    sim = Scene(nx=4, ny=4, iterations=5, fracture=False).build_simulation(kernel=make_kernel("float-eps", eps=1e300))
    with pytest.raises(RunawayError, match="replenishment added"):
        sim.initialise(5)


def test_a_second_signal_stops_a_deferred_run_at_once():
    with Interrupts() as stops, stops.deferred():
        signal.raise_signal(signal.SIGTERM)
        assert stops.requested == "SIGTERM"
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGTERM)


def test_a_deferred_stop_that_the_run_never_reaches_fires_after_the_grace_period():
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        with Interrupts(grace=0.2) as stops, stops.deferred():
            signal.raise_signal(signal.SIGTERM)
            while time.monotonic() - t0 < 10:  # an iteration that never ends
                sum(range(1000))
    assert time.monotonic() - t0 < 5


def test_interrupt_without_a_folder_does_not_claim_one(monkeypatch, capsys):
    import triclast.commands.golden as cmd

    def stop(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cmd, "run", stop)
    assert main(["golden", "--list"]) == 130
    err = capsys.readouterr().err
    assert "marked 'interrupted'" not in err and "nothing was left half-written" in err


# --------------------------------------------------------------- checkpoints
def _checkpoint(tmp_path):
    scene = Scene(nx=3, ny=3, iterations=10, m=3.0, a=3.0, max_triangles=60)
    sim = scene.build_simulation()
    sim.initialise(10)
    sim.compress(passes=4)
    path = tmp_path / "checkpoint.json"
    ckpt.save(path, sim, command="paper", scene=scene)
    return path, scene


@pytest.mark.parametrize("edit", ["curve", "scene", "stage", "iteration"])
def test_any_edit_of_a_checkpoint_is_refused(tmp_path, edit):
    path, scene = _checkpoint(tmp_path)
    d = json.loads(path.read_text())
    assert ckpt.load(path)["sha256"] == d["sha256"]
    if edit == "curve":
        d["fracture"]["history"].pop()
    elif edit == "scene":
        d["scene"]["fracture"]["m"] = 4.0
    elif edit == "stage":
        d["stages"]["init"] = {"triangles": 1}
    else:
        d["iteration"] += 1
    path.write_text(json.dumps(d))
    with pytest.raises(StateFormatError, match="do not match its sha256"):
        ckpt.load(path)


def test_resume_refuses_a_checkpoint_of_another_scene_even_with_a_fresh_hash(tmp_path, capsys):
    out = tmp_path / "p"
    with RunFolder(out, command="paper", argv=[]) as folder:
        (folder.path / "scene.json").write_text(json.dumps(Scene(nx=4).to_dict()))
    run = json.loads((out / "run.json").read_text())
    run["status"] = "interrupted"
    (out / "run.json").write_text(json.dumps(run))
    path, scene = _checkpoint(tmp_path)
    (out / "checkpoint.json").write_text(path.read_text())
    assert main(["paper", "--out", str(out), "--resume"]) == 2
    assert "not the run folder's scene.json" in capsys.readouterr().err


# ------------------------------------------------------------ options checked
@pytest.mark.parametrize("argv,needle", [
    (["init", "--accuracy", "exact", "--eps", "0.5"], "--eps sets the tolerance"),
    (["init", "--accuracy", "exact", "--step", "1/3"], "--step sets the step"),
    (["paper", "--snapshots=-2,999", "--passes", "5"], "--snapshots must be pass numbers >= 1"),
    (["paper", "--snapshots=999", "--passes", "5"], "after the last pass"),
    (["paper", "--e0", "-3"], "--e0 must be a finite void ratio >= 0"),
    (["paper", "--K", "nan"], "--K must be a finite number"),
    (["golden", "slide-hypotenuse", "--snapshot", "i99999"], "the run has"),
    (["golden", "slide-hypotenuse", "--seed", "1", "--seeds", "0:2"], "not both"),
])
def test_options_are_checked_before_any_folder_or_work(tmp_path, capsys, argv, needle):
    out = tmp_path / "o"
    assert main(argv + ["--out", str(out)]) == 2
    assert needle in capsys.readouterr().err
    assert not out.exists()


# --------------------------------------------------------------- the API
def test_new_simulation_without_a_sample_uses_its_seed():
    from triclast.rng import Stream

    sim = triclast.new_simulation(seed=12345)
    assert sim.stream.initial_state == Stream(12345).initial_state != Stream(0).initial_state


def test_a_replayed_stream_that_runs_out_is_a_scene_error():
    sim = triclast.new_simulation(triclast.solid(3, 3), draws=[0.5], effects=["removal", "falling"])
    with pytest.raises(SceneError, match="ran out"):
        triclast.iterate(sim, 5)


def test_a_run_without_fracture_keeps_no_change_set():
    """state.changed grew without bound in runs without fracture; nothing asks for it there."""
    sim = Scene(nx=4, ny=4, iterations=30, fracture=False).build_simulation()
    sim.initialise(30)
    assert sim.state.changed is None
    sim = Scene(nx=4, ny=4, iterations=5, m=3.0, a=3.0, passes=2).build_simulation()
    sim.initialise(5)
    sim.compress()
    assert sim.state.changed is not None and len(sim.state.changed) <= len(sim.state) + sim.state.next_id


def test_an_immutable_folder_is_one_line(tmp_path, capsys):
    import shutil
    import subprocess

    locked = tmp_path / "locked"
    locked.mkdir()
    if shutil.which("chattr") is None or subprocess.run(["chattr", "+i", str(locked)], capture_output=True).returncode:
        pytest.skip("chattr +i is not available here")
    try:
        for argv in (["init"] + SMALL, ["golden", "slide-hypotenuse", "--quiet"]):
            assert main(argv + ["--out", str(locked / "x")]) == 2
            err = capsys.readouterr().err
            assert err.startswith("triclast: error: cannot ") and "Operation not permitted" in err and "\n" not in err.strip()
    finally:
        subprocess.run(["chattr", "-i", str(locked)])
    assert not any(locked.iterdir())
