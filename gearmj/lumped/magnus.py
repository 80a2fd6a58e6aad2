"""The reduced state map of a linear train system over an interval by fourth- and sixth-order Magnus integrators.

The lumped kernel's linear equations are, in the relative coordinates w = (G q, G q') of
:func:`gearmj.lumped.orbit.state_basis`, w' = A(t) w + b(t) with

    A = [[0, I], [-G M^-1 K(t) E, -G M^-1 C(t) E]],   b = [0, G M^-1 F(t)],

K, C, F the constant springs and frame terms plus every mesh's law blended between its table nodes
(:mod:`gearmj.system.matrices`; a spur mesh adds the rank-one K_j = k_j g^T, so the coefficients are assembled from
one vector per mesh, not from n x n node matrices). The turning carrier's hold of the rigid rotation drops out: it
acts along M r and G r = 0.

The coefficients are linear in time inside each table cell, so pieces aligned with the cells (split further when a
cell spans more than :data:`MAGNUS_STEPS` of the caller's RK4 steps) are integrated by the fourth-order Magnus step
with two Gauss points (Iserles & Norsett 1999; Blanes, Casas & Ros 2000):

    Omega = h/2 (A_1 + A_2) + sqrt(3) h^2 / 12 [A_2, A_1],   w(t + h) = exp(Omega) w(t)

on the augmented matrix [[A, b], [0, 0]], which also carries the particular part; where a cell spans many steps (low
speeds), two such pieces are joined into one sixth-order piece, and where the coefficients barely change, several
pieces into one (:mod:`gearmj.lumped.unequal_pieces`). The matrix exponential is exact
for the frozen dynamics, so the piece may span several periods of the highest natural frequency: the map costs a
few dozen small exponentials instead of 2 n_r integrated columns. It is the approximate Jacobian with which
:mod:`gearmj.lumped.symmetry` solves the boundary condition of the kernel's own (RK4) map.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from gearmj.lumped.piece_moments import blend_columns, carry_states, drop_small
from gearmj.system import Reduction, TrainSystem
from gearmj.system.matrices import spur_node_loads

#: at most this many of the caller's RK4 steps per fourth-order Magnus piece (at 40 steps per period of the highest
#: mode: h omega <= 0.63 per piece; on the bench's four-planet set the Magnus start is then 4e-5 to 2e-3 from the
#: kernel's orbit and one GMRES iteration reaches KRYLOV_TOLERANCE at every speed from 500 to 6000 rpm)
MAGNUS_STEPS = 4
#: largest h omega_max of a sixth-order piece (two fourth-order pieces of one table cell joined, see
#: :func:`gearmj.lumped.unequal_pieces.interval_map`, double precision): on the bench's four-planet set at 500 rpm (h omega = 1.19) the start is then 9.5e-5 from the
#: kernel's orbit against 1.2e-4 from the fourth-order pieces; at h omega = 1.59 (tests' set at 512 steps) 1.3e-3
#: against 7.5e-4
SIXTH_ORDER_REACH = 1.25


def linear_law(system: TrainSystem) -> bool:
    """The system's loads are affine in the state with spur tables (no contact law, no helical matrices): the
    coefficients of this module are then the kernel's."""
    return all(mesh.kind == "spur" and not mesh.nonlinear for mesh in system.meshes)


