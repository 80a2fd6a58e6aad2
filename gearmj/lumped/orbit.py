"""The periodic steady state and transients of a train, on its physical coordinates (DESIGN.md, Engines).

A single mesh (a pair) is integrated in its dense periodic form (:func:`gearmj.lumped.assembly.periodic_system`,
relative coordinates, the shooting of :mod:`gearmj.lumped.shooting` with its downstream reduction), which is the
cheaper for a few coordinates; a train by the compiled kernel (:mod:`gearmj.lumped.kernel`), whose cost grows
linearly with the meshes (tests/benchmarks/bench_trains.py). Both take the same RK4 steps of the same equations
(the dense coefficients are the law's node matrices, linear in t in between) and return physical coordinates.

Kernel shooting.
The RK4 map over the common period T is affine, z(T) = Phi z(0) + z_p(T). The train's rigid rotation never acts
back (:mod:`gearmj.system.reduction`), so the kept state w = R z -- relative positions G q and, unless a servo
or a speed-dependent load damps the rigid rotation, relative velocities G q' (else the full velocities) -- obeys
a closed affine map w(T) = Phi_r w(0) + R z_p(T) with Phi_r = R Phi X, X the mass-weighted expansion (R X = I).
Integrating the columns of X and one forced column gives Phi_r; the orbit starts at z0 = X (I - Phi_r)^-1 R z_p(T)
and is recorded by one forced run from z0 (in which the rigid angle may drift: it enters no output). The
eigenvalues of Phi_r are the Floquet multipliers; det Phi_r = exp(-int_0^T tr(M^-1 C) dt) (Liouville).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from gearmj import budget
from gearmj.errors import ModelError
from gearmj.lumped.assembly import periodic_system
from gearmj.lumped.integrate import Trajectory, integrate
from gearmj.lumped.shooting import SteadyState, monodromy, periodic_steady_state
from gearmj.lumped.system import PeriodicSystem
from gearmj.system import Reduction, StartState, TrainSystem, reduction

if TYPE_CHECKING:  # the compiled kernel (numba) is imported where a train is integrated, not for a pair
    from gearmj.lumped.kernel import KernelSystem


def block_diag(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """[[a, 0], [0, b]]."""
    out = np.zeros((a.shape[0] + b.shape[0], a.shape[1] + b.shape[1]))
    out[:a.shape[0], :a.shape[1]] = a
    out[a.shape[0]:, a.shape[1]:] = b
    return out


def state_basis(basis: Reduction) -> tuple[np.ndarray, np.ndarray]:
    """(X, R): the kept state w = R z and z = X w (module docstring)."""
    n = basis.expansion.shape[0]
    if basis.damped:
        return block_diag(basis.expansion, np.eye(n)), block_diag(basis.projection, np.eye(n))
    return block_diag(basis.expansion, basis.expansion), block_diag(basis.projection, basis.projection)


def reduced_monodromy(kernel: KernelSystem, basis: Reduction, steps: int, period: float, integrator: str = "rk4"
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(Phi_r, R z_p(T), X, R) over ``steps`` RK4 steps of the period ``period``."""
    from gearmj.lumped.kernel import propagate

    expand, project = state_basis(basis)
    columns = np.vstack([expand.T, np.zeros((1, expand.shape[0]))])
    forced = np.zeros(columns.shape[0])
    forced[-1] = 1.0
    end = propagate(kernel, columns, forced, steps, period / steps, 0.0, steps, integrator)[-1]
    if not np.all(np.isfinite(end)):
        from gearmj.system.timestep import highest_natural_frequency

        raise ModelError(f"the integration diverged with {steps} steps per period {period:.4g} s (highest natural "
                         f"frequency {highest_natural_frequency(kernel.system):.5g} Hz); increase "
                         "solver.steps_per_cycle.")
    return project @ end[:-1].T, project @ end[-1], expand, project


