import os as _os
from pathlib import Path as _Path

import pytest
from hypothesis import HealthCheck as _HealthCheck
from hypothesis import settings as _settings

from triclast.effects import Falling, Removal, Replenishment
from triclast.rng import ReplayStream
from triclast.scene import build_hand_made
from triclast.simulation import Simulation

# the figure tests' shared rules report a failed assertion as the tests themselves do
pytest.register_assert_rewrite("figure_rules")


def falling_sim(width, height, triangles, draws=(), ids=None, events=True, kernel=None):
    """A simulation of a hand-made scene with only the falling effect, on scripted draws (in *kernel*, default exact)."""
    state = build_hand_made(width, height, triangles, ids=ids)
    if kernel is not None:
        state = state.copy(kernel)
    return Simulation(state, stream=ReplayStream(list(draws), tape=True), effects=[Falling()], events=events)


#: the kernels whose answers must be the contract's (the differential and metamorphic tests run in each)
CERTIFIED = ("exact", "shapely")
#: the kernels the hard cases run in: the certified ones, and the Shapely kernel sweeping by GEOS as well, since its
#: predicate and float entry drop are another path to the same answers (a few seconds more on these small scenes)
HARD_CASE_KERNELS = {"exact": {}, "shapely": {}, "shapely-geos": {"sweeps": "geos"}}


@pytest.fixture(params=list(HARD_CASE_KERNELS))
def kernel(request):
    """A kernel the hard cases must agree in; a Shapely one must never have doubted itself."""
    from triclast.kernel.modes import make_kernel

    k = make_kernel(request.param.removesuffix("-geos"), **HARD_CASE_KERNELS[request.param])
    yield k
    if k.name == "shapely":
        from triclast.kernel.shapely_kernel import SWEEP_EVENT, SWEEP_GRID

        # GEOS and the float entry disagreeing would be counted here: it must not happen
        assert k.fallbacks[SWEEP_EVENT] == 0 and k.fallbacks[SWEEP_GRID] == 0, k.fallbacks


def coords(sim, tid):
    """Vertices of triangle *tid* as tuples of Fractions."""
    return sim.state[tid].vertices()


@pytest.fixture
def make_falling():
    return falling_sim


def init_sim(nx=10, ny=10, seed=0, pattern="/", events=False, tape=False):
    from triclast.state import State

    return Simulation(State.solid(nx, ny, pattern), seed=seed,
                      effects=[Removal(), Falling(), Replenishment(pattern)], events=events, tape=tape)


# --- hypothesis profiles (robustness suite, docs/robustness.md) ---------------
# "ci" (default) keeps the whole suite fast; HYPOTHESIS_PROFILE=long runs many more examples.

_settings.register_profile(
    "ci", max_examples=60, deadline=None, derandomize=True, print_blob=True,
    suppress_health_check=[_HealthCheck.too_slow, _HealthCheck.filter_too_much, _HealthCheck.data_too_large],
)
_settings.register_profile(
    "long", max_examples=3000, deadline=None, print_blob=True,
    suppress_health_check=[_HealthCheck.too_slow, _HealthCheck.filter_too_much, _HealthCheck.data_too_large],
)
_settings.load_profile(_os.environ.get("HYPOTHESIS_PROFILE", "ci"))


# --- the quick subset: `python3 -m pytest -m quick` -----------------------------
# Every rule family (R1-R20, a file each or a few tests of one), the kernels, the hard cases, the inputs, the files
# and the commands' checks, and the doctests; well under 2 minutes on a free 2-core machine (README).  The whole
# suite adds the long studies of each family: hypothesis at full size, the differential and metamorphic sweeps,
# the paper, the ensembles, the checkpoints and the browser.  A file named here is quick whole; FILE::TEST names
# one test (with all its parameters).
QUICK = (
    "test_r01_r05_geometry.py", "test_r06_r07_maxfall.py", "test_r07_sweep_over_candidates.py",
    "test_r08_r11_rule_and_settling.py",
    "test_r12_initialisation.py", "test_r13_r14_measures_and_stream.py", "test_r13_subsample_flow.py", "test_r13_exact_areas.py",
    "test_r15_coordination.py", "test_r16_weibull.py", "test_r17_passes.py", "test_r17_r18_compression_invariants.py",
    "test_r18_ramp.py", "test_r19_implicit.py", "test_r13_settlement.py", "test_r21_r27_load_paths.py",
    "test_r21_fair_share_suite_unchanged.py",
    "test_robust_metamorphic.py::test_r20_determinism_same_scene_same_draws_same_hash",
    "test_robust_metamorphic.py::test_r04_split_children_tile_the_parent_exactly",
    "test_robust_cases.py", "test_robust_precision.py", "test_robust_inputs.py", "test_shapely_kernel.py",
    "test_geometry_adapter.py", "test_accuracy_metrics.py", "test_accuracy_modes.py", "test_index.py",
    "test_api_engine_author.py", "test_fractal_fit.py", "test_diagnostics.py", "test_display.py",
    "test_golden_files.py", "test_golden_schema.py", "test_golden_suite.py", "test_check_candidate.py",
    "test_check_divergence.py", "test_view_page.py", "test_view_vtk.py", "test_cli_init.py", "test_run_versions.py",
    "test_progress.py::test_a_bar_in_a_log_prints_a_line_every_period_while_its_count_does_not_move",
    "test_progress.py::test_init_in_a_log_prints_its_iterations_as_it_goes_and_nothing_when_quiet",
    "test_quick_subset.py",
)
_SRC = _Path(__file__).resolve().parents[1] / "src"


def pytest_collection_modifyitems(config, items):
    for item in items:
        name = item.path.name
        if (name in QUICK or f"{name}::{getattr(item, 'originalname', '')}" in QUICK
                or item.path.is_relative_to(_SRC)):  # the doctests
            item.add_marker(pytest.mark.quick)
