"""No silent non-finite or diverged result, changed step counts said, counts bounded (issues 19.1 and 19.3).

Independent checks: an HBM sweep of the undamped SDOF pair is flagged unstable at w_m = 2 Omega_n (the centre
of Mathieu's principal parametric-resonance zone, a closed-form fact) and not at w_m = 1.5 Omega_n (between
the first two zones); the diverging time run is the one whose Floquet multiplier exceeds 1. The rest are
regressions of the listed cases and consistency checks of the cost estimates.
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

from gearmj import budget
from gearmj.errors import ModelError, SimulationError
from gearmj.analysis.sweeps import shown_value
from gearmj.floquet import ratio_axis
from gearmj.lumped.run import run_lumped
from gearmj.lumped.sweep import sweep
from gearmj.model import load_model
from gearmj.sanity import check_growth, non_finite_paths, require_finite
from conftest import model_path
from errorlines import error_line, exit_status

SPUR = str(model_path("nasa_art_spur"))
UNDAMPED = ["damping.mesh_ratio=0", "damping.bearing_ratio=0"]


def test_hbm_inside_the_principal_instability_zone_says_so():
    model = load_model(SPUR, UNDAMPED)
    axis = ratio_axis(model, 1)
    speeds = [axis.speed(1.5), axis.speed(2.0)]
    result = sweep(model, "speed", speeds, "hbm", dof=1)
    assert result.max_floquet_multiplier[0] <= 1 + 1e-6 < result.max_floquet_multiplier[1]
    assert len(result.warnings) == 1 and f"speed = {shown_value('speed', speeds[1])}" in result.warnings[0]
    assert "unstable periodic orbit" in result.warnings[0]


def test_a_diverging_time_run_is_a_simulation_error_with_exit_status_3(capsys):
    model = load_model(SPUR, UNDAMPED)
    with pytest.raises(SimulationError, match=r"diverged: the DTE oscillation grew .* parametric instability"):
        run_lumped(model, method="time", cycles=600)
    argv = ["run", SPUR, "--method", "time", "--cycles", "600", *(a for s in UNDAMPED for a in ("--set", s))]
    assert re.search(r"diverged: .* \|rho\| = 1\.\d+ > 1", error_line(capsys, argv, status=3))
    stable = run_lumped(load_model(SPUR), method="time", cycles=40)  # damped: no error, finite
    assert np.all(np.isfinite(stable.outputs["dte_m"]))


def test_non_finite_checks():
    with pytest.raises(SimulationError, match=r"output dte_m is not finite from t = 0.2 s"):
        require_finite("run", np.array([0.0, 0.1, 0.2]), {"dte_m": np.array([1.0, 2.0, np.nan])})
    with pytest.raises(SimulationError, match="DTE is not finite"):
        check_growth("run", np.array([0.0, np.inf]), 1, 2, None)
    payload = {"a": [1.0, float("nan")], "b": {"c": np.array([[0.0, np.inf]])}, "d": "text", "e": None}
    assert non_finite_paths(payload) == ["a[1]", "b.c[0][1]"]


def test_non_finite_values_in_a_result_are_flagged(capsys, monkeypatch):
    import json

    import gearmj.studies.info as info

    real = info.info_payload
    monkeypatch.setattr(info, "info_payload", lambda *a: {**real(*a), "mesh_frequency_hz": float("nan")})
    assert exit_status(["info", SPUR, "--json"]) == 0
    captured = capsys.readouterr()
    payload = json.loads(captured.out)
    assert payload["mesh_frequency_hz"] is None
    assert payload["non_finite"] == {"count": 1, "paths": ["mesh_frequency_hz"]}
    assert "not finite" in captured.err


@pytest.mark.parametrize(("options", "fragment"), [
    (["--steps-per-cycle", "8"], "8 RK4 steps per mesh cycle were raised to 256"),
    (["--set", 'solver.timestep="0.5 ms"'], "solver.timestep = 0.0005 s was changed to 9.375e-06 s"),
])
def test_a_changed_step_count_or_timestep_is_a_warning(options, fragment, capsys):
    assert exit_status(["run", SPUR, "--dof", "1", *options]) == 0
    assert fragment in capsys.readouterr().err


def test_cases_the_long_fuzz_campaign_found(capsys):
    """A map at a tiny frequency ratio (RK4 monodromy diverged: LinAlgError) is refused; MuJoCo's --steps that
    are no multiple of the stiffness positions (shape mismatch in compare) are rounded up with a warning."""
    line = error_line(capsys, ["stability", SPUR, "--ratio", "0.001953125:1.0:2", "--terms", "1", "--method",
                               "floquet"])
    assert "too coarse for the highest natural frequency" in line
    assert exit_status(["compare", SPUR, "--set", "stiffness.positions=513", "--steps", "256", "--json"]) == 0
    assert "256 RK4 steps per mesh cycle were raised to 513" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [
    ["info", SPUR, "--cycle-points", "1000000000"],
    ["stiffness", SPUR, "--torque", "1:2:1000000000"],
    ["stiffness", SPUR, "--set", "stiffness.positions=100000000"],
    ["run", SPUR, "--steps-per-cycle", "1000000000"],
    ["compare", SPUR, "--steps", "1000000000"],
    ["friction", SPUR, "--speed-points", "1000000000"],
    ["stability", SPUR, "--ratio", "1:2:1000000000"],
    ["sweep", SPUR, "--speed", "100:200:1000000000 rpm"],
])
def test_huge_counts_are_refused_with_the_estimate(argv, capsys):
    line = error_line(capsys, argv)
    assert "of memory (estimate)" in line and "available" in line


def test_time_estimate_refusal(monkeypatch):
    monkeypatch.setattr(budget, "available_memory", lambda: 2.0**50)
    with pytest.raises(ModelError, match=r"would take about .* \(estimate; the limit is 1 days\)"):
        budget.require("x", budget.stiffness_cost(256, 2).times(10**9), "use fewer")


def test_the_whine_grid_is_refused_when_it_does_not_fit(monkeypatch, capsys):
    """The plausible 50 023 rpm of the issue needed 11.4 GB; on a machine with 4 GB it is refused up front."""
    monkeypatch.setattr(budget, "available_memory", lambda: 4.0 * 2**30)
    line = error_line(capsys, ["noise", str(model_path("nasa_spur_perfect")), "--set",
                                          'operating.speed="50023 rpm"'])
    assert "the whine up to 70032.2 Hz" in line and "GB of memory (estimate)" in line


def test_cost_estimates_bound_the_measured_peak():
    """Consistency: the estimate of a PEM analysis and of a lumped run is at least the traced peak memory."""
    import tracemalloc

    model = load_model(SPUR)
    from gearmj.geometry.spur import spur_geometry
    from gearmj.stiffness import mesh_stiffness

    geom = spur_geometry(model)
    bigger = dataclasses.replace(model, stiffness=dataclasses.replace(model.stiffness, positions=4096))
    tracemalloc.start()
    mesh_stiffness(bigger, geom)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert budget.stiffness_cost(4096, geom.pairs).memory >= peak
    assert math.isfinite(budget.lumped_cost(6, 512, 40).seconds)


@pytest.mark.parametrize("contact", ["linear", "unilateral"])
def test_time_runs_refuse_a_step_count_beyond_the_machine_in_the_library(contact):
    """A time run's steps are estimated where they are integrated (a shooting run that falls back to time, or a
    library call, bypasses the CLI's estimate): 10^12 cycles gave a MemoryError in the contact integrator."""
    from gearmj.lumped.run import run_lumped
    from gearmj.model.loader import load_train

    train = load_train(SPUR, [f'mesh.contact="{contact}"'])
    with pytest.raises(ModelError, match=r"a time integration of .* needs about .* TB of memory \(estimate\)"):
        run_lumped(train, method="time", cycles=10**12)


