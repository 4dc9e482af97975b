"""Engine-author mistakes in the load paths (R21-R26) as mutant engines, and their kill matrix (issue 24).

The catalogue of :mod:`mutants` (issue 25) breaks R1-R20 and is run on the
fair-share suite, where the load paths never run.  These mutants break the
load-paths stress rule the way an engine author plausibly breaks it, built
the same way (a kernel subclass, a :class:`LoadPaths` subclass the fracture
effect makes for the run, or the one function that holds R23's shares
patched for the run), and run on golden sets of load-path runs: the
hand-built cave of examples/engine-author/load-paths-cave.toml and suite
scenes with ``stress = "load-paths"`` (what ``triclast golden --suite
--stress load-paths`` writes).  A load-path set records every fracture
draw's exact load (R25, tape.jsonl ``load``), which ``triclast check``
compares exactly; a mistake that leaves every load right (R26's width)
shows in the decisions.

``R23-raw-length-shares`` is an *equivalent* mutant: shares in raw contact
length instead of its x-projection.  No model triangle has both a
horizontal and a 45-degree downward face, so the two rules give the same
fractions and the mutant is never caught; the test keeps that claim of
docs/model.md (R23's decision) true.

``python tests/load_mutants.py`` prints the kill matrix; ``--docs`` writes
it into docs/model.md (tests/test_golden_load_mutants.py keeps the page
equal to what the catalogue does).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path

if __name__ == "__main__":  # run as a script: the package from this checkout
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
    sys.path.insert(0, str(Path(__file__).resolve().parent))

import triclast.effects.fracture as fracture_module
import triclast.effects.loads as loads_module
from mutants import FAITHFUL, Matrix, Mutant, kill_matrix
from triclast.effects.loads import LOAD_PATHS, LoadPaths
from triclast.golden.read import Golden
from triclast.kernel.exact import ExactKernel
from triclast.kernel.support import face_x

__all__ = ["LOAD_MUTANTS", "EQUIVALENT", "LOAD_SETS", "load_goldens", "load_matrix", "matrix_markdown"]

_C = "compression"
_ZERO = Fraction(0)
_faithful_shares = loads_module._shares


# ------------------------------------------------------------------ R22: what a triangle rests on
class NoImageSupports(ExactKernel):
    """Supports are looked for in the plane only: nothing rests on an image across the seam."""

    def supports(self, state, t, pairs):
        return super().supports(state, t, [(b, ox) for b, ox in pairs if ox == 0])


# ------------------------------------------------------------------ R23: who carries what
def _equal_shares(rests):
    """Every contact takes 1/k, corners and flat faces alike."""
    return [(bid, Fraction(1, len(rests))) for bid, _ in rests]


def _corners_take_nothing(rests):
    """Only contacts of positive extent carry; a triangle resting on corners alone keeps its load."""
    return _faithful_shares(rests) if any(m for _, m in rests) else []


def _nothing_passed_on(rests):
    """A triangle keeps what it carries: the loads are the exposed widths alone."""
    return []


class RawLengthLoads(LoadPaths):
    """Shares in proportion to each contact's length, not its x-projection (a 45-degree face counts sqrt 2 its width).

    sqrt 2 stands here as any factor the diagonal faces get and the
    horizontal ones do not: 2, exactly representable.
    """

    def __init__(self, state, unit_weight=0.0, incremental=True, contacts=None):
        super().__init__(state, unit_weight, False, contacts)

    def _ask(self, t):
        super()._ask(t)
        base = face_x(t.c, 1, t.s[2])            # a horizontal bottom face: its contacts keep their length
        if base is not None and base[1] > base[0]:
            return
        rests = self.rests_on[t.id]
        if rests:
            # no horizontal bottom face: every face it rests on is a 45-degree one (or a corner)
            self.shares[t.id] = _faithful_shares([(bid, 2 * m) for bid, m in rests])


# ------------------------------------------------------------------ R24: the load at the top
class _FullUpdates(LoadPaths):
    """Every update from scratch, so that a changed exposure reaches every load (no incremental bookkeeping)."""

    def __init__(self, state, unit_weight=0.0, incremental=True, contacts=None):
        super().__init__(state, unit_weight, False, contacts)


class EqualExposure(_FullUpdates):
    """Every exposed triangle takes an equal part of the covered width, whatever its own exposed width."""

    def _expose(self):
        super()._expose()
        total = sum(self.exposed.values(), _ZERO)
        k = len(self.exposed)
        self.exposed = {tid: total / k for tid in self.exposed}


class RigidPlaten(_FullUpdates):
    """A rigid platen: the whole load sW enters through the highest exposed triangles (by their exposed widths)."""

    def _expose(self):
        super()._expose()
        tris = self.state.tris
        top = max(tris[tid].s[3] for tid in self.exposed)
        highest = {tid: e for tid, e in self.exposed.items() if tris[tid].s[3] == top}
        total = sum(highest.values(), _ZERO)
        self.exposed = {tid: e * self.state.W / total for tid, e in highest.items()}
        self.floor_exposed = _ZERO


# ------------------------------------------------------------------ R21, R26: the local stress
class FairShareFactors(_FullUpdates):
    """The loads are computed and recorded, but R16 is given the macroscopic stress: every factor 1."""

    def _propagate(self):
        super()._propagate()
        self.factors = dict.fromkeys(self.load, 1.0)


class LoadNotOverWidth(_FullUpdates):
    """The stress factor is the load itself, not the load over the triangle's width."""

    def _propagate(self):
        super()._propagate()
        self.factors = {tid: float(lam) for tid, lam in self.load.items()}


