"""Manufacturing errors in the engines: [<gear>.errors] of pair and train files, the law over the hunting period.

Independent checks:
- one displaced pinion tooth, quasi-static lumped run (100 rpm, equal pair stiffnesses, no friction): the DTE at every
  shaft order but the mesh orders is the closed-form Fourier series of the load-sharing pulse once per revolution,
  within the proven bound of the tables' sampling (as docs/orders.md, section 6, for the error tables alone);
- gear runout in the SDOF model at 10 000 rpm: the run's shaft-order line and its +-1 shaft-order sidebands of mesh
  orders 1-3 against a Hill balance of the sideband family e^{i (n w_m + w_g) t} (frequency domain, a second method
  on the same mesh law), and the gear order against the eccentricity itself;
- a displaced tooth on the second stage of the two-stage train: the pulse series in that mesh's DTE of the frozen-time
  static train (the train's error plumbing: the right gear, tooth and phase), nothing in the other mesh.
Consistency checks (labelled): MuJoCo against the lumped engine on an errored run (the same law and RK4 steps);
the shooting over the hunting period by its coefficient period against the plain monodromy over the whole period.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmj import ModelError
from gearmj.analysis.orders import order_spectrum
from gearmj.geometry.spur import spur_geometry
from gearmj.hbm.fourier import interpolant_coefficients
from gearmj.lumped.kernel import kernel_system
from gearmj.lumped.orbit import periodic_orbit, steady_state
from gearmj.lumped.run import run_lumped
from gearmj.mesh.spur import DAMPING, ERROR, ERROR_SLOPE, STIFFNESS
from gearmj.model.loader import load_train
from gearmj.system import compile_system, reduction
from gearmj.system.matrices import matrices_at

from conftest import MODELS, mujoco_run

SPUR = MODELS / "nasa_art_spur.toml"
UM = 1e-6


def displaced_tooth(teeth: int, height: float) -> str:
    """A ``pitch`` list: tooth 0 stands ``height`` proud (f_pt = [e, -e, 0, ...])."""
    return "[" + ", ".join([f'"{height / UM} um"', f'"{-height / UM} um"'] + ["0"] * (teeth - 2)) + "]"


def pulse_series(geom, height: float, teeth: int, orders: np.ndarray) -> np.ndarray:
    """Complex one-sided Fourier series at shaft ``orders`` of the quasi-static TE share of a tooth standing ``height``
    proud with equal pair stiffnesses: -e/2 while the previous pair is in contact, -e alone, -e/2 with the next."""
    lam, sigma = geom.base_pitch, geom.contact_ratio
    length = teeth * lam
    segments = ((0.0, (sigma - 1) * lam, -height / 2), ((sigma - 1) * lam, lam, -height),
                (lam, sigma * lam, -height / 2))
    w = 2 * np.pi * orders / length
    return sum(h * (np.exp(-1j * w * a) - np.exp(-1j * w * b)) / (1j * w) for a, b, h in segments) * 2 / length


def test_displaced_tooth_gives_the_pulse_spectrum_on_a_quasi_static_engine_run():
    """Engine run (lumped, dof 6): the shaft orders 1..75 of the DTE, without the mesh orders, equal the pulse's
    series within (2 / L) * 4 * (e / 2) * ds (the steps of k_i and of the pulse sit inside one table cell each)."""
    height = 5 * UM
    train = load_train(SPUR, [f"pinion.errors.pitch={displaced_tooth(25, height)}", "friction.mu=0",
                              'stiffness.method="rectangular"', 'operating.speed="100 rpm"'])
    system = compile_system(train, 6)
    assert system.meshes[0].error_cycles == 25 and system.period.repeats == 25
    result = run_lumped(train, 6, steps_per_cycle=2816, system=system)
    geom = spur_geometry(train.meshes["mesh"].pair)
    orders = np.arange(1, 76)
    side = orders[orders % 25 != 0]
    got = order_spectrum(result.outputs["dte_m"], 1).at(side)
    expected = pulse_series(geom, height, 25, side)
    bound = 2 / (25 * geom.base_pitch) * 4 * (height / 2) * (geom.base_pitch / 256)
    assert np.abs(got - expected).max() <= bound
    assert bound < 0.03 * np.abs(expected[:3]).min()                 # tight against the first lines
    spectrum = result.extra["spectrum"]                               # the run JSON: pinion orders, whole revolution
    assert spectrum["revolutions"] == 1.0 and spectrum["orders"][1] == 1.0
    assert spectrum["amplitude"]["dte_m"][7] == pytest.approx(abs(got[6]), rel=1e-12)


def hill_sidebands(system, harmonics: int = 40) -> dict[int, complex]:
    """Complex harmonics of the SDOF DTE (mu = 0) at n w_m + w_g, n = -N..N, by a Hill balance of the sideband family.

    m_e u'' + C(t) u' + K(t) u = W + F(t), F = sum_i k_i eps_i + c_i eps_i' s' (He 2.9, 2.19); K, C, F are the
    linear interpolants of the law's node values (the LTV model), whose exact Fourier coefficients are those of
    :func:`interpolant_coefficients`. The response of the family e^{i (n w_m + w_g) t} solves, row n,
    sum_m (K_{n-m} + i w_m C_{n-m}) V_m - m_e w_n^2 V_n = F_n; the one-sided harmonic at |w_n| is 2 V_n (n >= 0) or its
    conjugate (n < 0)."""
    mesh = system.meshes[0]
    positions, cycles = mesh.cycle.positions, mesh.error_cycles
    tables = mesh.tables
    k = interpolant_coefficients(tables[STIFFNESS].sum(axis=0)[:positions])
    c = interpolant_coefficients(tables[DAMPING].sum(axis=0)[:positions])
    force = interpolant_coefficients((tables[STIFFNESS] * tables[ERROR]
                                      + tables[DAMPING] * tables[ERROR_SLOPE] * mesh.roll_speed).sum(axis=0))
    mass = reduction(system).mass[0, 0]
    n = np.arange(-harmonics, harmonics + 1)
    index = cycles * n + 1                                            # harmonics of the error period
    w = 2 * np.pi * index / (cycles * mesh.period)
    difference = (n[:, None] - n[None, :]) % positions
    matrix = k[difference] + 1j * w[None, :] * c[difference] - np.diag(mass * w**2)
    solution = np.linalg.solve(matrix, force[index % force.size])
    return dict(zip(n.tolist(), 2 * solution))


def test_runout_sidebands_equal_a_hill_balance_of_the_sideband_family():
    """Gear eccentricity 10 um at 40 deg, SDOF, 10 000 rpm: the gear order carries E (the quasi-static runout, to the
    inertial m_e w_g^2 / k_m = 6e-4), and mesh orders 1-3 +- one gear order the Hill amplitudes (measured 1e-7 at
    mesh order 1, 3e-5 at orders 2-3 whose lines are 1e-5 of E); nothing at +-2 gear orders."""
    runout = 10 * UM
    train = load_train(SPUR, ["friction.mu=0", f'gear.errors.runout="{runout / UM} um"',
                              'gear.errors.runout_phase="40 deg"', 'operating.speed="10000 rpm"'])
    system = compile_system(train, 1)
    assert system.meshes[0].error_cycles == 31                        # the gear alone: one gear revolution
    result = run_lumped(train, 1, system=system)
    spectrum = result.extra["spectrum"]
    orders, amplitude = np.array(spectrum["orders"]), np.array(spectrum["amplitude"]["dte_m"])

    def at(order: float) -> float:
        k = int(np.argmin(np.abs(orders - order)))
        assert abs(orders[k] - order) < 1e-9
        return float(amplitude[k])

    hill = hill_sidebands(system)
    gear_order = 25 / 31
    assert at(gear_order) == pytest.approx(abs(hill[0]), rel=1e-6)
    assert at(gear_order) == pytest.approx(runout, rel=1e-3)
    for n, tolerance in ((1, 1e-6), (2, 1e-4), (3, 1e-4)):
        assert at(25 * n + gear_order) == pytest.approx(abs(hill[n]), rel=tolerance)
        assert at(25 * n - gear_order) == pytest.approx(abs(hill[-n]), rel=tolerance)
        assert at(25 * n + 2 * gear_order) < 1e-9 * at(25 * n + gear_order)


def frozen_static(system, times: np.ndarray) -> np.ndarray:
    """Coordinates (N, n) of the static deflection of the frozen-time system at ``times``: K(t) q = F(t) (He 2.9 with
    eps) in the relative coordinates (the rigid rotation left out)."""
    stiffness, _, force = matrices_at(system, times)
    e = reduction(system).expansion
    return np.linalg.solve(np.einsum("ji,tjk,kl->til", e, stiffness, e), (force @ e)[..., None])[..., 0] @ e.T


def test_displaced_tooth_of_a_train_gear_shows_in_its_own_mesh():
    """Two-stage train, pinion2 (28 teeth) tooth 0 standing 5 um proud, frictionless, equal pair stiffnesses: the
    static deflection of the frozen-time train at every table node of stage 2 over one turn of pinion2 (31 stage-1
    cycles) carries in stage 2's DTE the pulse series at pinion2's shaft orders, within the sampling bound; stage 1's
    DTE is that of the train without the error (1e-12: the frictionless stage 2 passes a constant load)."""
    height = 5 * UM
    settings = ["mesh.stage1.friction.mu=0", 'mesh.stage2.friction={model="coulomb", mu=0}',
                'stiffness.method="rectangular"']
    train = load_train(MODELS / "two_stage_drivetrain.toml",
                       settings + [f"gear.pinion2.errors.pitch={displaced_tooth(28, height)}"])
    system = compile_system(train, 1)
    assert [m.error_cycles for m in system.meshes] == [1, 28] and system.period.cycles == (31, 28)
    second = system.meshes[1]
    nodes = 28 * second.cycle.positions
    times = np.arange(nodes) * (system.period.period / nodes)
    q = frozen_static(system, times)
    geom = spur_geometry(second.pair)
    orders = np.array([k for k in range(1, 57) if k % 28])
    got = order_spectrum(q @ second.dte_row(system.size), 1).at(orders)
    expected = pulse_series(geom, height, 28, orders)
    bound = 2 / (28 * geom.base_pitch) * 4 * (height / 2) * (geom.base_pitch / second.cycle.positions)
    assert np.abs(got - expected).max() <= bound
    perfect = compile_system(load_train(MODELS / "two_stage_drivetrain.toml", settings), 1)
    row = system.meshes[0].dte_row(system.size)
    first, reference = q @ row, frozen_static(perfect, times) @ row
    assert np.abs(first - reference).max() < 1e-12 * np.abs(reference).max()


@pytest.mark.slow
def test_mujoco_agrees_with_the_lumped_engine_on_an_errored_run():
    """Consistency (not physics): both engines read the same law over the error period with the same RK4 steps;
    pinion pitch errors and runout, 3000 rpm: every output's spectrum within 1e-8 of its largest line."""
    train = load_train(SPUR, [f"pinion.errors.pitch={displaced_tooth(25, 5 * UM)}", 'pinion.errors.runout="6 um"',
                              'operating.speed="3000 rpm"'])
    lumped = run_lumped(train)
    mujoco = mujoco_run(train)
    for name in ("dte_m", "fpbx_n", "fgby_n"):
        a = np.array(lumped.extra["spectrum"]["amplitude"][name])
        b = np.array(mujoco.extra["spectrum"]["amplitude"][name])[::2]  # two periods: every other bin
        assert np.abs(a - b).max() < 1e-8 * a.max()


