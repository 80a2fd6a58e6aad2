"""The planetary set as a PeriodicSystem: mesh tables, friction directions, shooting vs time integration,
Liouville, and the one-sentence errors for sets that cannot be built."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from gearmj.errors import ModelError
from gearmj.lumped.integrate import propagate, static_state, step_size
from gearmj.lumped.shooting import liouville_determinant, monodromy, periodic_steady_state
from gearmj.mesh import GEAR_ARM, MU, PINION_ARM
from gearmj.model.schema import Support, TipRelief
from gearmj.planetary.examples import example_set
from gearmj.planetary.geometry import planetary_geometry
from gearmj.planetary.lumped import central_index, mesh_rows, planet_index
from gearmj.planetary.meshes import planetary_meshes
from gearmj.planetary.model import kinematics
from gearmj.planetary.system import lumped_parameters, planetary_system


@pytest.fixture(scope="module")
def example():
    pset = example_set()
    return pset, planetary_meshes(pset)


def test_mesh_tables_have_the_mesh_cycle_form(example):
    """Both meshes are MeshCycle tables (7, pairs, P) on one base pitch; the static loads of the pairs in contact
    add up to the mesh load W = T_s / (N r_bs); the internal mesh has the larger contact ratio (1.92 vs 1.63)."""
    pset, cycles = example
    geom = cycles.geometry
    load = pset.operating.sun_torque / (pset.planets * geom.sun_mesh.pinion.base_radius)
    for cycle in (cycles.sun, cycles.ring):
        assert cycle.tables.shape == (7, cycle.pairs, pset.stiffness.positions)
        assert cycle.base_pitch == pytest.approx(geom.base_pitch, rel=1e-12)
        np.testing.assert_allclose(cycle.static_load.sum(axis=0), load, rtol=1e-9)
    assert geom.ring_mesh.contact_ratio > geom.sun_mesh.contact_ratio > 1


def nominal_rates(pset, params) -> np.ndarray:
    """Carrier-frame rigid rotation rates on the u coordinates (u' = r omega), translations at rest."""
    rel = kinematics(pset).relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    rates = np.zeros(params.size)
    rates[central_index("sun") + 2] = params.sun.radius * rel["sun"]
    rates[central_index("ring") + 2] = params.ring.radius * rel["ring"]
    for n in range(params.planets):
        rates[planet_index(n) + 2] = params.planet.radius * rel["planet"]
    return rates


def test_friction_opposes_sliding_on_both_meshes(example):
    """He's friction, +mu N along o on the pinion, does negative work on the relative sliding at every loaded pair
    of both meshes; the sliding speed from the lumped rows equals the geometry's |u_1 - u_2| and vanishes at P."""
    pset, cycles = example
    params = lumped_parameters(pset, cycles)
    rates = nominal_rates(pset, params)
    geom = cycles.geometry
    pinion_speed = {"sun": abs(rates[2] / params.sun.radius), "ring": abs(rates[planet_index(0) + 2]
                                                                            / params.planet.radius)}
    for name, rows, cycle, mesh_geom in (("sun", mesh_rows(params, 0, "sun"), cycles.sun, geom.sun_mesh),
                                         ("ring", mesh_rows(params, 0, "ring"), cycles.ring, geom.ring_mesh)):
        mu, arm_p, arm_g = cycle.tables[MU], cycle.tables[PINION_ARM], cycle.tables[GEAR_ARM]
        sliding = (rows.h0 @ rates) + arm_p * (rows.pinion_arm_row @ rates) + arm_g * (rows.gear_arm_row @ rates)
        loaded = cycle.static_load > 0
        assert np.all(mu[loaded] * sliding[loaded] <= 1e-12), name
        geometric = mesh_geom.surface_velocities(arm_p, pinion_speed[name])["sliding"]
        np.testing.assert_allclose(np.abs(sliding[loaded]), np.abs(geometric[loaded]), rtol=1e-9, atol=1e-12)
        at_pitch = (rows.h0 @ rates) + mesh_geom.L_XP * (rows.pinion_arm_row @ rates) + (
            mesh_geom.gear_arm(mesh_geom.L_XP) * (rows.gear_arm_row @ rates))
        assert abs(at_pitch) < 1e-12


@pytest.mark.slow
def test_shooting_agrees_with_time_integration(example):
    """Consistency check: 100 mesh cycles of RK4 from the static state land on the shooting orbit (1e-9)."""
    pset, cycles = example
    system = planetary_system(pset, cycles).system
    steps, h = step_size(system, 512)
    steady = periodic_steady_state(system, steps)
    q0, v0 = static_state(system)
    z = propagate(system, np.concatenate([q0, v0]).reshape(-1, 1), np.ones(1), 100 * steps, h, 0.0,
                  100 * steps)[-1, :, 0]
    reference = np.concatenate([steady.trajectory.q[0], steady.trajectory.q_rate[0]])
    n = system.size
    assert np.abs(z[:n] - reference[:n]).max() < 1e-9 * np.abs(reference[:n]).max()
    assert steady.stable


def test_monodromy_determinant_is_liouville(example):
    """Consistency check: det Phi(T) = exp(-int tr(M^-1 C) dt) (RK4 at 512 steps per cycle: 1e-4)."""
    pset, cycles = example
    system = planetary_system(pset, cycles).system
    phi, _ = monodromy(system, step_size(system, 512)[0])
    assert np.linalg.det(phi) == pytest.approx(liouville_determinant(system), rel=1e-4)


def test_rigid_rotation_is_removed(example):
    """Ring held: the mechanism rotation u_s : u_c = 1 + z_r / z_s in angles is the eliminated coordinate."""
    pset, cycles = example
    ltv = planetary_system(pset, cycles)
    rigid = ltv.reduction.rigid_mode
    ratio = (rigid[2] / ltv.params.sun.radius) / (rigid[central_index("carrier") + 2] / ltv.params.carrier.radius)
    assert ratio == pytest.approx(1 + pset.ring.teeth / pset.sun.teeth, rel=1e-9)
    assert "carrier_u" not in ltv.system.dof_names and ltv.system.size == 20


@pytest.mark.parametrize("change, message", [
    (dict(ring_teeth=81), "equally spaced"),
    (dict(ring_teeth=84, planets=4), "differs from the ring-planet"),
    (dict(planets=4, planet_angles=(0.0, 1.0, 2.0, 3.0)), "cannot be assembled"),
    (dict(planets=6, sun_teeth=22, planet_teeth=29, ring_teeth=80), "collide"),
])
def test_sets_that_cannot_be_assembled(change, message):
    with pytest.raises(ModelError, match=message):
        planetary_geometry(example_set(**change))


def test_unsupported_options_are_refused():
    pset = example_set()
    with pytest.raises(ModelError, match="operating.fixed"):
        kinematics(dataclasses.replace(pset, operating=dataclasses.replace(pset.operating, fixed="planet")))
    with pytest.raises(ModelError, match="operating.direction"):
        kinematics(dataclasses.replace(pset, operating=dataclasses.replace(pset.operating, direction=0)))
    relief = TipRelief(start_roll_angle=0.4, depth=10e-6)
    with pytest.raises(ModelError, match="ring.tip_relief"):
        planetary_meshes(dataclasses.replace(pset, ring=dataclasses.replace(pset.ring, tip_relief=relief)))
    skew = Support(bearing_stiffness_x=1e8, bearing_stiffness_y=2e8)
    with pytest.raises(ModelError, match="must be equal"):
        planetary_system(dataclasses.replace(pset, sun=dataclasses.replace(pset.sun, support=skew)))
    with pytest.raises(ModelError, match="stiffness.method"):
        planetary_meshes(dataclasses.replace(pset, stiffness=dataclasses.replace(pset.stiffness, method="table")))
    assert math.isfinite(planetary_geometry(pset).neighbour_clearance())
