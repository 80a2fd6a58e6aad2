"""Run-ups (speed ramps and drive profiles) in both engines, order tracks, and the Campbell diagram.

Independent checks:
- a slow ramp through a resonance (SDOF, mesh damping 0.1, 5000 -> 8000 rpm in 1 s): the order tracks of mesh orders
  1 and 2 equal the periodic steady states by shooting at every block's speed within 2 % (measured 0.5 %);
- a torque step on the frictionless pair accelerates it as a rigid body: d Omega_p / dt = Delta T / J_eff with
  J_eff = J_p + J_g (r_bp / r_bg)^2 (Newton; the mesh vibration averages out);
- Campbell crossings of the SDOF pair at 60 f_n / order with f_n = sqrt(k_m / m_e) / 2 pi (He 2.21), and of the
  three-stage train at the rigid-gear model's frequencies (Friswell et al., tests/test_train_physics.py) / order.
Consistency checks (labelled): MuJoCo against the lumped engine on a ramp (the same RK4 steps, actual phase, command
per step); a constant command through the run-up machinery against the steady state at the speed it settles at.
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from gearmj import AssumptionWarning, ModelError
from gearmj.analysis.orders import TrackingOptions
from gearmj.cli import main
from gearmj.geometry.spur import spur_geometry
from gearmj.lumped.run import run_lumped
from gearmj.lumped.sweep import model_at
from gearmj.mesh.spur import effective_mass
from gearmj.model.loader import load_train
from gearmj.model.resolve import speed_driven
from gearmj.stiffness import mesh_stiffness
from gearmj.studies.campbell import campbell_diagram, campbell_orders
from gearmj.studies.ramp import RunUpOptions, integrate, prepare, record_outputs, run_up
from gearmj.system.drive import DriveProfile, parse_ramp, read_profile

from conftest import MODELS
from test_train_physics import rigid_gear_frequencies

SPUR = MODELS / "nasa_art_spur.toml"
RPM = math.pi / 30


@pytest.mark.slow
def test_slow_ramp_order_tracks_equal_the_steady_state_sweep():
    """The ramp passes the resonance of mesh order 2 with the SDOF mode (peak 1.8 x the off-resonance level near
    6800 rpm); each block of 8 revolutions is compared with the shooting steady state of the same speed-driven
    model at the block's (actual) speed."""
    train = load_train(SPUR, ["damping.mesh_ratio=0.1"])
    options = RunUpOptions(dof=1, mesh_orders=2, steps_per_cycle=256, outputs=("dte_m",))
    result = run_up(train, parse_ramp("5000:8000rpm", "1s"), "lumped", options)
    motor = speed_driven(train)

    def steady_dte(speed_rpm: float) -> np.ndarray:
        return run_lumped(model_at(motor, "speed", speed_rpm * RPM), 1, steps_per_cycle=256).harmonics["dte_m"]

    for track in result.extra["run_up"]["tracks"][:2]:
        order = round(track["order"] / 25)
        steady = [steady_dte(speed)[order - 1] for speed in track["speeds_rpm"]]
        assert len(steady) > 20
        np.testing.assert_allclose(track["amplitude"]["dte_m"], steady, rtol=0.02, err_msg=track["label"])
    assert max(steady) > 1.5 * min(steady)                            # the resonance is in the range


def test_torque_step_accelerates_the_frictionless_pair_as_a_rigid_body():
    """Drive torque T_p + 20 N m against the brake T_g = T_p r_bg / r_bp for 40 ms: the pinion's mean speed rises at
    20 N m / J_eff (1e-3 of the slope, the fit over the record), in both engines."""
    train = load_train(SPUR, ["friction.mu=0", 'operating.speed="3000 rpm"'])
    pair = train.meshes["mesh"].pair
    geom = spur_geometry(pair)
    nominal = pair.operating.torque
    profile = DriveProfile("torque", np.array([0.0, 0.04]), np.array([nominal + 20.0, nominal + 20.0]), "step")
    setup = prepare(train, profile)
    j_eff = pair.pinion.polar_inertia + pair.gear.polar_inertia * (geom.pinion.base_radius / geom.gear.base_radius) ** 2
    for engine in ("lumped", "mujoco"):
        record = integrate(setup, engine)
        slope = np.polyfit(record.time, record.q_rate[:, setup.loads.drive], 1)[0]
        assert slope == pytest.approx(20.0 / j_eff, rel=1e-3), engine


@pytest.mark.slow
def test_mujoco_agrees_with_the_lumped_engine_on_a_ramp():
    """Consistency (not physics): 6-DOF pair with errors on both gears, 2000 -> 2600 rpm in 30 ms: every output of
    the two records within 1e-8 of its largest value."""
    train = load_train(SPUR, ['pinion.errors.runout="5 um"', "gear.errors.grade=6"])
    setup = prepare(train, parse_ramp("2000:2600rpm", "0.03s"))
    lumped, mujoco = (record_outputs(setup, integrate(setup, engine)) for engine in ("lumped", "mujoco"))
    for name in ("dte_m", "xp_m", "fpbx_n", "fgby_n", "normal_0_n", "pinion_angle_rad"):
        assert np.abs(lumped[name] - mujoco[name]).max() < 1e-8 * np.abs(lumped[name]).max(), name


