"""MJCF bodies of a planetary set: the sun, the ring and the carrier carrying the planets.

* ``<set>_sun``, ``<set>_ring``, ``<set>_carrier``: bodies on the set's axis with the slides ``<set>_<member>_x``,
  ``_y`` along world x and y (on their housing bearings, joint springs) and a hinge about world z (the member's
  hinge coordinate; a held ring on a hold spring, none when held rigidly);
* ``<set>_planet<n>``: a body of the carrier at the pin radius, with slides ``_radial`` and ``_tangential`` along
  the carrier's radius and tangent there (the pin bearing: joint springs whose reference is the pin error) and a
  hinge ``_rot`` relative to the carrier, positive along the planet's rotation in the carrier (against the sun).

MuJoCo's multibody dynamics give the planets their Coriolis, centripetal and Euler forces on the turning carrier;
the meshes come from the callback through :mod:`gearmj.mj.frames`. Visual: involute teeth of the sun and the planets,
the ring's internal teeth in a rim, the carrier's plate; the teeth of a helical set twisted along the reference helix
of each member's hand (:func:`gearmj.mj.meshes.gear_mesh`, :func:`~gearmj.mj.meshes.ring_mesh`). The tooth phases at
t = 0 (of the mid-face sections) are those of each sun-planet mesh's exact lag (Parker & Lin's,
:func:`gearmj.planetary.phasing.mesh_lags`, the roll offset (-gamma mod 1) lambda of a planar set's scene;
:func:`gearmj.model.layout.tooth_angles`).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np

from gearmj.mj.meshes import gear_mesh, plate_mesh, ring_mesh, stl_bytes
from gearmj.model.layout import tooth_angles
from gearmj.planetary.phasing import mesh_lags
from gearmj.system.planetary import SystemPlanetary, hinge_name

AXES = {"x": "1 0 0", "y": "0 1 0", "tx": "1 0 0", "ty": "0 1 0"}


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(values))


def _invisible(**extra) -> dict:
    return {"contype": "0", "conaffinity": "0", "group": "1", "mass": "0"} | extra


class SetBuilder:
    """Writes the bodies of one set into a :class:`gearmj.mj.builder._Builder`'s tree."""

    def __init__(self, builder, record: SystemPlanetary) -> None:
        self.builder, self.record, self.part = builder, record, record.part
        self.system = builder.system
        self.index = {c.name: i for i, c in enumerate(self.system.coordinates)}

    def build(self) -> None:
        part = self.part
        x, y = part.position
        angles = self._tooth_angles()
        for member in ("sun", "ring", "carrier"):
            body = ET.SubElement(self.builder.world, "body", name=f"{part.name}_{member}", pos=_fmt([x, y, part.axial]))
            self._member(body, member, angles)

    def _member(self, body: ET.Element, member: str, angles: dict[str, float]) -> None:
        part, pset = self.part, self.part.pset
        for axis, kind in (("x", "slide"), ("y", "slide"), ("z", "slide"), ("tx", "hinge"), ("ty", "hinge")):
            name = f"{part.name}_{member}_{axis}"
            if name in self.index:  # z and the tilts: a helical set (gearmj.system.helical_planetary)
                self.builder.joint(body, name, kind, AXES[axis] if axis != "z" else _fmt([0, 0, part.sense]))
        hinge = hinge_name(part, member)
        inertia = self.system.coordinates[self.index[hinge]].inertia if hinge is not None else 1.0
        if hinge is not None:  # the spin last: the tilts' axes stay in the housing
            sense = -1.0 if part.members[member].speed < 0 else 1.0
            self.builder.joint(body, hinge, "hinge", _fmt([0, 0, part.sense * sense]))
        mass = {"sun": pset.sun.mass, "ring": pset.ring.mass, "carrier": pset.carrier.mass}[member]
        tilt = f"{part.name}_{member}_tx"
        diametral = self.system.coordinates[self.index[tilt]].inertia if tilt in self.index else inertia / 2
        ET.SubElement(body, "inertial", pos="0 0 0", mass=_fmt(mass), diaginertia=_fmt([diametral, diametral,
                                                                                        inertia]))
        geom = part.geometry
        alpha = geom.sun_mesh.reference_pressure_angle
        if member == "sun":
            self._visual(body, f"{part.name}_sun", gear_mesh(geom.sun_mesh.pinion, alpha, pset.sun.face_width,
                                                            self._helix("sun"), angles["sun"]), "0.75 0.6 0.3 1")
        elif member == "ring":
            self._visual(body, f"{part.name}_ring", ring_mesh(geom.ring_mesh.gear, alpha, pset.ring.face_width,
                                                             part.rim_radius, angles["ring"], self._helix("ring")),
                         "0.55 0.55 0.6 1")
        else:
            width = max(pset.planet.face_width, pset.ring.face_width)
            plate = plate_mesh(geom.center_distance + 0.6 * geom.sun_mesh.gear.root_radius, 0.3 * width)
            plate.apply_translation([0, 0, 0.65 * width])  # on the output side
            self._visual(body, f"{part.name}_carrier", plate, "0.35 0.45 0.6 1")
            for n in range(part.planets):
                self._planet(body, n, angles[f"planet{n + 1}"])

    def _planet(self, carrier: ET.Element, n: int, tooth: float) -> None:
        part, pset = self.part, self.part.pset
        beta = part.world_angle(part.geometry.planet_angles[n])
        r_c = part.geometry.center_distance
        name = f"{part.name}_planet{n + 1}"
        body = ET.SubElement(carrier, "body", name=name, pos=_fmt([r_c * math.cos(beta), r_c * math.sin(beta), 0]))
        tangent = beta + part.sense * math.pi / 2
        springs = {s.name: s for s in self.system.springs if s.kind == "pin" and s.part == name}
        joints = [("radial", "slide", "radial", [math.cos(beta), math.sin(beta), 0]),
                  ("tangential", "slide", "tangential", [math.cos(tangent), math.sin(tangent), 0])]
        if f"{name}_z" in self.index:  # a helical set: axial slide and tilts about the radius and the tangent
            joints += [("z", "slide", "axial", [0, 0, part.sense]),
                       ("tr", "hinge", "tilt_r", [math.cos(beta), math.sin(beta), 0]),
                       ("tt", "hinge", "tilt_t", [math.cos(tangent), math.sin(tangent), 0])]
        for axis, kind, pin, direction in joints:
            spring = springs[f"{name}_pin_{pin}"]
            ET.SubElement(body, "joint", name=f"{name}_{axis}", type=kind, axis=_fmt(direction),
                          stiffness=_fmt(spring.stiffness), damping=_fmt(spring.damping), springref=_fmt(spring.offset))
        self.builder.joint(body, f"{name}_rot", "hinge", _fmt([0, 0, -part.sense * part.direction]))  # along its turn
        inertia = pset.planet.polar_inertia
        diametral = self.system.coordinates[self.index[f"{name}_tr"]].inertia if f"{name}_tr" in self.index else \
            inertia / 2
        ET.SubElement(body, "inertial", pos="0 0 0", mass=_fmt(pset.planet.mass),
                      diaginertia=_fmt([diametral, diametral, inertia]))
        geom = part.geometry
        self._visual(body, name, gear_mesh(geom.sun_mesh.gear, geom.sun_mesh.reference_pressure_angle,
                                           pset.planet.face_width, self._helix("planet"), tooth), "0.7 0.7 0.75 1")

    def _helix(self, member: str) -> float:
        """The reference helix angle of ``member``'s visual teeth, signed by its hand (> 0 right; 0: a spur set), rad."""
        helix = self.part.pset.helix
        if helix is None:
            return 0.0
        return helix.angle if getattr(helix, member) == "right" else -helix.angle

    def _visual(self, body: ET.Element, name: str, mesh, rgba: str) -> None:
        self.builder.assets[f"{name}.stl"] = stl_bytes(mesh)
        ET.SubElement(self.builder.asset, "mesh", name=f"{name}_teeth", file=f"{name}.stl")
        ET.SubElement(body, "geom", name=f"{name}_teeth", type="mesh", mesh=f"{name}_teeth", **_invisible(rgba=rgba))

    def _tooth_angles(self) -> dict[str, float]:
        """World polar angles of tooth 0 of the sun, the planets and the ring at t = 0 (module docstring): each planet
        from its sun mesh at that mesh's exact lag; the ring with a space facing planet 1's nearest tooth."""
        part, geom = self.part, self.part.geometry
        sun_geom = geom.sun_mesh
        sun_lags, _ = mesh_lags(geom)
        v = (sun_geom.L_XY, sun_geom.pinion.base_radius + sun_geom.gear.base_radius)
        mirrored = part.sense > 0  # the sun turns counter-clockwise
        angles = {}
        for n, psi in enumerate(geom.planet_angles):
            beta = part.world_angle(psi)
            loa = beta + math.atan2(v[1], v[0]) if mirrored else beta - math.atan2(v[1], v[0])
            mesh = SimpleNamespace(pinion="sun", gear="planet", angle=loa, mirrored=mirrored,
                                   roll_offset=float((-sun_lags[n] % 1.0) * geom.base_pitch))
            found = tooth_angles(mesh, sun_geom)
            angles.setdefault("sun", found["sun"])
            angles[f"planet{n + 1}"] = found["planet"]
        planet_pitch = 2 * math.pi / sun_geom.gear.teeth
        beta = part.world_angle(0.0)
        lead = (beta - angles["planet1"]) % planet_pitch
        lead = lead - planet_pitch if lead > planet_pitch / 2 else lead
        ring = geom.ring_mesh.gear
        angles["ring"] = beta - lead * sun_geom.gear.reference_radius / ring.reference_radius + math.pi / ring.teeth
        return angles