@dataclass(frozen=True)
class Coefficients:
    """The augmented coefficients of the module docstring at a set of times, by mesh: A(t) = ``base`` +
    sum_m [0; k_m(t)] [rows_m, 0] + [0; c_m(t)] [0, rows_m] and b(t) = ``base``'s last column + sum_m f_m(t), with
    k_m, c_m, f_m (``columns``) the m-th mesh's lifted law blended between its table nodes."""

    base: np.ndarray      # (m + 1, m + 1): the constant springs, dampers and loads
    rows: np.ndarray      # (M, r): the deflection row of every mesh in the relative coordinates
    columns: np.ndarray   # (3, M, len(times), r): K, C, F columns of every mesh (signs as they enter A)

    def assemble(self, columns: np.ndarray | None = None, base: np.ndarray | float = 1.0,
                 scale: np.ndarray | None = None, dtype=np.float64) -> np.ndarray:
        """(T, m + 1, m + 1) from ``columns`` (3, M, T, r) (default: the times') plus ``base`` times the constant
        part (per matrix: the moments of :func:`_grouped_map` take it with their length), balanced by ``scale``
        (D^-1 A D, D = diag(scale)) if given."""
        columns = self.columns if columns is None else columns
        r, count = self.rows.shape[1], columns.shape[2]
        ones = np.ones(2 * r + 1)
        scale = ones if scale is None else scale
        out = np.empty((count, 2 * r + 1, 2 * r + 1), dtype=dtype)
        np.multiply(np.broadcast_to(np.asarray(base, dtype=float), (count,))[:, None, None],
                    self.base * (scale[None, :] / scale[:, None]), out=out)
        inverse = 1.0 / scale[r:2 * r]
        for part, at in ((columns[0], slice(0, r)), (columns[1], slice(r, 2 * r))):   # one product per block
            block = part.transpose(1, 2, 0).reshape(count * r, -1) @ (self.rows * scale[at])
            out[:, r:2 * r, at] += block.reshape(count, r, r) * inverse[:, None]
        out[:, r:2 * r, -1] += columns[2].sum(axis=0) * (scale[-1] * inverse)
        return out


def coefficient_columns(system: TrainSystem, basis: Reduction, times: np.ndarray) -> Coefficients:
    """The augmented coefficients at ``times`` (module docstring), by mesh."""
    e, inverse_mass = basis.expansion, 1.0 / system.mass
    weighted = basis.projection * inverse_mass          # G M^-1
    r = e.shape[1]
    from gearmj.lumped.kernel import constant_parts

    stiffness, damping = constant_parts(system)
    times = np.asarray(times, dtype=float)
    base = np.zeros((2 * r + 1, 2 * r + 1))
    base[:r, r:2 * r] = np.eye(r)
    base[r:2 * r, :r] = -weighted @ stiffness @ e
    base[r:2 * r, r:2 * r] = -weighted @ damping @ e
    base[r:2 * r, -1] = weighted @ system.lumped_loads
    rows, lifted, rate, nodes = _stacked_laws(system, basis, weighted)
    meshes = system.meshes
    columns = np.empty((3, len(meshes), len(times), r))     # K, C, F columns of every mesh at the times
    blend_columns(lifted, rate, nodes, np.array([mesh.roll_speed for mesh in meshes], dtype=float),
                  np.array([mesh.roll_offset for mesh in meshes], dtype=float),
                  np.array([mesh.table_pitch for mesh in meshes], dtype=float), times, columns)
    return Coefficients(base, rows, columns)


#: the last stack of lifted laws (:func:`_stacked_laws`): (the laws it holds, the stack)
_STACKED: list = []


