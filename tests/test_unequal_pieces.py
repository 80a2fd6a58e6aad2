"""The Magnus map on unequal pieces (gearmj.lumped.unequal_pieces) and what a speed sweep reuses across its speeds
(the lifted mesh laws of the map, the kernel's packing)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

from gearmj.lumped import magnus, unequal_pieces
from gearmj.lumped.kernel import kernel_system, propagate
from gearmj.lumped.magnus import Coefficients, coefficient_columns
from gearmj.lumped.orbit import state_basis, steady_state
from gearmj.lumped.symmetry import _columns, cyclic_orbit
from gearmj.lumped.sweep import train_builder
from gearmj.lumped.unequal_pieces import grouped_map, piece_groups
from gearmj.model.loader import load_train
from gearmj.system import reduction
from gearmj.system.compiled import pack_meshes

from conftest import MODELS

SEQUENTIAL = ["planetary.stage.sun.teeth=29", "planetary.stage.planet.teeth=25", "planetary.stage.ring.teeth=79"]


def _coefficients(times: np.ndarray, rng=None) -> Coefficients:
    """A small augmented system (r = 2, two 'meshes') with A(t) = base + sum_m k_m(t) rows_m on the q block and
    c_m(t) rows_m on the q' block, b(t) = base's column + f(t), the columns sampled at ``times`` from smooth
    functions (or, with ``rng``, random piece ends: kinks everywhere); linear in between."""
    r = 2
    base = np.zeros((2 * r + 1, 2 * r + 1))
    base[:r, r:2 * r] = np.eye(r)
    base[r:2 * r, :r] = -np.array([[4.0, -1.0], [-1.0, 3.0]])
    base[r:2 * r, r:2 * r] = -0.05 * np.eye(r)
    base[r:2 * r, -1] = [0.3, -0.2]
    rows = np.array([[1.0, -0.5], [0.3, 0.8]])
    if rng is not None:
        return Coefficients(base, rows, 0.3 * np.cumsum(rng.standard_normal((3, 2, len(times), r)), axis=2))
    phases = np.arange(12).reshape(3, 2, 1, 2)
    return Coefficients(base, rows, 0.8 * np.sin(3.0 * times[None, None, :, None] + phases))


def _flow(coefficients: Coefficients, length: float, substeps: int = 16) -> np.ndarray:
    """The augmented flow over ``length`` of the coefficients linear between their samples: Gauss fourth-order steps
    of 1 / ``substeps`` of a piece inside every piece, in double precision."""
    columns = coefficients.columns
    pieces = columns.shape[2] - 1
    h = length / pieces / substeps
    flow = np.eye(coefficients.base.shape[0])
    weights = np.linspace(0.0, 1.0, substeps + 1)[None, None, :, None]
    for j in range(pieces):
        ends = coefficients.assemble(columns[:, :, j:j + 1] * (1 - weights) + columns[:, :, j + 1:j + 2] * weights)
        for a0, a1 in zip(ends[:-1], ends[1:]):
            mean, change = h * (a0 + a1) / 2, h * (a1 - a0)
            flow = scipy.linalg.expm(mean + (change @ mean - mean @ change) / 12) @ flow
    return flow


def _error(joined, flow: np.ndarray) -> float:
    return float(np.abs(joined.jacobian - flow[:-1, :-1]).max() + np.abs(joined.particular - flow[:-1, -1]).max())


def test_joined_pieces_converge_at_fourth_order(monkeypatch):
    """Numerics against theory: a group of 8 pieces takes one fourth-order step from the exact moments of the
    piecewise-linear coefficients. Sampled from smooth coefficients, their kinks shrink with the group, so halving
    the group must cut its error against the flow of the same piecewise-linear coefficients as H^5 (local error):
    ratios 32 +- 40 % (measured 34.1, 34.0). (With kinks of fixed size -- random piece ends -- the moments leave an
    O(H^2) error instead: ratio 4; the engine joins only pieces whose coefficients change by <= 2 % of the largest
    change, where that term is small.)"""
    monkeypatch.setattr(unequal_pieces, "SMOOTH", 1.0)  # join every piece
    errors = []
    for length in (0.4, 0.2, 0.1):
        coefficients = _coefficients(np.linspace(0.0, length, 9))
        joined = grouped_map(coefficients, length, 8, np.float64)
        errors.append(_error(joined, _flow(coefficients, length)))
    ratios = [a / b for a, b in zip(errors, errors[1:])]
    assert all(32 * 0.6 < ratio < 32 * 1.4 for ratio in ratios), (errors, ratios)


def test_joined_pieces_of_linear_coefficients_are_one_gauss_step(monkeypatch):
    """Numerics against the closed form: coefficients linear across a group of 4 pieces give the group's moments of
    a linear A, so the joined map is the two-Gauss-point step over the whole group: to 1e-9, the Taylor truncation of
    the exponentials (measured 1.3e-10; exp(Omega / 4)^4 against scipy's expm(Omega))."""
    monkeypatch.setattr(unequal_pieces, "SMOOTH", 1.0)
    line = _coefficients(np.array([0.0, 1.0]), np.random.default_rng(2))
    weights = np.linspace(0.0, 1.0, 5)[None, None, :, None]
    coefficients = Coefficients(line.base, line.rows, line.columns[:, :, :1] * (1 - weights)
                                + line.columns[:, :, 1:] * weights)
    length = 0.5
    joined = grouped_map(coefficients, length, 4, np.float64)
    a0, a1 = line.assemble()
    mean, change = length * (a0 + a1) / 2, length * (a1 - a0)
    assert _error(joined, scipy.linalg.expm(mean + (change @ mean - mean @ change) / 12)) < 1e-9


def test_one_joined_piece_equals_the_gauss_step():
    """Numerics against the closed form: groups of one piece are the two-Gauss-point Magnus steps
    exp(h (A_0 + A_1) / 2 + h^2 [A_1 - A_0, A_0] / 12) of gearmj.lumped.magnus, to 1e-9 (the exponentials' Taylor
    truncation; measured 1.7e-11)."""
    coefficients = _coefficients(np.linspace(0.0, 0.3, 4), np.random.default_rng(4))
    single = grouped_map(coefficients, 0.3, 1, np.float64)
    assert _error(single, _flow(coefficients, 0.3, 1)) < 1e-9


def test_piece_groups_join_only_smooth_aligned_runs():
    """The grouping rule: aligned power-of-two runs of smooth pieces up to the longest, every other piece alone."""
    change = np.array([0.01, 0.01, 0.01, 0.01, 1.0, 0.01, 0.01, 0.5, 0.01, 0.01])
    assert piece_groups(change, 4) == [(0, 4), (4, 1), (5, 1), (6, 1), (7, 1), (8, 2)]
    assert piece_groups(change, 1) == [(j, 1) for j in range(10)]


@pytest.mark.slow
def test_unequal_pieces_land_on_the_kernel_orbit_of_the_bench_set(monkeypatch):
    """Consistency (a second route to the same fixed point) on the bench's set (256 positions, 1024 steps, 4326 rpm,
    where the joined pieces leave the largest start error of the bench's speeds): the map joins 64 pieces into at
    most 32 (measured 23), is within 1e-3 of the kernel's homogeneous columns (measured 2.7e-4), and the engine
    lands on the exact-columns orbit within 1e-7 in q and 2e-6 in q' (measured 1.4e-8, 7.2e-7; RK4's own error
    here is 3e-7 of the spectra), its multipliers within 1e-4 of the columns' (measured 3.3e-5)."""
    groups = []
    joined_by = unequal_pieces.piece_groups
    monkeypatch.setattr(unequal_pieces, "piece_groups", lambda change, longest: groups.append(
        joined_by(change, longest)) or groups[-1])
    train = load_train(MODELS / "planetary_set.toml", SEQUENTIAL)
    system = train_builder(train, "speed")(4326 * math.pi / 30)
    basis = reduction(system)
    exact = cyclic_orbit(system, 1024, preconditioned=False)
    engine = steady_state(system, 1024, basis=basis)
    for a, b, tolerance in ((engine.trajectory.q, exact.trajectory.q, 1e-7),
                            (engine.trajectory.q_rate, exact.trajectory.q_rate, 2e-6)):
        assert np.abs(a - b).max() < tolerance * np.abs(b).max()
    np.testing.assert_allclose(np.sort(np.abs(engine.multipliers)), np.sort(np.abs(exact.multipliers)), atol=1e-4)
    length = system.period.period / 4
    pieces, _ = magnus.magnus_pieces(system, length, system.period.period / 1024)
    joined = unequal_pieces.interval_map(system, basis, length, system.period.period / 1024)
    kernel = kernel_system(system, basis=basis)
    expand, project = state_basis(basis)
    reference = project @ _columns(kernel, expand, 256, system.period.period / 1024)[:, :-1]
    assert len(joined.pieces) == pieces == 64 and len(groups[-1]) <= 32
    assert np.abs(joined.jacobian - reference).max() < 1e-3 * np.abs(reference).max()


def test_a_sweeps_reused_packing_and_lifted_laws_equal_fresh_ones():
    """Consistency: at a second speed the kernel's reused packing (roll speeds replaced) integrates bit for bit as a
    fresh one, and the Magnus coefficients from the kept lifted laws equal fresh ones to 1e-12 (the error slope's
    speed part split off)."""
    train = load_train(MODELS / "planetary_set.toml", SEQUENTIAL + ["stiffness.positions=64"])
    build = train_builder(train, "speed")
    first, second = build(900 * math.pi / 30), build(2100 * math.pi / 30)
    basis = reduction(first)
    kernel_system(first, basis=basis)
    reused = kernel_system(second, basis=basis)
    fresh = pack_meshes(second)
    assert reused.meshes.tables is not fresh.tables
    np.testing.assert_array_equal(reused.meshes.floats, fresh.floats)
    z0 = np.random.default_rng(1).standard_normal((2, 2 * second.size)) * 1e-6
    h = second.period.period / 256
    reference = propagate(dataclasses.replace(reused, meshes=fresh), z0, np.ones(2), 64, h)
    np.testing.assert_array_equal(propagate(reused, z0, np.ones(2), 64, h), reference)
    times = np.linspace(0.0, second.period.period / 4, 33)
    coefficient_columns(first, basis, times)
    kept = coefficient_columns(second, basis, times).assemble()
    magnus._LIFTED.clear()
    new = coefficient_columns(second, basis, times).assemble()
    assert np.abs(kept - new).max() <= 1e-12 * np.abs(new).max()
