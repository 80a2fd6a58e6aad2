"""A helical planetary set with real teeth: the hands, the transverse section and the six-DOF parameters.

A helical set is a :class:`gearmj.planetary.model.PlanetarySet` with a :class:`Helix`: the reference helix angle
beta and the hand of each member. ``module`` and ``pressure_angle`` are those of ``Helix.pitch_plane`` as for a
helical pair (``transverse`` by default, or ``normal``); the profile shifts are normal shifts x_n, the addenda
and dedenda factors of the normal module.

* Hands: the sun meshes externally with the planets and has the other hand; the ring meshes internally and has
  the planets' hand (the contact line of an internal mesh is common to two helicoids of the same hand). Anything
  else is refused (:func:`planet_hand`).
* Transverse section (:func:`transverse_set`): the spur set of module m_t = m_n / cos beta and pressure angle
  tan alpha_t = tan alpha_n / cos beta, its tip and root diameters those of the helical teeth (z m_t +- 2 m_n (h
  +- x_n)) and its shifts x_n cos beta (the same transverse tooth thickness m_t pi/2 + 2 x_n m_n tan alpha_n).
  The assembly and interference checks, the mesh phases of Parker & Lin (2004) and the internal PEM of the
  ring tooth are those of this section; all planets sit in the same axial position, so every transverse section
  has the same phases.
* Mesh stiffness (:func:`helical_parameters`): the mean transverse stiffness k_t of the sun-planet mesh is the
  helical pair's (:func:`gearmj.mesh.helical.mean_transverse_stiffness`: the slice method for ``pem``), that of
  the ring-planet mesh the cycle mean of the internal mesh's transverse PEM + LTCA (no slice method exists for an
  internal helical mesh; stated in docs/planetary.md). Each mesh then spreads k_t over its contact lines with the
  constant density k_t / (L_mean cos^2 beta_b) of :func:`gearmj.mesh.helical.stiffness_density`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from gearmj.errors import ModelError
from gearmj.geometry.helical import HelicalGeometry, helical_geometry
from gearmj.mesh.helical import diametral_inertia, mean_transverse_stiffness
from gearmj.model.schema import GearPair, PairGeometryInput, Support
from gearmj.planetary.geometry import PlanetaryGeometry, planetary_geometry
from gearmj.planetary.helical_lumped import HelicalPlanetary, MeshZone, OutOfPlane
from gearmj.planetary.meshes import PlanetaryMeshes, planetary_meshes
from gearmj.planetary.model import Helix, PlanetarySet, kinematics, sun_pair
from gearmj.planetary.parameters import lumped_parameters

HANDS = {"right": 1, "left": -1}
#: largest reference helix angle accepted, rad
MAX_HELIX = math.radians(45.0)


def planet_hand(helix: Helix, prefix: str = "helix") -> int:
    """The planets' hand h (+1 right, -1 left) after the checks of the module doc (one ModelError sentence each)."""
    if not 0.0 < helix.angle <= MAX_HELIX:
        raise ModelError(f"{prefix}.helix_angle = {math.degrees(helix.angle):.6g} deg is outside (0, 45] deg "
                         "(use 0 without a helix section for a spur set).")
    for member in ("sun", "planet", "ring"):
        if getattr(helix, member) not in HANDS:
            raise ModelError(f"{prefix}.{member}_hand = {getattr(helix, member)!r}; allowed: right, left.")
    if helix.pitch_plane not in ("transverse", "normal"):
        raise ModelError(f"{prefix}.pitch_plane = {helix.pitch_plane!r}; allowed: transverse, normal.")
    if helix.sun == helix.planet:
        raise ModelError(f"{prefix}: sun_hand = {helix.sun!r} and planet_hand = {helix.planet!r}; the sun meshes "
                         "externally with the planets and needs the other hand (a left-hand sun with right-hand "
                         "planets, or the reverse).")
    if helix.ring != helix.planet:
        raise ModelError(f"{prefix}: ring_hand = {helix.ring!r} and planet_hand = {helix.planet!r}; an internal mesh "
                         "needs the ring of the planets' hand.")
    return HANDS[helix.planet]


def transverse_module(pset: PlanetarySet, helix: Helix) -> tuple[float, float]:
    """(m_t, alpha_t) of the transverse section."""
    if helix.pitch_plane == "transverse":
        return pset.module, pset.pressure_angle
    return (pset.module / math.cos(helix.angle),
            math.atan(math.tan(pset.pressure_angle) / math.cos(helix.angle)))