def test_a_constant_command_settles_on_the_steady_state_of_its_actual_speed():
    """Consistency: 1400 rpm held for 0.4 s; the servo lets the speed settle below the command (the friction loss);
    the tracks of mesh orders 1-2 equal the shooting steady state at that speed (the actual phase adds the
    modulation by the vibratory rotation: 0.1 %, 0.6 % measured)."""
    train = load_train(SPUR)
    speed = 1400 * RPM
    profile = DriveProfile("speed", np.array([0.0, 0.4]), np.array([speed, speed]), "hold")
    result = run_up(train, profile, "lumped", RunUpOptions(mesh_orders=2, outputs=("dte_m",),
                                                           tracking=TrackingOptions(revolutions=4)))
    tracks = result.extra["run_up"]["tracks"]
    actual = tracks[0]["speeds_rpm"][-1]
    assert 0.98 * 1400 < actual < 1400
    steady = run_lumped(model_at(speed_driven(train), "speed", actual * RPM)).harmonics["dte_m"]
    for track, tolerance in zip(tracks[:2], (0.005, 0.01)):
        assert track["amplitude"]["dte_m"][-1] == pytest.approx(steady[round(track["order"] / 25) - 1], rel=tolerance)


def test_profile_files_state_their_units(tmp_path):
    path = tmp_path / "run_up.csv"
    path.write_text("# motor run-up\ntime [ms], speed (rpm)\n0, 500\n500, 1500\n1000, 1500\n")
    profile = read_profile(path)
    assert profile.kind == "speed" and profile.duration == pytest.approx(1.0)
    assert profile.values.tolist() == pytest.approx([500 * RPM, 1500 * RPM, 1500 * RPM])
    assert profile.angle(np.array([1.0]))[0] == pytest.approx((1000 * 0.5 + 1500 * 0.5) * RPM)
    path.write_text("time [s], torque [lbf*in]\n0, 100\n1, 200\n")
    assert read_profile(path).values[1] == pytest.approx(200 * 0.1129848290276167)


@pytest.mark.parametrize("text, match", [
    ("time [s], speed\n0, 1\n1, 2\n", "header .* must name 'time \\[unit\\]'"),
    ("time [s], speed [kg]\n0, 1\n1, 2\n", "header 'speed \\[kg\\]'"),
    ("time [s], speed [rpm]\n0, 100\n0, 200\n", "the times must start at 0 s and increase"),
    ("time [s], speed [rpm]\n0, 100\n1, -5\n", "speeds must be positive"),
    ("time [s], speed [rpm]\n0, 100\n1, fast\n", "every row after the header holds two numbers"),
])
def test_bad_profiles_are_refused_with_the_file_named(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ModelError, match=match):
        read_profile(path)


def test_drive_and_profile_must_fit():
    train = speed_driven(load_train(SPUR))
    torque = DriveProfile("torque", np.array([0.0, 0.1]), np.array([200.0, 220.0]), "t")
    with pytest.raises(ModelError, match="a torque profile sets the drive torque: it needs a torque drive"):
        prepare(train, torque)
    with pytest.raises(ModelError, match="--ramp '500' is not of the form A:B"):
        parse_ramp("500", "1s")
    with pytest.raises(ModelError, match="--duration -1 s must be positive"):
        parse_ramp("500:800rpm", "-1 s")


@pytest.mark.slow
def test_cli_run_up_json_and_usage(capsys, tmp_path):
    assert main(["run", str(SPUR), "--ramp", "3000:3400rpm", "--duration", "0.16s", "--json", "--plot",
                 str(tmp_path)]) == 0
    payload = json.loads(capsys.readouterr().out)
    run_up = payload["run_up"]
    assert payload["method"] == "run-up" and run_up["profile"]["values_rpm"] == pytest.approx([3000, 3400])
    labels = [t["label"] for t in run_up["tracks"]]
    assert labels == ["mesh order 1", "mesh order 2", "mesh order 3", "mesh order 4", "pinion 1x"]
    assert any("gear 1x left out: the shaft turns 6.85 times" in w for w in payload["warnings"])
    assert set(run_up["waterfall"]) == {"dte_m"} and "amplitude_db" in run_up["waterfall"]["dte_m"]
    assert (tmp_path / "waterfall_dte_m.png").exists() and (tmp_path / "order_tracks_dte_m.png").exists()
    assert main(["run", str(SPUR), "--ramp", "3000:3400rpm"]) == 2
    assert "--ramp A:B needs --duration T" in capsys.readouterr().err
    assert main(["run", str(SPUR), "--ramp", "3000:3400rpm", "--duration", "0.2s", "--method", "time"]) == 2
    assert "--method: not used by a run-up" in capsys.readouterr().err


