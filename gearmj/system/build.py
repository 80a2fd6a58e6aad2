"""Compile a :class:`~gearmj.model.train.GearTrain` into a :class:`~gearmj.system.model.TrainSystem`.

Inertias. A station hinge carries its gears' polar inertias, plus on a shaft's first station the shaft's own
polar inertia, a rigid drive rotor (drive inertia without a coupling) and the loads' inertias. A shaft slide
carries the shaft's and all its gears' masses; its rocking, the shaft's own diametral inertia plus each gear's
J_d + m p^2 about the reference point (J_d: ``diametral_inertia`` or the thin disc J/2 + m b^2/12); the rocking is
not coupled to the translation through the gears' offsets (the bodies of He's 12-DOF model sit on the gear).

Bearings (He 2.13-2.16, 6.25-6.35). A bearing at axial offset p acts on u_x + p theta_y and u_y - p theta_x (and
u_z, theta_x, theta_y); a shaft's bending stiffness K_S (He 2.5) is in series with its bearings, each bearing's
stiffness scaled by K_S / (K_S + sum k). Damping: the shaft's support in one direction gets 2 zeta sqrt(K m)
(K the sum over its bearings, m the mass or rocking inertia it carries), shared in proportion to stiffness.
Torsion and couplings: 2 zeta sqrt(k J_a J_b / (J_a + J_b)) of the two stations (the motor coupling: of the
rotor and the train's inertia reflected to the input shaft).
"""

from __future__ import annotations

import math

import numpy as np

from gearmj.errors import ModelError
from gearmj.geometry.spur import spur_geometry
from gearmj.mesh.helical import diametral_inertia
from gearmj.mesh.supports import series
from gearmj.model.train import GearTrain
from gearmj.system.meshes import system_mesh
from gearmj.system.model import (Coordinate, GearBody, Period, RotorBody, ShaftBody, Spring, StationBody,
                                 TrainSystem)
from gearmj.system.outputs import output_rows
from gearmj.system.planetary import compile_set, set_coordinates, set_outputs
from gearmj.system.period import common_period

DOF_CHOICES = (1, 6, 12)
#: translation and rocking axes of a shaft in the models of each dof
AXES = {1: (), 6: ("x", "y"), 12: ("x", "y", "z", "tx", "ty")}
MOTOR = "motor_rot"


def station_name(shaft, station: tuple[str, ...]) -> str:
    """The hinge of a station: ``<first gear>_rot`` (``<shaft>_rot`` for a gearless shaft)."""
    return f"{station[0] if station else shaft.name}_rot"


