"""Harmonic balance with its Fourier terms chosen for a tolerance, and the choice between HBM and shooting.

Independent references: converged shooting (RK4 over one period at 8x the sample count, a second method
for the same interpolated system), the exact frequency response of a time-invariant system, Mathieu's
transition curves (Abramowitz & Stegun 20.2.25, as in test_floquet_mathieu.py) and Floquet multipliers of
the RK4 monodromy. Consistency checks, labelled as such: the structured (low-rank) solver against the
dense Hill matrix, the CLI passing ``--method auto`` through.
"""

from __future__ import annotations

import json
from functools import lru_cache

import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import model_path
from gearmj.cli import main
from gearmj.hbm import BalanceOptions, CoefficientSpectra, balance, harmonic_sweep, instability_signs, solve
from gearmj.hbm.adaptive import AdaptiveBalance
from gearmj.hbm.choice import choose_sweep_method
from gearmj.lumped import PeriodicSystem
from gearmj.lumped.shooting import periodic_steady_state
from gearmj.lumped.sweep import system_builder
from gearmj.model import load_model
from test_floquet_mathieu import EPS, mathieu, ratio_at

ORDERS = 5
TOLERANCE = 1e-4


@lru_cache(maxsize=None)
def example_ii_b(dof: int = 6):
    """He Example II-B with Coulomb mu = 0.04 (He Ch. 4): the speed sweep's system builder."""
    model = load_model(model_path("nasa_spur_tip_relief"), ["friction.model=coulomb", "friction.mu=0.04"])
    return model, system_builder(model, "speed", dof)


def at_rpm(rpm: float, dof: int = 6) -> PeriodicSystem:
    return example_ii_b(dof)[1](rpm * np.pi / 30)


@lru_cache(maxsize=None)
def shooting_coefficients(rpm: float) -> dict[str, np.ndarray]:
    """Complex Y_1..Y_5 of every output from shooting with 8 RK4 steps per sample (converged to ~1e-8)."""
    system = at_rpm(rpm)
    steady = periodic_steady_state(system, 8 * system.samples)
    q, rate = steady.trajectory.q[:-1], steady.trajectory.q_rate[:-1]
    return {name: np.fft.fft(q @ a + rate @ b)[1:ORDERS + 1] / len(q) for name, (a, b) in system.outputs.items()}


def true_error(coefficients: dict[str, np.ndarray], reference: dict[str, np.ndarray], floor: float = 0.02) -> float:
    """Largest relative error of orders 1..5 over the outputs, amplitudes below 2 % of the largest at 2 %."""
    worst = 0.0
    for name, exact in reference.items():
        scale = np.maximum(np.abs(exact), floor * np.abs(exact).max())
        worst = max(worst, float(np.max(np.abs(coefficients[name][:ORDERS] - exact) / scale)))
    return worst


@pytest.mark.parametrize("rpm", [500.0, 2000.0, 8000.0])
def test_adaptive_balance_meets_its_tolerance_against_shooting(rpm):
    """At 500 rpm the 6 kHz bearing mode sits near order 26, at 8000 rpm below order 2: N adapts (10..114)."""
    result = balance(at_rpm(rpm), ORDERS)
    error = true_error(result.coefficients, shooting_coefficients(rpm))
    assert result.converged and result.error_estimate <= TOLERANCE
    assert error <= result.error_estimate, (result.terms, error)
    assert result.terms == (114 if rpm == 500.0 else 40 if rpm == 2000.0 else 16)   # ladder 10, 16, 20, 30, 40 ...


@pytest.mark.parametrize("terms", [10, 20, 40, 80])
def test_error_estimate_bounds_the_true_error_and_flags_too_few_terms(terms):
    """Fixed N at 500 rpm: the N/2-vs-N change bounds the error of Y(N); N = 10, 20 are flagged (> 1e-4), and
    rightly, their true error is above the tolerance too. An estimate from N and N + 1 would fail the bound."""
    result = balance(at_rpm(500.0), ORDERS, BalanceOptions(terms=terms))
    error = true_error(result.coefficients, shooting_coefficients(500.0))
    assert error <= result.error_estimate
    assert result.error_estimate < 30 * error                      # and it is no blanket over-estimate
    if terms <= 20:
        assert not result.converged and error > TOLERANCE


