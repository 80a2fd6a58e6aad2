"""Published and example planetary sets (used by the tests, the benchmark and docs/planetary.md).

* :func:`lin_parker_1999` -- the example system of Lin & Parker (1999) Table 1 as Lin & Parker
  parameters (masses, I/r^2, base diameters, stiffnesses, 24.6 deg pressure angles);
* :func:`example_set` -- a spur planetary set with real teeth (module 2 mm, 30 mm face, steel), sun driving,
  ring held, for the time-varying mesh model. Its inertias are plausible for solid steel blanks; it is not
  taken from a publication.
"""

from __future__ import annotations

import math

from gearmj.model.schema import Gear, Support
from gearmj.planetary.lumped import LumpedPlanetary, Member, PlanetMember
from gearmj.planetary.model import Carrier, PlanetaryOperating, PlanetarySet, RingGear


def equal_angles(planets: int) -> tuple[float, ...]:
    """Equally spaced planet angles 2 pi n / N, rad."""
    return tuple(2 * math.pi * n / planets for n in range(planets))


def lin_parker_1999(planets: int, carrier_speed: float = 0.0) -> LumpedPlanetary:
    """Lin & Parker (1999) Table 1: sun/ring/carrier/planet masses 0.4/2.35/5.43/0.66 kg, I/r^2
    0.39/3.00/6.29/0.61 kg, base diameters 77.4/275.0/176.8/100.3 mm, mesh stiffness 5e8 N/m, bearing
    stiffnesses 1e8 N/m, torsional stiffness of the ring 1e9 N/m (sun and carrier 0), pressure angles 24.6 deg."""
    bearing = 1e8
    radius = {"sun": 77.4e-3 / 2, "ring": 275.0e-3 / 2, "carrier": 176.8e-3 / 2, "planet": 100.3e-3 / 2}
    alpha = math.radians(24.6)
    return LumpedPlanetary(
        sun=Member(0.4, 0.39, radius["sun"], bearing, 0.0),
        ring=Member(2.35, 3.00, radius["ring"], bearing, 1e9),
        carrier=Member(5.43, 6.29, radius["carrier"], bearing, 0.0),
        planet=PlanetMember(0.66, 0.61, radius["planet"], bearing, bearing),
        planet_angles=equal_angles(planets), sun_pressure_angle=alpha, ring_pressure_angle=alpha,
        sun_mesh_stiffness=5e8, ring_mesh_stiffness=5e8, carrier_speed=carrier_speed)


def cooley_parker_2012(planets: int, carrier_speed: float = 0.0) -> LumpedPlanetary:
    """Cooley & Parker (2012, J. Vib. Acoust. 134:061014) Table 1: sun/ring/carrier/planet masses 3/7.64/12/1.86 kg,
    I/r^2 1.75/8.09/6.80/1.25 kg, base diameters 55.75/109.7/27.0 mm and carrier diameter 88.6 mm, mesh stiffnesses
    1e8 N/m, bearing stiffnesses 2e7 (sun), 1e8 (ring), 5e7 (carrier), 1e7 (planet pins) N/m, torsional stiffnesses
    2e7 (sun), 1e8 (ring and carrier) N/m, pressure angles 20 deg: every member held torsionally, no rigid mode."""
    radius = {"sun": 55.75e-3 / 2, "ring": 109.7e-3 / 2, "carrier": 88.6e-3 / 2, "planet": 27.0e-3 / 2}
    alpha = math.radians(20.0)
    return LumpedPlanetary(
        sun=Member(3.0, 1.75, radius["sun"], 2e7, 2e7),
        ring=Member(7.64, 8.09, radius["ring"], 1e8, 1e8),
        carrier=Member(12.0, 6.80, radius["carrier"], 5e7, 1e8),
        planet=PlanetMember(1.86, 1.25, radius["planet"], 1e7, 1e7),
        planet_angles=equal_angles(planets), sun_pressure_angle=alpha, ring_pressure_angle=alpha,
        sun_mesh_stiffness=1e8, ring_mesh_stiffness=1e8, carrier_speed=carrier_speed)


