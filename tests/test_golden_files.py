"""Golden sets: every file kind round-trips, generation is deterministic, the reader refuses bad files.

R14 (the PCG64 state and the tape replay the run), R20 (state hashes), and
the golden format of docs/formats.md.
"""

import json
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from triclast import golden
from triclast.cli import main
from triclast.errors import InvariantError, StateFormatError
from triclast.io import state_hash, state_to_dict
from triclast.rng import Stream
from triclast.scene import Scene

SMALL = dict(nx=4, ny=3, iterations=12, seed=5, passes=6)


@pytest.fixture(scope="module")
def gdir(tmp_path_factory):
    out = tmp_path_factory.mktemp("golden") / "g"
    golden.generate(Scene(**SMALL), out)
    return out


def test_generation_is_byte_identical(tmp_path, gdir):
    golden.generate(Scene(**SMALL), tmp_path / "again")
    a = {p.relative_to(gdir): p.read_bytes() for p in sorted(gdir.rglob("*")) if p.is_file()}
    b = {p.relative_to(tmp_path / "again"): p.read_bytes() for p in sorted((tmp_path / "again").rglob("*")) if p.is_file()}
    assert a.keys() == b.keys() and a == b
    assert {"golden.json", "tape.jsonl", "events.jsonl", "curves.json", "state.json", "start.json"} <= {str(p) for p in a}


def test_r14_pcg64_state_and_tape_replay_the_draws(gdir):
    g = golden.load(gdir)
    s = Stream(state=g.pcg64)
    assert [s.bits("x", None) for _ in range(len(g.draws))] == g.draws.bits()
    assert np.array_equal(g.draws.u, np.array(g.draws.bits(), dtype=np.float64) * 2.0**-53)
    # the PCG64 state is the one numpy's SeedSequence makes from the seed
    assert g.pcg64 == Stream(g.seed).initial_state
    assert set(g.draws.purpose) == {"remove", "diagonal", "fracture"}


def test_every_file_kind_round_trips(gdir):
    g = golden.load(gdir)
    # manifest: the scene read back writes the same scene
    assert g.scene.to_dict() == g.manifest["scene"]
    # tape and event log: reading and writing the lines again gives the same bytes
    for name, rows in (("tape.jsonl", g.draws.rows), ("events.jsonl", g.events)):
        text = "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in rows)
        assert text == (gdir / name).read_text()
    # states: each snapshot rebuilt as a State writes the same file
    for snap in list(g.snapshots.values()) + [g.final, g.start]:
        st = snap.state()
        d = state_to_dict(st)
        assert state_hash(st) == snap.sha256 == d["sha256"]
        assert d["triangles"] == snap.data["triangles"]
        assert snap.coords.shape == (len(st), 6) and snap.float64_exact
    assert json.loads((gdir / "curves.json").read_text()) == g.curves


def test_event_log_replays_to_every_snapshot_and_the_final_state(gdir):
    g = golden.load(gdir)
    rp = g.replayer()
    marks = sorted((s.event, s) for s in g.snapshots.values())
    for ev_index, snap in marks:
        rp.run(g.events, ev_index)
        assert state_hash(rp.state) == snap.sha256, snap.step
    rp.run(g.events)
    assert state_hash(rp.state) == g.final.sha256


def test_moves_carry_exact_drops_blockers_and_positions(gdir):
    g = golden.load(gdir)
    moves = [e for e in g.events if e["k"] == "move"]
    assert moves and all(re.fullmatch(r"-?\d+/\d+", e["drop"]) for e in moves)
    assert all(e["blocker"] == -1 or isinstance(e["blocker"], int) for e in moves)
    assert all(Fraction(e["drop"]) > 0 for e in moves)
    kinds = {e["k"] for e in g.events}
    assert {"remove", "move", "rest", "iteration", "split", "pass"} <= kinds


def test_replayer_refuses_a_falsified_drop(gdir):
    g = golden.load(gdir)
    events = [dict(e) for e in g.events]
    i = next(k for k, e in enumerate(events) if e["k"] == "move")
    events[i]["drop"] = golden.frac(Fraction(events[i]["drop"]) + Fraction(1, 4))
    with pytest.raises(InvariantError, match=f"event {i}: triangle {events[i]['id']} moves"):
        g.replayer().run(events)


