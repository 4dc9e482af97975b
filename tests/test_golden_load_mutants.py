"""Golden sets of load-path runs catch a wrong load rule, at its true first divergence (issue 24).

tests/load_mutants.py holds the mistakes of R21-R26 as mutant engines; each
writes its candidate for every load-path set (the engine authors' cave, and
suite scenes run with ``stress = "load-paths"``).  Here:

- the faithful engine writes every load-path set's own files;
- ``triclast check`` reports each mutant's true first divergence as the
  first (no false alarm, no misplaced verdict);
- every mutant but the equivalent one is caught by at least two sets, and
  the equivalent one (shares by raw contact length) by none, as R23's
  decision says;
- a fair-share golden set cannot tell a load mutant from the faithful
  engine: the effect is not attached there, which is why the load-path
  sets exist;
- docs/model.md shows the kill matrix the catalogue gives.
"""

from pathlib import Path

import pytest

import load_mutants
import mutants

DOC = Path(__file__).resolve().parents[1] / "docs" / "model.md"


@pytest.fixture(scope="module")
def matrix(tmp_path_factory):
    return load_mutants.load_matrix(tmp_path_factory.mktemp("load-mutants"))


def test_the_faithful_engine_writes_every_load_path_set(matrix):
    row = matrix.cells[mutants.FAITHFUL.name]
    assert set(row) == set(load_mutants.LOAD_SETS)
    for name, cell in row.items():
        assert cell.truth is None and cell.status == "agree" and not cell.crash, (name, cell)


def test_the_load_path_sets_record_loads():
    # what makes them load-path sets: the scene asks for the rule
    from triclast.golden import suite
    from triclast.scene import Scene

    assert Scene.from_toml(load_mutants.CAVE).stress_rule == "load-paths"
    assert all(suite.scene(n).stress_rule == "fair-share" for n in load_mutants.LOAD_SETS[1:])


def test_the_checker_reports_every_true_first_divergence_and_no_false_one(matrix):
    wrong = []
    for mutant, row in matrix.cells.items():
        for name, cell in row.items():
            if cell.truth is None:
                if cell.status != "agree":
                    wrong.append((mutant, name, "false alarm", cell.status, cell.first, cell.what))
            elif not cell.caught:
                wrong.append((mutant, name, "truth", cell.truth, "reported", cell.status, cell.first, cell.what))
            assert not cell.crash, (mutant, name, cell.crash)
    assert not wrong, "\n".join(map(str, wrong))


def test_every_load_mutant_is_caught_by_at_least_two_load_path_sets(matrix):
    for m in load_mutants.LOAD_MUTANTS:
        caught = [name for name, cell in matrix.cells[m.name].items() if cell.caught]
        if m.name in load_mutants.EQUIVALENT:
            assert caught == [], (m.name, caught)
        else:
            assert len(caught) >= 2, (m.name, caught)


def test_the_catalogue_names_each_mistake_by_its_rule():
    names = [m.name for m in load_mutants.LOAD_MUTANTS]
    assert len(set(names)) == len(names) >= 8
    for m in load_mutants.LOAD_MUTANTS:
        assert m.rule in {f"R{k}" for k in range(21, 28)} and m.name.startswith(m.rule + "-"), m.name
    assert set(load_mutants.EQUIVALENT) <= set(names)


def test_a_fair_share_set_cannot_see_a_load_mutant(tmp_path):
    from triclast import golden
    from triclast.golden import suite

    golden.generate(suite.scene("random-4x4-s0"), tmp_path / "g" / "random-4x4-s0")
    goldens = {"random-4x4-s0": golden.load(tmp_path / "g" / "random-4x4-s0")}
    m = mutants.kill_matrix(goldens, tmp_path / "c", load_mutants.LOAD_MUTANTS)
    for name, row in m.cells.items():
        assert row["random-4x4-s0"].truth is None and row["random-4x4-s0"].status == "agree", name


def test_the_documented_load_kill_matrix_is_the_catalogues(matrix):
    page = DOC.read_text()
    a = page.index(load_mutants.MARK_BEGIN) + len(load_mutants.MARK_BEGIN)
    b = page.index(load_mutants.MARK_END)
    assert page[a:b] == load_mutants.matrix_markdown(matrix), "docs/model.md: run python tests/load_mutants.py --docs"
