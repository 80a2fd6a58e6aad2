"""Geometry and kinematics of a pair or a gear train (``gearmj info``; He 2.1, 2.6-2.7, 6.3).

:func:`info` returns an :class:`InfoResult`: the ``gearmj info --json`` object (lengths in m, angles in rad,
velocities in m/s) with the pair-position table of one mesh cycle as a DataFrame and an xarray Dataset, and a figure
of the tooth pairs along the line of action over the cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.analysis.export import Exportable, frame, variable, xarray
from gearmj.errors import ModelError
from gearmj.geometry.helical import helical_geometry
from gearmj.geometry.spur import SpurGeometry, spur_geometry
from gearmj.model.blank import blank_inertia
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain, train_from_pair

#: the per-mesh columns of a train's table
MESH_COLUMNS = ("name", "pinion", "gear", "type", "contact_ratio", "mesh_frequency_hz", "gear_ratio",
                "center_distance_m", "pinion_torque_n_m", "cycles_per_period")


@dataclass(frozen=True)
class InfoResult(Exportable):
    """``payload``: the ``gearmj info --json`` object; ``kind``: ``"pair"`` (with the ``cycle`` table) or
    ``"train"`` (with ``meshes``, ``shafts``, ``planetary``)."""

    payload: dict
    kind: str

    def to_json(self) -> dict:
        return self.payload

    def to_dataframe(self):
        """A pair: one row per instant of the mesh cycle and tooth pair (``t_over_t_c``, ``pair``,
        ``pair_position_m``, ``in_contact``, ``sliding_velocity_m_per_s``); a train: one row per mesh."""
        if self.kind == "train":
            meshes = self.payload["meshes"]
            columns = {key: [m[key] for m in meshes] for key in MESH_COLUMNS}
            return frame(columns, {"mesh_frequency_hz": "Hz", "center_distance_m": "m", "pinion_torque_n_m": "N m"})
        cycle = self.payload["cycle"]
        positions = np.asarray(cycle["pair_position_m"])  # (pairs, instants)
        pairs, points = positions.shape
        columns = {"t_over_t_c": np.tile(cycle["t_over_t_c"], pairs), "pair": np.repeat(np.arange(pairs), points),
                   "pair_position_m": positions.ravel(), "in_contact": np.asarray(cycle["in_contact"]).ravel(),
                   "sliding_velocity_m_per_s": np.asarray(cycle["sliding_velocity_m_per_s"]).ravel()}
        return frame(columns, {"pair_position_m": "m", "sliding_velocity_m_per_s": "m/s"})

    def to_xarray(self):
        """A pair: the cycle table over (``position``, ``pair``), the scalar geometry in the attributes; a train:
        the per-mesh numbers over ``mesh``."""
        xr = xarray()
        if self.kind == "train":
            meshes = self.payload["meshes"]
            data = {key: variable("mesh", [m[key] for m in meshes], key, unit, label) for key, unit, label in (
                ("contact_ratio", "", "profile contact ratio"), ("mesh_frequency_hz", "Hz", "mesh frequency"),
                ("gear_ratio", "", "gear ratio"), ("center_distance_m", "m", "centre distance"),
                ("pinion_torque_n_m", "N m", "pinion torque"))}
            return xr.Dataset(data, coords={"mesh": ("mesh", [m["name"] for m in meshes])},
                              attrs={"name": self.payload["name"] or ""})
        cycle = self.payload["cycle"]
        dims = ("pair", "position")
        data = {"pair_position": variable(dims, cycle["pair_position_m"], "pair_position", "m",
                                          "tooth pair position along the line of action"),
                "in_contact": variable(dims, np.asarray(cycle["in_contact"]).astype(np.int8), "in_contact", "",
                                       "tooth pair in contact (1)"),
                "sliding_velocity": variable(dims, cycle["sliding_velocity_m_per_s"], "sliding_velocity", "m/s",
                                             "sliding velocity")}
        scalars = {k: v for k, v in self.payload.items() if isinstance(v, (int, float, str)) and v is not None}
        coords = {"t_over_t_c": ("position", np.asarray(cycle["t_over_t_c"]),
                                 {"units": "", "long_name": "time over the mesh period"})}
        return xr.Dataset(data, coords=coords, attrs=scalars)

    def plot(self):
        """Figure: a pair's tooth-pair positions along the line of action and their sliding velocities over one
        mesh cycle; a train's mesh frequencies and contact ratios (:func:`gearmj.plots.info.plot_info`)."""
        from gearmj.plots.info import plot_info

        return plot_info(self)


