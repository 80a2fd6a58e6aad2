"""Resolve a parsed train file: connectivity, speeds, static torques, placement, tooth phases, drive defaults.

Kinematics. The drive shaft turns clockwise in the world (about -z, as a pair's pinion); along a mesh the
speeds scale with r_bp / r_bg and the sense reverses; a coupling keeps both. The parts must form a tree
rooted at the drive shaft (a closed loop of meshes and couplings is refused, as is a part that the drive
does not reach).

Static torques (He's LTV setting, frictionless): a shaft must deliver the torque of its own loads plus,
for each mesh it drives, the gear's demand times r_bp / r_bg, plus the demand behind each coupling. One
load may omit its torque: it then takes what the drive torque leaves. Every mesh's pinion must be the
driving gear (the power flows from pinion to gear).
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque

import numpy as np

from gearmj.errors import ModelError
from gearmj.geometry.spur import spur_geometry
from gearmj.model.blank import with_blank_gears
from gearmj.model.layout import check_collisions, gear_offset, roll_offset, tooth_angles
from gearmj.model.planetary import FORWARD, SUN_SHARE, held_member, planetary_part, speed_ratio
from gearmj.model.train import (BearingPart, CouplingPart, DrivePart, GearTrain, LoadPart, MeshPart, ShaftPart,
                                mesh_frame, mesh_pair)
from gearmj.model.train_checks import check_references, check_values
from gearmj.model.train_schema import TrainFile

#: defaults of the speed drive's motor (as for a pair's --drive motor)
MOTOR_INERTIA_RATIO = 10.0  # rotor inertia / inertia of the input shaft's gears
COUPLING_FREQUENCY_RATIO = 0.25  # coupling natural frequency / first mesh frequency


def resolve_train(file: TrainFile) -> GearTrain:
    """The :class:`GearTrain` of a parsed train file (module docstring); ModelError names the part at fault."""
    check_values(file)
    check_references(file)
    def pairs(file: TrainFile) -> dict:
        return {name: mesh_pair(name, mesh, file.gear, 1.0, 1.0, file.operating.oil_temperature, file.solver,
                                file.damping.bearing_ratio, file.name, file.source)
                for name, mesh in file.mesh.items()}

    provisional = pairs(file)
    gears = with_blank_gears(file.gear, ((m.pinion, m.gear, provisional[n]) for n, m in file.mesh.items()))
    if gears != file.gear:  # masses and inertias left out: from the blanks (gearmj.model.blank)
        file = dataclasses.replace(file, gear=gears)
        provisional = pairs(file)
    geoms = {name: spur_geometry(pair) for name, pair in provisional.items()}
    shaft_of = {g: s for s, shaft in file.shaft.items() for g in shaft.gears}
    order, parent, loops = _tree(file, shaft_of)
    omega = _speeds(file, shaft_of, geoms, order, parent)
    _check_loops(loops, omega, geoms, file.planetary)
    torques = _static_torques(file, shaft_of, geoms, order, parent)
    positions = _positions(file, shaft_of, geoms, order, parent, omega)
    meshes, teeth = {}, {}
    for kind, name in (edge for edge in (parent[s] for s in order[1:]) if edge[0] == "mesh"):
        mesh = file.mesh[name]
        shaft_p = shaft_of[mesh.pinion]
        speed = abs(omega[shaft_p])
        pair = dataclasses.replace(provisional[name], operating=dataclasses.replace(
            provisional[name].operating, torque=torques[name], speed=speed))
        part = MeshPart(name, mesh.pinion, mesh.gear, pair, mesh.angle, omega[shaft_p] > 0)
        known = [g for g in (mesh.pinion, mesh.gear) if g in teeth]
        if known:
            part = dataclasses.replace(part, roll_offset=roll_offset(part, geoms[name], known[0], teeth[known[0]]))
        teeth |= {g: a for g, a in tooth_angles(part, geoms[name]).items() if g not in teeth}
        meshes[name] = part
    meshes = {name: meshes[name] for name in file.mesh}  # file order: the first mesh is the reference
    sets = {}
    for name, given in file.planetary.items():  # FORWARD's input on the load side: the set runs backwards
        first, _ = _ends(name, given)
        direction = -1 if parent[first] == ("planetary", name) else 1
        # the sense of the sun's static torque: FORWARD's input turns along it (the sun) or against it (the carrier)
        along = 1.0 if held_member(name, given) != "sun" else -1.0
        sets[name] = planetary_part(name, given, torques[f"planetary.{name}"], abs(omega[first]),
                                    along * direction * (1.0 if omega[first] > 0 else -1.0),
                                    tuple(float(v) for v in positions[first]), file.operating.oil_temperature,
                                    direction)
    _check_geometry(file, shaft_of, geoms, positions, meshes, sets)
    turning = [name for name, part in sets.items() if part.fixed != "carrier"]
    if turning and (file.drive.type == "speed" or any(load.torque_per_speed > 0 for load in file.load.values())):
        raise ModelError(f"planetary.{turning[0]}: a speed drive or a speed-dependent load with a turning carrier is "
                         "not supported (the set's frame turns at the nominal carrier speed, which the lumped model "
                         "holds); use a constant drive and load torque.")
    shafts = {name: _shaft(name, shaft, file, positions[name], omega[name]) for name, shaft in file.shaft.items()}
    bearings = {name: BearingPart(name, b.shaft, shafts[b.shaft].axial_reference if b.position is None else b.position,
                                  (b.stiffness_x, b.stiffness_y, b.stiffness_z, b.tilt_stiffness),
                                  file.damping.bearing_ratio if b.damping_ratio is None else b.damping_ratio)
                for name, b in file.bearing.items()}
    couplings = {name: CouplingPart(name, tuple(c.shafts), c.stiffness, c.damping_ratio)
                 for name, c in file.coupling.items()}
    loads = {name: LoadPart(name, load.shaft, torques[f"load.{name}"], load.inertia, load.torque_per_speed)
             for name, load in file.load.items()}
    drive = _drive(file, torques["drive"], shafts, meshes, omega)
    return GearTrain(file.name or (file.source.stem if file.source else "gear train"), dict(file.gear),
                     {g: gear.position for g, gear in file.gear.items()}, teeth, shafts, bearings, meshes, couplings,
                     drive, loads, file.solver, file.damping, file.source, planetary=sets)


def _ends(name: str, given) -> tuple[str, str]:
    """The shafts of a set's FORWARD (input, output) members (:mod:`gearmj.model.planetary`)."""
    return tuple(getattr(given, m).shaft for m in FORWARD[held_member(name, given)])


