"""A helical planetary set in the engine-neutral system (dof 12): six coordinates per member, 12-DOF helical meshes.

The six-DOF model of Eritenel & Parker (2009) as built in :mod:`gearmj.planetary.helical_lumped` (its coordinates
q_6 per member: x, y, z, tilts t_x, t_y and u = r theta; planets radial, tangential, z, tilts t_r, t_t about
e_r(psi_n), e_t(psi_n), u, all in the frame turning with the carrier) placed on the system's coordinates as the
planar set places Lin & Parker's (:mod:`gearmj.system.planetary`): the member hinges (or the gearless shafts they
are joined to rigidly), ``<set>_<member>_x/_y/_z/_tx/_ty`` (absent when that support is rigid) and per planet
``<set>_planet<n>_radial/_tangential/_z/_tr/_tt/_rot``; q_6 = scale * q with u = r theta times the hinge's sense.

* Springs: the planar housing bearings, pins and hold (:func:`gearmj.planetary.lumped.bearing_rows`) and the axial
  and tilting springs of every member and pin (:func:`gearmj.planetary.helical_lumped.out_of_plane_rows`: kinds
  ``support`` on z, tx, ty and ``pin`` with axes ``axial``, ``tilt_r``, ``tilt_t``), the joints of members to their
  shafts (``coupling``).
* Meshes: every sun-planet and ring-planet mesh is a ``kind == "helical"`` :class:`~gearmj.system.model.SystemMesh`
  stepped by the one compiled law of both engines (:func:`gearmj.system.compiled.apply_meshes`, no new law). Its
  tables are the set's contact-line tables (:func:`gearmj.planetary.helical_system.mesh_tables`: K_m(t_j) = k sum
  w (h - mu_s f) h^T over the lines of that mesh, phased by Parker & Lin's lag) restricted to the 12 coordinates of
  the central member and the planet and written in the 12-DOF pair law's mesh coordinates y = A q_12 (FULL_AXES of
  the pinion, then the gear: x along the line of action, y along the friction direction, z = -e_z, the tilts with
  the in-plane axes of the translations, theta_z along each member's nominal rotation; the sun is the sun mesh's
  pinion, the planet the ring mesh's, whose gear is the ring of signed base radius -r_br):
  K_y = A^-T K_12 A^-1, C_y = (2 zeta_m / omega_m) K_y. For the sun mesh A is the map of the 12-DOF pair law
  itself (He 6.3-6.22, :mod:`gearmj.mesh.helical`): K_y then equals that law of the sun-planet pair (measured
  9e-16). The selection is A times the placement, so ``dte_row`` is Lin & Parker's transverse delta; the tables are
  sampled at t_j = j T / P of the carrier-frame mesh period T and read at the phase t / T (roll speed lambda / T).
* Frame terms (lumped engine only): Lin & Parker's Coriolis, centripetal and housing-circulation terms embedded,
  the planets' centrifugal force, and on every member's tilts the gyroscopic moments of its spin and the turning
  frame's terms (:func:`gearmj.planetary.helical_lumped.gyroscopic_parts`).

The parameters are those of the set's own six-DOF model (:func:`gearmj.planetary.helical_set.helical_parameters`),
so the system equals it (consistency: tests/test_planetary_helical_system.py), plus the planets' pin position errors
as the rest stretch of their radial and tangential pin springs (as the planar set's). Refused by
:func:`gearmj.planetary.helical_system.check_set` (one sentence each): friction other than Coulomb's, mesh damping
other than proportional. A scene (``laws=False``) compiles it with its laws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from gearmj.mesh.helical import HelicalMeshTables, stiffness_density
from gearmj.mesh.spur import effective_mass, proportional_damping_factor
from gearmj.model.planetary import PlanetaryPart
from gearmj.planetary.helical_lumped import (AXES, PLANET_AXES, affine_rows, central_index, gyroscopic_parts,
                                             out_of_plane_rows, planar_embedding, planet_index, zone)
from gearmj.planetary.helical_set import HelicalSet, helical_parameters, out_of_plane_parameters
from gearmj.planetary.helical_system import check_set, mesh_tables
from gearmj.planetary.lumped import CENTRAL, bearing_matrices, bearing_rows
from gearmj.planetary.lumped import time_invariant_parts as planar_parts
from gearmj.planetary.meshes import ring_effective_mass, ring_view
from gearmj.planetary.phasing import mesh_lags
from gearmj.system.helical_set_faces import LineLaw
from gearmj.system.model import Coordinate, Spring, SystemMesh
from gearmj.system.planetary import (CarrierFrame, bearing_labels, coordinate_map, mesh_selection_rows, planet_speed,
                                     relative_rows, set_springs, support_force, to_system)

#: the axes of the out-of-plane springs of :func:`out_of_plane_rows`: per central member, then per planet pin
CENTRAL_OUT = ("z", "tx", "ty")
PIN_OUT = ("axial", "tilt_r", "tilt_t")


@dataclass(frozen=True)
class SystemHelicalPlanetary(CarrierFrame):
    """A helical set compiled into a system (module docstring); arrays on the system's n coordinates."""

    name: str
    part: PlanetaryPart
    helical: HelicalSet
    index: tuple[int, ...]            # system coordinate of each six-DOF coordinate (-1: held rigidly)
    scale: tuple[float, ...]          # q_6[j] = scale[j] q[index[j]]
    hinges: dict[str, int]
    mesh_names: tuple[str, ...]
    frame_stiffness: np.ndarray       # (n, n) lumped-only terms of the turning frame and the spins
    frame_damping: np.ndarray
    frame_force: np.ndarray
    rigid: dict[int, float]
    relative: tuple[tuple[str, np.ndarray], ...]
    replaced: tuple[int, ...]
    outputs: dict                     # name -> (a, b) on the system's coordinates (:func:`_outputs`)
    normal_rows: dict = field(default_factory=dict)  # mesh name -> ((P, n) rows of its normal load, damping factor)
    line_laws: dict = field(default_factory=dict)    # mesh name -> LineLaw (the face check, helical_set_faces)

    @property
    def params(self):
        """The planar Lin & Parker parameters of the transverse section."""
        return self.helical.params.planar

    def expand(self, size: int) -> np.ndarray:
        """(6 (N + 3), size) X with q_6 = X q."""
        out = np.zeros((len(self.index), size))
        for j, (i, s) in enumerate(zip(self.index, self.scale)):
            if i >= 0:
                out[j, i] = s
        return out


