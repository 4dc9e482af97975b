"""triclast view without a browser: what goes into the page, where it comes from, and the command's errors."""

import json
import re
import shutil

import pytest

from triclast import golden, view
from triclast.cli import main
from triclast.errors import SceneError, StateFormatError
from triclast.golden import suite
from triclast.scene import Scene
from triclast.view import encode as pagemod
from triclast.view import source


def page_data(text):
    m = re.search(r'<script type="application/json" id="triclast-data">(.*?)</script>', text, re.S)
    return json.loads(m.group(1).replace("<\\/", "</"))


@pytest.fixture(scope="module")
def cascade(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "cascade"
    golden.generate(suite.scene("fragment-cascade"), out, name="fragment-cascade")
    return golden.load(out)


def test_the_page_is_self_contained(cascade):
    text = view.page(cascade.path)
    # nothing to fetch: no external script, style, image or frame
    assert not re.search(r'<(script|link|img|iframe)[^>]*\b(src|href)=', text)
    assert "http://" not in text.replace("http://www.w3.org/2000/svg", "") and "https://" not in text
    data = page_data(text)
    assert data["format"] == "triclast-view" and len(data["runs"]) == 1
    run = data["runs"][0]
    ev = run["events"]
    assert len(ev["k"]) == len(cascade.events) == len(ev["id"])
    assert len(ev["drop"]) == sum(e["k"] == "move" for e in cascade.events)
    assert len(ev["kids"]) == 2 * sum(e["k"] == "split" for e in cascade.events)
    assert len(run["tape"]["b"]) == len(cascade.draws)
    # the start: integers over one power of two, equal to the golden start
    st = run["start"]
    one = 2 ** st["scale"]
    for row in st["triangles"]:
        r, c = cascade.start.triangles[row[0]]
        assert row[1] == r and [int(v) for v in row[2:]] == [x * one for x in c]
    # the page checks its replay against every recorded state
    snapshots = sorted(cascade.snapshots.values(), key=lambda s: s.event)
    assert [c[2] for c in run["checks"]] == [s.sha256 for s in snapshots] + [cascade.final.sha256]


def test_big_numbers_and_script_text_are_safe():
    assert pagemod._int(2**53 - 1) == 2**53 - 1 and pagemod._int(2**60) == str(2**60) and pagemod._int(-(2**60)) == str(-(2**60))
    assert pagemod._script_safe('{"x": "</script><!--"}') == '{"x": "<\\/script><\\!--"}'
    # a float drop (a float engine's log) is still an exact dyadic number
    enc = pagemod.encode_events([{"k": "move", "id": 1, "dir": "L", "drop": 0.375}])
    assert enc["drop"] == ["3/8"] and enc["k"] == "L"
    with pytest.raises(StateFormatError, match="not a dyadic"):
        source.check_events([{"k": "move", "id": 1, "dir": "L", "drop": "1/3"}], "log")
    with pytest.raises(StateFormatError, match="unknown kind"):
        source.check_events([{"k": "jump", "id": 1}], "log")


def test_what_an_event_says_it_made_goes_to_the_page_to_be_checked(cascade, tmp_path):
    # a move's p and a split's vertices, exactly, for the page to check against its replay of the drop and the parent
    events = [{"k": "move", "id": 1, "dir": "L", "drop": "1/2", "p": [0.75, "1/4"]},
              {"k": "move", "id": 1, "dir": "D", "drop": "1"},                     # no claim
              {"k": "move", "id": 2, "dir": "R", "drop": "1", "p": ["x", 1]},        # unreadable: not claimed
              {"k": "split", "id": 3, "children": [4, 5], "vertices": [[0, 0, 1, 0, 0, 1], ["1/2", 0, 1, 1, 0, 0]]}]
    enc = pagemod.encode_events(events)
    assert enc["p"] == [["3/4", "1/4"], None, None]
    assert enc["vertices"] == [["0/1", "0/1", "1/1", "0/1", "0/1", "1/1", "1/2", "0/1", "1/1", "1/1", "0/1", "0/1"]]
    assert "p" not in pagemod.encode_events(events, claims=False)
    # a golden set's claims were checked by the replay that wrote it: its page carries none; a candidate's does
    assert "p" not in page_data(view.page(cascade.path))["runs"][0]["events"]
    cand = tmp_path / "cand"
    cand.mkdir()
    (cand / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in cascade.events))
    runs = page_data(view.page(cascade.path, candidate=cand))["runs"]
    moves = [e for e in cascade.events if e["k"] == "move"]
    assert "p" not in runs[0]["events"] and runs[1]["events"]["p"] == [[golden.frac(x) for x in e["p"]] for e in moves]
    assert len(runs[1]["events"]["vertices"]) == sum(e["k"] == "split" for e in cascade.events)