def test_time_invariant_system_gives_the_exact_frequency_response():
    """Constant coefficients forced at orders 1 and 3: the transfer function, with no truncation error.

    The PeriodicSystem forcing is the piecewise-linear interpolant of its samples, whose order-k coefficient
    is the sampled one times sinc^2(k / P) (the hat function's spectrum). The mean system's receptance is a
    sum over its complex modes: the entries driven through the coupling spring carry its rounding, 1e-10.
    """
    points, period = 64, 1e-3
    w = 2 * np.pi / period
    mass = np.diag([2.0, 1.0])
    stiff = np.array([[3e5, -1e5], [-1e5, 1e5]])
    damp = 2e-4 * stiff + np.diag([5.0, 0.0])
    t = np.arange(points) * period / points
    force = np.outer(np.cos(w * t), [10.0, 0.0]) + np.outer(np.sin(3 * w * t), [0.0, 4.0])
    outputs = {"b_m": (np.array([0.0, 1.0]), np.zeros(2)), "rate_a": (np.zeros(2), np.array([1.0, 0.0]))}
    system = PeriodicSystem(mass, np.repeat(damp[None], points, 0), np.repeat(stiff[None], points, 0), force,
                            period, ("a", "b"), outputs)
    result = balance(system, ORDERS)
    for order, load in ((1, [10.0, 0.0]), (3, [0.0, -4j])):     # sin = Im: the complex amplitude of sin is -i
        load = np.array(load) * np.sinc(order / points) ** 2
        q = np.linalg.solve(stiff - (order * w) ** 2 * mass + 1j * order * w * damp, load)
        assert result.amplitudes()["b_m"][order - 1] == pytest.approx(abs(q[1]), rel=1e-9, abs=0)
        assert result.amplitudes()["rate_a"][order - 1] == pytest.approx(order * w * abs(q[0]), rel=1e-9, abs=0)
    assert result.amplitudes()["b_m"][[1, 3, 4]] == pytest.approx(np.zeros(3), abs=1e-12 * abs(q[1]))
    assert result.error_estimate < 1e-12 and result.terms == 10 and not result.warnings


def test_hill_determinant_signs_change_on_mathieus_transition_curves():
    """First tongue (multiplier -1) from the sub-harmonic sign, second (+1) from the T-periodic sign."""
    def sign(ratio, which):
        return instability_signs(mathieu(ratio), 24)[which]

    first = sorted(ratio_at(f, 0.25) for f in (lambda e: 0.25 - e / 2 - e**2 / 8 + e**3 / 32,
                                               lambda e: 0.25 + e / 2 - e**2 / 8 - e**3 / 32))
    found = [brentq(lambda r: sign(r, 1), a, b, xtol=1e-10) for a, b in ((1.7, 1.99), (2.01, 2.4))]
    assert found == pytest.approx(first, rel=2e-4)
    second = sorted(ratio_at(f, 1.0) for f in (lambda e: 1 - e**2 / 12, lambda e: 1 + 5 * e**2 / 12))
    middle = 0.5 * sum(second)
    assert sign(middle, 0) < 0 < sign(second[0] - 0.01, 0) and sign(second[1] + 0.01, 0) > 0
    found = [brentq(lambda r: sign(r, 0), a, b, xtol=1e-10) for a, b in ((second[0] - 0.01, middle),
                                                                          (middle, second[1] + 0.01))]
    assert found == pytest.approx(second, rel=2e-4)
    assert EPS == 0.2


@pytest.mark.parametrize("rpm, multiplier_sign", [(6000.0, 0), (9500.0, -1), (14000.0, 1)])
def test_instability_warnings_agree_with_floquet_multipliers(rpm, multiplier_sign):
    """Example I SDOF, rectangular stiffness, 1 % mesh damping: stable, a multiplier < -1, a multiplier > +1."""
    model = load_model(model_path("nasa_art_spur"), ['stiffness.method="rectangular"', "damping.mesh_ratio=0.01"])
    system = system_builder(model, "speed", 1)(rpm * np.pi / 30)
    multipliers = periodic_steady_state(system, 4 * system.samples).multipliers
    unstable = multipliers[np.abs(multipliers) > 1.0]
    messages = [m for m in balance(system, 3, BalanceOptions(tolerance=1e-2)).warnings if "instability" in m]
    if multiplier_sign == 0:
        assert unstable.size == 0 and not messages
    else:
        assert np.all(np.sign(unstable.real) == multiplier_sign) and len(messages) == 1
        assert ("below -1" if multiplier_sign < 0 else "exceeds +1") in messages[0]


def test_tooth_separation_is_reported_where_shooting_reports_it():
    """Example I SDOF, rectangular stiffness, mu = 0.1 (the sweep test of test_lumped_sweep.py): 700 rpm
    separates (shooting: -363 N), 1500 rpm too (-406 N), Example II-B at 3000 rpm does not."""
    model = load_model(model_path("nasa_art_spur"), ['stiffness.method="rectangular"', "friction.mu=0.1"])
    build = system_builder(model, "speed", 1)
    sweep = harmonic_sweep(build, np.array([700.0, 1500.0]) * np.pi / 30, 3)
    lowest = [float(m.split("reaches ")[1].split(" N")[0]) for m in sweep.warnings if "separation" in m]
    assert lowest == pytest.approx([-363.3, -405.7], rel=0.2)   # P = 256 nodes here, 1024 RK4 steps there
    assert not balance(at_rpm(3000.0), ORDERS).warnings


