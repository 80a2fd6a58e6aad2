"""Compiled passes of the Magnus map (:mod:`gearmj.lumped.magnus`, :mod:`gearmj.lumped.unequal_pieces`): every
mesh's K, C, F columns blended between its table nodes at a set of times, the coefficient change of every equal
piece, the balanced moments of the groups of joined pieces assembled from the meshes' rank-one parts, the carry of a
homogeneous state along the pieces, and the exponentials' drop of negligible entries.

The arithmetic is that of the numpy forms they replace (the blend bit for bit; the moments and the carry to the
round-off of their sums, now in double precision before the one cast to the map's precision), in passes over the
columns instead of (pieces + 1) x 3 x meshes x r temporaries and dense (m + 1) x (m + 1) assemblies. On the bench's
four-planet set (bench_planetary_train_shooting.py) the orbit stays within 7e-11 (q) / 7e-10 (q') of the numpy
forms' and a speed costs 3.5 ms warm at 1024 steps against 5.3 ms.
"""

from __future__ import annotations

import math

import numpy as np

from gearmj.jit import njit


@njit(cache=True)
def blend_columns(lifted, rate, nodes, speeds, offsets, pitches, times, out):
    """``out`` (3, M, T, r): the K, C, F columns of every mesh at ``times`` (T,), blended linearly between the table
    nodes x = (roll speed t + roll offset) / table pitch * nodes: ``lifted`` (M, 3, P_max, r) the columns at the nodes
    with F at zero roll speed, ``rate`` (M, P_max, r) F's part per unit roll speed, ``nodes`` (M,) each mesh's P."""
    r = lifted.shape[3]
    for m in range(lifted.shape[0]):
        count = nodes[m]
        speed = speeds[m]
        for i in range(times.shape[0]):
            x = (speed * times[i] + offsets[m]) / pitches[m] * count
            below = math.floor(x)
            w = x - below
            j0 = int(below) % count
            j1 = (j0 + 1) % count
            for c in range(2):
                for a in range(r):
                    out[c, m, i, a] = (1.0 - w) * lifted[m, c, j0, a] + w * lifted[m, c, j1, a]
            for a in range(r):
                out[2, m, i, a] = ((1.0 - w) * (lifted[m, 2, j0, a] + speed * rate[m, j0, a])
                                   + w * (lifted[m, 2, j1, a] + speed * rate[m, j1, a]))


@njit(cache=True)
def piece_change(columns, rows):
    """(k,): the coefficient change of every equal piece between the k + 1 ends of ``columns`` (3, M, k + 1, r):
    per kind (K, C, F), sum over meshes and entries of |column change| (K and C weighted by sum |row|), divided by
    the kind's largest over the pieces; the largest of the three kinds."""
    kinds, meshes, ends, r = columns.shape
    weights = np.abs(rows).sum(axis=1)
    change = np.zeros((kinds, ends - 1))
    for c in range(kinds):
        for m in range(meshes):
            weight = weights[m] if c < 2 else 1.0
            for j in range(ends - 1):
                total = 0.0
                for a in range(r):
                    total += abs(columns[c, m, j + 1, a] - columns[c, m, j, a])
                change[c, j] += total * weight
    out = np.zeros(ends - 1)
    for c in range(kinds):
        top = change[c].max()
        top = top if top > 0 else 1.0
        for j in range(ends - 1):
            out[j] = max(out[j], change[c, j] / top)
    return out


