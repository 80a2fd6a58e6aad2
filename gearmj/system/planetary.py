"""A planetary set in the engine-neutral system: Lin & Parker's coordinates, springs, phased meshes, frame terms.

The set keeps the coordinates of Lin & Parker (1999) (:mod:`gearmj.planetary.lumped`) in the frame turning with the
carrier at its nominal speed Omega_c, as hinge angles and slides of the system: the rotation of the sun, ring and
carrier (the hinge of a gearless shaft the member is joined to rigidly, else its own hinge ``<set>_<member>_rot``
positive along the member's nominal rotation), their translations ``<set>_<member>_x/_y`` in that frame (absent on
a rigid bearing), and for planet n its translations ``<set>_planet<n>_radial/_tangential`` and rotation
``<set>_planet<n>_rot`` relative to the frame (positive along its nominal rotation, which is against the sun's).
Lin & Parker's positive sense is that of the sun's static torque: the sun's rotation, or against it for a set
running backwards (driven at the carrier or the ring, :mod:`gearmj.planetary.model`), whose speeds, carrier-frame
speed Omega_c and mesh roll speeds are then all negative in that sense.
With q_LP = scale * q (u = r theta times the hinge's sense) every matrix and row of phase A maps unchanged:

* springs: the housing bearings of the members (isotropic, kind ``support``), the planet pins (kind ``pin``, rows
  of the planet's and the carrier's coordinates, pin position errors as their rest stretch), the hold of the held
  member (kind ``hold``) and the joints of members to their shafts (kind ``coupling``);
* meshes: each sun-planet and ring-planet mesh is a spur mesh of the system (:mod:`gearmj.mesh.spur`, the law of
  every pair, stepped by :func:`gearmj.system.compiled.apply_meshes` in both engines) with its phase-A tables, its
  Parker & Lin lag as roll offset and a selection that projects the members' coordinates on its line of action
  (x) and the direction of friction (y); the ring enters with its signed base radius -r_br (ISO 21771), so the
  law's delta and friction moments are Lin & Parker's delta_rn and He's friction rows of docs/planetary.md;
* frame terms (lumped engine only): Coriolis Omega_c G, centripetal softening -Omega_c^2 K_Omega and the housing
  dampers' circulation, and the planets' centrifugal force m_p Omega_c^2 r_c. MuJoCo has no such terms to add: it
  integrates the sun and ring on world slides and the planets on the turning carrier body.

The rigid rotation of the train moves the planets' tangential coordinates with the carrier (eta_n = r_c theta_c)
and turns each planet at its absolute speed; the relative coordinates (:mod:`gearmj.system.reduction`) take the
pin deflection in place of eta_n and the mesh deflections in place of the hinges.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.model.planetary import PlanetaryPart
from gearmj.model.planetary_schema import MEMBERS
from gearmj.model.train import GearTrain
from gearmj.planetary.lumped import (CENTRAL, LumpedPlanetary, bearing_matrices, bearing_rows, central_index,
                                     mesh_rows, planet_index, time_invariant_parts)
from gearmj.planetary.meshes import PlanetaryMeshes, planetary_meshes, ring_view, static_analyses
from gearmj.planetary.model import sun_pair
from gearmj.planetary.parameters import lumped_parameters
from gearmj.planetary.phasing import mesh_lags, phased_cycle
from gearmj.system.model import Coordinate, Spring, SystemMesh


class CarrierFrame:
    """The carrier frame of a compiled set (planar or helical) from its planar parameters ``params``."""

    @property
    def carrier_speed(self) -> float:
        """Omega_c in the sense of the sun's static torque, rad/s (0 for a star set)."""
        return self.params.carrier_speed

    @property
    def turning(self) -> bool:
        return self.carrier_speed != 0.0


