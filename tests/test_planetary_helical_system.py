"""A helical planetary set compiled into the train system at dof 12 (gearmj.system.helical_planetary).

Independent: the statics of the bundled two-stage train (helical set + helical pair) against the closed forms of the
set's and the pair's torques and thrusts (ISO 21771), and two limits of its natural frequencies (beta -> 0: the
planar system of the same set; a soft spline: the set's own modes), and MuJoCo's mean thrusts of the two-stage train
against the same closed forms. Consistency (labelled): the system against the set's own six-DOF model (matrices, mesh
rows, steady state), the sun mesh against the 12-DOF helical pair law, MuJoCo (compiled callback) against the lumped
engine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmj.errors import ModelError
from gearmj.lumped.modal import averaged_frequencies
from gearmj.model.loader import load_train
from gearmj.system import compile_system, static_state
from gearmj.system.matrices import node_matrices, sampled_matrices

from conftest import MODELS
from test_planetary_helical_train import ALPHA_N, BETA, HELICAL, M_N, TORQUE, Z_S, closed_forms

TWO_STAGE = MODELS / "planetary_helical_two_stage.toml"
#: the bundled set alone with the carrier held (1e7 N m/rad) and the ring out
STAR_ALONE = (('[planetary.stage.ring]\nfixed = true\ntorsional_stiffness = "1.890625e7 N*m/rad"',
               '[planetary.stage.ring]\nshaft = "output"'),
              ('[planetary.stage.carrier]\nshaft = "output"',
               '[planetary.stage.carrier]\nfixed = true\ntorsional_stiffness = "1e7 N*m/rad"'))


def variant(tmp_path, path, *replacements, name="variant.toml"):
    """A copy of a model file with text replacements."""
    text = path.read_text()
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    out = tmp_path / name
    out.write_text(text)
    return out


@pytest.fixture(scope="module")
def bundled():
    train = load_train(HELICAL)
    return train, compile_system(train, 12)


def test_system_matrices_are_the_six_dof_model(bundled):
    """Consistency: M, C(t_j), K(t_j) of the compiled system at every sample are those of the set's own six-DOF model
    (gearmj.planetary.helical_system, frame and gyroscopic terms included) on its coordinates (measured 3e-16)."""
    from gearmj.planetary.helical_lumped import time_invariant_parts
    from gearmj.planetary.helical_system import helical_planetary_system

    train, system = bundled
    x = system.planetary[0].expand(system.size)
    ltv = helical_planetary_system(train.planetary["stage"].pset)
    mass, damping, stiffness, _ = time_invariant_parts(ltv.params)
    k, c, _ = sampled_matrices(system, ltv.system.samples)
    for mine, constant, mesh in ((k, stiffness, "stiffness"), (c, damping, "damping")):
        reference = np.einsum("ai,jab,bk->jik", x, constant[None] + sum(getattr(m, mesh) for m in ltv.meshes), x)
        assert np.abs(mine - reference).max() < 1e-13 * np.abs(reference).max()
    np.testing.assert_array_equal(np.diag(system.mass), x.T @ mass @ x)


def test_mesh_rows_are_lin_parkers_and_the_sun_mesh_is_the_pair_law(bundled):
    """Consistency: every mesh's DTE row is Lin & Parker's transverse delta of the planar set (exact), and the sun
    mesh's tables are the 12-DOF helical pair law (He 6.8-6.22, gearmj.mesh.helical) of the sun-planet pair at the
    mid-plane phase (measured 4e-16)."""
    from gearmj.mesh.helical import mesh_stiffness_matrices, stiffness_density
    from gearmj.planetary.helical_lumped import planar_embedding
    from gearmj.planetary.lumped import mesh_rows

    _, system = bundled
    record = system.planetary[0]
    x, planar = record.expand(system.size), record.params
    embed = planar_embedding(planar.planets)
    for k, mesh in enumerate(system.meshes):
        delta = x.T @ embed @ mesh_rows(planar, k // 2, ("sun", "ring")[k % 2]).g
        assert np.abs(mesh.dte_row(system.size) - delta).max() < 1e-15
    helical = record.helical.sun_mesh
    samples = system.meshes[0].helical.stiffness.shape[0]
    pitch = helical.transverse.base_pitch
    roll = np.arange(samples) * pitch / samples + 0.5 * helical.axial_pitch_offset
    pair = mesh_stiffness_matrices(helical, roll, stiffness_density(helical, planar.sun_mesh_stiffness),
                                   system.meshes[0].pair.friction.mu)
    assert np.abs(system.meshes[0].helical.stiffness - pair).max() < 1e-12 * np.abs(pair).max()


@pytest.mark.slow
def test_star_set_through_the_system_is_the_six_dof_run(tmp_path):
    """Consistency: the bundled set with the carrier held (ring out), run through the system (--dof 12: the kernel's
    compiled 12-DOF law) and by its own six-DOF model: every output of both within 1e-9 of its swing (measured
    4.5e-13) and the same Floquet multiplier. (With the ring held the two differ at ~5e-3 of the largest line: the
    system holds the mass-weighted rigid rotation, the six-DOF model the carrier, as for the planar sets.)"""
    from gearmj.studies.run import RunOptions, run

    path = variant(tmp_path, HELICAL, *STAR_ALONE)
    train = load_train(path)
    system_run, own = run(train, "lumped", RunOptions(dof=12)), run(train, "lumped", RunOptions())
    assert system_run.max_floquet_multiplier == pytest.approx(own.max_floquet_multiplier, rel=1e-12)
    common = set(system_run.outputs) & set(own.outputs)
    assert len(common) > 60
    for name in common:
        swing = np.ptp(own.outputs[name])
        if swing > 1e-9 * np.abs(own.outputs[name]).max() and np.abs(own.outputs[name]).max() > 1e-9:
            assert np.abs(system_run.outputs[name] - own.outputs[name]).max() <= 1e-9 * swing, name


STAR = (('[planetary.stage1.ring]\nfixed = true\ntorsional_stiffness = "1.890625e7 N*m/rad"',
         '[planetary.stage1.ring]\nshaft = "intermediate"\ntorsional_stiffness = "4e5 N*m/rad"'),
        ('[planetary.stage1.carrier]\nshaft = "intermediate"           # the carrier drives the intermediate shaft '
         'through its spline\ntorsional_stiffness = "4e5 N*m/rad"',
         '[planetary.stage1.carrier]\nfixed = true\ntorsional_stiffness = "1e7 N*m/rad"'))


def pair_closed_forms(teeth: int, module: float, helix: float, torque: float) -> tuple[float, float]:
    """ISO 21771: (base radius z m_n cos alpha_t / (2 cos beta), thrust T tan(beta_b) / r_b) of a helical gear."""
    alpha_t = math.atan(math.tan(ALPHA_N) / math.cos(helix))
    base = teeth * module * math.cos(alpha_t) / (2 * math.cos(helix))
    return base, torque * math.tan(math.atan(math.tan(helix) * math.cos(alpha_t))) / base


@pytest.mark.parametrize("held, tolerance", [("carrier", 1e-9), ("ring", 1e-4)])
def test_two_stage_statics_against_the_closed_forms(tmp_path, held, tolerance):
    """Independent: the static state (time-averaged meshes) of the frictionless two-stage train, the bundled one
    (ring held, carrier out through its spline) and its star variant (carrier held, ring out). Every sun mesh takes
    T_s / N of the sun torque and every ring mesh T_s z_r / (N z_s) of the ring's (equal load sharing); the held
    member reacts T_s z_r / z_s (ring) or T_s (1 + z_r / z_s) (carrier); the output member's spline carries the other;
    the sun's and the ring's axial bearings take the thrust T_s tan(beta_b) / r_bs in opposite senses, the carrier
    none (each planet's two axial mesh forces cancel); the pair's mesh turns the output with the spline's torque
    times z_2 / z_1 and its bearings take that torque's thrust tan(beta_b2) / r_b1 (ISO 21771). Star set: 1e-9. With
    the carrier turning the linearised frame terms (the planets' centripetal softening m_p Omega_c^2 on their static
    tangential deflections) put the loads off the rigid rotation's balance by 1e-5 (measured 2.6e-5 at most, as the
    six-DOF model's run: 1.3e-5): 1e-4. The total normal load of every set mesh (the ``_normal_n`` rows at the table
    samples, averaged) is the mesh's torque over r_b cos(beta_b): T_s / (N r_bs cos beta_b) on every sun and ring
    mesh (the planet's moment balance; r_br / r_bs = z_r / z_s)."""
    changes = [("mu = 0.04", "mu = 0.0")] + (list(STAR) if held == "carrier" else [])
    system = compile_system(load_train(variant(tmp_path, TWO_STAGE, *changes)))
    q = static_state(system).q
    z_s, z_r, planets = Z_S, 80, 4
    torques = {"ring": TORQUE * z_r / z_s, "carrier": TORQUE * (1 + z_r / z_s)}
    output = torques["carrier" if held == "ring" else "ring"]
    hinge = {name: system.index(name) for name in ("input_rot", "stage1_ring_rot", "stage1_carrier_rot", "g2_rot")}
    for mesh in system.meshes:
        loads = -node_matrices(mesh, system.size)[0].mean(axis=0) @ q
        if mesh.name.startswith("stage1_sun"):
            expected, at = TORQUE / planets, "input_rot"
        elif mesh.name.startswith("stage1_ring"):
            expected, at = torques["ring"] / planets, "stage1_ring_rot"
        else:
            expected, at = output * 57 / 20, "g2_rot"
        assert abs(loads[hinge[at]]) == pytest.approx(expected, rel=tolerance), mesh.name
    beta_b = closed_forms()["beta_b"]
    normal = TORQUE / (planets * pair_closed_forms(Z_S, M_N, BETA, TORQUE)[0] * math.cos(beta_b))
    rows = system.planetary[0].normal_rows
    assert len(rows) == 2 * planets
    for name, (load, _) in rows.items():
        assert load.mean(axis=0) @ q == pytest.approx(normal, rel=tolerance), name
    out = {name: a @ q for name, (a, _) in system.outputs.items()}
    assert abs(out[f"stage1_{held}_torque_n_m"]) == pytest.approx(torques[held], rel=tolerance)
    free = "carrier" if held == "ring" else "ring"
    spline = next(s for s in system.springs if s.name == f"stage1_{free}_joint")
    assert abs(spline.stiffness * out[f"stage1_{free}_joint_twist_rad"]) == pytest.approx(output, rel=tolerance)
    thrust = closed_forms()["thrust"]
    assert abs(out["stage1_sun_fz_n"]) == pytest.approx(thrust, rel=tolerance)
    assert out["stage1_ring_fz_n"] == pytest.approx(-out["stage1_sun_fz_n"], rel=tolerance)
    if "stage1_carrier_fz_n" in out:
        assert abs(out["stage1_carrier_fz_n"]) < tolerance * thrust
    _, pair_thrust = pair_closed_forms(20, 3e-3, math.radians(15.0), output)
    assert abs(out["intermediate_fz_n"]) == pytest.approx(pair_thrust, rel=tolerance)
    assert out["output_fz_n"] == pytest.approx(-out["intermediate_fz_n"], rel=tolerance)


def test_vanishing_helix_gives_the_planar_systems_frequencies(tmp_path):
    """Independent limit: the bundled helical set at a 0.01 deg helix through the system (dof 12) has every natural
    frequency of the planar system of the same spur set (planetary_set, dof 6) among its own. The two model paths take
    the mean mesh stiffness by different methods (slice method vs transverse PEM; measured 0.38 % apart at most), so
    by Rayleigh's quotient each frequency may differ by half that: asserted |f / f_planar - 1| <= 1/2 max |k / k_planar
    - 1| + 1e-4 (measured 1.25e-3 against the bound 1.9e-3)."""
    helical = compile_system(load_train(variant(tmp_path, HELICAL, ('helix_angle = "20 deg"',
                                                                    'helix_angle = "0.01 deg"'))), 12)
    planar = compile_system(load_train(MODELS / "planetary_set.toml"))
    record = helical.planetary[0].params
    spread = max(abs(record.sun_mesh_stiffness / planar.meshes[0].cycle.stiffness.sum(0).mean() - 1),
                 abs(record.ring_mesh_stiffness / planar.meshes[1].cycle.stiffness.sum(0).mean() - 1))
    found, expected = averaged_frequencies(helical), averaged_frequencies(planar)
    assert len(found) == 41 and len(expected) == 20
    for f in expected:
        assert np.min(np.abs(found - f)) <= (0.5 * spread + 1e-4) * f, f


def test_soft_spline_gives_the_sets_own_modes(tmp_path):
    """Independent limit: in the star variant of the two-stage train (carrier held, the ring driving the pair through
    its spline) a soft spline (1 N m/rad) splits the train into the set alone (its ring free) and the pair stage:
    every natural frequency of the bundled set alone in the same star arrangement (ring on an unloaded shaft) above
    10 Hz is one of the train's (1e-6; measured 8.0e-8). (With the ring held and the carrier turning the two differ by
    up to 3.7e-4: the frame's gyroscopic terms seen through the mass-weighted rigid rotation of the whole train.)"""
    train = load_train(variant(tmp_path, TWO_STAGE, *STAR, ('torsional_stiffness = "4e5 N*m/rad"',
                                                            'torsional_stiffness = "1 N*m/rad"')))
    found = averaged_frequencies(compile_system(train))
    star = variant(tmp_path, HELICAL, *STAR_ALONE, name="star.toml")
    alone = averaged_frequencies(compile_system(load_train(star), 12))
    worst = max(np.min(np.abs(found - f)) / f for f in alone[alone > 10.0])
    assert worst <= 1e-6, worst


@pytest.mark.parametrize("change, message", [
    (('model = "coulomb"', 'model = "xu"'), "friction.model = 'xu' is not available for a helical planetary set"),
    (("mesh_ratio = 0.02", 'mesh_ratio = 0.02\nmesh_law = "constant"'), "damping.mesh_law = 'constant'"),
])
def test_unsupported_options_are_refused(tmp_path, change, message):
    with pytest.raises(ModelError, match=message):
        compile_system(load_train(variant(tmp_path, HELICAL, change)), 12)


def test_a_helical_set_below_dof_12_is_refused():
    with pytest.raises(ModelError, match=r"runs at solver.dof = 12 \(--dof 12\), not 6"):
        compile_system(load_train(HELICAL), 6)


def harmonic_difference(first, second, suffix: str) -> float:
    """Largest difference of the complex mesh-order harmonics of the outputs ending in ``suffix`` (every mesh's
    table) over the largest line of ``first``."""
    worst, scale = 0.0, 0.0
    for mesh, table in first.complex_harmonics.items():
        for name, line in table.items():
            if name.endswith(suffix) and not name.endswith("_n_m"):
                worst = max(worst, np.abs(second.complex_harmonics[mesh][name] - line).max())
                scale = max(scale, np.abs(line).max())
    return worst / scale


@pytest.mark.slow
def test_mujoco_star_set_through_the_system_matches_the_lumped_engine(tmp_path):
    """Consistency: the bundled set with the carrier held (ring out), stiff pins (1e6 N m/rad) and 2 N m, on MuJoCo
    (six-DOF bodies, the compiled 12-DOF callback through the frame map) and on the lumped engine, both through the
    system (--dof 12): mesh-order harmonics of every mesh deflection and force within 1e-5 of the largest line
    (measured 7.4e-7 forces; MuJoCo's exact kinematics of the deflected bodies, which grows with load and tilt)."""
    from gearmj.studies.run import RunOptions, run

    path = variant(tmp_path, HELICAL, *STAR_ALONE,
                   ('tilt_stiffness = "1e4 N*m/rad"', 'tilt_stiffness = "1e6 N*m/rad"'),
                   ('torque = "200 N*m"', 'torque = "2 N*m"'))
    train = load_train(path)
    lumped, mujoco = run(train, "lumped", RunOptions(dof=12)), run(train, "mujoco", RunOptions(dof=12))
    assert not mujoco.warnings
    for suffix in ("_dte_m", "_n"):
        assert harmonic_difference(lumped, mujoco, suffix) < 1e-5, suffix


@pytest.mark.slow
def test_mujoco_two_stage_train_holds_the_closed_form_thrusts(tmp_path):
    """Independent: the frictionless two-stage train on MuJoCo (the set's and the pair's six-DOF bodies, the compiled
    callback; 40 cycles from the lumped start): the mean axial forces on the sun's and the ring's bearings are the
    thrust T_s tan(beta_b) / r_bs, those of the pair's bearings T_c tan(beta_b2) / r_b1 (ISO 21771), 1e-7 (measured
    3.9e-9 sun, 1.3e-9 pair; MuJoCo integrates the turning carrier's exact dynamics, the lumped engine's linearised
    frame terms are 1e-5 off). Consistency on the way: MuJoCo vs lumped harmonics 1e-3 of the largest line (measured
    3.7e-4 deflections, 9.5e-4 forces: the linearised frame terms at a 778 rpm carrier)."""
    from gearmj.studies.run import run

    train = load_train(variant(tmp_path, TWO_STAGE, ("mu = 0.04", "mu = 0.0")))
    mujoco, lumped = run(train, "mujoco"), run(train, "lumped")
    thrust = closed_forms()["thrust"]
    _, pair_thrust = pair_closed_forms(20, 3e-3, math.radians(15.0), TORQUE * (1 + 80 / Z_S))
    out = {name: values.mean() for name, values in mujoco.outputs.items()}
    assert abs(out["stage1_sun_fz_n"]) == pytest.approx(thrust, rel=1e-7)
    assert out["stage1_ring_fz_n"] == pytest.approx(-out["stage1_sun_fz_n"], rel=1e-7)
    assert abs(out["intermediate_fz_n"]) == pytest.approx(pair_thrust, rel=1e-7)
    assert out["output_fz_n"] == pytest.approx(-out["intermediate_fz_n"], rel=1e-7)
    for suffix in ("_dte_m", "_n"):
        assert harmonic_difference(lumped, mujoco, suffix) < 1e-3, suffix


@pytest.mark.slow
def test_held_sun_through_the_system_on_both_engines(tmp_path):
    """Independent: the bundled set with the sun held (1e6 N m/rad), the ring driven and the carrier out, frictionless,
    stiff pins: the sun reacts T_s = T_r z_s / z_r (70 N m) and its bearing takes the thrust T_s tan(beta_b) / r_bs,
    the ring's the opposite, on the lumped engine through the system (1e-5: the turning frame's linearisation,
    measured 9.9e-7) and on MuJoCo (1e-6; measured 3.5e-8 after 40 cycles: the held sun's six-DOF set, which the
    set's own MuJoCo model does not build)."""
    from gearmj.studies.run import RunOptions, run

    path = variant(tmp_path, HELICAL, ('[planetary.stage.sun]\nshaft = "input"',
                                       '[planetary.stage.sun]\nfixed = true\ntorsional_stiffness = "1e6 N*m/rad"'),
                   ('[planetary.stage.ring]\nfixed = true\ntorsional_stiffness = "1.890625e7 N*m/rad"',
                    '[planetary.stage.ring]\nshaft = "input"'),
                   ('tilt_stiffness = "1e4 N*m/rad"', 'tilt_stiffness = "1e6 N*m/rad"'), ("mu = 0.04", "mu = 0.0"))
    train = load_train(path)
    thrust = closed_forms()["thrust"] * Z_S / 80
    for engine, tolerance in (("lumped", 1e-5), ("mujoco", 1e-6)):
        result = run(train, engine, RunOptions(dof=12))
        sun, ring = result.outputs["stage_sun_fz_n"].mean(), result.outputs["stage_ring_fz_n"].mean()
        assert abs(sun) == pytest.approx(thrust, rel=tolerance), engine
        assert ring == pytest.approx(-sun, rel=tolerance), engine
