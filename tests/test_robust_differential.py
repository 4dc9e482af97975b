"""Differential tests: triclast's exact answers against the independent brute-force oracle.

Every test runs in each certified kernel (``exact``, and ``shapely``: GEOS
predicates and distances on float64 polygons, certified against exact).

R7 (maxfall), R9 (which blocker is recorded) and R8-R12 (whole runs: the
rule, vacating, settling, removal) on random valid scenes, compared
exactly (Fractions, not floats).  Example counts follow the hypothesis
profile: a few hundred configurations in "ci", thousands in "long".
"""

from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bruteforce as bf
import strategies as sg
from conftest import CERTIFIED
from triclast.effects import Falling, Removal
from triclast.kernel.modes import make_kernel
from triclast.kernel.sweep import D, L, R
from triclast.rng import ReplayStream
from triclast.scene import build_hand_made
from triclast.simulation import Simulation


def _sim(width, tris, draws=(), removal=False, mode="exact"):
    st_ = build_hand_made(width, 8, [sg.to_points(t) for t in tris]).copy(make_kernel(mode))
    effects = [Removal(), Falling()] if removal else [Falling()]
    return Simulation(st_, stream=ReplayStream(list(draws), tape=True), effects=effects)


def _engine_maxfall(sim, tid, d):
    d2, who = sim.effect("falling").maxfall(sim.state[tid], d)
    return F(d2, 2 * sim.state.one), who


def _verts(sim):
    return {t.id: t.vertices() for t in sim.state}


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=8))
def test_r07_maxfall_and_r09_blocker_match_the_minkowski_oracle(mode, scene):
    width, tris = scene
    sim = _sim(width, tris, mode=mode)
    verts = _verts(sim)
    for tid, tri in verts.items():
        others = [(i, v) for i, v in verts.items() if i != tid]
        for d in (D, L, R):
            assert _engine_maxfall(sim, tid, d) == bf.maxfall(tri, others, width, d), (tid, d)


@pytest.mark.parametrize("mode", CERTIFIED)
@settings(max_examples=25)
@given(sg.scenes(max_tris=5, max_gen=4, nudge=False))
def test_r07_maxfall_matches_area_bisection(mode, scene):
    # a second, slower oracle: exact intersection areas of the swept hexagon, bisection on the drop
    width, tris = scene
    sim = _sim(width, tris, mode=mode)
    verts = _verts(sim)
    for tid, tri in verts.items():
        others = [(i, v) for i, v in verts.items() if i != tid]
        for d in (D, L, R):
            want = bf.maxfall_bisect(tri, others, width, d, sim.state.scale)
            assert _engine_maxfall(sim, tid, d)[0] == want, (tid, d)


def _compare_runs(sim, brute):
    assert _verts(sim) == brute.tris
    assert {t.id: t.cons for t in sim.state} == brute.cons
    assert sim.stream.drawn == brute.drawn
    assert [e[4] for e in sim.stream.tape if e[2] == "diagonal"] == brute.choices


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=7), sg.draws(300))
def test_r08_r11_settling_matches_the_brute_force_replica(mode, scene, draws):
    width, tris = scene
    sim = _sim(width, tris, draws, mode=mode)
    sim.start()  # R12: record every triangle in id order, settle what is loose
    brute = bf.BruteSim(width, {i: v for i, v in enumerate(tris)}, draws)
    brute.record_all()
    brute.settle()
    _compare_runs(sim, brute)
    sim.check()


@pytest.mark.parametrize("mode", CERTIFIED)
@settings(max_examples=30)
@given(sg.scenes(max_tris=8, max_gen=5), st.integers(0, 2**32 - 1), st.integers(1, 4))
def test_r12_removal_iterations_match_the_brute_force_replica(mode, scene, seed, iterations):
    width, tris = scene
    draws = (np.random.Generator(np.random.PCG64(seed)).integers(0, 2**53, 600)).tolist()
    sim = _sim(width, tris, draws, removal=True, mode=mode)
    sim.initialise(min(iterations, len(tris)))
    brute = bf.BruteSim(width, {i: v for i, v in enumerate(tris)}, draws)
    brute.record_all()
    brute.settle()
    for _ in range(min(iterations, len(tris))):
        brute.remove_one()
        brute.settle()
    _compare_runs(sim, brute)
