"""A helical planetary set as a :class:`gearmj.lumped.system.PeriodicSystem` (six DOF per member).

Every sun-planet and ring-planet mesh spreads its stiffness over its contact lines, as the 12-DOF helical pair
does (:mod:`gearmj.mesh.helical`, He 6.8-6.22): at the sample t_j = j T / P of the carrier-frame mesh period, mesh
m of planet n is at the helical cycle roll

    s = mod((d j / P - gamma_mn) lambda + W tan(beta_b) / 2, lambda)

(gamma the Parker & Lin lag of the transverse section, :func:`gearmj.planetary.phasing.mesh_lags`, d = -1 for a
set running backwards; the offset W tan(beta_b) / 2 turns the helical cycle, which starts when a line enters at
the face edge, into the transverse cycle of the mid-plane, which starts when a pair enters at A there).
:func:`gearmj.mesh.helical.line_quadrature` gives the Gauss points of every contact line (exact for these
quadratic integrands); a point at the geometry's (x, z_g) is the set's contact point l = x (sun mesh), l = -(x +
L_T) (ring mesh), z = -h z_g (h the planets' hand: the lines run across the face as the hands make them,
:mod:`gearmj.planetary.helical_lumped`). The mesh adds

    K_m(t_j) = k sum_points w (h - mu_s f) h^T,     C_m(t_j) = (2 zeta_m / omega_m) K_m(t_j),

k the stiffness density per contact-line length, w the line length a point stands for, h and f the compression and
friction rows, mu_s = d mu sgn(x - L_XP) (Coulomb friction reversing at the pitch line, He 6.6; reversed running
backwards). The sun torque, the frame terms and the reduction are those of the planar system
(:mod:`gearmj.planetary.system`).

Outputs (constant rows): every coordinate (``_m`` translations and u, ``_rad`` tilts), the bearing force of each
central member ``<member>_fx_n`` / ``_fy_n`` / ``_fz_n`` and tilting moments ``_mx_nm`` / ``_my_nm`` (on the member),
the axial force and tilting moments of each planet pin ``planet<n>_pin_fz_n``, ``_mr_nm``, ``_mt_nm`` (on the
planet), and each mesh's compression at its zone centre ``sun_planet<n>_m``, ``ring_planet<n>_m``.
Each mesh's total normal load along a trajectory is an output of the train system
(:func:`gearmj.system.helical_planetary.normal_load_outputs`, from the load rows of :func:`mesh_tables`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.geometry.helical import HelicalGeometry
from gearmj.lumped.system import PeriodicSystem
from gearmj.mesh.helical import line_quadrature, stiffness_density
from gearmj.mesh.spur import effective_mass, proportional_damping_factor
from gearmj.planetary.helical_lumped import (HelicalPlanetary, affine_rows, central_index, coordinate_names,
                                             out_of_plane_rows, time_invariant_parts, zone)
from gearmj.planetary.helical_modes import helical_reduction
from gearmj.planetary.helical_set import HelicalSet, Helix, helical_parameters
from gearmj.planetary.lumped import CENTRAL
from gearmj.planetary.meshes import ring_effective_mass
from gearmj.planetary.model import PlanetarySet, kinematics
from gearmj.planetary.phasing import mesh_lags
from gearmj.planetary.reduction import Reduction


@dataclass(frozen=True)
class HelicalMesh:
    """One mesh of one planet over the system period: stiffness and damping (P, n_full, n_full) and the load rows
    (P, n_full) whose product with the coordinates is the mesh's total normal load (N; the train system's
    ``_normal_n`` outputs are these rows)."""

    name: str
    stiffness: np.ndarray
    damping: np.ndarray
    load_rows: np.ndarray


@dataclass(frozen=True)
class HelicalPlanetaryLTV:
    """The periodic system of a helical set and what it was assembled from."""

    system: PeriodicSystem
    helical: HelicalSet
    reduction: Reduction
    meshes: tuple[HelicalMesh, ...]

    @property
    def params(self) -> HelicalPlanetary:
        return self.helical.params

    def full_state(self, q: np.ndarray) -> np.ndarray:
        """Physical coordinates (..., 6 (N + 3)) of reduced states q (..., n) (:meth:`Reduction.full_state`)."""
        return self.reduction.full_state(q)


def check_set(pset: PlanetarySet) -> None:
    """Options of a planetary set that the six-DOF helical model does not take (one ModelError sentence each)."""
    if pset.friction.model != "coulomb":
        raise ModelError(f"friction.model = {pset.friction.model!r} is not available for a helical planetary set; "
                         "allowed: coulomb (constant mu, as the 12-DOF helical pair).")
    if pset.damping.mesh_law != "proportional":
        raise ModelError(f"damping.mesh_law = {pset.damping.mesh_law!r} is not available for a helical planetary "
                         "set; allowed: proportional.")


def mesh_tables(params: HelicalPlanetary, n: int, central: str, helical: HelicalGeometry, lag: float,
                samples: int, density: float, mu: float, direction: int = 1
                ) -> tuple[np.ndarray, np.ndarray]:
    """(K_m (P, n_full, n_full), load rows (P, n_full)) of planet n's mesh with ``central`` (module doc)."""
    pitch = helical.transverse.base_pitch
    roll = np.mod((direction * np.arange(samples) / samples - lag) * pitch + 0.5 * helical.axial_pitch_offset, pitch)
    quad = line_quadrature(helical, roll)
    x = np.moveaxis(quad.x, 1, 0).reshape(samples, -1)
    z = -params.hand * np.moveaxis(quad.z, 1, 0).reshape(samples, -1)
    weight = density * np.moveaxis(quad.weight, 1, 0).reshape(samples, -1)
    sign = direction * np.moveaxis(quad.sliding_sign, 1, 0).reshape(samples, -1)
    ell = x if central == "sun" else -(x + helical.transverse.L_T)
    rows = affine_rows(params, n, central)
    h = rows.compression(ell, z)
    load = h - mu * sign[..., None] * rows.friction(ell, z)
    weighted = np.swapaxes(weight[..., None] * load, 1, 2)   # (P, a, q): a batched product, not an einsum (8x)
    return weighted @ h, np.einsum("jq,jqa->ja", weight, h)


