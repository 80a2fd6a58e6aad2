"""Planetary sets with the sun held (carrier in, ring out: an overdrive; or ring in, carrier out), through the train
path, against independent values: Willis' kinematics and torque ratios in closed form; the time-averaged natural
frequencies against an eigenproblem built here from Lin & Parker's (1999) deflection equations with the sun's rotation
on its hold and the central members' translations rigid; the power balance of the mesh forces with friction in both
directions. Consistency (labelled): the train path against phase A's standalone set with the sun held."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from gearmj.lumped.modal import averaged_frequencies

from test_planetary_train_physics import (assert_friction_power_balance, assert_static_mesh_loads,
                                          assert_train_matches_standalone, lin_parker_system)

Z_S, Z_P, Z_R = 36, 24, 84


@pytest.mark.parametrize("driven", ["sun", "other"])
def test_willis_speeds_and_static_torques_with_the_sun_held(driven, tmp_path):
    """Sun held on 1e9 N/m (on u_s), 250 N m at 1 rpm on the carrier (ring out) or on the ring (carrier out).
    Closed form (Willis with w_s = 0): w_r / w_c = 1 + z_s / z_r; T_s : T_r : T_c = 1 : z_r / z_s : -(1 + z_r / z_s),
    so the sun's hold reacts T_c / (1 + z_r / z_s), resp. T_r z_s / z_r, every mesh carries W = T_s / (N r_bs) and the
    load is the output's Willis share; to 1e-9."""
    train, system = lin_parker_system(tmp_path, 4, held="sun", torque=250.0, driven=driven)
    part = train.planetary["lp"]
    carrier, ring = (train.shafts[s].spin * train.shafts[s].speed for s in ("input", "output"))
    assert ring / carrier == pytest.approx(1 + Z_S / Z_R, rel=1e-12)
    assert (part.input, part.output) == (("carrier", "ring") if driven == "sun" else ("ring", "carrier"))
    sun_torque = 250.0 / (1 + Z_R / Z_S) if driven == "sun" else 250.0 * Z_S / Z_R
    load = sun_torque * (Z_R / Z_S if driven == "sun" else 1 + Z_R / Z_S)
    assert train.loads["out"].torque == pytest.approx(load, rel=1e-12)
    q = assert_static_mesh_loads(system, part, sun_torque)
    assert system.outputs["lp_sun_torque_n_m"][0] @ q == pytest.approx(sun_torque, rel=1e-9)


def lin_parker_torsional_frequencies(planets: int, k_sun: float, k_ring: float, alpha_s: float, alpha_r: float,
                                     k_hold: float, k_pin: float, masses: dict) -> np.ndarray:
    """Natural frequencies (Hz) of Lin & Parker's (1999) model with rigid central bearings (x = y = 0 for the sun,
    ring and carrier) and the sun's rotation on the hold ``k_hold`` (N/m on u_s), written here from their
    deflections: delta_sn = -zeta_n sin a_s - eta_n cos a_s + u_s + u_n, delta_rn = zeta_n sin a_r - eta_n cos a_r
    + u_r - u_n, the pin deflections zeta_n and eta_n - u_c. Coordinates u_s, u_r, u_c, then (zeta, eta, u) per
    planet; the rigid rotation (the zero eigenvalue) is dropped."""
    size = 3 + 3 * planets
    stiffness = np.zeros((size, size))
    stiffness[0, 0] = k_hold

    def add(k: float, entries: dict[int, float]) -> None:
        row = np.zeros(size)
        for i, v in entries.items():
            row[i] += v
        stiffness[:] += k * np.outer(row, row)

    for n in range(planets):
        z, e, u = 3 + 3 * n, 4 + 3 * n, 5 + 3 * n
        add(k_sun, {z: -math.sin(alpha_s), e: -math.cos(alpha_s), 0: 1.0, u: 1.0})
        add(k_ring, {z: math.sin(alpha_r), e: -math.cos(alpha_r), 1: 1.0, u: -1.0})
        add(k_pin, {z: 1.0})
        add(k_pin, {e: 1.0, 2: -1.0})
    mass = np.diag([masses["sun"], masses["ring"], masses["carrier"]]
                   + [masses["planet"], masses["planet"], masses["planet_u"]] * planets)
    eigenvalues = np.sort(scipy.linalg.eigh(stiffness, mass, eigvals_only=True))
    assert abs(eigenvalues[0]) < 1e-9 * eigenvalues[-1]  # the rigid rotation of carrier, ring and planets
    return np.sqrt(eigenvalues[1:]) / (2 * math.pi)


