"""The built-in suite is what its documentation says it is (issue 16).

- docs/checking-an-engine.md's suite table is generated from the suite
  (triclast.golden.suite.markdown_table), so it cannot drift;
- every number a scene's description states (iterations, passes, the
  sample's size, the triangles it stops at, the deepest generation) is what
  the run does;
- a hand-made scene's golden.json names one size, W = sample.width and
  H = sample.height, and no nx/ny (R5, R12); a fresh row of a hand-made
  sample with replenishment has W squares, exactly as the solid array's;
- the sets built to catch a mistake hold what they are built around
  (issue 25): diagonal draws with both sides free (R8), gaps just inside
  and outside the tolerance (R15), coordinates and splits beyond float64
  (R2, R4), removal draws where float64's floor(u n) is not R12's index,
  a first pass at R18's limit; deep-fractions is the engine author's
  scene file.
"""

import json
import re
from fractions import Fraction
from pathlib import Path

import pytest

from test_kernel_mutants import dist2
from triclast import golden
from triclast.golden import suite
from triclast.kernel.sweep import L, R
from triclast.scene import Scene

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "checking-an-engine.md"


def test_the_documented_suite_table_is_the_suite():
    text = DOC.read_text()
    assert suite.markdown_table() in text, "docs/checking-an-engine.md: paste triclast.golden.suite.markdown_table() over the suite table"
    assert text.count("| name | what it tests |") == 1


@pytest.fixture(scope="module")
def sets(tmp_path_factory):
    root = tmp_path_factory.mktemp("suite")
    out = {}
    for name in suite.names():
        suite.generate(name, root / name)
        out[name] = golden.load(root / name)
    return out


def claims(text):
    """The numbers a description states, by what they count."""
    found = {}
    for pattern, key in [(r"(\d+) iterations", "iterations"), (r"(\d+) passes", "passes"),
                         (r"stops at (\d+)", "triangles"), (r"generations down to (\d+)", "max_generation"),
                         (r"holds (\d+) triangles or more", "at_least"),
                         (r"(\d+) diagonal draws with both L and R free", "both_free"), (r"one (?:triangle )?of (\d+)", "first_n"),
                         (r"(\d+) fresh rows in its first iteration", "rows_first")]:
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
    stated = [int(n) for n in re.findall(r"(?<![A-Za-z\d])\d+(?![\d-])", text)]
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
        if "both_free" in c:
            assert both_sides_free(g) == c["both_free"], name
            checked += 1
        if "rows_first" in c:
            end = next(i for i, e in enumerate(g.events) if e["k"] == "iteration")
            assert sum(e["k"] == "add" for e in g.events[:end]) == c["rows_first"], name
            checked += 1
        if "first_n" in c:
            first = next(e for e in g.events if e["k"] == "pass")
            assert (first["n"], first["fractures"]) == (c["first_n"], 1), name
            checked += 1
    assert checked >= 40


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


# ------------------------------------------------ the sets built to catch a mistake (issue 25)
def both_sides_free(g):
    """The diagonal draws (R8 step 3) taken when both diagonals are free: the draw alone decides the side."""
    rp = g.replayer()
    rows = [r for r in g.draws.rows if r["purpose"] == "diagonal"]
    n = k = 0
    for i in range(len(g.events) + 1):
        while k < len(rows) and rows[k]["event"] == i:
            t = rp.state[rows[k]["subject"]]
            n += rp.falling.maxfall(t, L)[0] > 0 and rp.falling.maxfall(t, R)[0] > 0
            k += 1
        if i < len(g.events):
            rp.apply(g.events[i])
    return n


def test_r15_tolerance_gaps_are_just_inside_and_just_outside(sets):
    """Each pair's exact squared distance against eps**2 min(d)**2 is what its C says, and both sides are there."""
    g = sets["tolerance-gaps"]
    eps = g.scene.eps
    st = g.start.state()
    W = st.W
    c = {r["subject"]: r["c"] for r in g.draws.rows if r["purpose"] == "fracture" and r["event"] == g.draws.rows[0]["event"]}
    ratios = []
    for a in range(0, len(st), 2):
        t, u = st[a], st[a + 1]
        ct = [x for p in t.vertices() for x in p]
        cu = [x for p in u.vertices() for x in p]
        d2 = min(dist2(ct, cu, ox) for ox in (-W, 0, W))
        tol2 = eps**2 * Fraction(1, 2 ** max(t.r, u.r))  # (eps min(d))**2, d**2 = 2**-r
        ratios.append(d2 / tol2)
        assert c[a] == c[a + 1] == (1 if d2 <= tol2 else 0), (a, float(d2 / tol2), c[a], c[a + 1])
    inside = [r for r in ratios if r <= 1]
    outside = [r for r in ratios if r > 1]
    # just inside and just outside (within 10 % in distance), ten times out (50-100 in squares)
    assert max(inside) > Fraction(81, 100) and min(outside) < Fraction(121, 100)
    assert any(50 < r <= 100 for r in outside)
    # the last pair touches across the seam only: through an image
    t, u = st[len(st) - 2], st[len(st) - 1]
    ct, cu = ([x for p in v.vertices() for x in p] for v in (t, u))
    assert dist2(ct, cu, 0) > eps**2 and min(dist2(ct, cu, W), dist2(ct, cu, -W)) <= eps**2


