"""triclast view colours a load-paths run by load (issue 24): the page's loads are the golden tape's, frame by frame."""

from fractions import Fraction
from pathlib import Path

import pytest

from test_view_browser import browser, open_page  # noqa: F401  # the fixture and the page reader of the browser tests
from triclast import golden, view
from triclast.golden import suite
from triclast.scene import Scene

CAVE = Path(__file__).parent.parent / "examples" / "engine-author" / "load-paths-cave.toml"


@pytest.fixture(scope="module")
def cave(tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "cave"
    golden.generate(Scene.from_toml(CAVE), out)
    return golden.load(out)


def expected_loads(g, frame):
    """{id: load} of the pass under way at *frame*: its fracture draws carry the pass's first event (<= frame)."""
    rows = [r for r in g.draws.rows if r["purpose"] == "fracture" and r["event"] <= frame]
    if not rows:
        return None
    last = rows[-1]["event"]
    return {str(r["subject"]): float(Fraction(r["load"])) for r in rows if r["event"] == last}


def test_page_holds_the_loads_only_for_a_load_paths_run(cave, tmp_path):
    text = view.page(cave.path)
    assert '"ld":[' in text and 'id="c-load-box" hidden' in text     # shown by the script when a run has loads
    other = tmp_path / "fs"
    golden.generate(suite.scene("random-4x4-s0"), other)
    assert '"ld":' not in view.page(other)


def test_page_loads_are_the_tapes_frame_by_frame(browser, cave, tmp_path):  # noqa: F811  # the imported fixture
    page = view.write(cave.path, tmp_path / "view.html")
    passes = sorted({r["event"] for r in cave.draws.rows if r["purpose"] == "fracture"})
    frames = [passes[0], passes[0] + 1, passes[len(passes) // 2] + 2, len(cave.events)]
    exact, status, _ = open_page(browser, page, "events=" + ",".join(map(str, frames)) + "&ids=all", tmp_path)
    assert len(exact) == len(frames)
    for frame, dump in zip(frames, exact):
        run = dump["runs"][0]
        want = expected_loads(cave, frame)
        got = {k: v for k, v in run.get("loads", {}).items()}
        # every triangle present at the pass start has its load; the children of the pass's splits have none yet
        assert got == {k: v for k, v in want.items() if k in run["triangles"]}, frame
    assert any(v == 0 for dump in exact for v in dump["runs"][0]["loads"].values())   # the cave's debris
