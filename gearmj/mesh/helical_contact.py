"""Unilateral contact in the 12-DOF helical law: each contact-line slice carries load only while pressed (issue 12).

The linear law (:mod:`gearmj.mesh.helical`) sums the slices of every contact line into one 12 x 12 stiffness
matrix per mesh position. For a contact law the slices are kept apart. Slice s of line i at table node j (a Gauss
point of :func:`gearmj.mesh.helical.line_quadrature`, :data:`SLICE_POINTS` per part of a line, so that the point
where a slice lifts is resolved across the face width) has

* the normal compression Delta_s = h_s . q - eps_n,s (He 6.4 with the unloaded error of He 2.9 along the normal,
  eps_n = eps cos beta_b, :func:`gearmj.mesh.helical.error_loads`), h_s the compression row of
  :func:`gearmj.mesh.helical.mesh_rows`;
* the linear load L_s = k_s Delta_s + c_s (h_s . q' - eps_n,s' ds/dt), k_s = k dl_s (the stiffness density of
  :func:`gearmj.mesh.helical.stiffness_density` times the slice length), c_s = (c_i / k_i) k_s (the line's damping
  of :func:`gearmj.mesh.helical.line_damping_scale`);
* the unilateral rule of the spur law (:func:`gearmj.mesh.contact.in_contact`): N_s = L_s while Delta_s > 0 and
  L_s > 0, else 0;
* the load N_s w_s on the 12 coordinates, w_s the load row of :func:`gearmj.mesh.helical.mesh_rows` per unit
  normal load, which carries the slice's Coulomb friction mu sgn(x - x_P) N_s (He 6.7): friction follows the
  slice's normal load.

Between table nodes the node loads are blended linearly, as the linear law blends its node matrices; unlike the
spur law the rule is applied at each node to its own slices (a slice's Gauss point moves along its line as the line
enters and leaves the face, so there is no slice to interpolate across nodes). With every slice in contact this is
the linear law with its error loads, to round-off (the Gauss rule is exact for the quadratic integrands either way).
Contact changes are not event-located (the law is evaluated at every RK4 stage); runs say so.
"""

from __future__ import annotations

import math

import numpy as np

from gearmj import budget
from gearmj.jit import njit
from gearmj.mesh.contact import in_contact
from gearmj.mesh.helical import (HelicalMeshTables, line_damping_scale, line_quadrature, mesh_rows,
                                 stiffness_density)
from gearmj.mesh.spur import periodic_cell
from gearmj.geometry.helical import helical_geometry
from gearmj.model.schema import GearPair

#: Gauss-Legendre points per part of a contact line (each side of the pitch line) for the contact law
SLICE_POINTS = 8
_nodes, _weights = np.polynomial.legendre.leggauss(SLICE_POINTS)
#: the rule on [0, 1] (keyword arguments of :func:`gearmj.mesh.helical.line_quadrature`)
SLICE_RULE = {"nodes": 0.5 * (_nodes + 1.0), "weights": 0.5 * _weights}
#: columns of a slice row (one mesh cycle): stiffness k_s (N/m), damping c_s (N s/m), length (m), h (12), w (12)
STIFFNESS, DAMPING, LENGTH, ROW_H, ROW_W = 0, 1, 2, 3, 15
SLICE_ROW = 27
#: columns of a slice's unloaded error (over the error period): eps_n (m), d eps_n / ds (-)
ERROR, ERROR_SLOPE = 0, 1


