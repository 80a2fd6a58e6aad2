"""Helical pairs in MuJoCo: the 12-DOF mesh law (gearmj.mesh.helical) in the callback against the lumped 12-DOF model."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from gearmj.geometry.helical import helical_geometry
from gearmj.lumped.run import run_lumped
from gearmj.mj.callback import joint_addresses
from gearmj.mj.scene import write_scene
from gearmj.model.loader import load_model, load_train
from gearmj.studies.compare import history_difference, relative_difference
from gearmj.system import compile_system
from gearmj.system.reference_loads import reference_loads

from conftest import mujoco_run, simulation

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "models" / "nasa_art_helical.toml"
SCENE = ROOT / "scenes" / "nasa_art_helical.xml"
ORDERS = 5
COMPARED = ("dte_m", "xp_m", "xg_m", "yp_m", "yg_m", "zp_m", "zg_m",
            "fpbx_n", "fpby_n", "fpbz_n", "fgbx_n", "fgby_n", "fgbz_n")


def both_engines(*overrides, **mujoco_options):
    model = load_model(MODEL, overrides=list(overrides))
    mj = mujoco_run(model, **mujoco_options)
    lumped = run_lumped(model, 12, "shooting", steps_per_cycle=mj.extra["steps_per_cycle"])
    return model, mj, lumped


@pytest.fixture(scope="module")
def coulomb():
    return both_engines()


@pytest.fixture(scope="module")
def frictionless():
    return both_engines("friction.mu=0")


def test_mujoco_matches_lumped_12dof_harmonics_and_histories(coulomb):
    """Consistency check (same equations, same RK4 steps): the first 5 mesh harmonics within 1e-8 (measured
    ~1e-10), the steady-state period within 1e-8 of its peak-to-peak (measured ~1e-10)."""
    _, mj, lumped = coulomb
    assert mj.dof == 12 and mj.extra["steps_per_cycle"] == lumped.extra["steps_per_cycle"]
    for name in COMPARED:
        a, b = mj.harmonics[name][:ORDERS], lumped.harmonics[name][:ORDERS]
        assert relative_difference(a, b) < 1e-8, name
        assert history_difference(mj, lumped, name) < 1e-8, name
    # friction (mu = 0.04) really moves the gears off the line of action and along the axis
    assert mj.harmonics["yp_m"][0] > 0.1 * mj.harmonics["xp_m"][0]
    assert mj.harmonics["zp_m"][0] > 0.1 * mj.harmonics["xp_m"][0]


def test_frictionless_no_oloa_motion_and_mean_force_balance(frictionless):
    """mu = 0: no OLOA motion; the mean bearing forces balance the mean mesh force, whose LOA component is
    T_p / r_bp (mean torque balance of the pinion) and whose axial part is tan(beta_b) of it (normal
    (cos beta_b, 0, -sin beta_b) of the flanks) -- through MuJoCo's own equations of motion."""
    model, mj, lumped = frictionless
    out = mj.outputs
    assert np.abs(out["yp_m"]).max() < 1e-9 * np.abs(out["xp_m"]).max()
    assert np.abs(out["yg_m"]).max() < 1e-9 * np.abs(out["xg_m"]).max()
    helical = helical_geometry(model)
    loa = model.operating.torque / helical.transverse.pinion.base_radius
    assert np.mean(out["fpbx_n"]) == pytest.approx(loa, rel=1e-6)
    assert np.mean(out["fgbx_n"]) == pytest.approx(-loa, rel=1e-6)
    axial = loa * math.tan(helical.base_helix_angle)
    assert np.mean(out["fpbz_n"]) == pytest.approx(-axial, rel=1e-6)
    assert np.mean(out["fgbz_n"]) == pytest.approx(axial, rel=1e-6)
    assert relative_difference(mj.harmonics["dte_m"][:ORDERS], lumped.harmonics["dte_m"][:ORDERS]) < 1e-2


def test_compare_results_cover_axial_outputs_and_ignore_roundoff(frictionless):
    """gearmj compare's payload on the helical pair: the axial outputs are compared, and the mu = 0 OLOA motion
    (exactly 0 in the lumped engine, ~1e-21 of x in MuJoCo) counts as round-off, not as a 100 % difference."""
    from gearmj.studies.compare import compare_results

    _, mj, lumped = frictionless
    payload = compare_results(mj, lumped, ORDERS)
    assert set(payload["per_output"]) == set(COMPARED)
    assert payload["max_relative_difference"] < 1e-6
    assert relative_difference(mj.harmonics["yp_m"][:ORDERS], lumped.harmonics["yp_m"][:ORDERS]) > 0.5


