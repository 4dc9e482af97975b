"""One writer for every output (triclast.runfolder): nothing a user wrote is lost, whatever the command.

Each test is one of issue 27's data-loss cases (numbered as there), or one
rule of the writer: refuse what triclast did not write, never follow a
symbolic link out of the folder, write atomically (VTK too), check
everything before deleting anything, claim only triclast's own temporary
names, refuse special files (never replace a device, never block on a
FIFO), lock a folder while a run writes it, and keep no file of an earlier
run in a series.
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

import triclast
from triclast import golden, io
from triclast.cli import main
from triclast.errors import OutputError, SceneError, StateFormatError
from triclast.paths import is_temp_name, temp_name
from triclast.runfolder import FileSeries, FolderLock, RunFolder
from triclast.scene import Scene
from triclast.state import State

SRC = str(Path(triclast.__file__).resolve().parents[1])


@pytest.fixture(scope="module")
def gold(tmp_path_factory):
    out = tmp_path_factory.mktemp("gold") / "g"
    golden.generate(Scene(nx=3, ny=3, iterations=4, seed=1, passes=2, m=3.0, a=3.0), out)
    return out


def _err(capsys):
    err = capsys.readouterr().err
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith("triclast: error: ") and "Traceback" not in err, err
    return lines[0]


def _state():
    st = State(2, 1)
    st.add((1, 0, 1, 1, 0, 0))
    return st


# ------------------------------------------------------------ export vtk (data loss 1, 2, 3, 8)
def needs_vtk():
    pytest.importorskip("vtkmodules")


def test_1_export_refuses_a_users_file_in_its_vtk_folder(gold, tmp_path, capsys):
    needs_vtk()
    (tmp_path / "a_vtk").mkdir()
    (tmp_path / "a_vtk" / "start.vtu").write_text("mine")
    assert main(["export", "vtk", str(gold), "--out", str(tmp_path / "a.pvd"), "--quiet"]) == 2
    assert "did not write (start.vtu)" in _err(capsys)
    assert (tmp_path / "a_vtk" / "start.vtu").read_text() == "mine"
    assert not (tmp_path / "a.pvd").exists()


def test_2_export_never_follows_a_linked_vtk_folder(gold, tmp_path, capsys):
    needs_vtk()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "start.vtu").write_text("mine")
    (tmp_path / "b_vtk").symlink_to(elsewhere)
    assert main(["export", "vtk", str(gold), "--out", str(tmp_path / "b.pvd"), "--quiet"]) == 2
    assert "symbolic link" in _err(capsys)
    assert sorted(p.name for p in elsewhere.iterdir()) == ["start.vtu"] and (elsewhere / "start.vtu").read_text() == "mine"


def test_3_export_never_writes_through_a_linked_vtk_file(gold, tmp_path, capsys):
    needs_vtk()
    assert main(["export", "vtk", str(gold), "--out", str(tmp_path / "c.pvd"), "--quiet"]) == 0
    target = tmp_path / "precious"
    target.write_text("mine")
    final = tmp_path / "c_vtk" / "final.vtu"
    final.unlink()
    final.symlink_to(target)  # a file the earlier export wrote, now a link to a user's file
    assert main(["export", "vtk", str(gold), "--out", str(tmp_path / "c.pvd"), "--quiet"]) == 2
    assert "did not write (final.vtu)" in _err(capsys)
    assert target.read_text() == "mine" and final.is_symlink()


def test_3_vtk_writes_under_a_temporary_name_and_renames(gold, tmp_path):
    needs_vtk()
    out = tmp_path / "d.pvd"
    assert main(["export", "vtk", str(gold), "--out", str(out), "--quiet"]) == 0
    start = tmp_path / "d_vtk" / "start.vtu"
    os.link(start, tmp_path / "hard-link")  # a write in place would change both names
    before = (tmp_path / "hard-link").read_bytes()
    start.write_bytes(b"damaged")  # the earlier series' file, changed: the new export replaces it whole
    assert main(["export", "vtk", str(gold), "--out", str(out), "--quiet"]) == 0
    assert (tmp_path / "hard-link").read_bytes() == b"damaged" and start.read_bytes() == before
    assert not [p for p in (tmp_path / "d_vtk").iterdir() if p.name.startswith(".")]


def test_8_a_second_export_to_one_pvd_keeps_no_file_of_the_first(gold, tmp_path):
    needs_vtk()
    out = tmp_path / "s.pvd"
    assert main(["export", "vtk", str(gold), "--out", str(out), "--quiet"]) == 0
    first = {p.name for p in (tmp_path / "s_vtk").iterdir()}
    run = tmp_path / "run"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--quiet", "--no-pictures"]) == 0
    assert main(["export", "vtk", str(run), "--out", str(out), "--quiet"]) == 0
    assert len(first) > 1 and {p.name for p in (tmp_path / "s_vtk").iterdir()} == {"final.vtu"}
    text = out.read_text()
    assert 'file="s_vtk/final.vtu"' in text and "incomplete" not in text


def test_an_export_stopped_half_way_leaves_an_index_naming_every_file(gold, tmp_path, monkeypatch):
    needs_vtk()
    from triclast.view import paraview

    out = tmp_path / "h.pvd"
    run = tmp_path / "run"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--quiet", "--no-pictures"]) == 0
    assert main(["export", "vtk", str(run), "--out", str(out), "--quiet"]) == 0
    original, calls = paraview.write_state, []

    def dies_on_the_third(*a, **kw):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return original(*a, **kw)

    monkeypatch.setattr(paraview, "write_state", dies_on_the_third)
    with pytest.raises(KeyboardInterrupt):
        paraview.export(gold, out)
    monkeypatch.undo()
    text = out.read_text()
    assert "incomplete" in text and "<DataSet" not in text
    names = {p.name for p in (tmp_path / "h_vtk").iterdir()}
    assert len(names) == 3, names  # the run's final.vtu, and the two files written before the third failed
    for n in names:  # every file in the folder is named by the index: the next export may replace it
        assert f"h_vtk/{n}" in text.replace("\\u002d", "-")
    # the export run again completes, and only its own files remain
    assert main(["export", "vtk", str(gold), "--out", str(out), "--quiet"]) == 0
    assert {p.name for p in (tmp_path / "h_vtk").iterdir()} == {Path(f["file"]).name for f in paraview.export(gold, out)["files"]}


def test_export_refuses_a_fifo_as_out_without_blocking(gold, tmp_path, capsys):
    needs_vtk()
    fifo = tmp_path / "f.pvd"
    os.mkfifo(fifo)
    assert main(["export", "vtk", str(gold), "--out", str(fifo), "--quiet"]) == 2
    assert "FIFO" in _err(capsys) and stat.S_ISFIFO(os.lstat(fifo).st_mode)


# ------------------------------------------------------------ special files (data loss 4)
def _device(path):
    """A character device like /dev/null at *path* (root only), or skip."""
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    except (PermissionError, AttributeError):
        pytest.skip("making a device node needs root")
    return path


def test_4_save_state_never_replaces_a_device(tmp_path):
    dev = _device(tmp_path / "null")
    with pytest.raises(OutputError, match="device"):
        io.save_state(dev, _state())
    assert stat.S_ISCHR(os.lstat(dev).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]  # no temporary file was even made


def test_4_save_state_never_replaces_a_fifo_or_a_link(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="FIFO"):
        io.save_state(fifo, _state())
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    target = tmp_path / "target"
    target.write_text("mine")
    link = tmp_path / "stdout"  # as /dev/stdout is a link
    link.symlink_to(target)
    with pytest.raises(OutputError, match="symbolic link"):
        io.save_state(link, _state())
    assert link.is_symlink() and target.read_text() == "mine"


def test_readers_refuse_a_fifo_instead_of_waiting_for_a_writer(tmp_path, gold):
    fifo = tmp_path / "state.json"
    os.mkfifo(fifo)
    with pytest.raises(StateFormatError, match="FIFO"):
        io.load_state(fifo)
    from triclast.golden import check

    cand = tmp_path / "cand"
    cand.mkdir()
    os.mkfifo(cand / "events.jsonl")
    with pytest.raises(StateFormatError, match="FIFO"):
        check.load_candidate(cand)
    with pytest.raises(SceneError, match="FIFO"):
        triclast.load_scene(fifo)


def test_a_candidates_fifo_event_log_is_refused_by_the_command_at_once(tmp_path, gold):
    cand = tmp_path / "cand"
    cand.mkdir()
    os.mkfifo(cand / "events.jsonl")
    p = subprocess.run([sys.executable, "-m", "triclast", "check", str(gold), str(cand), "--out", str(tmp_path / "o"), "--quiet"],
                       env=dict(os.environ, PYTHONPATH=SRC), capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "FIFO" in p.stderr and "Traceback" not in p.stderr


def test_view_refuses_a_fifo_as_out_without_blocking(gold, tmp_path, capsys):
    fifo = tmp_path / "v.html"
    os.mkfifo(fifo)
    assert main(["view", str(gold), "--out", str(fifo), "--quiet"]) == 2
    assert "FIFO" in _err(capsys)


def test_view_never_writes_through_a_link(gold, tmp_path, capsys):
    assert main(["view", str(gold), "--out", str(tmp_path / "page.html"), "--quiet"]) == 0
    (tmp_path / "page.html").rename(tmp_path / "elsewhere.html")
    (tmp_path / "page.html").symlink_to(tmp_path / "elsewhere.html")  # even to a page triclast wrote
    assert main(["view", str(gold), "--out", str(tmp_path / "page.html"), "--quiet"]) == 2
    assert "symbolic link" in _err(capsys) and (tmp_path / "page.html").is_symlink()


# ------------------------------------------------------------ check --out (data loss 5)
@pytest.mark.parametrize("name", ["report.json", "divergence.png"])
def test_5_check_refuses_a_folder_holding_a_users_report(gold, tmp_path, capsys, name):
    out = tmp_path / "o"
    out.mkdir()
    (out / name).write_text("my own report")
    assert main(["check", str(gold), str(gold), "--out", str(out), "--quiet"]) == 2
    assert "not an earlier check's report" in _err(capsys)
    assert (out / name).read_text() == "my own report" and sorted(p.name for p in out.iterdir()) == [name]


def test_5_check_replaces_its_own_earlier_report_and_nothing_else(gold, tmp_path, capsys):
    out = tmp_path / "o"
    for _ in range(2):  # a check is run again and again into one folder
        assert main(["check", str(gold), str(gold), "--out", str(out), "--quiet"]) == 0
    run = json.loads((out / "run.json").read_text())
    assert run["command"] == "check" and run["files"] == ["report.json"]
    (out / "notes.txt").write_text("mine")
    assert main(["check", str(gold), str(gold), "--out", str(out), "--quiet"]) == 2
    assert "did not write (notes.txt)" in _err(capsys) and (out / "notes.txt").read_text() == "mine"


def test_5_check_replaces_a_report_an_earlier_triclast_wrote_without_run_json(gold, tmp_path):
    out = tmp_path / "o"
    assert main(["check", str(gold), str(gold), "--out", str(out), "--quiet"]) == 0
    (out / "run.json").unlink()  # what a check wrote before its folder had a run.json
    assert main(["check", str(gold), str(gold), "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["report.json", "run.json"]


def test_5_check_refuses_another_commands_run_folder(gold, tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--quiet", "--no-pictures"]) == 0
    before = sorted(p.name for p in run.iterdir())
    assert main(["check", str(gold), str(gold), "--out", str(run), "--quiet"]) == 2
    assert "not an earlier check's report" in _err(capsys) and sorted(p.name for p in run.iterdir()) == before


# ------------------------------------------------------------ golden --force through a link (data loss 6)
def test_6_golden_force_through_a_link_deletes_nothing(gold, tmp_path, capsys):
    earlier = tmp_path / "earlier"
    golden.generate(Scene(nx=3, ny=3, iterations=2, seed=2, fracture=False), earlier)
    before = sorted(p.relative_to(earlier).as_posix() for p in earlier.rglob("*"))
    (tmp_path / "link").symlink_to(earlier)
    assert main(["golden", "wrap-around", "--out", str(tmp_path / "link"), "--force", "--quiet"]) == 2
    assert "symbolic link" in _err(capsys)
    assert sorted(p.relative_to(earlier).as_posix() for p in earlier.rglob("*")) == before
    assert (tmp_path / "link").is_symlink()


@pytest.mark.parametrize("cmd", [["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--no-pictures"],
                                 ["paper", "--nx", "3", "--ny", "3", "--iterations", "2", "--no-fig4", "--passes", "1"]])
def test_run_folders_never_write_through_a_link(tmp_path, capsys, cmd):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    assert main(cmd + ["--out", str(tmp_path / "link"), "--quiet"]) == 2
    assert "symbolic link" in _err(capsys) and not any((tmp_path / "real").iterdir())


def test_a_run_folder_file_is_never_written_through_a_linked_sub_folder(tmp_path):
    (tmp_path / "elsewhere").mkdir()
    with RunFolder(tmp_path / "r", command="example", argv=[]) as folder:
        (tmp_path / "r" / "snapshots").symlink_to(tmp_path / "elsewhere")
        with pytest.raises(SceneError, match="symbolic link"):
            folder.file("snapshots/i0001.json")
    assert not any((tmp_path / "elsewhere").iterdir())


def test_force_never_removes_what_a_run_json_lists_when_it_is_a_link_or_a_fifo(tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--quiet", "--no-pictures"]) == 0
    (tmp_path / "mine").write_text("mine")
    (run / "state.json").unlink()
    (run / "state.json").symlink_to(tmp_path / "mine")
    os.remove(run / "layers.csv")
    os.mkfifo(run / "layers.csv")
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--force", "--quiet"]) == 2
    assert "did not write (layers.csv, state.json)" in _err(capsys)
    assert (run / "state.json").is_symlink() and stat.S_ISFIFO(os.lstat(run / "layers.csv").st_mode)


# ------------------------------------------------------------ temporary names (data loss 7)
def test_7_force_keeps_a_users_dot_tmp_file(tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--quiet", "--no-pictures"]) == 0
    (run / ".draft.tmp").write_text("my draft")
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--force", "--quiet"]) == 2
    assert "did not write (.draft.tmp)" in _err(capsys) and (run / ".draft.tmp").read_text() == "my draft"


def test_7_force_claims_triclasts_own_temporary_files(tmp_path):
    run = tmp_path / "run"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--quiet", "--no-pictures"]) == 0
    stale = temp_name(run / "state.json")  # what a killed write leaves
    stale.write_text("{")
    assert is_temp_name(stale.name) and not is_temp_name(".state.json.0123.tmp") and not is_temp_name(".draft.tmp")
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(run), "--force", "--quiet"]) == 0
    assert not stale.exists()


# ------------------------------------------------------------ the lock (accepted although wrong 3)
def _interrupted_paper(out):
    """A paper run stopped by SIGTERM after pass 2, with its checkpoint."""
    import signal

    from triclast import checkpoint as ckpt

    original = ckpt.Checkpointer.on_pass

    def on_pass(self, sim, summary):
        if summary["pass"] == 2:
            os.kill(os.getpid(), signal.SIGTERM)
        return original(self, sim, summary)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ckpt.Checkpointer, "on_pass", on_pass)
        code = main(["paper", "--out", str(out), "--nx", "4", "--ny", "4", "--iterations", "10", "--no-fig4",
                     "--passes", "5", "--checkpoint-every", "1000", "--quiet"])
    assert code == 130 and (out / "checkpoint.json").exists()


def test_two_resumes_at_once_the_second_is_refused(tmp_path, capsys):
    out = tmp_path / "p"
    _interrupted_paper(out)
    capsys.readouterr()
    # another process holds the folder (as a resume under way does): flock across processes
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from triclast.runfolder import FolderLock; "
                               "lock = FolderLock(sys.argv[1]); lock.acquire(); print('locked', flush=True); time.sleep(60)", str(out)],
                              env=dict(os.environ, PYTHONPATH=SRC), stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        before = (out / "run.json").read_bytes(), (out / "checkpoint.json").read_bytes()
        assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 2
        assert "being written by another triclast process" in _err(capsys)
        assert ((out / "run.json").read_bytes(), (out / "checkpoint.json").read_bytes()) == before
    finally:
        holder.kill()
        holder.wait()
    # once the other process is gone the resume goes on
    assert main(["paper", "--out", str(out), "--resume", "--quiet"]) == 0


def test_the_lock_is_held_while_a_run_writes_and_released_after(tmp_path):
    with RunFolder(tmp_path / "r", command="example", argv=[]):
        with pytest.raises(SceneError, match="being written"):
            RunFolder(tmp_path / "r", force=True, command="example", argv=[])
    with RunFolder(tmp_path / "r", force=True, command="example", argv=[]):
        pass
    lock = FolderLock(tmp_path / "r")
    lock.acquire()
    lock.release()


def test_a_refused_folder_is_not_left_locked(tmp_path):
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "mine.txt").write_text("x")
    for _ in range(2):
        with pytest.raises(SceneError, match="did not write"):
            RunFolder(tmp_path / "r", force=True, command="example", argv=[])
    FolderLock(tmp_path / "r").acquire()


def test_a_series_is_locked_while_written(tmp_path):
    page = lambda manifest, complete: f"<!-- idx -->\n{manifest}\n"  # noqa: E731
    with FileSeries(tmp_path / "a.idx", tmp_path / "a_f", "idx", page) as series:
        series.file("x.txt").write_text("1")
        with pytest.raises(SceneError, match="being written"):
            FileSeries(tmp_path / "a.idx", tmp_path / "a_f", "idx", page)
    with FileSeries(tmp_path / "a.idx", tmp_path / "a_f", "idx", page):
        pass
