"""Shooting with the cyclic symmetry of a planetary set with equally spaced planets.

With N identical, equally spaced planets the set is invariant under a turn of 2 pi / N combined with a time shift:
planet n + 1 runs the meshes of planet n one lag gamma_2 T later (gamma_2 = frac(z_s / N), Parker & Lin 2004), so
the periodic response obeys x(t + gamma_2 T) = S x(t) (S^-1 for a set running backwards), with S moving every
planet's coordinates on to the next planet and turning the central members' translations by 2 pi / N in the carrier
frame (the hinges stay).

* Sequential phasing (z_s mod N = k != 0): with j k = 1 (mod N), x(t + T/N) = S^j x(t). Shooting over T/N with the
  boundary condition w(T/N) = S_r^j w(0) costs 1/N of the full period; the rest of the orbit is S^j applied block
  by block, and the monodromy over T is (S_r^-j Phi(T/N))^N (Floquet multipliers complete).
* In phase (k = 0): x(t) = S x(t), the response lies in the symmetric subspace Fix(S); shooting there takes
  2 dim Fix + 1 columns instead of 2 n + 1 (about 1/N), and gives the multipliers of that subspace only.
* No symmetry (:func:`whole_period`: N = 1, S = I): the boundary condition of the whole period, for the
  preconditioned solve below.

* Preconditioned solve (the engine's path for a linear law): the boundary condition is affine in the unknowns a,
  R(a) = (Phi - P) a + p, and the 2 n_r homogeneous columns of the exact Phi would cost 2 n_r runs over the
  interval. Instead the Magnus map of :mod:`gearmj.lumped.magnus` (stacked 41 x 41 exponentials on the table
  cells, fourth order, sixth at low speed) gives Phi_M, p_M and a_0 = (P - Phi_M)^-1 p_M, within 1e-5 to 1e-3 of the solution. One forced
  kernel run from a_0 gives the residual r_0 and the chord correction d = (P - Phi_M)^-1 r_0. A correction below
  :data:`CORRECTION_LIMIT` of |a_0| is carried along the interval by the Magnus pieces (cubic Hermite in between)
  and added to the run: one kernel run in all. A larger one starts GMRES on R(a) = 0 right-preconditioned by
  (P - Phi_M)^-1 (Saad & Schultz 1986), one homogeneous kernel run per iteration, the orbit the forced run plus the
  GMRES combination of the stored runs (the response is linear), to :data:`KRYLOV_TOLERANCE`. The multipliers are
  the Magnus map's, complete (in phase too: the map over T is the whole set's): for sequential phasing in single
  precision, within ~1e-5 of RK4's; in phase and over the whole period in double precision, where they replace the
  exact columns' of the whole period (the bundled sets' spectral radii within 1e-8 of RK4's).

The kernel (:mod:`gearmj.lumped.kernel`) integrates, the reduced coordinates are those of
:mod:`gearmj.lumped.orbit` (S commutes with the reduction: it keeps the rigid rotation and the mass).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from gearmj.blas import single_blas_thread
from gearmj.lumped.integrate import Trajectory
from gearmj.lumped.kernel import kernel_system, propagate
from gearmj.lumped.magnus import MagnusMap, linear_law
from gearmj.lumped.unequal_pieces import interval_map
from gearmj.lumped.orbit import block_diag, state_basis
from gearmj.lumped.shooting import SteadyState
from gearmj.planetary.lumped import CENTRAL
from gearmj.planetary.phasing import sun_phases
from gearmj.system import Reduction, TrainSystem, reduction


@dataclass(frozen=True)
class CyclicSymmetry:
    """S on the system's coordinates and the phase step k = z_s mod N of x(t + k T / N) = S x(t)."""

    turn: np.ndarray        # (n, n) S
    planets: int
    step: int               # k


