"""MuJoCo vs the six-DOF lumped model of a helical star set: a labelled consistency check (plumbing, not physics).

For a star set without friction (carrier held: no turning frame) the lumped model is linear; MuJoCo integrates the
exact rigid-body motion of the deflected bodies, so the two differ by terms of the order of the deflections. With
the carrier turning they differ by the planar sets' linearised frame terms."""

from __future__ import annotations

import numpy as np
import pytest

import gearmj

from gearmj.lumped.shooting import periodic_steady_state
from gearmj.mj.helical_planetary import build_mujoco_set, simulate
from gearmj.planetary.helical_lumped import affine_rows, zone
from gearmj.planetary.helical_set import Helix
from gearmj.planetary.helical_system import helical_planetary_system
from test_planetary_helical import BETA, helical_example
from test_planetary_helical_train import HELICAL, closed_forms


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


# ``gearmj run --engine mujoco`` of a helical set: the run's harmonics against the lumped run of the same file
# (consistency checks). The measure: the largest difference of any complex mesh-order harmonic (amplitude and phase)
# of the mesh loads (``normal_n``) and of the displacement outputs (``_m``), over the largest harmonic of that kind
# in the lumped run.

def helical_file(held: str = "ring", planet_tilt: str | None = None, rpm: str | None = None, mu: float | None = None):
    """The bundled helical set, with the carrier held instead of the ring (``held = "carrier"``, the ring the
    output), stiffer planet pins or another sun speed."""
    from gearmj.model.loader import read_toml

    raw = read_toml(HELICAL)
    stage = raw["planetary"]["stage"]
    if held == "carrier":
        stage["carrier"]["torsional_stiffness"] = stage["ring"].pop("torsional_stiffness")
        del stage["ring"]["fixed"], stage["carrier"]["shaft"]
        stage["ring"]["shaft"], stage["carrier"]["fixed"] = "output", True
    if planet_tilt is not None:
        stage["planet"]["tilt_stiffness"] = planet_tilt
    if rpm is not None:
        raw["drive"]["speed"] = rpm
    if mu is not None:
        raw["friction"]["mu"] = mu
    return gearmj.load(raw)


def engine_difference(model) -> tuple[dict[str, float], object, object]:
    """({"normal_n": ..., "_m": ...} differences (see above), lumped result, MuJoCo result)."""
    lumped, mujoco = gearmj.run(model, "lumped"), gearmj.run(model, "mujoco")
    assert set(mujoco.outputs) == set(lumped.outputs) and set(mujoco.harmonics) == set(lumped.harmonics)
    ours, theirs = mujoco.complex_harmonics, lumped.complex_harmonics  # amplitudes and phases
    difference = {}
    for kind in ("normal_n", "_m"):
        names = [name for name in theirs if name.endswith(kind)]
        largest = max(np.abs(theirs[name]).max() for name in names)
        difference[kind] = max(np.abs(ours[name] - theirs[name]).max() for name in names) / largest
    return difference, lumped, mujoco


@pytest.mark.slow
def test_mujoco_run_of_a_star_set_with_friction_matches_the_lumped_run():
    """Consistency: carrier held (no turning frame), mu = 0.04 (the rigid-rotation hold at work), planet pins of
    1e6 N m/rad. Measured 7.7e-5 (mesh loads) and 5.3e-5 (displacements); MuJoCo is periodic after 3 periods at the
    1e-6 test. Without the hold: 7.9e-5, 5.3e-5 (three periods hardly let the free rotation drift). Asserted < 2e-4
    and < 1e-4, with the lumped run's (empty) warnings and Floquet multiplier."""
    difference, lumped, mujoco = engine_difference(helical_file("carrier", "1e6 N*m/rad"))
    assert difference["normal_n"] < 2e-4 and difference["_m"] < 1e-4
    assert mujoco.engine == "mujoco" and mujoco.warnings == lumped.warnings == []
    assert mujoco.max_floquet_multiplier == lumped.max_floquet_multiplier and mujoco.extra["cycles_run"] < 10


@pytest.mark.slow
def test_mujoco_run_with_a_turning_carrier_differs_by_the_linearised_frame():
    """Consistency: the bundled set (ring held, carrier turning, mu = 0.04) with planet pins of 1e6 N m/rad.
    Measured 9.9e-3 (mesh loads) and 4.7e-3 (displacements) at 3000 rpm, 8.4e-4 and 4.5e-4 at 1500 rpm: the
    difference falls faster than the speed squared (11.7x, 10.4x for half the speed), the planar sets' linearised
    frame terms (docs/planetary.md) near a resonance. Without the rigid-rotation hold it was 1.1e-2 and 1.4e-2 at
    3000 rpm. Asserted < 2e-2 and a fall > 5x."""
    fast = engine_difference(helical_file(planet_tilt="1e6 N*m/rad"))[0]
    slow = engine_difference(helical_file(planet_tilt="1e6 N*m/rad", rpm="1500 rpm"))[0]
    assert max(fast.values()) < 2e-2
    assert all(slow[kind] < fast[kind] / 5 for kind in fast)