def test_r04_split_events_carry_the_children_as_they_are_made(gdir):
    """Format version 2: a split's ``vertices`` are its children A, B (R4, normalised by R3), in the state's row form."""
    g = golden.load(gdir)
    assert g.version == golden.GOLDEN_VERSION == 2
    rp = g.replayer()
    splits = 0
    for ev in g.events:
        rp.apply(ev)
        if ev["k"] == "split":
            splits += 1
            a, b = ev["children"]
            for kid, v in zip((a, b), ev["vertices"]):
                t = rp.state[kid]
                assert [golden.frac(x) for p in t.vertices() for x in p] == v and 0 <= Fraction(v[0]) < g.scene.W
                assert t.r == rp.state[a].r  # both of generation r + 1
    assert splits


def test_replayer_refuses_a_falsified_split_vertex(gdir):
    g = golden.load(gdir)
    events = [dict(e) for e in g.events]
    i = next(k for k, e in enumerate(events) if e["k"] == "split")
    kids = [list(v) for v in events[i]["vertices"]]
    kids[0][1] = golden.frac(Fraction(kids[0][1]) + Fraction(1, 2**60))
    events[i]["vertices"] = kids
    with pytest.raises(InvariantError, match=f"event {i}: triangle {events[i]['id']} splits into A = "):
        g.replayer().run(events)


def test_a_version_1_set_is_still_read_and_checked(tmp_path, gdir, capsys):
    """Version 1 (splits without vertices) reads as it always did, and checks against a version-2 candidate."""
    old = _copy(gdir, tmp_path / "v1")
    text = "".join(json.dumps({k: v for k, v in json.loads(line).items() if k != "vertices"}, separators=(",", ":")) + "\n"
                   for line in (old / "events.jsonl").read_text().splitlines())
    (old / "events.jsonl").write_text(text)
    man = json.loads((old / "golden.json").read_text())
    man["version"] = 1
    man["files"]["events.jsonl"] = golden.format.sha256_text(text)
    (old / "golden.json").write_text(json.dumps(man))
    g1 = golden.load(old)
    assert g1.version == 1 and all("vertices" not in e for e in g1.events if e["k"] == "split")
    assert _cli("check", old, gdir, "--out", tmp_path / "o") == 0
    out = capsys.readouterr().out
    assert "AGREE" in out and "split vertices (this golden set is of format version 1, whose splits carry none)" in out
    # a version-2 set still needs them
    bad = _copy(gdir, tmp_path / "v2-without")
    (bad / "events.jsonl").write_text(text)
    man["version"] = 2
    (bad / "golden.json").write_text(json.dumps(man))
    assert _cli("check", bad, gdir, "--out", tmp_path / "o2") == 2
    assert "(split) is missing key 'vertices'" in capsys.readouterr().err