def _stacked_laws(system: TrainSystem, basis: Reduction, weighted: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(rows (M, r), lifted (M, 3, P_max, r), rate parts (M, P_max, r), nodes (M,)): the laws of
    :func:`_lifted_law` of every mesh, stacked for :func:`gearmj.lumped.piece_moments.blend_columns` (padded to the
    largest table); kept while every mesh's kept law is the same object (a speed sweep stacks them once)."""
    laws = [_lifted_law(mesh, basis, weighted) for mesh in system.meshes]
    if _STACKED and len(_STACKED[0]) == len(laws) and all(a is b for a, b in zip(_STACKED[0], laws)):
        return _STACKED[1]
    nodes = np.array([law[1].shape[1] for law in laws], dtype=np.int64)
    r = laws[0][0].shape[0]
    lifted, rate = np.zeros((len(laws), 3, nodes.max(), r)), np.zeros((len(laws), nodes.max(), r))
    for m, (_, law, part) in enumerate(laws):
        lifted[m, :, :nodes[m]], rate[m, :nodes[m]] = law, part
    stack = (np.array([law[0] for law in laws]), lifted, rate, nodes)
    _STACKED[:] = [laws, stack]
    return stack


#: the lifted law of every mesh last seen, by mesh name and reduction (:func:`_lifted_law`)
_LIFTED: dict = {}


def _lifted_law(mesh, basis: Reduction, weighted: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(row, lifted, rate part) of a spur mesh in the relative coordinates: its deflection row (r,), its K, C, F
    columns at the table nodes (3, P, r) as they enter A (signs included) with F at zero roll speed, and F's part
    per unit roll speed (P, r) (the error slope's damping term). None of it depends on speed: kept for a mesh of
    equal tables, selection and mass-weighted reduction (a speed sweep computes it once)."""
    from gearmj.lumped.kernel import same_array

    key = (mesh.name, id(basis))
    fields = (mesh.tables, mesh.selection, weighted, (mesh.indices, mesh.pinion_radius, mesh.gear_radius))
    held = _LIFTED.get(key)
    if held is not None and held[0] is basis and all(same_array(a, b) for a, b in zip(held[1][:3], fields[:3])) \
            and held[1][3] == fields[3]:
        return held[2]
    indices = list(mesh.indices)
    stiffness, damping, force, g = spur_node_loads(mesh)
    rate_force = spur_node_loads(dataclasses.replace(mesh, roll_speed=mesh.roll_speed + 1.0))[2] - force
    lift = (weighted[:, indices] @ mesh.selection.T).T                 # (6, r)
    lifted = np.stack([-stiffness, -damping, force - mesh.roll_speed * rate_force]) @ lift
    value = (basis.expansion[indices].T @ (mesh.selection.T @ g), lifted, rate_force @ lift)
    if len(_LIFTED) > 64:
        _LIFTED.clear()
    _LIFTED[key] = (basis, fields, value)
    return value


def reduced_coefficients(system: TrainSystem, basis: Reduction, times: np.ndarray) -> np.ndarray:
    """(len(times), m + 1, m + 1): the augmented [[A(t), b(t)], [0, 0]] of the module docstring, m = 2 n_r."""
    return coefficient_columns(system, basis, times).assemble()


def magnus_pieces(system: TrainSystem, length: float, step: float) -> tuple[int, int]:
    """(pieces, cells) over ``length`` s: the table cells of the finest mesh table, each split into pieces of at
    most :data:`MAGNUS_STEPS` RK4 steps of ``step`` s."""
    cell = min(mesh.table_pitch / mesh.nodes / abs(mesh.roll_speed) for mesh in system.meshes)
    cells = max(1, round(length / cell))
    return cells * max(1, math.ceil(length / cells / (MAGNUS_STEPS * step) - 1e-9)), cells


@dataclass(frozen=True)
class MagnusMap:
    """The map of the interval, w(end) = ``jacobian`` w(start) + ``particular``, and the maps of its equal pieces
    (balanced, single precision: w_bal = w / scale) to carry a homogeneous state along the interval."""

    jacobian: np.ndarray          # (m, m)
    particular: np.ndarray        # (m,)
    pieces: np.ndarray            # (k, m + 1, m + 1) the map of every equal piece, balanced
    coefficients: Coefficients    # at the k + 1 piece ends
    scale: np.ndarray             # (m + 1,)
    length: float                 # s

    def homogeneous(self, start: np.ndarray, per_piece: int) -> np.ndarray:
        """(k per_piece + 1, m): the homogeneous state from ``start`` at ``per_piece`` equal sub-steps of every
        piece: the piece maps at the ends, cubic Hermite interpolation with w' = A w in between (error about
        (h omega)^4 / 384 of the fastest content)."""
        out = np.empty((len(self.pieces) * per_piece + 1, len(start)))
        coefficients = self.coefficients
        carry_states(self.pieces, start, self.scale, coefficients.base, coefficients.rows, coefficients.columns,
                     self.length / len(self.pieces), per_piece, out)
        return out


def magnus_map(system: TrainSystem, basis: Reduction, start: float, length: float, pieces: int, order: int = 4
               ) -> MagnusMap:
    """The map of w over [start, start + ``length``] in the relative coordinates by ``pieces`` equal Magnus steps
    of fourth or sixth ``order`` (module docstring)."""
    coefficients = coefficient_columns(system, basis, start + length / pieces * np.arange(pieces + 1))
    return _map(coefficients.assemble(), coefficients, length, order)


def _map(ends: np.ndarray, coefficients: Coefficients, length: float, order: int, precision=np.float32
         ) -> MagnusMap:
    """The map from the augmented coefficients ``ends`` (overwritten) at the ends of equal pieces over ``length`` s,
    taken linear in between (exact inside a table cell): with a_1 = h (A_0 + A_1) / 2 and a_2 = h (A_1 - A_0),

        order 4:  Omega = a_1 - [a_1, a_2] / 12,
        order 6:  C_1 = [a_1, a_2],  C_2 = -[a_1, C_1] / 60,  Omega = a_1 + [C_1 - 20 a_1, a_2 + C_2] / 240

    (Blanes, Casas & Ros 2000, their sixth-order scheme on three Gauss points, whose third moment vanishes for
    linear coefficients; tests/test_planetary_symmetry.py measures both orders).

    ``precision``: single precision (the default) runs the stacked 41 x 41 products 4-5x faster and leaves ~5e-6 of
    |Phi| (the multipliers within ~1e-5), enough to precondition; double precision leaves the truncation only (the
    bundled in-phase set's spectral radius within 2e-8 of RK4's at its step)."""
    h = length / (len(ends) - 1)
    scale = _balance(ends[0])
    ends *= scale[None, None, :] / scale[None, :, None]
    ends = ends.astype(precision)
    first = ends[:-1]
    change = ends[1:] - first
    if order == 4:  # in place: fresh temporaries of ~1 MB fault their pages in on every call
        omega = change @ first
        omega -= first @ change
        omega *= h * h / 12.0
        change *= 0.5 * h
        omega += change
        np.multiply(first, h, out=change)
        omega += change
    else:
        change *= h                               # a_2
        mean = first * h
        mean += 0.5 * change                      # a_1
        commutator = _commutator(mean, change)    # C_1
        inner = _commutator(mean, commutator)     # -60 C_2
        inner *= -1.0 / 60.0
        inner += change                           # a_2 + C_2
        commutator -= 20.0 * mean                 # C_1 - 20 a_1
        omega = _commutator(commutator, inner)
        omega *= 1.0 / 240.0
        omega += mean
    steps = _exponentials(omega)
    total = _product(steps).astype(float) * scale[:, None] / scale[None, :]
    if order == 6:  # the carry steps the pieces: the coefficients at their ends
        coefficients = Coefficients(coefficients.base, coefficients.rows, coefficients.columns[:, :, ::2])
    return MagnusMap(total[:-1, :-1], total[:-1, -1], steps, coefficients, scale, length)


def _commutator(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """[a, b] = a b - b a of every pair of the stacks."""
    out = a @ b
    out -= b @ a
    return out


def _balance(matrix: np.ndarray) -> np.ndarray:
    """Diagonal scaling d with d_j / d_i A_ij of comparable size (positions against velocities: the exponentials'
    norms become h omega instead of h omega^2)."""
    _, (scale, _) = scipy.linalg.matrix_balance(matrix, permute=False, separate=True)
    return scale


def _exponentials(omega: np.ndarray) -> np.ndarray:
    """exp of every matrix of the stack (k, m, m): Taylor to degree 8 in Paterson-Stockmeyer form after scaling to
    a 1-norm <= 1/2 (truncation 0.5^9 / 9! = 5e-9 relative), then squaring. Entries below 1e-12 of the largest are
    dropped: their powers would be subnormal single-precision numbers, which make the products several times slower."""
    norm = drop_small(omega)  # no subnormals (``omega`` is overwritten)
    squarings = max(0, math.ceil(math.log2(norm / 0.5))) if norm > 0.5 else 0
    a = omega
    a *= 2.0 ** -squarings
    diagonal = np.arange(a.shape[-1])
    a2 = a @ a
    a3, a4 = a2 @ a, a2 @ a2
    high, scratch = a4 / 40320.0, np.empty_like(a)
    for power, factor in ((a3, 5040.0), (a2, 720.0), (a, 120.0)):
        np.divide(power, factor, out=scratch)
        high += scratch
    high[:, diagonal, diagonal] += 1.0 / 24.0
    out = np.matmul(a4, high, out=scratch)
    out += a
    for power, factor in ((a2, 2.0), (a3, 6.0)):
        np.divide(power, factor, out=high)
        out += high
    out[:, diagonal, diagonal] += 1.0
    for _ in range(squarings):
        out, high = np.matmul(out, out, out=high), out
    return out


def _product(maps: np.ndarray) -> np.ndarray:
    """maps[-1] ... maps[1] maps[0] by pairwise products (a tree of stacked multiplications)."""
    while maps.shape[0] > 1:
        if maps.shape[0] % 2:
            maps = np.concatenate([maps, np.eye(maps.shape[-1], dtype=maps.dtype)[None]])
        maps = maps[1::2] @ maps[0::2]
    return maps[0]
