"""Unilateral contact in the 12-DOF helical law, per contact-line slice (gearmj.mesh.helical_contact; issue 12).

Independent checks:
- a loaded pair whose slices all stay pressed: the unilateral law integrated in time by the compiled kernel gives the
  trajectory of the linear (summed-matrix) law of gearmj.mesh.helical to round-off (the slice tables and the 12 x 12
  node matrices are two different constructions that agree only if both integrate the same line loads);
- a lead slope so large that the linear law needs tension over part of the face (K_Hbeta > 2): the static face load
  of the unilateral law on the uniform elastic foundation (eps_alpha = eps_beta = 1, stiff supports, mu = 0) has no
  negative slice load and the partial-contact closed form of ISO 6336-1, K_Hbeta = sqrt(2 F_betay c_gammabeta /
  (F_m / b)), from the load and first moment of the face load (a triangle over the loaded length b_c = 2 b / K);
Consistency checks (labelled): the compiled law against the numpy reference; MuJoCo against the lumped engine on a
separating run (both evaluate the same law at every RK4 stage).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from gearmj import AssumptionWarning, ModelError
from gearmj.geometry.helical import helical_geometry
from gearmj.lumped.kernel import kernel_system, propagate
from gearmj.lumped.run import run_lumped
from gearmj.lumped.sweep import sweep
from gearmj.mesh.helical import line_quadrature
from gearmj.mesh.helical_contact import ERROR, LENGTH, ROW_H, SLICE_RULE, STIFFNESS
from gearmj.model.loader import load_train
from gearmj.system import compile_system, static_state
from gearmj.system.compiled import apply_meshes, pack_meshes
from gearmj.system.reference_loads import reference_loads
from gearmj.system.contact import record_contact
from gearmj.system.matrices import matrices_at
from gearmj.system.reduction import reduction

from conftest import MODELS, mujoco_run, simulation
from test_errors_engines import displaced_tooth
from test_errors_helical import STIFF, UM, UNIFORM

HELICAL = MODELS / "nasa_art_helical.toml"
UNILATERAL = ['mesh.contact="unilateral"']
#: a lead slope with K_Hbeta = 2.98 (ISO 6336-1, partial contact) on the uniform foundation of test_errors_helical
LIFTING = STIFF + UNIFORM + ['pinion.errors.lead_slope="80 um"']


def _kernel_run(system, cycles: int, steps: int) -> np.ndarray:
    """(steps cycles + 1, 2n) states of the compiled kernel from the static deflection."""
    start = static_state(system)
    h = system.reference.period / steps
    z = np.concatenate([start.q, start.q_rate])[None, :]
    return propagate(kernel_system(system), z, np.ones(1), cycles * steps, h, 0.0, 1, "rk4")[:, 0]


def test_pressed_slices_give_the_linear_law():
    """NASA helical pair, 2000 lb-in at 3000 rpm, mesh damping 0.2 (no slice lifts): the unilateral law's
    trajectory over 20 mesh cycles equals the linear law's to 1e-10 of the DTE (measured 1.8e-13), and the run says
    no contact was lost."""
    settings = ['operating.speed="3000 rpm"', "damping.mesh_ratio=0.2"]
    linear, unilateral = (compile_system(load_train(HELICAL, settings + extra), 12) for extra in ([], UNILATERAL))
    a, b = _kernel_run(linear, 20, 64), _kernel_run(unilateral, 20, 64)
    dte = linear.meshes[0].dte_row(linear.size)
    a, b = a[:, :linear.size] @ dte, b[:, :linear.size] @ dte
    assert np.abs(a - b).max() <= 1e-10 * np.abs(a).max()
    result = run_lumped(load_train(HELICAL, settings + UNILATERAL), 12, cycles=8)
    assert result.extra["contact"]["contact_lost"] is False
    assert result.extra["contact"]["min_line_load_n_per_m"] > 0
    assert any("not event-located" in w for w in result.warnings)


def test_pressed_slices_with_errors_give_the_linear_law_with_its_error_loads():
    """Pinion runout 4 um, a 1 um proud pinion tooth and a gear profile slope 2 um (error period 25 cycles), the
    per-line damping law: at the static state with perturbed rates (every slice pressed) the slice law with its
    per-slice errors gives the summed loads of the linear law and its error loads (gearmj.mesh.helical.error_loads)
    at 20 random times over the error period to 1e-12 (measured 1.6e-15)."""
    errors = ['pinion.errors.runout="4 um"', 'gear.errors.profile_slope="2 um"', 'damping.mesh_law="constant"',
              f"pinion.errors.pitch={displaced_tooth(25, 1 * UM)}"]
    linear, unilateral = (compile_system(load_train(HELICAL, errors + extra), 12) for extra in ([], UNILATERAL))
    assert unilateral.meshes[0].slice_errors.shape[0] == 25 * unilateral.meshes[0].slices.shape[0]
    start = static_state(linear)
    rng = np.random.default_rng(1)
    for clock in rng.uniform(0, 25 * linear.meshes[0].period, 20):
        rate = start.q_rate + 1e-5 * rng.standard_normal(linear.size)
        a, b = (reference_loads(s, start.q, rate, clock) for s in (linear, unilateral))
        assert np.abs(a - b).max() <= 1e-12 * np.abs(a).max()


def _static_face(system, linear):
    """Static states of the unilateral ``system`` at every slice-table node by Newton on the compiled law (the linear
    system's frozen-time K, F with the linear mesh loads swapped for the unilateral ones): per node the slice normal
    loads (S,), their axial positions z (S,) and the linear law's smallest slice line load (N/m)."""
    mesh = system.meshes[0]
    nodes = mesh.slice_errors.shape[0]
    times = np.arange(nodes) * (mesh.period * mesh.error_cycles / nodes)
    stiffness, _, force = matrices_at(linear, times)
    e = reduction(linear).expansion
    quad = line_quadrature(helical_geometry(mesh.pair), mesh.roll_speed * times + mesh.roll_offset, **SLICE_RULE)
    z = np.transpose(quad.z, (1, 0, 2)).reshape(nodes, -1)
    rest = np.zeros(linear.size)
    loads, linear_least = [], []
    for j, t in enumerate(times):
        def residual(y):
            q = e @ y
            return e.T @ (stiffness[j] @ q - force[j] + reference_loads(linear, q, rest, t)
                          - reference_loads(system, q, rest, t))
        y = np.linalg.solve(e.T @ stiffness[j] @ e, e.T @ force[j])  # the linear law's static state
        rows, eps = mesh.slices[j % mesh.slices.shape[0]], mesh.slice_errors[j, :, ERROR]
        local = (e @ y)[list(mesh.indices)] @ mesh.selection.T
        on = rows[:, STIFFNESS] > 0
        linear_least.append(((rows[on, STIFFNESS] * (rows[on, ROW_H:ROW_H + 12] @ local - eps[on]))
                             / rows[on, LENGTH]).min())
        for _ in range(30):  # the law is piecewise linear in q: Newton with a difference Jacobian ends in a few steps
            r = residual(y)
            if np.abs(r).max() <= 1e-10 * np.abs(e.T @ force[j]).max():
                break
            jac = np.stack([(residual(y + 1e-12 * unit) - r) / 1e-12 for unit in np.eye(len(y))], axis=1)
            y = y - np.linalg.solve(jac, r)
        else:
            raise AssertionError(f"no static state at node {j}")
        local = (e @ y)[list(mesh.indices)] @ mesh.selection.T
        compression = rows[:, ROW_H:ROW_H + 12] @ local - eps
        load = rows[:, STIFFNESS] * compression
        loads.append(np.where((compression > 0) & (load > 0), load, 0.0))
    return np.array(loads), z, np.array(linear_least)


def test_partial_face_contact_gives_the_iso_partial_contact_face_load_factor():
    """Pinion lead slope 80 um on the uniform foundation: the linear law needs tension (its smallest line load is
    negative) and the unilateral law none; the cycle-mean load and first moment of the face load give, for a
    triangle over the loaded length b_c, K_Hbeta = 2 b / b_c = sqrt(2 f c_gamma / (F / b)) = 2.980 (measured 3.6e-5;
    tolerance 1e-3: the lift point is resolved by the 16 Gauss slices of a line, which a single node shows as a
    spread of K over the cycle of 0.7 %, tolerance 3 % per node), and the mean normal load is T / (r_bp cos beta_b).
    The linear law warns of the lift with ISO's partial-contact K_Hbeta (2.98, the value the unilateral law shows), the
    unilateral law does not warn."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        system = compile_system(load_train(HELICAL, LIFTING + UNILATERAL), 12)
    assert not any("K_Hbeta" in str(w.message) for w in caught)  # the unilateral law models the lift
    with pytest.warns(AssumptionWarning, match='K_Hbeta = 2.98 > 2.*mesh.contact = "unilateral" lets it lift'):
        linear = compile_system(load_train(HELICAL, LIFTING), 12)
    mesh = system.meshes[0]
    helical = helical_geometry(mesh.pair)
    loads, z, linear_least = _static_face(system, linear)
    assert linear_least.min() < 0 and loads.min() >= 0.0 and (loads == 0).any()
    line_of_action = mesh.pair.operating.torque / mesh.pinion_radius
    total, moment = loads.sum(axis=1), (loads * z).sum(axis=1)
    assert total.mean() == pytest.approx(line_of_action / math.cos(helical.base_helix_angle), rel=1e-9)
    ratio = 80 * UM * mesh.helical.mean_stiffness / line_of_action  # f c_gamma / (F / b)
    assert ratio > 2  # partial contact by ISO 6336-1
    iso = math.sqrt(2 * ratio)
    b = helical.face_width
    assert 2 * b / (3 * (b / 2 - moment.mean() / total.mean())) == pytest.approx(iso, rel=1e-3)
    assert np.abs(2 * b / (3 * (b / 2 - moment / total)) / iso - 1).max() < 0.03


def test_compiled_slice_law_equals_the_reference_and_refuses_backlash():
    """Consistency (plumbing): apply_meshes with the slice law against the numpy reference at perturbed states about
    the lifted static state (some slices apart); the 12-DOF law refuses backlash with the field and allowed values."""
    system = compile_system(load_train(HELICAL, LIFTING + UNILATERAL + ['damping.mesh_law="constant"']), 12)
    packed = pack_meshes(system)
    start = static_state(system)
    rng = np.random.default_rng(5)
    for _ in range(4):
        q = start.q + rng.normal(size=system.size) * 1e-7
        rate, clock = rng.normal(size=system.size) * 1e-4, rng.uniform(0, 0.01)
        out = np.zeros(system.size)
        apply_meshes(q, rate, clock, 1.0, out, packed.ints, packed.floats, packed.work)
        reference = reference_loads(system, q, rate, clock)
        assert np.abs(out - reference).max() <= 1e-12 * np.abs(reference).max()
    with pytest.raises(ModelError, match="mesh.contact = 'backlash'.*allowed there: linear, unilateral"):
        compile_system(load_train(HELICAL, ['mesh.contact="backlash"']), 12)


@pytest.mark.slow
def test_mujoco_agrees_with_the_lumped_engine_on_a_separating_helical_run():
    """Consistency (not physics): the MuJoCo callback steps with the same slice law. The bundled pair at 100 lb-in,
    19600 rpm (the first mesh resonance), zeta_m 0.005: the teeth separate and re-impact once per mesh cycle. Both
    engines from the static deflection, 60 cycles x 64 RK4 steps: the DTE agrees to 1e-7 of its largest value
    (measured 2.2e-9; each impact switches the damper force on at once, which amplifies the round-off difference:
    3e-8 after 100 cycles, 2e-5 after 200), the last 30 cycles give the same 30 separations and 30 impacts and the
    peak impact load (765.1 N) to 1e-6; the MuJoCo run says its changes are not event-located."""
    train = load_train(HELICAL, UNILATERAL + ['operating.torque="100 lbf*in"', "damping.mesh_ratio=0.005",
                                              'operating.speed="19600 rpm"'])
    system = compile_system(train, 12)
    sim = simulation(train, 64, start="static")
    time, qpos, qvel = sim.advance(60 * 64)
    q, q_rate = sim.coordinates(time, qpos, qvel)
    n = system.size
    lumped = _kernel_run(system, 60, 64)[1:]
    dte = system.meshes[0].dte_row(n)
    assert np.abs(lumped[:, :n] @ dte - q @ dte).max() <= 1e-7 * np.abs(lumped[:, :n] @ dte).max()
    last = slice(30 * 64, None)
    blocks = [record_contact(system, time[last], a[last], b[last])["mesh"]
              for a, b in ((q, q_rate), (lumped[:, :n], lumped[:, n:]))]
    assert blocks[0]["separations"] == blocks[1]["separations"] == [30]
    assert blocks[0]["impacts"] == blocks[1]["impacts"] == [30]
    assert blocks[0]["impact_load_n"][0] == pytest.approx(blocks[1]["impact_load_n"][0], rel=1e-6)
    run = mujoco_run(train, cycles=4)
    assert not run.extra["contact"]["event_located"]
    assert any("not event-located" in w for w in run.warnings)


@pytest.mark.slow
def test_a_linear_run_says_when_part_of_the_face_pulls():
    """The linear 12-DOF law lets a slice pull; its runs say so. Pinion lead slope 80 um at 300 rpm (quasi-static,
    zeta_m 0.2): the shooting orbit's smallest slice line load equals the frozen-time static states' (an independent
    Newton solve per table node, :func:`_static_face`) to 1 % (measured 1.1e-3: the orbit samples the RK4 steps and
    has some dynamics, the static states the table nodes), and the warning quotes it; the separating resonance of the bundled pair (100 lb-in, 19600 rpm,
    zeta_m 0.005) warns too; 2000 lb-in at 3000 rpm (every slice pressed) does not."""
    lifting = ['pinion.errors.lead_slope="80 um"', 'operating.speed="300 rpm"', "damping.mesh_ratio=0.2"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AssumptionWarning)   # the K_Hbeta > 2 warning of the compilation
        linear = compile_system(load_train(HELICAL, lifting), 12)
        _, _, static_least = _static_face(compile_system(load_train(HELICAL, lifting + UNILATERAL), 12), linear)
        run = run_lumped(load_train(HELICAL, lifting), 12, method="shooting", steps_per_cycle=2048)
    message = next(w for w in run.warnings if w.startswith("face separation"))
    lowest = float(message.split("line load of ")[1].split(" N/m")[0])
    assert static_least.min() < 0 and lowest == pytest.approx(static_least.min(), rel=1e-2)
    resonance = ['operating.torque="100 lbf*in"', "damping.mesh_ratio=0.005", 'operating.speed="19600 rpm"']
    assert any(w.startswith("face separation") for w in run_lumped(load_train(HELICAL, resonance), 12).warnings)
    pressed = run_lumped(load_train(HELICAL, ['operating.speed="3000 rpm"', "damping.mesh_ratio=0.2"]), 12)
    assert not any("separation" in w for w in pressed.warnings)


def _lowest_line_load(messages: list[str]) -> float:
    """The line load (N/m) quoted by the face-separation warning among ``messages``."""
    message = next(w for w in messages if "face separation" in w)
    return float(message.split("line load of ")[1].split(" N/m")[0])


@pytest.mark.slow
def test_harmonic_balance_says_when_part_of_the_face_pulls():
    """HBM sweeps check the contact lines as shooting does (the orbit rebuilt from its harmonics, mean included, at
    the dense system's coefficient samples: :func:`gearmj.hbm.adaptive.lowest_face_loads`). Lead slope 80 um at
    300 rpm, zeta_m 0.2: the smallest line load equals the frozen-time static states' (independent Newton solve per
    table node) to 1 % (measured -4.082e5 against shooting's -4.084e5); the bundled pair's separating resonance
    (100 lb-in, 19600 rpm, zeta_m 0.005) against the shooting orbit (a second solver: consistency) to 1 %
    (-4133 / -4134 N/m); 2000 lb-in at 3000 rpm warns of nothing. Before, HBM sweeps of a 12-DOF helical pair did not
    look at the face, and their tooth-separation messages reached the terminal but not the result."""
    lifting = ['pinion.errors.lead_slope="80 um"', 'operating.speed="300 rpm"', "damping.mesh_ratio=0.2"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AssumptionWarning)
        linear = compile_system(load_train(HELICAL, lifting), 12)
        _, _, static_least = _static_face(compile_system(load_train(HELICAL, lifting + UNILATERAL), 12), linear)
        quasi_static = sweep(load_train(HELICAL, lifting), "speed", [300 * math.pi / 30], "hbm", dof=12)
        resonance = ['operating.torque="100 lbf*in"', "damping.mesh_ratio=0.005"]
        at_resonance = [sweep(load_train(HELICAL, resonance), "speed", [19600 * math.pi / 30], method, dof=12)
                        for method in ("hbm", "shooting")]
        pressed = sweep(load_train(HELICAL, ["damping.mesh_ratio=0.2"]), "speed", [3000 * math.pi / 30], "hbm", dof=12)
    assert _lowest_line_load(quasi_static.warnings) == pytest.approx(static_least.min(), rel=1e-2)
    balanced, shot = (_lowest_line_load(r.warnings) for r in at_resonance)
    assert balanced < 0 and balanced == pytest.approx(shot, rel=1e-2)
    assert not any("separation" in w for w in pressed.warnings)