def test_r04_a_wrong_split_is_caught_at_the_split(tmp_path, gdir):
    from triclast.golden import check

    g = golden.load(gdir)
    events = [dict(e) for e in g.events]
    i = next(k for k, e in enumerate(events) if e["k"] == "split")
    events[i]["vertices"] = events[i]["vertices"][::-1]  # A and B swapped
    cand = tmp_path / "c"
    cand.mkdir()
    (cand / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.first.event == i and rep.first.what == f"split of triangle {events[i]['id']}: vertices differ"
    assert not rep.first.decision  # a number, like a move's p


def test_r17_fracture_draws_carry_c_and_pf(gdir):
    g = golden.load(gdir)
    fr = [r for r in g.draws.rows if r["purpose"] == "fracture"]
    first_pass = [r for r in fr if "s" in r]
    assert first_pass and all("pf" in r for r in fr if "s" not in r)
    # the first pass fractures exactly the triangle of the smallest stress (R17)
    broke = [r for r in first_pass if r["outcome"]]
    assert len(broke) == 1 and broke[0]["s"] == min(r["s"] for r in first_pass)
    # later passes: outcome is u < Pf
    assert all(r["outcome"] == (r["u"] < r["pf"]) for r in fr if "pf" in r)


def _cli(*args):
    return main([str(a) for a in args])


def _copy(src, dst):
    import shutil

    shutil.copytree(src, dst)
    return dst


def test_truncated_golden_file_is_exit_2(tmp_path, gdir, capsys):
    bad = _copy(gdir, tmp_path / "bad")
    text = (bad / "events.jsonl").read_text()
    (bad / "events.jsonl").write_text(text[: len(text) // 2])
    assert _cli("check", bad, gdir, "--out", tmp_path / "o") == 2
    err = capsys.readouterr().err
    assert "events.jsonl" in err and "truncated" in err and err.count("\n") == 1


def test_wrong_version_is_exit_2(tmp_path, gdir, capsys):
    bad = _copy(gdir, tmp_path / "bad")
    man = json.loads((bad / "golden.json").read_text())
    man["version"] = 99
    (bad / "golden.json").write_text(json.dumps(man))
    assert _cli("check", bad, gdir, "--out", tmp_path / "o") == 2
    assert "golden format version 99 is not supported" in capsys.readouterr().err


def test_missing_manifest_key_is_exit_2(tmp_path, gdir, capsys):
    bad = _copy(gdir, tmp_path / "bad")
    man = json.loads((bad / "golden.json").read_text())
    del man["pcg64"]
    (bad / "golden.json").write_text(json.dumps(man))
    assert _cli("check", bad, gdir, "--out", tmp_path / "o") == 2
    assert "missing key 'pcg64'" in capsys.readouterr().err


def test_truncated_manifest_is_exit_2(tmp_path, gdir, capsys):
    bad = _copy(gdir, tmp_path / "bad")
    (bad / "golden.json").write_text((bad / "golden.json").read_text()[:100])
    assert _cli("check", bad, gdir, "--out", tmp_path / "o") == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_reader_names_a_bad_event(tmp_path, gdir):
    bad = _copy(gdir, tmp_path / "bad")
    lines = (bad / "events.jsonl").read_text().splitlines()
    i = next(k for k, line in enumerate(lines) if '"move"' in line)
    ev = json.loads(lines[i])
    del ev["drop"]
    lines[i] = json.dumps(ev)
    (bad / "events.jsonl").write_text("\n".join(lines) + "\n")
    with pytest.raises(StateFormatError, match="SHA-256 differs"):
        golden.load(bad)
    with pytest.raises(StateFormatError, match=f"event {i} \\(move\\) is missing key 'drop'"):
        golden.load(bad, verify=False)


def test_golden_command_writes_a_scene_file_and_refuses_a_full_folder(tmp_path, capsys):
    toml = tmp_path / "s.toml"
    toml.write_text('[sample]\nnx = 3\nny = 2\n[run]\niterations = 3\n[effects]\nfracture = false\n')
    assert _cli("golden", toml, "--seed", 9, "--out", tmp_path / "g", "--quiet") == 0
    g = golden.load(tmp_path / "g")
    assert g.seed == 9 and g.manifest["name"] == "s" and g.run["iterations"] == 3
    assert _cli("golden", toml, "--out", tmp_path / "g") == 2
    assert "not empty" in capsys.readouterr().err
    assert _cli("golden", "no-such-scene", "--out", tmp_path / "h") == 2
    assert "neither a scene file nor a built-in scene" in capsys.readouterr().err


def test_golden_seed_range_writes_an_ensemble(tmp_path):
    assert _cli("golden", "random-4x4-s0", "--seeds", "3:5", "--iterations", 4, "--passes", 2, "--out", tmp_path / "e", "--quiet") == 0
    seeds = [golden.load(p).seed for p in sorted((tmp_path / "e").iterdir())]
    assert seeds == [3, 4]


def test_python_m_triclast_golden_list():
    out = subprocess.run([sys.executable, "-m", "triclast", "golden", "--list"], capture_output=True, text=True,
                         env={"PYTHONPATH": str(Path(__file__).parents[1] / "src")})
    assert out.returncode == 0
    assert {"slide-hypotenuse", "corner-on-corner", "wrap-around", "fragment-cascade", "paper-20"} <= {
        line.split()[0] for line in out.stdout.splitlines()}


def test_golden_list_descriptions_start_in_one_column(capsys):
    # The longest suite name (27 characters) is wider than a fixed column; the descriptions must still align.
    assert _cli("golden", "--list") == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if line.strip()]
    starts = {len(line) - len(line.split(maxsplit=1)[1]) for line in lines}
    assert len(starts) == 1, starts