def compile_system(train: GearTrain, dof: int | None = None, *, stiffness: dict | None = None,
                   cycles: dict | None = None, laws: bool = True) -> TrainSystem:
    """The system of ``train`` in the model class ``dof`` (default ``solver.dof``): 1 torsional only, 6 planar
    (x, y and spins), 12 spatial (with z and rocking; the helical meshes with the 12-DOF law).

    ``stiffness`` / ``cycles`` map mesh names to a ready :class:`gearmj.stiffness.MeshStiffness` /
    :class:`gearmj.mesh.MeshCycle` (sweeps that keep the load). ``laws=False``: the bodies, coordinates and springs
    without the mesh laws' static analysis (a scene; not for the engines).
    """
    dof = train.solver.dof if dof is None else dof
    if dof not in DOF_CHOICES:
        raise ModelError(f"solver.dof = {dof} is not one of 1, 6, 12.")
    if train.planetary and dof == 1:
        raise ModelError(f"solver.dof = 1: the planetary set {next(iter(train.planetary))!r} needs the translations of "
                         "its members and planets (dof 6; a torsional model would need rigid planet pins).")
    if dof == 12 and not any(m.pair.is_helical for m in train.meshes.values()) and not any(
            p.pset.helix is not None for p in train.planetary.values()):
        if not train.meshes:
            raise ModelError("solver.dof = 12: the train has no helical mesh (planetary sets are planar); use dof 6.")
        pair = train.reference_mesh.pair
        raise ModelError(f"pair.helix_angle = {pair.pair.helix_angle:.6g} rad: the 12-DOF helical model needs a helix "
                         "angle > 0 (use solver.dof = 6 for spur gears).")
    for name, mesh in train.meshes.items():
        if not mesh.pair.operating.speed > 0:
            raise ModelError(f"operating.speed = {mesh.pair.operating.speed:.6g} rad/s must be positive (mesh {name}).")
    coordinates, extra = _rotations(train)
    coordinates = set_coordinates(train, coordinates + _translations(train, dof), dof)
    index = {c.name: i for i, c in enumerate(coordinates)}
    size = len(coordinates)
    springs = _bearings(train, coordinates, index) + _torsion(train, coordinates, index)
    torques = np.zeros(size)
    drive_at = _drive_index(train, index)
    torques[drive_at] += train.drive.torque
    for load in train.loads.values():
        at = index[station_name(train.shafts[load.shaft], train.shafts[load.shaft].stations[0])]
        torques[at] -= load.torque
        if load.torque_per_speed > 0:
            springs.append(Spring(f"load_{load.name}", "load", (at,), (1.0,), 0.0, load.torque_per_speed, True))
    meshes = [system_mesh(train, mesh, dof, index, size, (stiffness or {}).get(name), (cycles or {}).get(name),
                          laws) for name, mesh in train.meshes.items()]
    stations = {s.name: index[station_name(s, s.stations[0])] for s in train.shafts.values()}
    sets = []
    for name, part in train.planetary.items():
        record, own_springs, own_meshes = compile_set(train, part, coordinates, stations, (stiffness or {}).get(name),
                                                      laws, dof)
        sets.append(record)
        springs += own_springs
        meshes += own_meshes
    if any(part.turning for part in sets) and any(spring.ground for spring in springs):
        raise ModelError(f"planetary.{next(p.name for p in sets if p.turning)}: a speed drive or a speed-dependent "
                         "load with a turning carrier is not supported (the set's frame turns at the nominal carrier "
                         "speed, which the lumped model holds); use a constant drive and load torque.")
    period = (common_period(train, meshes[0].period, tuple(mesh.error_cycles for mesh in meshes)) if meshes else
              Period(None, (), "no mesh laws (a scene)"))
    meshes = tuple(_with_cycles(mesh, n) for mesh, n in zip(meshes, period.cycles))
    outputs = output_rows(train, coordinates, springs, meshes) | set_outputs(sets, coordinates, springs)
    shafts, rotors = _bodies(train, coordinates, extra)
    return TrainSystem(train.name, dof, tuple(coordinates), tuple(springs), meshes, torques, outputs, shafts, rotors,
                       period, train.single_pair, tuple(sets))


def _with_cycles(mesh, cycles: int):
    from dataclasses import replace

    return replace(mesh, cycles=cycles)


def _rotations(train: GearTrain) -> tuple[list[Coordinate], dict[str, float]]:
    """Station hinges (and the motor rotor) with their inertias; ``extra``: the inertia beyond the gears."""
    drive = train.drive
    rigid_rotor = drive.coupling_stiffness is None
    coordinates, extra = [], {}
    for shaft in train.shafts.values():
        for k, station in enumerate(shaft.stations):
            name = station_name(shaft, station)
            more = 0.0
            if k == 0:
                more = shaft.polar_inertia + sum(load.inertia for load in train.loads.values() if load.shaft == shaft.name)
                more += drive.inertia if rigid_rotor and shaft.name == drive.shaft else 0.0
            extra[name] = more
            inertia = sum(train.gears[g].polar_inertia for g in station) + more
            coordinates.append(Coordinate(name, "hinge", "spin", inertia, shaft.speed))
    if not rigid_rotor:
        if not drive.inertia > 0:
            raise ModelError(f"drive.inertia = {drive.inertia!r}: a motor on a coupling needs a positive rotor inertia.")
        coordinates.append(Coordinate(MOTOR, "hinge", "spin", drive.inertia, train.shafts[drive.shaft].speed))
    return coordinates, extra


