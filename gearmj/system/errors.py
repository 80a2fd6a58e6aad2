"""Manufacturing errors in the mesh law of a system: eps_i(s) of every pair over the error period (docs/orders.md).

The deviations of each gear (``[pinion.errors]``, ``[gear.<name>.errors]``, :mod:`gearmj.deviations`) give the
unloaded transmission error eps_i(s) of every tooth pair (He 2.9); :func:`mesh_law_tables` tiles a mesh's one-cycle
tables over the mesh cycles after which eps_i repeats (:func:`gearmj.deviations.error_period`: the hunting period
lcm(z_p, z_g) when both gears have tooth-to-tooth errors or runout) and fills the ERROR and ERROR_SLOPE rows. Both
engines then read the law at the roll distance since the start of that period (:attr:`SystemMesh.table_pitch`).

Tooth numbering in a train. Teeth are numbered in the order they enter the mesh, tooth 0 entering at s = 0 of the
gear's first mesh (the one that drives it, else the first in the file). A gear in a second mesh (an idler) enters
it with another tooth: the tooth k touching there at t = 0 follows from the tooth angles of the layout
(:mod:`gearmj.model.layout`), tooth j standing j pitches behind tooth 0 against the rotation. Its runout phase is
the rotation at which the eccentricity most closes the first mesh; the second mesh closes along another direction
(+LOA for a pinion, -LOA for a gear), reached after a rotation by the angle between the two directions.

The 12-DOF helical law (:func:`helical_law_errors`) takes eps at every quadrature point of its contact lines: line i of
cycle c belongs to the same tooth pair as spur row i (line n enters at the corner (L_XA, +W/2) at s = 0, as spur row n
enters at A), and the lead slope and misalignment, linear in z, load the face ends unequally
(:func:`gearmj.mesh.helical.error_loads`).
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

from gearmj.errors import AssumptionWarning
from gearmj.deviations import (GearDeviations, error_period, extend_tables, gear_deviations, mesh_errors, pair_error,
                               tooth_pairs)
from gearmj.geometry.helical import helical_geometry
from gearmj.geometry.spur import SpurGeometry
from gearmj.mesh.helical import HelicalMeshTables, error_loads, line_quadrature
from gearmj.mesh.spur import STIFFNESS, MeshCycle
from gearmj.model.layout import first_tooth_angles, to_world_angle
from gearmj.model.train import GearTrain, MeshPart


def gear_label(train: GearTrain, gear: str) -> str:
    """The model-file prefix of a gear: ``pinion`` / ``gear`` in a pair file, ``gear.<name>`` in a train file."""
    return gear if train.pair is not None else f"gear.{gear}"


def first_mesh(train: GearTrain, gear: str) -> MeshPart:
    """The mesh in which ``gear``'s tooth 0 is placed: the one that drives it, else the first that has it."""
    meshes = [m for m in train.meshes.values() if gear in (m.pinion, m.gear)]
    return next((m for m in meshes if m.gear == gear), meshes[0])


def closing_direction(mesh: MeshPart, gear: str) -> float:
    """World angle of the direction in which a plus-material offset of ``gear`` closes ``mesh``: along the LOA
    (from the pinion towards the gear) for the pinion, against it for the gear."""
    return mesh.angle + (0.0 if gear == mesh.pinion else math.pi)


def tooth_phase(train: GearTrain, mesh: MeshPart, geom: SpurGeometry, gear: str) -> tuple[int, float]:
    """(k, shift): the tooth of ``gear`` that enters ``mesh`` at s = 0 and the rotation (rad) to add to its runout
    phase there (module docstring); (0, 0) in the gear's first mesh with s_0 = 0."""
    role = 0 if gear == mesh.pinion else 1
    circles = geom.pinion if role == 0 else geom.gear
    spin = train.shaft_of(gear).spin
    touching = to_world_angle(first_tooth_angles(geom, geom.L_XA + mesh.roll_offset)[role], mesh.angle, mesh.mirrored)
    pitches = spin * (train.tooth_angles[gear] - touching) * circles.teeth / (2.0 * math.pi)
    k = int(round(pitches)) % circles.teeth
    turn = spin * (closing_direction(mesh, gear) - closing_direction(first_mesh(train, gear), gear))
    return k, turn + mesh.roll_offset / circles.base_radius


def mesh_deviations(train: GearTrain, mesh: MeshPart, geom: SpurGeometry) -> tuple[GearDeviations, GearDeviations]:
    """The deviations of the mesh's pinion and gear, renumbered and phased for this mesh (module docstring)."""
    pair = mesh.pair
    result = []
    for gear, model in ((mesh.pinion, pair.pinion), (mesh.gear, pair.gear)):
        dev = gear_deviations(model.errors, model.teeth, pair.normal_module, model.teeth * pair.transverse_module,
                              model.face_width, gear_label(train, gear))
        k, shift = tooth_phase(train, mesh, geom, gear)
        if k or shift:
            dev = dataclasses.replace(dev, tooth_position=np.roll(dev.tooth_position, -k),
                                      runout_phase=dev.runout_phase + shift)
        result.append(dev)
    return result[0], result[1]


