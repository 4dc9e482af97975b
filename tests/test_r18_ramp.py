"""R18: the stress ramp (levels, the 2 % rule, s *= 1.01) and the stop rules."""

import pytest

from triclast.effects import Falling, Removal, Replenishment
from triclast.effects.fracture import Fracture
from triclast.effects.ramp import Ramp
from triclast.errors import SceneError
from triclast.measures import subsample_void_ratio
from triclast.simulation import Reporter, Simulation
from triclast.state import State


class Log(Reporter):
    def __init__(self):
        self.passes, self.levels, self.void = [], [], []

    def on_pass(self, sim, summary):
        self.passes.append(summary)

    def on_level(self, sim, point):
        self.levels.append(point)
        self.void.append(subsample_void_ratio(sim.state))


def loose(nx=6, ny=6, iterations=40, seed=1, **kw):
    log = Log()
    sim = Simulation(
        State.solid(nx, ny),
        seed=seed,
        effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3, **kw)],
        reporters=[log],
    )
    sim.initialise(iterations)
    return sim, log


def test_level_completes_only_after_fewer_than_two_percent():
    sim, log = loose()
    sim.compress(passes=60)
    fr = sim.effect("fracture")
    kinds = set()
    stress = None
    for s in log.passes:
        complete = 50 * s["fractures"] < s["n"]
        assert s["level_complete"] == complete
        kinds.add(complete)
        if stress is not None:
            assert s["stress"] == stress                    # the stress this pass was told to use
        stress = s["stress"] * 1.01 if complete else s["stress"]
    assert kinds == {True, False}                           # both cases happened
    assert fr.stress == stress
    assert [p["pass"] for p in log.levels] == [s["pass"] for s in log.passes if s["level_complete"]]


def test_points_of_the_curve():
    sim, log = loose()
    sim.compress(passes=40)
    fr = sim.effect("fracture")
    assert log.levels == fr.curve and fr.curve
    passes = iter(log.passes)
    for point, void in zip(fr.curve, log.void):
        assert point["void_ratio"] == void                  # exact, measured right after the pass
        level = []
        for s in passes:
            level.append(s)
            if s["level_complete"]:
                break
        assert point["passes"] == len(level)
        assert point["fractures"] == sum(s["fractures"] for s in level)
        assert sum(point["by_generation"].values()) == point["fractures"]
        assert point["stress"] == level[-1]["stress"]
        assert point["triangles"] == level[-1]["triangles"]
    levels = [p["level"] for p in fr.curve]
    assert levels == list(range(len(levels)))


def test_boundary_of_the_two_percent_rule():
    rp = Ramp(1.0)
    summary, point = rp.end_pass(1.0, 100, [0, 0], 102)      # 50 * 2 = 100, not < 100
    assert not summary["level_complete"] and point is None and rp.stress == 1.0
    summary, point = rp.end_pass(1.0, 101, [0, 0], 103)      # 100 < 101
    assert summary["level_complete"] and point["fractures"] == 4 and point["passes"] == 2
    assert rp.stress == 1.01
    rp.end_pass(rp.stress, 103, [], 103)                     # no fracture: complete
    assert rp.stress == 1.01 * 1.01 and rp.level == 2        # one multiplication per level
    rp.end_pass(rp.stress, 103, [], 103)
    assert rp.stress == 1.01 * 1.01 * 1.01 and rp.stress != 1.01**3


def test_first_pass_obeys_the_same_rule():
    # 18 triangles: one fracture is 50 > 18, so the first level goes on
    sim = Simulation(State.solid(3, 3), seed=0, effects=[Falling(), Fracture(m=3, a=3)])
    sim.compress(passes=2)
    fr = sim.effect("fracture")
    first, second = fr.history
    assert first["first"] and first["fractures"] == 1 and not first["level_complete"]
    assert second["stress"] == first["stress"]
    # 72 triangles: 50 < 72, complete at once
    sim = Simulation(State.solid(6, 6), seed=0, effects=[Falling(), Fracture(m=3, a=3)])
    sim.compress(passes=1)
    fr = sim.effect("fracture")
    assert fr.history[0]["level_complete"] and fr.stress == fr.history[0]["stress"] * 1.01


def test_stop_at_a_number_of_passes():
    sim, log = loose(max_passes=7)
    assert sim.compress() == "passes"
    assert sim.effect("fracture").passes == 7 and len(log.passes) == 7
    assert sim.compress() == "passes" and len(log.passes) == 7
    sim, log = loose()
    assert sim.compress(passes=3) == "passes" and sim.compress(passes=4) == "passes"
    assert [s["pass"] for s in log.passes] == list(range(1, 8))


def test_stop_at_a_stress():
    sim, log = loose()
    sim.compress(passes=1)
    limit = sim.effect("fracture").stress * 1.05
    sim, log = loose(max_stress=limit)
    assert sim.compress() == "stress"
    fr = sim.effect("fracture")
    assert fr.stress > limit
    assert all(s["stress"] <= limit for s in log.passes)
    assert fr.level >= 5


def test_stop_at_a_triangle_count():
    sim, log = loose(max_triangles=90)
    assert sim.compress() == "triangles"
    assert len(sim.state) >= 90
    assert all(s["n"] < 90 for s in log.passes)


def test_compress_needs_a_limit_and_a_fracture_effect():
    sim, _ = loose(iterations=2)
    with pytest.raises(SceneError):
        sim.compress()
    with pytest.raises(SceneError):
        sim.compress(passes=-1)
    plain = Simulation(State.solid(3, 3), seed=0, effects=[Falling()])
    with pytest.raises(SceneError):
        plain.compress(passes=1)
