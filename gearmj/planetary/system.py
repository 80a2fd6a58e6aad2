"""The planetary set as a :class:`gearmj.lumped.system.PeriodicSystem` (Lin & Parker 1999 with He's meshes).

Over one mesh period T of the carrier frame, sampled at t_j = j T / P, every sun-planet and ring-planet mesh
runs its :class:`gearmj.mesh.MeshCycle` with its lag gamma (:mod:`gearmj.planetary.phasing`): at t_j the
cycle roll is s = mod((d j/P - gamma) lambda, lambda) (d = -1 for a set running backwards,
:mod:`gearmj.planetary.model`), read from the tables by the same periodic linear
interpolation the engines use. Each tooth pair i adds (:mod:`gearmj.planetary.lumped`)

    K(t) += k_i (g - mu_i h_i) g^T,   C(t) += c_i (g - mu_i h_i) g^T,

to the bearing, Coriolis and centripetal terms; the sun torque T_s acts on u_s as T_s / r_bs. The rigid
supports and the free rotation are removed by :mod:`gearmj.planetary.reduction`. Outputs (constant rows):
translations ``<coordinate>_m``, central bearing forces ``<member>_fx_n`` / ``_fy_n`` (on the member, in the
carrier frame) and mesh deflections ``sun_planet<n>_m``, ``ring_planet<n>_m``; :meth:`PlanetaryLTV.mesh_loads`
gives each mesh's normal load along a trajectory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.lumped.system import PeriodicSystem
from gearmj.mesh import DAMPING, GEAR_ARM, MU, PINION_ARM, STIFFNESS, MeshCycle
from gearmj.planetary.lumped import (LumpedPlanetary, MeshRows, bearing_matrices,
                                     central_index, coordinate_names, mean_mesh_stiffness, mesh_rows,
                                     time_invariant_parts)
from gearmj.planetary.meshes import PlanetaryMeshes, planetary_meshes
from gearmj.planetary.model import PlanetarySet, kinematics
from gearmj.planetary.parameters import lumped_parameters
from gearmj.planetary.phasing import continued, mesh_lags
from gearmj.planetary.reduction import Reduction, reduction


@dataclass(frozen=True)
class PhasedMesh:
    """One mesh of one planet sampled over the system period: per-pair arrays (P, pairs)."""

    name: str
    rows: MeshRows
    stiffness: np.ndarray
    damping: np.ndarray
    mu: np.ndarray
    pinion_arm: np.ndarray
    gear_arm: np.ndarray


@dataclass(frozen=True)
class PlanetaryLTV:
    """The periodic system of a planetary set and what it was assembled from."""

    system: PeriodicSystem
    params: LumpedPlanetary
    reduction: Reduction
    meshes: tuple[PhasedMesh, ...]

    def full_state(self, q: np.ndarray) -> np.ndarray:
        """Physical coordinates (..., 3 (N + 3)) of reduced states q (..., n) (:meth:`Reduction.full_state`)."""
        return self.reduction.full_state(q)

    def mesh_loads(self, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray) -> dict[str, np.ndarray]:
        """Total normal load of every mesh (N) along a trajectory, k(t) delta + c(t) delta' summed over pairs."""
        period, count = self.system.period, self.system.samples
        grid = np.arange(count + 1) * period / count
        full, rate = self.full_state(q), self.full_state(q_rate)
        loads = {}
        for mesh in self.meshes:
            k = np.interp(np.mod(time, period), grid, np.append(mesh.stiffness.sum(1), mesh.stiffness[0].sum()))
            c = np.interp(np.mod(time, period), grid, np.append(mesh.damping.sum(1), mesh.damping[0].sum()))
            loads[mesh.name] = k * (full @ mesh.rows.g) + c * (rate @ mesh.rows.g)
        return loads


def phased(tables: np.ndarray, base_pitch: float, lag: float, samples: int, direction: int = 1) -> np.ndarray:
    """Mesh tables (7, pairs, P_table) at s = mod((d j/P - lag) lambda), j = 0..P-1, d = ``direction``,
    interpolated along each pair (:func:`gearmj.planetary.phasing.continued`): (7, P, pairs)."""
    count = tables.shape[2]
    position = np.mod(direction * np.arange(samples) / samples - lag, 1.0) * count
    j0 = np.floor(position).astype(int) % count
    weight = position - np.floor(position)
    ext = continued(tables, base_pitch)
    return np.moveaxis((1 - weight) * ext[:, :, j0] + weight * ext[:, :, j0 + 1], 1, 2)


def phase_mesh(name: str, rows: MeshRows, cycle: MeshCycle, lag: float, samples: int,
               direction: int = 1) -> PhasedMesh:
    tables = phased(cycle.tables, cycle.base_pitch, lag, samples, direction)
    return PhasedMesh(name, rows, *(tables[row] for row in (STIFFNESS, DAMPING, MU, PINION_ARM, GEAR_ARM)))


