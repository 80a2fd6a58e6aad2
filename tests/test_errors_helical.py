"""Manufacturing errors in the 12-DOF helical law (He Ch. 6 with eps per contact-line slice; docs/orders.md, section 12).

Independent checks (closed forms):
- a lead slope or misalignment on the frozen-time static mesh (stiff supports, eps_alpha = eps_beta = 1): the mean
  load distribution across the face has the first moment c f_beta b^2 / 12 of a uniform elastic foundation of
  stiffness c = k_mean / b per unit face width under the linear gap, and the face load factor ISO 6336-1's
  full-contact K_Hbeta = 1 + F_betay c_gammabeta / (2 F_m / b); the mean LOA load is T_p / r_bp; the law's mean
  tilting loads on the two gears change by -+ that moment;
- one displaced pinion tooth on the same mesh: the DTE at every shaft order is the Fourier series of the load-sharing
  pulse once per revolution -- the spur pulse of width L_AD times the helical overlap (1 - e^{-i w b tan beta_b}) /
  (i w b tan beta_b) -- within the aliasing bound of the table samples;
- a runout (the same eps on every slice of every line): the quasi-static DTE moves by eps(s) = -E cos(s / r_bg - phi)
  exactly, in the 12-DOF law as in the 6-DOF one (the 6-DOF result), with the bundled elastic supports and friction;
  and on a quasi-static lumped engine run the gear order carries E (to the inertial term).
Consistency checks (labelled): the compiled law against the numpy reference at random states; the errorless law is
untouched (the golden files of tests/test_golden.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmj import AssumptionWarning
from gearmj.analysis.orders import order_spectrum
from gearmj.geometry.helical import helical_geometry
from gearmj.lumped.run import run_lumped
from gearmj.mesh.helical import line_loads, line_quadrature
from gearmj.model.loader import load_train
from gearmj.system import compile_system
from gearmj.system.compiled import apply_meshes, pack_meshes
from gearmj.system.reference_loads import reference_loads

from gearmj.system.errors import face_load_factor, mesh_deviations

from conftest import MODELS, mujoco_run
from test_errors_engines import displaced_tooth, frozen_static

HELICAL = MODELS / "nasa_art_helical.toml"
UM = 1e-6
#: supports 2.5e4 times the mesh stiffness: the mesh alone deflects (the closed forms' rigid shafts)
STIFF = [f'{gear}.support.{key}="{value}"' for gear in ("pinion", "gear")
         for key, value in (("bearing_stiffness_x", "1e13 N/m"), ("bearing_stiffness_y", "1e13 N/m"),
                            ("bearing_stiffness_z", "1e13 N/m"), ("tilt_stiffness", "1e12 N*m/rad"))]
#: face width b = pi m_t / tan(beta) for eps_beta = 1: the contact length, hence the mesh stiffness, is constant
FACE = math.pi * 25.4e-3 / 8 / math.tan(math.radians(21.5))
ONE_OVERLAP = [f'{gear}.face_width="{FACE * 1e3:.12g} mm"' for gear in ("pinion", "gear")] + ["friction.mu=0"]
#: tips cut by 0.045 in for eps_alpha = 1 (+1e-12): with eps_beta = 1 every transverse section then has one contact at
#: every instant -- the uniform elastic foundation of the closed form (else the coverage of the face moves with the
#: mesh phase and the DTE with it: -2.8 % in the face-load moment of the bundled tips at eps_beta = 1)
UNIFORM = ONE_OVERLAP + ['pinion.outside_diameter="3.2897639415546225 in"', 'gear.outside_diameter="4.0397639415546225 in"']


def node_states(system, cycles: int):
    """Frozen-time static states at every table node over ``cycles`` mesh cycles: (times, q (N, n), mesh q (N, 12))."""
    mesh = system.meshes[0]
    nodes = cycles * mesh.helical.stiffness.shape[0]
    times = np.arange(nodes) * (cycles * mesh.period / nodes)
    q = frozen_static(system, times)
    return times, q, q[:, list(mesh.indices)] @ mesh.selection.T


@pytest.mark.parametrize("override, slope", [
    ('pinion.errors.lead_slope="10 um"', 10 * UM),                     # plus material at +z: that end carries more
    ('gear.errors.misalignment="-0.3 mrad"', -0.3e-3 * FACE),          # gap growing to +z: the -z end carries more
])
def test_lead_slope_and_misalignment_give_the_elastic_foundation_face_load(override, slope):
    """Mean over a mesh cycle of the LOA line load across the face: force T_p / r_bp (1e-6), first moment about the
    face centre c f b^2 / 12 and K_Hbeta = 1 + 6 M / (F b) = 1 + f c / (2 F / b) (measured 7e-8; tolerance 1e-6);
    the law's mean tilting load on each gear -+M (measured 1.9e-6: the supports' compliance)."""
    train = load_train(HELICAL, STIFF + UNIFORM + [override])
    system = compile_system(train, 12)
    mesh = system.meshes[0]
    helical = helical_geometry(mesh.pair)
    assert mesh.error_cycles == 1 and helical.face_contact_ratio == pytest.approx(1.0, abs=1e-9)
    assert helical.transverse_contact_ratio == pytest.approx(1.0, abs=1e-9)
    times, _, q = node_states(system, 1)
    roll = mesh.roll_speed * times + mesh.roll_offset
    quad = line_quadrature(helical, roll)
    eps = -slope * quad.z / FACE                                          # the gap of the linear lead deviation
    _, load = line_loads(mesh.pair, mesh.helical, roll, q, eps)
    along = load * quad.weight * math.cos(helical.base_helix_angle)      # LOA force of each slice, N
    force = along.sum(axis=(0, 2)).mean()
    moment = (along * quad.z).sum(axis=(0, 2)).mean()
    assert force == pytest.approx(mesh.pair.operating.torque / mesh.pinion_radius, rel=1e-6)
    c = mesh.helical.mean_stiffness / FACE                                # c_gamma, N/m per m of face
    assert moment == pytest.approx(c * slope * FACE**2 / 12, rel=1e-6)
    k_h_beta = 1 + 6 * abs(moment) / (force * FACE)
    iso = 1 + abs(slope) * c / (2 * force / FACE)                         # ISO 6336-1, full contact (K <= 2)
    assert 1.1 < iso < 2 and k_h_beta == pytest.approx(iso, rel=1e-6)
    # the tilting moment the engines apply: the law's mean load on the pinion's and gear's rocking theta_y (mesh
    # frame) changes by -M and +M (the x-arms of the axial forces average out: each section's contact crosses the
    # zone uniformly, and the sum of the load changes is zero)
    perfect = compile_system(load_train(HELICAL, STIFF + UNIFORM), 12)
    tilting = []
    for case in (system, perfect):
        _, _, q_case = node_states(case, 1)
        law = case.meshes[0]
        loads = -np.einsum("jab,jb->ja", law.helical.stiffness, q_case)
        if law.error_loads is not None:
            loads += law.error_loads[:, 0] + law.roll_speed * law.error_loads[:, 1]
        tilting.append(loads.mean(axis=0)[[4, 10]])
    assert tilting[0] - tilting[1] == pytest.approx([-moment, moment], rel=1e-5)   # measured 1.9e-6
    part = train.meshes["mesh"]                                           # consistency: the run's warning estimate
    factor = face_load_factor(part, helical.transverse, *mesh_deviations(train, part, helical.transverse),
                              mesh.helical.mean_stiffness)
    assert factor == pytest.approx(k_h_beta, rel=1e-6)


def test_lead_deviations_beyond_the_models_reach_are_said():
    """Below dof 12 the lead slope is left out (with its K_Hbeta); in the 12-DOF law K_Hbeta > 2 (part of the face
    would lift off) is said."""
    with pytest.warns(AssumptionWarning, match=r"mesh mesh: lead_slope and misalignment .* left out here"):
        compile_system(load_train(HELICAL, ['pinion.errors.lead_slope="10 um"']), 6)
    with pytest.warns(AssumptionWarning, match=r"K_Hbeta = 3.4\d > 2 \(ISO 6336-1, partial contact\): part of the face"):
        compile_system(load_train(HELICAL, ['pinion.errors.lead_slope="60 um"']), 12)


def overlap_pulse_series(helical, height: float, teeth: int, orders: np.ndarray) -> np.ndarray:
    """One-sided complex Fourier series at shaft ``orders`` of the quasi-static DTE share of a pinion tooth ``height``
    proud on a mesh of constant stiffness density and eps_beta = 1: -e A(s) / sum A, A(s) the x-extent of its line in
    the zone, the convolution of the transverse path [0, L_AD] and the face advance [0, b tan beta_b] (its line
    enters at s = 0); sum A = L_AD b tan beta_b / lambda."""
    geom = helical.transverse
    lam, path, advance = geom.base_pitch, geom.L_AD, helical.axial_pitch_offset
    w = 2 * np.pi * orders / (teeth * lam)

    def window(width: float) -> np.ndarray:
        return (1 - np.exp(-1j * w * width)) / (1j * w)

    return -height * lam / (path * advance) * window(path) * window(advance) * 2 / (teeth * lam)


def test_displaced_tooth_gives_the_overlap_scaled_pulse_spectrum():
    """Pinion tooth 0 standing 5 um proud, frozen-time static over a revolution: DTE shaft orders 1-60 equal the
    closed form (measured 9.1e-13 m = 2.3e-6 of the largest line, 4e-7 m: the supports' share and aliasing)."""
    height = 5 * UM
    train = load_train(HELICAL, STIFF + ONE_OVERLAP + [f"pinion.errors.pitch={displaced_tooth(25, height)}"])
    system = compile_system(train, 12)
    mesh = system.meshes[0]
    assert mesh.error_cycles == 25
    _, q, _ = node_states(system, 25)
    orders = np.arange(1, 61)
    got = order_spectrum(q @ mesh.dte_row(system.size), 1).at(orders)
    expected = overlap_pulse_series(helical_geometry(mesh.pair), height, 25, orders)
    assert np.abs(got - expected).max() <= 1e-5 * np.abs(expected).max()
    spur_like = np.abs(expected[:5]) / np.abs(expected[0])                # the overlap lowers the higher orders
    assert np.all(np.diff(spur_like) < 0)


def runout_dte_shift(dof: int, runout: float, phase: float) -> tuple[np.ndarray, np.ndarray]:
    """(DTE with the gear runout minus DTE without, eps(s)) of the frozen-time static bundled helical pair at every
    node over a gear revolution, in the ``dof`` model."""
    slow = ['operating.speed="1 rpm"']                                # the damper's c eps' ds/dt: 1e-7 of k eps
    errors = [f'gear.errors.runout="{runout / UM} um"', f'gear.errors.runout_phase="{phase} deg"']
    systems = [compile_system(load_train(HELICAL, slow + extra), dof) for extra in (errors, [])]
    mesh = systems[0].meshes[0]
    nodes = 31 * (mesh.helical.stiffness.shape[0] if dof == 12 else mesh.cycle.positions)
    times = np.arange(nodes) * (31 * mesh.period / nodes)
    dte = [frozen_static(s, times) @ s.meshes[0].dte_row(s.size) for s in systems]
    roll = mesh.roll_speed * times + mesh.roll_offset
    return dte[0] - dte[1], -runout * np.cos(roll / mesh.gear_radius - math.radians(phase))


@pytest.mark.slow
def test_a_uniform_error_moves_the_dte_by_itself_as_in_the_6_dof_model():
    """Runout: the same eps on every slice of every line is undone by a pinion rotation eps / r_bp that leaves every
    slice load unchanged, so DTE_err - DTE = eps(s) exactly (elastic supports, mu 0.04): 12-DOF and 6-DOF alike
    (measured 1e-7 of E at 1 rpm, the frozen-time solution's damper term c eps' ds/dt)."""
    runout, phase = 8 * UM, 40.0
    shift12, eps = runout_dte_shift(12, runout, phase)
    shift6, eps6 = runout_dte_shift(6, runout, phase)
    assert np.abs(shift12 - eps).max() < 1e-6 * runout
    assert np.abs(shift6 - eps6).max() < 1e-6 * runout


@pytest.mark.slow
def test_quasi_static_engine_run_carries_the_runout_at_the_gear_order():
    """Lumped engine (the compiled law of both engines), 12-DOF, 600 rpm, gear runout 8 um: the gear-order line of the
    DTE is E to the inertial term (measured 1.8e-6; tolerance 1e-4)."""
    runout = 8 * UM
    train = load_train(HELICAL, [f'gear.errors.runout="{runout / UM} um"', 'gear.errors.runout_phase="40 deg"',
                                 'operating.speed="600 rpm"'])
    result = run_lumped(train, 12)
    spectrum = result.extra["spectrum"]
    orders, amplitude = np.array(spectrum["orders"]), np.array(spectrum["amplitude"]["dte_m"])
    line = amplitude[np.argmin(np.abs(orders - 25 / 31))]
    assert line == pytest.approx(runout, rel=1e-4)


@pytest.mark.slow
def test_mujoco_agrees_with_the_lumped_engine_on_an_errored_helical_run():
    """Consistency (not physics): the MuJoCo callback reads the same error loads; pinion runout, gear lead slope and
    misalignment, 12-DOF at 3000 rpm: the DTE and a bearing force spectrum within 1e-8 of their largest lines."""
    train = load_train(HELICAL, ['pinion.errors.runout="4 um"', 'gear.errors.lead_slope="6 um"',
                                 'gear.errors.misalignment="0.1 mrad"', 'operating.speed="3000 rpm"'])
    lumped, mujoco = run_lumped(train, 12), mujoco_run(train)
    for name in ("dte_m", "fpbx_n"):
        a = np.array(lumped.extra["spectrum"]["amplitude"][name])
        b = np.array(mujoco.extra["spectrum"]["amplitude"][name])[::2]  # two periods: every other bin
        assert np.abs(a - b).max() < 1e-8 * a.max()


def test_compiled_helical_error_law_equals_the_reference():
    """Consistency (plumbing): apply_meshes with the error loads against the numpy reference at random states, with
    forced = 1, and without the error excitation (forced = 0) equal to the errorless law."""
    train = load_train(HELICAL, ['pinion.errors.runout="2 um"', 'gear.errors.lead_slope="5 um"',
                                 'pinion.errors.profile_slope="-3 um"', 'damping.mesh_law="constant"'])
    system = compile_system(train, 12)
    perfect = compile_system(load_train(HELICAL, ['damping.mesh_law="constant"']), 12)
    packed, plain = pack_meshes(system), pack_meshes(perfect)
    rng = np.random.default_rng(3)
    for _ in range(4):
        q, rate, clock = rng.normal(size=system.size) * 1e-6, rng.normal(size=system.size) * 1e-3, rng.uniform(0, .5)
        out = np.zeros(system.size)
        apply_meshes(q, rate, clock, 1.0, out, packed.ints, packed.floats, packed.work)
        reference = reference_loads(system, q, rate, clock)
        assert np.abs(out - reference).max() <= 1e-12 * np.abs(reference).max()
        unforced, bare = np.zeros(system.size), np.zeros(system.size)
        apply_meshes(q, rate, clock, 0.0, unforced, packed.ints, packed.floats, packed.work)
        apply_meshes(q, rate, clock, 1.0, bare, plain.ints, plain.floats, plain.work)
        assert np.array_equal(unforced, bare)


@pytest.mark.slow
def test_harmonic_balance_and_shooting_agree_on_a_one_cycle_error_period():
    """Consistency (the dense periodic matrices against the compiled law): lead slope, misalignment and profile slope
    repeat every mesh cycle, so HBM (10 harmonics) applies; at 2000 and 5000 rpm its DTE and bearing-force harmonics
    equal shooting's within 1e-5 of the largest (measured 1.7e-6 and 4.5e-6), while the errors move them by 55-108 %."""
    from gearmj.lumped.sweep import sweep

    errors = ['pinion.errors.misalignment="0.2 mrad"', 'pinion.errors.profile_slope="-4 um"',
              'gear.errors.lead_slope="10 um"']
    speeds = [2000 * math.pi / 30, 5000 * math.pi / 30]
    train = load_train(HELICAL, errors)
    assert compile_system(train, 12).meshes[0].error_cycles == 1
    hbm, shooting = (sweep(train, "speed", speeds, method).complex_harmonics for method in ("hbm", "shooting"))
    perfect = sweep(load_train(HELICAL, []), "speed", speeds, "shooting").complex_harmonics
    for name in ("dte_m", "fpbx_n"):
        a, b, c = (np.asarray(h[name]) for h in (hbm, shooting, perfect))
        assert np.abs(a - b).max() < 1e-5 * np.abs(b).max()
        assert np.abs(b - c).max() > 0.3 * np.abs(c).max()