@njit(cache=True)
def group_moments(columns, starts, counts, base, rows, scale, h, first, second):
    """The balanced moments of every group of joined equal pieces (:func:`gearmj.lumped.unequal_pieces.grouped_map`):
    ``first`` (G, m + 1, m + 1) = D^-1 a_1 D / count with a_1 = int A dt, ``second`` (G, r, m + 1) the acceleration rows
    r..2r-1 of D^-1 a_2 D with a_2 = (12 / H) int (t - t_mid) A dt (its other rows are zero), D = diag(``scale``), for
    the coefficients piecewise linear between the ends of the pieces of length ``h``: ``columns`` (3, M, k + 1, r) the
    meshes' columns at the ends, ``base`` (m + 1, m + 1) the constant part, ``rows`` (M, r) the meshes' rows. Per
    group of n pieces from s (midpoint t_mid = s + n / 2 pieces, H = n h, S_j = A_j + A_j+1): a_1 / n = h / (2 n) sum S_j
    and a_2 = (6 h sum (j + 1/2 - t_mid) S_j + h (A_s+n - A_s)) / n."""
    kinds, meshes, _, r = columns.shape
    size = base.shape[0]
    inverse = 1.0 / scale
    balanced = np.empty((size, size))
    for i in range(size):
        for j in range(size):
            balanced[i, j] = h * base[i, j] * (scale[j] * inverse[i])
    parts = np.zeros((meshes, size))      # every mesh's row, balanced, on q (K) and on q' (C)
    for m in range(meshes):
        for j in range(r):
            parts[m, j] = rows[m, j] * scale[j]
            parts[m, r + j] = rows[m, j] * scale[r + j]
    mean = np.empty((kinds, meshes, r))
    slope = np.empty((kinds, meshes, r))
    plain = np.empty(r)
    weighted = np.empty(r)
    row_first = np.empty(size)
    row_second = np.empty(size)
    for g in range(starts.shape[0]):
        s, n = starts[g], counts[g]
        middle = s + 0.5 * n
        for c in range(kinds):
            for m in range(meshes):
                plain[:] = 0.0
                weighted[:] = 0.0
                for j in range(s, s + n):
                    for a in range(r):
                        both = columns[c, m, j, a] + columns[c, m, j + 1, a]
                        plain[a] += both
                        weighted[a] += (j + 0.5 - middle) * both
                for a in range(r):
                    mean[c, m, a] = plain[a] * (0.5 * h / n)
                    slope[c, m, a] = (6.0 * h * weighted[a] + h * (columns[c, m, s + n, a] - columns[c, m, s, a])) / n
        for i in range(size):
            if i < r or i == 2 * r:
                for j in range(size):
                    first[g, i, j] = balanced[i, j]
        for i in range(r):   # the acceleration rows: the base plus the meshes' rank-one parts
            row_first[:] = 0.0
            row_second[:] = 0.0
            for m in range(meshes):
                stiffness_first, stiffness_second = mean[0, m, i], slope[0, m, i]
                damping_first, damping_second = mean[1, m, i], slope[1, m, i]
                for j in range(r):
                    row_first[j] += stiffness_first * parts[m, j]
                    row_second[j] += stiffness_second * parts[m, j]
                    row_first[r + j] += damping_first * parts[m, r + j]
                    row_second[r + j] += damping_second * parts[m, r + j]
                row_first[2 * r] += mean[2, m, i] * scale[2 * r]
                row_second[2 * r] += slope[2, m, i] * scale[2 * r]
            factor = inverse[r + i]
            for j in range(size):
                first[g, r + i, j] = balanced[r + i, j] + row_first[j] * factor
                second[g, i, j] = row_second[j] * factor


@njit(cache=True)
def carry_states(pieces, start, scale, base, rows, columns, h, per_piece, out):
    """``out`` (k per_piece + 1, m): the homogeneous state from ``start`` (m,) stepped by the balanced piece maps
    ``pieces`` (k, m + 1, m + 1) (w_bal = w / ``scale``) to the piece ends, cubic Hermite at ``per_piece`` equal
    sub-steps of every piece in between, with the slopes w' = A w at the ends (A from ``base`` (m + 1, m + 1),
    ``rows`` (M, r) and the meshes' K, C ``columns`` (3, M, k + 1, r) at the ends; :class:`gearmj.lumped.magnus.
    Coefficients`)."""
    count, m = pieces.shape[0], start.shape[0]
    meshes, r = rows.shape
    state = np.zeros(m + 1)
    stepped = np.empty(m + 1)
    ends = np.empty((count + 1, m))
    slopes = np.empty((count + 1, m))
    for a in range(m):
        state[a] = start[a] / scale[a]
    for i in range(count + 1):
        if i > 0:
            for a in range(m + 1):
                total = 0.0
                for b in range(m + 1):
                    total += pieces[i - 1, a, b] * state[b]
                stepped[a] = total
            state[:] = stepped
        for a in range(m):
            ends[i, a] = state[a] * scale[a]
        for a in range(m):
            total = 0.0
            for b in range(m):
                total += base[a, b] * ends[i, b]
            slopes[i, a] = total
        for mesh in range(meshes):
            deflection = 0.0
            rate = 0.0
            for b in range(r):
                deflection += rows[mesh, b] * ends[i, b]
                rate += rows[mesh, b] * ends[i, r + b]
            for a in range(r):
                slopes[i, r + a] += columns[0, mesh, i, a] * deflection + columns[1, mesh, i, a] * rate
    for p in range(per_piece):
        s = p / per_piece
        b0, b1 = 2 * s ** 3 - 3 * s ** 2 + 1, h * (s ** 3 - 2 * s ** 2 + s)
        b2, b3 = -2 * s ** 3 + 3 * s ** 2, h * (s ** 3 - s ** 2)
        for i in range(count):
            for a in range(m):
                out[i * per_piece + p, a] = b0 * ends[i, a] + b1 * slopes[i, a] + b2 * ends[i + 1, a] + b3 * slopes[i + 1, a]
    for a in range(m):
        out[count * per_piece, a] = ends[count, a]


@njit(cache=True)
def drop_small(omega):
    """Set the entries of the stack ``omega`` (k, m, m) below 1e-12 of its largest |entry| to zero (in its own
    precision, as numpy compares them) and return the largest 1-norm (column sum of |entries|) of its matrices."""
    top = np.abs(omega).max()
    threshold = omega.dtype.type(1e-12) * top
    norm = 0.0
    column = np.empty(omega.shape[2])
    for g in range(omega.shape[0]):
        column[:] = 0.0
        for i in range(omega.shape[1]):
            for j in range(omega.shape[2]):
                value = abs(omega[g, i, j])
                if value < threshold:
                    omega[g, i, j] = 0.0
                else:
                    column[j] += value
        norm = max(norm, column.max())
    return norm
