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
# # Fracture by hand
#
# Coordination numbers with every kind of contact (R15), a split (R4) and the
# children falling, then one fracture pass (R16, R17) checked draw by draw.

# %%
from fractions import Fraction

import matplotlib.pyplot as plt

import triclast
from triclast import diagnostics, plot
from triclast.effects.weibull import effective_c, failure_probability

try:
    from IPython.display import display
except ImportError:
    display = print

# %% [markdown]
# ## A scene with every kind of contact
#
# Two gaps are far below what a picture shows: $g = 2^{-21}$ (about
# $4.8 \times 10^{-7}$, less than $\varepsilon = 10^{-6}$, so it counts as a
# contact) and $h = 2^{-19}$ (a distance of $h / \sqrt{2}$, about
# $1.3 \times 10^{-6}$: no contact).  Both are exact.

# %% mystnb={"image": {"alt": "The scene as a state shows itself: a unit square on the floor with a triangle on its top, a square further right and a small triangle whose corners touch two others, and two triangles at tiny gaps to the right"}}
g, h = Fraction(1, 2**21), Fraction(1, 2**19)
SCENE = [
    ((1, 0), (1, 1), (0, 0)),                                     # 0, 1: the unit square [0, 1]^2
    ((0, 1), (0, 0), (1, 1)),
    ((1, 1), (1, 2), (0, 1)),                                     # 2: on 1's flat top; we split it below
    ((4, 0), (4, 1), (3, 0)),                                     # 3: hypotenuse (3, 0)-(4, 1)
    ((Fraction(7, 2), Fraction(1, 2)), (Fraction(7, 2), 1), (3, Fraction(1, 2))),  # 4: corners on 3 and 5
    ((3, 0), (3, 1), (2, 0)),                                     # 5: its leg x = 3 holds 4's corner
    ((4 + g, 1), (4 + g, 0), (5 + g, 1)),                         # 6: g to the right of 3
    ((5 + g + h, 0), (5 + g + h, 1), (4 + g + h, 0)),             # 7: 6's square partner, shifted by h
]
st = triclast.hand_made(6, 3, SCENE)
display(st)

# %% mystnb={"image": {"alt": "The scene drawn by plot.draw_sample with each triangle's id, axes in d0"}}
ax = plot.draw_sample(st, labels=True, title="the scene")

# %% [markdown]
# Each contact and its kind: edge-edge (parallel edges overlapping over a
# length), edge-corner (a corner on the inside of an edge), corner-corner.
# The floor is not a contact.  C counts distinct triangles.

# %% mystnb={"image": {"alt": "The contacts of R15 as a graph over the scene: a line between the centres of two triangles in contact, coloured by its kind (edge-edge, edge-corner, corner-corner), each triangle a dot coloured by its coordination number C on the colour bar at the right"}}
for t in st:
    cs = diagnostics.contacts(st, t.id)
    kinds = ", ".join(f"{c.id} {c.kind}" + (f" (gap^2 = {c.sqdist})" if c.sqdist else "") for c in cs)
    print(f"triangle {t.id}: C = {diagnostics.coordination(st, t.id)}: {kinds or 'none'}")
assert diagnostics.contacts(st, 6)[0].sqdist == g * g       # the exact squared gap
assert diagnostics.coordination(st, 7) == 0                  # h / sqrt(2) > 1e-6
ax = diagnostics.draw_contacts(st, labels=True)

# %% [markdown]
# The tolerance is a parameter (exact, any rational).  With eps = 1e-5 the gap
# h counts too.

# %%
print("C with eps = 1e-5:", diagnostics.coordination_numbers(st, eps=Fraction(1, 10**5)))

# %% [markdown]
# ## A split, and the children falling
#
# Triangle 2 splits at M, the midpoint of its hypotenuse QR (R4): A = (M, P, Q)
# takes the next id, then B = (M, R, P).  Both go on the unstable list.  A
# rests only on a corner and on B's leg, along which it can slide down and to
# the right; B lies flat on triangle 1.

# %% mystnb={"image": {"alt": "Child A (triangle 8) of the split of triangle 2, with its sweeps: blocked straight down by 0 and to the left by 1 (at the corner (1, 1)), free to fall 1 down and to the right, to the floor"}}
sim = triclast.new_simulation(st, effects=["falling"], draws=[0.75], tape=True)
a, b = triclast.split_one(sim, 2)
print(f"children {a} (A) and {b} (B); unstable list {list(sim.state.unstable)}")
print(diagnostics.describe(sim, a))
ax = diagnostics.draw_sweep(sim, a)

# %% [markdown]
# Settling, one entry at a time.  A is blocked straight down, so the rule
# draws u (0.75: R first) and A slides 1 down B's leg to the floor.

# %% mystnb={"image": {"alt": "The scene after the split and the settling as a simulation shows itself in a notebook, shaded by generation, with its caption"}}
while (step := triclast.fall_one(sim)) is not None:
    print(step)
sim.check()
display(sim)

# %% mystnb={"image": {"alt": "The scene after the split and the settling, with ids: B (triangle 9) lies on triangle 1, A (triangle 8) has fallen down and to the right to the floor"}}
ax = plot.draw_sample(sim.state, labels=True, title="after the split", colorbar=True)

# %% [markdown]
# ## One pass by hand (R16, R17)
#
# At stress $s$ every triangle fractures when its draw $u$ is below
#
# $$P_f = 1 - \exp\left(-\left(\frac{d}{d_0}\right)^2 \frac{(s/s_0)^m}{(C_\mathrm{eff} - 2)^a}\right),$$
#
# with $C_\mathrm{eff} = C$ when $C \ge 3$ and 10 otherwise.  We run one pass of the fracture effect at s = 2
# (given, so this is not a first pass) and check each decision against the
# formula, from the tape of draws (each fracture draw also carries the C, r
# and Pf the engine decided with).

# %% mystnb={"image": {"alt": "The scene after one fracture pass at stress 2 as a simulation shows itself, shaded by generation"}}
m, a_exp, stress = 3.0, 3.0, 2.0
state = sim.state
cs = diagnostics.coordination_numbers(state)
run = triclast.new_simulation(state, seed=7, effects=["falling", "fracture"], tape=True,
                              fracture={"m": m, "a": a_exp, "stress": stress})
ids = state.ids()
gens = {tid: state[tid].r for tid in ids}
summary = triclast.one_pass(run)
print(summary)
for row in run.stream.tape:
    if row[2] != "fracture":  # a diagonal draw of the settling
        continue
    index, bits, purpose, subject, outcome, facts = row
    u = bits * 2.0**-53
    pf = failure_probability(stress, cs[subject], gens[subject], m, a_exp)
    assert (facts["c"], facts["r"], facts["pf"]) == (cs[subject], gens[subject], pf)
    print(f"triangle {subject}: r = {gens[subject]}, C = {cs[subject]} (C_eff = {effective_c(cs[subject])}), "
          f"Pf = {pf:.4f}, u = {u:.4f} -> {'fractures' if outcome else 'survives'}")
    assert outcome == (u < pf)
display(run)

# %% mystnb={"image": {"alt": "Left: the scene after the pass, shaded by generation. Right: its contact graph, edges coloured by kind, triangles labelled with C"}}
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
plot.draw_sample(run.state, ax=a1, title="after the pass", colorbar=True)
diagnostics.draw_contacts(run, ax=a2)