@dataclass(frozen=True)
class SystemPlanetary(CarrierFrame):
    """A set compiled into a system (module docstring); arrays on the system's n coordinates."""

    name: str
    part: PlanetaryPart
    params: LumpedPlanetary
    cycles: PlanetaryMeshes
    index: tuple[int, ...]            # system coordinate of each Lin & Parker coordinate (-1: held rigidly)
    scale: tuple[float, ...]          # q_LP[j] = scale[j] q[index[j]]
    hinges: dict[str, int]            # member or "planet<n>" -> its hinge coordinate
    mesh_names: tuple[str, ...]
    frame_stiffness: np.ndarray       # (n, n) lumped-only terms of the turning carrier frame
    frame_damping: np.ndarray         # (n, n)
    frame_force: np.ndarray           # (n,)
    rigid: dict[int, float]           # components of the rigid rotation that are not the coordinates' speeds
    relative: tuple[tuple[str, np.ndarray], ...]   # relative rows (name, row) for the reduction
    replaced: tuple[int, ...]         # translations that a relative row replaces (the planets' tangential)

    def row(self, lp_row: np.ndarray, size: int) -> np.ndarray:
        """A row over Lin & Parker's coordinates as a row over the system's ``size`` coordinates."""
        return to_system(np.asarray(lp_row, dtype=float), self.index, self.scale, size)


def to_system(lp_row: np.ndarray, index, scale, size: int) -> np.ndarray:
    row = np.zeros(size)
    for j, value in enumerate(lp_row):
        if value and index[j] >= 0:
            row[index[j]] += value * scale[j]
    return row


def hinge_name(part: PlanetaryPart, member: str) -> str | None:
    """The hinge coordinate of a member: its shaft's when joined rigidly to that (gearless) shaft, None when held
    rigidly, else ``<set>_<member>_rot``."""
    m = part.members[member]
    if m.fixed:
        return None if math.isinf(m.joint_stiffness) else f"{part.name}_{member}_rot"
    return f"{m.shaft}_rot" if math.isinf(m.joint_stiffness) else f"{part.name}_{member}_rot"


def member_sense(part: PlanetaryPart, member: str) -> float:
    """+1 when the member's hinge is positive in the sense of the sun's static torque, -1 against it (the ring of a
    star set, every turning member of a set running backwards but the ring of a star set)."""
    return -1.0 if part.members[member].speed < 0 else 1.0


def planet_speed(part: PlanetaryPart) -> float:
    """The planets' speed relative to the carrier against the sense of the sun's static torque, rad/s (> 0; < 0 for a
    set running backwards): r_bs (w_s - w_c) / r_bp."""
    geom = part.geometry.sun_mesh
    sun, carrier = part.members["sun"].speed, part.members["carrier"].speed
    return geom.pinion.base_radius * (sun - carrier) / geom.gear.base_radius


def set_coordinates(train: GearTrain, coordinates: list[Coordinate], dof: int = 6) -> list[Coordinate]:
    """The train's coordinates with every set's own: its members' inertia added to the hinges of gearless shafts
    they are joined to rigidly, then per set its member hinges, member translations and planet coordinates (a
    helical set at ``dof`` 12: six per member, :func:`gearmj.system.helical_planetary.helical_translations`)."""
    coordinates = list(coordinates)
    where = {c.name: i for i, c in enumerate(coordinates)}
    for part in train.planetary.values():
        pset = part.pset
        bodies = {"sun": pset.sun, "ring": pset.ring, "carrier": pset.carrier}
        for member in MEMBERS:
            name = hinge_name(part, member)
            if name is None:
                continue
            inertia = bodies[member].polar_inertia
            if name in where:  # a gearless shaft: the member is its station
                c = coordinates[where[name]]
                coordinates[where[name]] = dataclasses.replace(c, inertia=c.inertia + inertia)
            else:
                coordinates.append(Coordinate(name, "hinge", "spin", inertia, abs(part.members[member].speed)))
        if part.pset.helix is not None and dof == 12:
            from gearmj.system.helical_planetary import helical_translations

            coordinates += helical_translations(part)
            where = {c.name: i for i, c in enumerate(coordinates)}
            continue
        for member in CENTRAL:
            if math.isfinite(part.members[member].bearing_stiffness):
                coordinates += [Coordinate(f"{part.name}_{member}_{axis}", "slide", axis, bodies[member].mass)
                                for axis in ("x", "y")]
        for n in range(1, part.planets + 1):
            coordinates += [Coordinate(f"{part.name}_planet{n}_radial", "slide", "radial", pset.planet.mass),
                            Coordinate(f"{part.name}_planet{n}_tangential", "slide", "tangential", pset.planet.mass),
                            Coordinate(f"{part.name}_planet{n}_rot", "hinge", "spin", pset.planet.polar_inertia,
                                       abs(planet_speed(part)))]
        where = {c.name: i for i, c in enumerate(coordinates)}
    return coordinates