def slice_tables(model: GearPair, tables: HelicalMeshTables, error: np.ndarray | None = None,
                 error_slope: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(geometry (P, S, SLICE_ROW), errors (N, S, 2)) of the slices (module docstring): the rows at the P table nodes
    of ``tables`` over one mesh cycle (the slice geometry repeats every cycle) and eps_n, eps_n' over the N nodes of
    the error period, S = lines x 4 :data:`SLICE_POINTS`; ``error``, ``error_slope`` the transverse unloaded error
    eps (m) and d eps / ds at the points of the :data:`SLICE_RULE` quadrature at the in-cycle rolls of the error
    period's nodes (lines, N, points), default none (N = P)."""
    helical = helical_geometry(model)
    positions = tables.stiffness.shape[0]
    nodes = positions if error is None else error.shape[1]
    slices = helical.pairs * 4 * SLICE_POINTS
    budget.require(f"the slice tables of the 12-DOF helical contact law ({nodes} nodes: the stiffness positions "
                   "times the error period in mesh cycles)",
                   budget.Cost(8.0 * slices * (4.0 * positions * SLICE_ROW + 8.0 * nodes)),
                   "use fewer stiffness.positions, errors with a shorter period, or mesh.contact = \"linear\"")
    roll = np.arange(positions) * (helical.transverse.base_pitch / positions)
    quad = line_quadrature(helical, roll, **SLICE_RULE)
    h, w = mesh_rows(helical, quad, model.friction.mu)
    density = stiffness_density(helical, tables.mean_stiffness)
    scale = line_damping_scale(model, helical, quad, density, tables.mean_stiffness, tables.effective_mass)
    k = density * quad.weight
    rows = np.concatenate([np.stack([k, scale[..., None] * k, quad.weight], axis=-1), h, w], axis=-1)
    geometry = np.ascontiguousarray(np.transpose(rows, (1, 0, 2, 3)).reshape(positions, -1, SLICE_ROW))
    cos_b = math.cos(helical.base_helix_angle)
    shape = (helical.pairs, nodes, 2 * len(SLICE_RULE["nodes"]))
    eps = np.stack([cos_b * (np.zeros(shape) if values is None else np.broadcast_to(values, shape))
                    for values in (error, error_slope)], axis=-1)
    return geometry, np.ascontiguousarray(np.transpose(eps, (1, 0, 2, 3)).reshape(nodes, -1, 2))


@njit(cache=True, inline="always")
def _slice_load(slices, errors, j, s, q, q_rate, forced, roll_rate):
    """(compression, linear load) of slice s at error-period node j (geometry node j mod P)."""
    g = j % slices.shape[0]
    compression, rate = 0.0, 0.0
    for a in range(12):
        compression += slices[g, s, ROW_H + a] * q[a]
        rate += slices[g, s, ROW_H + a] * q_rate[a]
    compression -= forced * errors[j, s, ERROR]
    rate -= forced * errors[j, s, ERROR_SLOPE] * roll_rate
    return compression, slices[g, s, STIFFNESS] * compression + slices[g, s, DAMPING] * rate


@njit(cache=True)
def blended_slice_loads(slices: np.ndarray, errors: np.ndarray, phase: float, roll_rate: float, q: np.ndarray,
                        q_rate: np.ndarray, forced: float, out: np.ndarray) -> None:
    """Mesh loads (12,) of the unilateral law into ``out`` at ``phase`` (error periods; periodic) for the 12 mesh
    coordinates ``q``, ``q_rate``: sum over the slices in contact of N_s w_s at the two nodes around the phase,
    blended linearly (module docstring); ``slices``, ``errors`` of :func:`slice_tables`. ``forced`` scales the
    unloaded error (eps and its slope)."""
    j0, j1, w = periodic_cell(phase, errors.shape[0])
    for a in range(12):
        out[a] = 0.0
    for j, weight in ((j0, 1.0 - w), (j1, w)):
        for s in range(slices.shape[1]):
            if slices[j % slices.shape[0], s, STIFFNESS] == 0.0:
                continue
            compression, load = _slice_load(slices, errors, j, s, q, q_rate, forced, roll_rate)
            if not in_contact(compression, load):
                continue
            load *= weight
            for a in range(12):
                out[a] += load * slices[j % slices.shape[0], s, ROW_W + a]


@njit(cache=True)
def slice_record(slices: np.ndarray, errors: np.ndarray, phase: np.ndarray, roll_rate: float, q: np.ndarray,
                 q_rate: np.ndarray, forced: float) -> np.ndarray:
    """(4, samples) along a record (``phase`` (N,), ``q``, ``q_rate`` (N, 12)), blended between the nodes as the law:
    the line length on the path (m), the line length in contact (m), the mesh's normal load sum N_s (N) and the
    smallest linear line load L_s / dl_s of a slice on the path (N/m; negative where a slice has lifted)."""
    out = np.zeros((4, phase.shape[0]))
    for n in range(phase.shape[0]):
        j0, j1, w = periodic_cell(phase[n], errors.shape[0])
        lowest = math.inf
        for j, weight in ((j0, 1.0 - w), (j1, w)):
            for s in range(slices.shape[1]):
                g = j % slices.shape[0]
                if slices[g, s, STIFFNESS] == 0.0:
                    continue
                compression, load = _slice_load(slices, errors, j, s, q[n], q_rate[n], forced, roll_rate)
                out[0, n] += weight * slices[g, s, LENGTH]
                lowest = min(lowest, load / slices[g, s, LENGTH])
                if in_contact(compression, load):
                    out[1, n] += weight * slices[g, s, LENGTH]
                    out[2, n] += weight * load
        out[3, n] = lowest
    return out
