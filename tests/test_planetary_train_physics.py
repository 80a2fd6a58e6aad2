"""A planetary set as a part of a train, against independent values: Lin & Parker's (1999) published frequencies
and modal multiplicities through the train path, the static torque balance of the set in closed form, load sharing
with a pin error and with a floating sun (theory), Parker's (2000) phasing rule in the train's periodic response,
the power of the mesh forces on the nominal motion against He's friction loss with the sliding speeds of the
geometry, and every mesh's mean friction loss against the closed-form gear loss factor H_V. One consistency
check (labelled): the train path against phase A's standalone set."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmj.analysis.spectra import mesh_order_amplitudes
from gearmj.lumped.modal import averaged_frequencies
from gearmj.lumped.orbit import steady_state
from gearmj.model.loader import load_train
from gearmj.planetary.phasing import excitation, mesh_lags
from gearmj.system import compile_system, evaluate, reduction, static_state
from gearmj.system.reference_loads import reference_loads
from gearmj.system.matrices import averaged_matrices

from planetary_fixtures import lin_parker_train
from test_planetary_lumped import PUBLISHED


def lin_parker_system(tmp_path, planets: int, **options):
    """The Table 1 set compiled through the train path, its single-pair stiffness scaled so that the sun mesh's
    cycle-mean stiffness is Table 1's 5e8 N/m (the ring mesh's, with the same length of contact, is within 6e-4)."""
    probe = compile_system(load_train(lin_parker_train(tmp_path, planets, **options)))
    mean = probe.meshes[0].cycle.stiffness.sum(axis=0).mean()
    train = load_train(lin_parker_train(tmp_path, planets, single_pair=5e8 / mean * 1e8, **options))
    return train, compile_system(train)


def groups(frequencies: np.ndarray, rtol: float = 1e-6) -> list[tuple[float, int]]:
    """(frequency, multiplicity) of the distinct values of an ascending array."""
    out: list[tuple[float, int]] = []
    for f in frequencies:
        if out and abs(f - out[-1][0]) <= rtol * f:
            out[-1] = (out[-1][0], out[-1][1] + 1)
        else:
            out.append((float(f), 1))
    return out

def assert_static_mesh_loads(system, part, sun_torque: float, planets: int = 4) -> np.ndarray:
    """The static state of ``system``: every mesh carries sun_torque / (N r_bs) (mean stiffness times its static
    deflection, 1e-9), the equal load sharing of an errorless set; returns q."""
    q = static_state(system).q
    load = sun_torque / (planets * part.geometry.sun_mesh.pinion.base_radius)
    for mesh in system.meshes:
        k_mean = mesh.cycle.stiffness.sum(axis=0).mean()
        assert k_mean * (q @ mesh.dte_row(system.size)) == pytest.approx(load, rel=1e-9), mesh.name
    return q


def assert_table_2(system, planets: int) -> None:
    """Lin & Parker 1999 Table 2's frequencies of ``planets`` planets (rtol 1e-3) with their multiplicities:
    rotational 1, translational 2, planet N - 3."""
    found = groups(averaged_frequencies(system))
    rotational, translational, planet = PUBLISHED[planets]
    expected = sorted([(f, 1) for f in rotational] + [(f, 2) for f in translational]
                      + [(f, planets - 3) for f in planet])
    assert len(found) == len(expected)
    for (f, multiplicity), (f_ref, m_ref) in zip(found, expected):
        assert f == pytest.approx(f_ref, rel=1e-3)
        assert multiplicity == m_ref


def assert_friction_power_balance(train, system, name: str = "lp", samples: int = 480) -> None:
    """Over the shooting steady state (multipliers inside the unit circle): at every 12th sample the power of all
    mesh forces on the nominal motion is minus He's friction loss of every pair (1e-9), and the mean loss is
    positive (a wrong friction sign makes it negative)."""
    steady = steady_state(system, samples)
    assert np.abs(steady.multipliers).max() < 1.0
    trajectory = steady.trajectory
    rigid = reduction(system).rigid
    nodes = np.arange(0, samples, 12)
    losses = friction_losses(train.planetary[name], system, trajectory.time[nodes], trajectory.q[nodes],
                             trajectory.q_rate[nodes])
    loss = sum(losses.values())
    for k, index in enumerate(nodes):
        power = rigid @ reference_loads(system, trajectory.q[index], trajectory.q_rate[index], trajectory.time[index])
        assert power == pytest.approx(-loss[k], rel=1e-9, abs=1e-9 * np.abs(loss).max())
    assert loss.mean() > 0.05 * np.abs(loss).max()


def assert_train_matches_standalone(train, system, tolerance: float, samples: int = 480):
    """Every sun-planet and ring-planet mesh deflection of the train's steady state within ``tolerance`` of its swing
    in phase A's standalone system of the same set; returns both steady states."""
    from gearmj.lumped.shooting import periodic_steady_state
    from gearmj.planetary.system import planetary_system

    steady = steady_state(system, samples)
    standalone = planetary_system(train.planetary["lp"].pset)
    reference = periodic_steady_state(standalone.system, samples)
    for n in range(1, train.planetary["lp"].pset.planets + 1):
        for central in ("sun", "ring"):
            train_dte = steady.trajectory.q @ system.outputs[f"lp_{central}_planet{n}_dte_m"][0]
            alone = reference.trajectory.q @ standalone.system.outputs[f"{central}_planet{n}_m"][0]
            assert np.abs(train_dte - alone).max() <= tolerance * np.ptp(alone)
    return steady, reference


