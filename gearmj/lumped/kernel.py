"""Compiled fixed-step RK4 on the physical coordinates of a system: the lumped engine's time integrator.

The state of one trajectory is z = (q, q') about the nominal motion; z' = (q', M^-1 (forced T - K0 q - C0 q'
+ Q_mesh(t, q, q'))) with the diagonal mass M, the constant springs K0, C0 as sparse rows (cost linear in their
number) and the mesh loads of :func:`gearmj.system.compiled.apply_meshes` evaluated at every RK4 stage time --
the function and the stage times MuJoCo's callback uses, so the two engines take the same steps. Several
trajectories (columns of a monodromy matrix) run at once; ``forced`` (0 or 1 per trajectory) scales the constant
torques and the unloaded-error excitation. A run-up adds a command held over each step (a speed servo's command
times its gain, or a drive torque) along a fixed direction, as MuJoCo holds a control over its RK4 step, and reads
the mesh phase from the pinion hinge (``phase="actual"``: the coordinates are then absolute rotations).

A train with a turning planet carrier is integrated with its rigid rotation held at the nominal speed, as the
relative coordinates of shooting and HBM assume (He's ideal brake, which takes up the friction loss): the loads
lose their component along the rigid rotation r, f <- f - (r.f) M r / (r.M r) (d'Alembert), because the carrier
frame's Coriolis and centripetal terms would otherwise let a drift of that rotation act back on the vibration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from gearmj.errors import ModelError
from gearmj.lumped.integrate import _axpy, store
from gearmj.system import TrainSystem
from gearmj.system.compiled import MAX_ENTRIES, PackedMeshes, apply_meshes, pack_meshes
from gearmj.system.matrices import constant_matrices


@dataclass(frozen=True)
class KernelSystem:
    """The arrays the kernel reads: 1/M, K0 and C0 in CSR form, constant torques, packed meshes."""

    system: TrainSystem
    inverse_mass: np.ndarray
    stiffness: tuple[np.ndarray, np.ndarray, np.ndarray]   # CSR (indptr, indices, data)
    damping: tuple[np.ndarray, np.ndarray, np.ndarray]
    torques: np.ndarray
    meshes: PackedMeshes
    hold: tuple[np.ndarray, np.ndarray]                    # (r, M r / r.M r), empty without a turning carrier

    @property
    def size(self) -> int:
        return self.system.size


def _csr(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows, cols = np.nonzero(matrix)
    indptr = np.searchsorted(rows, np.arange(matrix.shape[0] + 1)).astype(np.int64)
    return indptr, cols.astype(np.int64), np.ascontiguousarray(matrix[rows, cols])


def kernel_system(system: TrainSystem, phase: str = "nominal", torques: np.ndarray | None = None, basis=None
                  ) -> KernelSystem:
    """Pack ``system`` for the kernel; ``phase`` as :func:`gearmj.system.compiled.pack_meshes`, ``torques`` (n,)
    replaces the system's constant loads (a run-up's base loads); ``basis``: its ready reduction, if the caller has
    it (the rigid rotation of a turning carrier)."""
    stiffness, damping = constant_parts(system)
    torques = system.lumped_loads if torques is None else torques
    return KernelSystem(system, 1.0 / system.mass, _csr(stiffness), _csr(damping), np.asarray(torques, dtype=float),
                        _packed(system, phase), rigid_hold(system, basis))


#: the last system's constant springs and dampers (:func:`constant_parts`): [system, (K0, C0)]
_LAST_CONSTANTS: list = []


def constant_parts(system: TrainSystem) -> tuple[np.ndarray, np.ndarray]:
    """:func:`gearmj.system.matrices.constant_matrices` of ``system``, kept for the last system (the kernel's packing
    and the Magnus map's coefficients of one shooting read them both); not to be modified."""
    if not (_LAST_CONSTANTS and _LAST_CONSTANTS[0] is system):
        _LAST_CONSTANTS[:] = [system, constant_matrices(system)]
    return _LAST_CONSTANTS[1]


#: the last packing of linear spur meshes (:func:`_packed`): (the fields it read, the packing)
_LAST_PACKING: list = []


def same_array(a: np.ndarray, b: np.ndarray) -> bool:
    """``a`` and ``b`` are the same array or equal in shape and every entry."""
    return a is b or (a.shape == b.shape and np.array_equal(a, b))


def _packed(system: TrainSystem, phase: str) -> PackedMeshes:
    """:func:`gearmj.system.compiled.pack_meshes` of ``system``, or, when its meshes are linear spur meshes that
    differ from the last packed ones only in roll speed (the systems of a speed sweep: equal tables and selections),
    the last packing with the roll speeds replaced (the only speed the packing holds; tables and slot rows are
    shared)."""
    if phase != "nominal" or not system.meshes or not all(mesh.kind == "spur" and not mesh.nonlinear
                                                          for mesh in system.meshes):
        return pack_meshes(system, phase=phase)
    fields = [(mesh.tables, mesh.selection, mesh.indices, mesh.pinion_radius, mesh.gear_radius, mesh.table_pitch,
               mesh.roll_offset, mesh.pinion_hinge) for mesh in system.meshes]
    if _LAST_PACKING and len(_LAST_PACKING[0]) == len(fields) and all(
            same_array(a[0], b[0]) and same_array(a[1], b[1]) and a[2:] == b[2:]
            for a, b in zip(_LAST_PACKING[0], fields)):
        last = _LAST_PACKING[1]
        floats = last.floats.copy()
        floats[:, MAX_ENTRIES + 3] = [mesh.roll_speed for mesh in system.meshes]
        return PackedMeshes(last.ints, floats, last.tables, np.zeros_like(last.work), last.holds)
    packing = pack_meshes(system, phase=phase)
    _LAST_PACKING[:] = [fields, packing]
    return packing


def rigid_hold(system: TrainSystem, basis=None) -> tuple[np.ndarray, np.ndarray]:
    """(r, M r / r.M r) of the rigid rotation r for a train with a turning planet carrier (module docstring), else
    two empty arrays."""
    if not any(part.turning for part in system.planetary):
        return np.zeros(0), np.zeros(0)
    from gearmj.system import reduction

    rigid = (reduction(system) if basis is None else basis).rigid
    weighted = system.mass * rigid
    return rigid, weighted / (rigid @ weighted)


@numba.njit(cache=True)
def _rate(t, z, forced, out, inverse_mass, kp, ki, kv, cp, ci, cv, torques, hold_r, hold_w, ints, floats, work,
          direction, command):
    """out = z' for every trajectory (row of z); the loads ``torques`` + ``command`` ``direction`` are scaled by
    ``forced``."""
    n = inverse_mass.shape[0]
    for col in range(z.shape[0]):
        q = z[col, :n]
        q_rate = z[col, n:]
        acc = out[col, n:]
        for a in range(n):
            out[col, a] = q_rate[a]
            value = forced[col] * (torques[a] + command * direction[a])
            for p in range(kp[a], kp[a + 1]):
                value -= kv[p] * q[ki[p]]
            for p in range(cp[a], cp[a + 1]):
                value -= cv[p] * q_rate[ci[p]]
            acc[a] = value
        apply_meshes(q, q_rate, t, forced[col], acc, ints, floats, work)
        if hold_r.shape[0]:  # the rigid rotation held at the nominal speed (module docstring)
            along = 0.0
            for a in range(n):
                along += hold_r[a] * acc[a]
            for a in range(n):
                acc[a] -= along * hold_w[a]
        for a in range(n):
            acc[a] *= inverse_mass[a]


@numba.njit(cache=True)
def _rk4(inverse_mass, kp, ki, kv, cp, ci, cv, torques, hold_r, hold_w, ints, floats, work, t0, h, steps, z0, forced,
         stride, direction, commands):
    out = np.empty((steps // stride + 1,) + z0.shape)
    z = z0.copy()
    store(out[0], z)
    k1, k2, k3, k4, trial = np.empty_like(z), np.empty_like(z), np.empty_like(z), np.empty_like(z), np.empty_like(z)
    for step in range(steps):
        t = t0 + step * h
        c = commands[step] if commands.shape[0] else 0.0
        _rate(t, z, forced, k1, inverse_mass, kp, ki, kv, cp, ci, cv, torques, hold_r, hold_w, ints, floats, work,
              direction, c)
        _axpy(z, 0.5 * h, k1, trial)
        _rate(t + 0.5 * h, trial, forced, k2, inverse_mass, kp, ki, kv, cp, ci, cv, torques, hold_r, hold_w, ints,
              floats, work, direction, c)
        _axpy(z, 0.5 * h, k2, trial)
        _rate(t + 0.5 * h, trial, forced, k3, inverse_mass, kp, ki, kv, cp, ci, cv, torques, hold_r, hold_w, ints,
              floats, work, direction, c)
        _axpy(z, h, k3, trial)
        _rate(t + h, trial, forced, k4, inverse_mass, kp, ki, kv, cp, ci, cv, torques, hold_r, hold_w, ints, floats,
              work, direction, c)
        for a in range(z.shape[0]):
            for b in range(z.shape[1]):
                z[a, b] += (h / 6.0) * (k1[a, b] + 2.0 * k2[a, b] + 2.0 * k3[a, b] + k4[a, b])
        if (step + 1) % stride == 0:
            store(out[(step + 1) // stride], z)
    return out


def propagate(kernel: KernelSystem, z0: np.ndarray, forced: np.ndarray, steps: int, h: float, t0: float = 0.0,
              stride: int = 1, integrator: str = "rk4", command: tuple[np.ndarray, np.ndarray] | None = None
              ) -> np.ndarray:
    """Propagate the trajectories ``z0`` (m, 2n) for ``steps`` steps of ``h`` s from ``t0``; returns the states every
    ``stride`` steps, (steps // stride + 1, m, 2n). ``integrator = "scipy"``: DOP853 on the same equations.
    ``command`` = (direction (n,), values (steps,)): the load values[k] direction during step k (rk4 only)."""
    z0 = np.ascontiguousarray(np.atleast_2d(z0), dtype=float)
    forced = np.ascontiguousarray(forced, dtype=float)
    args = (kernel.inverse_mass, *kernel.stiffness, *kernel.damping, kernel.torques, *kernel.hold, kernel.meshes.ints,
            kernel.meshes.floats, kernel.meshes.work)
    if integrator == "rk4":
        direction, values = (np.zeros(kernel.size), np.zeros(0)) if command is None else command
        if values.shape[0] not in (0, steps):
            raise ModelError(f"a run-up command needs one value per step ({steps}), got {values.shape[0]}.")
        return _rk4(*args, t0, h, steps, z0, forced, stride, np.ascontiguousarray(direction, dtype=float),
                    np.ascontiguousarray(values, dtype=float))
    if integrator != "scipy" or command is not None:
        raise ModelError(f"integrator = {integrator!r} is not one of rk4, scipy (a run-up: rk4).")
    from scipy.integrate import solve_ivp

    out = np.empty_like(z0)

    def rhs(t, y):
        _rate(t, y.reshape(z0.shape), forced, out, *args, np.zeros(kernel.size), 0.0)
        return out.ravel().copy()

    times = t0 + h * np.arange(0, steps + 1, stride)
    shortest = min(mesh.period / (mesh.cycle.positions if mesh.cycle is not None else mesh.helical.stiffness.shape[0])
                   for mesh in kernel.system.meshes)  # the law has kinks at every table node
    sol = solve_ivp(rhs, (t0, t0 + steps * h), z0.ravel(), method="DOP853", t_eval=times, rtol=1e-10,
                    atol=1e-14 * max(1.0, float(np.abs(z0).max())), max_step=shortest)
    if not sol.success:
        raise ModelError(f"solve_ivp failed: {sol.message}")
    return sol.y.T.reshape((len(times),) + z0.shape)