def periodic_orbit(kernel: KernelSystem, basis: Reduction, steps: int, period: float, integrator: str = "rk4",
                   repeats: int = 1) -> SteadyState:
    """The T-periodic response at every step of one period (``steps`` + 1 states) and the Floquet multipliers
    (``repeats`` > 1: :func:`error_period_orbit`)."""
    from gearmj.lumped.kernel import propagate

    if repeats > 1:
        return error_period_orbit(kernel, basis, steps, period, repeats, integrator)
    phi, particular, expand, _ = reduced_monodromy(kernel, basis, steps, period, integrator)
    start = expand @ np.linalg.solve(np.eye(phi.shape[0]) - phi, particular)
    states = propagate(kernel, start[None, :], np.ones(1), steps, period / steps, 0.0, 1, integrator)[:, 0]
    n = kernel.size
    return SteadyState(Trajectory(period / steps * np.arange(steps + 1), states[:, :n], states[:, n:]),
                       np.linalg.eigvals(phi))


def error_period_orbit(kernel: KernelSystem, basis: Reduction, steps: int, period: float, repeats: int,
                       integrator: str = "rk4") -> SteadyState:
    """:func:`periodic_orbit` when the coefficients repeat ``repeats`` times in T: manufacturing errors force the
    system over their hunting period T, its stiffness and damping repeat every T0 = T / repeats.

    By linearity z(t) = z_f(t) + z_h(t): z_f the forced response from rest over T, z_h the free response of the
    start state. The free system is T0-periodic, so z_h(c T0 + tau) = Z(tau) Phi_r^c w0, Z(tau) the free responses
    of the basis columns X over one T0 (Phi_r = R Z(T0)), and periodicity gives w0 = (I - Phi_r^repeats)^-1 R z_f(T).
    One forced run over T and the columns over T0 in all; the multipliers are those of T0."""
    from gearmj.lumped.kernel import propagate

    expand, project = state_basis(basis)
    per, h = steps // repeats, period / steps
    free = propagate(kernel, np.ascontiguousarray(expand.T), np.zeros(expand.shape[1]), per, h, 0.0, 1, integrator)
    forced = propagate(kernel, np.zeros((1, expand.shape[0])), np.ones(1), steps, h, 0.0, 1, integrator)[:, 0]
    if not (np.all(np.isfinite(free[-1])) and np.all(np.isfinite(forced[-1]))):
        raise ModelError(f"the integration diverged with {per} steps per period {period / repeats:.4g} s; increase "
                         "solver.steps_per_cycle.")
    phi = project @ free[-1].T
    weights = [np.linalg.solve(np.eye(phi.shape[0]) - np.linalg.matrix_power(phi, repeats), project @ forced[-1])]
    for _ in range(repeats):
        weights.append(phi @ weights[-1])
    weights = np.array(weights)
    homogeneous = np.einsum("jan,ca->cjn", free[:per], weights[:-1]).reshape(steps, -1)
    states = forced + np.vstack([homogeneous, expand @ weights[-1]])
    n = kernel.size
    return SteadyState(Trajectory(h * np.arange(steps + 1), states[:, :n], states[:, n:]), np.linalg.eigvals(phi))


def liouville_determinant(kernel: KernelSystem, period: float) -> float:
    """exp(-int_0^T tr(M^-1 C(t)) dt) of the physical system: the constant dampers plus each mesh's damping, whose
    trace is linear between table nodes, so its mean over whole cycles is the mean over the nodes."""
    from gearmj.system.matrices import averaged_matrices

    _, damping, _ = averaged_matrices(kernel.system)
    return float(np.exp(-np.trace(damping * kernel.inverse_mass[:, None]) * period))


def dense(system: TrainSystem, basis: Reduction) -> bool:
    """True when the dense periodic form is the cheaper integrator: one mesh with the linear law (the dense form is
    linear; a contact law runs in the kernel) and without errors over a hunting period (its samples would span that
    period), and a free rigid rotation."""
    mesh = system.meshes[0]
    return len(system.meshes) == 1 and not basis.damped and not mesh.nonlinear and mesh.error_cycles == 1


def _physical(trajectory: Trajectory, basis: Reduction) -> Trajectory:
    e = basis.expansion
    return Trajectory(trajectory.time, trajectory.q @ e.T, trajectory.q_rate @ e.T)