def output_rows(params: HelicalPlanetary, reduced: Reduction) -> dict:
    """Constant output rows (module doc) on the reduced coordinates, without those moving with the rigid rotation."""
    size, eye = params.size, np.eye(params.size)
    full: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for i, name in enumerate(coordinate_names(params.planets)):
        unit = "rad" if name.rsplit("_", 1)[1] in ("tx", "ty", "tr", "tt") else "m"
        full[f"{name}_{unit}"] = (eye[i], np.zeros(size))
    planar = params.planar
    for member in CENTRAL:
        i, body, out = central_index(member), getattr(planar, member), getattr(params, member)
        for axis, offset, k, c in (("fx_n", 0, body.bearing_stiffness, body.bearing_damping),
                                   ("fy_n", 1, body.bearing_stiffness, body.bearing_damping),
                                   ("fz_n", 2, out.axial_stiffness, out.axial_damping),
                                   ("mx_nm", 3, out.tilt_stiffness, out.tilt_damping),
                                   ("my_nm", 4, out.tilt_stiffness, out.tilt_damping)):
            if not math.isinf(k):
                full[f"{member}_{axis}"] = (-k * eye[i + offset], -c * eye[i + offset])
    pins = out_of_plane_rows(params)[9:]
    for n in range(params.planets):
        for j, label in enumerate(("pin_fz_n", "pin_mr_nm", "pin_mt_nm")):
            row, k, c = pins[3 * n + j]
            full[f"planet{n + 1}_{label}"] = (-k * row, -c * row)
        for central in ("sun", "ring"):
            rows, area = affine_rows(params, n, central), zone(params, central)
            full[f"{central}_planet{n + 1}_m"] = (rows.h0 + area.centre * rows.hl, np.zeros(size))
    outputs = {}
    for name, (a, b) in full.items():
        row_a, row_b = reduced.output_row(a), reduced.output_row(b)
        if row_a is not None and row_b is not None:
            outputs[name] = (row_a, row_b)
    return outputs


def helical_planetary_system(pset: PlanetarySet, helix: Helix | None = None, samples: int | None = None,
                             helical: HelicalSet | None = None) -> HelicalPlanetaryLTV:
    """The LTV system of the helical set ``pset`` (``helix`` default: ``pset.helix``) over one carrier-frame mesh
    period (``samples`` default: the table size ``stiffness.positions``)."""
    check_set(pset)
    helical = helical_parameters(pset, helix or pset.helix) if helical is None else helical
    params, geom = helical.params, helical.geometry
    samples = samples or pset.stiffness.positions
    direction = pset.operating.direction
    planar = params.planar
    sun_lags, ring_lags = mesh_lags(geom)
    ratio = pset.damping.mesh_ratio
    per_mesh = {"sun": (helical.sun_mesh, planar.sun_mesh_stiffness, effective_mass(helical.sun_pair, geom.sun_mesh)),
                "ring": (helical.ring_mesh, planar.ring_mesh_stiffness, ring_effective_mass(helical.transverse, geom))}
    meshes = []
    k_mesh = np.zeros((samples, params.size, params.size))
    c_mesh = np.zeros_like(k_mesh)
    for n in range(params.planets):
        for central, lag in (("sun", sun_lags[n]), ("ring", ring_lags[n])):
            mesh_geom, k_t, m_e = per_mesh[central]
            K, load = mesh_tables(params, n, central, mesh_geom, lag, samples, stiffness_density(mesh_geom, k_t),
                                  pset.friction.mu, direction)
            C = proportional_damping_factor(k_t, ratio, m_e) * K
            meshes.append(HelicalMesh(f"{central}_planet{n + 1}", K, C, load))
            k_mesh += K
            c_mesh += C
    mass, damping, stiffness, force = time_invariant_parts(params)
    force = force.copy()
    if pset.operating.fixed == "sun":
        force[central_index("carrier") + 5] -= (pset.operating.sun_torque * (1 + planar.ring.radius / planar.sun.radius)
                                                / planar.carrier.radius)
    else:
        force[central_index("sun") + 5] += pset.operating.sun_torque / planar.sun.radius
    keep = "carrier_u" if pset.operating.fixed == "ring" else "ring_u"
    reduced = helical_reduction(params, keep)
    rel = kinematics(helical.transverse).relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    period = geom.sun_mesh.base_pitch / (planar.sun.radius * abs(rel["sun"]))
    system = PeriodicSystem(reduced.reduce(mass), reduced.reduce(damping + c_mesh), reduced.reduce(stiffness + k_mesh),
                            np.tile(reduced.projection @ reduced.balanced(force), (samples, 1)), period, reduced.names,
                            output_rows(params, reduced))
    return HelicalPlanetaryLTV(system, helical, reduced, tuple(meshes))