@pytest.mark.slow
def test_mujoco_run_of_the_bundled_file_on_the_command_line(capsys):
    """The bundled file (planet pins of 1e4 N m/rad: a 3.4 mrad mean planet tilt): ``gearmj run --engine mujoco``
    prints the harmonics table; three periods are too few for the 1e-6 steady-state test, which is said. (The full
    run takes 23 periods; its harmonics differ from the lumped run's by 6.9e-3 (mesh loads) and 6.8e-3
    (displacements): the turning frame's linearised terms and MuJoCo's exact kinematics of the tilted planets; with
    the carrier held and mu = 0 (amplitudes only) 1.7e-3 at pins of 1e4 N m/rad, 2.1e-5 at 2 N m instead of 200
    N m and 3.5e-5 at pins of 1e6 N m/rad.)"""
    from gearmj.cli import main

    assert main(["run", str(HELICAL), "--engine", "mujoco", "--cycles", "3"]) == 0
    captured = capsys.readouterr()
    assert "engine mujoco" in captured.out and "stage_ring_planet1_normal_n" in captured.out
    assert "MuJoCo run: no steady state within 3 mesh cycles" in captured.out + captured.err


def test_mujoco_refusals_of_a_helical_set():
    """One sentence each, before anything is built: another mesh phase, the viewer, a lumped option."""
    from gearmj.errors import ModelError
    from gearmj.studies.run import RunOptions

    model = gearmj.load(HELICAL)
    with pytest.raises(ModelError, match=r"planetary.stage: a helical set runs on MuJoCo at the nominal mesh phase"):
        gearmj.run(model, "mujoco", RunOptions(phase="actual"))
    with pytest.raises(ModelError, match=r"--method: not used by the mujoco engine"):
        gearmj.run(model, "mujoco", RunOptions(method="time"))
    with pytest.raises(ModelError, match=r"--dof 1: a helical set has six degrees of freedom per member"):
        gearmj.run(model, "mujoco", RunOptions(dof=1))


@pytest.mark.slow
def test_compare_of_a_helical_star_set():
    """Consistency: ``gearmj.compare`` runs both engines' six-DOF models (carrier held, pins of 1e6 N m/rad, mu =
    0.04) and compares every output of the set but the normal loads. Measured (amplitudes, relative to the output's
    largest line) 5.0e-7 on the sun mesh's compression, 2.7e-6 on the ring mesh's, 2.1e-5 on the pin's axial force;
    asserted < 5e-6, < 2e-5, < 1e-4, with the planetary note."""
    result = gearmj.compare(helical_file("carrier", "1e6 N*m/rad"))
    lines = result.summary["per_output"]
    assert lines["stage_sun_planet1_m"]["relative_difference"] < 5e-6
    assert lines["stage_ring_planet1_m"]["relative_difference"] < 2e-5
    assert lines["stage_planet1_pin_fz_n"]["relative_difference"] < 1e-4
    assert "stage_sun_planet1_normal_n" not in lines and "planetary set" in result.summary["note"]


@pytest.mark.slow
def test_mujoco_run_holds_the_mean_thrust_and_parkers_rule():
    """Independent (closed form and theory), on the MuJoCo run of the bundled set without friction: the cycle mean
    of the sun's axial bearing force is T tan(beta_b) / r_bs and the ring's its opposite (periodic axial momentum;
    measured 8.0e-8 and 4.6e-8: MuJoCo's exact frame dynamics lack the lumped model's linearised 5.7e-6), and the
    in-phase teeth cancel every in-plane bearing force and tilting moment of the central members (Parker's rule in
    three dimensions; measured 9e-12 of the sun's axial harmonic, which MuJoCo's nonlinear kinematics could break).
    Asserted 1e-6 and 1e-9."""
    from gearmj.model.loader import load_train

    result = gearmj.run(load_train(HELICAL, ["friction.mu=0.0"]), "mujoco")
    thrust = closed_forms()["thrust"]
    assert result.outputs["stage_sun_fz_n"].mean() == pytest.approx(thrust, rel=1e-6)
    assert result.outputs["stage_ring_fz_n"].mean() == pytest.approx(-thrust, rel=1e-6)
    axial = np.abs(result.harmonics["stage_sun_fz_n"]).max()
    in_plane = [name for name in result.harmonics if name.rsplit("_", 2)[-2] in ("fx", "fy", "mx", "my")
                and name.split("_")[1] in ("sun", "ring", "carrier")]
    assert len(in_plane) == 12 and not result.warnings
    assert max(np.abs(result.harmonics[name]).max() for name in in_plane) < 1e-9 * axial