def _loads(cls):
    return ((fracture_module, "LoadPaths", cls),)


def _shares(fn):
    return ((loads_module, "_shares", fn),)


LOAD_MUTANTS: tuple[Mutant, ...] = (
    Mutant("R21-fair-share-decisions", "R21", "the loads recorded, but R16 given the macroscopic stress",
           patches=_loads(FairShareFactors), phase=_C),
    Mutant("R22-no-images", "R22", "nothing rests on an image across the seam", kernel=NoImageSupports, phase=_C),
    Mutant("R23-equal-shares", "R23", "every contact takes 1/k, corners and faces alike", patches=_shares(_equal_shares),
           phase=_C),
    Mutant("R23-corners-alone-hang", "R23", "a triangle on corners only passes nothing on",
           patches=_shares(_corners_take_nothing), phase=_C),
    Mutant("R23-raw-length-shares", "R23", "shares by contact length, not its x-projection",
           patches=_loads(RawLengthLoads), phase=_C),
    Mutant("R24-equal-exposure", "R24", "each exposed triangle takes an equal part of the top load",
           patches=_loads(EqualExposure), phase=_C),
    Mutant("R24-rigid-platen", "R24", "the top load enters only through the highest triangles",
           patches=_loads(RigidPlaten), phase=_C),
    Mutant("R25-not-passed-on", "R25", "a triangle keeps what it carries: loads are the exposed widths",
           patches=_shares(_nothing_passed_on), phase=_C),
    Mutant("R26-load-not-over-width", "R26", "the local stress is the load, not the load over the width",
           patches=_loads(LoadNotOverWidth), phase=_C),
)

#: mutants no set can catch, by the geometry of the model (the reason is the mutant's docstring and R23's decision)
EQUIVALENT = ("R23-raw-length-shares",)

#: the load-path golden sets: the engine-authors' cave, and suite scenes run with stress = "load-paths"
CAVE = Path(__file__).resolve().parents[1] / "examples" / "engine-author" / "load-paths-cave.toml"
LOAD_SETS = ("load-paths-cave", "fragment-cascade", "random-4x4-s0", "random-4x4-s1", "random-5x3-backslash",
             "tolerance-blocks")


def load_goldens(root: Path, names: Sequence[str] = LOAD_SETS) -> dict[str, Golden]:
    """The load-path golden sets of *names*, generated under *root*."""
    from triclast import golden
    from triclast.golden import suite
    from triclast.scene import Scene

    out = {}
    for name in names:
        sc = Scene.from_toml(CAVE) if name == "load-paths-cave" else suite.scene(name).replace(stress=LOAD_PATHS)
        golden.generate(sc, root / name, name=name)
        out[name] = golden.load(root / name)
    return out


def load_matrix(root: Path, names: Sequence[str] = LOAD_SETS) -> Matrix:
    """Every load mutant (and the faithful engine) on every load-path set of *names*, checked."""
    return kill_matrix(load_goldens(root / "goldens", names), root / "candidates", (FAITHFUL, *LOAD_MUTANTS))


def matrix_markdown(m: Matrix) -> str:
    """The load mutants' kill matrix as docs/model.md shows it."""
    head = "| mutant | mistake | " + " | ".join(str(k + 1) for k in range(len(m.sets))) + " | sets |"
    rows = [head, "|---|---|" + "---|" * len(m.sets) + "---|"]
    for mu in LOAD_MUTANTS:
        row = m.cells[mu.name]
        marks = ["x" if row[s].caught else "." for s in m.sets]
        rows.append(f"| `{mu.name}` | {mu.mistake} | " + " | ".join(marks) + f" | {marks.count('x')} |")
    legend = ", ".join(f"{k + 1} `{s}`" for k, s in enumerate(m.sets))
    return ("\n".join(rows) + "\n\n" + f"Load-path sets: {legend}.  x: `triclast check` reports the mutant's true "
            "first divergence as the first; .: the mutant's files equal the golden set's.\n")


MARK_BEGIN = "<!-- load kill matrix: generated by tests/load_mutants.py (tests/test_golden_load_mutants.py keeps it equal) -->\n"
MARK_END = "<!-- end of the load kill matrix -->\n"


def main(argv: Sequence[str]) -> int:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        text = matrix_markdown(load_matrix(Path(tmp)))
    if "--docs" in argv:
        doc = Path(__file__).resolve().parents[1] / "docs" / "model.md"
        page = doc.read_text()
        a, b = page.index(MARK_BEGIN) + len(MARK_BEGIN), page.index(MARK_END)
        doc.write_text(page[:a] + text + page[b:])
    else:
        print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