def transverse_set(pset: PlanetarySet, helix: Helix) -> PlanetarySet:
    """The spur set of the transverse section of ``pset`` (module doc)."""
    m_t, alpha_t = transverse_module(pset, helix)
    cos_b = math.cos(helix.angle)
    m_n = m_t * cos_b

    def external(gear):
        tip = gear.outside_diameter or gear.teeth * m_t + 2 * m_n * (gear.addendum_factor + gear.profile_shift)
        root = gear.root_diameter or gear.teeth * m_t - 2 * m_n * (gear.dedendum_factor - gear.profile_shift)
        return dataclasses.replace(gear, outside_diameter=tip, root_diameter=root,
                                   profile_shift=gear.profile_shift * cos_b)

    ring = pset.ring
    tip = ring.tip_diameter or ring.teeth * m_t - 2 * m_n * (ring.addendum_factor - ring.profile_shift)
    root = ring.root_diameter or ring.teeth * m_t + 2 * m_n * (ring.dedendum_factor + ring.profile_shift)
    ring = dataclasses.replace(ring, tip_diameter=tip, root_diameter=root, profile_shift=ring.profile_shift * cos_b)
    return dataclasses.replace(pset, sun=external(pset.sun), planet=external(pset.planet), ring=ring,
                               module=m_t, pressure_angle=alpha_t)


def helical_sun_pair(pset: PlanetarySet, helix: Helix, center_distance: float | None) -> GearPair:
    """The sun-planet mesh as a helical :class:`GearPair` (the set's module plane and helix angle) at its operating
    point (``center_distance`` None: the standard one)."""
    pair = sun_pair(pset, center_distance)
    return dataclasses.replace(pair, pair=PairGeometryInput(module=pset.module, pressure_angle=pset.pressure_angle,
                                                            center_distance=center_distance, helix_angle=helix.angle,
                                                            pitch_plane=helix.pitch_plane))


@dataclass(frozen=True)
class HelicalSet:
    """What the six-DOF model of a helical set is built from: parameters, transverse geometry and tables, the
    helical geometry of both meshes (sun: the helical pair's; ring: the internal transverse section)."""

    params: HelicalPlanetary
    transverse: PlanetarySet
    geometry: PlanetaryGeometry
    cycles: PlanetaryMeshes
    sun_mesh: HelicalGeometry
    ring_mesh: HelicalGeometry
    sun_pair: GearPair


def _out_of_plane(support: Support, inertia: float, mass: float, zeta: float, label: str,
                  finite: bool = False) -> OutOfPlane:
    axial, tilt = support.bearing_stiffness_z, support.tilt_stiffness
    if finite and (math.isinf(axial) or math.isinf(tilt)):
        raise ModelError(f"{label}.support: bearing_stiffness_z = {axial:.6g} N/m and tilt_stiffness = {tilt:.6g} "
                         "N m/rad must be finite for a helical set's planet pins (a rigid pin ties the planet to "
                         "the carrier).")

    def damping(k: float, m: float) -> float:
        return 0.0 if math.isinf(k) else 2 * zeta * math.sqrt(k * m)

    return OutOfPlane(inertia, axial, tilt, damping(axial, mass), damping(tilt, inertia))


def out_of_plane_parameters(pset: PlanetarySet) -> dict[str, OutOfPlane]:
    """The axial and tilting parameters of the sun, ring, carrier and planets (their pins): diametral inertias
    (:func:`gearmj.mesh.helical.diametral_inertia`; the ring a thin ring J/2 + m b^2/12, the carrier a plate J/2),
    the supports' ``bearing_stiffness_z`` and ``tilt_stiffness`` with 2 zeta sqrt(k m) damping."""
    zeta = pset.damping.bearing_ratio
    ring, carrier = pset.ring, pset.carrier
    ring_tilt = ring.polar_inertia / 2 + ring.mass * ring.face_width**2 / 12
    return {"sun": _out_of_plane(pset.sun.support, diametral_inertia(pset.sun), pset.sun.mass, zeta, "sun"),
            "ring": _out_of_plane(ring.support, ring_tilt, ring.mass, zeta, "ring"),
            "carrier": _out_of_plane(carrier.support, carrier.polar_inertia / 2, carrier.mass, zeta, "carrier"),
            "planet": _out_of_plane(pset.planet.support, diametral_inertia(pset.planet), pset.planet.mass, zeta,
                                    "planet", finite=True)}


