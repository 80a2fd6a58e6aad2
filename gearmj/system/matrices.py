"""Stiffness, damping and force of a system as matrices: constant part, per-mesh samples, time average.

The loads of a mesh are affine in the state at a given mesh phase (He 2.9-2.16 for the spur law: N_i =
k_i (delta - eps_i) + c_i (delta' - eps_i'), loads N_i d_i, delta = g.q6; the helical law is given as matrices),
so at every table node j the mesh adds K_j = -sum_i k_i d_i g^T, C_j = -sum_i c_i d_i g^T and
F_j = -sum_i d_i (k_i eps_i + c_i eps_i' ds/dt) in its mesh coordinates, mapped to the train's coordinates by its
selection S as S^T K_j S. Between nodes the engines blend the loads linearly in s, which is the linear
interpolation of these matrices.
"""

from __future__ import annotations

import numpy as np

from gearmj.mesh.spur import DAMPING, ERROR, ERROR_SLOPE, STIFFNESS, load_directions
from gearmj.system.model import SystemMesh, TrainSystem


def constant_matrices(system: TrainSystem) -> tuple[np.ndarray, np.ndarray]:
    """(K0, C0) of the springs and dampers, sum of k a a^T and c a a^T over their rows (n, n), plus the terms of
    turning planet carriers in the lumped engine's frame (:mod:`gearmj.system.planetary`)."""
    n = system.size
    stiffness, damping = np.zeros((n, n)), np.zeros((n, n))
    for spring in system.springs:
        row = spring.row(n)
        stiffness += spring.stiffness * np.outer(row, row)
        damping += spring.damping * np.outer(row, row)
    for part in system.planetary:
        stiffness += part.frame_stiffness
        damping += part.frame_damping
    return stiffness, damping


def node_matrices(mesh: SystemMesh, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K, C, F) of one mesh at its table nodes on the train's coordinates: (P, n, n), (P, n, n), (P, n)."""
    if mesh.kind == "spur":
        stiffness, damping, force, g = spur_node_loads(mesh)
        local = (stiffness[:, :, None] * g, damping[:, :, None] * g, force)
    else:
        samples = mesh.helical.stiffness.shape[0]
        local = (mesh.helical.stiffness, mesh.helical.damping, np.zeros((samples, 12)))  # loads -(K q + C q')
        if mesh.error_loads is not None:  # over the error period: the one-cycle matrices repeated
            cycles = mesh.error_cycles
            local = (np.tile(local[0], (cycles, 1, 1)), np.tile(local[1], (cycles, 1, 1)),
                     mesh.error_loads[:, 0] + mesh.roll_speed * mesh.error_loads[:, 1])
    select = np.zeros((mesh.rows, size))
    select[:, list(mesh.indices)] = mesh.selection
    return select.T @ local[0] @ select, select.T @ local[1] @ select, local[2] @ select


def spur_node_loads(mesh: SystemMesh) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A spur mesh's law at its table nodes in its six mesh coordinates, of rank one: K_j = -sum_i k_i d_i g^T is
    ``stiffness[j]`` g^T, C_j ``damping[j]`` g^T, F_j ``force[j]`` ((P, 6) each) and g the row of delta (6,)."""
    tables = mesh.tables
    directions = load_directions(tables, mesh.pinion_radius, mesh.gear_radius)  # (6, pairs, P)
    g = np.array([mesh.pinion_radius, -mesh.gear_radius, 1.0, -1.0, 0.0, 0.0])
    k, c = tables[STIFFNESS], tables[DAMPING]
    excitation = k * tables[ERROR] + c * tables[ERROR_SLOPE] * mesh.roll_speed
    return (-(directions * k).sum(axis=1).T, -(directions * c).sum(axis=1).T, -(directions * excitation).sum(axis=1).T,
            g)


def node_weights(samples: int, cycles: int, nodes: int, offset: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Table nodes (j0, j1) and the weight w of j1 at the samples t_j = j T / P of a mesh with ``cycles`` cycles in T
    and phase ``offset`` (in table intervals) at t = 0; the integer part is exact (nodes land on samples)."""
    numerator = np.arange(samples, dtype=np.int64) * cycles * nodes
    fraction = (numerator % samples) / samples + offset
    carry = np.floor(fraction).astype(np.int64)
    j0 = (numerator // samples + carry) % nodes
    return j0, (j0 + 1) % nodes, fraction - carry


def sampled_matrices(system: TrainSystem, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K, C, F) at t_j = j T / P, j = 0..P-1, over the common period T (linear in t between the samples)."""
    cells = []
    for mesh in system.meshes:
        count = mesh.nodes
        cells.append(node_weights(samples, mesh.cycles // mesh.error_cycles, count,
                                  mesh.roll_offset / mesh.table_pitch * count))
    return _blend(system, samples, cells)


def matrices_at(system: TrainSystem, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K, C, F) of the frozen-time systems at ``times`` (s, any), the nominal mesh phases."""
    cells = []
    for mesh in system.meshes:
        count = mesh.nodes
        x = (mesh.roll_speed * np.asarray(times, dtype=float) + mesh.roll_offset) / mesh.table_pitch * count
        j0 = np.floor(x).astype(np.int64) % count
        cells.append((j0, (j0 + 1) % count, x - np.floor(x)))
    return _blend(system, len(times), cells)


def _blend(system: TrainSystem, samples: int, cells: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The constant part plus every mesh's node matrices blended at its (j0, j1, w) per sample."""
    k0, c0 = constant_matrices(system)
    stiffness = np.broadcast_to(k0, (samples,) + k0.shape).copy()
    damping = np.broadcast_to(c0, (samples,) + c0.shape).copy()
    force = np.broadcast_to(system.lumped_loads, (samples, system.size)).copy()
    for mesh, (j0, j1, w) in zip(system.meshes, cells):
        for total, node in zip((stiffness, damping, force), node_matrices(mesh, system.size)):
            weight = w.reshape((-1,) + (1,) * (node.ndim - 1))
            total += (1.0 - weight) * node[j0] + weight * node[j1]
    return stiffness, damping, force


def averaged_matrices(system: TrainSystem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-averaged (K, C, F) over the mesh cycles (He 2.21, 4.18): the mean over each mesh's table nodes (exact
    for the piecewise-linear coefficients over whole cycles)."""
    stiffness, damping = constant_matrices(system)
    force = system.lumped_loads
    for mesh in system.meshes:
        k, c, f = node_matrices(mesh, system.size)
        stiffness, damping, force = stiffness + k.mean(axis=0), damping + c.mean(axis=0), force + f.mean(axis=0)
    return stiffness, damping, force