def cyclic_symmetry(system: TrainSystem) -> CyclicSymmetry | None:
    """The symmetry of a train that is one planetary set with equally spaced, errorless planets and table positions
    a multiple of N (the lags on the grid), else None."""
    if len(system.planetary) != 1 or len(system.meshes) != len(system.planetary[0].mesh_names):
        return None
    if any(mesh.kind != "spur" for mesh in system.meshes):  # a helical set (gearmj.system.helical_planetary)
        return None
    record = system.planetary[0]
    part, count = record.part, record.part.planets
    if part.pset.planet_angles is not None or any(any(e) for e in part.pin_errors) or any(
            mesh.cycle.positions % count for mesh in system.meshes):
        return None
    turn = np.eye(system.size)
    angle = 2 * math.pi / count
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    index = {c.name: i for i, c in enumerate(system.coordinates)}
    for member in CENTRAL:
        at = [index.get(f"{part.name}_{member}_{axis}") for axis in ("x", "y")]
        if at[0] is not None:
            turn[np.ix_(at, at)] = rotation
    for n in range(count):
        for kind in ("radial", "tangential", "rot"):
            source, target = (index[f"{part.name}_planet{(n + k) % count + 1}_{kind}"] for k in (0, 1))
            turn[source, source] = 0.0
            turn[target, source] = 1.0
    geometry = part.geometry
    gamma = sun_phases(geometry.sun_mesh.pinion.teeth, geometry.planet_angles)[1] if count > 1 else 0.0
    # a set running backwards (driven at the carrier or the ring) meets the same lags in the opposite time order:
    # x(t + gamma T) = S^-1 x(t)
    return CyclicSymmetry(turn, count, round(part.direction * gamma * count) % count)


def whole_period(system: TrainSystem) -> CyclicSymmetry:
    """The trivial symmetry (N = 1, S = I: x(t + T) = x(t)) with which :func:`cyclic_orbit` shoots a system without
    cyclic symmetry over the whole period by the same Magnus start and correction."""
    return CyclicSymmetry(np.eye(system.size), 1, 0)


#: largest chord correction |a_1 - a_0| / |a_0| carried by the Magnus pieces instead of kernel runs (its own error is
#: about the preconditioner's error times the correction; bench_planetary_train_shooting's set, 500-6000 rpm:
#: corrections 1.5e-5 - 3.3e-4, the orbit then within 2e-9 (q) and 1e-7 (q') of the kernel's fixed point)
CORRECTION_LIMIT = 1e-3
#: relative residual |w(T/N) - S^j w(0)| / |w| at which the Krylov iteration stops (the orbit is then within ~1e-9 of
#: the kernel's fixed point, against RK4's own ~1e-6 at 40 steps per highest period), and its iteration limit
KRYLOV_TOLERANCE, KRYLOV_ITERATIONS = 1e-8, 12


