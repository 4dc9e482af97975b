"""Invariants of a compression: no overlaps, everything resting, area and draws conserved."""

from triclast.effects import Falling, Removal, Replenishment
from triclast.effects.coordination import Coordination
from triclast.effects.fracture import Fracture
from triclast.measures import total_area
from triclast.simulation import Simulation
from triclast.state import State


def test_thirty_passes_on_a_loose_six_by_six():
    sim = Simulation(
        State.solid(6, 6),
        seed=0,
        effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3)],
    )
    sim.initialise(100)
    area = total_area(sim.state)
    n0 = len(sim.state)
    drawn = sim.stream.drawn
    fr = sim.effect("fracture")
    sim.compress(passes=30)
    sim.check()                                     # no overlaps, everything rests
    assert total_area(sim.state) == area
    assert fr.passes == 30
    assert len(sim.state) == n0 + fr.fractures      # every fracture adds one triangle
    assert sum(s["n"] for s in fr.history) <= sim.stream.drawn - drawn   # fracture draws + diagonals
    assert fr.contacts.update() == Coordination(sim.state, incremental=False).update()


def test_cache_does_not_change_the_run():
    def run(incremental):
        sim = Simulation(
            State.solid(5, 5),
            seed=7,
            effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3, incremental=incremental)],
            tape=True,
        )
        sim.initialise(50)
        sim.compress(passes=25)
        return sim.state.exact_vertices(), sim.stream.tape, sim.effect("fracture")

    a_state, a_tape, a_fr = run(True)
    b_state, b_tape, b_fr = run(False)
    assert a_state == b_state and a_tape == b_tape
    assert a_fr.c_computed < b_fr.c_computed and b_fr.c_saved == 0