def test_a_simulation_with_events_gives_the_golden_sets_page():
    sc = Scene(nx=3, ny=3, seed=1, iterations=6, passes=2)
    files = golden.build_files(sc)
    sim = sc.build_simulation(events=True, tape=True)
    sim.initialise(sc.iterations)
    sim.compress(2)
    rd = source.from_simulation(sim)
    gold = [json.loads(line) for line in files["events.jsonl"].splitlines()]
    assert [{k: v for k, v in e.items() if k not in ("blocker", "p", "vertices")} for e in gold] == rd.events
    tape = [json.loads(line) for line in files["tape.jsonl"].splitlines()]
    assert [(t["b"], t["event"], t.get("c"), t.get("pf"), t.get("s")) for t in tape] == \
           [(d["b"], d["event"], d.get("c"), d.get("pf"), d.get("s")) for d in rd.draws]
    start = json.loads(files["start.json"])
    want = [[row[0], row[1]] + [int(x.split("/")[0]) for x in row[2:]] for row in start["triangles"]]
    assert pagemod.encode_start(rd.start, {})["triangles"] == want


def test_a_simulation_without_an_event_log_or_tape_is_told_what_it_lacks():
    sim = Scene(nx=3, ny=3, seed=0, iterations=2, fracture=False).build_simulation()
    with pytest.raises(SceneError, match="events=True"):
        source.from_simulation(sim)
    sim = Scene(nx=3, ny=3, seed=0, iterations=2, fracture=False).build_simulation(events=True)
    sim.initialise(2)
    rd = source.from_simulation(sim)
    assert rd.draws is None and any("tape=True" in n for n in rd.notes)
    assert rd.start == {t.id: (t.r, tuple(x for p in t.vertices() for x in p)) for t in Scene(nx=3, ny=3).build_state()}


def test_view_command_and_its_errors(cascade, tmp_path, capsys):
    out = tmp_path / "v.html"
    assert main(["view", str(cascade.path), "--out", str(out), "--event", "7", "--select", "3"]) == 0
    assert "MB; open it in a browser" in capsys.readouterr().out
    data = page_data(out.read_text())
    assert data["open"] == {"event": 7, "sel": 3}
    assert main(["view", str(tmp_path / "nope"), "--out", str(out)]) == 2
    assert "no such folder" in capsys.readouterr().err
    bare = tmp_path / "bare"
    bare.mkdir()
    shutil.copy(cascade.path / "events.jsonl", bare)
    assert main(["view", str(bare), "--out", str(out)]) == 2
    assert "no start.json" in capsys.readouterr().err
    assert main(["view", str(cascade.path), "--out", str(tmp_path)]) == 2
    assert main(["view", str(cascade.path), "--out", str(out), "--event", "x"]) == 2
    # a candidate needs a golden set and an event log
    cand = tmp_path / "cand"
    cand.mkdir()
    shutil.copy(cascade.path / "state.json", cand)
    assert main(["view", str(cascade.path), "--candidate", str(cand), "--out", str(out)]) == 2
    assert "no events.jsonl" in capsys.readouterr().err
    assert main(["view", str(bare), "--candidate", str(cand), "--out", str(out)]) == 2


def test_an_agreeing_candidate_says_so(cascade, tmp_path):
    cand = tmp_path / "same"
    cand.mkdir()
    for f in ("events.jsonl", "tape.jsonl", "state.json"):
        shutil.copy(cascade.path / f, cand)
    data = page_data(view.page(cascade.path, candidate=cand))
    assert data["divergence"] is None and "AGREE" in data["runs"][1]["notes"][0]
    assert data["runs"][1]["checks"] == [[len(cascade.events), "state.json", cascade.final.sha256]]


def test_notebook_helpers(cascade, tmp_path):
    v = view.Viewer(cascade.path, event=5)
    assert v._repr_html_().startswith("<iframe srcdoc=") and "triclast.view.Viewer" in repr(v)
    assert v.save(tmp_path / "n.html").read_text() == v.page()
    text = view.html(cascade, event=5).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    assert page_data(text)["open"]["event"] == 5
    with pytest.raises(SceneError, match="cannot view"):
        view.page(42)


def test_the_pages_assets_are_packaged():
    # CI tests the source tree; an installed triclast must carry the template, script and style too
    import fnmatch
    import tomllib
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    globs = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["triclast.view"]
    assets = [f.name for f in (root / "src" / "triclast" / "view").iterdir() if f.suffix in (".js", ".css", ".html")]
    assert sorted(assets) == ["template.html", "viewer.css", "viewer.js"]
    assert all(any(fnmatch.fnmatch(a, g) for g in globs) for a in assets)