@pytest.mark.parametrize("name", ["tolerance-gaps", "tolerance-blocks"])
def test_r15_the_first_pass_has_contacts_just_inside_and_just_outside_the_tolerance(sets, name):
    """At the start of the first pass, C with the tolerance eps differs from C with 0.95 eps (a contact just inside),
    with 1.05 eps (one just outside) and with 10 eps; in tolerance-blocks the triangles concerned have C >= 3, so
    their C_eff, stress and Pf hang on it (R15, R16)."""
    from triclast.effects.coordination import Coordination

    g = sets[name]
    at = next(r["event"] for r in g.draws.rows if r["purpose"] == "fracture")
    st = g.state_at(at)
    eps = g.scene.eps

    def c(f):
        return Coordination(st, eps * f, incremental=False).update()

    base = c(1)
    assert base == {r["subject"]: r["c"] for r in g.draws.rows if r["purpose"] == "fracture" and r["event"] == at}
    for f in (Fraction(95, 100), Fraction(105, 100), 10):
        assert c(f) != base, (name, f)
    if name == "tolerance-blocks":
        moved = {t for t, n in c(10).items() if n != base[t]} | {t for t, n in c(Fraction(95, 100)).items() if n != base[t]}
        assert moved and min(base[t] for t in moved) >= 3


def test_r02_r04_deep_sets_need_more_than_float64(sets):
    for name in ("deep-fracture", "deep-fracture-random"):
        g = sets[name]
        assert not g.run["float64_exact"] and g.run["scale"] >= 60, name
        kids = [Fraction(x) for e in g.events if e["k"] == "split" for v in e["vertices"] for x in v]
        assert any(float(x) != x for x in kids), name  # a child's exact vertex float64 cannot hold
        moves = [Fraction(x) for e in g.events if e["k"] == "move" for x in e["p"]]
        assert any(float(x) != x for x in moves), name  # and a fall's
    assert not sets["deep-fractions"].run["float64_exact"] and sets["deep-fractions"].run["scale"] >= 100


def test_deep_fractions_is_the_engine_authors_scene_file(sets):
    toml = Scene.from_toml(ROOT / "examples" / "engine-author" / "deep-fractions.toml")
    assert toml.to_dict() == suite.scene("deep-fractions").to_dict()


def test_r12_rounding_removals_are_where_float64_rounds_up(sets):
    for name in ("rounding-removals", "rounding-removals-backslash"):
        g = sets[name]
        assert g.manifest["pcg64"] == {"state": None, "inc": None}, name  # scripted: the tape is the stream
        rows = [r for r in g.draws.rows if r["purpose"] == "remove"]
        assert len(rows) == g.run["iterations"]
        for r in rows:
            b, n = r["b"], r["subject"]
            if n & (n - 1):  # no power of two: u * n can round
                assert int(b * 2.0**-53 * n) != (b * n) >> 53, (name, r)
        assert sum(bool(r["subject"] & (r["subject"] - 1)) for r in rows) >= len(rows) - 1


def test_r18_a_first_pass_exactly_at_the_limit_does_not_complete_the_level(sets):
    for name in ("ramp-boundary", "ramp-boundary-backslash"):
        first = next(e for e in sets[name].events if e["k"] == "pass")
        assert 50 * first["fractures"] == first["n"] and not first["level_complete"], name


def test_golden_names_a_scripted_suite_set_and_records_its_stream(tmp_path):
    from triclast.cli import main

    assert main(["golden", "rounding-removals", "--out", str(tmp_path / "a"), "--quiet"]) == 0
    suite.generate("rounding-removals", tmp_path / "b")
    assert (tmp_path / "a" / "tape.jsonl").read_text() == (tmp_path / "b" / "tape.jsonl").read_text()
    assert json.loads((tmp_path / "a" / "golden.json").read_text())["pcg64"]["state"] is None
