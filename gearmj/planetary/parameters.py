"""Lin & Parker parameters of a planetary set with real teeth (masses, I/r^2, radii, bearings, mean mesh stiffness).

The radii are the base radii of the sun and the ring and the planet-centre radius of the carrier (Lin & Parker's
u = r theta); the mesh stiffnesses are the cycle means of the time-varying tables; viscous damping is
2 zeta sqrt(k m) per support with zeta = ``damping.bearing_ratio``.
"""

from __future__ import annotations

import math

from gearmj.errors import ModelError
from gearmj.model.schema import Support
from gearmj.planetary.lumped import LumpedPlanetary, Member, PlanetMember
from gearmj.planetary.geometry import PlanetaryGeometry
from gearmj.planetary.meshes import PlanetaryMeshes
from gearmj.planetary.model import PlanetarySet, kinematics


def _bearing(support: Support, label: str, isotropic: bool = True) -> tuple[float, float]:
    if support.shaft_diameter is not None or support.shaft_stiffness is not None:
        raise ModelError(f"{label}.support: shaft compliance is not modelled for planetary members (phase A); "
                         "give the combined bearing_stiffness_x/_y.")
    if isotropic and support.bearing_stiffness_x != support.bearing_stiffness_y:
        raise ModelError(f"{label}.support: bearing_stiffness_x = {support.bearing_stiffness_x:.6g} and _y = "
                         f"{support.bearing_stiffness_y:.6g} N/m must be equal (an anisotropic housing bearing is "
                         "time-varying in the carrier frame; not supported).")
    return support.bearing_stiffness_x, support.bearing_stiffness_y


def _damping(stiffness: float, mass: float, ratio: float) -> float:
    """Viscous coefficient 2 zeta sqrt(k m) of a support (0 for a rigid or absent one), N s/m."""
    return 0.0 if math.isinf(stiffness) else 2 * ratio * math.sqrt(stiffness * mass)


def lumped_parameters(pset: PlanetarySet, cycles: PlanetaryMeshes | None = None,
                      geometry: PlanetaryGeometry | None = None) -> LumpedPlanetary:
    """Lin & Parker parameters of ``pset`` (bearing damping ratio ``damping.bearing_ratio``; mesh stiffness
    the cycle mean of the tables of ``cycles``, or 0 without them: then ``geometry`` gives the radii and angles)."""
    geom = cycles.geometry if cycles is not None else geometry
    zeta = pset.damping.bearing_ratio
    fixed = {"sun": 0.0, "ring": 0.0, "carrier": 0.0}
    radii = {"sun": geom.sun_mesh.pinion.base_radius, "ring": geom.ring_mesh.gear.base_radius,
             "carrier": geom.center_distance}
    fixed[pset.operating.fixed] = pset.operating.fixed_stiffness / radii[pset.operating.fixed] ** 2
    members = {}
    for name, body, torsion in (("sun", pset.sun, fixed["sun"]), ("ring", pset.ring, fixed["ring"]),
                                ("carrier", pset.carrier, fixed["carrier"])):
        k, _ = _bearing(body.support, name)
        rotational = body.polar_inertia / radii[name] ** 2
        members[name] = Member(body.mass, rotational, radii[name], k, torsion, _damping(k, body.mass, zeta),
                               _damping(torsion, rotational, zeta))
    k_r, k_t = _bearing(pset.planet.support, "planet", isotropic=False)
    r_bp = geom.sun_mesh.gear.base_radius
    m_p = pset.planet.mass
    planet = PlanetMember(m_p, pset.planet.polar_inertia / r_bp**2, r_bp, k_r, k_t, _damping(k_r, m_p, zeta),
                          _damping(k_t, m_p, zeta))
    return LumpedPlanetary(members["sun"], members["ring"], members["carrier"], planet, geom.planet_angles,
                           geom.sun_mesh.operating_pressure_angle, geom.ring_mesh.operating_pressure_angle,
                           *((float(cycles.sun.stiffness.sum(0).mean()), float(cycles.ring.stiffness.sum(0).mean()))
                             if cycles is not None else (0.0, 0.0)), kinematics(pset).carrier)
