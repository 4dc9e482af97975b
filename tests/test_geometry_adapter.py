"""The Shapely adapter: exact conversion or PrecisionError; independent cross-checks."""

import pytest
import shapely

from conftest import init_sim
from triclast.errors import PrecisionError
from triclast.kernel import shapely_ as geometry
from triclast.scene import build_hand_made
from triclast.state import State


def test_polygon_is_exact_or_refuses():
    st = build_hand_made(4, 4, [(("1/2", 0), ("1/2", 1), ("-1/2", 0))])
    assert list(geometry.polygon(st[0]).exterior.coords)[:3] == [(0.5, 0.0), (0.5, 1.0), (-0.5, 0.0)]
    st.rescale(80)
    st.move(st[0], 1, 0)
    with pytest.raises(PrecisionError, match="triangle 0"):
        geometry.polygon(st[0])


def test_wkb_round_trip_keeps_every_coordinate():
    sim = init_sim(5, 5, seed=1)
    sim.initialise(30)
    back = shapely.from_wkb(geometry.to_wkb(sim.state))
    got = [list(p.exterior.coords)[:3] for p in back.geoms]
    want = [[(float(x), float(y)) for x, y in t.vertices()] for t in sim.state]
    assert got == want


def test_shapely_finds_an_injected_overlap_and_none_in_a_run():
    sim = init_sim(5, 5, seed=2)
    sim.initialise(60)
    assert geometry.overlapping_pairs(sim.state) == []
    bad = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), (("3/2", 0), ("3/2", 1), ("1/2", 0))], validate=False)
    assert geometry.overlapping_pairs(bad) == [(0, 1)]


def test_shapely_contacts_agree_with_exact_coordination():
    from triclast.effects import Falling, Fracture, Removal, Replenishment
    from triclast.simulation import Simulation

    sim = Simulation(State.solid(5, 5), seed=4, effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3)])
    sim.initialise(40)
    sim.compress(passes=40)
    exact = sim.effect("fracture").update_coordination()
    shp = geometry.contacts_within(sim.state)
    assert {k: len(v) for k, v in shp.items()} == exact