def test_hunting_period_shooting_equals_the_plain_monodromy():
    """Consistency: the orbit from the free columns over one mesh cycle (Phi^25) equals the orbit from the
    monodromy integrated over the whole 25-cycle period (1e-9 of the largest coordinate)."""
    train = load_train(SPUR, [f"pinion.errors.pitch={displaced_tooth(25, 5 * UM)}", 'operating.speed="3000 rpm"'])
    system = compile_system(train)
    kernel, basis = kernel_system(system), reduction(system)
    steps = 256 * 25
    fast = periodic_orbit(kernel, basis, steps, system.period.period, repeats=25)
    plain = periodic_orbit(kernel, basis, steps, system.period.period)
    g = basis.projection
    scale = np.abs(plain.trajectory.q @ g.T).max()
    assert np.abs((fast.trajectory.q - plain.trajectory.q) @ g.T).max() < 1e-9 * scale
    assert fast.max_multiplier ** 25 == pytest.approx(plain.max_multiplier, rel=1e-6)


@pytest.mark.parametrize("override, match", [
    ('pinion.errors.runout="-3 um"', r"pinion.errors.runout = -3 um is outside the plausible range \[0, 1000\] um"),
    ('pinion.errors.pitch=["1 um", "-1 um"]', "pinion.errors.pitch has 2 values; pinion has 25 teeth"),
    ("gear.errors.grade=12", r"gear.errors.grade = 12 is outside the plausible range \[1, 11\]"),
    ('gear.errors.runot="1 um"', "did you mean 'gear.errors.runout'"),
])
def test_bad_error_tables_of_a_pair_file_name_the_field(override, match):
    with pytest.raises(ModelError, match=match):
        compile_system(load_train(SPUR, [override]))