def test_structured_solver_equals_the_dense_hill_matrix():
    """Consistency check: the Woodbury reduction to the mesh coordinate changes nothing (He 4.15, 6 DOF)."""
    system = at_rpm(3000.0)
    dense = CoefficientSpectra.of(system.mass, system.damping, system.stiffness, system.force).balance(
        system.period, 20).coefficients
    structured = solve(system, 20).coefficients
    assert np.abs(structured - dense).max() < 1e-12 * np.abs(dense).max()


@pytest.mark.parametrize(("model_name", "overrides", "rpm", "dof", "method"), [
    ("nasa_spur_tip_relief", ["solver.steps_per_cycle=2048"], np.linspace(8000, 16000, 50), 6, "hbm"),  # 1.8x
    ("nasa_spur_tip_relief", [], np.linspace(4000, 16000, 7), 6, "shooting"),                          # 2.0x
    ("nasa_art_spur", [], np.linspace(500, 12000, 200), 6, "shooting"),                                # 3.8x
    ("nasa_art_spur", ['stiffness.method="rectangular"'], np.linspace(100, 400, 4), 1, "shooting"),    # no N
])
def test_auto_choice_matches_the_faster_method_measured(model_name, overrides, rpm, dof, method):
    """The cost model's choice (by prediction; no time is measured here) on cases of the table in
    docs/benchmarks-hbm.md, where the library sweeps were timed: Example II-B (mu 0.04) at high speed with 2048
    steps per cycle (HBM 1.8x faster), at the model's 512 steps (shooting 2.0x), Example I 6-DOF over 500-12000
    rpm (shooting 3.8x) and the slow SDOF sweep (HBM needs more than its 256 terms)."""
    model = load_model(model_path(model_name), ["friction.model=coulomb", "friction.mu=0.04"] * (
        model_name == "nasa_spur_tip_relief") + overrides)
    choice = choose_sweep_method(model, "speed", rpm * np.pi / 30, 3 if dof == 1 else ORDERS, dof)
    assert choice.method == method, choice.reason
    assert (choice.hbm_seconds < choice.shooting_seconds) == (method == "hbm")
    if not np.isfinite(choice.hbm_seconds):
        assert "harmonic balance would need more than" in choice.reason and "shooting with" in choice.reason


def test_auto_choice_predicts_the_terms_the_sweep_takes():
    """Consistency: the terms the choice predicts at its sampled values are within one rung of those the adaptive
    sweep takes there."""
    model, build = example_ii_b()
    fast = np.linspace(4000, 16000, 7) * np.pi / 30
    choice = choose_sweep_method(model, "speed", fast, ORDERS, 6)
    rungs = AdaptiveBalance(build(fast[0]), ORDERS).rungs
    actual = harmonic_sweep(build, fast[[0, 3, 6]], ORDERS).terms          # the values the choice sampled
    assert all(abs(rungs.index(p) - rungs.index(a)) <= 1 for p, a in zip(np.array(choice.terms)[[0, 2, 4]], actual))


def test_sweep_command_defaults_to_auto_and_reports_the_choice(capsys):
    """Consistency check of the CLI plumbing: --method auto is the default and its choice is in the JSON."""
    assert main(["sweep", str(model_path("nasa_spur_tip_relief")), "--speed", "8000:12000:3 rpm", "--harmonics",
                 "3", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    reason = payload["method_reason"]
    assert reason.startswith(f"{payload['method']}: ") and "harmonic balance" in reason and "shooting with" in reason
    assert np.array(payload["harmonics"]["dte_m"]).shape == (3, 3)


def test_balances_split_into_more_chunks_than_systems_solve_every_system(monkeypatch):
    """A batch whose one system already exceeds the memory chunk (a large train: a helical planetary set at dof 12)
    is split into at most one chunk per system; before, ``np.array_split`` into more chunks than systems handed the
    solver empty chunks (ValueError). Consistency: the chunked balances equal the unchunked ones to round-off."""
    import gearmj.hbm.adaptive as adaptive

    systems = [at_rpm(2000.0), at_rpm(2100.0)]
    solver = AdaptiveBalance(systems[0], ORDERS)
    whole = solver.balances(systems)
    monkeypatch.setattr(adaptive, "CHUNK_ENTRIES", 1)
    chunked = solver.balances(systems)
    for a, b in zip(whole, chunked):
        assert a.terms == b.terms
        for name, values in a.coefficients.items():
            np.testing.assert_allclose(b.coefficients[name], values, rtol=1e-12, atol=1e-12 * np.abs(values).max())
