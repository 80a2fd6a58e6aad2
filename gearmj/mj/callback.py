"""Mesh-force callback (``mujoco.set_mjcb_passive``): the mesh laws of a system as generalized forces.

MuJoCo calls the passive-force callback at every step and, with RK4, at every stage with that stage's state.
For each mesh of an attached :class:`~gearmj.system.TrainSystem` the callback gathers the mesh coordinates from
``qpos``/``qvel`` (joint values: the hinge angles carry the nominal rotation, which the laws cancel exactly, He
2.17 and 6.4), takes the mesh phase from the clock joint (nominal: s = r_bp Omega_p t + s_0, the LTV model) or
from the pinion hinge (actual: s = r_bp phi_p + s_0), evaluates the law and adds the loads to ``qfrc_passive``.

Two implementations: the compiled path, a numba ``cfunc`` that finds the ``mjData`` in a process-wide registry
and inlines :func:`gearmj.system.compiled.inlined_mesh_loads` -- the body of the function the lumped RK4 steps
with -- on the data's arrays through their addresses; and the Python reference :class:`PythonMeshForce`
(:func:`gearmj.system.reference_loads.reference_loads`). The callback is process-global; every entry is keyed by the
``mjData*`` address, so the callback does nothing for a model that was not attached (the guard). A system with
planetary sets goes through the map between its joints and its coordinates (:mod:`gearmj.mj.frames`).
:func:`attach` returns a handle; keep it alive while the data is stepped.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import weakref
from pathlib import Path

import mujoco
import numba
import numpy as np
from llvmlite import binding as llvm
from llvmlite import ir
from numba import carray, types
from numba.core.extending import intrinsic

from gearmj.mj.builder import CLOCK_JOINT
from gearmj.mj.frames import FrameMap, fold_frames, frame_map, mapped_meshes
from gearmj.mj.grid import attach_grids
from gearmj.system import TrainSystem
from gearmj.system.compiled import ACTUAL, FLOAT_BLOCK, INT_BLOCK, PHASES, f64_at, i64_at, pack_meshes
from gearmj.system.compiled import inlined_mesh_loads
from gearmj.system.reference_loads import reference_loads

# registry row: mjData*, qpos*, qvel*, qfrc_passive*, nq, nv, meshes, int block*, float block*, work*, clock address,
# and for a system with planetary sets (gearmj.mj.frames; n = 0 otherwise): n, addresses*, speeds*, mapped*, E,
# targets*, sources*, terms*, hold rows, hold*, state*, J, hold slots* (the hold's J nonzero columns and their slots)
_ROW = 24
_CAPACITY = 64

#: the process-wide registry rows; compiled code finds them through the linker symbol below, so the
#: cfunc holds no process-specific constant and numba can cache it
_ROWS = np.zeros((_CAPACITY, _ROW), dtype=np.int64)
_ROWS_ADDRESS = ctypes.c_int64(_ROWS.ctypes.data)
_SYMBOL = "gearmj_mj_mesh_callback_registry"
llvm.add_symbol(_SYMBOL, ctypes.addressof(_ROWS_ADDRESS))


@intrinsic
def _registry_address(typingctx):
    """The address of the registry rows, read through the external symbol ``_SYMBOL``."""
    sig = types.intp()

    def codegen(context, builder, signature, args):
        variable = builder.module.globals.get(_SYMBOL)
        if variable is None:
            variable = ir.GlobalVariable(builder.module, ir.IntType(64), name=_SYMBOL)
            variable.linkage = "external"
        return builder.load(variable)
    return sig, codegen


@numba.njit(cache=True)
def _dispatch(registry_addr: int, data_addr: int) -> None:
    """Find ``data_addr`` in the registry and apply its meshes; do nothing for other models (the guard)."""
    registry = carray(i64_at(registry_addr), (_CAPACITY, _ROW))
    for row in range(_CAPACITY):
        r = registry[row]
        if r[0] == data_addr:
            qpos, qvel = carray(f64_at(r[1]), (r[4],)), carray(f64_at(r[2]), (r[5],))
            qfrc = carray(f64_at(r[3]), (r[5],))
            ints, floats = carray(i64_at(r[7]), (r[6], INT_BLOCK)), carray(f64_at(r[8]), (r[6], FLOAT_BLOCK))
            work = carray(f64_at(r[9]), (4, 12))
            if r[11] == 0:
                inlined_mesh_loads(qpos, qvel, qpos[r[10]], 1.0, qfrc, ints, floats, work)  # apply_meshes' body
            else:
                n, count = r[11], r[15]
                mapped_meshes(qpos, qvel, qfrc, qpos[r[10]], carray(i64_at(r[12]), (n,)), carray(f64_at(r[13]), (n,)),
                              carray(i64_at(r[14]), (n,)), carray(i64_at(r[16]), (count,)),
                              carray(i64_at(r[17]), (count,)), carray(f64_at(r[18]), (count, 4)),
                              carray(f64_at(r[20]), (r[19], r[22])), carray(i64_at(r[23]), (r[22],)), ints, floats,
                              work, carray(f64_at(r[21]), (4, max(n, count))))
            return


def _passive(model_addr, data_addr):
    """The compiled ``mjcb_passive`` (``const mjModel*``, ``mjData*``): :func:`passive_callback` compiles it."""
    _dispatch(_registry_address(), data_addr)


@functools.cache
def passive_callback():
    """The ``cfunc`` of :func:`_passive`, compiled on first use -- or loaded from numba's cache, which a fresh install
    does not have yet (:func:`callback_cached`)."""
    return numba.cfunc(types.void(types.intp, types.intp), cache=True)(_passive)


def callback_cached() -> bool:
    """Whether numba's cache holds the compiled callback; if not, its first use compiles it (about half a minute
    on a 2-core machine, once after install)."""
    from numba.core.caching import FunctionCache

    return Path(FunctionCache(_passive)._cache_file._index_path).exists()


class PythonMeshForce:
    """The Python reference callback for one MjData (:func:`gearmj.system.reference_loads.reference_loads`)."""

    def __init__(self, system: TrainSystem, addresses: np.ndarray, clock: int, phase: int) -> None:
        self.system, self.addresses, self.clock, self.phase = system, addresses, clock, phase
        self.frames = frame_map(system)
        self.holds = {m.name: np.full(m.cycle.tables.shape[1] + m.contact.coast.shape[1], -1, dtype=np.int64)
                      for m in system.meshes if m.nonlinear and m.kind == "spur"}

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        q, q_rate = data.qpos[self.addresses], data.qvel[self.addresses]
        if self.frames is not None:
            data.qfrc_passive[self.addresses] += mapped_reference(self.system, self.frames, q, q_rate,
                                                                  float(data.qpos[self.clock]))
            return
        roll = None
        if self.phase == ACTUAL:
            roll = {m.name: (m.pinion_radius * q[m.pinion_hinge] + m.roll_offset, m.pinion_radius * q_rate[m.pinion_hinge])
                    for m in self.system.meshes}
        data.qfrc_passive[self.addresses] += reference_loads(self.system, q, q_rate, float(data.qpos[self.clock]), roll,
                                                             self.holds)


def mapped_reference(system: TrainSystem, frames: FrameMap, q_mj: np.ndarray, q_mj_rate: np.ndarray,
                     clock: float) -> np.ndarray:
    """The loads on the joints (system order) of a system with planetary sets, in numpy: the reference of
    :func:`gearmj.mj.frames.mapped_meshes` (q = T q_mj, loads T^T Q with the rigid rotation held)."""
    speeds = system.speeds
    vib, vib_rate = q_mj - speeds * clock, q_mj_rate - speeds
    t, t_rate = frames.matrices(clock, system.size)
    q, q_rate = t @ vib, t @ vib_rate + t_rate @ vib
    loads = reference_loads(system, q, q_rate, clock)
    if frames.hold.shape[0]:
        r, weighted, stiffness, damping = frames.hold
        loads -= (r @ loads - stiffness @ q - damping @ q_rate) * weighted
    return t.T @ loads


class _Registry:
    """Process-wide table of attached MjData and the callback currently installed."""

    def __init__(self) -> None:
        self.rows = _ROWS
        self.keep: dict[int, object] = {}  # row -> packed blocks that must stay alive
        self.python: dict[int, PythonMeshForce] = {}  # mjData* -> Python reference handler

    def python_callback(self, model, data) -> None:
        handler = self.python.get(data._address)
        if handler is not None:
            handler(model, data)
        else:
            _dispatch(int(self.rows.ctypes.data), data._address)

    @contextlib.contextmanager
    def suspended(self):
        """No callback inside the block: compiling a model runs the passive stage on an internal mjData, which a
        Python callback cannot receive (MuJoCo then fails with "Python exception raised")."""
        mujoco.set_mjcb_passive(None)
        try:
            yield
        finally:
            self.install()

    def install(self) -> None:
        if self.python:
            mujoco.set_mjcb_passive(self.python_callback)
        elif self.keep:
            mujoco.set_mjcb_passive(passive_callback().ctypes)
        else:
            mujoco.set_mjcb_passive(None)

    def add_compiled(self, data: mujoco.MjData, packed, clock: int, mapped=None, grids=()) -> int:
        """Register ``data`` with its packed meshes; ``mapped``: (addresses, speeds, FrameMap) of a system with
        planetary sets (its meshes then packed on the system's coordinates); ``grids``: arrays the blocks point to
        (:func:`gearmj.mj.grid.attach_grids`)."""
        free = np.flatnonzero(self.rows[:, 0] == 0)
        if not len(free):
            raise RuntimeError(f"more than {_CAPACITY} MuJoCo gear models attached at once")
        row = int(free[0])
        extra = [0] * (_ROW - 11)
        keep = [packed, *grids]
        if mapped is not None:
            addresses, speeds, frames = mapped
            scratch = np.zeros((4, max(len(addresses), len(frames.targets))))
            slots = np.flatnonzero(np.any(frames.hold != 0.0, axis=0))  # the hold skips exact zeros: bit-identical
            arrays = [np.ascontiguousarray(a) for a in (addresses.astype(np.int64), speeds.astype(float), frames.mapped,
                                                          frames.targets, frames.sources, frames.terms,
                                                          frames.hold[:, slots], scratch, slots.astype(np.int64))]
            keep += arrays
            ad, sp, mp, tg, so, te, ho, st, hs = (a.ctypes.data for a in arrays)
            extra = [len(addresses), ad, sp, mp, len(frames.targets), tg, so, te, frames.hold.shape[0], ho, st,
                     len(slots), hs]
        self.keep[row] = keep
        self.rows[row] = [data._address, data.qpos.ctypes.data, data.qvel.ctypes.data, data.qfrc_passive.ctypes.data,
                          len(data.qpos), len(data.qvel), len(packed.ints), packed.ints.ctypes.data,
                          packed.floats.ctypes.data, packed.work.ctypes.data, clock] + extra
        return row

    def remove(self, address: int, row: int | None) -> None:
        self.python.pop(address, None)
        if row is not None:
            self.rows[row] = 0
            self.keep.pop(row, None)
        self.install()


REGISTRY = _Registry()


class MeshForceHandle:
    """Keeps an attached callback entry alive; :meth:`detach` (or garbage collection of the data) ends it.
    ``holds`` maps the names of the meshes with a contact law to their held contact modes (int64, drive then coast
    pairs, -1: the rule decides; :mod:`gearmj.mj.events` writes them); empty for a system with planetary sets."""

    def __init__(self, data: mujoco.MjData, row: int | None, holds: dict[str, np.ndarray] | None = None) -> None:
        self._finalizer = weakref.finalize(data, REGISTRY.remove, data._address, row)
        self.holds = holds or {}

    def detach(self) -> None:
        self._finalizer()


def joint_addresses(model: mujoco.MjModel, names) -> np.ndarray:
    """qpos addresses of the joints ``names`` (hinges and slides: equal to their dof addresses)."""
    result = []
    for name in names:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise KeyError(f"joint {name!r} is not in the model")
        result.append(int(model.jnt_qposadr[jid]))
    return np.array(result, dtype=np.int64)


def attach(model: mujoco.MjModel, data: mujoco.MjData, system: TrainSystem, phase: str = "nominal",
           compiled: bool = True) -> MeshForceHandle:
    """Apply the mesh forces of ``system`` to ``data`` from now on (and to no other MjData).

    ``phase`` is ``"nominal"`` (s from the clock joint, the LTV model) or ``"actual"`` (s from the pinion hinge).
    ``compiled=False`` uses the Python reference callback.
    """
    addresses = joint_addresses(model, [c.name for c in system.coordinates])
    clock = int(joint_addresses(model, [CLOCK_JOINT])[0])
    frames = frame_map(system)
    holds = {}
    if compiled and frames is not None:  # the meshes read the system's coordinates gathered from the joints
        packed = pack_meshes(system, None, phase)
        turned = fold_frames(packed, system, frames) if PHASES[phase] != ACTUAL else None  # the constant part folded
        row = REGISTRY.add_compiled(data, packed, clock, (addresses, system.speeds, turned or frames),
                                    attach_grids(packed, model.opt.timestep / 2))
    elif compiled:
        packed = pack_meshes(system, addresses, phase)
        row = REGISTRY.add_compiled(data, packed, clock, grids=attach_grids(packed, model.opt.timestep / 2))
        holds = {m.name: hold for m, hold in zip(system.meshes, packed.holds) if hold is not None}
    else:
        handler = PythonMeshForce(system, addresses, clock, PHASES[phase])
        REGISTRY.python[data._address] = handler
        row = None
        holds = handler.holds if frames is None else {}
    REGISTRY.install()
    return MeshForceHandle(data, row, holds)