def mesh_matrices(meshes: tuple[PhasedMesh, ...], samples: int, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Sum over meshes and pairs of k_i (g - mu_i h_i) g^T and c_i (...) g^T: (P, n, n) each."""
    K, C = np.zeros((samples, size, size)), np.zeros((samples, size, size))
    for mesh in meshes:
        rows = mesh.rows
        for coefficient, out in ((mesh.stiffness, K), (mesh.damping, C)):
            weighted = coefficient * mesh.mu
            direction = (coefficient.sum(1)[:, None] * rows.g - weighted.sum(1)[:, None] * rows.h0
                         - (weighted * mesh.pinion_arm).sum(1)[:, None] * rows.pinion_arm_row
                         - (weighted * mesh.gear_arm).sum(1)[:, None] * rows.gear_arm_row)
            out += direction[:, :, None] * rows.g[None, None, :]
    return K, C


def output_rows(params: LumpedPlanetary, reduced: Reduction) -> dict:
    """Constant output rows (module doc) on the reduced coordinates, without those moving with the rigid rotation."""
    names = coordinate_names(params.planets)
    size = params.size
    eye = np.eye(size)
    full: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for i, name in enumerate(names):
        full[f"{name}_m"] = (eye[i], np.zeros(size))
    for member in ("sun", "ring", "carrier"):
        for axis, offset in (("x", 0), ("y", 1)):
            i = central_index(member) + offset
            body = getattr(params, member)
            if not math.isinf(body.bearing_stiffness):
                full[f"{member}_f{axis}_n"] = (-body.bearing_stiffness * eye[i], -body.bearing_damping * eye[i])
    for n in range(params.planets):
        full[f"sun_planet{n + 1}_m"] = (mesh_rows(params, n, "sun").g, np.zeros(size))
        full[f"ring_planet{n + 1}_m"] = (mesh_rows(params, n, "ring").g, np.zeros(size))
    outputs = {}
    for name, (a, b) in full.items():
        row_a, row_b = reduced.output_row(a), reduced.output_row(b)
        if row_a is not None and row_b is not None:
            outputs[name] = (row_a, row_b)
    return outputs


def assemble_planetary(params: LumpedPlanetary, cycles: PlanetaryMeshes, sun_torque: float, period: float,
                       samples: int, keep_last: str = "carrier_u", direction: int = 1,
                       held: str = "ring") -> PlanetaryLTV:
    """The periodic system of ``params`` with the phased mesh ``cycles`` over ``period`` (s) on ``samples`` points
    (``direction`` -1: the meshes run their cycles backwards). ``sun_torque`` acts on the sun, or with the sun
    ``held`` its Willis counterpart -(1 + r_br / r_bs) T_s on the carrier (the hold reacts T_s)."""
    sun_lags, ring_lags = mesh_lags(cycles.geometry)
    meshes = []
    for n in range(params.planets):
        for central, cycle, lag in (("sun", cycles.sun, sun_lags[n]), ("ring", cycles.ring, ring_lags[n])):
            meshes.append(phase_mesh(f"{central}_planet{n + 1}", mesh_rows(params, n, central), cycle, lag, samples,
                                     direction))
    meshes = tuple(meshes)
    mass, damping, stiffness, force = time_invariant_parts(params)
    force = force.copy()
    if held == "sun":
        force[central_index("carrier") + 2] -= sun_torque * (1 + params.ring.radius / params.sun.radius) / \
            params.carrier.radius
    else:
        force[central_index("sun") + 2] += sun_torque / params.sun.radius
    k_mesh, c_mesh = mesh_matrices(meshes, samples, params.size)
    reduced = reduction(params, mass, bearing_matrices(params)[0] + mean_mesh_stiffness(params), keep_last)
    system = PeriodicSystem(reduced.reduce(mass), reduced.reduce(damping + c_mesh), reduced.reduce(stiffness + k_mesh),
                            np.tile(reduced.projection @ reduced.balanced(force), (samples, 1)), period, reduced.names,
                            output_rows(params, reduced))
    return PlanetaryLTV(system, params, reduced, meshes)


def planetary_system(pset: PlanetarySet, cycles: PlanetaryMeshes | None = None,
                     samples: int | None = None) -> PlanetaryLTV:
    """The LTV system of ``pset`` over one carrier-frame mesh period (``samples`` default: the table size)."""
    cycles = planetary_meshes(pset) if cycles is None else cycles
    params = lumped_parameters(pset, cycles)
    rel = kinematics(pset).relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    period = cycles.geometry.base_pitch / (params.sun.radius * abs(rel["sun"]))
    keep = "carrier_u" if pset.operating.fixed == "ring" else "ring_u"
    return assemble_planetary(params, cycles, pset.operating.sun_torque, period,
                              samples or pset.stiffness.positions, keep, pset.operating.direction,
                              pset.operating.fixed)
