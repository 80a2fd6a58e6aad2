"""The periodic system M q'' + C(t) q' + K(t) q = F(t) of a train in relative coordinates (He 2.11-2.20, 4.1, 6.38).

Built from the engine-neutral system (:mod:`gearmj.system`): its springs and mesh laws sampled over the common
period (:func:`gearmj.system.matrices.sampled_matrices`), reduced to the relative coordinates r without the free
rigid rotation (:mod:`gearmj.system.reduction`, He 4.2): K_r = E^T K E, C_r = E^T C E, F_r = E^T F, M_r = E^T M E,
outputs a E. For a pair the coordinates are ``torsional_dte`` (u = r_bp theta_p - r_bg theta_g, mass m_e, He
2.19) and ``x_p``, ``x_g``, ``y_p``, ``y_g`` (dof 6; ``z``, ``tx``, ``ty`` of both for dof 12, He 6.38-6.41; a
rigid support drops its coordinate), sampled at the table positions of its mesh cycle; dof 1 keeps u only (the
SDOF model, He 2.19-2.20, 4.1). This dense form serves HBM, Floquet maps and modal analysis; runs integrate
the system directly (:mod:`gearmj.lumped.kernel`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from gearmj.errors import ModelError
from gearmj.lumped.system import PeriodicSystem
from gearmj.model.schema import GearPair
from gearmj.model.train import PAIR_MESH, GearTrain, train_from_pair
from gearmj.system import TrainSystem, compile_system, reduction
from gearmj.system.contact import face_check
from gearmj.system.matrices import sampled_matrices

DOF_CHOICES = (1, 6, 12)


def as_train(model: GearPair | GearTrain) -> GearTrain:
    """A train as it is, a pair file's model as the one-mesh train."""
    return model if isinstance(model, GearTrain) else train_from_pair(model)


def static_analysis(model: GearPair, dof: int | None = None, torque: float | None = None):
    """The static mesh analysis :func:`assemble` does (a :class:`gearmj.stiffness.MeshStiffness`), to share
    over a sweep or a stability map that keeps the load: the LTCA at ``torque`` (default the model's), or
    for ``dof`` = 12 the helical one (:func:`gearmj.mesh.helical.static_stiffness`)."""
    if (model.solver.dof if dof is None else dof) == 12:
        from gearmj.mesh.helical import static_stiffness

        if torque is not None:
            model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, torque=torque))
        return static_stiffness(model)
    from gearmj.stiffness import mesh_stiffness

    return mesh_stiffness(model, torque=torque)


def assemble(model: GearPair | GearTrain, dof: int | None = None, *, stiffness=None, cycle=None,
             samples: int | None = None) -> PeriodicSystem:
    """The periodic system of a pair (or a train) with ``dof`` = 6 (planar), 1 (torsional) or 12 (spatial,
    helical meshes by He Ch. 6); ``dof`` defaults to ``solver.dof``.

    ``stiffness`` (a :class:`gearmj.stiffness.MeshStiffness`) or a ready ``cycle`` (a :class:`gearmj.mesh.MeshCycle`)
    skip the static analysis of a pair, for sweeps that keep the load. ``samples`` as in :func:`periodic_system`.
    """
    dof = model.solver.dof if dof is None else dof
    if dof not in DOF_CHOICES:
        raise ModelError(f"solver.dof = {dof} is not available in the lumped engine; allowed: 1, 6, 12.")
    train = as_train(model)
    laws = {"stiffness": None if stiffness is None else {PAIR_MESH: stiffness},
            "cycles": None if cycle is None else {PAIR_MESH: cycle}}
    return periodic_system(compile_system(train, dof, **laws), samples)


def node_samples(system: TrainSystem) -> int:
    """Samples per common period that hold every table node of every mesh: lcm over the meshes of cycles x
    positions (a pair: its table positions)."""
    return math.lcm(*(mesh.cycles // mesh.error_cycles * mesh.nodes for mesh in system.meshes))


def periodic_system(system: TrainSystem, samples: int | None = None) -> PeriodicSystem:
    """The dense periodic system of ``system`` over its common period, ``samples`` per period (default
    :func:`node_samples`: the coefficients are then exactly the piecewise-linear law between all table nodes)."""
    if system.period.period is None:
        raise ModelError(f"{system.period.reason}: the periodic system (HBM, Floquet maps) needs a common period of "
                         "the meshes; use time integration.")
    hunting = [m for m in system.meshes if m.error_cycles > 1]
    if hunting:
        mesh = hunting[0]
        raise ModelError(f"mesh {mesh.name}: the manufacturing errors repeat only after {mesh.error_cycles} mesh "
                         "cycles; the dense periodic system over that period (HBM, Floquet maps) is not built. The "
                         "errors only force the system (its Floquet multipliers are those without them): remove the "
                         "[<gear>.errors] tables for stability analysis, and use shooting or time integration for runs.")
    basis = reduction(system)
    if basis.damped:
        raise ModelError("a speed drive or a speed-dependent load damps the train's rigid rotation, which the relative "
                         "coordinates of HBM and Floquet maps leave out; use shooting or time integration.")
    samples = node_samples(system) if samples is None else samples
    stiffness, damping, force = sampled_matrices(system, samples)
    e = basis.expansion
    outputs = {name: (a @ e, b @ e) for name, (a, b) in system.outputs.items()}
    mesh = system.meshes[0].cycle if system.single_pair and system.meshes[0].error_tables is None else None
    return PeriodicSystem(basis.mass, e.T @ damping @ e, e.T @ stiffness @ e, force @ e, system.period.period,
                          basis.names, outputs, mesh, face_check(system, e))
