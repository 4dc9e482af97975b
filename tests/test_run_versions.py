"""run.json names the versions of the libraries a run used (the last write, after the run drew its pictures)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _versions(tmp_path, *args):
    # a fresh process: what the run loads is what it used (a test process has loaded everything)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "triclast", "init", "--iterations", "20", "--quiet", "--out", str(out),
                           *args], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete"
    return run["versions"]


def test_a_run_that_drew_names_matplotlib_and_the_libraries_of_the_engine(tmp_path):
    import matplotlib
    import numpy

    v = _versions(tmp_path)
    assert v["matplotlib"] == matplotlib.__version__
    assert v["numpy"] == numpy.__version__
    assert v["python"] == sys.version.split()[0]
    # the exact kernel never touches Shapely: a library never loaded changed nothing (docs/formats.md)
    assert v["shapely"] is None and v["geos"] is None


def test_a_run_on_the_shapely_kernel_names_shapely_and_geos(tmp_path):
    shapely = pytest.importorskip("shapely")
    v = _versions(tmp_path, "--accuracy", "shapely")
    assert v["shapely"] == shapely.__version__ and v["geos"] == shapely.geos_version_string


def test_a_run_without_pictures_does_not_name_matplotlib(tmp_path):
    assert _versions(tmp_path, "--no-pictures")["matplotlib"] is None
