"""Metamorphic and property tests on random valid scenes (R3, R6-R11, R20).

Mirroring in x swaps L and R, so a mirrored scene replayed with mirrored
draws (b -> 2**53 - 1 - b flips u < 0.5) gives the mirrored result exactly;
a dyadic translation in x (with wrap) and scaling by 2 change nothing but
the coordinates; the spatial index's (R-tree's) insertion order changes nothing.  The
properties that run the engine hold in each certified kernel (``exact``,
``shapely``).  After any
settle: no interior overlaps (checked by the oracle's exact areas), every
triangle blocked in all three directions (oracle maxfall), determinism.
"""

import random
import subprocess
import sys
from fractions import Fraction as F
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bruteforce as bf
import strategies as sg
from conftest import CERTIFIED
from triclast.effects import Falling
from triclast.index import SpatialIndex
from triclast.io import state_hash
from triclast.kernel.modes import make_kernel
from triclast.rng import ReplayStream
from triclast.scene import build_hand_made
from triclast.simulation import Simulation

TOP = 2**53 - 1


def run(width, tris, draws, height=8, index_order=None, mode="exact"):
    st_ = build_hand_made(width, height, [sg.to_points(t) for t in tris]).copy(make_kernel(mode))
    if index_order is not None:
        # rebuild the spatial index with another insertion order, after some churn
        idx = SpatialIndex(st_)
        ids = list(st_.tris)
        index_order.shuffle(ids)
        for tid in ids:
            idx.insert(st_[tid])
        for tid in ids[: len(ids) // 2]:
            idx.delete(tid)
            idx.insert(st_[tid])
        st_.index = idx
    sim = Simulation(st_, stream=ReplayStream(list(draws), tape=True), effects=[Falling()], events=True)
    sim.start()
    return sim


def result(sim):
    return {t.id: (t.vertices(), t.cons) for t in sim.state}


def mirror_tri(tri):
    (px, py), (qx, qy), (rx, ry) = tri
    return ((-px, py), (-rx, ry), (-qx, qy))  # x -> -x reverses orientation: swap Q and R


def same_up_to_period(a, b, width):
    return bf.normalise(bf.frac_tri(a), width) == bf.normalise(bf.frac_tri(b), width)


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=7), sg.draws(300))
def test_r06_mirror_in_x_swaps_l_and_r(mode, scene, draws):
    width, tris = scene
    a = run(width, tris, draws, mode=mode)
    b = run(width, [mirror_tri(t) for t in tris], [TOP - x for x in draws], mode=mode)
    assert a.stream.drawn == b.stream.drawn
    swap = {1: 2, 2: 1, None: None}
    assert [swap[e[4]] for e in a.stream.tape] == [e[4] for e in b.stream.tape]
    for t in a.state:
        u = b.state[t.id]
        assert same_up_to_period(mirror_tri(t.vertices()), u.vertices(), width)
        down, left, right = t.cons
        assert u.cons == (down, right, left)


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=7), sg.draws(300), st.integers(-64, 64), st.sampled_from([0, 1, 3, 20, 61]))
def test_r03_dyadic_translation_in_x_with_wrap_changes_only_coordinates(mode, scene, draws, k, bits):
    width, tris = scene
    dx = F(k, 2**bits)
    a = run(width, tris, draws, mode=mode)
    b = run(width, [bf.shift(t, dx) for t in tris], draws, mode=mode)
    assert [e[4] for e in a.stream.tape] == [e[4] for e in b.stream.tape]
    for t in a.state:
        u = b.state[t.id]
        assert same_up_to_period(bf.shift(t.vertices(), dx), u.vertices(), width)
        assert t.cons == u.cons


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=6, min_gen=2, max_gen=7), sg.draws(300))
def test_r01_scaling_by_two_changes_only_coordinates(mode, scene, draws):
    width, tris = scene
    a = run(width, tris, draws, mode=mode)
    b = run(2 * width, [tuple((2 * x, 2 * y) for x, y in t) for t in tris], draws, height=16, mode=mode)
    assert [e[4] for e in a.stream.tape] == [e[4] for e in b.stream.tape]
    for t in a.state:
        u = b.state[t.id]
        assert u.r == t.r - 2
        assert tuple((2 * x, 2 * y) for x, y in t.vertices()) == u.vertices()
        assert t.cons == u.cons


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=8), sg.draws(300), st.randoms(use_true_random=False))
def test_r07_rtree_insertion_order_changes_nothing(mode, scene, draws, rnd):
    width, tris = scene
    a = run(width, tris, draws, mode=mode)
    b = run(width, tris, draws, index_order=rnd, mode=mode)
    assert result(a) == result(b)
    assert a.events == b.events


@pytest.mark.parametrize("mode", CERTIFIED)
@given(sg.scenes(max_tris=8), sg.draws(300))
def test_r07_r11_after_settling_no_overlap_and_everything_rests(mode, scene, draws):
    width, tris = scene
    sim = run(width, tris, draws, mode=mode)
    verts = {t.id: t.vertices() for t in sim.state}
    assert bf.overlapping(verts, width) == []
    for tid, tri in verts.items():
        others = [(i, v) for i, v in verts.items() if i != tid]
        for d in range(3):
            assert bf.maxfall(tri, others, width, d)[0] == 0, (tid, d)


@settings(max_examples=20)
@given(sg.scenes(max_tris=6), sg.draws(300))
def test_r20_determinism_same_scene_same_draws_same_hash(scene, draws):
    width, tris = scene
    a, b = run(width, tris, draws), run(width, tris, draws)
    assert state_hash(a.state) == state_hash(b.state)
    assert a.events == b.events and a.stream.tape == b.stream.tape


def test_r20_determinism_across_processes_and_hash_seeds():
    code = (
        "from conftest import init_sim; from triclast.io import state_hash;"
        "s = init_sim(6, 6, seed=11); s.initialise(120); print(state_hash(s.state), s.stream.drawn)"
    )
    here = Path(__file__).parent
    src = here.parent / "src"
    outs = set()
    for seed in ("0", "12345"):
        env = {"PYTHONPATH": f"{src}:{here}", "PYTHONHASHSEED": seed, "PATH": "/usr/bin:/bin"}
        outs.add(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout)
    assert len(outs) == 1


def test_r04_split_children_tile_the_parent_exactly():
    from triclast.kernel.triangle import split

    rng = random.Random(5)
    for _ in range(200):
        tri = sg.make_triangle(F(rng.randrange(-64, 64), 16), F(rng.randrange(0, 64), 16), rng.randrange(0, 40), rng.randrange(4))
        S = max(max(x.denominator, y.denominator) for x, y in tri).bit_length() - 1 + 1
        c = tuple(int(v * 2**S) for p in tri for v in p)
        ka, kb = split(c, S)
        kids = [tuple((F(k[i], 2**S), F(k[i + 1], 2**S)) for i in (0, 2, 4)) for k in (ka, kb)]
        parent_area = bf.area(list(tri))
        assert bf.area(kids[0]) + bf.area(kids[1]) == parent_area
        assert all(bf.overlap_area(k, tri) == parent_area / 2 for k in kids)  # inside the parent
        assert bf.overlap_area(kids[0], kids[1]) == 0
