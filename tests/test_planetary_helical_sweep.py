"""Steady-state sweeps of a helical planetary set (the train system at dof 12, shot at every value: the ordinary
train sweep of gearmj.lumped.sweep) on the bundled planetary_helical.

Independent: the torque sweep's mean sun thrust against T tan(beta_b) / r_bs (ISO 21771 closed form) and its
linearity in T; the speed sweep's resonance peak against the natural frequency of the Campbell diagram (the modal
analysis of the time-averaged set, not the forced solver). Consistency: a sweep value against ``gearmj run`` of the
file at that speed (the sweep's shared stiffness analysis against a set built at that speed).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import gearmj
from gearmj.cli import main
from gearmj.errors import ModelError
from gearmj.studies.campbell import campbell_result
from gearmj.studies.steady_sweep import SweepOptions

from test_planetary_helical_train import HELICAL, closed_forms

#: carrier-frame mesh order per sun revolution, ring held: z_s z_r / (z_s + z_r) = 28 * 80 / 108
MESH_ORDER = 28 * 80 / 108


@pytest.mark.parametrize("options, message", [
    (SweepOptions(method="hbm"), "--method hbm: the helical planetary set 'stage' is swept by shooting"),
    (SweepOptions(dof=6), "--dof 6: planetary.stage is a helical set"),
    (SweepOptions(jobs=2), "runs in this process"),
    (SweepOptions(direction="up"), "a sweep up and down follows the periodic orbits"),
])
def test_what_a_helical_sweep_does_not_take_is_refused(options, message):
    with pytest.raises(ModelError, match=message):
        gearmj.sweep(gearmj.load(HELICAL), "speed", ["3000 rpm"], options)


@pytest.mark.slow
def test_a_speed_sweep_value_is_the_run_at_that_speed(capsys):
    """Consistency: ``gearmj sweep --json`` at 2500 and 3000 rpm (the mesh stiffness analysis shared) equals
    ``gearmj run`` of the file with drive.speed set there (the set built at that speed), to round-off; the sweep
    shoots (``auto`` picks shooting for a helical set)."""
    assert main(["sweep", str(HELICAL), "--speed", "2500:3000:2 rpm", "--harmonics", "4", "--json"]) == 0
    swept = json.loads(capsys.readouterr().out)
    assert swept["method"] == "shooting"
    for j, speed in enumerate(("2500 rpm", "3000 rpm")):
        run = gearmj.run(gearmj.load(HELICAL, **{"drive.speed": speed}), "lumped")
        assert swept["max_floquet_multiplier"][j] == pytest.approx(run.max_floquet_multiplier, rel=1e-12)
        table, swept_table = run.harmonics["stage_sun_planet1"], swept["harmonics"]["stage_sun_planet1"]
        for unit in ("_n", "_m", "_rad"):
            names = [n for n in table if n.endswith(unit)]
            scale = max(np.max(table[n][:4]) for n in names)
            error = max(np.max(np.abs(np.array(swept_table[n][j]) - table[n][:4])) for n in names)
            assert error < 1e-9 * scale, (speed, unit, error / scale)
            assert max(abs(swept["means"][n][j] - np.mean(run.outputs[n])) for n in names) < 1e-9 * max(
                abs(np.mean(run.outputs[n])) for n in names)


@pytest.mark.slow
def test_torque_sweep_mean_thrust_is_t_tan_beta_b_over_r_bs():
    """Independent: frictionless, the mean sun thrust is T tan(beta_b) / r_bs at every torque (measured -1.3e-6, the
    turning frame's known linearisation; the six-DOF model's own sweep, retired: -4.9e-6), the
    ring's opposite (-3.5e-6); the mean normal load of every sun and ring mesh is T / (N r_bs cos beta_b) (the mean torque
    balance; measured 3.6e-6 on every mesh). Linear in T to 2e-8: the stiffness analyses are those of each load, which only the
    frame's 1e-6 sees."""
    model = gearmj.load(HELICAL, **{"friction.mu": 0.0})
    sweep = gearmj.sweep(model, "torque", ["100 N*m", "400 N*m"])
    expected = closed_forms()["thrust"] * sweep.values / 200.0
    thrust = sweep.means["stage_sun_fz_n"]
    assert np.max(np.abs(thrust / expected - 1)) < 1e-5
    assert thrust[1] / thrust[0] == pytest.approx(4.0, rel=1e-7)
    assert np.max(np.abs(sweep.means["stage_ring_fz_n"] / expected + 1)) < 1e-5
    normal = expected / (4 * math.sin(closed_forms()["beta_b"]))   # T tan(beta_b) / r_bs = N W sin(beta_b)
    for n in range(1, 5):
        for central in ("sun", "ring"):
            assert np.max(np.abs(sweep.means[f"stage_{central}_planet{n}_normal_n"] / normal - 1)) < 1e-5
    frame = sweep.to_dataframe()  # the means are columns with their units
    assert np.array_equal(frame["stage_sun_fz_n_mean"], thrust) and frame.attrs["units"]["stage_sun_fz_n_mean"] == "N"


@pytest.mark.slow
def test_speed_sweep_peaks_where_the_mesh_frequency_meets_a_natural_frequency():
    """Independent: lightly damped (zeta 0.5 %), the first mesh order of the sun's axial force peaks where the mesh
    frequency equals the 1680 Hz rotational-axial frequency of the Campbell diagram (modal analysis of the
    time-averaged set), within the sweep's 5 rpm (1.7 Hz) resolution; measured 1678.3 Hz at 4855 rpm against the
    crossing at 4859.9 rpm. (At the file's 2 % damping the peak sits 0.4 % lower: damping and the other modes.)"""
    model = gearmj.load(HELICAL, **{"damping.mesh_ratio": 0.005, "damping.bearing_ratio": 0.005})
    rpm = np.arange(4820.0, 4891.0, 5.0)
    sweep = gearmj.sweep(model, "speed", [f"{v} rpm" for v in rpm], SweepOptions(harmonics=1, steps_per_cycle=192))
    peak = int(np.argmax(sweep.harmonics["stage_sun_planet1"]["stage_sun_fz_n"][:, 0]))
    assert 0 < peak < len(rpm) - 1  # a peak inside the range, not an edge
    f_mesh = rpm[peak] / 60.0 * MESH_ORDER
    diagram = campbell_result(model, np.array([rpm[peak] - 1.0, rpm[peak]]) * math.pi / 30, 1).diagram
    nearest = np.min(np.abs(diagram.natural_frequencies_hz[-1] - f_mesh))
    resolution = 5.0 / 60.0 * MESH_ORDER
    assert nearest < 1.5 * resolution, (f_mesh, nearest)
    crossing = campbell_result(model, np.array([4700.0, 5000.0]) * math.pi / 30, 1).diagram.crossings
    assert min(abs(c.speed_rpm - rpm[peak]) for c in crossing) < 1.5 * 5.0