def _edge_ratio(kind: str, name: str, geoms: dict, sets: dict) -> float:
    """Signed speed ratio (about world z) across an edge of the tree: a coupling 1, a mesh -r_bp / r_bg, a
    planetary set its output over its sun (:func:`gearmj.model.planetary.speed_ratio`)."""
    if kind == "coupling":
        return 1.0
    if kind == "planetary":
        given = sets[name]
        return float(speed_ratio(given.sun.teeth, given.ring.teeth, held_member(name, given)))
    return -geoms[name].pinion.base_radius / geoms[name].gear.base_radius


def _tree(file: TrainFile, shaft_of: dict) -> tuple[list[str], dict, list]:
    """Shafts in breadth-first order from the drive shaft, the (kind, name) edge that reached each, and the edges
    that close a loop."""
    edges = [("mesh", m, shaft_of[mesh.pinion], shaft_of[mesh.gear]) for m, mesh in file.mesh.items()]
    edges += [("coupling", c, *coupling.shafts) for c, coupling in file.coupling.items()]
    edges += [("planetary", p, *_ends(p, given)) for p, given in file.planetary.items()]
    order, parent, used, loops = [file.drive.shaft], {file.drive.shaft: None}, set(), []
    queue = deque(order)
    while queue:
        shaft = queue.popleft()
        for kind, name, a, b in edges:
            if shaft not in (a, b) or (kind, name) in used:
                continue
            used.add((kind, name))
            other = b if shaft == a else a
            if other in parent:
                loops.append((kind, name, a, b))
                continue
            parent[other] = (kind, name)
            order.append(other)
            queue.append(other)
    for s in file.shaft:
        if s not in parent:
            raise ModelError(f"shaft {s!r} is not connected to the drive shaft {file.drive.shaft!r} by meshes or "
                             "couplings.")
    return order, parent, loops


