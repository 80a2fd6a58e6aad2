"""Shooting with the cyclic symmetry of an equally spaced set against shooting over the whole period (a second
method for the same periodic solution: equal to round-off), for sequential phasing (29/25/79, N = 4: the whole
orbit from a quarter period, every Floquet multiplier; also driven at the carrier, where the set runs backwards and
the symmetry steps the other way, S^-1) and in phase (28/26/80: the symmetric subspace)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from gearmj.lumped.kernel import kernel_system
from gearmj.lumped.orbit import periodic_orbit, steady_state
from gearmj.lumped import symmetry as symmetry_module
from gearmj.lumped.magnus import _exponentials, magnus_map
from gearmj.lumped.orbit import state_basis
from gearmj.lumped.symmetry import _columns, cyclic_orbit, cyclic_symmetry
from gearmj.model.loader import load_train
from gearmj.system import compile_system, reduction

from conftest import MODELS

SEQUENTIAL = ["planetary.stage.sun.teeth=29", "planetary.stage.planet.teeth=25", "planetary.stage.ring.teeth=79",
              "stiffness.positions=64"]
#: the same set driven at the carrier (sun out): it runs backwards, x(t + T/N) = S^-j x(t)
BACKWARDS = SEQUENTIAL + ['drive.shaft="output"', 'load.output.shaft="input"', 'drive.speed="800 rpm"']


@pytest.mark.parametrize("overrides, step", [(SEQUENTIAL, 1), (BACKWARDS, 3), (["stiffness.positions=64"], 0)])
def test_cyclic_shooting_reproduces_the_full_period(overrides, step):
    system = compile_system(load_train(MODELS / "planetary_set.toml", overrides))
    symmetry = cyclic_symmetry(system)
    assert symmetry.step == step
    symmetric = cyclic_orbit(system, 512, symmetry, preconditioned=False)
    full = periodic_orbit(kernel_system(system), reduction(system), 512, system.period.period)
    scale = np.abs(full.trajectory.q).max()
    assert np.abs(symmetric.trajectory.q - full.trajectory.q).max() < 1e-10 * scale
    rate = np.abs(full.trajectory.q_rate).max()
    assert np.abs(symmetric.trajectory.q_rate - full.trajectory.q_rate).max() < 1e-10 * rate
    largest = np.abs(full.multipliers).max()
    if step:  # sequential: (S^-j Phi(T/N))^N has every multiplier of Phi(T)
        np.testing.assert_allclose(np.sort(np.abs(symmetric.multipliers)), np.sort(np.abs(full.multipliers)),
                                   rtol=1e-8, atol=1e-12)
    else:     # in phase: the symmetric subspace's multipliers are among the full ones
        assert np.abs(symmetric.multipliers).max() <= largest * (1 + 1e-9)


@pytest.mark.parametrize("overrides", [SEQUENTIAL, BACKWARDS, ["stiffness.positions=64"]])
def test_preconditioned_shooting_lands_on_the_kernel_orbit(overrides, monkeypatch):
    """Consistency (a second route to the same fixed point): GMRES on kernel runs (corrections not allowed) lands on
    the orbit of the kernel's RK4 steps that the exact homogeneous columns give, to 1e-8 (measured 5e-13, 2e-11 in
    q'); the Magnus start with its chord correction carried by the Magnus pieces within 1e-7 in q and 2e-6 in q'
    (measured 1.1e-8, 5e-7: 250x below this step's own RK4 error, 2.9e-6 and 1.2e-4 against 1024 steps). The
    multipliers are the Magnus map's, all of them (in phase as well), within 1e-4 of RK4's over the full period. A
    GMRES that cannot converge (no iterations allowed) falls back to the exact columns."""
    system = compile_system(load_train(MODELS / "planetary_set.toml", overrides))
    exact = cyclic_orbit(system, 512, preconditioned=False)
    full = periodic_orbit(kernel_system(system), reduction(system), 512, system.period.period)

    def check(orbit, tolerance, rate_tolerance):
        assert np.abs(orbit.trajectory.q - exact.trajectory.q).max() < tolerance * np.abs(exact.trajectory.q).max()
        rate = np.abs(exact.trajectory.q_rate).max()
        assert np.abs(orbit.trajectory.q_rate - exact.trajectory.q_rate).max() < rate_tolerance * rate
        # complete in phase too (the Magnus map over T is the whole set's): against the full period's
        np.testing.assert_allclose(np.sort(np.abs(orbit.multipliers)), np.sort(np.abs(full.multipliers)), atol=1e-4)

    check(cyclic_orbit(system, 512), 1e-7, 2e-6)
    monkeypatch.setattr(symmetry_module, "CORRECTION_LIMIT", 0.0)
    check(cyclic_orbit(system, 512), 1e-8, 1e-8)
    monkeypatch.setattr(symmetry_module, "KRYLOV_ITERATIONS", 0)
    fallback = cyclic_orbit(system, 512)
    assert np.abs(fallback.trajectory.q - exact.trajectory.q).max() < 1e-12 * np.abs(exact.trajectory.q).max()


@pytest.mark.parametrize("order, pieces", [(4, (16, 32, 64)), (6, (16, 32))])
def test_magnus_map_converges_at_its_order(order, pieces):
    """Numerics against theory: with the pieces on the table cells (coefficients linear in time inside a piece)
    the Magnus map's error falls as h^order when the pieces are halved -- measured against the kernel's RK4
    columns at a quarter of the step (their own error ~1e-9 here), error ratios 2^order +- 40 % (measured: fourth
    order 17.7 and 16.2, sixth order 72.8; the sixth order reaches the single-precision floor, 6e-6 of |Phi|, at 32
    pieces, so only one ratio is taken)."""
    system = compile_system(load_train(MODELS / "planetary_set.toml", SEQUENTIAL))
    basis = reduction(system)
    length = system.period.period / 4
    kernel = kernel_system(system)
    expand, project = state_basis(basis)
    steps = 64 * 16
    reference = project @ _columns(kernel, expand, steps, length / steps)[:, :-1]
    errors = [np.abs(magnus_map(system, basis, 0.0, length, count, order).jacobian - reference).max()
              for count in pieces]
    ratios = [a / b for a, b in zip(errors, errors[1:])]
    assert all(2**order * 0.6 < r < 2**order * 1.4 for r in ratios), (errors, ratios)


def test_stacked_exponentials_match_expm():
    """Numerics against a second method: the single-precision exponentials agree with scipy's expm to 3e-5 (1e-12
    in double precision)."""
    rng = np.random.default_rng(5)
    stack = rng.standard_normal((3, 12, 12)) * np.array([0.1, 1.0, 3.0])[:, None, None]
    for dtype, tolerance in ((np.float64, 1e-12), (np.float32, 3e-5)):  # one scaling for the stack: 7 squarings here
        for a, b in zip(_exponentials(stack.astype(dtype)), stack):
            exact = scipy.linalg.expm(b)
            assert np.abs(a - exact).max() < tolerance * np.abs(exact).max()


@pytest.mark.slow
def test_whole_period_magnus_shooting_lands_on_the_kernel_orbit():
    """Consistency (a second route to the same fixed point): a planetary train without cyclic symmetry (the bundled
    two-stage train, a spur pair behind the set) shot over the whole period by the engine's Magnus start and
    correction (N = 1) lands on the kernel's orbit from the exact homogeneous columns to 1e-8 in q and q' (measured
    2e-10), and the double-precision map gives every Floquet multiplier within 1e-6 of the columns' (measured 3.2e-7,
    on strongly damped modes, |mu| <= 0.02) and the spectral radius within 1e-7 (measured 4e-9)."""
    train = load_train(MODELS / "planetary_two_stage.toml")
    system = compile_system(train)
    assert cyclic_symmetry(system) is None
    steps = 2048
    basis = reduction(system)
    engine = steady_state(system, steps, basis=basis)
    exact = periodic_orbit(kernel_system(system), basis, steps, system.period.period)
    for a, b in ((engine.trajectory.q, exact.trajectory.q), (engine.trajectory.q_rate, exact.trajectory.q_rate)):
        assert np.abs(a - b).max() < 1e-8 * np.abs(b).max()
    np.testing.assert_allclose(np.sort(np.abs(engine.multipliers)), np.sort(np.abs(exact.multipliers)), atol=1e-6)
    assert abs(engine.max_multiplier - exact.max_multiplier) < 1e-7 * exact.max_multiplier


def test_speed_sweep_shares_the_reduction_of_a_set():
    """Consistency: a speed sweep of the sequentially phased set computes the reduction once and hands it to every
    speed's shooting (its rigid rotation scales with the speed; the kernel's hold depends on its direction only); the
    harmonics and spectral radii equal those of separate runs at each speed to 1e-12."""
    from gearmj.lumped.run import run_lumped
    from gearmj.lumped.sweep import model_at, sweep

    train = load_train(MODELS / "planetary_set.toml", SEQUENTIAL)
    speeds = train.drive.speed * np.array([0.6, 1.3])
    swept = sweep(train, "speed", speeds)
    for k, speed in enumerate(speeds):
        single = run_lumped(model_at(train, "speed", speed), order_spectrum=False)
        assert abs(single.max_floquet_multiplier - swept.max_floquet_multiplier[k]) < 1e-12
        for mesh, spectra in single.mesh_complex_harmonics().items():
            for name, harmonic in spectra.items():
                table = swept.complex_harmonics[mesh][name][k]
                assert np.abs(table - harmonic).max() <= 1e-12 * max(np.abs(harmonic).max(), 1e-300)
