"""triclast view in a real headless browser: the page's exact replay equals the engine's states.

The page is opened by Debian's chromium (``apt-get install chromium``;
.ci/run installs it) with ``--dump-dom``: the URL fragment tells it which
events to step to (``#events=a,b``), which keys to press and which
triangles to report, and it writes their exact coordinates into
``<pre id="exact">``.  Nothing is downloaded at test time.  Without a
browser these tests skip, except under CI (env CI set), where they fail.
"""

import html
import json
import os
import re
import shutil
import subprocess
import time
from fractions import Fraction

import pytest

from triclast import golden, view
from triclast.cli import main
from triclast.golden import check, suite
from triclast.kernel.sweep import DISPLACEMENT
from triclast.scene import Scene

BROWSER = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--window-size=1280,800"]


@pytest.fixture(scope="module")
def browser():
    if BROWSER is None:
        if os.environ.get("CI"):
            pytest.fail("no chromium on this machine: .ci/run must install it (apt-get install -y chromium)")
        pytest.skip("no chromium here (apt-get install chromium)")
    return BROWSER


def open_page(browser, page, fragment, tmp_path, budget=True, size=None, with_dom=False):
    """Load *page* at #fragment; returns (exact JSON, status attributes, seconds the browser took[, the DOM]).

    *size*: the window's "width,height" (default 1280,800); *with_dom*: also return the page's DOM as text.
    """
    prof = tmp_path / f"profile-{time.monotonic_ns()}"
    flags = [f for f in FLAGS if not (size and f.startswith("--window-size="))] + ([f"--window-size={size}"] if size else [])
    args = [browser, *flags, f"--user-data-dir={prof}"]
    if budget:
        args.append("--virtual-time-budget=20000")  # let the page's async hash check finish
    args += ["--dump-dom", f"file://{page}#{fragment}"]
    t0 = time.perf_counter()
    proc = subprocess.run(args, capture_output=True, text=True, timeout=120)
    seconds = time.perf_counter() - t0
    shutil.rmtree(prof, ignore_errors=True)
    dom = proc.stdout
    assert proc.returncode == 0 and "triclast-data" in dom, proc.stderr[-2000:]
    m = re.search(r'<pre id="exact"[^>]*>(.*?)</pre>', dom, re.S)
    exact = json.loads(html.unescape(m.group(1)))
    s = re.search(r'<div id="status"([^>]*)>', dom).group(1)
    status = {k: html.unescape(v) for k, v in re.findall(r'data-([a-z-]+)="([^"]*)"', s)}
    return (exact, status, seconds, dom) if with_dom else (exact, status, seconds)


def engine_rows(state):
    """{id: [r, "num/den" x 6]} of a State, as the page writes them."""
    return {str(t.id): [t.r] + [golden.frac(x) for p in t.vertices() for x in p] for t in state}


@pytest.fixture(scope="module")
def sets(tmp_path_factory):
    root = tmp_path_factory.mktemp("view")
    out = {}
    for name in ("wrap-around", "fragment-cascade", "paper-20"):
        golden.generate(suite.scene(name), root / name, name=name)
        out[name] = golden.load(root / name)
    return out