def test_sweep_costs_count_the_meshes_of_planetary_sets(capsys):
    """Every sweep of a train of planetary sets only crashed with StopIteration (the cost estimate looked for a
    parallel mesh; found by the fuzz campaign). The estimate counts the set's two mesh kinds and its planets."""
    from gearmj.model.cost import stiffness_analyses, sweep_value_cost, train_coordinates
    from gearmj.model.loader import load_train

    train = load_train(model_path("planetary_set"))
    assert stiffness_analyses(train) == 2 and train_coordinates(train) == 6 * len(train.shafts) + 1 + 3 * (4 + 3)
    assert sweep_value_cost(train, True, False).seconds > sweep_value_cost(train, False, False).seconds > 0
    line = error_line(capsys, ["sweep", str(model_path("planetary_set")), "--speed", "1:2:1000000000"])
    assert "of memory (estimate)" in line


@pytest.mark.parametrize("engine", ["lumped", "mujoco"])
def test_the_library_refuses_a_huge_run_before_allocating(engine):
    """The estimate is the library's (``gearmj.run``), not only the CLI's."""
    import gearmj

    with pytest.raises(gearmj.ModelError, match="of memory"):
        gearmj.run("nasa_art_spur", engine, gearmj.RunOptions(steps_per_cycle=10**9, method="time" if engine ==
                                                              "lumped" else None))