def example_set(planets: int = 4, sun_teeth: int = 28, planet_teeth: int = 26, ring_teeth: int = 80,
                sun_torque: float = 200.0, sun_rpm: float = 3000.0, bearing_stiffness: float = 1e8,
                **options) -> PlanetarySet:
    """A spur set of module 2 mm (defaults: 28/26/80 teeth, 4 planets, 200 N m at 3000 rpm on the sun).

    ``options`` go to :class:`PlanetarySet` (e.g. ``friction``, ``stiffness``, ``planet_angles``).
    """
    support = Support(bearing_stiffness_x=bearing_stiffness, bearing_stiffness_y=bearing_stiffness)
    face, density, module = 0.03, 7833.0, 2e-3

    def disc(teeth: int) -> tuple[float, float]:
        radius = teeth * module / 2
        mass = density * math.pi * radius**2 * face
        return mass, 0.5 * mass * radius**2

    sun_mass, sun_inertia = disc(sun_teeth)
    planet_mass, planet_inertia = disc(planet_teeth)
    ring_radius = ring_teeth * module / 2
    outer = ring_radius + 6 * module
    ring_mass = density * math.pi * (outer**2 - ring_radius**2) * face
    sun = Gear(teeth=sun_teeth, face_width=face, mass=sun_mass, polar_inertia=sun_inertia, support=support)
    planet = Gear(teeth=planet_teeth, face_width=face, mass=planet_mass, polar_inertia=planet_inertia,
                  support=support)
    ring = RingGear(teeth=ring_teeth, face_width=face, mass=ring_mass,
                    polar_inertia=0.5 * ring_mass * (outer**2 + ring_radius**2), support=support)
    carrier_radius = (sun_teeth + planet_teeth) * module / 2 + planet_teeth * module / 2
    carrier_mass = density * math.pi * carrier_radius**2 * 0.02
    carrier = Carrier(mass=carrier_mass, polar_inertia=0.5 * carrier_mass * carrier_radius**2, support=support)
    operating = PlanetaryOperating(sun_torque=sun_torque, sun_speed=sun_rpm * math.pi / 30)
    return PlanetarySet(sun=sun, planet=planet, ring=ring, carrier=carrier, planets=planets, module=module,
                        operating=operating, **options)


def lin_parker_helical(planets: int, base_helix_angle: float, hand: int = 1,
                       carrier_speed: float = 0.0) -> "HelicalPlanetary":
    """Lin & Parker's Table 1 set (:func:`lin_parker_1999`) given the six-DOF helical model's out-of-plane data.

    The out-of-plane values are chosen here (not published): diametral inertias of thin discs J_d = J_p / 2
    (J_p = (I/r^2) r^2), axial bearings 1e8 N/m on every central member and pin, tilting stiffnesses 1e7 N m/rad
    (central members) and 5e6 N m/rad (planet pins), face width 30 mm, and both contact zones 12 mm long, from 5 mm before
    to 7 mm beyond the operating pitch point (sun: l_P = r_bs tan alpha; ring: l_P = -r_br tan alpha, the ring's
    roll running the other way): a zone centred on P would leave the planets' tilt about their radial axis
    decoupled from the mean mesh force, a coincidence real tooth counts do not have. Lin & Parker's mesh
    stiffness 5e8 N/m is the transverse one (k_t).
    """
    from gearmj.planetary.helical_lumped import HelicalPlanetary, MeshZone, OutOfPlane

    planar = lin_parker_1999(planets, carrier_speed)

    def out(member, tilt: float) -> OutOfPlane:
        return OutOfPlane(0.5 * member.rotational_mass * member.radius**2, 1e8, tilt)

    before, after, face = 5e-3, 7e-3, 0.03
    sun_pitch = planar.sun.radius * math.tan(planar.sun_pressure_angle)
    ring_pitch = -planar.ring.radius * math.tan(planar.ring_pressure_angle)
    return HelicalPlanetary(planar, out(planar.sun, 1e7), out(planar.ring, 1e7), out(planar.carrier, 1e7),
                            out(planar.planet, 5e6), base_helix_angle, hand,
                            MeshZone(sun_pitch - before, sun_pitch + after, face),
                            MeshZone(ring_pitch - after, ring_pitch + before, face))