def steady_state(system: TrainSystem, steps: int, integrator: str = "rk4", periodic: PeriodicSystem | None = None,
                 basis: Reduction | None = None) -> SteadyState:
    """The periodic response over the common period at ``steps`` RK4 steps (+ 1 states, physical coordinates) and
    the Floquet multipliers; ``periodic``: the ready dense form of ``system`` (used when the dense form is),
    ``basis``: its ready :func:`gearmj.system.reduction` (of a system that differs from it only in speed: the
    expansion, ``damped`` and the direction of the rigid rotation, which are all that is read, do not depend on
    speed)."""
    basis = reduction(system) if basis is None else basis
    if dense(system, basis):
        periodic = periodic_system(system) if periodic is None else periodic
        steady = periodic_steady_state(periodic, steps, integrator)
        return SteadyState(_physical(steady.trajectory, basis), steady.multipliers)
    if system.planetary and integrator == "rk4" and system.period.repeats == 1:
        # an equally spaced set: a sequentially phased one shot over T / N, one in phase in its symmetric subspace;
        # other sets with a linear law over T by the same Magnus start and correction (gearmj.lumped.symmetry)
        from gearmj.lumped.symmetry import cyclic_orbit, cyclic_symmetry, magnus_applies, whole_period

        symmetry, linear = cyclic_symmetry(system), magnus_applies(system, basis)
        if symmetry is None or steps % symmetry.planets:
            symmetry = whole_period(system) if linear else None
        if symmetry is not None and (symmetry.step or linear):
            return cyclic_orbit(system, steps, symmetry, basis=basis)
    from gearmj.lumped.kernel import kernel_system

    return periodic_orbit(kernel_system(system), basis, steps, system.period.period, integrator, system.period.repeats)


def spectral_radius(system: TrainSystem, steps: int, integrator: str = "rk4") -> float:
    """The largest |Floquet multiplier| over the common period (``steps`` RK4 steps; with manufacturing errors over
    the period of the coefficients, see :func:`periodic_orbit`)."""
    basis = reduction(system)
    if dense(system, basis):
        phi = monodromy(periodic_system(system), steps, integrator)[0]
    else:
        from gearmj.lumped.kernel import kernel_system

        repeats = system.period.repeats
        phi = reduced_monodromy(kernel_system(system), basis, steps // repeats, system.period.period / repeats,
                                integrator)[0]
    return float(np.abs(np.linalg.eigvals(phi)).max())


def transient(system: TrainSystem, start: StartState, steps: int, h: float, integrator: str = "rk4",
              progress: bool = False) -> Trajectory:
    """The response from ``start`` over ``steps`` steps of ``h`` s, every step recorded (about 50 chunks with
    ``progress``, a tqdm bar)."""
    from tqdm import tqdm

    budget.require(f"a time integration of {steps} steps", budget.lumped_cost(system.size, steps, 1),
                   "use fewer solver.cycles or steps per cycle")
    basis = reduction(system)
    if dense(system, basis):
        periodic = periodic_system(system)
        cycles = steps * h / periodic.period
        per_cycle = round(periodic.period / h)
        project = basis.projection
        record = integrate(periodic, project @ start.q, project @ start.q_rate, round(cycles), per_cycle, integrator,
                           progress=progress)
        return _physical(record, basis)
    from gearmj.lumped.kernel import kernel_system, propagate

    kernel = kernel_system(system)
    z = np.concatenate([start.q, start.q_rate])[None, :]
    chunk = max(1, steps // 50) if progress else steps
    pieces, done = [z], 0
    with tqdm(total=steps, disable=not progress, desc="time integration", unit="step") as bar:
        while done < steps:
            count = min(chunk, steps - done)
            pieces.append(propagate(kernel, pieces[-1][-1:], np.ones(1), count, h, done * h, 1, integrator)[1:, 0])
            done += count
            bar.update(count)
    states = np.concatenate(pieces)
    n = kernel.size
    return Trajectory(h * np.arange(states.shape[0]), states[:, :n], states[:, n:])