@single_blas_thread
def cyclic_orbit(system: TrainSystem, steps: int, symmetry: CyclicSymmetry | None = None, preconditioned: bool = True,
                 basis: Reduction | None = None) -> SteadyState:
    """The periodic response over one period at ``steps`` RK4 steps (+ 1 states, physical coordinates), by shooting
    with the cyclic symmetry (module docstring); ``steps`` a multiple of N.

    ``preconditioned`` and :func:`magnus_applies`: the Magnus start and correction (GMRES on kernel runs when the
    correction is large), the multipliers complete, the Magnus map's; else (or when GMRES stalls) the exact
    homogeneous columns of the kernel's map, the multipliers complete for sequential phasing and those of the
    symmetric subspace in phase. ``basis``: the system's ready reduction (of a system that differs from it only in
    speed: see :func:`gearmj.lumped.orbit.steady_state`)."""
    symmetry = cyclic_symmetry(system) if symmetry is None else symmetry
    if symmetry is None:
        raise ValueError("the system has no cyclic symmetry (one planetary set, equally spaced planets)")
    count = symmetry.planets
    if steps % count:
        raise ValueError(f"steps = {steps} must be a multiple of the {count} planets")
    basis = reduction(system) if basis is None else basis
    kernel = kernel_system(system, basis=basis)
    expand, project = state_basis(basis)
    state_turn = block_diag(symmetry.turn, symmetry.turn)
    h = system.period.period / steps
    turn_r = project @ state_turn @ expand
    if symmetry.step == 0 and count > 1:   # in phase: x(t) = S x(t), shoot over T in the symmetric subspace
        fixed = scipy.linalg.null_space(turn_r - np.eye(len(turn_r)), rcond=1e-10)
        problem = _Boundary(expand @ fixed, fixed.T @ project, np.eye(fixed.shape[1]), steps, h)
    else:  # sequential: x(t + T/N) = S^j x(t), shoot over T/N (the whole period for N = 1)
        j = pow(symmetry.step, -1, count)
        fixed, power = None, np.linalg.matrix_power(turn_r, j)
        problem = _Boundary(expand, project, power, steps // count, h)
    shot, magnus = None, None
    if preconditioned and magnus_applies(system, basis):
        # in phase and N = 1 the map's multipliers replace the exact columns' of the whole period: double precision
        magnus = interval_map(system, basis, problem.steps * h, h, np.float64 if symmetry.step == 0 else np.float32)
        shot = _preconditioned_orbit(kernel, problem, magnus, fixed, expand)
    shot = shot or _exact_orbit(kernel, problem)
    if symmetry.step == 0 and count > 1:  # the Magnus map over T is that of the whole set: complete multipliers
        states = shot.states
        multipliers = np.linalg.eigvals(shot.jacobian if magnus is None else magnus.jacobian)
    else:
        turn_j = np.linalg.matrix_power(state_turn, j)
        pieces, current = [shot.states[:-1]], shot.states[:-1]
        for _ in range(count - 1):
            current = current @ turn_j.T
            pieces.append(current)
        states = np.vstack(pieces + [shot.states[:1]])
        multipliers = np.linalg.eigvals(np.linalg.solve(power, shot.jacobian)) ** count
    n = system.size
    return SteadyState(Trajectory(h * np.arange(steps + 1), states[:, :n], states[:, n:]), multipliers)


def magnus_applies(system: TrainSystem, basis=None) -> bool:
    """The Magnus map covers the system: a linear spur law and an undamped rigid rotation (the relative coordinates
    of the map)."""
    return linear_law(system) and not (reduction(system) if basis is None else basis).damped


@dataclass(frozen=True)
class _Boundary:
    """left z(steps h) = target a for the start z(0) = columns a of the unknowns a (the forced response)."""

    columns: np.ndarray     # (2n, m)
    left: np.ndarray        # (m, 2n)
    target: np.ndarray      # (m, m)
    steps: int
    h: float


@dataclass(frozen=True)
class _Shot:
    states: np.ndarray      # (steps + 1, 2n) the orbit over the shooting interval
    jacobian: np.ndarray    # (m, m) the (approximate) map of the unknowns over the interval


def _run(kernel, problem: _Boundary, unknowns: np.ndarray, forced: float) -> np.ndarray:
    """(steps + 1, 2n): the states from z(0) = columns a, forced or homogeneous."""
    return propagate(kernel, (problem.columns @ unknowns)[None, :], np.full(1, forced), problem.steps, problem.h,
                     0.0, 1)[:, 0]


def _preconditioned_orbit(kernel, problem: _Boundary, magnus: MagnusMap, restrict: np.ndarray | None,
                          expand: np.ndarray) -> _Shot | None:
    """The orbit from the Magnus map (module docstring): one forced kernel run from the Magnus start a_0, then the
    chord correction (target - Phi_M)^-1 r_0 carried along the interval by the Magnus pieces when it is below
    :data:`CORRECTION_LIMIT` of |a|, else GMRES on kernel runs; None when GMRES stalls."""
    whole = restrict is None   # the unknowns are the whole reduced state (else its subspace ``restrict``)
    jacobian = magnus.jacobian if whole else restrict.T @ magnus.jacobian @ restrict
    factors = scipy.linalg.lu_factor(problem.target - jacobian, check_finite=False)
    unknowns = scipy.linalg.lu_solve(factors, magnus.particular if whole else restrict.T @ magnus.particular,
                                     check_finite=False)
    states = _run(kernel, problem, unknowns, 1.0)
    residual = problem.left @ states[-1] - problem.target @ unknowns
    if not np.all(np.isfinite(residual)):
        return None
    correction = scipy.linalg.lu_solve(factors, residual, check_finite=False)
    per_piece, rest = divmod(problem.steps, len(magnus.pieces))
    if not rest and np.linalg.norm(correction) <= CORRECTION_LIMIT * np.linalg.norm(unknowns):
        # kept in the shooting subspace (in phase: Fix(S), which the single-precision pieces leave by ~1e-7)
        carried = (magnus.homogeneous(correction, per_piece) if whole else
                   magnus.homogeneous(restrict @ correction, per_piece) @ restrict @ restrict.T)
        return _Shot(states + carried @ expand.T, jacobian)
    return _krylov_orbit(kernel, problem, factors, unknowns, states, residual, jacobian)


def _krylov_orbit(kernel, problem: _Boundary, factors, unknowns: np.ndarray, states: np.ndarray,
                  residual: np.ndarray, jacobian: np.ndarray) -> _Shot | None:
    """GMRES on R(a) = left z(a) - target a = 0 right-preconditioned by (target - jacobian)^-1 (``factors``), from
    ``unknowns`` with its forced run ``states`` and ``residual`` (module docstring); None when it stalls."""
    tolerance = KRYLOV_TOLERANCE * np.linalg.norm(unknowns)
    beta = np.linalg.norm(residual)
    basis, directions, runs = [-residual / beta], [], []
    hessenberg = np.zeros((KRYLOV_ITERATIONS + 1, KRYLOV_ITERATIONS))
    size, k = beta, 0
    while size > tolerance and k < KRYLOV_ITERATIONS:
        directions.append(scipy.linalg.lu_solve(factors, basis[k]))
        runs.append(_run(kernel, problem, directions[k], 0.0))
        image = problem.left @ runs[k][-1] - problem.target @ directions[k]
        for i in range(k + 1):  # modified Gram-Schmidt
            hessenberg[i, k] = image @ basis[i]
            image = image - hessenberg[i, k] * basis[i]
        hessenberg[k + 1, k] = np.linalg.norm(image)
        basis.append(image / hessenberg[k + 1, k] if hessenberg[k + 1, k] > 0 else image)
        k += 1
        rhs = np.zeros(k + 1)
        rhs[0] = beta
        weights, *_ = np.linalg.lstsq(hessenberg[:k + 1, :k], rhs, rcond=None)
        size = np.linalg.norm(rhs - hessenberg[:k + 1, :k] @ weights)
    if size > tolerance:
        return None
    for weight, run in zip(weights if k else (), runs):
        states = states + weight * run
    return _Shot(states, jacobian)


def _exact_orbit(kernel, problem: _Boundary) -> _Shot:
    """The exact homogeneous columns and the particular part of the kernel's map, one solve, one run of the orbit."""
    end = _columns(kernel, problem.columns, problem.steps, problem.h)
    jacobian = problem.left @ end[:, :-1]
    unknowns = np.linalg.solve(problem.target - jacobian, problem.left @ end[:, -1])
    return _Shot(_run(kernel, problem, unknowns, 1.0), jacobian)
def _columns(kernel, columns: np.ndarray, steps: int, h: float) -> np.ndarray:
    """(2n, m + 1): the homogeneous columns and one forced column from zero, after ``steps`` steps."""
    starts = np.vstack([columns.T, np.zeros((1, columns.shape[0]))])
    forced = np.zeros(starts.shape[0])
    forced[-1] = 1.0
    return propagate(kernel, starts, forced, steps, h, 0.0, steps)[-1].T