def test_campbell_crossings_of_the_sdof_pair_are_its_natural_frequency_over_the_order():
    """mu = 0, SDOF: one mode f_n = sqrt(k_m / m_e) / 2 pi (He 2.21; k_m the cycle mean of the pair's stiffness) that
    does not move with speed; mesh order n (pinion order 25 n) crosses it at 60 f_n / (25 n) rpm (1e-9)."""
    train = load_train(SPUR, ["friction.mu=0"])
    pair = train.meshes["mesh"].pair
    k_m = float(mesh_stiffness(pair).total_stiffness.mean())
    f_n = math.sqrt(k_m / effective_mass(pair, spur_geometry(pair))) / (2 * math.pi)
    orders, labels = campbell_orders(train, 1)
    assert labels == ["mesh order 1", "mesh order 2", "mesh order 3", "pinion 1x", "gear 1x"]
    diagram = campbell_diagram(train, np.linspace(1000, 20000, 39) * RPM, orders, 1)
    assert diagram.natural_frequencies_hz[:, 0] == pytest.approx(f_n, rel=1e-9)
    crossings = {c.order: c.speed_rpm for c in diagram.crossings}
    for n in (1, 2, 3):
        assert crossings[25 * n] == pytest.approx(60 * f_n / (25 * n), rel=1e-9)


def test_campbell_of_a_train_in_the_rigid_gear_limit(capsys):
    """Three-stage train, dof 1, frictionless, rectangular mesh stiffness 1e13 N/m per pair: the crossings of every
    mesh order with the two lowest modes sit at 60 f / order with f of the rigid-gear torsional model (2e-5, the
    mesh compliance left); through the CLI (--json keys of the contract)."""
    model = MODELS / "three_stage_reduction.toml"
    overrides = ["stiffness.method=rectangular", "stiffness.single_pair=1e13", "friction.mu=0"]
    reference = rigid_gear_frequencies(load_train(model, overrides))
    assert main(["campbell", str(model), "--dof", "1", "--orders", "1", "--speed", "100:3000:30 rpm", "--json"]
                + [a for o in overrides for a in ("--set", o)]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert {"speeds_rpm", "natural_frequencies_hz", "crossings"} <= set(payload)
    mesh_orders = [o for o, label in zip(payload["orders"], payload["order_labels"]) if "mesh order" in label]
    assert len(mesh_orders) == 4
    found = {(c["order"], c["mode"]): c["speed_rpm"] for c in payload["crossings"]}
    for order in mesh_orders:
        for mode, frequency in enumerate(reference):
            speed = 60 * frequency / order
            if 100 < speed < 3000:
                assert found[(order, mode)] == pytest.approx(speed, rel=2e-5)


def test_campbell_lines_of_a_planetary_set_are_its_mesh_frequency():
    """Ring held, carrier out (28/26/80): every mesh of the set meshes at z_r Omega_c = z_r z_s / (z_s + z_r) Omega_s
    (planetary kinematics; in the carrier frame z_s (Omega_s - Omega_c)), one line per mesh order for the 8 meshes."""
    orders, labels = campbell_orders(load_train(MODELS / "planetary_set.toml"), 6, 2)
    mesh = [o for o, label in zip(orders, labels) if "mesh order" in label]
    assert [label for label in labels if "mesh order" in label] == ["stage mesh order 1", "stage mesh order 2"]
    assert mesh == pytest.approx([80 * 28 / 108, 2 * 80 * 28 / 108], rel=1e-12)


@pytest.mark.slow
def test_a_helical_run_up_says_when_part_of_the_face_pulls():
    """The linear 12-DOF helical law lets a slice of the contact lines pull; a run-up checks the slices along its
    record at the meshes' actual roll, as a steady run does. The bundled helical pair at 100 lb-in (zeta_m 0.005)
    ramped through its separating resonance (19000 -> 20200 rpm in 0.1 s) warns, with a lowest line load within
    15 % of the steady shooting orbit's at 19600 rpm (consistency: measured -4338 vs -4134 N/m, the ramp crosses the
    peak); the same pair ramped 15000 -> 16000 rpm, away from it, does not."""
    light = ['operating.torque="100 lbf*in"', "damping.mesh_ratio=0.005"]
    helical = MODELS / "nasa_art_helical.toml"
    options = RunUpOptions(dof=12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AssumptionWarning)   # the K_Hbeta > 2 warning of the compilation
        ramp = run_up(load_train(helical, light), parse_ramp("19000:20200rpm", "0.1s"), "lumped", options)
        calm = run_up(load_train(helical, light), parse_ramp("15000:16000rpm", "0.05s"), "lumped", options)
        steady = run_lumped(load_train(helical, light + ['operating.speed="19600 rpm"']), 12)

    def lowest(warnings_: list[str]) -> float:
        message = next(w for w in warnings_ if w.startswith("face separation"))
        return float(message.split("line load of ")[1].split(" N/m")[0])

    assert lowest(ramp.warnings) < 0
    assert lowest(ramp.warnings) == pytest.approx(lowest(steady.warnings), rel=0.15)
    assert not any("separation" in w for w in calm.warnings)
