"""The Magnus map of an interval on unequal pieces: long through the stretches where the coefficients barely change,
short through the transitions (the tooth pairs coming in and out of contact).

Over the 64 table cells of a quarter mesh period of the sequentially phased four-planet set, the coefficient change is
carried by 6 cells (1.0, 0.99, 0.85, 0.60, 0.25 and 0.09 of the largest, summed over the meshes' columns); the other
58 change by about 1 % each. Where consecutive equal pieces all change by at most :data:`SMOOTH` of the largest,
:func:`piece_groups` joins them, in aligned groups of 2, 4, ... pieces spanning up to h omega_max =
:data:`MERGE_REACH`, and :func:`grouped_map` takes the fourth-order Magnus step of each group from the exact moments
of the piecewise-linear coefficients over it -- about 26 exponentials instead of 64 at 1024 steps per period, 85
instead of 128 sixth-order ones at 4096.
"""

from __future__ import annotations

import math

import numpy as np

from gearmj.lumped.magnus import (SIXTH_ORDER_REACH, Coefficients, MagnusMap, _balance, _exponentials, _map, _product,
                                  coefficient_columns, magnus_pieces)
from gearmj.lumped.piece_moments import group_moments, piece_change
from gearmj.system import Reduction, TrainSystem

#: largest h omega_max of a joined group (omega_max the spectral radius of A(0))
MERGE_REACH = 2.5
#: a piece is joined only if its coefficient change is at most this fraction of the largest over the interval
SMOOTH = 0.02


def _longest(pieces: float) -> int:
    """The largest power of two <= ``pieces`` (at least 1)."""
    return 2 ** int(math.floor(math.log2(pieces))) if pieces >= 2 else 1


def interval_map(system: TrainSystem, basis: Reduction, length: float, step: float, precision=np.float32
                 ) -> MagnusMap:
    """The map of w over [0, ``length``] for the caller's RK4 ``step`` on the equal pieces of :func:`magnus_pieces`.
    In single precision (the preconditioner of a sequentially phased set) the pieces are joined by
    :func:`grouped_map`. In double precision (the multipliers of a set in phase or without symmetry) they stay equal:
    fourth-order, or where they pair up inside the table cells and a pair spans h omega_max <=
    :data:`SIXTH_ORDER_REACH` (low speeds: a cell spans many steps), sixth-order pieces on the pairs -- half the
    exponentials at the same accuracy. omega_max is the spectral radius of A(0). ``precision``: the floating type of
    the exponentials and products (:func:`gearmj.lumped.magnus._map`)."""
    pieces, cells = magnus_pieces(system, length, step)
    h = length / pieces
    coefficients = coefficient_columns(system, basis, h * np.arange(pieces + 1))
    augmented = coefficients.assemble(coefficients.columns[:, :, :1])[0]
    start = augmented[:-1, :-1]
    if precision == np.float32:  # pieces joined where the coefficients barely change
        r = start.shape[0] // 2  # omega_max from the undamped stiffness block (light damping: within ~1 %)
        rate = math.sqrt(np.abs(np.linalg.eigvals(start[r:, :r])).max())
        return grouped_map(coefficients, length, _longest(MERGE_REACH / (h * rate)), precision, augmented)
    ends = coefficients.assemble()
    if (pieces // cells) % 2 == 0 and 2 * h * np.abs(np.linalg.eigvals(start)).max() <= SIXTH_ORDER_REACH:
        return _map(ends[::2], coefficients, length, 6, precision)
    return _map(ends, coefficients, length, 4, precision)


def piece_groups(change: np.ndarray, longest: int) -> list[tuple[int, int]]:
    """(first, count) of consecutive equal pieces joined into one Magnus piece: runs of pieces whose coefficient
    change ``change`` is at most :data:`SMOOTH` of the largest, in aligned groups of 2, 4, ... up to ``longest``;
    every other piece alone."""
    smooth = change <= SMOOTH * change.max()
    groups, i = [], 0
    while i < len(change):
        size = longest
        while size > 1 and not (i % size == 0 and i + size <= len(change) and smooth[i:i + size].all()):
            size //= 2
        groups.append((i, size))
        i += size
    return groups


def grouped_map(coefficients: Coefficients, length: float, longest: int, precision=np.float32,
                start: np.ndarray | None = None) -> MagnusMap:
    """The fourth-order map on unequal pieces: the equal pieces of ``coefficients`` joined by :func:`piece_groups`,
    each group's Omega = a_1 + [a_2, a_1] / 12 from the exact moments of the coefficients, piecewise linear over the
    group of length H: a_1 = int A dt, a_2 = (12 / H) int (t - t_mid) A dt (for one piece a_1 = h (A_0 + A_1) / 2,
    a_2 = h (A_1 - A_0), the two-Gauss-point step of the module docstring), taken on the meshes' columns. Only the
    acceleration rows r..2r-1 of a_2 are not zero, so its products are taken on them. The carry
    (:meth:`MagnusMap.homogeneous`) steps a joined group by exp(Omega / count) per equal piece."""
    columns = coefficients.columns                               # (3, M, k + 1, r)
    k = columns.shape[2] - 1
    h = length / k
    groups = piece_groups(piece_change(columns, coefficients.rows), longest)
    starts = np.array([first for first, _ in groups], dtype=np.int64)
    counts = np.array([count for _, count in groups], dtype=np.int64)
    scale = _balance(coefficients.assemble(columns[:, :, :1])[0] if start is None else start)
    r = coefficients.rows.shape[1]
    first = np.empty((len(groups), 2 * r + 1, 2 * r + 1), dtype=precision)          # a_1 / count
    second = np.empty((len(groups), r, 2 * r + 1), dtype=precision)                 # a_2's rows r..2r-1
    group_moments(columns, starts, counts, coefficients.base, coefficients.rows, scale, h, first, second)
    omega = first[:, :, r:2 * r] @ second                        # a_1 a_2 / count (a_2's rows r..2r-1 only)
    omega *= -1.0 / 12.0
    omega[:, r:2 * r] += (second @ first) / 12.0                  # + a_2 a_1 / count
    omega += first                                               # every piece's share Omega / count
    parts = _exponentials(omega)
    carry = np.repeat(parts, counts, axis=0)                     # a copy: ``parts`` is squared in place below
    for level in range(1, int(round(math.log2(counts.max()))) + 1):   # exp(Omega) = exp(Omega / count)^count
        joined = np.flatnonzero(counts >= 2 ** level)
        squared = parts[joined]
        parts[joined] = np.matmul(squared, squared)
    total = _product(parts).astype(float) * scale[:, None] / scale[None, :]
    return MagnusMap(total[:-1, :-1], total[:-1, -1], carry, coefficients, scale, length)