def _carried(train: GearTrain, shaft) -> tuple[float, float]:
    """Translating mass and rocking inertia of a shaft (module docstring)."""
    mass = shaft.mass + sum(train.gears[g].mass for g in shaft.gears)
    tilt = shaft.diametral_inertia + sum(
        diametral_inertia(train.gears[g]) + train.gears[g].mass * (train.gear_positions[g] - shaft.axial_reference) ** 2
        for g in shaft.gears)
    return mass, tilt


def _support(train: GearTrain, shaft) -> dict[str, list[tuple[str, float]]]:
    """Per axis, the (bearing, stiffness) of the shaft's bearings with He 2.5 bending in series (module docstring)."""
    bearings = [b for b in train.bearings.values() if b.shaft == shaft.name]
    result = {}
    for axis, column in (("x", 0), ("y", 1), ("z", 2), ("tx", 3), ("ty", 3)):
        values = [(b.name, b.stiffness[column]) for b in bearings]
        if axis in ("x", "y") and values and not math.isinf(shaft.bending_stiffness):
            total = sum(k for _, k in values)
            rigid = [name for name, k in values if math.isinf(k)]
            if rigid:
                values = [(name, shaft.bending_stiffness / len(rigid) if name in rigid else 0.0) for name, _ in values]
            else:
                scale = series(shaft.bending_stiffness, total) / total
                values = [(name, k * scale) for name, k in values]
        result[axis] = values
    return result


def _translations(train: GearTrain, dof: int) -> list[Coordinate]:
    """The shaft slides and rocking hinges that are not rigid (axis outer, shaft inner)."""
    coordinates = []
    for axis in AXES[dof]:
        for shaft in train.shafts.values():
            support = _support(train, shaft)
            stiffness = [k for _, k in support[axis]]
            if not shaft.gears or not stiffness or any(math.isinf(k) for k in stiffness):
                continue
            if axis in ("tx", "ty"):
                lateral = support["y" if axis == "tx" else "x"]
                offsets = [train.bearings[name].position - shaft.axial_reference for name, _ in lateral]
                if any(math.isinf(k) for _, k in lateral) and any(p != 0 for p in offsets):
                    continue  # a rigid lateral bearing off the reference point holds the rocking too
            mass, tilt = _carried(train, shaft)
            coordinates.append(Coordinate(f"{shaft.name}_{axis}", "hinge" if axis.startswith("t") else "slide", axis,
                                          tilt if axis.startswith("t") else mass))
    return coordinates


def _bearings(train: GearTrain, coordinates: list[Coordinate], index: dict[str, int]) -> list[Spring]:
    springs = []
    for shaft in train.shafts.values():
        support = _support(train, shaft)
        for axis in ("x", "y", "z", "tx", "ty"):
            own = f"{shaft.name}_{axis}"
            if own not in index:
                continue
            total = sum(k for _, k in support[axis])
            carried = coordinates[index[own]].inertia
            for name, k in support[axis]:
                bearing = train.bearings[name]
                p = bearing.position - shaft.axial_reference
                row = {index[own]: 1.0}
                twin = {"x": (f"{shaft.name}_ty", p), "y": (f"{shaft.name}_tx", -p)}.get(axis)
                if twin is not None and twin[0] in index and p != 0:
                    row[index[twin[0]]] = twin[1]
                damping = 2 * bearing.damping_ratio * math.sqrt(total * carried) * k / total if total > 0 else 0.0
                springs.append(Spring(f"{name}_{axis}", "bearing", tuple(row), tuple(row.values()), k, damping,
                                      part=name, axis=axis))
    return springs