def helical_translations(part: PlanetaryPart) -> list[Coordinate]:
    """The set's coordinates beyond the member hinges (module docstring): x, y, z, tx, ty of each central member
    whose support is not rigid, and every planet's six (masses, diametral inertias of the six-DOF model)."""
    pset, out = part.pset, out_of_plane_parameters(part.pset)
    bodies = {"sun": pset.sun, "ring": pset.ring, "carrier": pset.carrier}
    coordinates = []
    for member in CENTRAL:
        support, body = bodies[member].support, bodies[member]
        finite = {"x": support.bearing_stiffness_x, "y": support.bearing_stiffness_x, "z": out[member].axial_stiffness,
                  "tx": out[member].tilt_stiffness, "ty": out[member].tilt_stiffness}
        for axis in AXES[:5]:
            if math.isfinite(finite[axis]):
                tilt = axis.startswith("t")
                coordinates.append(Coordinate(f"{part.name}_{member}_{axis}", "hinge" if tilt else "slide", axis,
                                              out[member].diametral_inertia if tilt else body.mass))
    planet = pset.planet
    for n in range(1, part.planets + 1):
        for axis in PLANET_AXES[:5]:
            tilt = axis.startswith("t") and axis != "tangential"
            coordinates.append(Coordinate(f"{part.name}_planet{n}_{axis}", "hinge" if tilt else "slide", axis,
                                          out["planet"].diametral_inertia if tilt else planet.mass))
        coordinates.append(Coordinate(f"{part.name}_planet{n}_rot", "hinge", "spin", planet.polar_inertia,
                                      abs(planet_speed(part))))
    return coordinates


