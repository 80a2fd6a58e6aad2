"""Planetary sets driven at the carrier (ring held, sun out: the step-up stage of a wind turbine) or at the ring
(carrier held, sun out), through the train path, against independent values: Willis' kinematics and torque ratios in
closed form, Lin & Parker's (1999) published frequencies with their multiplicities, the power balance of the mesh
forces with friction (the friction must dissipate running backwards too), Ohlendorf's mean friction loss of every
mesh, and the sun's torque balance over the periodic steady state. Consistency checks (labelled): the frictionless
set running backwards has the forward set's carrier-frame frequencies (Omega_c -> -Omega_c leaves a gyroscopic
spectrum unchanged); MuJoCo and the lumped engine on a ring-driven star set; the CLI run and info."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gearmj.cli import main
from gearmj.lumped.modal import averaged_frequencies
from gearmj.lumped.orbit import steady_state
from gearmj.model.loader import load_train
from gearmj.system import compile_system, evaluate

from planetary_fixtures import lin_parker_train
from test_planetary_train_physics import (assert_friction_power_balance, assert_static_mesh_loads, assert_table_2,
                                          friction_losses, lin_parker_system, ohlendorf_loss_factor)

Z_S, Z_P, Z_R = 36, 24, 84


@pytest.mark.parametrize("held", ["ring", "carrier"])
def test_willis_speeds_and_static_torques_driven_at_the_other_member(held, tmp_path):
    """Drive on the carrier (ring held) or the ring (carrier held), 250 N m at 1 rpm, load on the sun. Closed form
    (Willis, z_s (w_s - w_c) = -z_r (w_r - w_c)): w_s / w_c = 1 + z_r / z_s, resp. w_s / w_r = -z_r / z_s; torques
    T_s : T_r : T_c = 1 : z_r / z_s : -(1 + z_r / z_s), so the sun carries T_in / (1 + z_r / z_s), resp.
    T_in z_s / z_r, every mesh W = T_s / (N r_bs) and the held member reacts its Willis share; to 1e-9."""
    train, system = lin_parker_system(tmp_path, 4, held=held, torque=250.0, driven="other")
    part = train.planetary["lp"]
    sun, other = (train.shafts[s].spin * train.shafts[s].speed for s in ("input", "output"))  # about world z
    assert part.input == ("carrier" if held == "ring" else "ring") and part.output == "sun"
    if held == "ring":
        assert sun / other == pytest.approx(1 + Z_R / Z_S, rel=1e-12)
        sun_torque, reaction = 250.0 / (1 + Z_R / Z_S), 250.0 / (1 + Z_R / Z_S) * Z_R / Z_S
    else:
        assert sun / other == pytest.approx(-Z_R / Z_S, rel=1e-12)
        sun_torque, reaction = 250.0 * Z_S / Z_R, -250.0 * Z_S / Z_R * (1 + Z_R / Z_S)
    assert train.loads["out"].torque == pytest.approx(sun_torque, rel=1e-12)
    q = assert_static_mesh_loads(system, part, sun_torque)
    # the held member's reaction along its hinge, in the sense of the sun's static torque
    assert system.outputs[f"lp_{held}_torque_n_m"][0] @ q == pytest.approx(reaction, rel=1e-9)


@pytest.mark.parametrize("planets", [3, 4, 5])
def test_lin_parker_table_2_driven_at_the_carrier(planets, tmp_path):
    """Carrier driven, ring held, at 1e-3 rpm (Lin & Parker's Omega_c = 0 limit): Table 2's frequencies (rtol 1e-3)
    with multiplicities rotational 1, translational 2, planet N - 3."""
    _, system = lin_parker_system(tmp_path, planets, speed=1e-3, driven="other")
    assert_table_2(system, planets)


def test_running_backwards_keeps_the_gyroscopic_spectrum(tmp_path):
    """Consistency: frictionless, the set driven at the carrier at 1000 rpm and the same set driven at the sun at the
    same carrier speed (the opposite Omega_c in the sun-torque sense) have the same carrier-frame frequencies, split
    by the Coriolis terms (rtol 1e-12). With friction they differ (the friction terms reverse with the sliding)."""
    _, backwards = lin_parker_system(tmp_path, 3, speed=1000.0, driven="other")
    _, forwards = lin_parker_system(tmp_path, 3, speed=1000.0 * (1 + Z_R / Z_S))
    a, b = np.sort(averaged_frequencies(backwards)), np.sort(averaged_frequencies(forwards))
    np.testing.assert_allclose(a, b, rtol=1e-12)
    assert np.min(np.diff(a)) < 1e-3 * a.max()  # the translational pairs: split, but not by much


@pytest.mark.parametrize("held", ["ring", "carrier"])
def test_friction_dissipates_when_the_set_runs_backwards(held, tmp_path):
    """Friction 0.1, driven at the carrier (1000 rpm) or the ring, periodic steady state by shooting: at every table
    node the power of all mesh forces on the train's nominal motion is minus He's friction loss of every pair (the
    sliding speeds from the geometry at the reversed carrier-frame speeds), to 1e-9, and the cycle-mean loss is
    positive (a wrong friction sign would make it negative). The Floquet multipliers are inside the unit circle."""
    train, system = lin_parker_system(tmp_path, 3, held=held, mu=0.1, speed=1000.0, driven="other")
    assert_friction_power_balance(train, system)


def test_mean_friction_loss_of_every_mesh_is_ohlendorfs_driven_at_the_carrier(tmp_path):
    """Independent closed form, as for the sun-driven set (test_planetary_train_physics): carrier driven at 1000/3.33
    rpm so that the sun turns at 300 rpm, Coulomb 0.005, the load split equally in double contact: every mesh's
    cycle-mean loss is mu W v H_V (Ohlendorf), W = T_s / (N r_bs), v = r_bs |w_s - w_c|; rtol 4e-3 (the table's
    cell width, as forwards)."""
    mu, torque, planets = 0.005, 100.0 * (1 + Z_R / Z_S), 3
    train = load_train(lin_parker_train(tmp_path, planets, mu=mu, speed=300.0 / (1 + Z_R / Z_S), torque=torque,
                                        single_pair=3e8, positions=960, driven="other"))
    system = compile_system(train)
    part = train.planetary["lp"]
    assert part.pset.operating.sun_torque == pytest.approx(100.0, rel=1e-12)
    trajectory = steady_state(system, 4800).trajectory
    losses = friction_losses(part, system, trajectory.time[:-1], trajectory.q[:-1], trajectory.q_rate[:-1])
    geom = part.geometry
    r_bs = geom.sun_mesh.pinion.base_radius
    speed = r_bs * abs(part.members["sun"].speed - part.members["carrier"].speed)
    load = 100.0 / (planets * r_bs)
    expected = {"sun": mu * load * speed * ohlendorf_loss_factor(geom.sun_mesh, Z_S, Z_P),
                "ring": mu * load * speed * ohlendorf_loss_factor(geom.ring_mesh, Z_P, -Z_R)}
    assert len(losses) == 2 * planets
    for name, loss in losses.items():
        assert loss.mean() == pytest.approx(expected["sun" if "_sun_" in name else "ring"], rel=4e-3), name


@pytest.mark.parametrize("held", ["ring", "carrier"])
def test_sun_torque_balance_over_the_steady_state(held, tmp_path):
    """Independent (angular momentum): over the periodic steady state of the set driven at the carrier (ring held)
    or the ring (carrier held), frictionless, 1000 rpm, the sun's angular momentum is periodic, so the cycle mean of
    its mesh torque r_bs sum N_sn equals the load on the sun (Willis' share of the 250 N m drive). rtol 1e-4: the
    mean of the 480 samples of a response whose rectangular pair stiffness jumps (measured 5.7e-6 and 1.2e-5; the
    sun-driven set 1.9e-5), while the response swings by 2.7 times the mean."""
    train, system = lin_parker_system(tmp_path, 3, held=held, torque=250.0, speed=1000.0, driven="other")
    trajectory = steady_state(system, 480).trajectory
    outputs = evaluate(system, trajectory.time[:-1], trajectory.q[:-1], trajectory.q_rate[:-1])
    r_bs = train.planetary["lp"].geometry.sun_mesh.pinion.base_radius
    torque = sum(outputs[f"lp_sun_planet{n}_normal_{i}_n"] for n in range(1, 4) for i in range(2)) * r_bs
    expected = 250.0 / (1 + Z_R / Z_S) if held == "ring" else 250.0 * Z_S / Z_R
    assert torque.mean() == pytest.approx(expected, rel=1e-4)
    assert np.ptp(torque) > 0.5 * torque.mean()  # a dynamic response, not the static one


def test_mujoco_matches_lumped_on_a_ring_driven_star_set(tmp_path):
    """Consistency: carrier held rigidly, ring driven at 1100 rpm (the sun at 3000), sun out, Coulomb 0.1: a linear
    set in both engines (no turning frame), every output at orders 1-5 agrees to 1e-8 (measured 8.5e-11); 2000 N m
    on the ring keeps every tooth pair in contact."""
    from gearmj.studies.compare import compare

    train = load_train(lin_parker_train(tmp_path, 3, teeth=(29, 25, 79), held="carrier", hold=None, mu=0.1,
                                        speed=1100.0, torque=2000.0, single_pair=3e8, driven="other"))
    result = compare(train, orders=5)
    assert result.max_relative_difference < 1e-8
    assert not result.mujoco.warnings


def test_cli_runs_and_describes_a_carrier_driven_set(tmp_path, capsys):
    """Consistency: ``gearmj info`` gives the step-up ratio w_s / w_c = 1 + z_r / z_s with the sun as the output and
    ``gearmj run`` shoots the set's periodic steady state."""
    path = lin_parker_train(tmp_path, 3, speed=300.0, torque=2000.0, driven="other")
    assert main(["info", str(path), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    (stage,) = payload["planetary"]
    assert stage["output"] == "sun" and stage["ratio"] == pytest.approx(1 / (1 + Z_R / Z_S), rel=1e-12)
    assert main(["run", str(path), "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert not run.get("warnings")


def test_bundled_step_up_stage_runs_in_phase():
    """The bundled ``planetary_step_up`` (28/26/80, N = 4, carrier in at 800 N m and 800 rpm, sun out): the sun's load
    is Willis' 800 z_s / (z_s + z_r) N m (1e-12); its shot steady state is in phase (28 / 4 integer): every planet's
    sun and ring meshes run alike (1e-9 of their swing) and the sun's bearing force cancels (below 1e-9 of the mesh
    forces' swing; Parker 2000, theory)."""
    from conftest import MODELS

    train = load_train(MODELS / "planetary_step_up.toml")
    part = train.planetary["stage"]
    assert (part.input, part.output, part.fixed) == ("carrier", "sun", "ring")
    assert train.loads["generator"].torque == pytest.approx(800.0 * 28 / 108, rel=1e-12)
    system = compile_system(train)
    trajectory = steady_state(system, 512).trajectory
    outputs = evaluate(system, trajectory.time, trajectory.q, trajectory.q_rate)
    for central in ("sun", "ring"):
        first = outputs[f"stage_{central}_planet1_dte_m"]
        for n in range(2, 5):
            assert np.abs(outputs[f"stage_{central}_planet{n}_dte_m"] - first).max() < 1e-9 * np.ptp(first)
    swing = np.ptp(outputs["stage_sun_planet1_normal_0_n"])
    assert max(np.ptp(outputs[f"stage_sun_f{axis}_n"]) for axis in "xy") < 1e-9 * swing