def face_load_factor(mesh: MeshPart, geom: SpurGeometry, pinion: GearDeviations, gear: GearDeviations,
                     mean_stiffness: float) -> float:
    """ISO 6336-1 K_Hbeta of the lead slopes and misalignments of both gears: with x = F_betay c_gamma / (F_m / b),
    1 + x / 2 while the whole face carries (x <= 2) and sqrt(2 x) once part of it lifts off (x > 2; the two meet at
    K_Hbeta = 2). F_betay = |f_Hb,p + f_Hb,g + (phi_p + phi_g) b| is the mesh misalignment across the common face b,
    c_gamma = k_mean / b and F_m = T_p / r_bp (docs/orders.md, section 12)."""
    face = min(mesh.pair.pinion.face_width, mesh.pair.gear.face_width)
    gap = abs(pinion.lead_slope + gear.lead_slope + (pinion.misalignment + gear.misalignment) * face)
    load = mesh.pair.operating.torque / geom.pinion.base_radius
    if load <= 0:
        return math.inf if gap > 0 else 1.0
    x = gap * mean_stiffness / face / (load / face)
    return 1.0 + x / 2.0 if x <= 2.0 else math.sqrt(2.0 * x)


def warn_face_load(mesh: MeshPart, factor: float, helical: bool) -> None:
    """Say when the lead deviations leave the model: ignored by the transverse (dof 1, 6) law, or, in the 12-DOF law,
    so large that part of the face would lift off (K_Hbeta > 2), which the linear law lets pull instead (the
    unilateral law of :mod:`gearmj.mesh.helical_contact` lets it lift)."""
    if factor == 1.0:
        return
    if not helical:
        warnings.warn(f"mesh {mesh.name}: lead_slope and misalignment change the load across the face (K_Hbeta = "
                      f"{factor:.3g}, ISO 6336-1), not the transmission error of the transverse model; they are left "
                      "out here (solver.dof 12 of a helical pair takes them).", AssumptionWarning, stacklevel=3)
    elif factor > 2.0 and mesh.pair.mesh.contact == "linear":
        warnings.warn(f"mesh {mesh.name}: lead_slope and misalignment give a face load factor K_Hbeta = {factor:.3g} "
                      "> 2 (ISO 6336-1, partial contact): part of the face would lift off, which the linear 12-DOF law does not model "
                      "(that part pulls; mesh.contact = \"unilateral\" lets it lift).", AssumptionWarning, stacklevel=3)


def has_errors(mesh: MeshPart) -> bool:
    """True when a gear of the mesh has an ``errors`` table."""
    return mesh.pair.pinion.errors is not None or mesh.pair.gear.errors is not None


def mesh_law_tables(train: GearTrain, mesh: MeshPart, geom: SpurGeometry, cycle: MeshCycle
                    ) -> tuple[np.ndarray, int] | None:
    """The spur law tables (7, pairs, cycles P) with eps_i over the error period and that period in mesh cycles, or
    None when the mesh's gears have no deviations."""
    if not has_errors(mesh):
        return None
    pinion, gear = mesh_deviations(train, mesh, geom)
    warn_face_load(mesh, face_load_factor(mesh, geom, pinion, gear, float(cycle.tables[STIFFNESS].sum(axis=0).mean())),
                   False)
    errors = mesh_errors(geom, pinion, gear, cycle.positions, error_period(pinion, gear))
    if not np.any(errors.error) and not np.any(errors.error_slope):
        return None
    return extend_tables(cycle.tables, errors), errors.cycles


def helical_law_errors(train: GearTrain, mesh: MeshPart, geom: SpurGeometry, tables: HelicalMeshTables
                       ) -> tuple[np.ndarray, int] | None:
    """The error loads (cycles P, 2, 12) of the 12-DOF helical law (:func:`gearmj.mesh.helical.error_loads`) on the
    P table nodes per cycle of ``tables`` over the error period, and that period in mesh cycles; None without
    deviations (module docstring)."""
    slices = slice_errors(train, mesh, geom, tables.stiffness.shape[0], tables.mean_stiffness)
    if slices is None:
        return None
    roll, _, error, slope, cycles = slices
    return error_loads(mesh.pair, tables, roll, error, slope), cycles


def slice_errors(train: GearTrain, mesh: MeshPart, geom: SpurGeometry, positions: int, mean_stiffness: float,
                 warn: bool = True, **rule):
    """(in-cycle roll (N,), quadrature, eps, d eps / ds (pairs, N, points), cycles) of the transverse unloaded error
    at the quadrature points of :func:`gearmj.mesh.helical.line_quadrature` (Gauss ``rule``: its ``nodes``, ``weights``)
    at the N = cycles ``positions`` nodes of the error period; None without deviations. ``warn``: the face load
    factor's warning (once per mesh; ``mean_stiffness`` N/m the mesh's c_gamma b)."""
    if not has_errors(mesh):
        return None
    pinion, gear = mesh_deviations(train, mesh, geom)
    if warn:
        warn_face_load(mesh, face_load_factor(mesh, geom, pinion, gear, mean_stiffness), True)
    cycles = error_period(pinion, gear)
    helical = helical_geometry(mesh.pair)
    roll = np.arange(cycles * positions) * (geom.base_pitch / positions)
    # the lines at the in-cycle roll: np.mod(roll, base_pitch) rounds some cycle starts to just below a base pitch,
    # which shifts the line order by one against the tooth pairs of tooth_pairs
    cycle_roll = np.tile(roll[:positions], cycles)
    quad = line_quadrature(helical, cycle_roll, **rule)
    teeth = [np.repeat(t, positions, axis=1)[..., None] for t in tooth_pairs(pinion.teeth, gear.teeth, helical.pairs,
                                                                               cycles)]
    error, slope = pair_error(geom, pinion, gear, teeth[0], teeth[1], roll[None, :, None], quad.x, quad.z,
                              helical.face_width)
    error, slope = np.broadcast_to(error, quad.x.shape), np.broadcast_to(slope, quad.x.shape)
    if not np.any(error) and not np.any(slope):
        return None
    return cycle_roll, quad, error, slope, cycles
