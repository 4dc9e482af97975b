"""A corpus of hostile inputs and conditions: every one ends cleanly, and nothing a user wrote is lost.

Each case is a command line (run in this process through
``triclast.cli.main``) or an API call, against a sandbox that holds a
user's files (a thesis, a git folder), a golden set, a complete run, an
interrupted paper run with its checkpoint, and candidates.  For every case:

- no traceback: the exit status is 2 with one ``triclast: error:`` line
  (or 1 for a candidate that really diverges), and an API call raises a
  TriclastError;
- no file outside the case's own output folder is created, changed or
  removed (the whole sandbox is compared before and after);
- nothing is reported complete or AGREE that is not: a run.json written
  by the case does not say "complete", no golden.json appears, no check
  report says "agree".

Signals need a process of their own: the few cases at the end run the
command line in a child process.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import pytest

import triclast
import triclast.diagnostics
import triclast.plot
from triclast import checkpoint as ckpt
from triclast import golden, measures
from triclast.cli import main
from triclast.errors import TriclastError
from triclast.scene import Scene, load_scene
from triclast.simulation import Simulation
from triclast.state import State

SRC = str(Path(triclast.__file__).resolve().parents[1])
LONG = "n" * 300  # a file name over 255 bytes

# ---------------------------------------------------------------- sandbox
GOOD_TOML = '[sample]\nnx = 3\nny = 3\n[run]\nseed = 1\niterations = 6\n[effects]\nfracture = false\n'
SCENES = {  # name -> TOML text; every one is refused
    "syntax": "[sample\nnx = 3\n",
    "unknown_section": "[sampel]\nnx = 3\n",
    "unknown_key": "[sample]\nnxx = 3\n",
    "nx_1": "[sample]\nnx = 1\n",
    "nx_float": "[sample]\nnx = 3.5\n",
    "nx_string": '[sample]\nnx = "3"\n',
    "nx_huge": "[sample]\nnx = 99999999999999999\n",
    "ny_0": "[sample]\nny = 0\n",
    "pattern": '[sample]\npattern = "x"\n',
    "width_alone": "[sample]\nwidth = 4\n",
    "triangles_not_list": "[sample]\nwidth = 4\nheight = 4\ntriangles = 5\n",
    "triangles_no_size": "[sample]\ntriangles = []\n",
    "triangle_clockwise": "[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = [1, 0], q = [0, 0], r = [1, 1]}]\n",
    "triangle_not_isosceles": "[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = [0, 0], q = [2, 0], r = [0, 1]}]\n",
    "triangle_below_floor": "[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = [1, -1], q = [1, 0], r = [0, -1]}]\n",
    "triangles_overlap": ("[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = [1, 0], q = [1, 1], r = [0, 0]}, "
                          "{p = [1, 0], q = [1, 1], r = [0, 0]}]\n"),
    "triangle_big": "[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = [2, 0], q = [2, 2], r = [0, 0]}]\n",
    "triangle_not_dyadic": '[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = ["1/3", 0], q = ["1/3", 1], r = ["-2/3", 0]}]\n',
    "triangle_ids_some": ("[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = [1, 0], q = [1, 1], r = [0, 0], id = 3}, "
                          "{p = [3, 0], q = [3, 1], r = [2, 0]}]\n"),
    "seed_negative": "[run]\nseed = -1\n",
    "iterations_negative": "[run]\niterations = -1\n",
    "effects_not_bool": '[effects]\nremoval = "yes"\n',
    "m_negative": "[fracture]\nm = -1.0\n",
    "m_tiny": "[fracture]\nm = 1e-300\n",
    "m_inf": "[fracture]\nm = inf\n",
    "a_nan": "[fracture]\na = nan\n",
    "eps_zero_den": '[fracture]\neps = "1/0"\n',
    "eps_one": "[fracture]\neps = 1\n",
    "passes_negative": "[fracture]\npasses = -1\n",
    "max_triangles_0": "[fracture]\nmax_triangles = 0\n",
    "layers_float": "[measures]\nlayers = 1e8\n",
    "layers_huge": "[measures]\nlayers = 100000000\n",
    "slices_0": "[measures]\nslices = 0\n",
    "subsample_reversed": '[measures]\nsubsample = ["6/10", "1/10"]\n',
    "subsample_one": '[measures]\nsubsample = ["1/10"]\n',
    "huge_decimal": '[sample]\nwidth = 4\nheight = 4\ntriangles = [{p = ["1e2000000", 0], q = [1, 1], r = [0, 0]}]\n',
    # issue 27: what init let through although golden refused it, sizes and coordinates out of range
    "fracture_yes": '[sample]\nnx = 3\nny = 3\n[effects]\nfracture = "yes"\n',
    "width_huge": "[sample]\nwidth = 1000000000\nheight = 4\ntriangles = [{p = [1, 0], q = [1, 1], r = [0, 0]}]\n",
    "width_60000": "[sample]\nwidth = 60000\nheight = 1\ntriangles = [{p = [1, 0], q = [1, 1], r = [0, 0]}]\n",
    "height_huge": "[sample]\nwidth = 4\nheight = 1000000000\ntriangles = [{p = [1, 0], q = [1, 1], r = [0, 0]}]\n",
    # (init draws its pictures: refused before the run, which without --no-pictures would end in fig01)
    "y_2_1100": (f"[sample]\nwidth = 4\nheight = 4\ntriangles = [{{p = [1, {2**1100}], q = [1, {2**1100 + 1}], "
                 f"r = [0, {2**1100}]}}]\n"),
    "y_2_1100_text": (f'[sample]\nwidth = 4\nheight = 4\ntriangles = [{{p = [1, "{2**1100}"], q = [1, "{2**1100 + 1}"], '
                      f'r = [0, "{2**1100}"]}}]\n'),
    "id_2_70": f"[sample]\nwidth = 4\nheight = 4\ntriangles = [{{p = [1, 0], q = [1, 1], r = [0, 0], id = {2**70}}}]\n",
    "deep_nesting": "[sample]\nnx = " + "[" * 20000 + "]" * 20000 + "\n",
    "pattern_20mb": '[sample]\npattern = "' + "x" * 2_000_000 + '"\n',
    "not_utf8": b"\xff\xfe[\x00s\x00",
    "binary": bytes(range(256)),
}


def _tree(root):
    """Every entry under *root*: folders, links, and files with size, mtime and content hash."""
    out = {}
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root).as_posix()
        if p.is_symlink():
            out[rel] = ("link", os.readlink(p))
        elif not p.is_dir() and not p.is_file():  # a FIFO (never opened: it would wait for a writer)
            out[rel] = ("special", oct(p.lstat().st_mode))
        elif p.is_dir():
            out[rel] = ("dir", oct(p.stat().st_mode))
        else:
            st = p.stat()
            out[rel] = ("file", st.st_size, st.st_mtime_ns, oct(st.st_mode), hashlib.sha1(p.read_bytes()).hexdigest())
    return out


def _interrupted_paper(out):
    """A paper run stopped by SIGTERM after pass 3, with its checkpoint (as test_checkpoint makes them)."""
    original = ckpt.Checkpointer.on_pass

    def on_pass(self, sim, summary):
        if summary["pass"] == 3:
            os.kill(os.getpid(), signal.SIGTERM)
        return original(self, sim, summary)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ckpt.Checkpointer, "on_pass", on_pass)
        code = main(["paper", "--out", str(out), "--nx", "4", "--ny", "4", "--iterations", "20", "--no-fig4",
                     "--passes", "8", "--checkpoint-every", "1000", "--quiet"])
    assert code == 130 and (out / "checkpoint.json").exists()


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    root = tmp_path_factory.mktemp("hostile")
    (root / "work").mkdir()
    (root / "work" / "thesis.tex").write_text("my thesis\n")
    (root / "work" / ".git").mkdir()
    (root / "work" / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (root / "mine").mkdir()
    (root / "mine" / "thesis.tex").write_text("x\n")
    (root / "mine" / ".git").mkdir()
    (root / "afile").write_text("a regular file\n")
    (root / "mine.pvd").write_text("<my own ParaView collection/>\n")
    (root / "scenes").mkdir()
    (root / "scenes" / "good.toml").write_text(GOOD_TOML)
    for name, text in SCENES.items():
        p = root / "scenes" / f"{name}.toml"
        p.write_bytes(text) if isinstance(text, bytes) else p.write_text(text)
    # a golden set with a compression, and candidates made from it
    sc = Scene(nx=3, ny=3, iterations=6, seed=1, passes=3, m=3.0, a=3.0)
    golden.generate(sc, root / "G")
    (root / "G_edit").mkdir()
    shutil.copytree(root / "G", root / "G_edit", dirs_exist_ok=True)
    with open(root / "G_edit" / "events.jsonl", "a") as fh:  # no longer the file golden.json hashes
        fh.write('{"k":"iteration","n":99}\n')
    (root / "G_nofiles").mkdir()
    shutil.copy(root / "G" / "golden.json", root / "G_nofiles")
    events = (root / "G" / "events.jsonl").read_text().splitlines()
    cands = {
        "C_garbage_events": {"events.jsonl": "this is not json\n"},
        "C_truncated_events": {"events.jsonl": "\n".join(events[:5]) + '\n{"k": "move", "id"'},
        "C_bad_state": {"state.json": '{"format": "triclast-state", "version": 1, "triangles": [[0, 0, "1/0"]]}'},
        "C_state_not_json": {"state.json": "{"},
        "C_state_list": {"state.json": "[1, 2, 3]"},
        "C_tape_garbage": {"tape.jsonl": "[][][]\n"},
        "C_curves_garbage": {"curves.json": "nan nan"},
        "C_snapshot_garbage": {"snapshots/i0000.json": "{]"},
        "C_empty": {},
        "C_foreign_only": {"notes.txt": "hello"},
    }
    for name, files in cands.items():
        (root / name).mkdir()
        for rel, text in files.items():
            (root / name / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / name / rel).write_text(text)
    # a candidate whose engine really diverges: one move's drop changed
    (root / "C_diverge").mkdir()
    rows = [json.loads(e) for e in events]
    k = next(i for i, r in enumerate(rows) if r.get("k") == "move")
    rows[k]["drop"] = "1/2" if rows[k]["drop"] != "1/2" else "1/4"
    (root / "C_diverge" / "events.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    # a state file the reader must refuse, and a run folder of another command
    (root / "states").mkdir()
    st = json.loads((root / "G" / "state.json").read_text())
    bad = dict(st, sha256="0" * 64)
    (root / "states" / "hash.json").write_text(json.dumps(bad))
    # a complete init run, and an interrupted paper run with its checkpoint
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "5", "--out", str(root / "R_init"), "--quiet"]) == 0
    _interrupted_paper(root / "P_int")
    cp = json.loads((root / "P_int" / "checkpoint.json").read_text())
    variants = {
        "P_truncated_curve": lambda d: (d["fracture"]["ramp"]["curve"].pop() if d["fracture"]["ramp"]["curve"]
                                        else d["fracture"]["ramp"].update(passes=1)),
        "P_edited_scene": lambda d: d["scene"]["fracture"].update(m=5.0),
        "P_edited_state": lambda d: d["state"]["triangles"].pop(),
        "P_no_hash": lambda d: d.pop("sha256"),
        "P_version": lambda d: d.update(version=7),
        "P_iteration": lambda d: d.update(iteration=-4),
    }
    for name, edit in variants.items():
        shutil.copytree(root / "P_int", root / name)
        d = json.loads(json.dumps(cp))
        edit(d)
        (root / name / "checkpoint.json").write_text(json.dumps(d))
    # an edited scene with its checkpoint rehashed: the folder's scene.json no longer matches
    shutil.copytree(root / "P_int", root / "P_rehashed_scene")
    d = json.loads(json.dumps(cp))
    d["scene"]["fracture"]["m"] = 5.0
    d["sha256"] = ckpt.body_hash(d)
    (root / "P_rehashed_scene" / "checkpoint.json").write_text(json.dumps(d))
    # edited and rehashed (issue 27): refused by what the checkpoint means
    rehashed = {
        "P_nan_stress_rehashed": lambda d: d["fracture"]["ramp"].update(stress=float("nan")),
        "P_drawn_rehashed": lambda d: d["state"]["rng"].update(drawn=10**18),
        "P_history_cut_rehashed": lambda d: d["fracture"]["history"].pop(),
    }
    for name, edit in rehashed.items():
        shutil.copytree(root / "P_int", root / name)
        d = json.loads(json.dumps(cp))
        edit(d)
        d["sha256"] = ckpt.body_hash(d)
        (root / name / "checkpoint.json").write_text(json.dumps(d))
    shutil.copytree(root / "P_int", root / "P_garbage")
    (root / "P_garbage" / "checkpoint.json").write_text('{"format": "triclast-checkpoint", "vers')
    # issue 27's data-loss traps: a user's file where an export writes, links out of the folder, FIFOs, a user's report
    (root / "elsewhere").mkdir()
    (root / "elsewhere" / "precious").write_text("a file elsewhere\n")
    (root / "vt" / "a_vtk").mkdir(parents=True)
    (root / "vt" / "a_vtk" / "start.vtu").write_text("my own start.vtu\n")
    (root / "vt" / "b_vtk").symlink_to(root / "elsewhere")
    (root / "vt" / "c_vtk").mkdir()
    (root / "vt" / "c_vtk" / "final.vtu").symlink_to(root / "elsewhere" / "precious")
    os.mkfifo(root / "fifo.pvd")
    os.mkfifo(root / "fifo.html")
    for name in ("report.json", "divergence.png"):
        (root / f"chk_{name}").mkdir()
        (root / f"chk_{name}" / name).write_text("my own report\n")
    (root / "glink").symlink_to(root / "G")
    (root / "rlink").symlink_to(root / "mine")
    shutil.copytree(root / "R_init", root / "R_draft")
    (root / "R_draft" / ".draft.tmp").write_text("my draft\n")
    (root / "C_fifo").mkdir()
    os.mkfifo(root / "C_fifo" / "events.jsonl")
    os.mkfifo(root / "scenes" / "fifo.toml")
    (root / "scenes" / "iterations_float.toml").write_text("[sample]\nnx = 3\nny = 3\n[run]\niterations = 1.5\n")
    # ensembles for check --ensemble: 3 runs against 5 (no test can fail), and runs of another scene
    curves = (root / "G" / "curves.json").read_text()
    for name, n in (("E3", 3), ("E5", 5), ("E8", 8), ("E8_other", 8)):
        for k in range(n):
            (root / name / f"run-{k}").mkdir(parents=True)
            (root / name / f"run-{k}" / "curves.json").write_text(curves)
            sc = Scene(nx=3, ny=3, iterations=6, seed=k, passes=3, m=3.0 if name != "E8_other" else 5.0, a=3.0)
            (root / name / f"run-{k}" / "scene.json").write_text(json.dumps(sc.to_dict()))
    return root


# ------------------------------------------------------------------ cases
class Hang(BaseException):
    """A case that did not end (raised by an alarm, past anything that catches Exception)."""


@dataclass
class Case:
    name: str
    argv: list = None          # command line, "{box}" replaced by the sandbox
    call: object = None         # or an API call: fn() must raise TriclastError
    codes: tuple = (2,)
    out: tuple = ()             # sandbox paths the case may write (its output folders)
    needle: str = None          # a word the error line must contain
    extra: dict = field(default_factory=dict)


def C(name, *argv, codes=(2,), out=(), needle=None):
    return Case(name, argv=list(argv), codes=codes, out=tuple(out), needle=needle)


INIT = ["init", "--nx", "3", "--ny", "3", "--iterations", "3", "--quiet"]
PAPER = ["paper", "--nx", "3", "--ny", "3", "--iterations", "3", "--no-fig4", "--passes", "2", "--quiet"]
GOLD = ["golden", "{box}/scenes/good.toml", "--quiet"]


def _cli_cases():
    cases = []
    o = "{box}/o"
    # --- init: every option, every bad value
    for flag, values in {
        "--seed": ["-1", "x", "1.5", ""], "--iterations": ["-5", "x", "1e3", ""], "--nx": ["1", "0", "-3", "x", "99999999999999999999"],
        "--ny": ["0", "x", "1e2"], "--pattern": ["x", "//"], "--accuracy": ["fast", ""],
    }.items():
        for v in values:
            cases.append(C(f"init {flag}={v!r}", *INIT, flag, v, "--out", o, out=["o"]))
    cases += [
        C("init huge array", *INIT, "--nx", "100000", "--ny", "100", "--out", o, out=["o"], needle="--no-size-limit"),
        C("init eps without float-eps", *INIT, "--accuracy", "exact", "--eps", "0.5", "--step", "1/3", "--out", o,
          out=["o"], needle="--eps"),
        C("init step without stepping", *INIT, "--step", "1/3", "--out", o, out=["o"], needle="--step"),
        C("init eps nan", *INIT, "--accuracy", "float-eps", "--eps", "nan", "--out", o, out=["o"]),
        C("init eps negative", *INIT, "--accuracy", "float-eps", "--eps", "-1", "--out", o, out=["o"]),
        C("init eps huge", *INIT, "--accuracy", "float-eps", "--eps", "1e300", "--out", o, out=["o"], needle="--no-size-limit"),
        C("init eps word", *INIT, "--accuracy", "float-eps", "--eps", "tiny", "--out", o, out=["o"]),
        C("init step zero", *INIT, "--accuracy", "stepping", "--step", "0", "--out", o, out=["o"]),
        C("init step 1/0", *INIT, "--accuracy", "stepping", "--step", "1/0", "--out", o, out=["o"]),
        C("init step negative", *INIT, "--accuracy", "stepping", "--step", "-1/4", "--out", o, out=["o"]),
        C("init step tiny", *INIT, "--accuracy", "stepping", "--step", "1/1099511627776", "--out", o, out=["o"], needle="--no-size-limit"),
        C("init step word", *INIT, "--accuracy", "stepping", "--step", "small", "--out", o, out=["o"]),
        C("init no --out", *INIT),
        C("init unknown flag", *INIT, "--bogus", "--out", o, out=["o"]),
        C("init scene missing", "init", "{box}/scenes/nothere.toml", "--out", o, out=["o"]),
        C("init scene is a folder", "init", "{box}/scenes", "--out", o, out=["o"]),
        # output paths
        C("init --out '' --force", *INIT, "--out", "", "--force", needle="empty"),
        C("init --out ' '", *INIT, "--out", " "),
        C("init --out a file", *INIT, "--out", "{box}/afile"),
        C("init --out under a file", *INIT, "--out", "{box}/afile/sub"),
        C("init --out /proc", *INIT, "--out", "/proc/version/x"),
        C("init --out /proc/sys", *INIT, "--out", "/proc/sys/triclast-test"),
        C("init --out long name", *INIT, "--out", "{box}/" + LONG, needle="cannot"),
        C("init --out non-empty", *INIT, "--out", "{box}/mine", needle="not empty"),
        C("init --out user folder --force", *INIT, "--out", "{box}/mine", "--force", needle="did not write"),
        C("init --out . --force (a user's folder)", *INIT, "--out", ".", "--force", needle="did not write"),
        C("init --out golden+user --force", *INIT, "--out", "{box}/C_foreign_only", "--force", needle="did not write"),
        C("init --out complete run, no force", *INIT, "--out", "{box}/R_init", needle="not empty"),
    ]
    # --- scene files, through init, paper and golden
    for name in SCENES:
        cases.append(C(f"init scene {name}", "init", f"{{box}}/scenes/{name}.toml", "--out", o, out=["o"]))
    for name in ("unknown_key", "m_tiny", "layers_huge", "triangles_overlap", "binary"):
        cases.append(C(f"paper scene {name}", "paper", f"{{box}}/scenes/{name}.toml", "--out", o, "--quiet", out=["o"]))
        cases.append(C(f"golden scene {name}", "golden", f"{{box}}/scenes/{name}.toml", "--out", o, "--quiet", out=["o"]))
    # --- paper
    for flag, values in {
        "--m": ["0", "-1", "nan", "inf", "x", "1e-300"], "--a": ["-1", "nan", "x"], "--s0": ["0", "nan", "-2"],
        "--eps": ["x", "-1", "1", "1/0"], "--passes": ["-1", "x", "1.5"], "--max-triangles": ["0", "x"],
        "--max-stress": ["0", "-1", "nan"], "--fig4-iterations": ["0", "x"], "--fig4-period": ["0", "-5"],
        "--K": ["0", "-1", "nan", "inf", "x"], "--e0": ["-3", "nan", "x"], "--snapshots": ["-2,999", "x", "0", "999", "1,1"],
        "--checkpoint-every": ["-1", "nan", "x", "inf"],
    }.items():
        for v in values:
            cases.append(C(f"paper {flag}={v!r}", *PAPER, f"{flag}={v}", "--out", o, out=["o"]))
    cases += [
        C("paper fig4 period > iterations", "paper", "--nx", "3", "--ny", "3", "--iterations", "3", "--passes", "1",
          "--fig4-iterations", "10", "--fig4-period", "20", "--out", o, "--quiet", out=["o"]),
        C("paper huge array", *PAPER, "--nx", "100000", "--ny", "100", "--out", o, out=["o"], needle="--no-size-limit"),
        C("paper --out user folder --force", *PAPER, "--out", "{box}/mine", "--force", needle="did not write"),
        C("paper --out '' --force", *PAPER, "--out", "", "--force", needle="empty"),
        C("paper --out under a file", *PAPER, "--out", "{box}/afile/x"),
        C("paper --resume nothing", "paper", "--out", o, "--resume", needle="no run to resume"),
        C("paper --resume a complete run", "paper", "--out", "{box}/R_init", "--resume"),
        C("paper --resume with options", "paper", "--out", "{box}/P_int", "--resume", "--nx", "5", needle="drop --nx"),
        C("paper --resume with --force", "paper", "--out", "{box}/P_int", "--resume", "--force"),
        C("paper --resume user folder", "paper", "--out", "{box}/mine", "--resume"),
        C("paper --resume a file", "paper", "--out", "{box}/afile", "--resume"),
    ]
    for name in ("P_truncated_curve", "P_edited_scene", "P_edited_state", "P_no_hash", "P_version", "P_iteration",
                 "P_rehashed_scene", "P_garbage", "P_nan_stress_rehashed", "P_drawn_rehashed", "P_history_cut_rehashed"):
        cases.append(C(f"paper --resume {name}", "paper", "--out", f"{{box}}/{name}", "--resume", "--quiet"))
    # --- golden
    cases += [
        C("golden --seed and --seeds", *GOLD, "--seed", "1", "--seeds", "0:2", "--out", o, out=["o"], needle="not both"),
        C("golden --snapshot beyond", *GOLD, "--snapshot", "i99999", "--out", o, out=["o"], needle="i99999"),
        C("golden --snapshot pass without passes", *GOLD, "--snapshot", "p3", "--out", o, out=["o"]),
        C("golden --snapshot garbage", *GOLD, "--snapshot", "x9", "--out", o, out=["o"]),
        C("golden --snapshot p0", *GOLD, "--passes", "2", "--snapshot", "p0", "--out", o, out=["o"]),
        C("golden --seeds garbage", *GOLD, "--seeds", "x", "--out", o, out=["o"]),
        C("golden --seeds reversed", *GOLD, "--seeds", "3:1", "--out", o, out=["o"]),
        C("golden --seeds negative", *GOLD, "--seeds", "-1:2", "--out", o, out=["o"]),
        C("golden --seeds huge", *GOLD, "--seeds", "0:1000000000000", "--out", o, out=["o"]),
        C("golden --seed negative", *GOLD, "--seed", "-3", "--out", o, out=["o"]),
        C("golden --iterations negative", *GOLD, "--iterations", "-1", "--out", o, out=["o"]),
        C("golden --passes word", *GOLD, "--passes", "x", "--out", o, out=["o"]),
        C("golden no --out", *GOLD),
        C("golden --out ''", *GOLD, "--out", "", needle="empty"),
        C("golden --out user folder --force", *GOLD, "--out", "{box}/mine", "--force", needle="did not write"),
        C("golden --out . --force", *GOLD, "--out", ".", "--force", needle="did not write"),
        C("golden --out a file", *GOLD, "--out", "{box}/afile"),
        C("golden --out under a file", *GOLD, "--out", "{box}/afile/g"),
        C("golden --out /proc", *GOLD, "--out", "/proc/version/g"),
        C("golden --out golden set, no force", *GOLD, "--out", "{box}/G", needle="not empty"),
        C("golden unknown scene", "golden", "no-such-scene", "--out", o, out=["o"]),
        C("golden no scene", "golden", "--out", o, out=["o"]),
        C("golden scene and --suite", "golden", "{box}/scenes/good.toml", "--suite", o, out=["o"]),
        C("golden --suite a file", "golden", "--suite", "{box}/afile", "--quiet"),
        C("golden --suite under a file", "golden", "--suite", "{box}/afile/s", "--quiet"),
        C("golden --suite ''", "golden", "--suite", "", "--quiet"),
        C("golden --suite user folder", "golden", "--suite", "{box}/mine", "--quiet", needle="not empty"),
        C("golden huge", "golden", "{box}/scenes/good.toml", "--out", o, "--quiet", "--iterations", "x", out=["o"]),
    ]
    # --- check
    g = "{box}/G"
    cases += [
        C("check golden vs a file", "check", g, "{box}/afile", "--quiet"),
        C("check golden vs nothing", "check", g, "{box}/nothere", "--quiet"),
        C("check a file as golden", "check", "{box}/afile", "{box}/C_diverge", "--quiet"),
        C("check a folder as golden", "check", "{box}/mine", "{box}/C_diverge", "--quiet"),
        C("check golden edited", "check", "{box}/G_edit", "{box}/C_diverge", "--quiet"),
        C("check golden missing files", "check", "{box}/G_nofiles", "{box}/C_diverge", "--quiet"),
        C("check --tolerance negative", "check", g, "{box}/C_diverge", "--tolerance", "-1"),
        C("check --tolerance nan", "check", g, "{box}/C_diverge", "--tolerance", "nan"),
        C("check --tolerance word", "check", g, "{box}/C_diverge", "--tolerance", "x"),
        C("check --alpha word", "check", g, "{box}/C_diverge", "--ensemble", "--alpha", "x"),
        C("check --out a file", "check", g, "{box}/C_diverge", "--out", "{box}/afile", "--quiet"),
        C("check --out under a file", "check", g, "{box}/C_diverge", "--out", "{box}/afile/r", "--quiet"),
        C("check --out /proc", "check", g, "{box}/C_diverge", "--out", "/proc/version/r", "--quiet"),
        C("check --ensemble on golden sets", "check", g, "{box}/G", "--ensemble", "--out", o, out=["o"]),
        C("check a diverging engine", "check", g, "{box}/C_diverge", "--out", o, "--quiet", "--no-picture",
          codes=(1,), out=["o"]),
    ]
    for name in ("C_garbage_events", "C_truncated_events", "C_bad_state", "C_state_not_json", "C_state_list",
                 "C_tape_garbage", "C_curves_garbage", "C_snapshot_garbage", "C_empty", "C_foreign_only"):
        cases.append(C(f"check candidate {name}", "check", g, f"{{box}}/{name}", "--out", o, "--quiet", codes=(1, 2), out=["o"]))
    # --- ensemble
    E = ["ensemble", "{box}/scenes/good.toml", "--quiet", "--no-plots"]
    cases += [
        C("ensemble --scheduler local:0", *E, "--scheduler", "local:0", "--seeds", "0:1", "--out", o, out=["o"], needle="N >= 1"),
        C("ensemble --scheduler local:x", *E, "--scheduler", "local:x", "--seeds", "0:1", "--out", o, out=["o"]),
        C("ensemble --scheduler ''", *E, "--scheduler", "", "--seeds", "0:1", "--out", o, out=["o"]),
        C("ensemble --jobs 0", *E, "--jobs", "0", "--out", o, out=["o"]),
        C("ensemble --jobs word", *E, "--jobs", "x", "--out", o, out=["o"]),
        C("ensemble --seeds word", *E, "--seeds", "x", "--out", o, out=["o"]),
        C("ensemble --seeds empty range", *E, "--seeds", "4:2", "--out", o, out=["o"]),
        C("ensemble --seeds huge", *E, "--seeds", "0:1000000000000", "--out", o, out=["o"]),
        C("ensemble --seeds twice", *E, "--seeds", "1,1", "--out", o, out=["o"]),
        C("ensemble --param unknown", *E, "--param", "bogus=1", "--out", o, out=["o"]),
        C("ensemble --param bad value", *E, "--param", "m=x", "--out", o, out=["o"]),
        C("ensemble --param no values", *E, "--param", "m=", "--out", o, out=["o"]),
        C("ensemble --param nx huge", *E, "--param", "nx=100000", "--param", "ny=100", "--out", o, out=["o"]),
        C("ensemble no stop rule", "ensemble", "--quiet", "--no-plots", "--out", o, out=["o"]),
        C("ensemble --out a file", *E, "--out", "{box}/afile"),
        C("ensemble --out user folder", *E, "--out", "{box}/mine"),
        C("ensemble --out ''", *E, "--out", ""),
        C("ensemble --out under a file", *E, "--out", "{box}/afile/e"),
    ]
    # --- view, export, calibrate, bench: bad inputs
    cases += [
        C("view --event beyond the run", "view", "{box}/G", "--event", "999999", "--out", "{box}/o.html", out=["o.html"],
          needle="not an event"),
        C("view a file", "view", "{box}/afile", "--out", "{box}/o.html", out=["o.html"]),
        C("view nothing", "view", "{box}/nothere", "--out", "{box}/o.html", out=["o.html"]),
        C("view user folder", "view", "{box}/mine", "--out", "{box}/o.html", out=["o.html"]),
        C("view --out under a file", "view", "{box}/G", "--out", "{box}/afile/v.html"),
        C("view --out a user's file", "view", "{box}/G", "--out", "{box}/work/thesis.tex", needle="not written by triclast"),
        C("view --out a folder", "view", "{box}/G", "--out", "{box}/mine"),
        C("export vtk --out a user's .pvd", "export", "vtk", "{box}/G", "--out", "{box}/mine.pvd", needle="not written by triclast"),
        C("export vtk bad suffix", "export", "vtk", "{box}/G", "--out", "{box}/o.txt", out=["o.txt"]),
        C("export vtk a file", "export", "vtk", "{box}/afile", "--out", "{box}/o.pvd", out=["o.pvd", "o_vtk"]),
        # issue 27, data loss 1-8: the export, check --out, golden through a link, temporary names, special files
        C("export vtk a user's file in its vtp folder", "export", "vtk", "{box}/G", "--out", "{box}/vt/a.pvd", needle="did not write"),
        C("export vtk vtp folder a link", "export", "vtk", "{box}/G", "--out", "{box}/vt/b.pvd", needle="symbolic link"),
        C("export vtk a vtp file a link", "export", "vtk", "{box}/G", "--out", "{box}/vt/c.pvd", needle="did not write (final.vtu)"),
        C("export vtk --out a FIFO", "export", "vtk", "{box}/G", "--out", "{box}/fifo.pvd", needle="FIFO"),
        C("export vtk --out /dev/null", "export", "vtk", "{box}/G", "--out", "/dev/null"),
        C("view --out a FIFO", "view", "{box}/G", "--out", "{box}/fifo.html", needle="FIFO"),
        C("view --out /dev/null", "view", "{box}/G", "--out", "/dev/null", needle="device"),
        C("view --out /dev/stdout", "view", "{box}/G", "--out", "/dev/stdout", needle="symbolic link"),
        C("check --out a user's report.json", "check", "{box}/G", "{box}/G", "--out", "{box}/chk_report.json",
          needle="not an earlier check"),
        C("check --out a user's divergence.png", "check", "{box}/G", "{box}/G", "--out", "{box}/chk_divergence.png",
          needle="not an earlier check"),
        C("check --out a run folder", "check", "{box}/G", "{box}/G", "--out", "{box}/R_init", needle="not an earlier check"),
        C("check a candidate's FIFO events", "check", "{box}/G", "{box}/C_fifo", "--out", "{box}/o", out=["o"], needle="FIFO"),
        C("golden --out link --force", "golden", "wrap-around", "--out", "{box}/glink", "--force", "--quiet", needle="symbolic link"),
        C("init --out link", *INIT, "--out", "{box}/rlink", needle="symbolic link"),
        C("init --force keeps a user's .draft.tmp", *INIT, "--out", "{box}/R_draft", "--force", needle="did not write (.draft.tmp)"),
        C("init a FIFO scene file", "init", "{box}/scenes/fifo.toml", "--out", o, out=["o"], needle="FIFO"),
        # issue 27: accepted although wrong, tracebacks, hangs
        C("init --iterations over a file's iterations = 1.5", "init", "{box}/scenes/iterations_float.toml", "--iterations", "2",
          "--out", o, "--quiet", out=["o"], needle="run.iterations must be an integer"),
        C("golden a file's iterations = 1.5", "golden", "{box}/scenes/iterations_float.toml", "--out", o, "--quiet", out=["o"],
          needle="run.iterations must be an integer"),
        C("calibrate --a ''", "calibrate", "--a", "", "--out", o, "--quiet", out=["o"], needle="--a: no values"),
        C("calibrate --m '' --a ''", "calibrate", "--m", "", "--a", "", "--out", o, "--quiet", out=["o"], needle="no values"),
        C("calibrate --m 1,,2", "calibrate", "--m", "1,,2", "--out", o, "--quiet", out=["o"], needle="an empty value"),
        C("ensemble --param m=1,,2", "ensemble", "--param", "m=1,,2", "--param", "passes=1", "--seeds", "0:2", "--out", o,
          "--quiet", out=["o"], needle="an empty value"),
        C("paper --snapshots 1,,2", *PAPER, "--snapshots", "1,,2", "--out", o, out=["o"], needle="an empty value"),
        C("paper --seeds huge", *PAPER, "--seeds", "0:99999999999999999999999", "--out", o, out=["o"], needle="more than"),
        C("ensemble --seeds huger", "ensemble", "--seeds", "0:99999999999999999999999", "--out", o, "--quiet", out=["o"],
          needle="more than"),
        C("calibrate --seeds huge", "calibrate", "--seeds", "0:99999999999999999999999", "--out", o, "--quiet", out=["o"],
          needle="more than"),
        C("paper --accuracy-eps 0.5", *PAPER, "--accuracy", "float-eps", "--accuracy-eps", "0.5", "--out", o, out=["o"],
          needle="--no-size-limit"),
        C("paper --resume --jobs without seeds", "paper", "--out", "{box}/P_int", "--resume", "--jobs", "2", "--quiet",
          needle="without --seeds"),
        C("check --ensemble --alpha 0", "check", "--ensemble", "{box}/E8", "{box}/E8", "--alpha", "0", "--out", o, out=["o"],
          needle="strictly between 0 and 1"),
        C("check --ensemble --alpha 1", "check", "--ensemble", "{box}/E8", "{box}/E8", "--alpha", "1", "--out", o, out=["o"],
          needle="strictly between 0 and 1"),
        C("check --ensemble --alpha 2", "check", "--ensemble", "{box}/E8", "{box}/E8", "--alpha", "2", "--out", o, out=["o"],
          needle="strictly between 0 and 1"),
        C("check --ensemble 3 runs against 5", "check", "--ensemble", "{box}/E3", "{box}/E5", "--out", o, out=["o"],
          needle="no difference can be detected"),
        C("check --ensemble of another scene", "check", "--ensemble", "{box}/E8", "{box}/E8_other", "--out", o, out=["o"],
          needle="not all of one scene"),
        C("bench --out a user's folder", "bench", "speed", "--quick", "--out", "{box}/mine", needle="not empty"),
        C("bench --out a user's folder --force", "bench", "speed", "--quick", "--out", "{box}/mine", "--force",
          needle="did not write"),
        C("bench --out a file", "bench", "speed", "--quick", "--out", "{box}/afile"),
        C("no command",),
        C("unknown command", "frobnicate"),
    ]
    return cases


def _api_cases():
    def sim():
        return triclast.new_simulation(triclast.solid(3, 3))

    def ran_out():
        s = triclast.new_simulation(triclast.solid(3, 3), draws=[0.5], effects=["removal", "falling"])
        triclast.iterate(s, 5)

    calls = {
        "remove_one unknown id": lambda: triclast.remove_one(sim(), tid=99999),
        "remove_one bool id": lambda: triclast.remove_one(sim(), tid=True),
        "move_one direction X": lambda: triclast.move_one(sim(), 1, "X"),
        "move_one direction 7": lambda: triclast.move_one(sim(), 1, 7),
        "move_one unknown id": lambda: triclast.move_one(sim(), 999, "D"),
        "fall_one bad id": lambda: triclast.fall_one(sim(), tid="a"),
        "split_one negative id": lambda: triclast.split_one(sim(), -1),
        "enqueue unknown id": lambda: triclast.enqueue(sim(), 10**9),
        "layer_porosities n=0": lambda: measures.layer_porosities(triclast.solid(3, 3), n=0),
        "layer_porosities n=-1": lambda: measures.layer_porosities(triclast.solid(3, 3), n=-1),
        "slice_porosities n=0": lambda: measures.slice_porosities(triclast.solid(3, 3), n=0),
        "porosity of None": lambda: measures.porosity(triclast.solid(3, 3), None),
        "grading of 5": lambda: measures.grading(triclast.solid(3, 3), 5),
        "empty region": lambda: measures.subsample(triclast.solid(3, 3), 0.9, 0.1),
        "load_scene bogus=1": lambda: load_scene(None, bogus=1),
        "Simulation seed -5": lambda: Simulation(triclast.solid(), seed=-5),
        "Simulation seed 1.5": lambda: Simulation(triclast.solid(), seed=1.5),
        "Simulation seed text": lambda: Simulation(triclast.solid(), seed="a"),
        "new_simulation seed -5": lambda: triclast.new_simulation(triclast.solid(), seed=-5),
        "new_simulation scene + seed": lambda: triclast.new_simulation(Scene(), seed=3),
        "new_simulation sample 5": lambda: triclast.new_simulation(5),
        "new_simulation effects 5": lambda: triclast.new_simulation(triclast.solid(), effects=5),
        "new_simulation effects flying": lambda: triclast.new_simulation(triclast.solid(), effects=["flying"]),
        "new_simulation draws 1.5": lambda: triclast.new_simulation(triclast.solid(), draws=[1.5]),
        "new_simulation draws text": lambda: triclast.new_simulation(triclast.solid(), draws=["x"]),
        "new_simulation draws 2**60": lambda: triclast.new_simulation(triclast.solid(), draws=[2**60]),
        "new_simulation fracture m=-1": lambda: triclast.new_simulation(triclast.solid(), effects=["falling", "fracture"],
                                                                        fracture={"m": -1}),
        "new_simulation fracture key": lambda: triclast.new_simulation(triclast.solid(), effects=["falling", "fracture"],
                                                                       fracture={"zz": 1}),
        "replayed stream runs out": ran_out,
        "iterate -1": lambda: triclast.iterate(sim(), -1),
        "iterate 1.5": lambda: triclast.iterate(sim(), 1.5),
        "compress without fracture": lambda: triclast.compress(sim()),
        "solid 1 x 1": lambda: triclast.solid(1, 1),
        "solid pattern x": lambda: triclast.solid(3, 3, "x"),
        "hand_made None": lambda: triclast.hand_made(4, 4, None),
        "hand_made constraint id never used": lambda: triclast.hand_made(4, 4, [((1, 0), (1, 1), (0, 0))], constraints={0: (5, 5, 5)}),
        "state[unknown]": lambda: triclast.solid(3, 3)[99999],
        "Scene m tiny": lambda: Scene(m=1e-300),
        "new_simulation fracture m=-1 without the effect": lambda: triclast.new_simulation(
            triclast.solid(), effects=["falling"], fracture={"m": -1}),
        "new_simulation fracture key without the effect": lambda: triclast.new_simulation(
            triclast.solid(), effects=["falling"], fracture={"zz": 1}),
        "draw_sample color_by bogus": lambda: triclast.plot.draw_sample(triclast.solid(3, 3), color_by="bogus"),
        "State.add degenerate": lambda: State(4, 4).add((1, 1, 1, 1, 1, 1)),
        "State.add legs of 2": lambda: State(4, 4).add((2, 0, 2, 2, 0, 0)),
        "State scale -3": lambda: State(4, 4, scale=-3),
        "contacts eps=-1": lambda: triclast.diagnostics.contacts(triclast.solid(3, 3), 0, eps=-1),
        "plot.save x.bogus": lambda: triclast.plot.save(triclast.plot.draw_sample(triclast.solid(3, 3)), "x.bogus"),
        "ensemble_compare alpha 0": lambda: __import__("triclast.golden.ensemble_check", fromlist=["x"]).ensemble_compare(
            [], [], alpha=0),
        "load_state a bad hash": None,  # filled in by the test (needs the sandbox)
        "checkpoint.load garbage": None,
    }
    type_errors = {  # a wrong type at the public function: TypeError naming the argument
        "State.add Fraction coordinates": lambda: State(4, 4).add((Fraction(1), 0, 1, 1, 0, 0)),
        "State.add float coordinates": lambda: State(4, 4).add((1.0, 0, 1, 1, 0, 0)),
        "load_scene 123": lambda: load_scene(123),
        "load_state None": lambda: triclast.io.load_state(None),
    }
    return ([Case(f"api {k}", call=v) for k, v in calls.items()]
            + [Case(f"api {k}", call=v, extra={"error": TypeError}) for k, v in type_errors.items()])


CASES = _cli_cases() + _api_cases()


def test_the_corpus_is_big_enough():
    assert len(CASES) >= 150, len(CASES)
    assert len({c.name for c in CASES}) == len(CASES), "two cases share a name"


def _fmt(argv, box):
    return [a.replace("{box}", str(box)) for a in argv]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_hostile_input_ends_cleanly_and_touches_nothing_else(case, box, capsys, monkeypatch):
    monkeypatch.chdir(box / "work")
    allowed = {box / rel for rel in case.out}
    for p in allowed:
        if p.is_dir():
            shutil.rmtree(p)
        elif p.exists():
            p.unlink()
    before = _tree(box)
    capsys.readouterr()
    if case.call is not None or case.argv is None:
        from triclast.io import load_state

        fn = case.call
        if case.name == "api load_state a bad hash":
            fn = lambda: load_state(box / "states" / "hash.json")  # noqa: E731
        elif case.name == "api checkpoint.load garbage":
            fn = lambda: ckpt.load(box / "P_garbage" / "checkpoint.json")  # noqa: E731
        with pytest.raises(case.extra.get("error", TriclastError)) as info:
            fn()
        assert str(info.value).strip() and "\n" not in str(info.value)
    else:
        t0 = time.perf_counter()

        def hang(signum, frame):
            raise Hang(f"{case.name}: no answer after 60 s")

        old = signal.signal(signal.SIGALRM, hang)
        signal.alarm(60)  # a FIFO opened, a loop without end: the case fails instead of the suite hanging
        try:
            code = main(_fmt(case.argv, box))
        except SystemExit as exc:  # argparse's own errors
            code = exc.code
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)
        seconds = time.perf_counter() - t0
        err = capsys.readouterr().err
        assert code in case.codes, (code, err)
        assert "Traceback" not in err
        assert seconds < 30, f"took {seconds:.1f} s: options are checked before work starts"
        if code == 2:
            lines = [x for x in err.splitlines() if x.strip() and not x.startswith("usage:") and not x.startswith("  ")]
            assert lines and lines[-1].startswith("triclast: error: "), err
            assert len([x for x in lines if x.startswith("triclast: error")]) == 1, err
            if case.needle:
                assert case.needle in lines[-1], lines[-1]
    after = _tree(box)
    inside = lambda rel: any((box / rel) == p or p in (box / rel).parents for p in allowed)  # noqa: E731
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k) and not inside(k))
    assert not changed, f"touched outside its output folder: {changed[:5]}"
    for p in allowed:
        run = p / "run.json"
        if run.exists():
            d = json.loads(run.read_text())
            # a check that reached its verdict is complete; its report (below) says what the verdict is
            assert d["status"] != "complete" or d["command"] == "check"
        assert not (p / "golden.json").exists()
        rep = p / "report.json"
        if rep.exists():
            assert json.loads(rep.read_text()).get("status") != "agree"


# ---------------------------------------------------------------- signals
def _child(args, cwd):
    env = dict(os.environ, PYTHONPATH=SRC)
    return subprocess.Popen([sys.executable, "-m", "triclast", *args], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for_status(out, status, timeout=60):
    t0 = time.monotonic()
    wanted = {status} if isinstance(status, str) else set(status)
    while time.monotonic() - t0 < timeout:
        try:
            if json.loads((out / "run.json").read_text()).get("status") in wanted:
                return True
        except (OSError, ValueError):
            pass
        time.sleep(0.1)
    return False


@pytest.mark.parametrize("mode", [
    ["--accuracy", "stepping", "--step", "1/1099511627776", "--no-size-limit"],  # one sweep takes 2**40 steps
    ["--accuracy", "float-eps", "--eps", "1e300", "--no-size-limit"],            # triangles pass through each other
])
def test_sigterm_stops_a_run_stuck_inside_one_iteration(tmp_path, mode):
    out = tmp_path / "o"
    p = _child(["init", "--nx", "4", "--ny", "4", "--iterations", "1000", "--out", str(out), "--quiet", *mode], tmp_path)
    try:
        # float-eps may stop by itself (the replenishment guard) before any signal
        assert _wait_for_status(out, ("running", "failed"))
        time.sleep(1.0)
        t0 = time.monotonic()
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=30)
        waited = time.monotonic() - t0
    finally:
        if p.poll() is None:
            p.kill()
    # the run either stops by itself (the runaway guard) or at the grace period
    assert p.returncode in (2, 130), err
    assert "Traceback" not in err
    assert waited < 20
    run = json.loads((out / "run.json").read_text())
    assert run["status"] in ("interrupted", "failed")
    if run["status"] == "interrupted":
        assert not (out / "state.json").exists() or run.get("iterations_done") is not None


def test_second_sigterm_stops_at_once(tmp_path):
    out = tmp_path / "o"
    p = _child(["init", "--nx", "4", "--ny", "4", "--iterations", "1000", "--out", str(out), "--quiet",
                "--accuracy", "stepping", "--step", "1/1099511627776", "--no-size-limit"], tmp_path)
    try:
        assert _wait_for_status(out, "running")
        time.sleep(1.0)
        p.send_signal(signal.SIGTERM)
        time.sleep(0.3)
        t0 = time.monotonic()
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=30)
        waited = time.monotonic() - t0
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130 and waited < 3, err
    assert "is marked 'interrupted'" in err
    assert json.loads((out / "run.json").read_text())["status"] == "interrupted"


def test_sigkill_leaves_a_folder_that_reads_as_died(tmp_path):
    from triclast.runfolder import read_status

    out = tmp_path / "o"
    p = _child(["init", "--nx", "4", "--ny", "4", "--iterations", "1000000", "--out", str(out), "--quiet"], tmp_path)
    try:
        assert _wait_for_status(out, "running")
        assert read_status(out) == "running"
        p.kill()
        p.wait(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert json.loads((out / "run.json").read_text())["status"] == "running"  # what the dead process left
    assert read_status(out) == "died"
    # --force may replace it: every file it wrote is listed in its run.json
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "2", "--out", str(out), "--force", "--quiet"]) == 0
    assert read_status(out) == "complete"


def test_sigint_before_any_folder_says_so(tmp_path):
    from triclast.golden import suite

    p = _child(["golden", "--suite", str(tmp_path / "s"), "--quiet"], tmp_path)
    t0 = time.monotonic()
    while not (tmp_path / "s" / suite.names()[0]).exists() and time.monotonic() - t0 < 60:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode in (130, 0), err
    if p.returncode == 130:
        assert "Traceback" not in err and "nothing was left half-written" in err
    for g in (tmp_path / "s").iterdir():  # every set written is whole
        if not g.name.startswith("."):
            assert (g / "golden.json").exists()
