"""The built-in suite is generated and checked against itself and a tape-driven replay (CI)."""

from triclast import golden
from triclast.cli import main
from triclast.golden import check, suite
from triclast.simulation import Simulation


def test_suite_generated_checked_and_replayed(tmp_path, capsys):
    # how long this takes is a benchmark's business (bench/), not a test's: a timed test fails on a busy machine
    assert main(["golden", "--suite", str(tmp_path / "suite"), "--quiet"]) == 0
    for name in suite.names():
        d = tmp_path / "suite" / name
        g = golden.load(d)
        assert g.manifest["name"] == name
        assert main(["check", str(d), str(d), "--out", str(tmp_path / "out" / name), "--quiet"]) == 0
        # a candidate driven by the tape follows every scene of the suite (R14)
        sc = g.scene
        effects = sc.build_simulation().effects
        sim = Simulation(sc.build_state(), stream=g.replay_stream(), effects=effects, events=True, tape=True)
        cand = tmp_path / "replay" / name
        golden.generate(sc, cand, sim=sim, verify=False)
        rep = check.compare(g, check.load_candidate(cand))
        assert rep.status == "agree", (name, rep.text())
    assert "AGREE" in capsys.readouterr().out


def test_hand_made_cases_do_what_their_names_say(tmp_path):
    """Each hard case really contains the situation it is named after."""
    from fractions import Fraction

    def events(name):
        out = tmp_path / name
        golden.generate(suite.scene(name), out)
        return golden.load(out)

    g = events("slide-hypotenuse")
    # R7: a slide along a hypotenuse to the floor, longer than one unit
    assert any(e["k"] == "move" and e["dir"] in "LR" and Fraction(e["drop"]) > 1 and e["blocker"] == -1 for e in g.events)
    g = events("corner-on-corner")
    # triangle 1 touches triangle 0 only at the corner (1, 1) and falls past it to the floor
    assert {"k": "move", "id": 1, "dir": "D", "drop": "1/1", "blocker": -1, "p": ["1/1", "1/1"]} in g.events
    g = events("wrap-around")
    # R3: some move crosses x = W and is stored again with 0 <= P.x < W
    W = g.scene.width
    st = g.replayer()
    crossed = False
    for ev in g.events:
        if ev["k"] == "move":
            x0 = st.state[ev["id"]].vertices()[0][0]
            st.apply(ev)
            x1 = Fraction(ev["p"][0])
            crossed |= (ev["dir"] == "R" and x1 < x0) or (ev["dir"] == "L" and x1 > x0)
            assert 0 <= x1 < W
        else:
            st.apply(ev)
    assert crossed
    g = events("fragment-cascade")
    assert g.run["max_generation"] >= 8 and sum(e["k"] == "split" for e in g.events) > 40
