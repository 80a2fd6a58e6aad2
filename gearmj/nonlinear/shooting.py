"""Nonsmooth shooting: periodic orbits of a contact system, Floquet multipliers with saltation matrices.

Newton on the event-located period map P (over k periods, k = 1 or 2): z <- z - (Phi - I)^-1 (P(z) - z), with
the monodromy Phi of :func:`gearmj.nonlinear.integrate.period_map` (the mode fundamental matrices times the
saltation matrices of every crossing, Leine & Nijmeijer 2004, ch. 7), which is the exact Jacobian of P away from
grazing. Its eigenvalues are the Floquet multipliers; the orbit is stable when all lie inside the unit circle,
loses stability at a fold through +1 (the jump of a sweep) and to a period-doubled orbit through -1.

A guess already close to the orbit (a sweep's extrapolation of the previous orbits; ``accept``) takes one Newton
step and no second integration: the orbit run and the map are shifted along the recorded variations
(:meth:`~gearmj.nonlinear.integrate.PeriodMap.shifted`), exact to first order. The residual left is second order in
the guess's (He II-B, 6 DOF: 1e-15 without contact changes in the period, about 3e-5 times the guess's with them,
measured over a 200-speed sweep), so ``accept`` = sqrt(tolerance) keeps the orbit within the tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearmj.nonlinear.integrate import ContactRun, integrate, period_map
from gearmj.nonlinear.system import ContactSystem

STABLE, UNSTABLE, PERIOD_DOUBLED, APERIODIC = "stable", "unstable", "period-doubled", "aperiodic"
#: periods a transient's new contact pattern must hold before Newton is tried on it (:func:`settle`)
PATTERN_PERIODS = 10


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit of ``periods`` periods starting at ``state`` (t = 0), with its multipliers."""

    state: np.ndarray
    multipliers: np.ndarray
    periods: int
    converged: bool
    iterations: int
    residual: float
    run: ContactRun | None = field(default=None, repr=False, compare=False)   # the orbit, every step
    predicted: bool = False       # accepted on the Newton step (``residual`` is then the guess's; module docstring)

    @property
    def max_multiplier(self) -> float:
        return float(np.abs(self.multipliers).max())

    @property
    def stable(self) -> bool:
        return self.converged and self.max_multiplier < 1.0

    @property
    def flip(self) -> bool:
        """A real multiplier below -1: the orbit has lost stability to a period-doubled one."""
        real = np.abs(self.multipliers.imag) <= 1e-9 * np.abs(self.multipliers)
        return bool(np.any(real & (self.multipliers.real < -1.0)))

    @property
    def stability(self) -> str:
        if not self.converged:
            return APERIODIC
        if self.stable:
            return PERIOD_DOUBLED if self.periods > 1 else STABLE
        return UNSTABLE


def residual_norm(system: ContactSystem, state: np.ndarray, difference: np.ndarray) -> float:
    """Relative size of the period-map defect: displacements against the state's, velocities against w times them."""
    n = system.size
    omega = 2 * np.pi / system.period
    q_scale = np.linalg.norm(state[:n]) + 1e-300
    v_scale = np.linalg.norm(state[n:]) + omega * q_scale
    return float(np.linalg.norm(difference[:n]) / q_scale + np.linalg.norm(difference[n:]) / v_scale)


def shoot(system: ContactSystem, guess: np.ndarray, steps: int, periods: int = 1, tolerance: float = 1e-10,
          max_iterations: int = 25, accept: float = 0.0) -> PeriodicOrbit:
    """Newton shooting from ``guess`` (2n,) with ``steps`` RK4 steps per period (damped by step halving). A guess
    whose residual is at most ``accept`` (and above ``tolerance``, no grazing crossing) is corrected by one Newton
    step without a second integration (module docstring)."""
    z = np.asarray(guess, dtype=float).copy()
    mapped = period_map(system, z, steps, periods, record=True)
    end, phi = mapped.state, mapped.monodromy
    defect = end - z
    error = residual_norm(system, z, defect)
    if tolerance < error <= accept and mapped.run.grazing == 0:
        try:
            step = np.linalg.solve(phi - np.eye(z.size), -defect)
        except np.linalg.LinAlgError:
            step = None
        if step is not None:
            _, run = mapped.shifted(system, step)
            return PeriodicOrbit(z + step, np.linalg.eigvals(phi), periods, True, 1, error, run, predicted=True)
    iterations = 0
    while error > tolerance and iterations < max_iterations:
        iterations += 1
        try:
            step = np.linalg.solve(phi - np.eye(z.size), -defect)
        except np.linalg.LinAlgError:
            break
        scale = 1.0
        for halving in range(8):  # the full step with the variations, shorter ones first without (cheaper)
            trial = z + scale * step
            trial_map = period_map(system, trial, steps, periods, variational=halving == 0, record=halving == 0)
            trial_error = residual_norm(system, trial, trial_map.state - trial)
            if np.isfinite(trial_error) and trial_error < error:
                break
            scale *= 0.5
        else:
            break
        if trial_map.monodromy is None:
            trial_map = period_map(system, trial, steps, periods, record=True)
        z, mapped, error = trial, trial_map, trial_error
        end, phi = mapped.state, mapped.monodromy
        defect = end - z
    return PeriodicOrbit(z, np.linalg.eigvals(phi), periods, bool(error <= tolerance), iterations, error, mapped.run)