def info(model: GearPair | GearTrain, cycle_points: int = 8) -> InfoResult:
    """Geometry and kinematics of ``model``; a pair (or a pair file's train) with ``cycle_points`` instants per mesh
    cycle in its pair-position table."""
    if cycle_points < 1:
        raise ModelError(f"cycle_points = {cycle_points} must be at least 1.")
    train = train_from_pair(model) if isinstance(model, GearPair) else model
    if train.pair is not None:
        return InfoResult(info_payload(train.pair, cycle_points), "pair")
    return InfoResult(train_payload(train), "train")


def info_payload(model: GearPair, cycle_points: int = 8) -> dict:
    """The ``gearmj info --json`` object (lengths in m, angles in rad, velocities in m/s)."""
    geom = spur_geometry(model)
    speed = model.operating.speed
    payload = {
        "name": model.name,
        "contact_ratio": geom.contact_ratio,
        "pairs": geom.pairs,
        "base_pitch_m": geom.base_pitch,
        "mesh_frequency_hz": geom.mesh_frequency(speed),
        "mesh_period_s": geom.mesh_period(speed),
        "operating_pressure_angle_rad": geom.operating_pressure_angle,
        "center_distance_m": geom.center_distance,
        "gear_ratio": geom.gear_ratio,
        "t_b_over_t_c": geom.t_b_over_t_c,
        "t_p_over_t_c": geom.t_p_over_t_c,
        "line_of_action": {f"{k}_m": v for k, v in geom.lengths().items()},
        "points_m": geom.points(),
        "radii_m": {f"{who}_{kind}": getattr(circles, f"{kind}_radius")
                    for who, circles in (("pinion", geom.pinion), ("gear", geom.gear))
                    for kind in ("base", "reference", "tip", "root")},
        "roll_angles_rad": {name: float(geom.roll_angle(x)) for name, x in geom.points().items() if name != "X"},
        "cycle": cycle_table(geom, speed, cycle_points),
        "operating": {"torque_n_m": model.operating.torque, "speed_rad_per_s": speed,
                      "speed_rpm": speed * 30 / math.pi},
        "inertia": {label: inertia_entry(model, label) for label in ("pinion", "gear")},
        "backlash": backlash_payload(geom, model.mesh.backlash),
        "contact_law": model.mesh.contact,
    }
    if model.is_helical:
        helical = helical_geometry(model)
        payload |= {
            "transverse_contact_ratio": helical.transverse_contact_ratio,
            "face_contact_ratio": helical.face_contact_ratio,
            "total_contact_ratio": helical.total_contact_ratio,
            "base_helix_angle_rad": helical.base_helix_angle,
            "helix_angle_rad": helical.helix_angle,
            "helical_pairs": helical.pairs,
            "mean_contact_length_m": helical.mean_contact_length,
        }
    return payload


def inertia_entry(model: GearPair, label: str) -> dict:
    """Mass and polar inertia of one gear as used, as its blank has them, and where the used ones come from."""
    gear = getattr(model, label)
    blank = blank_inertia(model, gear, label)
    return {"mass_kg": gear.mass, "polar_inertia_kg_m2": gear.polar_inertia, "blank_mass_kg": blank.mass,
            "blank_polar_inertia_kg_m2": blank.polar_inertia, "bore_diameter_m": 2 * blank.bore_radius,
            "bore_assumed": gear.bore_diameter == 0,
            "source": {name: "blank" if name in gear.derived else "given" for name in ("mass", "polar_inertia")}}