@pytest.mark.parametrize("planets", [3, 4, 5])
def test_lin_parker_table_2_through_the_train_path(planets, tmp_path):
    """The train with Table 1's set (at 1e-3 rpm: Lin & Parker's Omega_c = 0 limit; the carrier frame's gyroscopic
    split of the translational pairs is then 1e-8) has Table 2's frequencies
    (rtol 1e-3, as phase A; measured max 3.5e-4) with Lin & Parker's multiplicities: rotational 1, translational 2,
    planet N - 3 (the rigid rotation is not a coordinate of the train's relative form)."""
    _, system = lin_parker_system(tmp_path, planets, speed=1e-3)
    assert_table_2(system, planets)


def test_carrier_frame_terms_split_each_bearing_mode_by_the_carrier_speed(tmp_path):
    """Coriolis and centripetal terms of the turning carrier frame through the train path (closed form): with
    (nearly) no mesh stiffness (1 N/m) the sun and the ring are each a mass on an isotropic bearing seen from a
    frame turning at Omega_c, whose two natural frequencies there are |sqrt(k/m) -+ Omega_c| exactly (Lin & Parker's
    -Omega_c^2 K_Omega with Omega_c G); at a sun speed of 3000 rpm Omega_c = 94.2 rad/s. (The carrier and the
    planets stay coupled through the pins.)"""
    train = load_train(lin_parker_train(tmp_path, 3, single_pair=1.0, speed=3000.0, bearing_ratio=0.0))
    omega = train.planetary["lp"].members["carrier"].speed
    found = averaged_frequencies(compile_system(train)) * 2 * math.pi
    for mass in (0.4, 2.35):
        natural = math.sqrt(1e8 / mass)
        for expected in (natural - omega, natural + omega):
            assert np.min(np.abs(found - expected)) < 1e-6 * natural, (mass, expected)


