"""Contact systems of spur gear pairs and trains: He's SDOF (He 2.19) and 6-DOF (He 2.11-2.18) models with a
contact law per mesh.

Built from the engine-neutral system of :mod:`gearmj.system` like the lumped engine's periodic system: the
relative coordinates q = E r (the torsional DTE u = r_bp th_p - r_bg th_g with m_e, then x_p, x_g, y_p, y_g for
6 DOF), M_r = E^T M E, the springs K0 = E^T K E, C0 = E^T C E, the torques F0 = E^T F and the outputs. The mesh's
selection S maps r to its six coordinates, L = S E. Each drive pair i of the mesh tables is a contact pair with
gap row g L (delta = g . q6, He 2.17), offset eps_i, stiffness k_i, damping c_i and direction w_i = L^T d_i (d_i
of He 2.11-2.16); with ``law`` = "linear" all pairs are bilateral and the system is exactly the lumped engine's.
With "backlash" each coast slot of :func:`gearmj.mesh.flanks.coast_tables` is a further pair with gap row
-g_c L (delta_c = g_c . q6, :func:`gearmj.mesh.contact.coast_dte`), offset b and the coast directions of
:func:`gearmj.mesh.contact.contact_loads`. A train (several spur meshes with a common period T, each mesh with
c_m cycles in T) puts every mesh on one phase grid of S = lcm(c_m P_m) samples of T, on which each mesh's table
nodes fall (its tables are read at s = s_0m + j c_m lambda_m / S; with a roll offset off the table grid, by
linear interpolation); a pair is the case S = P, exactly the lumped engine's sampling.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.model.schema import GearPair, MeshSettings
from gearmj.mesh.contact import BACKLASH, LINEAR, coast_directions, coast_row, contact_law
from gearmj.nonlinear.system import ContactSystem, constant_samples
from gearmj.nonlinear.tables import (
    DAMPING, ERROR, ERROR_SLOPE, PAIR_MESH, STIFFNESS, compile_system, constant_matrices,
    load_directions, reduction, train_from_pair,
)

@dataclass(frozen=True)
class GearContactModel:
    """A gear pair's contact system and what a speed sweep needs: the roll distance per period (base pitch, m)
    and the pinion base radius (m), so that T = base_pitch / (r_bp Omega_p); the gap b (m), the law code and the
    expansion E (physical coordinates r = E q of the system's relative coordinates q)."""

    system: ContactSystem
    base_pitch: float
    pinion_base_radius: float
    backlash: float
    law: int
    expansion: np.ndarray

    def period(self, pinion_speed: float) -> float:
        """Mesh period at ``pinion_speed`` (rad/s), s."""
        return self.base_pitch / (self.pinion_base_radius * pinion_speed)

    def at_speed(self, pinion_speed: float) -> ContactSystem:
        return self.system.with_period(self.period(pinion_speed))


def gear_contact_model(model: GearPair, dof: int = 1, law: str = "unilateral", backlash: float | None = None,
                       stiffness=None) -> GearContactModel:
    """The contact system of ``model`` (spur; dof 1 or 6) with the contact ``law`` at ``operating.speed``.

    ``backlash`` (m along the LOA) overrides the gap from the tooth thicknesses; ``stiffness`` a precomputed
    :class:`gearmj.stiffness.MeshStiffness` (the static analysis at the model's torque).
    """
    if dof not in (1, 6):
        raise ModelError(f"solver.dof = {dof}: the contact models are the spur SDOF (1) and 6-DOF (6) models.")
    contact_law(law)
    model = dataclasses.replace(model, mesh=MeshSettings(contact=law, backlash=backlash))
    return system_contact_model(compile_system(train_from_pair(model), dof,
                                               stiffness=None if stiffness is None else {PAIR_MESH: stiffness}))


#: most phase samples of a train's contact system over its common period
MAX_SAMPLES = 16384


def phase_samples(train) -> int:
    """Samples of the common period on which every spur mesh's table nodes fall: lcm of cycles x positions."""
    return math.lcm(*(cycles * mesh.cycle.positions for mesh, cycles in zip(train.meshes, train.period.cycles)))


def contact_model_available(train) -> str:
    """Why the compiled system ``train`` has no event-located contact system ("" when it has one: spur meshes
    with a common period, dof 1 or 6, the constant-torque drive)."""
    if any(mesh.kind != "spur" for mesh in train.meshes) or train.dof not in (1, 6):
        return ("a helical mesh in the 12-DOF model (its contact law acts per contact-line slice, "
                "gearmj.mesh.helical_contact, without an event-located contact system)")
    if train.planetary:
        return "a planetary set (its frame terms are the lumped kernel's)"
    if train.period.period is None:
        return f"{train.period.reason} (no common period)"
    if phase_samples(train) > MAX_SAMPLES:
        return (f"the meshes' tables need {phase_samples(train)} samples of the common period (more than "
                f"{MAX_SAMPLES})")
    if reduction(train).damped:
        return "a speed-holding motor (the contact system takes the constant-torque drive)"
    return ""


def on_phase_grid(tables: np.ndarray, roll: np.ndarray, base_pitch: float) -> np.ndarray:
    """(7, pairs, S) the mesh tables at the roll distances ``roll`` (S,) of the phase grid, periodic linear
    interpolation (exact at the table nodes)."""
    x = np.mod(roll / base_pitch, 1.0) * tables.shape[2]
    j0 = np.floor(x).astype(int) % tables.shape[2]
    w = x - np.floor(x)
    return (1.0 - w) * tables[:, :, j0] + w * tables[:, :, (j0 + 1) % tables.shape[2]]


@dataclass(frozen=True)
class Flank:
    """The contact pairs of one flank of one mesh on the phase grid: tables (7, pairs, S), generalized directions
    (pairs, S, n), offsets e (pairs, S), gap row a (n,), d roll / d phase (m per period), unilateral or not."""

    name: str
    tables: np.ndarray
    directions: np.ndarray
    offset: np.ndarray
    row: np.ndarray
    roll_per_phase: float
    unilateral: bool

    @property
    def pairs(self) -> int:
        return self.tables.shape[1]


def mesh_flanks(mesh, cycles: int, samples: int, local: np.ndarray, prefix: str = "") -> list[Flank]:
    """The drive flank (and for backlash the coast flank) of a spur mesh with ``cycles`` cycles in the common
    period on a grid of ``samples``; ``local`` (6, n) gives the mesh coordinates from the system's coordinates."""
    r_bp, r_bg = mesh.pinion_radius, mesh.gear_radius
    roll = mesh.roll_offset + np.arange(samples) * (cycles * mesh.base_pitch / samples)
    tables = on_phase_grid(mesh.tables, roll, mesh.table_pitch)  # eps_i of the errors over their period
    contact = mesh.contact
    code = LINEAR if contact is None else contact.law
    dte = np.array([r_bp, -r_bg, 1.0, -1.0, 0.0, 0.0])
    slope = cycles * mesh.base_pitch

    def directions(d: np.ndarray) -> np.ndarray:
        return np.einsum("cn,cip->ipn", local, d)

    flanks = [Flank(f"{prefix}drive", tables, directions(load_directions(tables, r_bp, r_bg)), tables[ERROR],
                    dte @ local, slope, code != LINEAR)]
    if code == BACKLASH:
        coast = on_phase_grid(contact.coast, roll, mesh.base_pitch)
        alpha = contact.pressure_angle
        flanks.append(Flank(f"{prefix}coast", coast, directions(coast_directions(coast, r_bp, r_bg, alpha)),
                            contact.gap + coast[ERROR], -coast_row(r_bp, r_bg, alpha) @ local, slope, True))
    return flanks


def system_contact_model(train) -> GearContactModel:
    """The contact system of a compiled spur system ``train`` (:class:`gearmj.system.TrainSystem`: a pair, or a
    train with a common period) with the contact law of each mesh (``mesh.contact``; linear when it has none) --
    the module docstring's construction, every mesh on the common period's phase grid (:func:`phase_samples`)."""
    reason = contact_model_available(train)
    if reason:
        raise ModelError(f"mesh.contact: {reason}.")
    basis = reduction(train)
    samples = phase_samples(train)
    flanks = []
    for mesh, cycles in zip(train.meshes, train.period.cycles):
        select = np.zeros((6, train.size))
        select[:, list(mesh.indices)] = mesh.selection
        flanks += mesh_flanks(mesh, cycles, samples, select @ basis.expansion,
                              "" if train.single_pair else f"{mesh.name}:")
    names = tuple(f"{flank.name}{i}" for flank in flanks for i in range(flank.pairs))
    springs_k, springs_c = (basis.expansion.T @ matrix @ basis.expansion for matrix in constant_matrices(train))
    system = ContactSystem(
        mass=basis.mass, damping=constant_samples(springs_c, samples), stiffness=constant_samples(springs_k, samples),
        force=constant_samples(train.torques @ basis.expansion, samples), period=train.period.period,
        pair_stiffness=np.concatenate([f.tables[STIFFNESS] for f in flanks]),
        pair_damping=np.concatenate([f.tables[DAMPING] for f in flanks]),
        pair_offset=np.concatenate([f.offset for f in flanks]),
        pair_offset_slope=np.concatenate([f.tables[ERROR_SLOPE] * f.roll_per_phase for f in flanks]),
        gap_rows=np.concatenate([np.tile(f.row, (f.pairs, 1)) for f in flanks]),
        pair_directions=np.concatenate([f.directions for f in flanks]),
        unilateral=np.concatenate([np.full(f.pairs, f.unilateral) for f in flanks]),
        coast=np.concatenate([np.full(f.pairs, f.name.endswith("coast")) for f in flanks]),
        harmonic_force=np.zeros((0, 2, basis.mass.shape[0])), dof_names=basis.names, pair_names=names,
        outputs={name: (a @ basis.expansion, v @ basis.expansion) for name, (a, v) in train.outputs.items()},
        cycles=train.period.cycles[0])
    reference, cycles = train.meshes[0], train.period.cycles[0]
    contact = reference.contact
    return GearContactModel(system, cycles * reference.base_pitch, reference.pinion_radius,
                            contact.gap if contact is not None and contact.law == BACKLASH else 0.0,
                            LINEAR if contact is None else contact.law, basis.expansion)