def static_analysis(part: PlanetaryPart):
    """The static mesh analyses of a set (sun-planet, ring-planet), to share over a sweep that keeps the load; of a
    helical set the sun mesh's mean transverse stiffness by the helical pair's slice method (N/m,
    :func:`gearmj.planetary.helical_set.sun_mesh_stiffness`: the costly part of compiling it, 0.1 s)."""
    if part.pset.helix is not None:
        from gearmj.planetary.helical_set import sun_mesh_stiffness

        return sun_mesh_stiffness(part.pset)
    return static_analyses(part.pset, part.geometry)


def compile_set(train: GearTrain, part: PlanetaryPart, coordinates: list[Coordinate], stations: dict[str, int],
                static=None, laws: bool = True, dof: int = 6) -> tuple[SystemPlanetary, list[Spring], list[SystemMesh]]:
    """The set ``part`` on the system's ``coordinates`` (``stations``: each shaft's first station hinge): its record,
    springs and meshes (module docstring; a helical set at ``dof`` 12: :mod:`gearmj.system.helical_planetary`).
    ``static`` = :func:`static_analysis` skips the stiffness analyses; ``laws=False`` leaves the mesh laws out (a
    scene; a helical set keeps them)."""
    if part.pset.helix is not None and dof == 12:  # a scene (laws=False) too: its laws take 0.1 s
        from gearmj.system.helical_planetary import compile_helical_set

        return compile_helical_set(train, part, coordinates, stations, static)
    if part.pset.helix is not None:
        raise ModelError(f"planetary.{part.name}: a helical set's members have six degrees of freedom; it runs at "
                         f"solver.dof = 12 (--dof 12), not {dof} (docs/planetary.md, helical sets).")
    index = {c.name: i for i, c in enumerate(coordinates)}
    size = len(coordinates)
    cycles = planetary_meshes(part.pset, part.geometry, static) if laws else None
    params = _parameters(part, cycles)
    lp_index, lp_scale, hinges = coordinate_map(part, params, index, params.size, central_index, planet_index,
                                                ("x", "y"), ("radial", "tangential"))
    rows = zip(bearing_labels(part), bearing_rows(params))
    springs = set_springs(part, rows, lp_index, lp_scale, coordinates, stations)
    meshes = _meshes(train, part, params, cycles, lp_index, lp_scale, hinges, size)
    _, damping, stiffness, force = time_invariant_parts(params)
    k_b, c_b, f_b = bearing_matrices(params)
    expand = np.zeros((params.size, size))  # q_LP = expand q
    for j, (i, s) in enumerate(zip(lp_index, lp_scale)):
        if i >= 0:
            expand[j, i] = s
    slots = [(lp_index[planet_index(n) + 1], lp_index[planet_index(n) + 2]) for n in range(part.planets)]
    rigid, relative, replaced = relative_rows(part, params.carrier.radius, slots, springs, meshes, size)
    record = SystemPlanetary(part.name, part, params, cycles, lp_index, lp_scale, hinges,
                             tuple(m.name for m in meshes), expand.T @ (stiffness - k_b) @ expand,
                             expand.T @ (damping - c_b) @ expand, expand.T @ (force - f_b), rigid, relative, replaced)
    return record, springs, meshes