def test_train_path_reproduces_the_standalone_set(tmp_path):
    """Consistency (not physics): the star set (carrier held) compiled into the train and phase A's standalone
    Lin & Parker system of the same set give the same periodic response (mesh deflections of every mesh, 1e-9) and
    Floquet multipliers (1e-5: the train's are the Magnus map's). (With the carrier turning the two differ at 1e-4:
    phase A holds the carrier at its nominal speed, the train the mass-weighted rigid rotation, which Lin & Parker's
    centripetal and Coriolis terms see.)"""
    train, system = lin_parker_system(tmp_path, 3, held="carrier", mu=0.1, speed=3000.0)
    steady, reference = assert_train_matches_standalone(train, system, 1e-9)
    # the train path's multipliers are its Magnus map's (gearmj.lumped.symmetry; measured 2e-6 from RK4's)
    np.testing.assert_allclose(np.sort(np.abs(steady.multipliers))[-3:], np.sort(np.abs(reference.multipliers))[-3:],
                               rtol=1e-5)


@pytest.mark.parametrize("held", ["ring", "carrier"])
def test_static_torque_balance_of_the_set(held, tmp_path):
    """Static deflection of the train (frictionless, time-averaged meshes), against the closed form of the set's
    torques: every mesh carries W = T_s / (N r_bs); the held member reacts T_s z_r / z_s in the sun's sense (ring
    held) or T_s (1 + z_r / z_s) against it (carrier held: T_s + T_r + T_c = 0); the pins carry the carrier's 2 W cos(alpha) each
    (ring held: sum T_s (1 + z_r / z_s) / r_c); the drive torque T_s is the sun's."""
    train, system = lin_parker_system(tmp_path, 4, held=held, torque=250.0)
    part = train.planetary["lp"]
    q = assert_static_mesh_loads(system, part, 250.0)
    z_s, z_r = part.pset.sun.teeth, part.pset.ring.teeth
    geom = part.geometry
    load = 250.0 / (4 * geom.sun_mesh.pinion.base_radius)
    stiffness = averaged_matrices(system)[0]
    reaction = system.outputs[f"lp_{held}_torque_n_m"][0] @ q
    expected = 250.0 * (z_r / z_s if held == "ring" else -(1 + z_r / z_s))
    assert reaction == pytest.approx(expected, rel=1e-9)
    if held == "ring":
        pins = sum(system.outputs[f"lp_planet{n}_pin_ft_n"][0] @ q for n in range(1, 5))
        assert -pins * geom.center_distance == pytest.approx(250.0 * (1 + z_r / z_s), rel=1e-9)
        alpha = geom.sun_mesh.operating_pressure_angle
        assert -pins / 4 == pytest.approx(2 * load * math.cos(alpha), rel=1e-9)
    assert np.abs(stiffness @ q - system.lumped_loads).max() < 1e-6 * np.abs(system.lumped_loads).max() + 1e-9


@pytest.mark.parametrize("planets", [3, 4])
def test_pin_error_load_sharing_through_the_train(planets, tmp_path):
    """Phase A's load-sharing theory through the train path: with the central members held in translation a
    5 um tangential pin error on planet 1 unloads it by D and loads every other planet by D / (N - 1) (the torque
    unchanged); with a floating sun (no bearing) three planets share equally whatever the error, four do not."""
    inf = math.inf
    _, system = lin_parker_system(tmp_path, planets, sun_bearing=inf, ring_bearing=inf, carrier_bearing=inf,
                                  tangential_pin_errors=(5e-6,) + (0.0,) * (planets - 1))
    q = static_state(system).q
    share = 100.0 / (planets * system.planetary[0].params.sun.radius)
    loads = np.array([m.cycle.stiffness.sum(axis=0).mean() * (q @ m.dte_row(system.size)) for m in system.meshes
                      if "sun" in m.name])
    change = loads - share
    assert change[0] < -0.05 * share
    np.testing.assert_allclose(change[1:], -change[0] / (planets - 1), rtol=1e-9)
    assert loads.sum() == pytest.approx(planets * share, rel=1e-12)
    _, floating = lin_parker_system(tmp_path, planets, sun_bearing=0.0,
                                    tangential_pin_errors=(20e-6,) + (0.0,) * (planets - 1))
    q = static_state(floating).q
    loads = np.array([m.cycle.stiffness.sum(axis=0).mean() * (q @ m.dte_row(floating.size))
                      for m in floating.meshes if "sun" in m.name])
    assert ((np.ptp(loads) / loads.mean()) < 1e-9) == (planets == 3)


