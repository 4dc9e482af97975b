"""The engine author's kit (issue 16): an outside engine can reproduce triclast from the docs alone.

- docs/vectors/triclast-vectors.json is what examples/engine-author/make_vectors.py
  writes today (it can never drift from the engine);
- the C reference client examples/engine-author/triclast_ref.c, compiled with
  the system compiler, reproduces the whole built-in golden suite from the
  files alone (stream R14, hashes R20, replay R3-R6, R9, R12) and the vectors;
- it reports an edited drop, an edited draw or an edited split vertex as
  FAIL (the vertex at the split), reads a version-1 set whose splits carry
  no vertices, and reports an unreadable folder as one line with exit
  status 2.

Without a C compiler the C tests are skipped, unless the environment variable
CI is set: then they fail.
"""

import hashlib
import importlib.util
import json
import os
import shutil
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
KIT = ROOT / "examples" / "engine-author"
VECTORS = ROOT / "docs" / "vectors" / "triclast-vectors.json"
CFLAGS = ["-std=c11", "-O2", "-Wall", "-Wextra", "-pedantic"]


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))


def _triclast(*args, **kw):
    return subprocess.run([sys.executable, "-m", "triclast", *args], env=_env(), capture_output=True, text=True,
                          check=True, **kw)


# ------------------------------------------------------------ the test vectors
def test_vectors_file_is_what_make_vectors_writes():
    spec = importlib.util.spec_from_file_location("make_vectors", KIT / "make_vectors.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    text = mod.build()  # also asserts the written-down PCG64 against numpy
    assert VECTORS.read_text() == text, "docs/vectors/triclast-vectors.json is stale: run examples/engine-author/make_vectors.py"
    doc = json.loads(text)
    assert doc["pcg64"]["multiplier"] == "0x2360ED051FC65DA44385DF649FCCF645"
    assert any(c["text"] == "0 0 1/1 0/1 1/1 1/1 0/1 0/1\n" for c in doc["canonical"]["cases"])
    assert any(c["float64_rounds_up"] for c in doc["removal"]["cases"])


# ------------------------------------------------------------- the C client
@pytest.fixture(scope="module")
def client(tmp_path_factory):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        if os.environ.get("CI"):
            pytest.fail("no C compiler (cc or gcc) on a CI machine: the engine author's kit is untested")
        pytest.skip("no C compiler (cc or gcc); set CI to make this a failure")
    exe = tmp_path_factory.mktemp("cclient") / "triclast-ref"
    proc = subprocess.run([cc, *CFLAGS, "-o", str(exe), str(KIT / "triclast_ref.c"), str(KIT / "sha256.c")],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "warning" not in proc.stderr, proc.stderr
    return exe


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    out = tmp_path_factory.mktemp("goldens")
    _triclast("golden", "--suite", str(out), "--quiet")  # deep-fractions among them: coordinates beyond 64 bits
    return out


def _run(client, *args):
    return subprocess.run([str(client), *map(str, args)], capture_output=True, text=True, timeout=60)


def test_c_client_reproduces_the_whole_suite(client, suite):
    listed = {line.split()[0] for line in _triclast("golden", "--list").stdout.splitlines() if line.strip()}
    folders = {p.name for p in suite.iterdir() if p.is_dir()}
    assert listed and listed == folders and "deep-fractions" in folders
    for name in sorted(folders):
        proc = _run(client, suite / name)
        lines = proc.stdout.splitlines()
        assert proc.returncode == 0, f"{name}:\n{proc.stdout}\n{proc.stderr}"
        assert proc.stderr == ""
        assert lines and all(line.startswith("ok   ") for line in lines), f"{name}:\n{proc.stdout}"
        manifest = json.loads((suite / name / "golden.json").read_text())
        text = proc.stdout
        if manifest["pcg64"]["state"] is None:  # a scripted stream: the tape is the stream
            assert f"stream: {manifest['run']['draws']} draws of a scripted stream" in text
        else:
            assert f"stream: {manifest['run']['draws']} draws match" in text
        assert f"events: {manifest['run']['events']} replayed" in text
        for snap in manifest["snapshots"]:
            assert f"snapshot {snap['step']} at event {snap['event']}: replayed hash" in text
        assert f"final state at event {manifest['run']['events']}: replayed hash {manifest['run']['sha256'][:12]}" in text


def test_c_client_checks_the_vectors(client):
    proc = _run(client, "--vectors", VECTORS)
    lines = proc.stdout.splitlines()
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert len(lines) >= 10 and all(line.startswith("ok   ") for line in lines), proc.stdout


def _copy_with(suite, tmp_path, rel, edit):
    """A copy of paper-20 with file *rel* edited by *edit* and golden.json's checksum fixed up."""
    from triclast import golden

    d = tmp_path / "paper-20"
    shutil.copytree(suite / "paper-20", d)
    lines = (d / rel).read_text().splitlines(keepends=True)
    k, lines[k] = edit(lines)
    data = "".join(lines)
    (d / rel).write_text(data)
    man = json.loads((d / "golden.json").read_text())
    man["files"][rel] = hashlib.sha256(data.encode()).hexdigest()
    (d / "golden.json").write_text(json.dumps(man, indent=1) + "\n")
    golden.load(d)  # the edited folder still loads: only the numbers are wrong
    return d, k


def test_c_client_reports_an_edited_drop(client, suite, tmp_path):
    def edit(lines):
        k = next(i for i, line in enumerate(lines) if json.loads(line)["k"] == "move")
        ev = json.loads(lines[k])
        ev["drop"] = str(Fraction(ev["drop"]) + Fraction(1, 2))
        return k, json.dumps(ev, separators=(",", ":")) + "\n"

    d, k = _copy_with(suite, tmp_path, "events.jsonl", edit)
    proc = _run(client, d)
    assert proc.returncode == 1, proc.stdout
    fails = [line for line in proc.stdout.splitlines() if line.startswith("FAIL ")]
    assert any(line.startswith(f"FAIL events: 1 of 243 inconsistent; first event {k}: move") for line in fails), proc.stdout
    assert any(line.startswith("FAIL snapshot ") for line in fails), proc.stdout
    assert any(line.startswith("FAIL final state") for line in fails), proc.stdout
    assert "ok   stream:" in proc.stdout and proc.stdout.splitlines()[-1].startswith("FAIL ")


def test_c_client_reports_an_edited_draw(client, suite, tmp_path):
    def edit(lines):
        k = next(i for i, line in enumerate(lines) if json.loads(line)["purpose"] == "diagonal")
        row = json.loads(lines[k])
        row["b"] ^= 1
        row["u"] = row["b"] * 2.0**-53
        return k, json.dumps(row, separators=(",", ":")) + "\n"

    d, k = _copy_with(suite, tmp_path, "tape.jsonl", edit)
    proc = _run(client, d)
    assert proc.returncode == 1, proc.stdout
    assert f"FAIL stream: 1 of 1920 draws differ; first draw {k}: PCG64 gives b = " in proc.stdout, proc.stdout
    assert "ok   events: 243 replayed" in proc.stdout  # the log itself is untouched


def test_r04_c_client_reports_an_edited_split_vertex_at_the_split(client, suite, tmp_path):
    def edit(lines):
        k = next(i for i, line in enumerate(lines) if json.loads(line)["k"] == "split")
        ev = json.loads(lines[k])
        x = Fraction(ev["vertices"][1][0]) + Fraction(1, 2)
        ev["vertices"][1][0] = f"{x.numerator}/{x.denominator}"
        return k, json.dumps(ev, separators=(",", ":")) + "\n"

    d, k = _copy_with(suite, tmp_path, "events.jsonl", edit)
    proc = _run(client, d)
    assert proc.returncode == 1, proc.stdout
    assert f"FAIL events: 1 of 243 inconsistent; first event {k}: split into " in proc.stdout, proc.stdout
    assert "child B has Px = " in proc.stdout
    # the states are untouched: only the log's claim about the children is wrong
    assert not any(line.startswith(("FAIL snapshot", "FAIL final")) for line in proc.stdout.splitlines()), proc.stdout


def test_c_client_reads_a_version_1_set_whose_splits_carry_no_vertices(client, suite, tmp_path):
    d = tmp_path / "v1"
    shutil.copytree(suite / "paper-20", d)
    text = "".join(json.dumps({k: v for k, v in json.loads(line).items() if k != "vertices"}, separators=(",", ":")) + "\n"
                   for line in (d / "events.jsonl").read_text().splitlines())
    (d / "events.jsonl").write_text(text)
    man = json.loads((d / "golden.json").read_text())
    man["version"] = 1
    man["files"]["events.jsonl"] = hashlib.sha256(text.encode()).hexdigest()
    (d / "golden.json").write_text(json.dumps(man, indent=1) + "\n")
    proc = _run(client, d)
    assert proc.returncode == 0 and "triclast-golden version 1, contract 1" in proc.stdout, proc.stdout


def test_the_kit_works_from_a_copy_of_its_folder(tmp_path):
    """make, make vectors and make suite in a copy of examples/engine-author, outside the checkout (issue 25)."""
    make = shutil.which("make")
    cc = shutil.which("cc") or shutil.which("gcc")
    if make is None or cc is None:
        if os.environ.get("CI"):
            pytest.fail("no make or C compiler on a CI machine: the engine author's kit is untested")
        pytest.skip("no make or C compiler")
    kit = tmp_path / "my-engine"
    shutil.copytree(KIT, kit, ignore=shutil.ignore_patterns("triclast-ref", "goldens", "*.o"))
    # the defaults, as documented: triclast on the PATH, the vectors written here (no checkout beside the copy)
    dry = subprocess.run([make, "-n", "suite", "vectors"], cwd=kit, capture_output=True, text=True, check=True).stdout
    assert "triclast golden --suite goldens --force --quiet" in dry
    assert "make_vectors.py --out triclast-vectors.json" in dry and "--vectors triclast-vectors.json" in dry
    env = _env()
    python = [f"PYTHON={sys.executable}", f"TRICLAST={sys.executable} -m triclast", f"CC={cc}"]
    for target in ("triclast-ref", "vectors"):
        proc = subprocess.run([make, target, *python], cwd=kit, capture_output=True, text=True, env=env, timeout=600)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    assert json.loads((kit / "triclast-vectors.json").read_text()) == json.loads(VECTORS.read_text())
    assert "ok   pcg64 seed" in proc.stdout
    proc = subprocess.run([make, "suite", *python, f"SUITE={tmp_path / 'goldens'}"], cwd=kit, capture_output=True, text=True,
                          env=env, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr
    assert proc.stdout.count("checks passed") == len(list((tmp_path / "goldens").iterdir())) > 20


def test_c_client_refuses_an_unreadable_folder_in_one_line(client, tmp_path):
    proc = _run(client, tmp_path / "nowhere")
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "nowhere/golden.json" in proc.stderr, proc.stderr
    (tmp_path / "cut").mkdir()
    (tmp_path / "cut" / "golden.json").write_text('{"format": "triclast-golden", "version": 1, ')
    proc = _run(client, tmp_path / "cut")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "invalid JSON" in proc.stderr, proc.stderr