def _check_loops(loops: list, omega: dict, geoms: dict, sets: dict) -> None:
    """An edge that closes a loop: inconsistent speeds, or (consistent) a closed loop, which is not modelled."""
    for kind, name, a, b in loops:
        implied = omega[a] * _edge_ratio(kind, name, geoms, sets)
        rpm = 30 / math.pi
        if not math.isclose(implied, omega[b], rel_tol=1e-9):
            raise ModelError(f"inconsistent speeds: {kind}.{name} would turn shaft {b!r} at {implied * rpm:.6g} rpm, "
                             f"the other parts at {omega[b] * rpm:.6g} rpm (signed about world z).")
        raise ModelError(f"{kind}.{name} closes a loop of meshes and couplings (shaft {b!r} is reached twice); closed "
                         "loops are not supported.")


def _speeds(file, shaft_of, geoms, order, parent) -> dict[str, float]:
    """Signed nominal speed of every shaft about world z (the drive shaft turns clockwise), rad/s."""
    omega = {file.drive.shaft: -file.drive.speed}
    for shaft in order[1:]:
        kind, name = parent[shaft]
        if kind == "coupling":
            other = next(s for s in file.coupling[name].shafts if s != shaft)
            omega[shaft] = omega[other]
            continue
        if kind == "planetary":  # driven at FORWARD's input, or at its output (the set running backwards)
            given = file.planetary[name]
            ratio = _edge_ratio(kind, name, geoms, file.planetary)
            first, second = _ends(name, given)
            omega[shaft] = omega[second] / ratio if first == shaft else omega[first] * ratio
            continue
        mesh, geom = file.mesh[name], geoms[name]
        if shaft_of[mesh.pinion] == shaft:
            raise ModelError(f"mesh.{name}: its gear {mesh.gear!r} is on the drive side, so the power would flow from "
                             f"gear to pinion; the pinion is the driving gear (swap pinion and gear).")
        omega[shaft] = -omega[shaft_of[mesh.pinion]] * geom.pinion.base_radius / geom.gear.base_radius
    return omega


def _static_torques(file, shaft_of, geoms, order, parent) -> dict[str, float]:
    """Static (frictionless) torques: 'drive', 'load.<name>' and the pinion torque of every mesh, N m."""
    free = [name for name, load in file.load.items() if load.torque is None]
    if len(free) > 1 or (free and file.drive.torque is None):
        raise ModelError(f"loads {', '.join(free)} have no torque: give every load's torque, or the drive torque and "
                         "leave out the torque of one load only.")
    demand = {}  # shaft -> (a, b): torque the shaft must receive = a + b * T_free
    for shaft in reversed(order):
        a = sum(load.torque for load in file.load.values() if load.shaft == shaft and load.torque is not None)
        b = float(any(file.load[name].shaft == shaft for name in free))
        for child in order:
            edge = parent.get(child)
            if edge is None or child == shaft:
                continue
            kind, name = edge
            if kind == "coupling" and shaft in file.coupling[name].shafts:
                a, b = a + demand[child][0], b + demand[child][1]
            elif kind == "mesh" and shaft_of[file.mesh[name].pinion] == shaft:
                ratio = geoms[name].pinion.base_radius / geoms[name].gear.base_radius
                a, b = a + ratio * demand[child][0], b + ratio * demand[child][1]
            elif kind == "planetary" and shaft in _ends(name, file.planetary[name]):
                ratio = abs(_edge_ratio(kind, name, geoms, file.planetary))  # power balance T_in w_in = T_out w_out
                ratio = ratio if _ends(name, file.planetary[name])[0] == shaft else 1 / ratio
                a, b = a + ratio * demand[child][0], b + ratio * demand[child][1]
        demand[shaft] = (a, b)
    a, b = demand[file.drive.shaft]
    drive = a if file.drive.torque is None else file.drive.torque
    if free:
        value = (drive - a) / b
        if value < 0:
            raise ModelError(f"load.{free[0]}: the other loads need {a:.6g} N m at the drive, more than drive.torque = "
                             f"{drive:.6g} N m.")
    else:
        value = 0.0
        if abs(a - drive) > 1e-9 * max(abs(drive), 1e-300):
            raise ModelError(f"drive.torque = {drive:.6g} N m does not balance the loads, which need {a:.6g} N m at the "
                             "drive shaft (leave out drive.torque or one load's torque).")
    torques = {"drive": drive}
    torques |= {f"load.{n}": (value if load.torque is None else load.torque) for n, load in file.load.items()}
    for shaft in order[1:]:
        kind, name = parent[shaft]
        demanded = demand[shaft][0] + demand[shaft][1] * value
        if kind == "mesh":  # its pinion torque
            torques[name] = abs(_edge_ratio(kind, name, geoms, file.planetary)) * demanded
        elif kind == "planetary":  # the sun's: Willis' share of the torque of the member on the load side
            given = file.planetary[name]
            member = next(m for m in FORWARD[held_member(name, given)] if getattr(given, m).shaft == shaft)
            torques[f"planetary.{name}"] = float(SUN_SHARE[member](given.sun.teeth, given.ring.teeth)) * demanded
    return torques