def backlash_payload(geom: SpurGeometry, given: float | None = None) -> dict:
    """The backlash the model uses (m): ``given`` (``mesh.backlash``, along the line of action; circular = given /
    cos a_w) or the one from the tooth thicknesses and centre distance (:func:`gearmj.mesh.flanks.backlash_of`),
    with its ``source`` and the geometric values."""
    from gearmj.mesh.flanks import backlash_of

    backlash = backlash_of(geom)
    geometric = {"geometric_circular_m": backlash.circular, "geometric_line_of_action_m": backlash.line_of_action}
    if given is None:
        return {"circular_m": backlash.circular, "line_of_action_m": backlash.line_of_action,
                "source": "tooth thicknesses"} | geometric
    return {"circular_m": given / math.cos(geom.operating_pressure_angle), "line_of_action_m": given,
            "source": "given"} | geometric


def cycle_table(geom: SpurGeometry, speed: float, points: int) -> dict:
    """Pair positions, contact flags and sliding velocities at ``points`` instants of one mesh cycle."""
    roll = np.arange(points) * geom.base_pitch / points
    positions = geom.pair_positions(roll)
    velocities = geom.surface_velocities(positions, speed)
    return {
        "t_over_t_c": roll / geom.base_pitch,
        "pair_position_m": positions,
        "in_contact": geom.in_contact(positions),
        "sliding_velocity_m_per_s": np.where(geom.in_contact(positions), velocities["sliding"], 0.0),
    }


def train_payload(train: GearTrain) -> dict:
    """The ``gearmj info --json`` object of a train: ``meshes`` (name, gears, type, contact ratios, mesh frequency,
    cycles in the common period), ``shafts`` (gears, speed, axis position, bearings), drive, loads, common period."""
    from gearmj.system.period import common_period

    if train.meshes:
        first = spur_geometry(train.reference_mesh.pair).mesh_period(train.reference_mesh.pair.operating.speed)
    else:
        first = next(iter(train.planetary.values())).mesh_period
    period = common_period(train, first)
    meshes = []
    for (name, mesh), cycles in zip(train.meshes.items(), period.cycles):
        pair, geom = mesh.pair, spur_geometry(mesh.pair)
        entry = {"name": name, "pinion": mesh.pinion, "gear": mesh.gear, "type": mesh.kind,
                 "contact_ratio": geom.contact_ratio, "mesh_frequency_hz": geom.mesh_frequency(pair.operating.speed),
                 "gear_ratio": geom.gear_ratio, "center_distance_m": geom.center_distance,
                 "pinion_torque_n_m": pair.operating.torque, "line_of_action_angle_rad": mesh.angle,
                 "mirrored": mesh.mirrored, "cycles_per_period": cycles,
                 "backlash": backlash_payload(geom, pair.mesh.backlash),
                 "contact_law": pair.mesh.contact}
        if pair.is_helical:
            helical = helical_geometry(pair)
            entry |= {"transverse_contact_ratio": helical.transverse_contact_ratio,
                      "face_contact_ratio": helical.face_contact_ratio,
                      "total_contact_ratio": helical.total_contact_ratio}
        meshes.append(entry)
    members = {}
    for part in train.planetary.values():
        for member in part.members.values():
            if member.shaft is not None:
                members.setdefault(member.shaft, []).append(f"{part.name}.{member.name}")
    shafts = [{"name": s.name, "gears": list(s.gears) + members.get(s.name, []), "speed_rad_per_s": s.speed, "speed_rpm": s.speed * 30 / math.pi,
               "direction": "counter-clockwise" if s.spin > 0 else "clockwise", "position_m": list(s.position),
               "bearings": [b.name for b in train.bearings.values() if b.shaft == s.name]}
              for s in train.shafts.values()]
    sets, at = [], len(meshes)
    for part in train.planetary.values():  # the system's meshes: the train's, then 2 N per set
        sets.append(planetary_payload(part, period.cycles[at] if period.cycles else None))
        at += 2 * part.planets
    faces = static_faces(train)
    for entry in sets:
        if entry["name"] in faces:
            entry["helix"]["static_face"] = faces[entry["name"]]
    return {"name": train.name, "meshes": meshes, "planetary": sets, "shafts": shafts,
            "drive": {"shaft": train.drive.shaft, "type": train.drive.type, "torque_n_m": train.drive.torque,
                      "speed_rad_per_s": train.drive.speed},
            "loads": [{"name": load.name, "shaft": load.shaft, "torque_n_m": load.torque} for load in train.loads.values()],
            "common_period_s": period.period, "common_period_note": period.reason}