def finite_difference_monodromy(system: ContactSystem, state: np.ndarray, steps: int, periods: int = 1,
                                relative_step: float = 1e-6) -> np.ndarray:
    """Central differences of the event-located period map at ``state``: the consistency check of the saltation
    monodromy (same integrator, no saltation matrices)."""
    size = state.size
    n = system.size
    omega = 2 * np.pi / system.period
    scale = np.concatenate([np.full(n, np.linalg.norm(state[:n])), np.full(n, np.linalg.norm(state[n:]) +
                                                                        omega * np.linalg.norm(state[:n]))])
    columns = []
    for j in range(size):
        step = relative_step * scale[j]
        plus = period_map(system, state + step * np.eye(size)[j], steps, periods, variational=False).state
        minus = period_map(system, state - step * np.eye(size)[j], steps, periods, variational=False).state
        columns.append((plus - minus) / (2 * step))
    return np.array(columns).T


def settle(system: ContactSystem, state: np.ndarray, steps: int, max_periods: int = 400, chunk: int = 10,
           tolerance: float = 1e-3, switch: int = 0) -> tuple[np.ndarray, int]:
    """Integrate from ``state`` in chunks of periods until the period-to-period change is below ``tolerance``
    (relative): the start for a Newton shooting after a jump. With ``switch`` > 0, stop as well once the number of
    contact changes per period differs from the first period's and has stayed the same for ``switch`` periods:
    the transient has reached the contact pattern of its new orbit, where the period map is smooth again and
    Newton converges (He II-B, 6 DOF: 40 periods after the jumps instead of 160-180). Returns (state, periods run)."""
    z = np.asarray(state, dtype=float)
    done, counts = 0, []
    while done < max_periods:
        run = integrate(system, z, chunk, steps, stride=steps)
        if switch:
            counts += np.bincount(np.minimum(run.events.time // system.period, chunk - 1).astype(int),
                                  minlength=chunk).tolist()
            for end in range(max(done + 1, switch + 1), done + chunk + 1):
                recent = counts[end - switch:end]
                if len(set(recent)) == 1 and recent[0] != counts[0]:
                    return np.concatenate([run.q[end - done], run.q_rate[end - done]]), end
        z = run.final_state
        done += chunk
        if residual_norm(system, z, z - np.concatenate([run.q[-2], run.q_rate[-2]])) < tolerance:
            break
    return z, done


def attractor(system: ContactSystem, start: np.ndarray, steps: int, tolerance: float = 1e-10,
              guess: np.ndarray | None = None, accept: float = 0.0) -> PeriodicOrbit:
    """The periodic attractor reached from ``start``: Newton from ``guess`` (default ``start``; a sweep passes the
    extrapolation of the previous orbits, and ``accept`` for :func:`shoot`); if it fails or lands on an unstable
    orbit (past a fold: the jump), integrate until the transient has settled -- first until its contact pattern has
    switched and held for ``PATTERN_PERIODS`` periods (or its change fell below 1e-4), then to tighter and tighter
    period-to-period changes, since the drift past a fold is slow -- and shoot again, over two periods when the
    orbit is flip-unstable (the period-doubled branch). A run that never settles is ``aperiodic``."""
    orbit = shoot(system, start if guess is None else guess, steps, tolerance=tolerance, accept=accept)
    if orbit.stable:
        return orbit
    z = np.asarray(start, dtype=float)
    for change, switch in ((1e-4, PATTERN_PERIODS), (1e-4, 0), (1e-5, 0), (1e-6, 0)):
        z, _ = settle(system, z, steps, tolerance=change, switch=switch)
        orbit = shoot(system, z, steps, tolerance=tolerance)
        if orbit.stable:
            return orbit
        if orbit.converged and orbit.flip:
            doubled = shoot(system, z, steps, periods=2, tolerance=tolerance)
            if doubled.stable:
                return doubled
    return orbit


def orbit_run(system: ContactSystem, orbit: PeriodicOrbit, steps: int) -> ContactRun:
    """The orbit over its ``periods`` periods, every step (recorded by the last Newton map, else integrated)."""
    if orbit.run is not None and orbit.run.time.size == orbit.periods * steps + 1:
        return orbit.run
    return integrate(system, orbit.state, orbit.periods, steps)
