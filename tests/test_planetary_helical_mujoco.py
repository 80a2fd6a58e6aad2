"""MuJoCo vs the six-DOF lumped model of a helical star set: a labelled consistency check (plumbing, not physics).

For a star set without friction (carrier held: no turning frame) the lumped model is linear; MuJoCo integrates the
exact rigid-body motion of the deflected bodies, so the two differ by terms of the order of the deflections. With
the carrier turning they differ by the planar sets' linearised frame terms."""

from __future__ import annotations

import numpy as np
import pytest

from gearmj.lumped.shooting import periodic_steady_state
from gearmj.mj.helical_planetary import build_mujoco_set, simulate
from gearmj.planetary.helical_lumped import affine_rows, zone
from gearmj.planetary.helical_set import Helix
from gearmj.planetary.helical_system import helical_planetary_system
from test_planetary_helical import BETA, helical_example


def mesh_difference(rpm: float, steps: int, torque: float = 200.0, fixed: str = "carrier") -> float:
    """Largest difference of the eight mesh compressions (zone centres) over two periods of MuJoCo from the lumped
    periodic state, over each compression's swing."""
    pset = helical_example(fixed=fixed, mu=0.0, sun_rpm=rpm, sun_torque=torque)
    ltv = helical_planetary_system(pset, Helix(BETA))
    steady = periodic_steady_state(ltv.system, steps)
    q, rate = ltv.full_state(steady.trajectory.q), ltv.full_state(steady.trajectory.q_rate)
    _, mujoco_q = simulate(build_mujoco_set(ltv, steps), q[0], rate[0], 2 * steps)
    lumped = np.concatenate([q[:-1], q[:-1], q[-1:]])
    rows = np.array([rows.h0 + zone(ltv.params, central).centre * rows.hl
                     for n in range(ltv.params.planets) for central in ("sun", "ring")
                     for rows in [affine_rows(ltv.params, n, central)]])
    lumped_mesh, mujoco_mesh = lumped @ rows.T, mujoco_q @ rows.T
    return float((np.abs(mujoco_mesh - lumped_mesh).max(axis=0) / np.ptp(lumped_mesh, axis=0)).max())


@pytest.mark.slow
def test_mujoco_star_set_agrees_with_the_lumped_model_to_the_order_of_the_deflections():
    """3000 rpm on the sun: measured 2.7e-6 of the swing at 200 N m and 2.7e-8 at 2 N m. The difference is
    proportional to the load, so it is MuJoCo's exact (nonlinear) kinematics of the deflected bodies against the
    linear map of its joints onto the lumped coordinates; it was 9.8e-6 before the lumped model took the spins'
    gyroscopic moments on the tilts (:func:`gearmj.planetary.helical_lumped.tilt_frame_terms`). Asserted < 1e-5 and
    falling with the load (< 3e-2 of it at 1/100 of the torque)."""
    loaded, light = mesh_difference(3000.0, 512), mesh_difference(3000.0, 512, torque=2.0)
    assert loaded < 1e-5 and light < 3e-2 * loaded


def test_the_gyroscopic_tilt_terms_are_mujocos_linearisation():
    """Consistency: a spinning disc on tilting springs, MuJoCo's finite-difference linearisation of its tilt
    accelerations at the spin s against :func:`tilt_frame_terms` at Omega = 0 (1e-8)."""
    import mujoco

    from gearmj.planetary.helical_lumped import tilt_frame_terms

    diametral, polar, k, spin = 2.0, 3.0, 100.0, 5.0
    model = mujoco.MjModel.from_xml_string(
        f'<mujoco><option gravity="0 0 0"/><worldbody><body><joint type="hinge" axis="1 0 0" stiffness="{k}"/>'
        f'<joint type="hinge" axis="0 1 0" stiffness="{k}"/><joint type="hinge" axis="0 0 1"/>'
        f'<inertial pos="0 0 0" mass="1" diaginertia="{diametral} {diametral} {polar}"/></body></worldbody></mujoco>')
    data = mujoco.MjData(model)

    def acceleration(qvel):
        data.qpos[:], data.qvel[:] = 0.0, qvel
        mujoco.mj_forward(model, data)
        return data.qacc[:2].copy()

    eps, nominal = 1e-6, np.array([0.0, 0.0, spin])
    rate = np.array([(acceleration(nominal + eps * e) - acceleration(nominal - eps * e)) / (2 * eps)
                     for e in np.eye(3)[:2]]).T
    gyroscopic, _ = tilt_frame_terms(diametral, polar, spin, 0.0)
    assert np.allclose(-diametral * rate, gyroscopic, atol=1e-8 * polar * spin)


@pytest.mark.slow
def test_mujoco_with_a_turning_carrier_differs_by_the_linearised_frame():
    """Ring held, the carrier (and with it MuJoCo's planet bodies) turning at 778 rpm, 3000 rpm on the sun: MuJoCo's
    exact carrier-frame dynamics against Lin & Parker's linearised frame terms. Measured 5.5e-4 of the swing,
    independent of the load (5.7e-4 at 2 N m) and falling as the speed squared (4.2e-6 at 300 rpm): the m_p
    Omega_c^2 / k of the planar sets (docs/planetary.md, "The two engines differ in one term"). Asserted < 1e-3."""
    assert mesh_difference(3000.0, 512, fixed="ring") < 1e-3