@pytest.mark.parametrize("planets", [3, 4])
def test_averaged_frequencies_with_the_sun_held_against_lin_parkers_equations(planets, tmp_path):
    """Independent eigenproblem: the sun held on 1e9 N/m, rigid central bearings, pins 1e8 N/m, Lin & Parker's
    Table 1 inertias (I/r^2: sun 0.39, ring 3.00, carrier 6.29, planet 0.61 kg; planet mass 0.66 kg), the mean mesh
    stiffnesses and operating pressure angles of the train's tables; at 1e-3 rpm (Omega_c -> 0). rtol 1e-9."""
    inf = math.inf
    train, system = lin_parker_system(tmp_path, planets, held="sun", speed=1e-3, sun_bearing=inf, ring_bearing=inf,
                                      carrier_bearing=inf)
    geom = train.planetary["lp"].geometry
    stiffness = {m.name.split("_")[1]: m.cycle.stiffness.sum(axis=0).mean() for m in system.meshes}
    expected = lin_parker_torsional_frequencies(
        planets, stiffness["sun"], stiffness["ring"], geom.sun_mesh.operating_pressure_angle,
        geom.ring_mesh.operating_pressure_angle, 1e9, 1e8,
        {"sun": 0.39, "ring": 3.00, "carrier": 6.29, "planet": 0.66, "planet_u": 0.61})
    found = np.sort(averaged_frequencies(system))
    assert len(found) == len(expected)
    np.testing.assert_allclose(found, expected, rtol=1e-9)


@pytest.mark.parametrize("driven", ["sun", "other"])
def test_friction_dissipates_with_the_sun_held(driven, tmp_path):
    """Friction 0.1, the sun held, driven at the carrier (forwards) or the ring (backwards) at 1000 rpm, periodic
    steady state by shooting: at every table node the power of all mesh forces on the nominal motion is minus He's
    friction loss of every pair (1e-9), and the cycle-mean loss is positive; the multipliers inside the unit circle."""
    train, system = lin_parker_system(tmp_path, 3, held="sun", mu=0.1, speed=1000.0, torque=500.0, driven=driven)
    assert_friction_power_balance(train, system)


@pytest.mark.parametrize("driven", ["sun", "other"])
def test_train_path_reproduces_the_standalone_set_with_the_sun_held(driven, tmp_path):
    """Consistency (not physics): the sun held on its 1e9 N/m hold, driven at the carrier or the ring at 1000 rpm,
    Coulomb 0.1: the train's periodic response and phase A's standalone system of the same set agree on every mesh
    deflection to 2e-2 of its swing, measured 6.3e-3 (carrier in) and 7.6e-4 (ring in). The two hold different
    rigid rotations of the turning frame (the train the mass-weighted one, phase A the carrier at its nominal
    speed): the ring-held set differs by the same order, 3.6e-4 driven at the sun and 5.9e-3 at the carrier."""
    train, system = lin_parker_system(tmp_path, 3, held="sun", mu=0.1, speed=1000.0, torque=500.0, driven=driven)
    assert_train_matches_standalone(train, system, 2e-2)


@pytest.mark.slow
@pytest.mark.parametrize(("held", "driven"), [("sun", "sun"), ("sun", "other"), ("ring", "other")])
def test_mujoco_converges_to_the_lumped_linearisation_with_a_turning_carrier(held, driven, tmp_path):
    """Consistency (as for the sun-driven ring-held set, test_planetary_engines): the sun held (carrier or ring in),
    or the ring held with the carrier in, frictionless. MuJoCo's exact multibody dynamics differ from Lin & Parker's
    linearisation by terms of the deflections over the carrier radius and of m_p Omega_c^2 / k, so the difference
    falls with load and speed: measured 2.4e-4 / 5.7e-4 / 1.5e-4 at 200 N m and 1000 rpm, 1.8e-5 / 1.8e-5 / 1.6e-6
    at 2 N m and 100 rpm."""
    from gearmj.model.loader import load_train
    from gearmj.studies.compare import compare

    from planetary_fixtures import lin_parker_train

    def difference(torque: float, rpm: float, steps: int) -> float:
        train = load_train(lin_parker_train(tmp_path, 3, teeth=(29, 25, 79), held=held, torque=torque, speed=rpm,
                                            single_pair=3e8, driven=driven, steps=steps))
        return compare(train, orders=5).max_relative_difference

    loaded = difference(200.0, 1000.0, 480)
    assert loaded < 1e-3
    assert difference(2.0, 100.0, 4800) < 0.1 * loaded


def test_cli_describes_and_runs_a_set_with_the_sun_held(tmp_path, capsys):
    """Consistency: ``gearmj info`` gives w_c / w_r = 1 / (1 + z_s / z_r) with the ring as the output and the carrier-
    frame mesh frequency z_s w_c / 2 pi; ``gearmj run`` shoots the periodic steady state."""
    import json

    from gearmj.cli import main

    from planetary_fixtures import lin_parker_train

    path = lin_parker_train(tmp_path, 3, held="sun", speed=1000.0, torque=2000.0)
    assert main(["info", str(path), "--json"]) == 0
    (stage,) = json.loads(capsys.readouterr().out)["planetary"]
    assert stage["fixed"] == "sun" and stage["output"] == "ring"
    assert stage["ratio"] == pytest.approx(1 / (1 + Z_S / Z_R), rel=1e-12)
    assert stage["mesh_frequency_hz"] == pytest.approx(Z_S * 1000.0 / 60, rel=1e-12)
    assert main(["run", str(path), "--json"]) == 0
    assert not json.loads(capsys.readouterr().out).get("warnings")