def _positions(file, shaft_of, geoms, order, parent, omega) -> dict[str, np.ndarray]:
    """World xy position of every shaft axis (the drive shaft at the origin)."""
    positions = {file.drive.shaft: np.zeros(2)}
    for shaft in order[1:]:
        kind, name = parent[shaft]
        if kind == "coupling":
            positions[shaft] = positions[next(s for s in file.coupling[name].shafts if s != shaft)]
            continue
        if kind == "planetary":  # coaxial: the sun's shaft and the other member's
            given = file.planetary[name]
            first, second = _ends(name, given)
            positions[shaft] = positions[second if first == shaft else first]
            continue
        mesh = file.mesh[name]
        pinion_shaft = shaft_of[mesh.pinion]
        frame = mesh_frame(mesh.angle, omega[pinion_shaft] > 0)
        positions[shaft] = positions[pinion_shaft] + frame @ gear_offset(geoms[name])
    return positions


def _check_geometry(file, shaft_of, geoms, positions, meshes, sets) -> None:
    """Meshing gears overlap axially; a gear in two meshes has one set of cutting data and is not helical; no
    other gears collide."""
    seen, gears = {}, {}
    for name, mesh in meshes.items():
        geom, pair = geoms[name], mesh.pair
        z_p, z_g = file.gear[mesh.pinion].position, file.gear[mesh.gear].position
        if abs(z_p - z_g) >= 0.5 * (pair.pinion.face_width + pair.gear.face_width):
            raise ModelError(f"mesh.{name}: gears {mesh.pinion!r} (z = {z_p:.4g} m) and {mesh.gear!r} (z = {z_g:.4g} m) "
                             "do not overlap axially; give them matching gear.<name>.position values.")
        cutting = (pair.transverse_module, pair.transverse_pressure_angle, abs(pair.pair.helix_angle))
        for gear, circles in ((mesh.pinion, geom.pinion), (mesh.gear, geom.gear)):
            if gear in seen:
                other, data = seen[gear]
                if not np.allclose(data, cutting, rtol=1e-9, atol=0.0):
                    raise ModelError(f"gear {gear!r} is in meshes {other!r} and {name!r} with different cutting data "
                                     "(module, pressure angle, helix angle); an idler is cut by one tool.")
                if pair.is_helical:
                    raise ModelError(f"gear {gear!r} is in two helical meshes ({other!r} and {name!r}): a helical idler "
                                     "needs the helix hand of each mesh, which is not modelled (the mesh frame fixes it).")
            seen[gear] = (name, cutting)
            gears[gear] = (shaft_of[gear], positions[shaft_of[gear]], file.gear[gear].position,
                           file.gear[gear].face_width, circles.tip_radius)
    for name, part in sets.items():  # the set's envelope: its ring rim, on the sun's axis
        width = max(part.pset.sun.face_width, part.pset.ring.face_width, part.pset.planet.face_width)
        shaft = part.forward_shafts[0]
        gears[f"planetary set {name}"] = (shaft, positions[shaft], part.axial, width, part.rim_radius)
    check_collisions(gears, {frozenset((m.pinion, m.gear)) for m in meshes.values()})