def _parameters(part: PlanetaryPart, cycles: PlanetaryMeshes | None) -> LumpedPlanetary:
    """Lin & Parker parameters of the set (phase A), the hold damped by its own ratio, the pin errors."""
    params = lumped_parameters(part.pset, cycles, part.geometry)
    held = part.members[part.fixed]
    member = getattr(params, part.fixed)
    if math.isfinite(held.joint_stiffness):
        damping = 2 * held.joint_damping_ratio * math.sqrt(member.torsional_stiffness * member.rotational_mass)
        params = dataclasses.replace(params, **{part.fixed: dataclasses.replace(member, torsional_damping=damping)})
    return dataclasses.replace(params, planet_errors=part.pin_errors)


def coordinate_map(part: PlanetaryPart, planar, index: dict[str, int], size: int, central_at, planet_at,
                   member_axes: tuple[str, ...], planet_axes: tuple[str, ...]):
    """(index, scale, hinges): the system coordinate and scale of each coordinate of a set's model (module
    docstring) of ``size`` coordinates, a central member's block at ``central_at(member)`` (its translations
    ``member_axes``, then u = r theta), planet n's at ``planet_at(n)`` (``planet_axes``, then u_n = r_bp theta_n);
    ``planar`` the Lin & Parker parameters (radii). The planar model: ("x", "y") and ("radial", "tangential"); the
    helical: the five translations and tilts of each."""
    lp_index, lp_scale, hinges = [-1] * size, [1.0] * size, {}
    for member in CENTRAL:
        i, width = central_at(member), len(member_axes)
        for k, axis in enumerate(member_axes):
            lp_index[i + k] = index.get(f"{part.name}_{member}_{axis}", -1)
        name = hinge_name(part, member)
        if name is not None:
            hinges[member] = lp_index[i + width] = index[name]
            lp_scale[i + width] = getattr(planar, member).radius * member_sense(part, member)
    for n in range(part.planets):
        p, width = planet_at(n), len(planet_axes)
        for k, axis in enumerate(planet_axes):
            lp_index[p + k] = index[f"{part.name}_planet{n + 1}_{axis}"]
        lp_index[p + width] = hinges[f"planet{n + 1}"] = index[f"{part.name}_planet{n + 1}_rot"]
        lp_scale[p + width] = -part.direction * planar.planet.radius   # the hinge along the planet's rotation
    return tuple(lp_index), tuple(lp_scale), hinges


def bearing_labels(part: PlanetaryPart) -> list[tuple[str, str]]:
    """(owner, axis) of every row of :func:`gearmj.planetary.lumped.bearing_rows`."""
    labels = [(m, axis) for m in CENTRAL for axis in ("x", "y", "hold")]
    return labels + [(f"planet{n + 1}", axis) for n in range(part.planets) for axis in ("radial", "tangential")]


#: the axes of a planet pin's springs (a helical set's pins also have axial and tilting ones)
PIN_AXES = ("radial", "tangential", "axial", "tilt_r", "tilt_t")


def set_springs(part, rows, lp_index, lp_scale, coordinates, stations) -> list[Spring]:
    """Housing bearings, pins and the hold from the set's rows ``((owner, axis), (row, k, c, offset))`` over its own
    coordinates (a one-coordinate row normalised to a unit row), and the joints of members to their shafts (2 zeta
    sqrt(k J_a J_b / (J_a + J_b)))."""
    size = len(coordinates)
    springs = []
    for (owner, axis), (lp_row, stiffness, damping, offset) in rows:
        row = to_system(lp_row, lp_index, lp_scale, size)
        if math.isinf(stiffness) or not np.any(row) or (stiffness == 0 and damping == 0):
            continue
        entries = tuple(int(j) for j in np.flatnonzero(row))
        if axis in PIN_AXES:
            springs.append(Spring(f"{part.name}_{owner}_pin_{axis}", "pin", entries, tuple(row[list(entries)]),
                                  stiffness, damping, part=f"{part.name}_{owner}", axis=axis, offset=offset))
            continue
        c = row[entries[0]]
        kind, name = ("hold", f"{part.name}_{owner}_hold") if axis == "hold" else ("support", f"{part.name}_{owner}_{axis}")
        springs.append(Spring(name, kind, entries, (1.0,), stiffness * c * c, damping * c * c,
                              part=f"{part.name}_{owner}", axis="" if axis == "hold" else axis))
    index = {c.name: i for i, c in enumerate(coordinates)}
    for member in MEMBERS:
        m = part.members[member]
        if m.fixed or math.isinf(m.joint_stiffness):
            continue
        a, b = index[f"{part.name}_{member}_rot"], stations[m.shaft]
        ja, jb = coordinates[a].inertia, coordinates[b].inertia
        damping = 2 * m.joint_damping_ratio * math.sqrt(m.joint_stiffness * ja * jb / (ja + jb))
        springs.append(Spring(f"{part.name}_{member}_joint", "coupling", (a, b), (1.0, -1.0), m.joint_stiffness,
                              damping, part=f"{part.name}_{member}"))
    return springs


