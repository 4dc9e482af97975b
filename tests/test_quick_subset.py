"""The quick subset (`python3 -m pytest -m quick`, README) holds a test of every rule family (R1-R20 and after)."""

import re
from pathlib import Path

from conftest import QUICK

ROOT = Path(__file__).resolve().parents[1]


def _rules(entry):
    """The rules an entry of QUICK names: test_r01_r05_x.py is R1-R5, test_r13_x.py R13, ::test_r20_x R20."""
    out = set()
    for part in entry.split("::"):
        m = re.match(r"test_r(\d\d)(?:_r(\d\d))?_", part)
        if m:
            lo = int(m.group(1))
            out.update(range(lo, int(m.group(2) or lo) + 1))
    return out


def test_every_rule_family_has_a_quick_test():
    covered = set().union(*map(_rules, QUICK))
    assert covered >= set(range(1, 21)), f"no quick test of R{sorted(set(range(1, 21)) - covered)}"


def test_every_rule_file_has_a_quick_test():
    # a family added later (test_r21_r27_load_paths.py) joins the subset with its file
    quick_files = {entry.split("::")[0] for entry in QUICK}
    rule_files = {p.name for p in (ROOT / "tests").glob("test_r[0-9][0-9]_*.py")}
    assert rule_files <= quick_files, f"no quick test of {sorted(rule_files - quick_files)}"


def test_every_quick_entry_exists():
    for entry in QUICK:
        name, _, test = entry.partition("::")
        path = ROOT / "tests" / name
        assert path.exists(), entry
        assert not test or re.search(rf"^def {test}\(", path.read_text(), re.M), entry


def test_the_readme_names_the_quick_subset():
    assert "python3 -m pytest -m quick" in (ROOT / "README.md").read_text()