def test_parker_phasing_rule_in_the_train_response(tmp_path):
    """Sequentially phased set 29/25/79 with N = 4 (phase A's), friction 0.1, carrier turning, periodic response of
    the train: by Parker (2000) mesh order l loads the sun's translation only where (29 l +- 1) / 4 is an integer
    (l odd), so the sun's and the ring's bearing forces vanish at the even orders (measured 5e-13 N against 1.4 kN
    at l = 1) and not at the odd ones."""
    _, system = lin_parker_system(tmp_path, 4, teeth=(29, 25, 79), mu=0.1, speed=3000.0)
    assert [excitation(29, 4, order) for order in (1, 2, 3, 4)] == ["translational", "planet", "translational",
                                                                     "rotational"]
    steady = steady_state(system, 480)
    outputs = evaluate(system, steady.trajectory.time, steady.trajectory.q, steady.trajectory.q_rate)
    for name in ("lp_sun_fx_n", "lp_sun_fy_n", "lp_ring_fx_n"):
        amplitudes = mesh_order_amplitudes(outputs[name][:-1], 1, 6)
        assert np.abs(amplitudes[1::2]).max() < 1e-12 * np.abs(amplitudes).max(), name
        assert np.abs(amplitudes[::2]).min() > 1e-6 * np.abs(amplitudes).max(), name


def friction_losses(part, system, time, q, q_rate) -> dict[str, np.ndarray]:
    """He's friction loss sum_i F_f,i v_s,i of every mesh at the instants ``time`` (W; He 3.5): the friction forces
    from the engine's outputs, the sliding speeds from the geometry at the carrier-frame speeds (sun w_s - w_c,
    planet r_bs (w_s - w_c) / r_bp) and each mesh's phased contact positions."""
    sun_speed = part.members["sun"].speed - part.members["carrier"].speed
    planet_speed = sun_speed * part.geometry.sun_mesh.pinion.base_radius / part.geometry.sun_mesh.gear.base_radius
    sun_lags, ring_lags = mesh_lags(part.geometry)
    outputs = evaluate(system, time, q, q_rate)
    losses = {}
    for mesh in system.meshes:
        sun = "_sun_" in mesh.name
        geom = part.geometry.sun_mesh if sun else part.geometry.ring_mesh
        lag = (sun_lags if sun else ring_lags)[int(mesh.name.rsplit("planet", 1)[1]) - 1]
        cells = ((-lag) % 1.0) * mesh.cycle.positions
        step = mesh.base_pitch / mesh.cycle.positions
        roll = (mesh.roll_speed * time + mesh.roll_offset) % mesh.base_pitch
        positions = geom.pair_positions(roll) + (cells - math.floor(cells + 1e-9)) * step
        sliding = geom.surface_velocities(positions, sun_speed if sun else planet_speed)["sliding"]
        friction = np.array([outputs[f"{mesh.name}_friction_{i}_n"] for i in range(mesh.cycle.pairs)])
        losses[mesh.name] = np.sum(friction * sliding * geom.in_contact(positions), axis=0)
    return losses


