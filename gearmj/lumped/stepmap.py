"""The RK4 step of a linear periodic system as an affine map, in numpy: shooting without a compiled kernel.

For z' = A(t) z + f(t) (z = (q, q'), A = [[0, I], [-M^-1 K, -M^-1 C]], f = (0, M^-1 F), the coefficients linear
between the samples) one classical RK4 step of h is an affine map of the state. With the augmented state
y = (z, 1) and J(t) = [[A(t), f(t)], [0, 0]] the stages k1 = J_0 y, k2 = J_m (y + h/2 k1), k3 = J_m (y + h/2 k2),
k4 = J_e (y + h k3) (J_0, J_m, J_e at the step's start, middle and end) give y+ = S y with

    S = I + h/6 (J_0 + 4 J_m + J_e) + h^2/6 (J_m J_0 + J_m J_m + J_e J_m) + h^3/12 (J_m J_m J_0 + J_e J_m J_m)
          + h^4/24 J_e J_m J_m J_0,

the expanded form of S = I + h/6 (L1 + 2 L2 + 2 L3 + L4), L1 = J_0, L2 = J_m (I + h/2 L1), L3 = J_m (I + h/2 L2),
L4 = J_e (I + h L3). The stage generators are functions of the phase t / T only (the coefficients are sampled
over the period), so at a fixed number of steps per period the four matrix sums (:func:`rk4_terms`) are the same
for every period T: systems that differ only in their period (a speed sweep) share them, and each step map is
then four scaled additions. These are the steps of the compiled kernel (:func:`gearmj.lumped.integrate.rk4_kernel`:
the same stage times and coefficient interpolation), so the results agree to round-off; the products of the maps
along the period (the period map; the states or the fundamental matrix at every step) come from products within
blocks of about sqrt(N) steps, batched over the blocks (:func:`block_products`).
"""

from __future__ import annotations

import numpy as np


def _rows(stiff: np.ndarray, damp: np.ndarray, force: np.ndarray, phases: np.ndarray) -> np.ndarray:
    """G = [-M^-1 K, -M^-1 C, M^-1 F] (len(phases), n, 2n + 1), the acceleration rows of J at ``phases`` (t / T), the
    coefficients linear between the samples (periodic, the arithmetic of :func:`gearmj.mesh.spur.periodic_cell`)."""
    samples = stiff.shape[0]
    nodes = np.concatenate([-stiff, -damp, force[:, :, None]], axis=2)
    x = phases * samples
    j = np.floor(x)
    j0 = j.astype(np.int64) % samples
    w = (x - j)[:, None, None]
    return (1.0 - w) * nodes[j0] + w * nodes[(j0 + 1) % samples]


def _generator(rows: np.ndarray) -> np.ndarray:
    """J = [[0, I, 0], [G], [0]] (N, 2n + 1, 2n + 1) from its rows G (N, n, 2n + 1)."""
    count, n, size = rows.shape
    out = np.zeros((count, size, size))
    out[:, np.arange(n), n + np.arange(n)] = 1.0
    out[:, n:2 * n] = rows
    return out


def _times(rows: np.ndarray, y: np.ndarray, out: np.ndarray) -> np.ndarray:
    """out = J @ y for J of rows G (:func:`_generator`) and y (N, 2n + 1, 2n + 1) with a zero last row: the velocity
    rows of y, then G @ y (``out``'s last row is left as it is: zero)."""
    n = rows.shape[1]
    out[:, :n] = y[:, n:2 * n]
    out[:, n:2 * n] = rows @ y  # a contiguous product: matmul into the strided slice skips BLAS (20x slower at n = 20)
    return out


def rk4_terms(stiff: np.ndarray, damp: np.ndarray, force: np.ndarray, steps: int) -> np.ndarray:
    """(4, steps, 2n + 1, 2n + 1): the sums J_0 + 4 J_m + J_e, J_m J_0 + J_m J_m + J_e J_m, J_m J_m J_0 + J_e J_m J_m
    and J_e J_m J_m J_0 of every step of a period of ``steps`` steps (module docstring), for the first-order
    coefficients M^-1 K, M^-1 C (P, n, n) and M^-1 F (P, n) sampled over the period."""
    k = np.arange(steps)
    g_0, g_m, g_e = (_rows(stiff, damp, force, (k + offset) / steps) for offset in (0.0, 0.5, 1.0))
    j_0, j_m, j_e = _generator(g_0), _generator(g_m), _generator(g_e)
    terms = np.zeros((4,) + j_0.shape)
    np.multiply(j_m, 4.0, out=terms[0])
    terms[0] += j_0
    terms[0] += j_e
    m0, mm = _times(g_m, j_0, np.zeros_like(j_0)), _times(g_m, j_m, j_0)  # j_0 is not needed any more
    _times(g_e, j_m, terms[1])
    terms[1] += m0
    terms[1] += mm
    mm0 = _times(g_m, m0, j_m)
    _times(g_e, mm, terms[2])
    terms[2] += mm0
    _times(g_e, mm0, terms[3])
    return terms


def step_maps(terms: np.ndarray, h: float) -> np.ndarray:
    """(steps, 2n + 1, 2n + 1) RK4 step maps S_k of y = (z, 1) for the step ``h`` (s) from :func:`rk4_terms` (one
    product of the four factors with the terms, then the identity)."""
    factors = np.array([h / 6.0, h**2 / 6.0, h**3 / 12.0, h**4 / 24.0])
    maps = np.matmul(factors, terms.reshape(4, -1)).reshape(terms.shape[1:])
    diagonal = np.arange(maps.shape[1])
    maps[:, diagonal, diagonal] += 1.0
    return maps


def _block(count: int) -> int:
    """The divisor of ``count`` nearest below its square root (1 for a prime)."""
    return next(size for size in range(int(np.sqrt(count)), 0, -1) if count % size == 0)


def block_products(maps: np.ndarray) -> np.ndarray:
    """(B, L, m, m) products within blocks of L ~ sqrt(N) steps: [b, i] = S_(bL+i) ... S_(bL), batched over the
    blocks (L - 1 products of B matrices instead of N single products), in place of ``maps`` (its memory, reshaped)."""
    count, size = maps.shape[0], maps.shape[1]
    length = _block(count)
    inner = maps.reshape(count // length, length, size, size)
    for i in range(1, length):
        np.matmul(inner[:, i], inner[:, i - 1], out=inner[:, i])
    return inner


def period_map(inner: np.ndarray) -> np.ndarray:
    """S_(N-1) ... S_0 from :func:`block_products`: the block products multiplied pairwise, level by level."""
    ends = inner[:, -1]
    while ends.shape[0] > 1:
        odd = ends[-1:] if ends.shape[0] % 2 else ends[:0]
        ends = np.concatenate([ends[1::2] @ ends[0:-1:2], odd])
    return ends[0]


def along(inner: np.ndarray, y0: np.ndarray) -> np.ndarray:
    """(N + 1,) + y0.shape: y_0 = y0 and y_k = S_(k-1) ... S_0 y0, from :func:`block_products`: the states at the
    block starts one after the other, then every state in one batched product."""
    blocks, length, size = inner.shape[:3]
    starts = np.empty((blocks,) + y0.shape)
    starts[0] = y0
    for b in range(1, blocks):
        starts[b] = inner[b - 1, -1] @ starts[b - 1]
    out = np.empty((blocks * length + 1,) + y0.shape)
    out[0] = y0
    columns = starts[:, :, None] if y0.ndim == 1 else starts
    out[1:] = np.matmul(inner.reshape(blocks, length * size, size), columns).reshape((blocks * length,) + y0.shape)
    return out