def static_faces(train: GearTrain) -> dict[str, dict[str, float]]:
    """{helical set: its faces' line loads at the static deflection (:func:`gearmj.system.helical_set_faces.
    static_face_loads`)}, from the train system at dof 12; empty without a helical set."""
    if all(part.pset.helix is None for part in train.planetary.values()):
        return {}
    from gearmj.system import compile_system, static_state
    from gearmj.system.helical_set_faces import static_face_loads

    system = compile_system(train, 12)
    return static_face_loads(system, static_state(system).q)


def planetary_payload(part, cycles: int) -> dict:
    """One planetary set of ``gearmj info --json``: tooth counts, arrangement, ratio, speeds, the mesh frequency in the
    carrier frame, both meshes' geometry, the Parker & Lin mesh phases and Parker's excitation rule per order."""
    from gearmj.planetary.phasing import excitation, mesh_lags, ring_sun_phase

    pset, geom = part.pset, part.geometry
    sun_lags, ring_lags = mesh_lags(geom)
    members = part.members
    rpm = 30 / math.pi
    along = math.copysign(rpm, members[part.input].speed)  # speeds signed along the input member's rotation
    helix = {}
    if pset.helix is not None:
        from gearmj.planetary.helical_set import helix_summary

        helix = {"helix": helix_summary(pset, geom)}
    return helix | {
        "name": part.name, "planets": part.planets, "sun_teeth": pset.sun.teeth, "planet_teeth": pset.planet.teeth,
        "ring_teeth": pset.ring.teeth, "planet_angles_rad": list(geom.planet_angles), "fixed": part.fixed,
        "output": part.output, "sun_shaft": part.sun_shaft, "output_shaft": part.output_shaft,
        "ratio": members[part.input].speed / members[part.output].speed,
        "sun_speed_rpm": members["sun"].speed * along, "carrier_speed_rpm": members["carrier"].speed * along,
        "ring_speed_rpm": members["ring"].speed * along,
        "sun_torque_n_m": pset.operating.sun_torque, "mesh_frequency_hz": 1.0 / part.mesh_period,
        "mesh_period_s": part.mesh_period, "cycles_per_period": cycles, "center_distance_m": geom.center_distance,
        "sun_mesh": {"contact_ratio": geom.sun_mesh.contact_ratio, "base_pitch_m": geom.base_pitch,
                     "operating_pressure_angle_rad": geom.sun_mesh.operating_pressure_angle},
        "ring_mesh": {"contact_ratio": geom.ring_mesh.contact_ratio, "base_pitch_m": geom.base_pitch,
                      "operating_pressure_angle_rad": geom.ring_mesh.operating_pressure_angle},
        "sun_mesh_phases": [float(v) for v in sun_lags], "ring_mesh_phases": [float(v) for v in ring_lags],
        "ring_sun_phase": ring_sun_phase(geom),
        "sun_excitation": [excitation(pset.sun.teeth, part.planets, order) for order in range(1, 6)]
        if pset.planet_angles is None else None,
    }
