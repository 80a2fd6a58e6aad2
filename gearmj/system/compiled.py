"""All meshes of a system applied to a state in compiled code: the one function both engines step with.

:func:`pack_meshes` writes every mesh of a :class:`~gearmj.system.model.TrainSystem` into an integer and a float
block (the addresses of the coordinates it reads, its selection matrix, radii, phase, and the addresses of its
law's tables); :func:`apply_meshes` (numba) then gathers each mesh's coordinates from the state, evaluates the law
of :mod:`gearmj.mesh` (the spur law of :func:`~gearmj.mesh.spur.blended_mesh_loads` in its pair-summed form
:func:`~gearmj.mesh.spur.blended_condensed`, reading delta and returning the loads along each entry's row of
:func:`spur_load_rows`; or :func:`~gearmj.mesh.helical.blended_helical_loads`, with the unilateral law
:func:`~gearmj.mesh.helical_contact.blended_slice_loads`) and adds the loads back through the transposed selection.
The lumped RK4 (:mod:`gearmj.lumped.kernel`) calls it on its state vectors with the stage time as the clock; the
MuJoCo callback (:mod:`gearmj.mj.callback`) on ``qpos``/``qvel``/``qfrc_passive`` with the clock joint. The
blocks hold plain addresses, so a numba ``cfunc`` can use them; keep the packed tables alive while they are used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from numba import carray, types
from numba.core.extending import intrinsic

from gearmj.mesh.contact import LINEAR, blended_contact_loads
from gearmj.mesh.helical_contact import SLICE_ROW, blended_slice_loads
from gearmj.mesh.helical import (add_blended_error_loads, blended_helical_factor_loads, blended_helical_loads,
                                 blended_helical_stiffness_loads, stiffness_factors)
from gearmj.mesh.spur import (CONDENSED, RATE_CONDENSED, blended_condensed, condensed_tables, periodic_cell,
                              rate_condensed_loads)

SPUR, HELICAL = 0, 1
NOMINAL, ACTUAL = 0, 1
PHASES = {"nominal": NOMINAL, "actual": ACTUAL}
#: most nonzero entries of a mesh's selection (a helical mesh of two rocking shafts in rotated frames: 28)
MAX_ENTRIES = 32
#: integer block: kind, entries E, state addresses[MAX_ENTRIES], mesh rows[MAX_ENTRIES], pairs, positions, table
#: address, damping-table address, phase mode, pinion-hinge address, and for a spur mesh its contact law
#: (:mod:`gearmj.mesh.contact`), coast slots, coast-table address, per-pair table address and the address of its
#: held contact modes (:attr:`PackedMeshes.holds`); for a helical mesh with stiffness-proportional damping the rank r
#: of its stiffness factors (0: none) and their address. A linear spur mesh has one entry per distinct state slot, the
#: selection entries on a slot summed (:func:`write_slot_rows`; its mesh rows unused)
INT_BLOCK = 2 + 2 * MAX_ENTRIES + 18
TAIL = 2 + 2 * MAX_ENTRIES
#: a helical mesh with manufacturing errors: the nodes of its error loads (0: none) and their address at TAIL + 8, 9
HELICAL_ERRORS = TAIL + 8
#: a helical mesh with the unilateral law (gearmj.mesh.helical_contact): error-period nodes (0: linear), slices, and
#: the addresses of the slice rows (one cycle, the P stiffness samples) and of the slice errors
HELICAL_CONTACT = TAIL + 11
#: a linear helical mesh with rank-2 stiffness factors and no errors: its factors composed with its selection (see
#: :func:`composed_factors`): the number U of its distinct state slots (0: not composed), the address of the
#: (P, 2, U, 2) composed factors and of the U slots
COMPOSED = TAIL + 15
#: a linear spur mesh with its law resampled on the half-step grid of an RK4 clock (:mod:`gearmj.mj.grid`): the grid's
#: length L in half steps (0: none), the address of its first row of
#: :data:`~gearmj.mesh.spur.RATE_CONDENSED` coefficients and the row stride (floats), in the slots a contact law's
#: coast and per-pair tables take (on the cache line of the fields before them); the grid's rate 2/h (1/s) at
#: :data:`GRID_RATE` of the float block, a helical mesh's beta
GRID = TAIL + 7
#: 1 in the first mesh's block where every mesh is a linear spur mesh with a grid (all of one rate 2/h), else 0 (the
#: slot of a contact law's held modes, which such a block has not)
GRIDDED = GRID + 3
#: a clock within this many half steps of a grid time reads the grid (the law moves by less than 1e-7 of its change
#: over a half step); other clocks interpolate
GRID_TOLERANCE = 1e-7
#: float block: coefficients[MAX_ENTRIES], r_bp, r_bg, table pitch (the period of a spur mesh's tables; a helical
#: mesh's base pitch), roll speed, roll offset, and for a helical mesh
#: whose damping tables are beta times its stiffness tables (stiffness-proportional mesh damping) beta (else -1);
#: then for a linear spur mesh per entry (distinct slot) its load per unit normal load, friction force and the two
#: friction moments; for a spur mesh with a contact law the backlash gap (m) and operating pressure angle (rad); for a
#: helical mesh with errors the period of its error loads (m) at CONTACT
LOADS = MAX_ENTRIES + 6
CONTACT = LOADS + 4 * MAX_ENTRIES
GRID_RATE = MAX_ENTRIES + 5
FLOAT_BLOCK = CONTACT + 2


def spur_load_rows(r_bp: float, r_bg: float) -> np.ndarray:
    """(6, 4): the spur law's loads on (theta_p, theta_g, x_p, x_g, y_p, y_g) per unit normal load N, friction force F
    and friction moments M_p, M_g (He 2.11-2.16: -r_bp N - M_p, r_bg N + M_g, -N, N, F, -F); minus the first column
    is the row of delta (He 2.17)."""
    return np.array([[-r_bp, 0.0, -1.0, 0.0], [r_bg, 0.0, 0.0, 1.0], [-1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0],
                     [0.0, 1.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0]])


def _pointer_cast(item):
    """A numba intrinsic that reinterprets an integer address as a pointer to ``item``."""
    @intrinsic
    def cast(typingctx, address):
        sig = types.CPointer(item)(types.intp)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(types.CPointer(item)))
        return sig, codegen
    return cast


f64_at = _pointer_cast(types.float64)
i64_at = _pointer_cast(types.int64)


@dataclass(frozen=True)
class PackedMeshes:
    """The blocks of :func:`apply_meshes` and the arrays their addresses point to (keep this object alive)."""

    ints: np.ndarray     # (meshes, INT_BLOCK) int64
    floats: np.ndarray   # (meshes, FLOAT_BLOCK)
    tables: tuple        # the law tables the addresses point to
    work: np.ndarray     # (4, 12) scratch for the gathered coordinates and loads
    holds: tuple = ()    # per mesh: its held contact modes (int64, drive then coast pairs, -1: the rule), or None


def pack_meshes(system, addresses=None, phase: str = "nominal") -> PackedMeshes:
    """Blocks of every mesh of ``system``; ``addresses`` maps coordinate j to its slot in the engine's state arrays
    (default j: the lumped state; MuJoCo: the joint's qpos address). ``phase``: nominal (s from the clock) or actual
    (s = r_bp times the pinion hinge, MuJoCo)."""
    addresses = np.arange(system.size) if addresses is None else np.asarray(addresses)
    ints = np.zeros((max(len(system.meshes), 1), INT_BLOCK), dtype=np.int64)
    floats = np.zeros((max(len(system.meshes), 1), FLOAT_BLOCK))
    tables, holds = [], []
    for m, mesh in enumerate(system.meshes):
        rows, slots = np.nonzero(mesh.selection)  # the selection as (mesh row, coordinate, coefficient) entries
        count = len(rows)
        ints[m, 0] = SPUR if mesh.kind == "spur" else HELICAL
        ints[m, 1] = count
        ints[m, 2:2 + count] = addresses[np.asarray(mesh.indices)[slots]]
        ints[m, 2 + MAX_ENTRIES:2 + MAX_ENTRIES + count] = rows
        floats[m, :count] = mesh.selection[rows, slots]
        if mesh.kind == "spur":
            table = condensed_tables(np.asarray(mesh.tables, dtype=np.float64))  # over the error period, if any
            ints[m, TAIL:TAIL + 3] = mesh.cycle.pairs, table.shape[0], table.ctypes.data
            tables.append(table)
            if not mesh.nonlinear:  # the linear law reads one load row per distinct slot
                load_rows = spur_load_rows(mesh.pinion_radius, mesh.gear_radius)
                write_slot_rows(ints[m], floats[m], *slot_sums(ints[m, 2:2 + count],
                                                               mesh.selection[rows, slots][:, None] * load_rows[rows]))
            else:  # the contact law needs the per-pair tables (over the error period) and the coast flanks
                full = np.ascontiguousarray(mesh.tables, dtype=np.float64)
                coast = np.ascontiguousarray(coast_over_period(mesh), dtype=np.float64)
                hold = np.full(full.shape[1] + coast.shape[1], -1, dtype=np.int64)
                ints[m, TAIL + 6:TAIL + 11] = (mesh.contact.law, coast.shape[1],
                                               coast.ctypes.data if coast.shape[1] else full.ctypes.data,
                                               full.ctypes.data, hold.ctypes.data)
                floats[m, CONTACT:CONTACT + 2] = mesh.contact.gap, mesh.contact.pressure_angle
                tables += [full, coast]
        else:
            stiff = np.ascontiguousarray(mesh.helical.stiffness, dtype=np.float64)
            damp = np.ascontiguousarray(mesh.helical.damping, dtype=np.float64)
            ints[m, TAIL:TAIL + 4] = 12, stiff.shape[0], stiff.ctypes.data, damp.ctypes.data
            tables += [stiff, damp]
            floats[m, MAX_ENTRIES + 5] = proportional_damping(stiff, damp)
            factors = stiffness_factors(stiff) if floats[m, MAX_ENTRIES + 5] >= 0.0 else None
            if mesh.error_loads is not None:  # the unloaded error's loads over the error period
                errors = np.ascontiguousarray(mesh.error_loads, dtype=np.float64)
                ints[m, HELICAL_ERRORS:HELICAL_ERRORS + 2] = errors.shape[0], errors.ctypes.data
                floats[m, CONTACT] = mesh.table_pitch
                tables.append(errors)
            if mesh.nonlinear:  # the unilateral law per contact-line slice (errors in the slices) over the period
                slices = np.ascontiguousarray(mesh.slices, dtype=np.float64)
                errors = np.ascontiguousarray(mesh.slice_errors, dtype=np.float64)
                ints[m, HELICAL_CONTACT:HELICAL_CONTACT + 4] = (errors.shape[0], slices.shape[1], slices.ctypes.data,
                                                                errors.ctypes.data)
                floats[m, CONTACT] = mesh.table_pitch
                tables += [slices, errors]
            if factors is not None:  # K_j = L_j R_j^T of low rank: the law reads the factors
                ints[m, TAIL + 6:TAIL + 8] = factors.shape[3], factors.ctypes.data
                tables.append(factors)
                if mesh.error_loads is None and not mesh.nonlinear and factors.shape[3] == 2:  # rank 2 (measured)
                    slots_u, composed = composed_factors(factors, rows, ints[m, 2:2 + count], floats[m, :count])
                    ints[m, COMPOSED:COMPOSED + 3] = len(slots_u), composed.ctypes.data, slots_u.ctypes.data
                    tables += [composed, slots_u]
        holds.append(hold if mesh.kind == "spur" and mesh.nonlinear else None)
        ints[m, TAIL + 4] = PHASES[phase]
        ints[m, TAIL + 5] = addresses[mesh.pinion_hinge]
        floats[m, MAX_ENTRIES:MAX_ENTRIES + 5] = (mesh.pinion_radius, mesh.gear_radius,
                                                  mesh.table_pitch if mesh.kind == "spur" else mesh.base_pitch,
                                                  mesh.roll_speed, mesh.roll_offset)
    return PackedMeshes(ints[:len(system.meshes)], floats[:len(system.meshes)], tuple(tables), np.zeros((4, 12)),
                        tuple(holds))


def slot_sums(slots: np.ndarray, entry_rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct state ``slots`` (U,) of a mesh's selection entries and the entries' rows (E, k) summed per slot
    (U, k): the same sums over the entries, grouped by slot (equal to round-off)."""
    slots_u, column = np.unique(slots, return_inverse=True)
    sums = np.zeros((len(slots_u), entry_rows.shape[1]))
    np.add.at(sums, column, entry_rows)
    return np.ascontiguousarray(slots_u, dtype=np.int64), sums


def write_slot_rows(ints: np.ndarray, floats: np.ndarray, slots: np.ndarray, rows: np.ndarray) -> None:
    """Write a linear spur mesh's distinct state ``slots`` (U,) as its entries and their (U, 4) load rows at
    :data:`LOADS` into its blocks (a train mesh in rotated frames has 10-14 selection entries on 6-8 slots)."""
    if len(slots) > MAX_ENTRIES:
        raise ValueError(f"a spur mesh reading {len(slots)} state slots does not fit the block (at most {MAX_ENTRIES})")
    ints[1], ints[2:TAIL], floats[:MAX_ENTRIES], floats[LOADS:CONTACT] = len(slots), 0, 0.0, 0.0
    ints[2:2 + len(slots)] = slots
    floats[LOADS:LOADS + 4 * len(slots)] = np.ravel(rows)


def slot_rows(ints: np.ndarray, floats: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct state slots (U,) of a linear spur mesh's blocks and their (U, 4) load rows."""
    count = ints[1]
    return ints[2:2 + count].copy(), floats[LOADS:LOADS + 4 * count].reshape(count, 4).copy()


def composed_factors(factors: np.ndarray, rows: np.ndarray, slots: np.ndarray, coefficients: np.ndarray):
    """The distinct state slots U of a helical mesh's selection entries (mesh row, slot, coefficient) and its
    stiffness factors (P, 2, 12, r) composed with the selection S (12 x U): (P, 2, U, r) = S^T L_j, S^T R_j, so that
    the loads on the slots are -sum_j w_j (S^T L_j) (S^T R_j)^T (q + beta q') over the slots' own coordinates
    (the same K_j = L_j R_j^T, summed in another order: equal to round-off)."""
    slots_u, selection_t = slot_sums(slots, coefficients[:, None] * np.eye(12)[rows])
    composed = np.einsum("ua,jsak->jsuk", selection_t, factors)
    return slots_u, np.ascontiguousarray(composed)


@numba.njit(cache=True, inline="always")
def composed_factor_loads(factors: np.ndarray, slots: np.ndarray, phase: float, q: np.ndarray, q_rate: np.ndarray,
                          beta: float, out: np.ndarray) -> None:
    """Add -K(s) (q + beta q') over the mesh's own state ``slots`` (U) to ``out``, K blended linearly at ``phase``
    from the (P, 2, U, 2) rank-2 factors composed with the selection (:func:`composed_factors`)."""
    j0, j1, w = periodic_cell(phase, factors.shape[0])
    a0, a1, b0, b1 = 0.0, 0.0, 0.0, 0.0
    for u in range(slots.shape[0]):
        x = q[slots[u]] + beta * q_rate[slots[u]]
        a0 += factors[j0, 1, u, 0] * x
        a1 += factors[j0, 1, u, 1] * x
        b0 += factors[j1, 1, u, 0] * x
        b1 += factors[j1, 1, u, 1] * x
    a0, a1, b0, b1 = (1.0 - w) * a0, (1.0 - w) * a1, w * b0, w * b1
    for u in range(slots.shape[0]):
        out[slots[u]] -= (factors[j0, 0, u, 0] * a0 + factors[j0, 0, u, 1] * a1 + factors[j1, 0, u, 0] * b0
                          + factors[j1, 0, u, 1] * b1)


def coast_over_period(mesh) -> np.ndarray:
    """The coast-flank tables of a spur mesh with a contact law repeated over its error period (no coast errors)."""
    return np.tile(mesh.contact.coast, (1, 1, mesh.error_cycles))


def proportional_damping(stiffness: np.ndarray, damping: np.ndarray) -> float:
    """beta with damping = beta stiffness to round-off (the helical law's stiffness-proportional mesh damping), else -1:
    the compiled law then applies Q = -K (q + beta q') with half the table reads."""
    beta = float(np.vdot(damping, stiffness) / np.vdot(stiffness, stiffness))
    exact = np.abs(damping - beta * stiffness).max() <= 1e-13 * np.abs(damping).max()
    return beta if exact and beta >= 0.0 else -1.0


@numba.njit(cache=True, inline="always")
def apply_meshes(q: np.ndarray, q_rate: np.ndarray, clock: float, forced: float, out: np.ndarray, ints: np.ndarray,
                 floats: np.ndarray, work: np.ndarray) -> None:
    """Add the loads of every packed mesh at the state (``q``, ``q_rate``) and ``clock`` (s) to ``out``.

    Allocation-free; ``work`` is a (4, 12) scratch array. ``forced`` scales the unloaded-error excitation. The
    arrays must be contiguous (ValueError otherwise): inlined into compiled callers, this hands them to
    :func:`packed_mesh_loads` as ``carray`` views without a reference count, since numba's atomic reference counting
    of numpy array arguments costs about 100 ns per call (the lumped RK4 step of a spur pair 1.70 -> 1.25 us,
    bit-identical).
    """
    n, size = q.shape[0], out.shape[0]
    if q.strides[0] != 8 or q_rate.strides[0] != 8 or out.strides[0] != 8:
        raise ValueError("apply_meshes needs contiguous state arrays")
    packed_mesh_loads(carray(f64_at(q.ctypes.data), (n,)), carray(f64_at(q_rate.ctypes.data), (n,)), clock, forced,
                      carray(f64_at(out.ctypes.data), (size,)), carray(i64_at(ints.ctypes.data), ints.shape),
                      carray(f64_at(floats.ctypes.data), floats.shape), carray(f64_at(work.ctypes.data), (4, 12)))


@numba.njit(cache=True)
def packed_mesh_loads(q: np.ndarray, q_rate: np.ndarray, clock: float, forced: float, out: np.ndarray,
                      ints: np.ndarray, floats: np.ndarray, work: np.ndarray) -> None:
    """:func:`apply_meshes` on its arrays as given (a function of its own: the lumped kernels call it)."""
    inlined_mesh_loads(q, q_rate, clock, forced, out, ints, floats, work)


@numba.njit(cache=True, inline="always")
def inlined_mesh_loads(q: np.ndarray, q_rate: np.ndarray, clock: float, forced: float, out: np.ndarray,
                       ints: np.ndarray, floats: np.ndarray, work: np.ndarray) -> None:
    """The body of :func:`packed_mesh_loads`, inlined into the MuJoCo callback: a call of a compiled function with
    array arguments costs 18 or more ``NRT_incref``/``NRT_decref`` calls (null-checked, 13-20 ns per callback call
    on a ``carray``); inlined into the caller that builds the ``carray``s, numba's reference-count pruning removes
    them all."""
    if ints[0, GRIDDED] == 1:  # every mesh on one half-step grid (gearmj.mj.grid): the compact loop at grid times
        x = clock * floats[0, GRID_RATE]
        step = round(x)
        if abs(x - step) <= GRID_TOLERANCE:
            gridded_mesh_loads(q, q_rate, step, forced, out, ints, floats)
            return
    local, local_rate, loads = work[0], work[1], work[2]
    base, tail = MAX_ENTRIES, TAIL
    grid_rate, grid_length, step, index, on_grid = -1.0, 0, 0, 0, False  # the clock on a grid, found once per call
    for m in range(ints.shape[0]):
        count = ints[m, 1]
        r_bp, pitch = floats[m, base], floats[m, base + 2]
        if ints[m, tail + 4] == NOMINAL:
            roll, roll_rate = floats[m, base + 3] * clock + floats[m, base + 4], floats[m, base + 3]
        else:
            roll, roll_rate = r_bp * q[ints[m, tail + 5]] + floats[m, base + 4], r_bp * q_rate[ints[m, tail + 5]]
        linear = ints[m, tail + 6] == LINEAR
        if ints[m, 0] == SPUR and linear:  # delta along the slots' load rows, the loads back along them
            delta, delta_rate = slot_deflection(q, q_rate, ints, floats, m)
            if ints[m, GRID] > 0 and floats[m, GRID_RATE] != grid_rate:
                grid_rate, grid_length = floats[m, GRID_RATE], 0
                x = clock * grid_rate
                step = round(x)
                on_grid = abs(x - step) <= GRID_TOLERANCE
            if ints[m, GRID] > 0 and on_grid:  # the law at a grid time: one row, no blend
                if ints[m, GRID] != grid_length:
                    grid_length = ints[m, GRID]
                    index = step % grid_length
                row = carray(f64_at(ints[m, GRID + 1] + 8 * ints[m, GRID + 2] * index), (RATE_CONDENSED,))
                normal, friction, moment_p, moment_g = rate_condensed_loads(row, delta, delta_rate, forced)
            else:
                condensed = carray(f64_at(ints[m, tail + 2]), (ints[m, tail + 1], CONDENSED))
                normal, friction, moment_p, moment_g = blended_condensed(condensed, pitch, roll, roll_rate, delta,
                                                                         delta_rate, forced)
            add_slot_loads(out, ints, floats, m, normal, friction, moment_p, moment_g)
            continue
        if ints[m, COMPOSED] > 0:  # linear helical, factors composed with the selection: no gather or scatter
            slots_u = carray(i64_at(ints[m, COMPOSED + 2]), (ints[m, COMPOSED],))
            composed = carray(f64_at(ints[m, COMPOSED + 1]), (ints[m, tail + 1], 2, ints[m, COMPOSED], 2))
            composed_factor_loads(composed, slots_u, roll / pitch, q, q_rate, floats[m, base + 5], out)
            continue
        local[:] = 0.0
        local_rate[:] = 0.0
        for k in range(count):  # gather the 12 (helical) or 6 (spur) mesh coordinates through the selection entries
            row, at, c = ints[m, 2 + MAX_ENTRIES + k], ints[m, 2 + k], floats[m, k]
            local[row] += c * q[at]
            local_rate[row] += c * q_rate[at]
        samples, beta = ints[m, tail + 1], floats[m, base + 5]
        if ints[m, 0] == SPUR:  # a contact law (gearmj.mesh.contact) on the per-pair and coast tables
            tables = carray(f64_at(ints[m, tail + 9]), (7, ints[m, tail], samples))
            coast = carray(f64_at(ints[m, tail + 8]), (7, ints[m, tail + 7], samples))
            hold = carray(i64_at(ints[m, tail + 10]), (ints[m, tail] + ints[m, tail + 7],))
            blended_contact_loads(tables, coast, pitch, r_bp, floats[m, base + 1], floats[m, CONTACT + 1], roll,
                                  roll_rate, local, local_rate, forced, ints[m, tail + 6], floats[m, CONTACT],
                                  work[3], loads, hold)
            for k in range(count):
                out[ints[m, 2 + k]] += floats[m, k] * loads[ints[m, 2 + MAX_ENTRIES + k]]
            continue
        if ints[m, HELICAL_CONTACT] > 0:  # the unilateral helical law on its slice tables
            nodes, count_s = ints[m, HELICAL_CONTACT], ints[m, HELICAL_CONTACT + 1]
            slices = carray(f64_at(ints[m, HELICAL_CONTACT + 2]), (samples, count_s, SLICE_ROW))
            errors = carray(f64_at(ints[m, HELICAL_CONTACT + 3]), (nodes, count_s, 2))
            blended_slice_loads(slices, errors, roll / floats[m, CONTACT], roll_rate, local, local_rate, forced, loads)
            for k in range(count):
                out[ints[m, 2 + k]] += floats[m, k] * loads[ints[m, 2 + MAX_ENTRIES + k]]
            continue
        stiffness = carray(f64_at(ints[m, tail + 2]), (samples, 12, 12))
        if beta >= 0.0:  # C = beta K: the loads of K on q + beta q'
            for r in range(12):
                local[r] += beta * local_rate[r]
            if ints[m, tail + 6] > 0:
                factors = carray(f64_at(ints[m, tail + 7]), (samples, 2, 12, ints[m, tail + 6]))
                blended_helical_factor_loads(factors, roll / pitch, local, loads)
            else:
                blended_helical_stiffness_loads(stiffness, roll / pitch, local, loads)
        else:
            damping = carray(f64_at(ints[m, tail + 3]), (samples, 12, 12))
            blended_helical_loads(stiffness, damping, roll / pitch, local, local_rate, loads)
        if ints[m, HELICAL_ERRORS] > 0:  # the loads of the unloaded error over its period
            errors = carray(f64_at(ints[m, HELICAL_ERRORS + 1]), (ints[m, HELICAL_ERRORS], 2, 12))
            add_blended_error_loads(errors, roll / floats[m, CONTACT], roll_rate, forced, loads)
        for k in range(count):  # and scatter the loads back through the transposed selection
            out[ints[m, 2 + k]] += floats[m, k] * loads[ints[m, 2 + MAX_ENTRIES + k]]


@numba.njit(cache=True, inline="always")
def slot_deflection(q: np.ndarray, q_rate: np.ndarray, ints: np.ndarray, floats: np.ndarray,
                    m: int) -> tuple[float, float]:
    """(delta, delta') of linear spur mesh ``m`` along its slots' load rows; the slots index as unsigned integers
    (no negative-index wraparound: measured in ``rollout``)."""
    delta, delta_rate = 0.0, 0.0
    for k in range(ints[m, 1]):
        a, slot = floats[m, LOADS + 4 * k], numba.uint64(ints[m, 2 + k])
        delta -= a * q[slot]
        delta_rate -= a * q_rate[slot]
    return delta, delta_rate


@numba.njit(cache=True, inline="always")
def add_slot_loads(out: np.ndarray, ints: np.ndarray, floats: np.ndarray, m: int, normal: float, friction: float,
                   moment_p: float, moment_g: float) -> None:
    """Add linear spur mesh ``m``'s four loads to ``out`` along its slots' load rows."""
    for k in range(ints[m, 1]):
        at = LOADS + 4 * k
        out[numba.uint64(ints[m, 2 + k])] += (floats[m, at] * normal + floats[m, at + 1] * friction
                                              + floats[m, at + 2] * moment_p + floats[m, at + 3] * moment_g)


@numba.njit(cache=True, inline="always")
def gridded_mesh_loads(q: np.ndarray, q_rate: np.ndarray, step: int, forced: float, out: np.ndarray,
                       ints: np.ndarray, floats: np.ndarray) -> None:
    """:func:`inlined_mesh_loads` where every mesh is a linear spur mesh on one half-step grid (the flag
    :data:`GRIDDED`) and the clock is grid time ``step`` half steps: one row per mesh in a loop of its own (the
    4-planet set's warm call 262 -> 245 ns: less code around it)."""
    grid_length, index = 0, 0
    for m in range(ints.shape[0]):
        delta, delta_rate = slot_deflection(q, q_rate, ints, floats, m)
        if ints[m, GRID] != grid_length:
            grid_length = ints[m, GRID]
            index = step % grid_length
        row = carray(f64_at(ints[m, GRID + 1] + 8 * ints[m, GRID + 2] * index), (RATE_CONDENSED,))
        normal, friction, moment_p, moment_g = rate_condensed_loads(row, delta, delta_rate, forced)
        add_slot_loads(out, ints, floats, m, normal, friction, moment_p, moment_g)