def sun_mesh_stiffness(pset: PlanetarySet, helix: Helix | None = None) -> float:
    """The mean transverse stiffness (N/m) of the sun-planet mesh by the helical pair's slice method
    (:func:`gearmj.mesh.helical.mean_transverse_stiffness`), with ``helix`` (default ``pset.helix``)."""
    helix = helix or pset.helix
    pair = helical_sun_pair(pset, helix, planetary_geometry(transverse_set(pset, helix)).center_distance)
    return mean_transverse_stiffness(pair, helical_geometry(pair))


def helical_parameters(pset: PlanetarySet, helix: Helix | None = None, sun_stiffness: float | None = None
                       ) -> HelicalSet:
    """The six-DOF model of ``pset`` with ``helix`` (default ``pset.helix``; module doc); ``sun_stiffness`` the sun
    mesh's :func:`sun_mesh_stiffness` when already known (shared over a sweep of speed or mu)."""
    helix = helix or pset.helix
    if helix is None:
        raise ModelError("the set has no helix (helix_angle = 0): use gearmj.planetary.system for a spur set.")
    hand = planet_hand(helix)
    out = out_of_plane_parameters(pset)
    tset = transverse_set(pset, helix)
    geom = planetary_geometry(tset)
    cycles = planetary_meshes(tset, geom)
    pair = helical_sun_pair(pset, helix, geom.center_distance)
    sun_helical = helical_geometry(pair)
    beta, beta_b = sun_helical.helix_angle, sun_helical.base_helix_angle
    ring_helical = HelicalGeometry(geom.ring_mesh, beta, beta_b, min(pset.planet.face_width, pset.ring.face_width))
    if sun_stiffness is None:
        sun_stiffness = mean_transverse_stiffness(pair, sun_helical)
    planar = dataclasses.replace(lumped_parameters(tset, cycles), sun_mesh_stiffness=sun_stiffness)
    sun_geom, ring_geom = geom.sun_mesh, geom.ring_mesh
    ring_tangent = ring_geom.L_T
    speeds = kinematics(tset)
    spins = (speeds.sun, speeds.ring, speeds.carrier,
             speeds.carrier + speeds.relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)["planet"])
    params = HelicalPlanetary(planar, out["sun"], out["ring"], out["carrier"], out["planet"], beta_b, hand,
                              MeshZone(sun_geom.L_XA, sun_geom.L_XD, sun_helical.face_width),
                              MeshZone(-(ring_geom.L_XD + ring_tangent), -(ring_geom.L_XA + ring_tangent),
                                       ring_helical.face_width), spins)
    return HelicalSet(params, tset, geom, cycles, sun_helical, ring_helical, pair)


def helix_summary(pset: PlanetarySet, geom: PlanetaryGeometry) -> dict:
    """The helix of a set for ``gearmj info``: angles, hands, the transverse module, both meshes' face and total
    contact ratios, the static axial force of each mesh W tan(beta_b) (W = T_s / (N r_bs), the transverse load) and
    the sun's thrust N W tan(beta_b) (geometry only, SI and degrees)."""
    helix = pset.helix
    planet_hand(helix)
    pair = helical_sun_pair(pset, helix, geom.center_distance)
    sun = helical_geometry(pair)
    ring = HelicalGeometry(geom.ring_mesh, sun.helix_angle, sun.base_helix_angle,
                           min(pset.planet.face_width, pset.ring.face_width))
    load = pset.operating.sun_torque / (pset.planets * geom.sun_mesh.pinion.base_radius)
    axial = load * math.tan(sun.base_helix_angle)
    return {"helix_angle_deg": math.degrees(helix.angle), "base_helix_angle_deg": math.degrees(sun.base_helix_angle),
            "pitch_plane": helix.pitch_plane, "hands": {"sun": helix.sun, "planet": helix.planet, "ring": helix.ring},
            "transverse_module_m": transverse_module(pset, helix)[0],
            "face_contact_ratio": {"sun": sun.face_contact_ratio, "ring": ring.face_contact_ratio},
            "total_contact_ratio": {"sun": sun.total_contact_ratio, "ring": ring.total_contact_ratio},
            "axial_mesh_force_n": axial, "sun_thrust_n": pset.planets * axial}
