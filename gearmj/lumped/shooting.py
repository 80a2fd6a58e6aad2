"""Periodic steady state by shooting, and Floquet multipliers (DESIGN.md, Engines; He Ch. 4-5).

For z' = A(t) z + b(t) with period T, integrate one period from z = 0 for the particular solution
z_p(T) and from the identity for the monodromy matrix Phi(T); the periodic orbit starts at
z0 = (I - Phi)^-1 z_p(T). The eigenvalues of Phi are the Floquet multipliers: the orbit is
asymptotically stable when all lie inside the unit circle. Liouville: det Phi = exp(int_0^T tr A dt)
= exp(-int_0^T tr(M^-1 C) dt).

Downstream reduction. When some coordinates S (here the OLOA translations y_p, y_g, which friction
drives but which never act back on the mesh) have time-constant first-order columns that vanish
outside S, A(t) is block lower-triangular: Phi = [[Phi_UU, 0], [Phi_SU, Phi_SS]]. The orbit then needs
only the 2|U| + 1 upstream columns for z0_U = (I - Phi_UU)^-1 z_p,U(T), one forced run of the whole
system from (z0_U, 0), which gives z_S(T) = Phi_SU z0_U + z_p,S(T), and the small constant block
Phi_SS: z0_S = (I - Phi_SS)^-1 z_S(T). The multipliers are those of Phi_UU and Phi_SS.

With the RK4 integrator the steps are the affine maps of :mod:`gearmj.lumped.stepmap` (numpy): Phi and z_p(T)
come from the period map, the orbit from the maps applied to (z0, 1); the downstream block structure then only
splits the eigenvalue problem. The maps' period-independent terms are kept for the systems shot last and reused
for any system that shares their coefficient arrays (``dataclasses.replace(system, period=...)``: the systems of a
speed sweep), which leaves four scaled additions per step and speed.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from gearmj.blas import single_blas_thread
from gearmj.errors import ModelError
from gearmj.lumped.integrate import Trajectory, propagate, propagate_first_order
from gearmj.lumped.stepmap import along, block_products, period_map, rk4_terms, step_maps
from gearmj.lumped.system import PeriodicSystem


@dataclass(frozen=True)
class SteadyState:
    """One period of the periodic response (``steps`` + 1 states, end = start) and the Floquet multipliers."""

    trajectory: Trajectory
    multipliers: np.ndarray

    @property
    def max_multiplier(self) -> float:
        return float(np.abs(self.multipliers).max())

    @property
    def stable(self) -> bool:
        return self.max_multiplier < 1.0


#: largest record of fundamental states kept in memory (floats); beyond it the orbit is integrated again
RECORD_LIMIT = 4_000_000


@single_blas_thread  # stacked small products: OpenBLAS threads on a busy machine made them 45x slower
def fundamental_states(system: PeriodicSystem, steps: int, integrator: str = "rk4", stride: int = 1) -> np.ndarray:
    """(steps // stride + 1, 2n, 2n + 1): the fundamental matrix Phi(t_k) and the particular solution from
    rest z_p(t_k) over one period (the RK4 map is linear, so any orbit is Phi(t_k) z0 + z_p(t_k))."""
    size = 2 * system.size
    if integrator == "rk4":
        inner = block_products(step_maps(shooting_terms(system, steps)[0], system.period / steps))
        if stride == steps:
            return np.stack([np.eye(size + 1), period_map(inner)])[:, :size]
        return along(inner, np.eye(size + 1))[::stride, :size]
    z0 = np.hstack([np.eye(size), np.zeros((size, 1))])
    forced = np.zeros(size + 1)
    forced[-1] = 1.0
    return propagate(system, z0, forced, steps, system.period / steps, 0.0, stride, integrator)


def monodromy(system: PeriodicSystem, steps: int, integrator: str = "rk4") -> tuple[np.ndarray, np.ndarray]:
    """(Phi(T), z_p(T)): monodromy matrix and the particular solution from rest over one period."""
    end = fundamental_states(system, steps, integrator, steps)[-1]
    size = 2 * system.size
    return end[:, :size], end[:, size]


#: the systems shot last: (weak references to their coefficient arrays, steps, RK4 terms, downstream mask)
_RECENT: list[tuple] = []
RECENT_SYSTEMS = 2


def shooting_terms(system: PeriodicSystem, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """(:func:`gearmj.lumped.stepmap.rk4_terms`, :func:`downstream_coordinates`) of ``system`` at ``steps`` steps per
    period; both depend on the coefficient arrays only (not on the period), so a system sharing the arrays of one of
    the last :data:`RECENT_SYSTEMS` shot (a PeriodicSystem is frozen; the arrays are not modified) reuses them."""
    arrays = (system.mass, system.stiffness, system.damping, system.force)
    for references, count, terms, downstream in _RECENT:
        if count == steps and all(reference() is array for reference, array in zip(references, arrays)):
            return terms, downstream
    coefficients = system.first_order()
    entry = (tuple(weakref.ref(array) for array in arrays), steps, rk4_terms(*coefficients, steps),
             downstream_coordinates(system, coefficients))
    _RECENT.insert(0, entry)
    del _RECENT[RECENT_SYSTEMS:]
    return entry[2], entry[3]


def liouville_determinant(system: PeriodicSystem) -> float:
    """exp(-int_0^T tr(M^-1 C(t)) dt), exact for the piecewise-linear coefficients (sample mean times T)."""
    _, damp, _ = system.first_order()
    return float(np.exp(-np.trace(damp, axis1=1, axis2=2).mean() * system.period))


def downstream_coordinates(system: PeriodicSystem, coefficients: tuple | None = None) -> np.ndarray:
    """(n,) mask of the largest set S of coordinates with time-constant first-order columns that vanish in
    the rows outside S: S is driven by the others but never acts back on them. ``coefficients``: the ready
    ``system.first_order()``."""
    stiff, damp, _ = system.first_order() if coefficients is None else coefficients
    columns = np.concatenate([stiff, damp], axis=1)                    # (P, 2n, n): column j feeds rows
    constant = (np.ptp(columns, axis=0) == 0).all(axis=0)
    chosen = constant.copy()
    rows = np.concatenate([np.arange(system.size)] * 2)
    changed = True
    while changed:
        changed = False
        for j in np.flatnonzero(chosen):
            feeds = np.abs(columns[0, :, j]) > 0
            if (feeds & ~chosen[rows]).any():
                chosen[j] = False
                changed = True
    return chosen


@single_blas_thread
def periodic_steady_state(system: PeriodicSystem, steps: int, integrator: str = "rk4", reduce: bool = True
                          ) -> SteadyState:
    """The T-periodic response at every step of one period (``reduce``: use the downstream reduction)."""
    if integrator == "rk4":
        terms, downstream = shooting_terms(system, steps)
        return _mapped_steady_state(system, steps, terms, downstream if reduce else np.zeros_like(downstream))
    downstream = downstream_coordinates(system) if reduce else np.zeros(system.size, dtype=bool)
    if downstream.any() and not downstream.all():
        return _reduced_steady_state(system, steps, integrator, downstream)
    size = 2 * system.size
    keep = (steps + 1) * size * (size + 1) <= RECORD_LIMIT
    states = fundamental_states(system, steps, integrator, 1 if keep else steps)
    phi, particular = states[-1, :, :size], states[-1, :, size]
    _check_finite(system, steps, phi, particular)
    z0 = np.linalg.solve(np.eye(size) - phi, particular)
    if keep:
        orbit = states[:, :, :size] @ z0 + states[:, :, size]
    else:
        orbit = _forced_run(system, z0, steps, integrator)
    return SteadyState(_trajectory(system, steps, orbit), np.linalg.eigvals(phi))


def _mapped_steady_state(system: PeriodicSystem, steps: int, terms: np.ndarray, downstream: np.ndarray
                         ) -> SteadyState:
    """Shooting with the RK4 step maps (module docstring); the multipliers per block when ``downstream`` splits."""
    size = 2 * system.size
    inner = block_products(step_maps(terms, system.period / steps))
    period = period_map(inner)
    phi, particular = period[:size, :size], period[:size, size]
    _check_finite(system, steps, phi, particular)
    z0 = np.linalg.solve(np.eye(size) - phi, particular)
    orbit = along(inner, np.append(z0, 1.0))[:, :size]
    if downstream.any() and not downstream.all():
        n = system.size
        blocks = [np.concatenate([index, n + index]) for index in (np.flatnonzero(~downstream),
                                                                     np.flatnonzero(downstream))]
        multipliers = np.concatenate([np.linalg.eigvals(phi[b][:, b]) for b in blocks])
    else:
        multipliers = np.linalg.eigvals(phi)
    return SteadyState(_trajectory(system, steps, orbit), multipliers)


def _reduced_steady_state(system: PeriodicSystem, steps: int, integrator: str, downstream: np.ndarray
                          ) -> SteadyState:
    """Shooting with the block lower-triangular structure (module docstring)."""
    n = system.size
    stiff, damp, force = system.first_order()
    h = system.period / steps

    def block(index: np.ndarray):
        return stiff[:, index][:, :, index], damp[:, index][:, :, index], force[:, index]

    up, down = np.flatnonzero(~downstream), np.flatnonzero(downstream)
    up_state, down_state = np.concatenate([up, n + up]), np.concatenate([down, n + down])
    size_up, size_down = 2 * up.size, 2 * down.size
    columns = np.hstack([np.eye(size_up), np.zeros((size_up, 1))])
    forced = np.zeros(size_up + 1)
    forced[-1] = 1.0
    end = propagate_first_order(*block(up), system.period, columns, forced, steps, h, 0.0, steps, integrator)[-1]
    phi_up, particular = end[:, :size_up], end[:, size_up]
    _check_finite(system, steps, phi_up, particular)
    z0 = np.zeros(2 * n)
    z0[up_state] = np.linalg.solve(np.eye(size_up) - phi_up, particular)
    orbit = _forced_run(system, z0, steps, integrator)
    # the constant downstream block: its own fundamental matrix, unforced
    free = propagate_first_order(*block(down), system.period, np.eye(size_down), np.zeros(size_down), steps, h,
                                 0.0, 1, integrator)
    phi_down = free[-1]
    z0_down = np.linalg.solve(np.eye(size_down) - phi_down, orbit[-1, down_state])
    orbit[:, down_state] += free @ z0_down
    multipliers = np.concatenate([np.linalg.eigvals(phi_up), np.linalg.eigvals(phi_down)])
    return SteadyState(_trajectory(system, steps, orbit), multipliers)


def _forced_run(system: PeriodicSystem, z0: np.ndarray, steps: int, integrator: str) -> np.ndarray:
    """(steps + 1, 2n) states of one forced period from z0."""
    return propagate(system, z0.reshape(-1, 1), np.ones(1), steps, system.period / steps, 0.0, 1, integrator)[:, :, 0]


def _trajectory(system: PeriodicSystem, steps: int, orbit: np.ndarray) -> Trajectory:
    n = system.size
    return Trajectory(system.period / steps * np.arange(steps + 1), orbit[:, :n], orbit[:, n:])


def _check_finite(system: PeriodicSystem, steps: int, *arrays: np.ndarray) -> None:
    if not all(np.isfinite(a).all() for a in arrays):
        from gearmj.lumped.modal import highest_natural_frequency

        raise ModelError(f"the integration diverged with {steps} steps per mesh cycle (highest natural frequency "
                         f"{highest_natural_frequency(system):.5g} Hz, mesh period {system.period:.4g} s); "
                         "increase solver.steps_per_cycle.")
