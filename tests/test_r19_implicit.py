"""R19: the implicit-voids model (solid array periodic in x and y, work equation)."""

import math
from fractions import Fraction

import pytest

from triclast.effects.weibull import failure_probability
from triclast.errors import SceneError
from triclast.implicit import ImplicitModel
from triclast.kernel.contact import shares_edge
from triclast.kernel.triangle import area2


def brute_force(model):
    """C from scratch: every pair, every image shift in x and y, exact edge sharing."""
    one = 1 << model.scale
    tris = {tid: t[1] for tid, t in model.tris.items()}
    W, H = model.nx * one, model.ny * one
    shifts = [(i * W, j * H) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    box = {tid: (min(c[0::2]), max(c[0::2]), min(c[1::2]), max(c[1::2])) for tid, c in tris.items()}

    def near(a, b, ox, oy):
        return a[0] <= b[1] + ox and b[0] + ox <= a[1] and a[2] <= b[3] + oy and b[2] + oy <= a[3]

    out = {}
    for tid, c in tris.items():
        out[tid] = sum(
            1
            for bid, b in tris.items()
            if bid != tid
            and any(near(box[tid], box[bid], ox, oy) and shares_edge(c, b, ox, oy) for ox, oy in shifts)
        )
    return out


@pytest.mark.parametrize("pattern", ["/", "\\"])
def test_solid_array_coordination_is_three(pattern):
    model = ImplicitModel(4, 3, pattern, m=3, a=3, K=1.0, e0=1.0)
    c = model.coordination()
    assert len(c) == 24 and set(c.values()) == {3}
    assert c == brute_force(model)


def test_coordination_stays_at_least_three_and_exact():
    model = ImplicitModel(5, 4, m=3, a=3, K=0.2, e0=1.0, seed=3)
    model.run(max_triangles=300)
    c = model.coordination()
    assert min(c.values()) >= 3 and max(c.values()) > 3
    assert c == brute_force(model)
    assert sum(Fraction(area2(t[1]), 2 << 2 * model.scale) for t in model.tris.values()) == 20


def test_void_ratio_drops_by_the_work_equation():
    K, e0 = 0.05, 1.2
    model = ImplicitModel(6, 6, m=3, a=3, K=K, e0=e0, seed=5)
    curve, _ = model.run(max_triangles=400)
    assert len(curve) > 10
    e = e0
    for point in curve:
        de = K / point["stress"] * sum(b * 2 ** (-r / 2) for r, b in point["by_generation"].items())
        assert point["de"] == pytest.approx(de, rel=1e-12)
        assert point["void_ratio"] == pytest.approx(e - de, rel=1e-12, abs=1e-12)
        e = point["void_ratio"]
    assert any(len(p["by_generation"]) > 1 for p in curve)      # several sizes broke in a level
    assert model.void_ratio == curve[-1]["void_ratio"]


def test_passes_and_ramp_as_r17_r18():
    model = ImplicitModel(4, 4, m=3, a=3, K=0.1, e0=1.0, seed=1, tape=True)
    model.run(passes=1)
    first = model.history[0]
    assert first["first"] and first["fractures"] == 1 and first["n"] == 32
    assert not first["level_complete"]                  # 50 * 1 >= 32
    stress = first["stress"]
    c = model.coordination()
    gen = {tid: t[0] for tid, t in model.tris.items()}
    mark = len(model.stream.tape)
    model.run(passes=1)
    draws = [(e[3], e[1] * 2.0**-53) for e in model.stream.tape[mark:]]
    assert [tid for tid, _ in draws] == sorted(gen)
    broke = [tid for tid, u in draws if u < failure_probability(stress, c[tid], gen[tid], 3.0, 3.0)]
    assert model.history[1]["fractures"] == len(broke)
    assert all(tid not in model.tris for tid in broke)


def test_same_seed_same_run():
    a = ImplicitModel(4, 4, m=3, a=3, K=0.1, e0=1.0, seed=9).run(passes=30)
    b = ImplicitModel(4, 4, m=3, a=3, K=0.1, e0=1.0, seed=9).run(passes=30)
    assert a == b
    c = ImplicitModel(4, 4, m=3, a=3, K=0.1, e0=1.0, seed=10).run(passes=30)
    assert c.triangles != a.triangles


def test_children_stay_in_place():
    model = ImplicitModel(3, 3, m=3, a=3, K=0.1, e0=1.0)
    before = {tid: t[1] for tid, t in model.tris.items()}
    model.run(passes=1)
    (gone,) = set(before) - set(model.tris)
    a, b = model.next_id - 2, model.next_id - 1
    s = model.scale
    p = [Fraction(v, 1) for v in before[gone]]
    mx, my = (p[2] + p[4]) / 2, (p[3] + p[5]) / 2
    got = {tid: tuple(Fraction(v, 1 << s) for v in model.tris[tid][1]) for tid in (a, b)}
    assert got[a] == (mx, my, p[0], p[1], p[2], p[3])
    assert got[b] == (mx, my, p[4], p[5], p[0], p[1])


@pytest.mark.parametrize(
    "kw",
    [
        {"nx": 1},
        {"ny": 1},
        {"pattern": "x"},
        {"K": 0},
        {"e0": math.nan},
        {"m": 0},
    ],
)
def test_bad_parameters(kw):
    args = {"m": 3, "a": 3, "K": 0.1, "e0": 1.0}
    args.update(kw)
    with pytest.raises(SceneError):
        ImplicitModel(**args)


def test_run_needs_a_limit():
    with pytest.raises(SceneError):
        ImplicitModel(3, 3, m=3, a=3, K=0.1, e0=1.0).run()
