"""The ``[planetary.<name>]`` part of a train file: a spur or helical planetary set (sun, N planets, ring, carrier), SI.

A set names its members in sub-tables. The sun and the planet (all N alike) take the keys of a ``[gear.<name>]``
table; the ring those of an internal gear; the carrier its mass and inertia. Each of the sun, ring and carrier
either turns with a shaft of the train (``shaft``; rigidly when that shaft carries no gears, else through
``torsional_stiffness``) or is held by the housing (``fixed = true``, through ``torsional_stiffness``, omitted:
rigid). Each sits on its own housing bearing (``bearing_stiffness``, isotropic; 0: floating; omitted: rigid); the
planets on their pins on the carrier (``radial_stiffness``, ``tangential_stiffness``). A helical set (``helix_angle`` > 0, the planets' ``hand``)
adds the axial and tilting stiffnesses of every bearing and pin. The meaning of each key:
``docs/planetary.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from gearmj.model.schema import (DampingSettings, FrictionSettings, Gear, Lubricant, Material, StiffnessSettings, choice,
                                 quantity, table)

#: the members of a set that connect to the train (the planets are internal to the set)
MEMBERS = ("sun", "ring", "carrier")


@dataclass(frozen=True, kw_only=True)
class MemberInput:
    """How a central member is connected: to a train shaft or to the housing, and its housing bearing."""

    shaft: str | None = field(default=None, metadata={"doc": "the train shaft this member turns with"})
    fixed: bool = field(default=False, metadata={"doc": "held by the housing (one member of the set)"})
    torsional_stiffness: float | None = quantity(
        "torsional_stiffness", None, "stiffness of the joint to its shaft, or of the hold when fixed, N m/rad; "
        "omitted: rigid (a shaft joined rigidly must carry no gears: it is then the member itself)")
    torsional_damping_ratio: float = quantity("dimensionless", 0.02, "damping ratio of that joint or hold")
    bearing_stiffness: float = quantity("stiffness", math.inf, "radial stiffness of its bearing to the housing, the "
                                        "same in every direction, N/m (0: floating)")
    axial_stiffness: float = quantity("stiffness", math.inf, "axial stiffness of its bearing to the housing (helical "
                                      "sets: it takes the thrust), N/m (omitted: rigid)")
    tilt_stiffness: float = quantity("torsional_stiffness", math.inf, "tilting stiffness of its bearing about each "
                                     "diameter (helical sets), N m/rad (omitted: rigid)")


@dataclass(frozen=True, kw_only=True)
class SunInput(Gear, MemberInput):
    """The sun: the keys of a ``[gear.<name>]`` table and its connection."""

    EXCLUDED_KEYS: ClassVar[dict[str, str]] = {
        "support": "a planetary member's bearing is bearing_stiffness; it turns with a shaft of the train."}


@dataclass(frozen=True, kw_only=True)
class PlanetInput(Gear):
    """A planet (all planets are alike) and its bearing on the carrier pin."""

    EXCLUDED_KEYS: ClassVar[dict[str, str]] = {
        "support": "a planet sits on its pin: radial_stiffness and tangential_stiffness."}

    radial_stiffness: float = quantity("stiffness", doc="planet bearing stiffness along the carrier radius, N/m")
    tangential_stiffness: float = quantity("stiffness", doc="planet bearing stiffness along the carrier tangent, N/m")
    axial_stiffness: float | None = quantity("stiffness", None, "axial stiffness of the planet on its pin, N/m "
                                             "(helical sets: required)")
    tilt_stiffness: float | None = quantity("torsional_stiffness", None, "tilting stiffness of the planet on its pin "
                                            "about its radial and tangential axes, N m/rad (helical sets: required)")
    radial_pin_errors: tuple[float, ...] = field(default=(), metadata={
        "list": "length", "doc": "radial position error of each planet pin, outward (one value per planet), m"})
    tangential_pin_errors: tuple[float, ...] = field(default=(), metadata={
        "list": "length", "doc": "tangential position error of each pin, in the sun's sense of rotation, m"})


@dataclass(frozen=True, kw_only=True)
class RingInput(MemberInput):
    """The ring (internal gear): teeth, rim and connection (internal-gear shift convention of docs/planetary.md)."""

    teeth: int = field(metadata={"integer": True, "doc": "number of internal teeth"})
    face_width: float = quantity("length", doc="face width, m")
    mass: float = quantity("mass", doc="mass, kg")
    polar_inertia: float = quantity("inertia", doc="polar moment of inertia, kg m^2")
    tip_diameter: float | None = quantity("length", None, "inner (addendum) diameter; default from addendum_factor")
    root_diameter: float | None = quantity("length", None, "outer (dedendum) diameter; default from dedendum_factor")
    rim_diameter: float | None = quantity("length", None, "outside diameter of the rim (drawing, collisions); "
                                          "default root diameter + 12 modules")
    addendum_factor: float = quantity("dimensionless", 1.0, "addendum / module")
    dedendum_factor: float = quantity("dimensionless", 1.25, "dedendum / module")
    profile_shift: float = quantity("dimensionless", 0.0, "profile shift (positive: larger tip circle)")
    roughness: float = quantity("length", 0.4e-6, "flank roughness R_avg, m")
    material: Material = table(Material, "elastic material")


@dataclass(frozen=True, kw_only=True)
class CarrierInput(MemberInput):
    """The planet carrier."""

    mass: float = quantity("mass", doc="mass, kg (without the planets)")
    polar_inertia: float = quantity("inertia", doc="polar moment of inertia, kg m^2 (without the planets)")


@dataclass(frozen=True, kw_only=True)
class PlanetaryInput:
    """A planetary set of a train: cutting data, helix, planet positions, placement, members and mesh settings."""

    planets: int = field(metadata={"integer": True, "doc": "number of planets N", "required": True})
    module: float | None = quantity("length", None, "module m (give module or diametral_pitch)")
    diametral_pitch: float | None = quantity("inverse_length", None, "diametral pitch P = 1/m, 1/m")
    pressure_angle: float = quantity("angle", math.radians(20.0), "reference pressure angle")
    helix_angle: float = quantity("angle", 0.0, "reference helix angle beta (0: a spur set; helical sets: the "
                                  "six-DOF model, docs/planetary.md)")
    pitch_plane: str = choice(("transverse", "normal"), "transverse", "plane of module and pressure angle (helical)")
    hand: str = choice(("right", "left"), "right", "hand of the planets' helix (the sun the other, the ring the same)")
    sun_hand: str | None = field(default=None, metadata={"doc": "hand of the sun (checked: the other hand than the "
                                                                "planets'); default that"})
    ring_hand: str | None = field(default=None, metadata={"doc": "hand of the ring (checked: the planets' hand); "
                                                                 "default that"})
    center_distance: float | None = quantity("length", None, "operating centre distance sun-planet = planet-ring "
                                             "(the carrier radius); default the zero-backlash value")
    planet_angles: tuple[float, ...] | None = field(default=None, metadata={
        "list": "angle", "doc": "position of each planet in the sun's sense from planet 1 (0 first); default equal "
        "spacing"})
    position: float = quantity("length", 0.0, "axial position of the mid-face (world z), m")
    angle: float = quantity("angle", math.pi / 2, "world polar angle of planet 1 at t = 0")
    sun: SunInput = field(metadata={"table": SunInput, "required": True, "doc": "the sun"})
    planet: PlanetInput = field(metadata={"table": PlanetInput, "required": True, "doc": "the planets"})
    ring: RingInput = field(metadata={"table": RingInput, "required": True, "doc": "the ring"})
    carrier: CarrierInput = field(metadata={"table": CarrierInput, "required": True, "doc": "the carrier"})
    friction: FrictionSettings = table(FrictionSettings, "sliding friction of every mesh of the set "
                                       "(default: [friction])")
    lubricant: Lubricant = table(Lubricant, "lubricant of the set (default: [lubricant])")
    damping: DampingSettings = table(DampingSettings, "mesh damping of both meshes and the damping of the set's "
                                     "bearings and pins (default: [damping])")
    stiffness: StiffnessSettings = table(StiffnessSettings, "mesh stiffness method of both meshes "
                                         "(pem or rectangular; default: [stiffness])")