def compile_helical_set(train, part: PlanetaryPart, coordinates: list[Coordinate], stations: dict[str, int],
                        sun_stiffness: float | None = None
                        ) -> tuple[SystemHelicalPlanetary, list[Spring], list[SystemMesh]]:
    """The helical set ``part`` on the system's ``coordinates``: its record, springs and meshes (module docstring);
    ``sun_stiffness`` the sun mesh's mean stiffness when a sweep shares it
    (:func:`gearmj.system.planetary.static_analysis`)."""
    pset = part.pset
    check_set(pset)
    helical = helical_parameters(pset, sun_stiffness=sun_stiffness)
    params = helical.params
    index = {c.name: i for i, c in enumerate(coordinates)}
    size = len(coordinates)
    lp_index, lp_scale, hinges = coordinate_map(part, helical.params.planar, index, helical.params.size, central_index,
                                                planet_index, AXES[:5], PLANET_AXES[:5])
    embed = planar_embedding(part.planets)
    rows = [(label, (embed @ row, k, c, offset)) for label, (row, k, c, offset)
            in zip(bearing_labels(part), bearing_rows(replace(params.planar, planet_errors=part.pin_errors)))]
    labels = [(m, axis) for m in CENTRAL for axis in CENTRAL_OUT]
    labels += [(f"planet{n + 1}", axis) for n in range(part.planets) for axis in PIN_OUT]
    rows += [(label, (row, k, c, 0.0)) for label, (row, k, c) in zip(labels, out_of_plane_rows(params))]
    springs = set_springs(part, rows, lp_index, lp_scale, coordinates, stations)
    meshes, normal, laws = _meshes(train, part, helical, lp_index, lp_scale, hinges, size)
    _, c_planar, k_planar, f_planar = planar_parts(params.planar)
    k_b, c_b, f_b = bearing_matrices(params.planar)
    c_gyro, k_gyro = gyroscopic_parts(params)
    record = SystemHelicalPlanetary(part.name, part, helical, lp_index, lp_scale, hinges, tuple(m.name for m in meshes),
                                    np.zeros(0), np.zeros(0), np.zeros(0), {}, (), (), {})
    x = record.expand(size)
    slots = [(lp_index[planet_index(n) + 1], lp_index[planet_index(n) + 5]) for n in range(part.planets)]
    rigid, relative, replaced = relative_rows(part, params.planar.carrier.radius, slots, springs, meshes, size)
    record = replace(record, frame_stiffness=x.T @ (embed @ (k_planar - k_b) @ embed.T + k_gyro) @ x,
                     frame_damping=x.T @ (embed @ (c_planar - c_b) @ embed.T + c_gyro) @ x,
                     frame_force=x.T @ (embed @ (f_planar - f_b)), rigid=rigid, relative=relative, replaced=replaced,
                     outputs=_outputs(record, params, springs, size), normal_rows=normal,
                     line_laws=laws)
    return record, springs, meshes


def mesh_frame(params, n: int, central: str) -> tuple[np.ndarray, list[int]]:
    """(A (12, 12), blocks): the 12-DOF pair law's mesh coordinates of planet n's mesh with ``central`` on the
    six-DOF coordinates ``blocks`` (pinion's six, then the gear's; module docstring): per member x, y and theta_z
    the rows of the planar spur mesh (:func:`gearmj.system.planetary.mesh_selection_rows`), z = -z, and the tilts
    with the in-plane axes of x and y."""
    embed = planar_embedding(params.planets)
    theta_p, theta_g, x_p, x_g, y_p, y_g = (embed @ row for row in mesh_selection_rows(params.planar, n, central))
    c, p = central_index(central), planet_index(n)
    members = (c, p) if central == "sun" else (p, c)
    rows = []
    for start, x_row, y_row, theta in ((members[0], x_p, y_p, theta_p), (members[1], x_g, y_g, theta_g)):
        z_row, tx_row, ty_row = np.zeros_like(x_row), np.zeros_like(x_row), np.zeros_like(x_row)
        z_row[start + 2] = -1.0
        tx_row[start + 3:start + 5], ty_row[start + 3:start + 5] = x_row[start:start + 2], y_row[start:start + 2]
        rows += [x_row, y_row, z_row, tx_row, ty_row, theta]
    blocks = list(range(members[0], members[0] + 6)) + list(range(members[1], members[1] + 6))
    return np.array(rows)[:, blocks], blocks


