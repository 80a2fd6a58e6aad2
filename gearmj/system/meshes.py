"""The meshes of a system: each mesh's law and the map from the train's coordinates to its mesh coordinates.

Gear kinematics. A gear at axial offset p from its shaft's reference point moves with the shaft: world
translation (u_x + p theta_y, u_y - p theta_x, u_z), rocking (theta_x, theta_y), and spins with its station
hinge. Mesh frame. The 3-D mesh frame (x, y in the world plane, z = x cross y) is the proper rotation
blockdiag(F, det F) of the world for the 2-D frame F of :func:`gearmj.model.train.mesh_frame` (det F = -1 for a
mirrored frame, whose z is -world z): translations and rocking angles alike are rotated by it, x_m = F^T x_w
in the plane and z_m = det F z_w; the spin coordinates are along each gear's nominal rotation in either frame.
The mesh coordinates are then (theta_p, theta_g, x_p, x_g, y_p, y_g) for the spur law (:mod:`gearmj.mesh.spur`)
and (x, y, z, tx, ty, tz) of pinion then gear for the 12-DOF helical law (:mod:`gearmj.mesh.helical`).
"""

from __future__ import annotations

import numpy as np

from gearmj.errors import ModelError
from gearmj.geometry.spur import spur_geometry
from gearmj.mesh.contact import MeshContact, contact_law, mesh_contact
from gearmj.mesh.helical import helical_mesh_tables, static_stiffness
from gearmj.mesh.helical_contact import SLICE_RULE, slice_tables
from gearmj.mesh.spur import mesh_cycle
from gearmj.model.train import GearTrain, MeshPart
from gearmj.system.errors import helical_law_errors, mesh_law_tables, slice_errors
from gearmj.system.model import SystemMesh

#: world rows of a gear's kinematics: translations, rocking, spin
GEAR_ROWS = ("x", "y", "z", "tx", "ty", "spin")


def gear_jacobian(train: GearTrain, gear: str, index: dict[str, int], size: int) -> np.ndarray:
    """(6, n) world (x, y, z, tx, ty, spin) of ``gear`` from the coordinates (module docstring)."""
    shaft = train.shaft_of(gear)
    p = train.gear_positions[gear] - shaft.axial_reference
    station = next(s for s in shaft.stations if gear in s)
    jac = np.zeros((6, size))

    def put(row: str, name: str, value: float) -> None:
        if name in index:
            jac[GEAR_ROWS.index(row), index[name]] += value

    for axis in ("x", "y", "z", "tx", "ty"):
        put(axis, f"{shaft.name}_{axis}", 1.0)
    put("x", f"{shaft.name}_ty", p)
    put("y", f"{shaft.name}_tx", -p)
    put("spin", f"{station[0]}_rot", 1.0)
    return jac


def mesh_selection(mesh: MeshPart, pinion: np.ndarray, gear: np.ndarray, helical: bool) -> np.ndarray:
    """(6 | 12, n) mesh coordinates from the gear Jacobians (module docstring)."""
    frame = mesh.frame
    det = float(np.linalg.det(frame))

    def local(jac: np.ndarray) -> np.ndarray:
        plane, tilt = frame.T @ jac[0:2], frame.T @ jac[3:5]
        return np.vstack([plane, det * jac[2:3], tilt, jac[5:6]])  # x, y, z, tx, ty, tz in the mesh frame

    lp, lg = local(pinion), local(gear)
    if helical:
        return np.vstack([lp, lg])
    return np.vstack([lp[5], lg[5], lp[0], lg[0], lp[1], lg[1]])


def system_mesh(train: GearTrain, mesh: MeshPart, dof: int, index: dict[str, int], size: int, stiffness=None,
                cycle=None, laws: bool = True) -> SystemMesh:
    """The :class:`SystemMesh` of ``mesh``: the 12-DOF helical law for a helical pair at ``dof`` 12, else the spur
    law (of the transverse section, for a helical pair below dof 12). ``stiffness`` (a MeshStiffness) or ``cycle``
    (a MeshCycle) skip the static analysis; ``laws=False`` leaves the law out (a scene needs the bodies only)."""
    pair = mesh.pair
    geom = spur_geometry(pair)
    helical = dof == 12 and pair.is_helical
    full = mesh_selection(mesh, gear_jacobian(train, mesh.pinion, index, size),
                          gear_jacobian(train, mesh.gear, index, size), helical)
    indices = tuple(int(j) for j in np.flatnonzero(np.abs(full).sum(axis=0)))
    if not laws:
        law = {"cycle": None, "helical": None}
    elif helical:
        if pair.mesh.contact == "backlash":
            raise ModelError(f"mesh.contact = 'backlash' (mesh {mesh.name}): the 12-DOF helical law has no coast "
                             "flanks; allowed there: linear, unilateral (backlash: solver.dof 1 or 6).")
        tables = helical_mesh_tables(pair, stiffness=static_stiffness(pair) if stiffness is None else stiffness)
        law = {"cycle": None, "helical": tables}
        errors = helical_law_errors(train, mesh, geom, tables)
        if errors is not None:
            law |= {"error_loads": errors[0], "error_cycles": errors[1]}
        # the slices of the contact lines apart: the unilateral law's, the linear law's check of face tension
        law |= dict(zip(("slices", "slice_errors"), helical_slices(train, mesh, geom, tables)))
        if pair.mesh.contact != "linear":
            law |= {"contact": MeshContact(pair.mesh.contact, contact_law(pair.mesh.contact), 0.0,
                                           np.zeros((7, 0, 1)), geom.operating_pressure_angle)}
    else:
        cycle = mesh_cycle(pair, geom, stiffness) if cycle is None else cycle
        law = {"cycle": cycle, "helical": None,
               "contact": mesh_contact(pair.mesh.contact, pair.mesh.backlash, cycle.tables, geom)}
        extended = mesh_law_tables(train, mesh, geom, cycle)
        if extended is not None:  # a contact law reads eps_i of these tables too (the coast flanks have none)
            law |= {"error_tables": extended[0], "error_cycles": extended[1]}
    speed = pair.operating.speed
    hinge = {g: index[f"{next(s for s in train.shaft_of(g).stations if g in s)[0]}_rot"] for g in (mesh.pinion, mesh.gear)}
    return SystemMesh(mesh.name, "helical" if helical else "spur", mesh.pinion, mesh.gear, pair, indices,
                      np.ascontiguousarray(full[:, list(indices)]), period=geom.mesh_period(speed),
                      roll_speed=geom.pinion.base_radius * speed, roll_offset=mesh.roll_offset,
                      base_pitch=geom.base_pitch, pinion_radius=geom.pinion.base_radius,
                      gear_radius=geom.gear.base_radius, pinion_hinge=hinge[mesh.pinion], gear_hinge=hinge[mesh.gear],
                      frame=mesh.frame, **law)


def helical_slices(train: GearTrain, mesh: MeshPart, geom, tables) -> tuple[np.ndarray, np.ndarray]:
    """The slice rows (one mesh cycle) and slice errors (the error period; one cycle without errors) of the 12-DOF
    helical contact law (:func:`gearmj.mesh.helical_contact.slice_tables`) on the nodes of ``tables``."""
    errors = slice_errors(train, mesh, geom, tables.stiffness.shape[0], tables.mean_stiffness, warn=False,
                          **SLICE_RULE)
    if errors is None:
        return slice_tables(mesh.pair, tables)
    return slice_tables(mesh.pair, tables, errors[2], errors[3])