def _meshes(train, part, params, cycles, lp_index, lp_scale, hinges, size) -> list[SystemMesh]:
    """Every sun-planet and ring-planet mesh as a spur mesh of the system (module docstring), planet by planet;
    without ``cycles`` (a scene) the meshes carry no law and their roll offsets are the exact lags."""
    geom = part.geometry
    solver = train.solver
    views = {"sun": dataclasses.replace(sun_pair(part.pset, geom.center_distance), solver=solver),
             "ring": dataclasses.replace(ring_view(part.pset, geom), solver=solver)}
    sun_lags, ring_lags = mesh_lags(geom)
    pitch = geom.base_pitch
    roll_speed = geom.sun_mesh.pinion.base_radius * (part.members["sun"].speed - part.members["carrier"].speed)
    radii = {"sun": (params.sun.radius, params.planet.radius), "ring": (params.planet.radius, -params.ring.radius)}
    meshes = []
    for n in range(part.planets):
        planet = f"planet{n + 1}"
        tables = (cycles.sun, cycles.ring) if cycles is not None else (None, None)
        for central, table, lag in (("sun", tables[0], sun_lags[n]), ("ring", tables[1], ring_lags[n])):
            cycle, offset = phased_cycle(table, lag) if table is not None else (None, float((-lag % 1.0) * pitch))
            lp = mesh_selection_rows(params, n, central)
            full = np.array([to_system(r, lp_index, lp_scale, size) for r in lp])
            indices = tuple(int(j) for j in np.flatnonzero(np.abs(full).sum(axis=0)))
            pinion, gear = (central, planet) if central == "sun" else (planet, central)
            meshes.append(SystemMesh(
                f"{part.name}_{central}_{planet}", "spur", f"{part.name}_{pinion}", f"{part.name}_{gear}",
                views[central], indices, np.ascontiguousarray(full[:, list(indices)]), cycle, None,
                period=pitch / abs(roll_speed), roll_speed=roll_speed, roll_offset=offset,
                base_pitch=pitch, pinion_radius=radii[central][0], gear_radius=radii[central][1],
                pinion_hinge=hinges[pinion], gear_hinge=hinges.get(gear, -1), frame=np.eye(2)))
    return meshes


def mesh_selection_rows(params: LumpedPlanetary, n: int, central: str) -> np.ndarray:
    """(6, 3 (N + 3)) mesh coordinates (theta_p, theta_g, x_p, x_g, y_p, y_g) of planet n's mesh with ``central`` in
    Lin & Parker's coordinates: the rotations from phase A's arm rows, the translations of the pinion (+) and the
    gear (-) along the line of action (the rows of delta) and the friction direction (the rows of h0)."""
    rows = mesh_rows(params, n, central)
    members = {"central": central_index(central), "planet": planet_index(n)}
    pinion, gear = ("central", "planet") if central == "sun" else ("planet", "central")

    def part_of(row: np.ndarray, who: str) -> np.ndarray:
        out = np.zeros_like(row)
        start = members[who]
        out[start:start + 2] = row[start:start + 2]
        return out

    return np.array([-rows.pinion_arm_row, rows.gear_arm_row, part_of(rows.g, pinion), -part_of(rows.g, gear),
                     part_of(rows.h0, pinion), -part_of(rows.h0, gear)])