def test_actual_mesh_phase_close_to_nominal(frictionless):
    """Mesh phase from the pinion hinge (r_bp phi_p / p_b) instead of the clock, mu = 0 (with friction the
    constant torques do not balance the losses and the train changes speed): the vibratory rotation shifts the
    phase by ~1e-4 of a period only, so the harmonics stay within 1% of the nominal-phase run, but differ."""
    model, nominal, _ = frictionless
    actual = mujoco_run(model, phase="actual", cycles=4, tolerance=0.0)
    for name in ("dte_m", "xp_m", "zp_m"):
        a, b = actual.harmonics[name][:ORDERS], nominal.harmonics[name][:ORDERS]
        assert 0.0 < relative_difference(a, b) < 1e-2, name


def test_committed_scene_is_current_and_loads(tmp_path):
    """scenes/nasa_art_helical.xml equals a freshly written scene and loads with plain MuJoCo, with the axial
    slides and rocking hinges carrying the model's support stiffness."""
    model = load_model(MODEL)
    write_scene(compile_system(load_train(MODEL)), tmp_path / SCENE.name)
    assert (tmp_path / SCENE.name).read_text() == SCENE.read_text()
    mj_model = mujoco.MjModel.from_xml_path(str(SCENE))
    for member, gear in (("pinion", model.pinion), ("gear", model.gear)):
        for joint, stiffness in (("z", gear.support.bearing_stiffness_z), ("tx", gear.support.tilt_stiffness),
                                 ("ty", gear.support.tilt_stiffness)):
            assert mj_model.joint(f"{member}_{joint}").stiffness[0] == pytest.approx(stiffness, rel=1e-12)
    assert mj_model.nv == 13  # 2 x (x, y, z, rot, tx, ty) + clock


@pytest.fixture(scope="module")
def simulations():
    """Simulations of the helical pair (compiled and Python callback) in both phase modes."""
    sims = [simulation(load_model(MODEL), 256, phase, compiled, start=None) for phase in ("nominal", "actual")
            for compiled in (True, False)]
    yield sims
    for sim in sims:
        sim.handle.detach()


def random_state(sim, seed):
    """A loaded, vibrating state at a random mesh phase (displacements ~ 1e-6 m / rad, rates ~ 1e-3)."""
    rng = np.random.default_rng(seed)
    data = sim.data
    mujoco.mj_resetDataKeyframe(sim.mj_model, data, 0)
    data.qpos[:] += 1e-6 * rng.standard_normal(sim.mj_model.nq)
    data.qvel[:] += 1e-3 * rng.standard_normal(sim.mj_model.nv)
    data.qpos[sim.clock] = rng.uniform(0, 10 * sim.system.reference.period)
    data.qpos[joint_addresses(sim.mj_model, ["pinion_rot"])[0]] = rng.uniform(0, 20.0)
    return data.qpos.copy(), data.qvel.copy()


def test_compiled_callback_equals_python_reference_and_spares_other_data(simulations):
    """The numba kernel gives the Python reference's generalized forces to round-off, at every phase mode; an
    MjData of the same model that was not attached gets only its joint springs and dampers."""
    for compiled, python in (simulations[:2], simulations[2:]):
        for seed in range(5):
            qpos, qvel = random_state(compiled, seed)
            python.data.qpos[:], python.data.qvel[:] = qpos, qvel
            mujoco.mj_forward(compiled.mj_model, compiled.data)
            mujoco.mj_forward(python.mj_model, python.data)
            scale = np.abs(python.data.qfrc_passive).max()
            assert np.abs(compiled.data.qfrc_passive - python.data.qfrc_passive).max() < 1e-12 * scale
            bare = mujoco.MjData(compiled.mj_model)
            bare.qpos[:], bare.qvel[:] = qpos, qvel
            mujoco.mj_forward(compiled.mj_model, bare)
            system, at = python.system, python.addresses
            roll = None
            if python.phase == "actual":
                roll = {m.name: (m.pinion_radius * qpos[at][m.pinion_hinge] + m.roll_offset,
                                 m.pinion_radius * qvel[at][m.pinion_hinge]) for m in system.meshes}
            load = reference_loads(system, qpos[at], qvel[at], qpos[python.clock], roll)
            springs = python.data.qfrc_passive.copy()
            springs[at] -= load
            assert np.abs(bare.qfrc_passive - springs).max() < 1e-12 * scale
            assert np.abs(load).max() > 1e-3 * scale  # the mesh load is not negligible


def test_compare_command_runs_the_helical_lumped_model(capsys):
    """``gearmj compare`` on a helical model compares MuJoCo with the lumped 12-DOF model (not the 6-DOF one)."""
    import json

    from gearmj.cli import main

    from conftest import model_path

    assert main(["compare", str(model_path("nasa_art_helical")), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert {"zp_m", "fpbz_n"} <= set(payload["per_output"])
    assert payload["max_relative_difference"] < 0.01
