"""Progress in a log: a line every few seconds while a command works when stderr is not a terminal, none with --quiet."""

import io
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from triclast import progress
from triclast.progress import Lines, bar_for

ROOT = Path(__file__).resolve().parents[1]


class Terminal(io.StringIO):
    def isatty(self):
        return True


def _wait_for(log, lines, timeout=10.0):
    end = time.monotonic() + timeout
    while log.getvalue().count("\n") < lines and time.monotonic() < end:
        time.sleep(0.01)
    return log.getvalue().splitlines()


def test_a_bar_in_a_log_prints_a_line_every_period_while_its_count_does_not_move():
    log = io.StringIO()
    bar = Lines(1000, "init", unit="it", stream=log, every=0.05)
    bar.update(250)
    lines = _wait_for(log, 3)
    bar.close()
    assert len(lines) >= 3
    assert all(line.startswith("init: 250/1000 it (25 %), ") and line.endswith(" s") for line in lines)


def test_a_closed_bar_prints_nothing_more():
    log = io.StringIO()
    bar = Lines(None, "compress", unit="pass", stream=log, every=0.05)
    _wait_for(log, 1)
    bar.close()
    time.sleep(0.1)  # the thread may be printing the line it took before the close
    seen = log.getvalue()
    time.sleep(0.3)
    assert log.getvalue() == seen


def test_only_the_innermost_stage_under_way_prints():
    log = io.StringIO()
    outer = Lines(None, "paper", unit="", stream=log, every=0.05)
    outer.set_postfix_str("drawing the figures")
    inner = Lines(10, "fig4", unit="it", stream=log, every=0.05)
    inner.update(3)
    lines = _wait_for(log, 2)
    assert lines and all(line.startswith("fig4: 3/10 it (30 %)") for line in lines)
    inner.update(7)  # at its total: the stage has ended, the one around it speaks again
    log.truncate(0), log.seek(0)
    lines = _wait_for(log, 2)
    inner.close(), outer.close()
    assert lines and lines[-1].startswith("paper: drawing the figures, ")


def test_a_terminal_gets_a_tqdm_bar_and_quiet_gets_nothing():
    from tqdm import tqdm

    bar = bar_for(10, "init", stream=Terminal())
    assert isinstance(bar, tqdm)
    bar.close()
    assert bar_for(10, "init", quiet=True, stream=io.StringIO()) is None
    log_bar = bar_for(10, "init", stream=io.StringIO())
    assert isinstance(log_bar, Lines)
    log_bar.close()


def test_the_period_comes_from_the_environment(monkeypatch):
    monkeypatch.setenv(progress.ENVIRONMENT, "0.25")
    assert progress.interval() == 0.25
    for bad in ("soon", "0", "-1", "inf", "nan"):
        monkeypatch.setenv(progress.ENVIRONMENT, bad)
        assert progress.interval() == progress.EVERY


def _triclast(*args, seconds="0.1"):
    env = dict(os.environ, MPLBACKEND="Agg", **{progress.ENVIRONMENT: seconds},
               PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    # stderr a pipe, as in a CI log or a batch job's file
    return subprocess.run([sys.executable, "-m", "triclast", *args], capture_output=True, text=True, env=env, timeout=300)


def test_init_in_a_log_prints_its_iterations_as_it_goes_and_nothing_when_quiet(tmp_path):
    proc = _triclast("init", "--iterations", "600", "--no-pictures", "--out", str(tmp_path / "a"))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.splitlines()
    assert lines and all(line.startswith("init: ") and "/600 it (" in line for line in lines), proc.stderr
    quiet = _triclast("init", "--iterations", "600", "--no-pictures", "--out", str(tmp_path / "b"), "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == "" and quiet.stdout == ""


@pytest.mark.parametrize("quiet", [False, True], ids=["log", "quiet"])
def test_paper_in_a_log_speaks_through_every_stage_and_the_figures(tmp_path, quiet):
    args = ["paper", "--no-fig4", "--max-triangles", "400", "--serial", "--out", str(tmp_path / "p")]
    proc = _triclast(*args, *(["--quiet"] if quiet else []))
    assert proc.returncode == 0, proc.stderr
    if quiet:
        assert proc.stderr == "" and proc.stdout == ""
        return
    lines = proc.stderr.splitlines()
    stages = {line.split(":")[0].split(" (")[0] for line in lines}
    assert {"init", "compress", "paper"} <= stages, proc.stderr
    # between the stages' own bars, the run says what it is doing
    assert any(line.startswith("paper: the compression done; drawing the figures, ") for line in lines), proc.stderr


def test_an_ensemble_in_a_log_prints_its_tasks_while_one_runs(monkeypatch, capsys, tmp_path):
    from triclast import ensemble as ens
    from triclast.scene import Scene

    monkeypatch.setenv(progress.ENVIRONMENT, "0.05")

    def slow(task):  # a task that takes several periods, as a seed of `paper --seeds` does
        time.sleep(0.3)
        return ens.run_task(task, root=str(tmp_path / "e"))

    scene = Scene(nx=4, ny=4, iterations=10, fracture=False)
    tasks = ens.make_tasks(scene, seeds=[0, 1])
    ens.run_ensemble(tasks, tmp_path / "e", ens.SerialExecutor(), progress=True, fn=slow)
    err = capsys.readouterr().err.splitlines()
    assert len(err) >= 3 and all(line.startswith("ensemble: ") for line in err), err
    assert "ensemble: 0/2 task (0 %), done 0, failed 0, running 1" in err[0]
    ens.run_ensemble(tasks, tmp_path / "f", ens.SerialExecutor(), progress=False, fn=slow)
    assert capsys.readouterr().err == ""
