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
# # A quick tour of triclast
#
# The solid array, one removal, a settle, the loose sample and its porosity
# profile.  Every coordinate in triclast is exact (an integer over a power of
# two), so what you see printed is the model's answer, not a rounding of it.
#
# Open this file in Jupyter with [jupytext](https://jupytext.readthedocs.io)
# (`jupytext --to notebook 01_quick_tour.py`), or run it as a plain script.

# %%
import matplotlib.pyplot as plt

import triclast
from triclast import diagnostics, measures, plot
from triclast.reporters import LayerProfile

try:
    from IPython.display import display
except ImportError:  # a plain script: print the text form instead
    display = print

# %% [markdown]
# ## The solid array (R5)
#
# 10 x 10 unit squares, each split along "/" into two right-isosceles
# triangles: 200 triangles with ids 0, 1, 2, ... row by row from the bottom.
# In a notebook a state shows itself as a picture (hover a triangle to see its
# id and vertices).

# %% mystnb={"image": {"alt": "The solid array of R5: 10 x 10 unit squares, each split along its / diagonal into two right-isosceles triangles, 200 triangles of generation 0 filling the sample from the floor to y = 10"}}
solid = triclast.solid(10, 10)
display(solid)
print(solid)
print(solid[0], solid[18])  # the lower "/" of the last column is stored shifted by -W (R3)

# %% [markdown]
# ## One removal, by hand
#
# A simulation holds the state, the random stream (seeded PCG64, R14) and the
# effects that are switched on.  The removal effect removes a triangle chosen
# uniformly (R12); what rested on it goes on the unstable list (R10).

# %%
profile = LayerProfile(n=20)
sim = triclast.new_simulation(triclast.solid(10, 10), seed=1, reporters=[profile])
gone = triclast.remove_one(sim)
print(f"removed triangle {gone}; unstable list: {list(sim.state.unstable)}")
print(sim)

# %% [markdown]
# Settling (R11) takes the unstable list first in, first out.  `fall_one`
# does one entry and says what happened; `settle` does the rest.  In the
# solid array a single hole rarely lets anything move: the triangles
# interlock, and falls start once holes have joined up.

# %%
step = triclast.fall_one(sim)
print(step)
print("moves made while settling the rest:", triclast.settle(sim))

# %% [markdown]
# Why does a triangle stay where it is?  Every direction has its blocker; the
# smallest id is what R9 records.

# %%
tid = sim.state.ids()[-1]
print(diagnostics.describe(sim, tid))

# %% [markdown]
# ## The loose sample (R12)
#
# `iterate` runs whole initialisation iterations: one removal, settle, and
# fresh rows at the top while the sample is lower than H - 1.

# %% mystnb={"image": {"alt": "The sample after 300 initialisation iterations, as a simulation shows itself in a notebook: the remaining triangles shaded by generation, the voids the removals and falls left between them, and a caption giving the triangles, the iteration and the draws"}}
triclast.iterate(sim, 300)
print(sim)
display(sim)

# %% mystnb={"image": {"alt": "The same loose sample drawn by plot.draw_sample in grey, with its axes in d0: x from 0 to the width W = 10, y from the floor up, the voids white"}}
ax = plot.draw_sample(sim.state, color_by=None, title=f"loose sample after {sim.iteration} iterations")

# %% [markdown]
# ## Porosity (R13)
#
# Exact porosity of 20 horizontal layers now, and the mean profile over the
# last 100 iterations recorded by the `LayerProfile` reporter.

# %% mystnb={"image": {"alt": "Left: the porosity of each of the 20 horizontal layers against its height, now and averaged over the last 100 iterations; both are highest in the top layers, where fresh rows are added and removed. Right: the sample with each layer shaded by its porosity, the value of each written at the right"}}
now = measures.layer_porosities(sim.state, 20)
mean = profile.mean_profile(sim.iteration - 100, sim.iteration)
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 5))
plot.draw_layer_profile(now, sim.state.H, ax=a1, label="now")
plot.draw_layer_profile(mean, sim.state.H, ax=a1, label="mean of the last 100 iterations")
a1.legend(fontsize=8)
plot.draw_layer_bands(sim.state, n=20, ax=a2)

# %%
e = measures.subsample_void_ratio(sim.state)
print(f"sub-sample void ratio e = {e} = {float(e):.4f} (exact, then rounded for printing)")
print("vertical slices, % void:", [round(100 * float(p)) for p in measures.slice_porosities(sim.state, 10)])
