"""The Campbell diagram of a train that is one helical planetary set: six-DOF frequencies against the drive speed.

The modes are those of the time-averaged six-DOF model (:mod:`gearmj.planetary.helical_lumped`) without damping,
with every speed-dependent term of the set at each drive speed: Lin & Parker's Coriolis and centripetal terms of
the turning carrier on the translations, and on the tilts the spins' gyroscopic moments and the frame's terms
(:func:`gearmj.planetary.helical_lumped.tilt_frame_terms`). All scale with the drive speed (Willis), the mean mesh
stiffness does not (Coulomb friction), so the set is built once and its speeds scaled. The rigid rotation is
removed (:func:`gearmj.planetary.helical_modes.helical_reduction`). Orders are drive-shaft orders: mesh order j is
j times the carrier-frame mesh frequency over the drive speed (z_s z_r / (z_s + z_r) per sun revolution with the
ring held); a shaft's first order is its speed ratio.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from gearmj.analysis.campbell import campbell
from gearmj.errors import ModelError
from gearmj.planetary.helical_lumped import (HelicalPlanetary, mass_matrix, mean_mesh_stiffness, out_of_plane_matrices,
                                             planar_embedding, gyroscopic_parts)
from gearmj.planetary.helical_modes import helical_reduction
from gearmj.planetary.helical_run import helical_part
from gearmj.planetary.helical_set import helical_parameters
from gearmj.planetary.lumped import bearing_matrices, centripetal_matrix, gyroscopic_matrix

RPM = 30.0 / math.pi


def at_speed(params: HelicalPlanetary, factor: float) -> HelicalPlanetary:
    """``params`` with the carrier-frame speed and every spin scaled by ``factor``."""
    planar = dataclasses.replace(params.planar, carrier_speed=params.planar.carrier_speed * factor)
    return dataclasses.replace(params, planar=planar, spins=tuple(factor * s for s in params.spins))


def gyroscopic_frequencies(params: HelicalPlanetary) -> np.ndarray:
    """Natural frequencies (Hz, ascending) of M q'' + G q' + K q = 0: the time-averaged, undamped set with its
    frame and spin terms, the rigid rotation removed."""
    omega = params.planar.carrier_speed
    E = planar_embedding(params.planets)
    c_gyro, k_gyro = gyroscopic_parts(params)
    gyro = omega * E @ gyroscopic_matrix(params.planar) @ E.T + c_gyro
    stiffness = (E @ (bearing_matrices(params.planar)[0] - omega**2 * centripetal_matrix(params.planar)) @ E.T
                 + out_of_plane_matrices(params)[0] + mean_mesh_stiffness(params) + k_gyro)
    reduced = helical_reduction(params, "ring_u" if params.planar.carrier.torsional_stiffness > 0 else "carrier_u")
    mass, g, k = (reduced.reduce(a) for a in (mass_matrix(params), gyro, stiffness))
    n = mass.shape[0]
    inverse = np.linalg.inv(mass)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-inverse @ k, -inverse @ g]])
    return np.sort(np.abs(np.linalg.eigvals(state).imag))[::2] / (2 * np.pi)


def helical_campbell(train, speeds: np.ndarray | None = None, mesh_orders: int = 3, dof: int | None = None):
    """(Campbell, labels) of the train's helical set at drive ``speeds`` (rad/s; default: 201 speeds up to the one
    at which the first mesh order reaches 1.1 times the highest frequency); ``dof`` must be None or 6."""
    part = helical_part(train)
    if dof not in (None, 6):
        raise ModelError(f"--dof {dof}: a helical planetary set has its six-DOF model only; leave --dof out.")
    params = helical_parameters(part.pset).params
    drive = train.drive.speed
    mesh_order = 2 * math.pi / (part.mesh_period * drive)
    orders = [j * mesh_order for j in range(1, mesh_orders + 1)]
    labels = [f"{part.name} mesh order {j}" for j in range(1, mesh_orders + 1)]
    for member in ("sun", "ring", "carrier"):
        given = part.members[member]
        if given.shaft is not None:
            orders.append(abs(given.speed / part.members[part.input].speed))
            labels.append(f"shaft {given.shaft}")
    if speeds is None:
        top = 1.1 * gyroscopic_frequencies(params).max()
        speeds = np.linspace(0.01, 1.0, 201) * 2 * math.pi * top / mesh_order
    speeds = np.asarray(speeds, dtype=float)
    frequencies = np.stack([gyroscopic_frequencies(at_speed(params, float(v) / drive)) for v in speeds])
    return campbell(speeds * RPM, frequencies, np.array(orders)), labels
