"""The mesh loads of a compiled system in plain Python/numpy: the reference the compiled law is tested against.

:func:`reference_loads` evaluates every mesh law of a :class:`gearmj.system.model.TrainSystem` the slow, obvious way
(the same tables, blended in numpy); :func:`gearmj.system.compiled.apply_meshes` (both engines' compiled law) and the
MuJoCo Python reference callback (:mod:`gearmj.mj.callback`) are checked against it.
"""

from __future__ import annotations

import numpy as np

from gearmj.mesh.contact import blended_contact_loads
from gearmj.mesh.helical_contact import blended_slice_loads
from gearmj.mesh.spur import mesh_loads, periodic_cell
from gearmj.system.compiled import coast_over_period


def reference_loads(system, q: np.ndarray, q_rate: np.ndarray, clock: float, roll: dict | None = None,
                    holds: dict | None = None) -> np.ndarray:
    """The mesh loads on the coordinates (n,) in plain Python/numpy: the reference :func:`apply_meshes` is tested
    against (spur: :func:`gearmj.mesh.spur.mesh_loads` at the two table positions, blended; a spur mesh with a
    contact law: :func:`gearmj.mesh.contact.blended_contact_loads`; helical: the tables blended). ``roll`` maps mesh
    names to (s, ds/dt) (default: the nominal phase at ``clock``); ``holds`` mesh names to held contact modes (as
    :attr:`PackedMeshes.holds`; default: the rule)."""
    out = np.zeros(system.size)
    for mesh in system.meshes:
        local = mesh.selection @ q[list(mesh.indices)]
        local_rate = mesh.selection @ q_rate[list(mesh.indices)]
        s, rate = (roll or {}).get(mesh.name, (mesh.roll_speed * clock + mesh.roll_offset, mesh.roll_speed))
        if mesh.nonlinear and mesh.kind == "helical":
            loads = np.zeros(12)
            blended_slice_loads(mesh.slices, mesh.slice_errors, s / mesh.table_pitch, rate, local, local_rate, 1.0,
                                loads)
            np.add.at(out, list(mesh.indices), mesh.selection.T @ loads)
            continue
        if mesh.nonlinear:
            loads, sums = np.zeros(6), np.zeros(4)
            blended_contact_loads(mesh.tables, coast_over_period(mesh), mesh.table_pitch, mesh.pinion_radius,
                                  mesh.gear_radius, mesh.contact.pressure_angle, s, rate, local, local_rate, 1.0,
                                  mesh.contact.law, mesh.contact.gap, sums, loads,
                                  (holds or {}).get(mesh.name, np.zeros(0, dtype=np.int64)))
            np.add.at(out, list(mesh.indices), mesh.selection.T @ loads)
            continue
        if mesh.kind == "spur":
            tables = mesh.tables
            ds = mesh.table_pitch / tables.shape[2]
            j0, j1, w = periodic_cell(s / mesh.table_pitch, tables.shape[2])
            below, above = (mesh_loads(tables, mesh.table_pitch, mesh.pinion_radius, mesh.gear_radius, j * ds, rate,
                                       local, local_rate) for j in (j0, j1))
        else:
            j0, j1, w = periodic_cell(s / mesh.base_pitch, mesh.helical.stiffness.shape[0])
            below, above = (-(mesh.helical.stiffness[j] @ local + mesh.helical.damping[j] @ local_rate)
                            for j in (j0, j1))
        loads = (1.0 - w) * below + w * above
        if mesh.kind == "helical" and mesh.error_loads is not None:
            e0, e1, v = periodic_cell(s / mesh.table_pitch, mesh.error_loads.shape[0])
            loads = loads + np.array([1.0, rate]) @ ((1.0 - v) * mesh.error_loads[e0] + v * mesh.error_loads[e1])
        np.add.at(out, list(mesh.indices), mesh.selection.T @ loads)
    return out