def _shaft(name: str, shaft, file: TrainFile, position: np.ndarray, omega: float) -> ShaftPart:
    """Stations (gears joined by rigid segments), He 2.5 bending and the nominal motion of one shaft."""
    stiffness = shaft.torsional_stiffness or (math.inf,) * max(len(shaft.gears) - 1, 0)
    stations, segments = [[g] for g in shaft.gears[:1]] or [[]], []
    for gear, k in zip(shaft.gears[1:], stiffness):
        if math.isinf(k):
            stations[-1].append(gear)
        else:
            stations.append([gear])
            segments.append(k)
    if len(stations) > 1 and not shaft.mass > 0:
        raise ModelError(f"shaft.{name}.mass = {shaft.mass!r}: a shaft with torsional segments between its gears needs "
                         "its own mass (it carries the gears on its bearings).")
    bending = shaft.bending_stiffness
    if bending is None:
        from gearmj.mesh.supports import beam_stiffness

        given = (shaft.diameter, shaft.span_a, shaft.span_b)
        if any(v is not None for v in given) and not all(v is not None for v in given):
            raise ModelError(f"shaft.{name}: give all of diameter, span_a, span_b (got {list(given)}) or "
                             "bending_stiffness.")
        bending = math.inf if shaft.diameter is None else beam_stiffness(shaft.youngs_modulus, *given)
    reference = float(np.mean([file.gear[g].position for g in shaft.gears])) if shaft.gears else 0.0
    return ShaftPart(name, tuple(shaft.gears), tuple(tuple(s) for s in stations), tuple(segments),
                     shaft.torsional_damping_ratio, shaft.mass, shaft.polar_inertia, shaft.diametral_inertia, bending,
                     (float(position[0]), float(position[1])), reference, 1.0 if omega > 0 else -1.0, abs(omega))


def _drive(file: TrainFile, torque: float, shafts: dict, meshes: dict, omega: dict) -> DrivePart:
    """The drive of the file; a speed drive gets the motor defaults of :func:`motor_drive`."""
    drive = file.drive
    part = DrivePart(drive.shaft, drive.type, torque, drive.speed, drive.inertia, drive.coupling_stiffness,
                     drive.coupling_damping_ratio, 0.0 if drive.speed_gain is None else drive.speed_gain)
    if drive.type == "torque":
        return part
    inertias = {g: gear.polar_inertia for g, gear in file.gear.items()}
    loads = [(load.shaft, load.inertia) for load in file.load.values()]
    return motor_drive(part, shafts, meshes, inertias, loads, drive.speed_gain)


def motor_drive(drive: DrivePart, shafts: dict, meshes: dict, inertias: dict[str, float],
                loads: list[tuple[str, float]], speed_gain: float | None = None) -> DrivePart:
    """A speed drive (servo motor) with the defaults of unset values: a rotor of :data:`MOTOR_INERTIA_RATIO` times
    the input station's gears, a coupling tuned to :data:`COUPLING_FREQUENCY_RATIO` of the first mesh frequency,
    k_c = J_red (2 pi f_c)^2 with J_red = J_m J_t / (J_m + J_t) (J_t: the train reflected to the input shaft), and a
    speed servo of bandwidth f_c (k_v = J_m 2 pi f_c). The servo carries the drive torque as feed-forward."""
    station = shafts[drive.shaft].stations[0]
    inertia = drive.inertia or MOTOR_INERTIA_RATIO * (sum(inertias[g] for g in station) or
                                                      shafts[drive.shaft].polar_inertia)
    speed = shafts[drive.shaft].speed
    reflected = sum(inertias[g] * (s.speed / speed) ** 2 for s in shafts.values() for g in s.gears)
    reflected += sum(inertia_l * (shafts[shaft].speed / speed) ** 2 for shaft, inertia_l in loads)
    if not meshes:
        raise ModelError("drive.type = 'speed': the motor's defaults are tuned to the first [mesh.<name>]; a train of "
                         "planetary sets only takes a constant drive torque.")
    first = next(iter(meshes.values())).pair
    omega_c = COUPLING_FREQUENCY_RATIO * first.pinion.teeth * first.operating.speed
    stiffness = drive.coupling_stiffness or inertia * reflected / (inertia + reflected) * omega_c**2
    gain = speed_gain if speed_gain is not None else inertia * omega_c
    return dataclasses.replace(drive, type="speed", inertia=inertia, coupling_stiffness=stiffness, speed_gain=gain)


def speed_driven(train: GearTrain) -> GearTrain:
    """The train driven by a speed-holding motor at its drive speed (``--drive motor``), motor defaults as
    :func:`motor_drive` (the pair's default: 10 x the pinion inertia, coupling at a quarter of the mesh frequency)."""
    if train.drive.type == "speed":
        return train
    inertias = {g: gear.polar_inertia for g, gear in train.gears.items()}
    loads = [(load.shaft, load.inertia) for load in train.loads.values()]
    drive = dataclasses.replace(train.drive, inertia=0.0, coupling_stiffness=None, coupling_damping_ratio=0.1)
    return dataclasses.replace(train, drive=motor_drive(drive, train.shafts, train.meshes, inertias, loads))