def test_mesh_power_on_the_nominal_motion_is_the_friction_loss(tmp_path):
    """Power balance with friction (mu = 0.1, turning carrier, periodic response): at every table node the power of
    all mesh forces on the train's nominal (rigid) motion equals minus He's friction loss of every pair of every mesh
    (:func:`friction_losses`): the normal loads do no work on it. Measured 1e-13 of the loss."""
    train, system = lin_parker_system(tmp_path, 3, mu=0.1, speed=3000.0)
    part = train.planetary["lp"]
    trajectory = steady_state(system, 480).trajectory
    rigid = reduction(system).rigid
    nodes = np.arange(0, 480, 12)  # table-node instants (two steps per node)
    losses = friction_losses(part, system, trajectory.time[nodes], trajectory.q[nodes], trajectory.q_rate[nodes])
    loss = sum(losses.values())
    for k, index in enumerate(nodes):
        power = rigid @ reference_loads(system, trajectory.q[index], trajectory.q_rate[index], trajectory.time[index])
        assert power == pytest.approx(-loss[k], rel=1e-9, abs=1e-9 * loss[k])
    assert loss.min() > 0  # friction dissipates at every instant


def ohlendorf_loss_factor(geom, z_1: int, z_2: int) -> float:
    """Ohlendorf's gear loss factor H_V = pi (1 / z_1 + 1 / z_2) (1 - eps + eps_1^2 + eps_2^2) of a spur mesh (z_2 < 0
    for an internal gear), eps_1, eps_2 the approach and recess contact ratios: the mean sliding loss over mu, the
    normal load and the base-circle speed for the load shared equally in double contact (1 < eps < 2, the pitch
    point in single contact). The formula is quoted from memory (Niemann & Winter; the FVA-Workbench documentation,
    found with the search tool, names Ohlendorf's H_V without printing it) and re-derived here: the mean over a base
    pitch of sum_i s_i |X_i - X_P| (w_1 + w_2) with s_i = 1/2 in the double-contact zones is
    p_b / 2 (1 - eps + eps_1^2 + eps_2^2) (w_1 + w_2), and p_b / r_b = 2 pi / z."""
    approach, recess = (geom.L_XP - geom.L_XA) / geom.base_pitch, (geom.L_XD - geom.L_XP) / geom.base_pitch
    eps = approach + recess
    assert 1 < eps < 2 and max(approach, recess) <= 1
    return math.pi * (1 / z_1 + 1 / z_2) * (1 - eps + approach**2 + recess**2)


def test_mean_friction_loss_of_every_mesh_is_ohlendorfs(tmp_path):
    """Independent closed form for the friction on both meshes: the cycle-mean friction loss of every sun-planet and
    ring-planet mesh of the turning three-planet set (Coulomb mu = 0.005, rectangular pair stiffness, so the load
    splits equally in double contact; 300 rpm, quasi-static) is mu W v H_V with W = T_s / (N r_bs), v the
    carrier-frame base-circle speed r_bs (w_s - w_c) and Ohlendorf's H_V of the mesh (the internal mesh with
    1 / z_p - 1 / z_r: here 2.33 times less than the sun mesh's). Measured -0.22 % (sun) and -0.33 % (ring) at 960
    table positions, -0.64 % / -0.85 % at 240: the table's cell width, converging to the closed form."""
    mu, torque, planets = 0.005, 100.0, 3
    train = load_train(lin_parker_train(tmp_path, planets, mu=mu, speed=300.0, torque=torque, single_pair=3e8,
                                        positions=960))
    system = compile_system(train)
    part = train.planetary["lp"]
    trajectory = steady_state(system, 4800).trajectory
    losses = friction_losses(part, system, trajectory.time[:-1], trajectory.q[:-1], trajectory.q_rate[:-1])
    geom, (z_s, z_p, z_r) = part.geometry, (36, 24, 84)
    r_bs = geom.sun_mesh.pinion.base_radius
    speed = r_bs * (part.members["sun"].speed - part.members["carrier"].speed)
    load = torque / (planets * r_bs)
    expected = {"sun": mu * load * speed * ohlendorf_loss_factor(geom.sun_mesh, z_s, z_p),
                "ring": mu * load * speed * ohlendorf_loss_factor(geom.ring_mesh, z_p, -z_r)}
    assert len(losses) == 2 * planets
    for name, loss in losses.items():
        assert loss.mean() == pytest.approx(expected["sun" if "_sun_" in name else "ring"], rel=4e-3), name
