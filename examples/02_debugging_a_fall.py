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
# # Debugging a fall
#
# A hand-made scene in which one triangle drops onto the top corner of a
# slope, slides down the slope's hypotenuse and stops on the corner of a small
# triangle.  We walk the kinematic rule (R8) by hand, one move at a time,
# looking at the sweep in each direction and at what blocks it, and then check
# that the engine does exactly the same.

# %%
from fractions import Fraction

import matplotlib.pyplot as plt

import triclast
from triclast import diagnostics

try:
    from IPython.display import display
except ImportError:
    display = print

# %% [markdown]
# ## The scene
#
# Triangles are given as (P, Q, R): P the right-angle vertex, counter-clockwise
# (R2).  Coordinates may be fractions with a power of two below: the small
# triangle 5 has legs 1/2 (generation 2).  Ids follow the order of the list.

# %% mystnb={"image": {"alt": "The hand-made scene: two unit squares on the floor, a slope triangle on the right one, a small triangle of leg 1/2 at its foot, and triangle 6 higher up, the one that falls"}}
SCENE = [
    ((3, 0), (3, 1), (2, 0)),                       # 0, 1: the square [2, 3] x [0, 1]
    ((2, 1), (2, 0), (3, 1)),
    ((2, 0), (2, 1), (1, 0)),                       # 2, 3: the square [1, 2] x [0, 1]
    ((1, 1), (1, 0), (2, 1)),
    ((3, 1), (3, 2), (2, 1)),                       # 4: the slope, hypotenuse (2, 1)-(3, 2)
    (("7/4", 1), ("7/4", "3/2"), ("5/4", 1)),       # 5: a small triangle, top corner (7/4, 3/2)
    ((3, 3), (3, 4), (2, 3)),                       # 6: the one that falls
]
FALLING = 6


def scene():
    return triclast.hand_made(5, 5, SCENE)


st = scene()
print(st)
for i in range(len(SCENE) - 1):
    print(diagnostics.why_blocked(st, i))
display(st)

# %% [markdown]
# ## Walking R8 by hand
#
# **Step 1: drop straight down.**  The sweep says how far (the vertical drop
# s, exact), what ends the fall (R9's blocker is the smallest id) and where the
# two touch.

# %% mystnb={"image": {"alt": "diagnostics.draw_sweep of triangle 6 in its three directions: straight down it falls 1 onto triangle 4 (red, touching at (3, 2)); to the left and to the right it would fall 3 to the floor; each swept path shaded and each end dashed"}}
sim = triclast.new_simulation(scene(), effects=["falling"])
print(diagnostics.describe(sim, FALLING))
ax = diagnostics.draw_sweep(sim, FALLING)

# %% mystnb={"image": {"alt": "After the drop: triangle 6 on the top corner of the slope, triangle 4; blocked by 4 straight down and to the right, free to fall 1/2 to the left, where its lower edge meets the top corner of the small triangle 5 at (7/4, 3/2)"}}
print(triclast.move_one(sim, FALLING, "D"))
ax = diagnostics.draw_sweep(sim, FALLING)

# %% [markdown]
# **Step 3: a diagonal.**  Now it is blocked straight down (by the slope's top
# corner, which pokes into its lower edge) and to the right, but not to the
# left: moving left-down its right-angle corner runs along the slope's
# hypotenuse, which R7 allows (touching is not overlapping).  The slide ends
# when its lower edge meets the small triangle's top corner, after a drop of
# 1/2.

# %%
for s in diagnostics.sweeps(sim, FALLING):
    print(s)
print(triclast.move_one(sim, FALLING, "L"))

# %% [markdown]
# **Back to step 1.**  Now every direction is blocked: the triangle rests.
# Straight down two triangles stop it, the slope (its corner P sits on the
# slope's hypotenuse) and the small one; R9 records the smaller id, 4.

# %% mystnb={"image": {"alt": "Triangle 6 at rest, one panel per direction: straight down blocked by 4 (and 5), to the left by 5, to the right by 4 (and 5), the contact points marked"}}
print(diagnostics.why_blocked(sim, FALLING))
print(diagnostics.describe(sim, FALLING))
fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))
for d, a in zip("DLR", axes):
    diagnostics.draw_sweep(sim, FALLING, direction=d, ax=a)
by_hand = sim.state[FALLING].vertices()

# %% [markdown]
# ## What the engine does
#
# The engine draws one $u$ before each diagonal choice (R8 step 3: L first when
# $u < 0.5$).  We script the draws: 0.25 (L first) after the first drop, and
# 0.75 after the slide (both diagonals are blocked then, so it does not
# matter).  `fall_one` applies R11's step to the first entry of the unstable
# list.

# %%
engine = triclast.new_simulation(scene(), effects=["falling"], draws=[0.25, 0.75], tape=True)
engine.state.push(FALLING)
step = triclast.fall_one(engine)
print(step)
for index, b, purpose, subject, outcome in engine.stream.tape:
    took = "neither" if outcome is None else "DLR"[outcome]
    print(f"draw {index}: u = {b * 2.0**-53} for the {purpose} choice of triangle {subject}: moved {took}")
assert engine.state[FALLING].vertices() == by_hand, "the engine and the walk by hand disagree"
assert step.moves == [("D", Fraction(1)), ("L", Fraction(1, 2))]
print("the engine agrees with the walk by hand:", by_hand)

# %% [markdown]
# The whole state is checked too: no two interiors overlap and every triangle
# is blocked in all three directions.

# %% mystnb={"image": {"alt": "Triangle 6 where the engine left it, in its neighbourhood, with the triangles it rests on in red"}}
engine.check()
display(engine.state[FALLING])
