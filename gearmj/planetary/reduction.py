"""Rigid supports and the free rotation of a planetary set, removed from the Lin & Parker coordinates.

Two reductions turn the 3 (N + 3) physical coordinates q into the independent coordinates p:

* a central-member coordinate whose bearing is rigid (``inf``) is held at zero and dropped;
* the set's rigid-body rotation r (the mechanism turning with the held member at rest: every mesh and
  bearing undeformed, K(t) r = C(t) r = 0 at all times, also with friction and Coriolis terms) is
  eliminated as He 4.2 eliminates a pair's free rotation: q = E p + r a with E the identity without the
  column of one rotation coordinate d (preferably the output member's), so p_k = q_k - (r_k / r_d) q_d
  are the coordinates relative to the rigid rotation that keeps coordinate d at rest, and the equations
  are projected with L = E^T (I - M r r^T / (r^T M r)), which removes the rigid-body acceleration
  (L M r = 0): L M E p'' + L C E p' + L K E p = L F. The output member carries the load torque that
  makes r . F = 0 (the ideal reaction at the kinematic ratio, as He's pair model has the mean braking
  torque T_g = T_p r_bg / r_bp); L then removes only what friction adds.

r is the null vector of the bearing and mesh stiffness (the springs). With the carrier turning, the
centripetal term -Omega_c^2 K_Omega of Lin & Parker does not vanish on r (the planets' rigid tangential
motion along the tangent rather than the pitch circle): that is an artefact of linearising the circle,
balanced at second order by the centripetal preload of the planet bearings, and the elimination drops it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from gearmj.errors import ModelError
from gearmj.planetary.lumped import CENTRAL, LumpedPlanetary, central_index, coordinate_names

#: relative size below which a singular value of the averaged stiffness counts as zero
NULL_TOLERANCE = 1e-9


def rigid_coordinates(params: LumpedPlanetary) -> list[int]:
    """Indices of central-member coordinates held by rigid (``inf``) bearings."""
    held = []
    for name in CENTRAL:
        member, i = getattr(params, name), central_index(name)
        if math.isinf(member.bearing_stiffness):
            held += [i, i + 1]
        if math.isinf(member.torsional_stiffness):
            held.append(i + 2)
    if math.isinf(params.planet.radial_stiffness) or math.isinf(params.planet.tangential_stiffness):
        raise ModelError("planet.support: the planet bearing stiffness must be finite (a rigid pin would tie "
                         "the planet's translation to the carrier; not supported).")
    return held


def free_basis(params: LumpedPlanetary) -> np.ndarray:
    """(n_full, n_free) selection of the coordinates that are not held by rigid bearings."""
    held = set(rigid_coordinates(params))
    keep = [i for i in range(params.size) if i not in held]
    return np.eye(params.size)[:, keep]


@dataclass(frozen=True)
class Reduction:
    """q = expansion @ p + rigid_mode * a (module doc); ``projection`` is L (n, n_full) for the equations."""

    expansion: np.ndarray          # (n_full, n)
    projection: np.ndarray         # (n, n_full)
    rigid_mode: np.ndarray | None  # (n_full,) or None when every rotation is held
    names: tuple[str, ...]
    output_index: int | None = None  # full index of the eliminated rotation d (r_d = 1)

    def full_state(self, q: np.ndarray) -> np.ndarray:
        """Physical coordinates (..., n_full) of reduced states q (..., n), the rigid rotation left out."""
        return q @ self.expansion.T

    def balanced(self, force: np.ndarray) -> np.ndarray:
        """``force`` plus the output member's load on coordinate d that makes r . F = 0 (no mean rigid
        acceleration: the ideal, frictionless reaction torque of the output)."""
        if self.rigid_mode is None:
            return force
        result = np.array(force, dtype=float)
        result[self.output_index] -= self.rigid_mode @ force
        return result

    def reduce(self, matrix: np.ndarray) -> np.ndarray:
        """L A E for (..., n_full, n_full) arrays."""
        return self.projection @ matrix @ self.expansion

    def output_row(self, row: np.ndarray) -> np.ndarray | None:
        """The row a^T E of an output y = a . q, or None when y moves with the rigid rotation."""
        if self.rigid_mode is not None and abs(row @ self.rigid_mode) > 1e-9 * np.abs(row).max():
            return None
        return row @ self.expansion


def reduction(params: LumpedPlanetary, mass: np.ndarray, stiffness: np.ndarray, keep_last: str = "carrier_u"
              ) -> Reduction:
    """Reduction for the mass and the springs' averaged stiffness K_b + K_m (full coordinates, module doc).

    ``keep_last`` names the preferred rotation coordinate d to eliminate (the output member's).
    """
    return spring_reduction(coordinate_names(params.planets), free_basis(params), mass, stiffness, keep_last)


def spring_reduction(names: tuple[str, ...], basis: np.ndarray, mass: np.ndarray, stiffness: np.ndarray,
                     keep_last: str = "carrier_u") -> Reduction:
    """:func:`reduction` for any coordinates ``names`` with the free selection ``basis`` (the planar and the
    six-DOF helical models, :mod:`gearmj.planetary.helical_lumped`); rotations are the names ending in ``_u``."""
    k_free = basis.T @ stiffness @ basis
    null = scipy.linalg.null_space(k_free, rcond=NULL_TOLERANCE)
    free_names = [names[i] for i in np.flatnonzero(basis.any(axis=1))]
    if null.shape[1] == 0:
        return Reduction(basis, basis.T, None, tuple(free_names))
    if null.shape[1] > 1:
        raise ModelError(f"the set has {null.shape[1]} free rigid-body motions; hold one member in rotation "
                         "(a fixed sun, ring or carrier) and support every member that can translate freely.")
    rigid = basis @ null[:, 0]
    rotations = [i for i, name in enumerate(free_names) if name.endswith("_u")]
    weights = np.abs(null[rotations, 0])
    preferred = [i for i in rotations if free_names[i] == keep_last and abs(null[i, 0]) > 1e-6 * weights.max()]
    drop = preferred[0] if preferred else rotations[int(np.argmax(weights))]
    rigid = rigid / null[drop, 0]
    select = np.delete(np.eye(basis.shape[1]), drop, axis=1)
    expansion = basis @ select
    m_free = basis.T @ mass @ basis
    r_free = basis.T @ rigid
    projector = np.eye(basis.shape[1]) - np.outer(m_free @ r_free, r_free) / (r_free @ m_free @ r_free)
    projection = select.T @ projector @ basis.T
    return Reduction(expansion, projection, rigid, tuple(n for i, n in enumerate(free_names) if i != drop),
                     int(np.flatnonzero(basis[:, drop])[0]))