def test_planetary_gears_refuse_errors():
    """(Errors with a contact law: tests/test_errors_contact.py.)"""
    with pytest.raises(ModelError, match="planetary.stage.sun.errors: manufacturing errors of planetary gears are not"):
        load_train(MODELS / "planetary_set.toml", ['planetary.stage.sun.errors.runout="2 um"'])


def test_train_gear_errors_are_named_by_their_gear():
    with pytest.raises(ModelError, match="gear.pinion2.errors.pitch has 3 values; gear.pinion2 has 28 teeth"):
        compile_system(load_train(MODELS / "two_stage_drivetrain.toml", ['gear.pinion2.errors.pitch=[0, 0, 0]']))


@pytest.mark.slow
def test_errors_beyond_the_models_reach_are_refused_or_fall_back(monkeypatch):
    """A harmonic balance over a hunting period is refused; a period longer than MAX_ERROR_CYCLES (here lowered to
    500 for the 775 cycles of the two-stage train with runout on every gear) gives no period: the run says so and
    integrates in time. (The 12-DOF helical law takes the errors: tests/test_errors_helical.py.)"""
    helical = MODELS / "nasa_art_helical.toml"
    for dof in (6, 12):
        assert compile_system(load_train(helical, ['pinion.errors.runout="2 um"']), dof).meshes[0].error_cycles == 25
    from gearmj.lumped.sweep import sweep

    with pytest.raises(ModelError, match="repeat only after 775 mesh cycles .* use --method shooting"):
        sweep(load_train(SPUR, ['pinion.errors.runout="2 um"', 'gear.errors.runout="2 um"']), "speed", [100.0],
              "hbm")
    import gearmj.system.period

    monkeypatch.setattr(gearmj.system.period, "MAX_ERROR_CYCLES", 500)
    runout = [f'gear.{g}.errors.runout="2 um"' for g in ("pinion1", "gear1", "pinion2", "gear2")]
    train = load_train(MODELS / "two_stage_drivetrain.toml", runout)
    system = compile_system(train, 1)
    assert system.period.period is None and system.period.cycles == (775, 700)
    result = run_lumped(train, 1, cycles=4, system=system)
    assert "with their manufacturing errors the meshes repeat only after 775 cycles" in result.warnings[0]
    assert result.extra["method"] == "time" and "spectrum" not in result.extra


def test_a_sweep_of_an_errored_pair_runs_shooting():
    """Consistency of the method choice: ``--method auto`` takes shooting for a mesh with errors (HBM over the
    hunting period is refused), and the pair-file sweep plan lists its outputs without the dense periodic system."""
    from gearmj.hbm.choice import choose_sweep_method
    from gearmj.model.loader import load_model
    from gearmj.studies.sweep import sweep_plan

    model = load_model(SPUR, ['pinion.errors.runout="2 um"'])
    choice = choose_sweep_method(model, "speed", [100.0, 200.0])
    assert choice.method == "shooting" and "manufacturing errors of mesh 'mesh'" in choice.reason
    assert sweep_plan(model, "speed", [100.0, 200.0], "shooting") is not None
