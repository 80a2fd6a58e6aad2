"""Modes and statics of the time-averaged six-DOF helical planetary model (:mod:`gearmj.planetary.helical_lumped`).

For equally spaced planets Eritenel & Parker (2009, J. Sound Vib. 325:397, Sec. 4) prove that every mode is one
of three kinds, with six coordinates per member:

* rotational-axial (multiplicity 1): the central members only rotate and move axially (x, y, tx, ty at rest),
  every planet moves identically in its own frame; with 6 coordinates per planet there are 6 + 2 x 3 = 12 of
  them, the rigid rotation among them;
* translational-tilting (multiplicity 2): the central members only translate in the plane and tilt (u, z at
  rest); 6 + 2 x 3 = 12 distinct frequencies;
* planet (multiplicity N - 3): the central members at rest; 6 distinct frequencies.

With beta_b = 0 the in-plane and out-of-plane motions decouple: the in-plane modes are Lin & Parker's, the
rotational-axial ones split into rotational and axial modes and the translational-tilting ones into
translational and tilting modes. Held (rigid) coordinates are removed and lower the counts.
"""

from __future__ import annotations

import math

import numpy as np

from gearmj.planetary.helical_lumped import (HelicalPlanetary, central_index, coordinate_names, mass_matrix,
                                             mean_mesh_stiffness, out_of_plane_matrices, out_of_plane_rows,
                                             planar_embedding, time_invariant_parts)
from gearmj.planetary.lumped import CENTRAL
from gearmj.planetary.modes import PlanetaryModes, classified_modes, mode_class
from gearmj.planetary.reduction import Reduction, rigid_coordinates, spring_reduction

KINDS = ("rigid", "rotational-axial", "translational-tilting", "planet")


def held_coordinates(params: HelicalPlanetary) -> list[int]:
    """Coordinates held by rigid (``inf``) central bearings: the planar ones and the axial/tilting ones."""
    E = planar_embedding(params.planets)
    held = [int(np.flatnonzero(E[:, i])[0]) for i in rigid_coordinates(params.planar)]
    for name in CENTRAL:
        member, i = getattr(params, name), central_index(name)
        if math.isinf(member.axial_stiffness):
            held.append(i + 2)
        if math.isinf(member.tilt_stiffness):
            held += [i + 3, i + 4]
    return held


def free_basis(params: HelicalPlanetary) -> np.ndarray:
    """(n_full, n_free) selection of the coordinates not held by rigid bearings."""
    held = set(held_coordinates(params))
    return np.eye(params.size)[:, [i for i in range(params.size) if i not in held]]


def spring_stiffness(params: HelicalPlanetary) -> np.ndarray:
    """Bearings and time-averaged meshes (no frame terms): the springs whose null vector is the rigid rotation."""
    E = planar_embedding(params.planets)
    from gearmj.planetary.lumped import bearing_matrices

    return E @ bearing_matrices(params.planar)[0] @ E.T + out_of_plane_matrices(params)[0] + mean_mesh_stiffness(params)


def helical_reduction(params: HelicalPlanetary, keep_last: str = "carrier_u") -> Reduction:
    """Rigid supports and the free rotation removed (:func:`gearmj.planetary.reduction.spring_reduction`)."""
    return spring_reduction(coordinate_names(params.planets), free_basis(params), mass_matrix(params),
                            spring_stiffness(params), keep_last)


def mode_kind(shape: np.ndarray, planets: int, tol: float = 1e-6) -> str:
    """Kind of a real elastic mode shape by Eritenel & Parker's definitions (or ``"mixed"``)."""
    scale = np.abs(shape).max()
    central = shape[:18].reshape(3, 6)
    in_plane = np.abs(central[:, [0, 1, 3, 4]]).max() / scale     # x, y, tx, ty
    rotation_axial = np.abs(central[:, [2, 5]]).max() / scale      # z, u
    motion = shape[18:].reshape(planets, 6)
    identical = np.abs(motion - motion[0]).max() / scale
    return mode_class(in_plane, rotation_axial, identical, tol, ("planet", "rotational-axial", "translational-tilting"))


def natural_modes(params: HelicalPlanetary) -> PlanetaryModes:
    """Undamped modes of the time-averaged six-DOF model (``carrier_speed`` must be 0), kinds of :data:`KINDS`."""
    if params.planar.carrier_speed != 0:
        raise ValueError("natural_modes needs carrier_speed = 0 (the carrier-frame terms are gyroscopic).")
    mass, _, stiffness, _ = time_invariant_parts(params)
    return classified_modes(mass, stiffness + mean_mesh_stiffness(params), free_basis(params),
                            lambda shape: mode_kind(shape, params.planets))


def output_rotation(params: HelicalPlanetary) -> str:
    """The output member's rotation coordinate: the carrier's, or the ring's when the carrier is held torsionally."""
    return "ring_u" if params.planar.carrier.torsional_stiffness > 0 else "carrier_u"


def static_deflection(params: HelicalPlanetary, sun_torque: float) -> np.ndarray:
    """Full coordinates (m, rad) of the time-averaged set under ``sun_torque`` (N m) on the sun, the output member's
    (:func:`output_rotation`) ideal reaction balancing it (:meth:`Reduction.balanced`), the rigid rotation at 0."""
    reduced = helical_reduction(params, output_rotation(params))
    _, _, stiffness, force = time_invariant_parts(params)
    force = force.copy()
    force[central_index("sun") + 5] += sun_torque / params.planar.sun.radius
    p = np.linalg.solve(reduced.reduce(stiffness + mean_mesh_stiffness(params)),
                        reduced.projection @ reduced.balanced(force))
    return reduced.expansion @ p


def spring_forces(params: HelicalPlanetary, q: np.ndarray) -> list[float]:
    """Force (N) or moment (N m) of each axial/tilting spring of :func:`out_of_plane_rows` at ``q``, in that order
    (the load the spring puts on the coordinate with the +1 entry is minus this)."""
    return [stiffness * float(row @ q) for row, stiffness, _ in out_of_plane_rows(params)]
