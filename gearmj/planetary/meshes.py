"""Per-mesh tables of a planetary set over one mesh cycle, in the form of :class:`gearmj.mesh.MeshCycle`.

Every sun-planet mesh has the same table (the sun-planet :class:`MeshCycle` of one planet) and every
ring-planet mesh likewise; mesh n runs it with its phase (:mod:`gearmj.planetary.phasing`). Both meshes of
a planet have the same base pitch and, in the carrier frame, the same mesh period.

* sun-planet: :func:`gearmj.mesh.mesh_cycle` of the sun-planet pair at T_s / N (PEM + LTCA with tip relief,
  or the ``rectangular`` / ``table`` methods), He's friction signed by sgn(X - L_XP), stiffness-
  proportional damping;
* ring-planet: the internal PEM + LTCA of :mod:`gearmj.planetary.ring_stiffness` (``pem``), or equal load
  sharing with ``stiffness.single_pair`` (``rectangular``); He's friction through the same
  :func:`gearmj.friction.signed_friction_coefficient` on the internal geometry (concave ring flank,
  same-sense rolling); the same damping law with the planet-ring effective mass.

A set running backwards (``operating.direction = -1``: driven at the carrier or the ring, the sun the output)
has the same loads on the same flanks, and every contact point runs its path of contact the other way: the
tables are those of the forward set with the sign of mu reversed (the sliding reverses with the speeds; He 2.10's
sgn(X - L_XP) is the forward sliding direction), and the system runs them at a negative roll speed.

Table rows (``gearmj.mesh.TABLE_NAMES``): PINION_ARM is X (sun, resp. planet), GEAR_ARM the other
member's arm L_XY - X (on the planet; on the ring the signed -(X + L_T) of ISO 21771).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.friction import signed_friction_coefficient
from gearmj.mesh import MeshCycle, make_cycle, mesh_cycle, mesh_damping
from gearmj.mesh.spur import MU
from gearmj.model.schema import GearPair
from gearmj.planetary.geometry import PlanetaryGeometry, planetary_geometry
from gearmj.planetary.model import PlanetarySet, ring_pair, sun_pair
from gearmj.planetary.ring_stiffness import ring_mesh_stiffness
from gearmj.stiffness.rectangular import rectangular_stiffness
from gearmj.stiffness.result import MeshStiffness

RING_METHODS = ("pem", "rectangular")


@dataclass(frozen=True)
class PlanetaryMeshes:
    """The sun-planet and ring-planet mesh cycles of one planet and the geometry they come from."""

    geometry: PlanetaryGeometry
    sun: MeshCycle
    ring: MeshCycle


def ring_effective_mass(pset: PlanetarySet, geom: PlanetaryGeometry) -> float:
    """m_e = J_p J_r / (J_p r_br^2 + J_r r_bp^2) of the planet-ring mesh (He 2.8 form), kg."""
    jp, jr = pset.planet.polar_inertia, pset.ring.polar_inertia
    rp, rr = geom.ring_mesh.pinion.base_radius, geom.ring_mesh.gear.base_radius
    return jp * jr / (jp * rr**2 + jr * rp**2)


def check_method(pset: PlanetarySet) -> None:
    """``stiffness.method`` must serve both meshes: ``pem`` or ``rectangular`` (no ring table reader yet)."""
    if pset.stiffness.method not in RING_METHODS:
        raise ModelError(f"stiffness.method = {pset.stiffness.method!r} is not available for a planetary set "
                         f"(the ring-planet mesh); allowed: {', '.join(RING_METHODS)}.")
    if pset.stiffness.method == "rectangular" and pset.stiffness.single_pair is None:
        raise ModelError("stiffness.single_pair must be given for method = rectangular on a planetary set "
                         "(ISO 6336's c' is not defined here for the internal mesh).")


def ring_stiffness(pset: PlanetarySet, geom: PlanetaryGeometry, view: GearPair) -> MeshStiffness:
    """Static analysis of the ring-planet mesh ``view`` by ``stiffness.method`` (checked by :func:`check_method`)."""
    ring_geom = geom.ring_mesh
    if pset.stiffness.method == "pem":
        return ring_mesh_stiffness(view, ring_geom)
    return rectangular_stiffness(ring_geom, pset.stiffness.single_pair, view.operating.torque,
                                 pset.stiffness.positions)


def static_analyses(pset: PlanetarySet, geom: PlanetaryGeometry) -> tuple[MeshStiffness, MeshStiffness]:
    """The static analyses (sun-planet, ring-planet) of ``pset`` at its torque: what a speed or friction sweep can
    share (:func:`planetary_meshes` ``static``)."""
    from gearmj.stiffness import mesh_stiffness

    check_method(pset)
    sun = mesh_stiffness(sun_pair(pset, geom.center_distance), geom.sun_mesh)
    return sun, ring_stiffness(pset, geom, ring_view(pset, geom))


def ring_view(pset: PlanetarySet, geom: PlanetaryGeometry) -> GearPair:
    """The ring-planet mesh of ``pset`` as a pair (:func:`gearmj.planetary.model.ring_pair`) at its centre distance."""
    return ring_pair(pset, geom.center_distance, geom.sun_mesh.pinion.base_radius, geom.ring_mesh.pinion.base_radius)


def planetary_meshes(pset: PlanetarySet, geom: PlanetaryGeometry | None = None,
                     static: tuple[MeshStiffness, MeshStiffness] | None = None) -> PlanetaryMeshes:
    """The sun-planet and ring-planet mesh cycles of ``pset`` (module doc); ``static`` skips the static analyses
    (:func:`static_analyses`)."""
    check_method(pset)
    geom = planetary_geometry(pset) if geom is None else geom
    sun = mesh_cycle(sun_pair(pset, geom.center_distance), geom.sun_mesh, None if static is None else static[0])
    ring_geom = geom.ring_mesh
    view = ring_view(pset, geom)
    static = ring_stiffness(pset, geom, view) if static is None else static[1]
    positions = ring_geom.pair_positions(static.roll)
    mu = signed_friction_coefficient(view, ring_geom, positions, static.pair_load)
    k = np.asarray(static.pair_stiffness, dtype=float)
    c = mesh_damping(k, pset.damping.mesh_ratio, ring_effective_mass(pset, geom))
    ring = make_cycle(ring_geom, k, c, mu, np.zeros_like(k), static.pair_load, static.ste, static.torque)
    if pset.operating.direction < 0:
        sun, ring = _backwards(sun), _backwards(ring)
    return PlanetaryMeshes(geom, sun, ring)


def _backwards(cycle: MeshCycle) -> MeshCycle:
    """``cycle`` for the set running backwards (module doc): mu with its sign reversed."""
    tables = cycle.tables.copy()
    tables[MU] = -tables[MU]
    return dataclasses.replace(cycle, tables=np.ascontiguousarray(tables))
