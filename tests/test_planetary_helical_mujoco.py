"""MuJoCo vs the six-DOF lumped model of a helical star set: a labelled consistency check (plumbing, not physics);
the runs (``gearmj run --engine mujoco``, ``compare``) through the train system with the compiled callback.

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
    """({"_n": ..., "_m": ...}: the largest difference of the complex harmonics (orders 1-5 of the first mesh) of
    every force and of every displacement output over the largest such lumped line, lumped result, MuJoCo result),
    both engines through the train system (dof 12; MuJoCo with the compiled callback)."""
    from gearmj.studies.run import RunOptions

    lumped, mujoco = gearmj.run(model, "lumped", RunOptions(dof=12)), gearmj.run(model, "mujoco")
    theirs, ours = (next(iter(r.complex_harmonics.values())) for r in (lumped, mujoco))  # amplitudes and phases
    assert set(ours) == set(theirs)
    difference = {}
    for kind in ("_n", "_m"):
        names = [name for name in theirs if name.endswith(kind) and not name.endswith("_n_m")]
        largest = max(np.abs(theirs[name]).max() for name in names)
        difference[kind] = max(np.abs(ours[name] - theirs[name]).max() for name in names) / largest
    return difference, lumped, mujoco


@pytest.mark.slow
def test_mujoco_run_of_a_star_set_with_friction_matches_the_lumped_run():
    """Consistency: carrier held (no turning frame), mu = 0.04 (the rigid-rotation hold at work), planet pins of
    1e6 N m/rad, both engines through the train system. Measured 2.4e-5 (forces) and 8.4e-6 (displacements);
    MuJoCo is periodic after 14 cycles at the 1e-6 test (the six-DOF model's own MuJoCo model with its Python
    callback: 7.7e-5 and 5.3e-5). Asserted < 1e-4 and < 5e-5, with both runs' (empty) warnings."""
    difference, lumped, mujoco = engine_difference(helical_file("carrier", "1e6 N*m/rad"))
    assert difference["_n"] < 1e-4 and difference["_m"] < 5e-5
    assert mujoco.engine == "mujoco" and mujoco.warnings == lumped.warnings == []
    assert mujoco.extra["compiled_callback"] and mujoco.extra["cycles_run"] < 30


@pytest.mark.slow
def test_mujoco_run_with_a_turning_carrier_differs_by_the_linearised_frame():
    """Consistency: the bundled set (ring held, carrier turning, mu = 0.04) with planet pins of 1e6 N m/rad.
    Measured 1.3e-3 (forces) and 1.2e-3 (displacements) at 3000 rpm, 1.7e-4 and 4.4e-5 at 1500 rpm: the
    difference falls faster than the speed squared (7.4x, 27x for half the speed), the planar sets' linearised
    frame terms (docs/planetary.md) near a resonance (the six-DOF model's own MuJoCo model: 9.9e-3 and 4.7e-3).
    Asserted < 5e-3 and a fall > 5x."""
    fast = engine_difference(helical_file(planet_tilt="1e6 N*m/rad"))[0]
    slow = engine_difference(helical_file(planet_tilt="1e6 N*m/rad", rpm="1500 rpm"))[0]
    assert max(fast.values()) < 5e-3
    assert all(slow[kind] < fast[kind] / 5 for kind in fast)


@pytest.mark.slow
def test_mujoco_run_of_the_bundled_file_on_the_command_line(capsys):
    """The bundled file (planet pins of 1e4 N m/rad: a 3.4 mrad mean planet tilt): ``gearmj run --engine mujoco``
    (the train system at dof 12, the compiled callback) prints the harmonics table; three cycles are too few for the
    1e-6 steady-state test, which is said."""
    from gearmj.cli import main

    assert main(["run", str(HELICAL), "--engine", "mujoco", "--cycles", "3"]) == 0
    captured = capsys.readouterr()
    assert "engine mujoco, 12 DOF" in captured.out and "stage_ring_planet1_dte_m" in captured.out
    assert "MuJoCo run: no steady state within 3 mesh cycles" in captured.out + captured.err