@pytest.mark.parametrize("name", ["wrap-around", "fragment-cascade", "paper-20"])
def test_page_replays_exactly_what_the_engine_did(browser, sets, name, tmp_path):
    g = sets[name]
    page = view.write(g.path, tmp_path / "view.html")
    n = len(g.events)
    kinds = {}
    for i, ev in enumerate(g.events):
        kinds.setdefault(ev["k"], i + 1)  # just after the first event of each kind
    at = sorted({0, 1, n // 3, n // 2, n - 1, n, *kinds.values()})
    exact, status, _ = open_page(browser, page, f"events={','.join(map(str, at))}&ids=all", tmp_path)
    assert status["verify"] == "ok" and int(status["verified"]) == len(g.snapshots) + 1, status
    assert status["inconsistent"] == ""
    rp = g.replayer()
    for frame, i in zip(exact, at):
        rp.run(g.events, i)
        got = frame["runs"][0]
        assert frame["event"] == i and got["event"] == i and got["broken"] is None
        assert got["triangles"] == engine_rows(rp.state), f"{name}: the page's state before event {i} differs from the engine's"


def test_wrapping_triangles_are_stored_as_R3_says(browser, sets, tmp_path):
    # wrap-around: a triangle crosses the seam; the page's P.x stays in [0, W) like the engine's
    g = sets["wrap-around"]
    page = view.write(g.path, tmp_path / "view.html")
    exact, _, _ = open_page(browser, page, f"events=0,{len(g.events)}&ids=all", tmp_path)
    start, final = (f["runs"][0]["triangles"] for f in exact)
    assert final == {str(k): [r] + [golden.frac(x) for x in c] for k, (r, c) in g.final.triangles.items()}
    for tris in (start, final):
        assert all(0 <= Fraction(row[1]) < g.scene.W for row in tris.values())
    # the triangle stored sticking out over x = W (R3): its Q or R is beyond the seam
    assert any(not 0 <= Fraction(x) <= g.scene.W for row in start.values() for x in (row[3], row[5])), "nothing sticks out over the seam"


def test_keys_and_search_step_through_a_triangle(browser, sets, tmp_path):
    g = sets["paper-20"]
    page = view.write(g.path, tmp_path / "view.html")
    tid = next(ev["id"] for ev in g.events if ev["k"] == "move")
    mine = [i for i, ev in enumerate(g.events) if ev.get("id") == tid or tid in ev.get("ids", []) or tid in ev.get("children", [])]
    assert len(mine) >= 3
    start = mine[0]
    _, st, _ = open_page(browser, page, f"event={start}&sel={tid}&keys=n,n,p,ArrowRight,ArrowRight,ArrowLeft", tmp_path)
    assert int(st["event"]) == mine[1] + 1 and st["sel"] == str(tid)
    keys = "Shift+ArrowRight,Shift+ArrowRight,Shift+ArrowLeft,End,Home"
    _, st, _ = open_page(browser, page, f"event={start}&sel={tid}&keys={keys}", tmp_path)
    assert int(st["event"]) == 0
    _, st, _ = open_page(browser, page, f"event={start}&sel={tid}&keys=Shift+ArrowRight,Shift+ArrowRight", tmp_path)
    assert int(st["event"]) == mine[2]
    # searching an id that does not exist yet jumps to its first event (it is made by a later add or split)
    late = max(t for t in g.final.triangles)
    first = next(i for i, ev in enumerate(g.events) if late in ev.get("ids", []) or late in ev.get("children", []))
    exact, st, _ = open_page(browser, page, f"event=0&search={late}", tmp_path)
    assert st["sel"] == str(late) and int(st["event"]) == first


def defective_copy(g, tmp_path):
    """A candidate folder: the golden log with one drop halved (the first diagonal move after a few events)."""
    events = [dict(ev) for ev in g.events]
    k = next(i for i, ev in enumerate(events) if ev["k"] == "move" and ev["dir"] != "D" and i > 20)
    events[k]["drop"] = golden.frac(Fraction(events[k]["drop"]) / 2)
    events[k].pop("blocker")
    events[k].pop("p")
    cand = tmp_path / "cand"
    cand.mkdir()
    (cand / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    return cand, k


def test_candidate_opens_at_the_checkers_divergence_with_both_versions(browser, sets, tmp_path):
    g = sets["fragment-cascade"]
    cand, k = defective_copy(g, tmp_path)
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.first.event == k and rep.first.what.endswith("drop differs")
    out = tmp_path / "cand.html"
    assert main(["view", str(g.path), "--candidate", str(cand), "--out", str(out), "--quiet"]) == 0
    tid = g.events[k]["id"]
    # as it opens: the divergence's event in both runs, its triangle selected
    exact, st, _ = open_page(browser, out, "", tmp_path)
    assert int(st["event"]) == rep.first.event and int(st["cand-event"]) == rep.first.index and st["sel"] == str(rep.first.triangle)
    before = g.state_at(k)
    assert exact["runs"][0]["triangles"][str(tid)] == engine_rows(before)[str(tid)] == exact["runs"][1]["triangles"][str(tid)]
    # one event later: golden moved by its drop, the candidate by half of it
    exact, st, _ = open_page(browser, out, f"events={k},{k + 1}&ids={tid}", tmp_path)
    after = g.state_at(k + 1)
    assert exact[1]["runs"][0]["triangles"][str(tid)] == engine_rows(after)[str(tid)]
    dx, dy = DISPLACEMENT["DLR".index(g.events[k]["dir"])]
    s = Fraction(g.events[k]["drop"]) / 2
    p, q, r = before[tid].vertices()
    moved = [x + dx * s if n % 2 == 0 else x + dy * s for n, x in enumerate([*p, *q, *r])]
    shift = (moved[0] // g.scene.W) * g.scene.W
    moved = [x - shift if n % 2 == 0 else x for n, x in enumerate(moved)]
    assert exact[1]["runs"][1]["triangles"][str(tid)] == [before[tid].r] + [golden.frac(x) for x in moved]
    assert exact[1]["runs"][0]["triangles"][str(tid)] != exact[1]["runs"][1]["triangles"][str(tid)]


def test_run_folder_and_recorded_simulation(browser, sets, tmp_path):
    # a run folder: start + events (+ tape, final state), no manifest
    g = sets["paper-20"]
    run = tmp_path / "run"
    run.mkdir()
    for f in ("start.json", "events.jsonl", "tape.jsonl", "state.json"):
        shutil.copy(g.path / f, run / f)
    (run / "scene.json").write_text(json.dumps(g.manifest["scene"]))
    page = view.write(run, tmp_path / "run.html")
    exact, st, _ = open_page(browser, page, f"event={len(g.events)}&ids=all", tmp_path)
    assert st["verify"] == "ok" and st["verified"] == "1"
    # a run folder's log is any engine's: the page checks every move's p and split's vertices, and they agree
    assert st["inconsistent"] == "" and re.search(r'"p": ?\[\[', page.read_text())
    assert exact["runs"][0]["triangles"] == {str(k): [r] + [golden.frac(x) for x in c] for k, (r, c) in g.final.triangles.items()}
    # a simulation with its event log, through the notebook function
    sc = Scene(nx=4, ny=4, seed=3, iterations=12, passes=3)
    sim = sc.build_simulation(events=True, tape=True)
    sim.initialise(sc.iterations)
    sim.compress(3)
    text = view.Viewer(sim)._repr_html_()
    assert text.startswith("<iframe srcdoc=")
    page = tmp_path / "sim.html"
    page.write_text(html.unescape(re.search(r'srcdoc="(.*?)" style=', text, re.S).group(1)))
    exact, st, _ = open_page(browser, page, f"event={len(sim.events)}&ids=all", tmp_path)
    assert st["verify"] == "ok"
    assert exact["runs"][0]["triangles"] == engine_rows(sim.state)


def test_a_long_run_stays_small_and_replays_exactly(browser, tmp_path):
    # its load time is printed, not asserted: a time is a benchmark's business (a loaded CI machine took 7.5 s)
    # >= 100,000 events: 6,300 initialisation iterations of the paper's sample, then 100 passes
    sc = Scene(nx=10, ny=10, seed=5, iterations=6300, passes=100)
    golden.generate(sc, tmp_path / "long", name="long")
    g = golden.load(tmp_path / "long")
    assert len(g.events) >= 100_000
    page = view.write(g.path, tmp_path / "long.html")
    size = page.stat().st_size
    assert size < 8e6, f"{size / 1e6:.1f} MB"
    last = len(g.events)
    mid = max(s.event for s in g.snapshots.values() if s.event < last)
    step = next(k for k, s in g.snapshots.items() if s.event == mid)
    exact, st, seconds = open_page(browser, page, f"events={mid},{last}&ids=all", tmp_path, budget=False)
    want = {str(k): [r] + [golden.frac(x) for x in c] for k, (r, c) in g.snapshots[step].triangles.items()}
    assert exact[0]["runs"][0]["triangles"] == want
    assert exact[1]["runs"][0]["triangles"] == {str(k): [r] + [golden.frac(x) for x in c] for k, (r, c) in g.final.triangles.items()}
    print(f"\nlong run: {last} events, {len(g.draws)} draws, page {size / 1e6:.2f} MB, in-page replay and first frame "
          f"{st['init-ms']} ms, browser start to DOM dump {seconds:.2f} s")


def tampered_copy(g, tmp_path, k, **changes):
    """A candidate folder: the golden log with event *k*'s keys changed (everything else the golden set's)."""
    events = [dict(ev) for ev in g.events]
    events[k].update(changes)
    cand = tmp_path / f"cand-{k}"
    cand.mkdir()
    (cand / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    return cand


def test_an_event_that_disagrees_with_itself_is_flagged_at_that_event(browser, sets, tmp_path):
    # a move whose p is not where its own drop takes P: replayed by its drop, flagged at that move (not only by the
    # hash banner, later)
    g = sets["fragment-cascade"]
    k = next(i for i, ev in enumerate(g.events) if ev["k"] == "move" and i > 20)
    px, py = (Fraction(x) for x in g.events[k]["p"])
    cand = tampered_copy(g, tmp_path, k, p=[golden.frac(px), golden.frac(py + Fraction(1, 2))])
    out = view.write(g.path, tmp_path / "p.html", candidate=cand)
    exact, st, _, dom = open_page(browser, out, f"events={k - 1},{k},{k + 1}", tmp_path, with_dom=True)
    assert st["inconsistent"] == f"candidate:{k}" and st["verify"] == "bad"
    assert f"candidate event {k} is not consistent with itself" in st["problems"]
    before, at, after = (frame["runs"][1]["inconsistent"] for frame in exact)
    assert before is None and after is None
    assert at.startswith(f"its p is ({golden.frac(px)}, {golden.frac(py + Fraction(1, 2))}), but its drop ")
    assert f"takes P to ({golden.frac(px)}, {golden.frac(py)})" in at
    assert all(frame["runs"][0]["inconsistent"] is None for frame in exact)  # the golden run agrees with itself
    # the banner says so as the page opens, and the event list marks the event
    banner = html.unescape(re.search(r'<div id="divergence"[^>]*>(.*?)</div>', dom, re.S).group(1))
    assert f"candidate event {k} (move {g.events[k]['id']} " in banner and "is not consistent with itself: its p is" in banner
    # a split whose children are not R4's: its vertices swapped, A for B
    j = next(i for i, ev in enumerate(g.events) if ev["k"] == "split")
    a, b = g.events[j]["vertices"]
    cand = tampered_copy(g, tmp_path, j, vertices=[b, a])
    out = view.write(g.path, tmp_path / "v.html", candidate=cand)
    exact, st, _ = open_page(browser, out, f"events={j}", tmp_path)
    assert st["inconsistent"] == f"candidate:{j}"
    assert exact[0]["runs"][1]["inconsistent"].startswith(f"its child A ({g.events[j]['children'][0]}) has the vertices ")


@pytest.mark.parametrize("name", ["paper-20", "fragment-cascade"])
def test_titles_labels_and_the_generation_legend_read_whole(browser, sets, name, tmp_path):
    g = sets[name]
    page = view.write(g.path, tmp_path / "view.html")
    # the events that draw tags: moves with a blocker, rests with their constraints, splits with their children;
    # the whole sample, and zoomed on each event's triangle
    tagged = [i for i, ev in enumerate(g.events) if (ev["k"] == "move" and ev.get("blocker", -1) >= 0)
              or ev["k"] in ("rest", "split")]
    tagged = tagged[:30] + tagged[-30:]
    for focus in ("", "&focus=1"):
        exact, st, _ = open_page(browser, page, f"events={','.join(map(str, tagged))}{focus}", tmp_path)
        assert len(exact) == len(tagged)
        for i, frame in zip(tagged, exact):
            assert frame["layout"]["titleCut"] == 0, f"event {i}: the panel's title is cut"
            assert frame["layout"]["overlaps"] == 0, f"event {i}{focus}: an id label lies under a tag: {frame['layout']['under']}"
    if name != "paper-20":
        return
    # the colours of the generations present, named
    gens = max(r for r, _ in g.final.triangles.values())
    assert gens >= 2 and exact[-1]["layout"]["legend"] == "generation r: " + " ".join(str(r) for r in range(gens + 1))
    # a generation-0 triangle's leg is 1, not 2^(-0/2)
    _, _, _, dom = open_page(browser, page, "event=0&sel=0", tmp_path, with_dom=True)
    sel = html.unescape(re.search(r'<div id="sel-info">(.*?)</div>', dom, re.S).group(1))
    assert "(generation 0, leg 1)" in sel and "2^(-0/2)" not in sel
    # the scale bar gives its length with its unit, d0
    bars = re.findall(r'<text class="legend" x="10" y="[\d.]+">([^<]*)</text>', dom)
    assert bars and all(re.fullmatch(r"(\d+|2\^-\d+) d\u2080", b) for b in bars), bars


def test_the_page_prints_as_one_page_of_the_screens_layout(browser, sets, tmp_path):
    # docs/img/view_*.pdf are the page printed (bench/view_figures.py): one 1400 x 820 px page (1050 x 615 pt), wide layout
    page = view.write(sets["fragment-cascade"].path, tmp_path / "v.html")
    pdf = tmp_path / "v.pdf"
    prof = tmp_path / "profile-print"
    proc = subprocess.run([browser, *FLAGS, f"--user-data-dir={prof}", "--virtual-time-budget=20000", "--no-pdf-header-footer",
                           f"--print-to-pdf={pdf}", f"file://{page}#event=383&focus=1"], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0 and pdf.exists(), proc.stderr[-2000:]
    body = pdf.read_bytes()
    boxes = re.findall(rb"/MediaBox \[0 0 ([\d.]+) ([\d.]+)\]", body)
    assert len(boxes) == 1 and [round(float(v)) for v in boxes[0]] == [1050, 615], boxes


def test_the_inline_viewer_keeps_its_panels_wide_in_a_notebook_column(browser, sets, tmp_path):
    # a notebook column is about 700 px: the side panel goes under the drawing, the two panels share the width
    g = sets["fragment-cascade"]
    cand, k = defective_copy(g, tmp_path)
    out = view.write(g.path, tmp_path / "cand.html", candidate=cand)
    _, st, _ = open_page(browser, out, "", tmp_path, size="700,760")
    assert int(st["panel-width"]) >= 300 and st["title-cut"] == "0", st
    _, st, _ = open_page(browser, out, "", tmp_path, size="1280,800")
    assert int(st["panel-width"]) >= 400 and st["title-cut"] == "0", st