def relative_rows(part, carrier_radius: float, slots, springs, meshes, size):
    """(rigid, relative, replaced) for the reduction: the rigid rotation's components on the planets (their
    absolute speed) and their tangential coordinates (r_c Omega_c), the relative rows (mesh deflections, the hold,
    the pins' tangential deflections) and the tangential coordinates those replace; ``slots`` the system coordinates
    (tangential, hinge) of every planet."""
    omega_c = part.members["carrier"].speed
    rigid, replaced, relative = {}, [], [(f"{m.name}_dte", m.dte_row(size)) for m in meshes]
    relative += [(s.name, s.row(size)) for s in springs if s.kind == "hold"]
    for n, (tangential, hinge) in enumerate(slots):
        rigid[tangential] = carrier_radius * omega_c
        rigid[hinge] = part.direction * (planet_speed(part) - omega_c)
        replaced.append(tangential)
        pin = next(s for s in springs if s.name == f"{part.name}_planet{n + 1}_pin_tangential")
        relative.append((pin.name, pin.row(size)))
    return rigid, tuple(relative), tuple(replaced)


def set_outputs(sets, coordinates: list[Coordinate], springs: list[Spring]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The linear outputs of the sets (SI, the carrier frame): per planet the pin deflections
    ``<set>_planet<n>_pin_radial_m`` / ``_tangential_m`` and the pin's force on the planet ``..._pin_fr_n`` /
    ``_ft_n``; per member on a housing bearing the bearing's force on it ``<set>_<member>_fx_n`` / ``_fy_n`` (the
    damper acting on the absolute velocity, :func:`gearmj.planetary.lumped.housing_circulation`); the held
    member's reaction torque ``<set>_<member>_torque_n_m`` (along its hinge). The translations ``<set>_<member>_x_m``
    and the mesh deflections ``<mesh>_dte_m`` are the system's generic outputs."""
    size = len(coordinates)
    zero = np.zeros(size)
    outputs = {}
    for record in sets:
        if not isinstance(record, SystemPlanetary):  # a helical set carries its own (gearmj.system.helical_planetary)
            outputs |= record.outputs
            continue
        own = [s for s in springs if s.part.startswith(f"{record.name}_")]
        omega = record.carrier_speed
        for spring in own:
            row = spring.row(size)
            if spring.kind == "pin":
                short = spring.axis[0]
                outputs[f"{spring.part}_pin_{spring.axis}_m"] = (row, zero)
                outputs[f"{spring.part}_pin_f{short}_n"] = (-spring.stiffness * row, -spring.damping * row)
            elif spring.kind == "hold":
                outputs[f"{spring.part}_torque_n_m"] = (-spring.stiffness * row, -spring.damping * row)
            elif spring.kind == "support":
                outputs[f"{spring.part}_f{spring.axis}_n"] = support_force(spring, own, omega, size)
    return outputs


def support_force(spring: Spring, springs: list[Spring], omega: float, size: int) -> tuple[np.ndarray, np.ndarray]:
    """(a, b) of the housing bearing's force on its member along ``spring.axis`` (x or y of the frame turning at
    ``omega``): -(k row + c row') and the damper acting on the absolute velocity, -c omega (J x) (:func:`gearmj.
    planetary.lumped.housing_circulation`; (J x)_x = -y, (J x)_y = x)."""
    twin = {"x": "y", "y": "x"}[spring.axis]
    other = next(s for s in springs if s.kind == "support" and s.part == spring.part and s.axis == twin)
    turn = -1.0 if spring.axis == "x" else 1.0
    row = spring.row(size)
    return -spring.stiffness * row - turn * omega * spring.damping * other.row(size), -spring.damping * row
