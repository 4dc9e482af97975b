"""The built-in suite is what its documentation says it is (issue 16).

- docs/checking-an-engine.md's suite table is generated from the suite
  (triclast.golden.suite.markdown_table), so it cannot drift;
- every number a scene's description states (iterations, passes, the
  sample's size, the triangles it stops at, the deepest generation) is what
  the run does;
- a hand-made scene's golden.json names one size, W = sample.width and
  H = sample.height, and no nx/ny (R5, R12); a fresh row of a hand-made
  sample with replenishment has W squares, exactly as the solid array's.
"""

import json
import re
from pathlib import Path

import pytest

from triclast import golden
from triclast.golden import suite
from triclast.scene import Scene

DOC = Path(__file__).resolve().parents[1] / "docs" / "checking-an-engine.md"


def test_the_documented_suite_table_is_the_suite():
    text = DOC.read_text()
    assert suite.markdown_table() in text, "docs/checking-an-engine.md: paste triclast.golden.suite.markdown_table() over the suite table"
    assert text.count("| name | what it tests |") == 1


@pytest.fixture(scope="module")
def sets(tmp_path_factory):
    root = tmp_path_factory.mktemp("suite")
    out = {}
    for name in suite.names():
        golden.generate(suite.scene(name), root / name, name=name)
        out[name] = golden.load(root / name)
    return out


def claims(text):
    """The numbers a description states, by what they count."""
    found = {}
    for pattern, key in [(r"(\d+) iterations", "iterations"), (r"(\d+) passes", "passes"),
                         (r"stops at (\d+)", "triangles"), (r"generations down to (\d+)", "max_generation"),
                         (r"holds (\d+) triangles or more", "at_least")]:
        m = re.search(pattern, text)
        if m:
            found[key] = int(m.group(1))
    m = re.search(r"(\d+) x (\d+)", text)
    if m:
        found["size"] = (int(m.group(1)), int(m.group(2)))
    m = re.search(r"seed (\d+)", text)
    if m:
        found["seed"] = int(m.group(1))
    # every number in the text is one of these claims (rule numbers and the 45-degree slope aside)
    stated = [int(n) for n in re.findall(r"(?<![R\d])\d+(?![\d-])", text)]
    values = [v for v in found.values() if isinstance(v, int)] + list(found.get("size", ()))
    assert sorted(stated) == sorted(values), f"a number in {text!r} is no claim the test checks"
    return found


def test_every_number_in_a_description_is_what_the_run_does(sets):
    checked = 0
    for name, g in sets.items():
        c = claims(suite.describe(name))
        run = g.run
        for key in ("iterations", "passes", "triangles", "max_generation"):
            if key in c:
                assert run[key] == c[key], (name, key, run[key], c[key])
                checked += 1
        if "at_least" in c:
            assert run["stop"] == "triangles" and g.scene.max_triangles == c["at_least"] <= run["triangles"], name
            checked += 1
        if "size" in c:
            assert (g.start.data["width"], g.start.data["height"]) == c["size"], name
            checked += 1
        if "seed" in c:
            assert g.seed == c["seed"], name
            checked += 1
    assert checked >= 25


def test_r05_r12_a_hand_made_scene_names_one_size(sets):
    for name in ("slide-hypotenuse", "corner-on-corner", "wrap-around"):
        g = sets[name]
        sample = g.manifest["scene"]["sample"]
        assert "nx" not in sample and "ny" not in sample, name
        assert (sample["width"], sample["height"]) == (g.start.data["width"], g.start.data["height"]), name
        assert Scene.from_dict(g.manifest["scene"]).W == sample["width"]


def _halves(i, j):
    # R5's "/" split of square (i, j): lower then upper, in the order of its ids
    return [{"p": [i + 1, j], "q": [i + 1, j + 1], "r": [i, j]}, {"p": [i, j + 1], "q": [i, j], "r": [i + 1, j + 1]}]


def test_r12_a_fresh_row_of_a_hand_made_sample_has_width_squares(tmp_path):
    """A hand-made copy of the solid 3 x 2 array runs exactly as the array: its rows have W = width squares.

    nx and ny in the same [sample] play no part (older golden sets hold them).
    """
    tris = [t for j in range(2) for i in range(3) for t in _halves(i, j)]
    run = {"run": {"seed": 5, "iterations": 12}, "effects": {"fracture": False}}
    hand = Scene.from_dict({"sample": {"width": 3, "height": 2, "nx": 7, "ny": 9, "triangles": tris}, **run})
    solid = Scene.from_dict({"sample": {"nx": 3, "ny": 2}, **run})
    golden.generate(hand, tmp_path / "hand")
    golden.generate(solid, tmp_path / "solid")
    gh, gs = golden.load(tmp_path / "hand"), golden.load(tmp_path / "solid")
    adds = [e for e in gh.events if e["k"] == "add"]
    assert adds and all(len(e["ids"]) == 2 * 3 for e in adds)
    assert gh.events == gs.events and gh.final.sha256 == gs.final.sha256
    sample = json.loads((tmp_path / "hand" / "golden.json").read_text())["scene"]["sample"]
    assert sample.keys() == {"width", "height", "pattern", "triangles"}