def _meshes(train, part: PlanetaryPart, helical: HelicalSet, lp_index, lp_scale, hinges, size
            ) -> tuple[list[SystemMesh], dict[str, np.ndarray], dict[str, LineLaw]]:
    """(every sun-planet and ring-planet mesh as a 12-DOF helical mesh of the system (module docstring), {mesh name:
    ((P, size) rows of its total normal load at the table samples, the mesh damping factor c / k, s)}, {mesh name:
    its face check's :class:`~gearmj.system.helical_set_faces.LineLaw`})."""
    pset, params, geom = part.pset, helical.params, helical.geometry
    planar = params.planar
    samples = pset.stiffness.positions
    sun_lags, ring_lags = mesh_lags(geom)
    pitch = geom.sun_mesh.base_pitch
    relative_speed = abs(part.members["sun"].speed - part.members["carrier"].speed)
    period = pitch / (planar.sun.radius * relative_speed)
    views = {"sun": replace(helical.sun_pair, solver=train.solver),
             "ring": replace(ring_view(helical.transverse, geom), solver=train.solver)}
    per_mesh = {"sun": (helical.sun_mesh, planar.sun_mesh_stiffness, effective_mass(helical.sun_pair, geom.sun_mesh)),
                "ring": (helical.ring_mesh, planar.ring_mesh_stiffness, ring_effective_mass(helical.transverse, geom))}
    radii = {"sun": (planar.sun.radius, planar.planet.radius), "ring": (planar.planet.radius, -planar.ring.radius)}
    meshes, normal, laws = [], {}, {}
    for n in range(part.planets):
        planet = f"planet{n + 1}"
        for central, lag in (("sun", sun_lags[n]), ("ring", ring_lags[n])):
            mesh_geom, k_t, m_e = per_mesh[central]
            density = stiffness_density(mesh_geom, k_t)
            full, load = mesh_tables(params, n, central, mesh_geom, lag, samples, density, pset.friction.mu,
                                     pset.operating.direction)
            frame, blocks = mesh_frame(params, n, central)
            inverse = np.linalg.inv(frame)
            stiffness = np.ascontiguousarray(inverse.T @ full[:, blocks][:, :, blocks] @ inverse)
            damping = proportional_damping_factor(k_t, pset.damping.mesh_ratio, m_e)
            tables = HelicalMeshTables(stiffness, damping * stiffness, period, m_e, k_t)
            placed = np.array([to_system(row, lp_index, lp_scale, size) for row in np.eye(params.size)[blocks]])
            selection = frame @ placed
            indices = tuple(int(j) for j in np.flatnonzero(np.abs(selection).sum(axis=0)))
            pinion, gear = (central, planet) if central == "sun" else (planet, central)
            laws[f"{part.name}_{central}_{planet}"] = LineLaw(central, n, float(lag), density, damping)
            normal[f"{part.name}_{central}_{planet}"] = (load @ np.array(
                [to_system(row, lp_index, lp_scale, size) for row in np.eye(params.size)]), damping)
            meshes.append(SystemMesh(
                f"{part.name}_{central}_{planet}", "helical", f"{part.name}_{pinion}", f"{part.name}_{gear}",
                views[central], indices, np.ascontiguousarray(selection[:, list(indices)]), None, tables,
                period=period, roll_speed=pitch / period, roll_offset=0.0, base_pitch=pitch,
                pinion_radius=radii[central][0], gear_radius=radii[central][1], pinion_hinge=hinges[pinion],
                gear_hinge=hinges.get(gear, -1), frame=np.eye(2)))
    return meshes, normal, laws


