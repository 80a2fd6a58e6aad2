"""The compiled passes of the Magnus map (gearmj.lumped.piece_moments): the groups' moments and the carry."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from gearmj.lumped.magnus import Coefficients, MagnusMap
from gearmj.lumped.piece_moments import group_moments

from test_unequal_pieces import _coefficients


def test_group_moments_equal_the_integrals_of_the_dense_coefficients():
    """Consistency check (the compiled rank-one assembly against dense matrices): for coefficients linear between
    the piece ends, a_1 = int A dt is the trapezoid sum and int (t - t_mid) A dt = sum over the pieces of
    (t_j - t_mid) h (A_j + A_j+1) / 2 + h^2 (A_j / 2 + (A_j+1 - A_j) / 3), from Coefficients.assemble at the ends;
    the compiled moments a_1 / n and the acceleration rows of a_2 = (12 / H) int (t - t_mid) A dt, balanced
    by D, agree with these to 1e-12 in double precision; a_2's other rows are zero (the dense ones to 1e-12)."""
    rng = np.random.default_rng(3)
    coefficients = _coefficients(np.linspace(0.0, 0.4, 9), rng)
    h, r = 0.05, coefficients.rows.shape[1]
    starts, counts = np.array([0, 4, 5, 6]), np.array([4, 1, 1, 2])
    scale = 2.0 ** rng.integers(-6, 6, 2 * r + 1).astype(float)
    first = np.empty((4, 2 * r + 1, 2 * r + 1))
    second = np.empty((4, r, 2 * r + 1))
    group_moments(coefficients.columns, starts, counts, coefficients.base, coefficients.rows, scale, h, first, second)
    ends = coefficients.assemble()
    balance = scale[None, :] / scale[:, None]
    for g, (s, n) in enumerate(zip(starts, counts)):
        middle = (s + n / 2) * h
        mean = sum(h * (ends[j] + ends[j + 1]) / 2 for j in range(s, s + n))
        moment = sum((j * h - middle) * h * (ends[j] + ends[j + 1]) / 2
                     + h * h * (ends[j] / 2 + (ends[j + 1] - ends[j]) / 3) for j in range(s, s + n))
        slope = 12.0 / (n * h) * moment
        assert max(np.abs(slope[:r]).max(), np.abs(slope[2 * r:]).max()) <= 1e-12 * np.abs(slope).max()
        for compiled, dense in ((first[g], mean / n * balance), (second[g], (slope * balance)[r:2 * r])):
            np.testing.assert_allclose(compiled, dense, rtol=0, atol=1e-12 * np.abs(dense).max())


def _carry_error(pieces: int, per_piece: int = 4) -> float:
    """The largest error of MagnusMap.homogeneous over [0, 1] of w' = A w with constant coefficients (exact piece
    maps exp(A h)) against exp(A t) w_0 at every sub-step."""
    coefficients = _coefficients(np.zeros(pieces + 1))
    coefficients = Coefficients(coefficients.base, coefficients.rows, np.zeros_like(coefficients.columns))
    a = coefficients.base
    h = 1.0 / pieces
    step = scipy.linalg.expm(a * h)
    carry = MagnusMap(np.eye(4), np.zeros(4), np.repeat(step[None], pieces, axis=0), coefficients, np.ones(5), 1.0)
    start = np.array([1.0, -0.5, 0.3, 0.2])
    states = carry.homogeneous(start, per_piece)
    times = np.arange(pieces * per_piece + 1) / (pieces * per_piece)
    exact = np.array([scipy.linalg.expm(a[:4, :4] * t) @ start for t in times])
    return float(np.abs(states - exact).max())


def test_carry_between_piece_ends_is_fourth_order():
    """Numerics against theory: between the piece ends the carry interpolates by cubic Hermite with the slopes
    w' = A w, whose error is O(h^4) (h^4 / 384 |w''''|): halving the pieces must cut it 16-fold (16 +- 25 %; the ends
    themselves are exact here, the piece maps being exp(A h))."""
    errors = [_carry_error(pieces) for pieces in (8, 16, 32)]
    ratios = [a / b for a, b in zip(errors, errors[1:])]
    assert all(16 * 0.75 < ratio < 16 * 1.25 for ratio in ratios), (errors, ratios)