def test_mujoco_refusals_of_a_helical_set():
    """One sentence each, before anything is built: another mesh phase, a lumped option, a torsional model."""
    from gearmj.errors import ModelError
    from gearmj.studies.run import RunOptions

    model = gearmj.load(HELICAL)
    with pytest.raises(ModelError, match=r"phase = 'actual' is not available with a planetary set"):
        gearmj.run(model, "mujoco", RunOptions(phase="actual"))
    with pytest.raises(ModelError, match=r"--method: not used by the mujoco engine"):
        gearmj.run(model, "mujoco", RunOptions(method="time"))
    with pytest.raises(ModelError, match=r"--dof 1: planetary.stage is a helical set"):
        gearmj.run(model, "mujoco", RunOptions(dof=1))


@pytest.mark.slow
def test_compare_of_a_helical_star_set():
    """Consistency: ``gearmj.compare`` runs both engines through the train system (dof 12; carrier held, pins of
    1e6 N m/rad, mu = 0.04) and compares every output at every mesh's orders. Measured (amplitudes, relative to the
    output's largest line; at the first sun mesh's orders) 6.3e-8 on the sun mesh's compression, 1.1e-7 on the
    ring mesh's, 2.0e-5 on the pin's axial force (the six-DOF model's own MuJoCo model: 5.0e-7, 2.7e-6, 2.1e-5);
    asserted < 1e-6, < 1e-6, < 1e-4, with the planetary note."""
    result = gearmj.compare(helical_file("carrier", "1e6 N*m/rad"))
    lines = {name.split("/", 1)[1]: line for name, line in result.summary["per_output"].items()
             if name.startswith("stage_sun_planet1/")}
    assert lines["stage_sun_planet1_m"]["relative_difference"] < 1e-6
    assert lines["stage_ring_planet1_m"]["relative_difference"] < 1e-6
    assert lines["stage_planet1_pin_fz_n"]["relative_difference"] < 1e-4
    assert "planetary set" in result.summary["note"]


@pytest.mark.slow
def test_mujoco_run_holds_the_mean_thrust_and_parkers_rule():
    """Independent (closed form and theory), on the MuJoCo run of the bundled set without friction (the train system,
    the compiled callback): the cycle mean of the sun's axial bearing force is T tan(beta_b) / r_bs and the ring's its
    opposite (periodic axial momentum; measured 1.2e-9 and 8.0e-10: MuJoCo's exact frame dynamics lack the lumped
    model's linearised 5.7e-6; the six-DOF model's own MuJoCo model: 8.0e-8, 4.6e-8), and the in-phase teeth cancel
    every in-plane bearing force and tilting moment of the central members (Parker's rule in three dimensions;
    measured 1.1e-11 of the sun's axial harmonic, which MuJoCo's nonlinear kinematics could break). Asserted 1e-6 and
    1e-9."""
    from gearmj.model.loader import load_train

    result = gearmj.run(load_train(HELICAL, ["friction.mu=0.0"]), "mujoco")
    thrust = closed_forms()["thrust"]
    assert result.outputs["stage_sun_fz_n"].mean() == pytest.approx(thrust, rel=1e-6)
    assert result.outputs["stage_ring_fz_n"].mean() == pytest.approx(-thrust, rel=1e-6)
    harmonics = result.harmonics["stage_sun_planet1"]  # at the first sun mesh's orders
    axial = np.abs(harmonics["stage_sun_fz_n"]).max()
    in_plane = [name for name in harmonics if name.rsplit("_", 2)[-2] in ("fx", "fy", "mx", "my")
                and name.split("_")[1] in ("sun", "ring", "carrier")]
    # the soft pins' tilt lets part of every face pull (tests/test_planetary_helical_faces.py): the only warning
    assert len(in_plane) == 12 and [w.split(':')[0] for w in result.warnings] == ['face separation']
    assert max(np.abs(harmonics[name]).max() for name in in_plane) < 1e-9 * axial
