"""Rich display: SVG of states, triangles and simulations; the size cap; short reprs."""

import xml.etree.ElementTree as ET

import triclast
from triclast import display

NS = "{http://www.w3.org/2000/svg}"


def _parse(svg):
    return ET.fromstring(svg)


def _visible_images(state):
    """(id, k) of every image of a triangle that shows inside [0, W] (computed from exact vertices)."""
    out = set()
    for t in state:
        xs = [x for x, _ in t.vertices()]
        for k in (-2, -1, 0, 1, 2):
            if min(xs) + k * state.W < state.W and max(xs) + k * state.W > 0:
                out.add((t.id, k))
    return out


def test_state_svg_draws_every_visible_image_with_its_exact_vertices_as_tooltip():
    sim = triclast.new_simulation(triclast.solid(6, 6), seed=4)
    triclast.iterate(sim, 40)
    st = sim.state
    root = _parse(st._repr_svg_())
    polys = root.findall(f".//{NS}polygon")
    assert len(polys) == len(_visible_images(st))
    tips = {p.find(f"{NS}title").text for p in polys}
    t = st[st.ids()[-1]]
    (px, py), _, _ = t.vertices()
    assert any(tip.startswith(f"triangle {t.id}, generation {t.r}: ({px}, {py})") for tip in tips)


def test_big_samples_are_rasterised_and_stay_small():
    small = triclast.solid(10, 10)
    big = triclast.solid(40, 40)              # 3200 triangles > MAX_VECTOR
    assert len(big) > display.MAX_VECTOR
    svg = big._repr_svg_()
    root = _parse(svg)
    assert root.findall(f".//{NS}polygon") == []
    assert len(root.findall(f".//{NS}image")) == 1
    vector = display.state_svg(big, max_vector=10**9)
    assert len(svg) < len(vector) / 5
    assert len(svg) < 300_000
    assert "<polygon" in small._repr_svg_()


def test_highlight_and_caption():
    st = triclast.solid(3, 2)
    svg = display.state_svg(st, highlight=[2], caption="look at 2")
    root = _parse(svg)
    red = [p for p in root.findall(f".//{NS}polygon") if p.get("fill") == "#d62728"]
    assert {p.find(f"{NS}title").text.split(",")[0] for p in red} == {"triangle 2"}
    assert "look at 2" in svg


def test_tri_svg_marks_what_it_rests_on():
    sim = triclast.new_simulation(triclast.solid(4, 4), seed=0, effects=["falling"])
    sim.start()
    t = sim.state[13]
    root = _parse(t._repr_svg_())
    red = {p.find(f"{NS}title").text.split(",")[0] for p in root.findall(f".//{NS}polygon")
           if p.get("fill") == "#f4a6a6"}
    assert red == {f"triangle {c}" for c in set(t.cons)}
    gold = [p for p in root.findall(f".//{NS}polygon") if p.get("fill") == "#ffd700"]
    assert len(gold) == 1 and gold[0].find(f"{NS}title").text.startswith("triangle 13,")


def test_simulation_repr_names_pass_and_stress():
    sim = triclast.new_simulation(triclast.solid(3, 3), seed=0, effects=["falling", "fracture"])
    assert "stress not yet known" in repr(sim) and "pass 0" in repr(sim)
    summary = triclast.one_pass(sim)
    text = repr(sim)
    assert "pass 1" in text and f"stress {sim.effect('fracture').stress:.6g}" in text
    assert text.startswith("<Simulation 19 triangles") and len(text) < 160
    assert summary["first"]
    root = _parse(sim._repr_svg_())
    assert "pass 1" in "".join(root.itertext())


def test_generation_colours_differ_between_generations():
    sim = triclast.new_simulation(triclast.solid(3, 3), seed=0, effects=["falling", "fracture"])
    triclast.one_pass(sim)
    fills = {}
    for p in _parse(display.state_svg(sim.state)).findall(f".//{NS}polygon"):
        r = int(p.find(f"{NS}title").text.split("generation ")[1].split(":")[0])
        fills.setdefault(r, set()).add(p.get("fill"))
    assert len(fills) == 2 and all(len(v) == 1 for v in fills.values())
    assert fills[0] != fills[1]


def test_rasterising_leaves_the_pyplot_backend_alone():
    import matplotlib

    before = matplotlib.get_backend()
    matplotlib.use("svg")            # stands for a notebook's inline backend: anything but Agg
    try:
        display.state_svg(triclast.solid(3, 3), max_vector=0)
        assert matplotlib.get_backend() == "svg"
    finally:
        matplotlib.use(before)
