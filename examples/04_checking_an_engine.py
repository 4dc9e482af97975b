# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Checking an engine against a golden set
#
# triclast is the reference: another engine (faster, in another language, in
# float) is right when it makes the same decisions from the same random
# numbers.  Here we write a golden set, read it, record a deliberately wrong
# engine in the same formats, and read the divergence report.  The command
# line does the same with `triclast golden` and `triclast check`
# ([the command line](../cli.md)).

# %%
import tempfile
from pathlib import Path

from triclast import golden
from triclast.golden import check
from triclast.scene import Scene
from triclast.state import State

try:
    from IPython import get_ipython
    from IPython.display import Image, display
except ImportError:  # run as a plain script without IPython: the files are the pictures
    get_ipython = None
# in Jupyter the pictures and the viewer show inline; run as a script, the files written are them
in_jupyter = get_ipython is not None and get_ipython() is not None

# the files go into a temporary folder, removed at the end (and when the kernel stops, if it stops first)
folder = tempfile.TemporaryDirectory(prefix="triclast-check-")
work = Path(folder.name)

# %% [markdown]
# ## A golden set
#
# A small scene: the 5 x 5 solid array, 40 initialisation iterations, then 4
# compression passes.  The folder holds the scene, the PCG64 state, every draw
# with its purpose (R14), the event log, snapshots and the curves.

# %%
scene = Scene(nx=5, ny=5, seed=3, iterations=40, passes=4, m=3.0, a=3.0)
manifest = golden.generate(scene, work / "golden")
print(sorted(p.name for p in (work / "golden").iterdir()))
print(manifest["run"])

# %%
g = golden.load(work / "golden")
print(f"seed {g.seed}, {len(g.draws)} draws, {len(g.events)} events, snapshots {sorted(g.snapshots)}")
for ev in g.events[:6]:
    print(ev)

# %% [markdown]
# The tape replays: the recorded PCG64 state gives the same 53-bit integers b
# (u = b / 2^53) in an engine of any language.

# %%
stream = g.stream()
assert all(int(b) == stream.bits(None, None) for b in g.draws.b[:100])
print("first draws:", [int(b) for b in g.draws.b[:3]])

# %% [markdown]
# ## A candidate with a bug
#
# A plausible mistake: when a triangle leaves, the candidate puts the
# triangles that rested on it on the unstable list in *descending* id order
# (say, from iterating a set), where R10 says ascending.  We record its run in
# the golden formats (`verify=False`: a defective engine cannot pass the
# replay check a golden set gets).

# %%
class DescendingState(State):
    """Another engine's state: R10 broken, the dependents listed in descending id order."""

    def vacate(self, tid):
        for d in sorted(self.dependents.get(tid, ()), reverse=True):
            self.push(d)


buggy = scene.build_simulation(state=DescendingState.solid(scene.nx, scene.ny, scene.pattern), events=True, tape=True)
recorded = golden.generate(scene, work / "candidate", sim=buggy, verify=False)
print(f"the candidate recorded {recorded['run']['events']} events and {recorded['run']['draws']} draws")

# %% [markdown]
# ## The report
#
# `compare` walks each file the candidate provides and reports the first
# divergence in run order, with its context: the phase of the run, the
# events just before, the triangle and what each side did.  Here the same
# triangles come in another order, and the `order:` line names the rules
# that fix it; the `not compared:` line says what of the golden set the
# candidate's files leave out (a log recorded with `verify=False` gives no
# move positions `p` and no split `vertices`).

# %%
cand = check.load_candidate(work / "candidate")
report = check.compare(g, cand)
print(report.text())
assert report.status == "diverge" and "R10" in report.first.context["order"]

# %% [markdown]
# The neighbourhood at that moment, both versions overlaid.

# %% mystnb={"image": {"alt": "The 5 x 5 sample at the first divergence, with every triangle's id: golden event 1, the rest of triangle 14 (highlighted) in the first initialisation iteration, where the candidate rests another triangle first; the removed triangle's place is empty"}}
pic = check.picture(g, cand, report, work / "divergence.png")
print("picture:", pic.name if pic is not None else "none (nothing to draw)")
if in_jupyter and pic is not None:
    display(Image(filename=str(pic)))

# %% [markdown]
# An engine that follows the contract agrees with the golden set file by file.

# %%
honest = golden.generate(scene, work / "honest", sim=scene.build_simulation(events=True, tape=True))
print(check.compare(g, check.load_candidate(work / "honest")).text().splitlines()[0])

# %% [markdown]
# ## A set built to catch one mistake
#
# Some mistakes never show in a random sample.  R12's removal index is
# `k = (b n) >> 53`, and `floor(u * n)` in float64 differs from it only
# where the product rounds up to the next integer: about one draw in 2^45,
# which no seed gives.  The suite set `rounding-removals` runs on a scripted
# stream whose removal draws are all such draws (its `golden.json` has
# `pcg64` null: an engine takes the draws from the tape).  An engine that
# computes the index in float parts at the very first draw.

# %%
from triclast.effects import Falling, Removal, Replenishment
from triclast.effects.fracture import Fracture
from triclast.golden import suite
from triclast.rng import ReplayStream
from triclast.simulation import Simulation


class FloatFloor(Removal):
    """R12 broken: k = floor(u * n) computed in float64."""

    def apply(self):
        st = self.state
        n = len(st)
        u = self.stream.uniform("remove", n)
        tid = st.nth_id(int(u * n))
        self.stream.note(tid)
        st.vacate(tid)
        st.remove(tid)
        self.events.append(("remove", tid))
        return tid


suite.generate("rounding-removals", work / "rounding")
g2 = golden.load(work / "rounding")
sc = g2.scene
effects = [FloatFloor(), Falling(), Replenishment(sc.pattern), Fracture(**sc.fracture_parameters())]
# the tape's draws (twice over: a run that parts may ask for more than the golden run took)
sim = Simulation(sc.build_state(), stream=ReplayStream(g2.draws.bits() * 2, tape=True), effects=effects,
                 events=True, tape=True)
golden.generate(sc, work / "float-floor", sim=sim, verify=False)
report2 = check.compare(g2, check.load_candidate(work / "float-floor"))
print(report2.text().splitlines()[1])
assert report2.first.where == "tape" and report2.first.index == 0

# %% [markdown]
# tests/mutants.py holds 41 such mistakes as mutant engines; the kill
# matrix of docs/checking-an-engine.md (section 9) shows which suite sets
# catch each one, and a test keeps every mutant caught by at least two sets
# at its true first divergence.

# %% [markdown]
# ## Step through the divergence
#
# `triclast.view` rebuilds both runs in the browser from their starts and
# event logs, exactly, and opens them side by side at the first divergence
# the checker reports: the triangle in both versions (golden blue, candidate
# red dashed), its swept path, its blocker, the draw the event used.  Arrow
# keys step through the events, Shift+arrows through the events of the
# selected triangle.  In Jupyter the viewer shows inline; `save` writes the
# same page as one self-contained HTML file (`triclast view golden
# --candidate candidate --out divergence.html` on the command line).

# %%
from triclast import view

viewer = view.Viewer(work / "golden", candidate=work / "candidate")
page = viewer.save(work / "divergence.html")
print(f"{page.name}: {page.stat().st_size / 1e3:.0f} kB, opens at golden event {report.first.event}")
if in_jupyter:
    display(viewer)

# %% [markdown]
# The page holds everything it shows (the runs and the script), so the
# folder can go: nothing of this notebook stays on the disk.

# %%
folder.cleanup()
print("temporary folder removed:", not work.exists())