def _outputs(record: SystemHelicalPlanetary, params, springs: list[Spring], size: int) -> dict:
    """The set's outputs (SI, carrier frame; the names of :mod:`gearmj.planetary.helical_system` prefixed by the
    set): each planet's tilts ``<set>_planet<n>_tr_rad`` / ``_tt_rad`` and radial motion ``_radial_m``, the support
    force and tilting moments on every central member ``<set>_<member>_fx_n`` ... ``_my_nm`` (-(k row + c row'); in
    x and y with the housing damper on the absolute velocity as the planar set's,
    :func:`gearmj.system.planetary.support_force`, which the six-DOF model's own run leaves out), each pin's forces
    and couples on its planet ``<set>_planet<n>_pin_fr_n`` / ``_ft_n`` / ``_fz_n`` / ``_mr_nm`` / ``_mt_nm``, the held
    member's reaction torque ``<set>_<member>_torque_n_m`` and each mesh's compression at its zone centre
    ``<set>_sun_planet<n>_m`` / ``<set>_ring_planet<n>_m`` (the coordinates x, y, z, tx, ty of the members and the
    planets' z are the system's generic outputs)."""
    zero = np.zeros(size)
    outputs = {}
    index = {j: i for j, i in enumerate(record.index)}
    for n in range(record.part.planets):
        p = planet_index(n)
        for offset, label in ((0, "radial_m"), (3, "tr_rad"), (4, "tt_rad")):
            outputs[f"{record.name}_planet{n + 1}_{label}"] = (np.eye(size)[index[p + offset]], zero)
    names = {"x": "fx_n", "y": "fy_n", "z": "fz_n", "tx": "mx_nm", "ty": "my_nm", "radial": "pin_fr_n",
             "tangential": "pin_ft_n", "axial": "pin_fz_n", "tilt_r": "pin_mr_nm", "tilt_t": "pin_mt_nm",
             "": "torque_n_m"}
    for spring in springs:
        if spring.kind == "support" and spring.axis in ("x", "y"):
            outputs[f"{spring.part}_{names[spring.axis]}"] = support_force(spring, springs, record.carrier_speed, size)
        elif spring.kind in ("support", "pin", "hold"):
            row = spring.row(size)
            outputs[f"{spring.part}_{names[spring.axis]}"] = (-spring.stiffness * row, -spring.damping * row)
    for n in range(record.part.planets):
        for central in ("sun", "ring"):
            rows, area = affine_rows(record.helical.params, n, central), zone(record.helical.params, central)
            row = to_system(rows.h0 + area.centre * rows.hl, record.index, record.scale, size)
            outputs[f"{record.name}_{central}_planet{n + 1}_m"] = (row, zero)
    return outputs


def normal_load_outputs(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None
                        ) -> dict[str, np.ndarray]:
    """``<mesh>_normal_n``: the total normal load (N) of every helical set's mesh along a record (``q``, ``q_rate``
    (N, n) at ``time``), the sum over its contact lines of k w (h q + (c / k) h q') with the contact-line rows h at
    the mesh's phase (``roll``: the roll distance of each mesh, default the nominal phase t / T), linear between the
    table samples: He's N = k delta + c delta' of the mesh's contact lines (the six-DOF model's
    ``HelicalPlanetaryLTV.mesh_loads`` was the stiffness part)."""
    meshes = {mesh.name: mesh for mesh in system.meshes}
    outputs = {}
    for record in system.planetary:
        for name, (rows, damping) in getattr(record, "normal_rows", {}).items():
            mesh = meshes[name]
            s = mesh.roll_speed * time + mesh.roll_offset if roll is None or name not in roll else roll[name]
            position = np.mod(s / mesh.base_pitch, 1.0) * len(rows)
            j0 = np.floor(position).astype(int) % len(rows)
            weight = (position - np.floor(position))[:, None]
            along = (1 - weight) * rows[j0] + weight * rows[(j0 + 1) % len(rows)]
            outputs[f"{name}_normal_n"] = np.einsum("ta,ta->t", along, q + damping * q_rate)
    return outputs
