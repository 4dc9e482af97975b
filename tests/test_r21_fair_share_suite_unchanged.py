"""R21: the fair share is R16 as written, so the fair-share golden suite is what it was before load paths (issue 24).

Every suite set's R20 facts are pinned: the hash of every snapshot state
(with the draws taken before it) and every draw's 64-bit number, purpose,
subject and outcome.  These are format-independent (a golden format
version adds keys; it does not change a state or a draw).  The ten sets
marked below were generated with 39d6e65^, the commit before load paths,
and give the same digests: the suite written then and now differs only in
events.jsonl's split vertices and golden.json's version, format version 2
of b48b071 (issue 25).  A change of any digest is a change of R1-R20's
results, which load paths (and any later effect) must never make: if a
task changes R1-R20 on purpose, say so in its commit and pin the new
digest here.
"""

import hashlib
import json

import pytest

from triclast import golden
from triclast.golden import suite

PINNED = {
    "both-sides-free": "33bb28ac73658b0a",
    "both-sides-free-mirror": "f79249873197b184",
    "corner-on-corner": "93a0bc634e6d0549",  # also before load paths (39d6e65^)
    "deep-fractions": "4159c0dec0b0d37a",
    "deep-fracture": "a5fabcbc844abe2d",
    "deep-fracture-random": "672991c4dde741e5",
    "fragment-cascade": "042179f337981f28",  # also before load paths (39d6e65^)
    "paper-100": "3387da9a72a45e17",  # also before load paths (39d6e65^)
    "paper-20": "2bcd429084198d0e",  # also before load paths (39d6e65^)
    "paper-300": "bf6a0a5236b7691e",  # also before load paths (39d6e65^)
    "ramp-boundary": "5d17c4a8238d856e",
    "ramp-boundary-backslash": "0b7c294693c2f427",
    "random-4x4-s0": "626bc8a65b6d1317",  # also before load paths (39d6e65^)
    "random-4x4-s1": "7198c48772e97206",  # also before load paths (39d6e65^)
    "random-5x3-backslash": "17bba55041cd20c4",  # also before load paths (39d6e65^)
    "refill": "81fbf81ceddb9df7",
    "refill-backslash": "d91d2f1f2d53846d",
    "rounding-removals": "2624e0d009d5b52c",
    "rounding-removals-backslash": "e63d512731c97289",
    "slide-hypotenuse": "0eefd030985d2d3d",  # also before load paths (39d6e65^)
    "tolerance-blocks": "a845cbd0c870d0b2",
    "tolerance-gaps": "a66dbc466030cb1d",
    "wrap-around": "00164cbec18a427c",  # also before load paths (39d6e65^)
}


def r20_digest(g) -> str:
    """The first 16 hex digits of SHA-256 over the snapshots' (step, draws, R20 hash) and the draws' facts."""
    snaps = [(s["step"], s["draws"], s["sha256"]) for s in g.manifest["snapshots"]]
    draws = [(r["b"], r["purpose"], r["subject"], r["outcome"]) for r in g.draws.rows]
    return hashlib.sha256(json.dumps([snaps, draws]).encode()).hexdigest()[:16]


@pytest.mark.parametrize("name", sorted(PINNED))
def test_r21_the_fair_share_suite_set_is_unchanged(name, tmp_path):
    assert name in suite.names(), f"{name} left the suite: remove its pin"
    sc = suite.scene(name)
    assert sc.stress_rule == "fair-share" and "stress" not in sc.to_dict().get("fracture", {})
    suite.generate(name, tmp_path / name)
    g = golden.load(tmp_path / name)
    assert not any("load" in r for r in g.draws.rows)
    assert r20_digest(g) == PINNED[name], f"{name}: the R20 facts changed (a state or a draw of R1-R20)"
