"""The golden suite catches every mistake of the catalogue, at its true first divergence (issue 25).

tests/mutants.py holds the engine-author mistakes as mutant engines, each
named after the rule it breaks.  Every mutant writes its candidate for
every suite set; here:

- the tests' faithful engine (the same harness, nothing broken) writes every
  golden set's own files and the checker agrees with them;
- on every set, ``triclast check`` reports the mutant's true first
  divergence (found by plain comparison, record by record) as the first,
  or AGREE when the mutant's files are the golden set's: no false alarm, no
  misplaced verdict;
- every mutant is caught by at least two suite sets;
- the planted bugs the issue names (R before L, R15's tolerance tenfold, a
  float64 midpoint, float64 coordinates after a fall, a float floor(u n))
  are caught at the record that holds the mistake: the diagonal draw, the
  fracture draw, the split, the move, the removal draw;
- a mistake of order alone (children listed B first or swapped, vacating in descending
  id, a stack for the unstable list, splits in descending id, settling after
  each split) gets an order hint naming the rule it breaks wherever it is
  caught;
- a triangle blocked at the start and listed anyway, a float64 floor(u n),
  a removal of the id k, a blocker or constraint that is not the smallest
  id (R9), a triangle listed twice (R10) get hints that name the cause wherever they are caught, and no
  other mistake gets those hints;
- the catalogue holds at least 25 mistakes, each named by its rule, and a
  crash of a mutant engine is one of triclast's own errors (never a bug of
  the harness);
- docs/checking-an-engine.md shows the kill matrix the catalogue gives.

The goldens are generated once and every mutant's run shares them (and,
for a mistake of only one phase, the golden run's other phase).
"""

import re
from pathlib import Path

import pytest

import mutants
import triclast.errors

DOC = Path(__file__).resolve().parents[1] / "docs" / "checking-an-engine.md"


@pytest.fixture(scope="module")
def matrix(tmp_path_factory):
    root = tmp_path_factory.mktemp("mutants")
    return mutants.kill_matrix(mutants._goldens(root / "goldens"), root / "candidates")


def test_the_catalogue_names_each_mistake_by_its_rule():
    names = [m.name for m in mutants.MUTANTS]
    assert len(names) >= 25 and len(set(names)) == len(names)
    for m in mutants.MUTANTS:
        assert re.fullmatch(r"R\d+", m.rule) and m.name.startswith(m.rule + "-"), m.name
        assert m.mistake and m.phase in ("run", "compression", "initialisation"), m.name


def test_the_faithful_engine_writes_every_golden_set(matrix):
    row = matrix.cells[mutants.FAITHFUL.name]
    assert set(row) == set(matrix.sets)
    for name, cell in row.items():
        assert cell.truth is None and cell.status == "agree" and not cell.crash, (name, cell)


def test_the_checker_reports_every_true_first_divergence_and_no_false_one(matrix):
    wrong = []
    for mutant, row in matrix.cells.items():
        for name, cell in row.items():
            if cell.truth is None:
                if cell.status != "agree":
                    wrong.append((mutant, name, "false alarm", cell.status, cell.first, cell.what))
            elif not cell.caught:
                wrong.append((mutant, name, "truth", cell.truth, "reported", cell.status, cell.first, cell.what))
    assert not wrong, "\n".join(map(str, wrong))


def test_every_mutant_is_caught_by_at_least_two_suite_sets(matrix):
    for m in mutants.MUTANTS:
        caught = [name for name, cell in matrix.cells[m.name].items() if cell.caught]
        assert len(caught) >= 2, (m.name, caught)


#: the planted bugs issue 25 names and the record that holds each mistake, where the suite must catch it
AT_THE_CAUSE = {
    "R8-right-before-left": r"draw \d+ \(diagonal\): outcome differs",
    "R15-tolerance-tenfold": r"draw \d+ \(fracture\): (c|outcome) differs",
    "R4-midpoint-float64": r"split of triangle \d+: vertices differ",
    "R2-float64-after-fall": r"move of triangle \d+: p differs",
    "R12-float-floor": r"draw \d+ \(remove\): outcome differs",
}


def test_the_issues_planted_bugs_are_caught_at_the_record_that_holds_the_mistake(matrix):
    for name, what in AT_THE_CAUSE.items():
        caught = {s: cell.what for s, cell in matrix.cells[name].items() if cell.caught}
        assert len(caught) >= 2, (name, caught)
        for s, w in caught.items():
            assert re.fullmatch(what, w), (name, s, w)


#: the mistakes of order alone (the same triangles taken in another order) and the rule the order hint names
ORDER_MISTAKES = {
    "R4-children-queued-B-first": "R4 lists child A before B",
    "R4-children-swapped": "R4 gives A = (M, P, Q) the next free id, then B = (M, R, P)",
    "R10-descending-vacate": "R10 appends what a removal or split vacates in ascending id",
    "R11-last-in-first-out": "R11 takes the unstable list first in, first out",
    "R17-descending-splits": "R17 splits the fractured triangles in ascending id",
    "R17-settle-each-split": "R17 splits every fractured triangle of the pass, and only then does the sample settle",
}


def test_a_mistake_of_order_gets_an_order_hint_naming_its_rule_wherever_it_is_caught(matrix):
    for name, rule in ORDER_MISTAKES.items():
        caught = {s: cell for s, cell in matrix.cells[name].items() if cell.caught}
        assert len(caught) >= 2, name
        for s, cell in caught.items():
            assert cell.order.startswith(("the same triangles in another order",
                                          "in the candidate's event log, the same triangles",
                                          "the same children in another order")), (name, s, cell.what)
            assert rule in cell.order, (name, s, cell.order)


#: mistakes whose cause the verdict's hint names, by what the hint says
CAUSE_HINTS = {
    "R11-blocked-listed-at-start": "and the candidate's rest says it was listed",
    "R12-float-floor": "floor(u n) computed in float64, where u n rounds up",
    "R12-remove-by-id": "R12 removes the k-th of the",
    "R9-largest-blocker": "R9 records the smallest id among the triangles that block it",
    "R10-duplicates-listed": "a triangle on the unstable list twice is settled twice",
}


def test_a_mistake_whose_cause_a_hint_names_gets_it_wherever_it_is_caught_and_no_other_does(matrix):
    for name, row in matrix.cells.items():
        for s, cell in row.items():
            for mistake, words in CAUSE_HINTS.items():
                if name == mistake and cell.caught:
                    assert words in cell.hint, (name, s, cell.what, cell.hint)
                else:
                    assert words not in cell.hint, (name, s, cell.what, cell.hint)


def test_a_mutant_engine_crashes_only_with_triclasts_own_errors(matrix):
    known = {c.__name__ for c in vars(triclast.errors).values() if isinstance(c, type) and issubclass(c, Exception)}
    for mutant, row in matrix.cells.items():
        for name, cell in row.items():
            assert not cell.crash or cell.crash.split(":")[0] in known, (mutant, name, cell.crash)
            assert cell.status != "nothing written", (mutant, name, cell.crash)


def test_the_documented_kill_matrix_is_the_catalogues(matrix):
    page = DOC.read_text()
    a = page.index(mutants.MARK_BEGIN) + len(mutants.MARK_BEGIN)
    b = page.index(mutants.MARK_END)
    assert page[a:b] == mutants.matrix_markdown(matrix), "docs/checking-an-engine.md: run python tests/mutants.py --docs"