def _torsion(train: GearTrain, coordinates: list[Coordinate], index: dict[str, int]) -> list[Spring]:
    """Shaft segments, couplings, the motor coupling and the speed servo."""
    def pair_spring(name, kind, a, b, k, ratio, reduced=None):
        ja, jb = coordinates[a].inertia, coordinates[b].inertia
        reduced = ja * jb / (ja + jb) if reduced is None else reduced
        return Spring(name, kind, (a, b), (1.0, -1.0), k, 2 * ratio * math.sqrt(k * reduced))

    springs = []
    for shaft in train.shafts.values():
        names = [station_name(shaft, s) for s in shaft.stations]
        suffix = len(shaft.segment_stiffness) > 1
        for k, (a, b, stiffness) in enumerate(zip(names, names[1:], shaft.segment_stiffness)):
            springs.append(pair_spring(f"{shaft.name}_twist{k + 1 if suffix else ''}", "torsion", index[a], index[b],
                                       stiffness, shaft.torsional_damping_ratio))
    for coupling in train.couplings.values():
        a, b = (index[station_name(train.shafts[s], train.shafts[s].stations[0])] for s in coupling.shafts)
        springs.append(pair_spring(coupling.name, "coupling", a, b, coupling.stiffness, coupling.damping_ratio))
    drive = train.drive
    if MOTOR in index:
        shaft = train.shafts[drive.shaft]
        at = index[station_name(shaft, shaft.stations[0])]
        reflected = sum(c.inertia * (c.speed / shaft.speed) ** 2 for c in coordinates
                        if c.axis == "spin" and c.name != MOTOR)
        rotor = coordinates[index[MOTOR]].inertia
        springs.append(pair_spring("motor_coupling", "coupling", index[MOTOR], at, drive.coupling_stiffness,
                                   drive.coupling_damping_ratio, rotor * reflected / (rotor + reflected)))
        if drive.type == "speed":
            springs.append(Spring("motor_servo", "servo", (index[MOTOR],), (1.0,), 0.0, drive.speed_gain, True))
    return springs


def _bodies(train: GearTrain, coordinates: list[Coordinate], extra: dict[str, float]):
    """The bodies of the builders and scenes (:class:`ShaftBody`, :class:`RotorBody`)."""
    names = {c.name for c in coordinates}
    circles = {}
    for mesh in train.meshes.values():
        geom = spur_geometry(mesh.pair)
        for gear, c, sign in ((mesh.pinion, geom.pinion, -1.0), (mesh.gear, geom.gear, 1.0)):
            circles.setdefault(gear, (c, geom.reference_pressure_angle, sign * mesh.pair.pair.helix_angle))
    members = {f"{p.members[m].shaft}" for p in train.planetary.values() for m in p.members
               if p.members[m].shaft is not None and math.isinf(p.members[m].joint_stiffness)}
    shafts = []
    for shaft in train.shafts.values():
        if shaft.name in members:  # the set's body carries this gearless shaft's hinge
            continue
        stations = []
        for station in shaft.stations:
            gears = tuple(GearBody(g, circles[g][0], circles[g][1], train.gears[g].face_width, circles[g][2],
                                   train.gears[g].mass, train.gears[g].polar_inertia,
                                   diametral_inertia(train.gears[g]), train.gear_positions[g], train.tooth_angles[g])
                          for g in station)
            name = station_name(shaft, station)
            stations.append(StationBody(name, gears, extra[name], shaft.spin))
        _, tilt = _carried(train, shaft)
        shafts.append(ShaftBody(shaft.name, shaft.position, shaft.axial_reference, shaft.mass,
                                tuple(f"{shaft.name}_{a}" for a in "xyz" if f"{shaft.name}_{a}" in names),
                                tuple(f"{shaft.name}_{a}" for a in ("tx", "ty") if f"{shaft.name}_{a}" in names), tilt,
                                tuple(stations)))
    rotors = ()
    if MOTOR in names:
        shaft = train.shafts[train.drive.shaft]
        radius = min((circles[g][0].root_radius for g in shaft.gears), default=0.02) / 2
        width = max((train.gears[g].face_width for g in shaft.gears), default=0.02)
        rotors = (RotorBody(MOTOR, train.drive.inertia, shaft.position, shaft.axial_reference - 4 * width, shaft.spin,
                            radius),)
    return tuple(shafts), rotors


def drive_hinge(train: GearTrain, system: TrainSystem) -> int:
    """The coordinate the drive acts on: the motor rotor on its coupling, else the drive shaft's first station."""
    return _drive_index(train, {c.name: j for j, c in enumerate(system.coordinates)})


def _drive_index(train: GearTrain, index: dict[str, int]) -> int:
    shaft = train.shafts[train.drive.shaft]
    return index[MOTOR] if MOTOR in index else index[station_name(shaft, shaft.stations[0])]
