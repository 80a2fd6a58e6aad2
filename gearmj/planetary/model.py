"""Description of a spur planetary gear set (phase A: standalone dataclasses, SI).

A set is a sun, N identical planets on a carrier and a ring. The sun and the planets are ordinary
:class:`gearmj.model.schema.Gear` objects (their ``support`` is, for the sun, its bearing to the housing
and, for a planet, its bearing on the carrier pin: ``bearing_stiffness_x`` radial, ``_y`` tangential);
the ring is a :class:`RingGear`. One member is held by a torsional spring (``PlanetaryOperating.fixed``). With
``direction = +1`` the power flows sun -> planets -> ring in the carrier frame: with the ring or the carrier
held the sun is the input and the remaining member the output, whose free rotation is the set's rigid-body
motion; with the sun held the carrier is the input and the ring the output. With ``direction = -1`` the same
set runs backwards: every speed is reversed and every static torque kept, so input and output swap (the
carrier drives the sun with the ring held, a step-up set; the ring drives the sun with the carrier held; the
ring drives the carrier with the sun held); in the carrier frame the ring then drives the planets, which drive
the sun, on the same flanks, and every contact point runs its path of contact the other way.

``sun_pair`` and ``ring_pair`` give each mesh as a :class:`GearPair` at its carrier-frame operating
point (sun-planet: pinion = sun; ring-planet: pinion = planet, gear = the ring), the form the stiffness,
friction and mesh-table code takes. The ring stands in for a ``Gear`` there (it has the fields that
code reads: teeth, face width, material, roughness, inertia, tip relief).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from gearmj.errors import ModelError
from gearmj.model.schema import (DampingSettings, FrictionSettings, Gear, GearPair, Lubricant, Material,
                                 OperatingPoint, PairGeometryInput, StiffnessSettings, Support, TipRelief)

FIXED_MEMBERS = ("ring", "carrier", "sun")


@dataclass(frozen=True, kw_only=True)
class RingGear:
    """The internal gear. Shift convention of :mod:`gearmj.geometry.internal` (positive: tip circle larger)."""

    teeth: int
    face_width: float
    mass: float
    polar_inertia: float
    tip_diameter: float | None = None     # inner (addendum) diameter; default from addendum_factor
    root_diameter: float | None = None    # outer (dedendum) diameter; default from dedendum_factor
    addendum_factor: float = 1.0
    dedendum_factor: float = 1.25
    profile_shift: float = 0.0
    roughness: float = 0.4e-6
    material: Material = field(default_factory=Material)
    support: Support = field(default_factory=Support)   # ring bearing to the housing (isotropic)
    tip_relief: TipRelief | None = None                  # not supported in phase A


@dataclass(frozen=True, kw_only=True)
class Carrier:
    """The planet carrier: mass, polar inertia and its bearing to the housing (isotropic)."""

    mass: float
    polar_inertia: float
    support: Support = field(default_factory=Support)


@dataclass(frozen=True, kw_only=True)
class PlanetaryOperating:
    """Sun torque and speed magnitudes (with the sun held: its reaction and its speed relative to the carrier,
    |w_s - w_c| = |w_c|); the member held (``fixed``) by ``fixed_stiffness`` (N m/rad).

    ``direction`` +1: the power flows sun -> ring in the carrier frame; -1: the set runs backwards (module doc), the
    sun turning at ``-sun_speed`` in the sense of its static torque ``sun_torque``."""

    sun_torque: float
    sun_speed: float
    fixed: str = "ring"
    fixed_stiffness: float = 1e9 * 0.1375**2   # Lin & Parker (1999) Table 1: k_ru = 1e9 N/m at r = 137.5 mm
    oil_temperature: float = 333.15
    direction: int = 1


@dataclass(frozen=True)
class Helix:
    """A helical set's reference helix angle beta (rad, 0 < beta <= 45 deg), the hand ("right" | "left") of each
    member and the plane of the set's module and pressure angle ("transverse" | "normal", as ``pair.pitch_plane``);
    checked by :func:`gearmj.planetary.helical_set.planet_hand`."""

    angle: float
    sun: str = "left"
    planet: str = "right"
    ring: str = "right"
    pitch_plane: str = "transverse"


@dataclass(frozen=True, kw_only=True)
class PlanetarySet:
    """A spur planetary set: geometry, inertia, supports, operating point and mesh settings (SI)."""

    sun: Gear
    planet: Gear
    ring: RingGear
    carrier: Carrier
    planets: int
    module: float
    operating: PlanetaryOperating
    pressure_angle: float = math.radians(20.0)
    planet_angles: tuple[float, ...] | None = None   # psi_n, rad, CCW from planet 1 (psi_1 = 0); None: equal
    center_distance: float | None = None             # operating; None: the zero-backlash standard value
    friction: FrictionSettings = field(default_factory=FrictionSettings)
    lubricant: Lubricant = field(default_factory=Lubricant)
    damping: DampingSettings = field(default_factory=DampingSettings)
    stiffness: StiffnessSettings = field(default_factory=StiffnessSettings)
    name: str = ""
    helix: Helix | None = None                       # a helical set (gearmj.planetary.helical_set); None: spur

    @property
    def angles(self) -> tuple[float, ...]:
        """Planet positions psi_n (rad): ``planet_angles`` or equal spacing 2 pi n / N."""
        if self.planet_angles is not None:
            return tuple(self.planet_angles)
        return tuple(2 * math.pi * n / self.planets for n in range(self.planets))


@dataclass(frozen=True)
class Kinematics:
    """Speeds (rad/s, absolute and relative to the carrier) in the sense of the sun's static torque (all negative
    for a set running backwards)."""

    sun: float
    carrier: float
    ring: float

    def relative(self, teeth_sun: int, teeth_planet: int, teeth_ring: int) -> dict[str, float]:
        """Carrier-frame speeds: sun, planet and ring (the last two turning against the sun)."""
        sun = self.sun - self.carrier
        return {"sun": sun, "planet": -sun * teeth_sun / teeth_planet, "ring": -sun * teeth_sun / teeth_ring}


def kinematics(pset: PlanetarySet) -> Kinematics:
    """Absolute speeds from the sun speed, the held member and the direction (Willis: z_s (w_s - w_c) =
    -z_r (w_r - w_c))."""
    op = pset.operating
    if op.fixed not in FIXED_MEMBERS:
        raise ModelError(f"operating.fixed = {op.fixed!r} is not a member of the set "
                         f"(allowed: {', '.join(FIXED_MEMBERS)}).")
    if not op.sun_speed > 0:
        raise ModelError(f"operating.sun_speed = {op.sun_speed:.6g} rad/s must be positive (a magnitude; "
                         "direction gives the sense).")
    if not op.sun_torque > 0:
        raise ModelError(f"operating.sun_torque = {op.sun_torque:.6g} N m must be positive (a magnitude along Lin & "
                         "Parker's sense).")
    if op.direction not in (1, -1):
        raise ModelError(f"operating.direction = {op.direction!r} must be +1 (power sun -> ring in the carrier "
                         "frame) or -1 (the set runs backwards).")
    z_s, z_r = pset.sun.teeth, pset.ring.teeth
    sun = op.direction * op.sun_speed
    if op.fixed == "sun":  # the carrier turns against the sun's static torque: w_s - w_c = +sun
        return Kinematics(0.0, -sun, -sun * (1 + z_s / z_r))
    if op.fixed == "ring":
        return Kinematics(sun, sun * z_s / (z_s + z_r), 0.0)
    return Kinematics(sun, 0.0, -sun * z_s / z_r)


def _pair_input(pset: PlanetarySet, center_distance: float) -> PairGeometryInput:
    return PairGeometryInput(module=pset.module, pressure_angle=pset.pressure_angle, center_distance=center_distance)


def sun_pair(pset: PlanetarySet, center_distance: float | None = None) -> GearPair:
    """The sun-planet mesh of one planet as a gear pair at its carrier-frame operating point.

    Pinion torque T_s / N (equal sharing, the static mean) and speed |w_s - w_c|.
    """
    rel = kinematics(pset).relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    op = OperatingPoint(torque=pset.operating.sun_torque / pset.planets, speed=abs(rel["sun"]),
                        oil_temperature=pset.operating.oil_temperature)
    return GearPair(pinion=pset.sun, gear=pset.planet, pair=_pair_input(pset, center_distance), operating=op,
                    name=f"{pset.name} sun-planet", friction=pset.friction, lubricant=pset.lubricant,
                    damping=pset.damping, stiffness=pset.stiffness)


def ring_pair(pset: PlanetarySet, center_distance: float, sun_base_radius: float,
              planet_base_radius: float) -> GearPair:
    """The ring-planet mesh of one planet as a "pair" (pinion = planet, gear = the ring).

    The planet torque is W r_b,planet with W = T_s / (N r_b,sun), the mesh load equal to the sun mesh's
    (planet torque balance, frictionless pin); speed |w_planet - w_c|.
    """
    if pset.ring.tip_relief is not None:
        raise ModelError("ring.tip_relief is not supported (the relief of an internal tooth grows towards smaller "
                         "roll angles); remove it or model the relief on the planet.")
    rel = kinematics(pset).relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    load = pset.operating.sun_torque / (pset.planets * sun_base_radius)
    op = OperatingPoint(torque=load * planet_base_radius, speed=abs(rel["planet"]),
                        oil_temperature=pset.operating.oil_temperature)
    ring = pset.ring  # stands in for a Gear (module doc)
    return GearPair(pinion=pset.planet, gear=ring, pair=_pair_input(pset, center_distance),  # type: ignore[arg-type]
                    operating=op, name=f"{pset.name} ring-planet", friction=pset.friction, lubricant=pset.lubricant,
                    damping=pset.damping, stiffness=pset.stiffness)
