"""Frequency-response sweeps up and down: each value starts from the previous value's periodic state.

:func:`shooting_sweep` follows the attractor by nonsmooth shooting (Newton from the previous orbit; after a jump,
a short transient and Newton again; period-doubled orbits over two periods) and classifies each orbit by its
Floquet multipliers. :func:`time_sweep` is the brute-force reference: plain time integration from the previous
state until the period-to-period change, extrapolated with its own decay ratio, is below a tolerance. Both give
a :class:`Branch` per direction: the hysteresis loop and both jumps appear between the up and down branches.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from gearmj.analysis.spectra import mesh_order_amplitudes
from gearmj.errors import ModelError
from gearmj.nonlinear.integrate import contact_statistics, integrate
from gearmj.nonlinear.shooting import APERIODIC, STABLE, PeriodicOrbit, attractor, orbit_run, residual_norm
from gearmj.nonlinear.system import ContactSystem

DIRECTIONS = ("up", "down", "both")
#: orbits the predictor of a sweep's next Newton guess extrapolates (3: quadratic)
PREDICTOR_POINTS = 3
#: a guess whose period-map residual is within this factor of the tolerance takes one Newton step and no second
#: integration (its residual after the step: below 3e-5 times the guess's on He II-B, see gearmj.nonlinear.shooting)
ACCEPT_FACTOR = 1000.0


@dataclass(frozen=True)
class OrbitResponse:
    """Response measures of one periodic orbit: harmonics of mesh orders 1..N per output, RMS about the mean and
    peak-to-peak over the orbit, separations per period (all pairs) and the smallest pair load (N)."""

    harmonics: dict[str, np.ndarray]
    rms: dict[str, float]
    peak_to_peak: dict[str, float]
    separations: float
    min_pair_load: float


@dataclass
class Branch:
    """One sweep direction: the swept ``values`` in sweep order and the response and stability at each."""

    direction: str
    values: list[float] = field(default_factory=list)
    responses: list[OrbitResponse] = field(default_factory=list)
    stability: list[str] = field(default_factory=list)
    max_multiplier: list[float] = field(default_factory=list)
    states: list[np.ndarray] = field(default_factory=list)
    periods_run: list[int] = field(default_factory=list)

    def measure(self, name: str, kind: str = "rms") -> np.ndarray:
        """(N,) ``kind`` in rms | peak_to_peak | an integer mesh order (its harmonic amplitude) of output ``name``."""
        if kind == "rms":
            return np.array([r.rms[name] for r in self.responses])
        if kind == "peak_to_peak":
            return np.array([r.peak_to_peak[name] for r in self.responses])
        return np.array([r.harmonics[name][int(kind) - 1] for r in self.responses])

    def to_json(self) -> dict:
        """``values``, ``harmonics`` (per output, a list over values of lists over orders) and ``stability``."""
        names = self.responses[0].harmonics if self.responses else {}
        return {"values": [float(v) for v in self.values],
                "harmonics": {n: [r.harmonics[n].tolist() for r in self.responses] for n in names},
                "stability": list(self.stability), "max_floquet_multiplier": [float(x) for x in self.max_multiplier],
                "separations_per_period": [r.separations for r in self.responses],
                "min_pair_load_n": [r.min_pair_load for r in self.responses]}


def orbit_response(system: ContactSystem, orbit: PeriodicOrbit, steps: int, orders: int,
                   outputs: Sequence[str] | None = None) -> OrbitResponse:
    """Response measures of ``orbit`` over its periods of ``steps`` steps; the harmonics are the orders of the
    first mesh (``system.cycles`` of its cycles per period)."""
    run = orbit_run(system, orbit, steps)
    periods = orbit.periods
    names = list(system.outputs) if outputs is None else list(outputs)
    q, qd = run.q[:-1], run.q_rate[:-1]
    series = {name: system.output(name, q, qd) for name in names}
    stats = contact_statistics(system, run)
    return OrbitResponse({name: mesh_order_amplitudes(y, periods * system.cycles, orders) for name, y in series.items()},
                         {name: float(np.std(y)) for name, y in series.items()},
                         {name: float(np.ptp(y)) for name, y in series.items()},
                         float(stats.separations.sum()) / periods, float(stats.min_pair_load.min()))


def sweep_order(values: Sequence[float], direction: str) -> list[list[float]]:
    """The value sequences of a sweep: [up], [down] or [up, down] (ascending / descending)."""
    if direction not in DIRECTIONS:
        raise ModelError(f"--direction {direction!r} is not one of {', '.join(DIRECTIONS)}.")
    up = sorted(float(v) for v in values)
    return {"up": [up], "down": [up[::-1]], "both": [up, up[::-1]]}[direction]


def shooting_sweep(build: Callable[[float], ContactSystem], values: Sequence[float], steps: int, start: np.ndarray,
                   direction: str = "both", orders: int = 5, outputs: Sequence[str] | None = None,
                   tolerance: float = 1e-9) -> dict[str, Branch]:
    """Sweeps by nonsmooth shooting from ``start`` (2n,): {"up": Branch, "down": Branch} as asked. Each value's
    Newton starts from the extrapolation of the last stable orbits of the branch (:func:`extrapolate`); a guess
    within ``ACCEPT_FACTOR`` tolerance is corrected by one Newton step without a second integration
    (:func:`gearmj.nonlinear.shooting.shoot`)."""
    branches = {}
    state = np.asarray(start, dtype=float)
    for sequence in sweep_order(values, direction):
        branch = Branch("up" if sequence[0] <= sequence[-1] else "down")
        history: list[tuple[float, np.ndarray]] = []      # the last stable orbits on one smooth branch
        for value in sequence:
            system = build(value)
            orbit = attractor(system, state, steps, tolerance, extrapolate(history, value),
                              accept=ACCEPT_FACTOR * tolerance)
            _append(branch, system, value, orbit, steps, orders, outputs)
            smooth = len(branch.values) > 1 and _smooth(branch)
            history = (history if smooth else [])[1 - PREDICTOR_POINTS:] + [(float(value), orbit.state)]
            state = orbit.state
        branches[branch.direction] = branch
    return branches


def extrapolate(history: list[tuple[float, np.ndarray]], value: float) -> np.ndarray | None:
    """The Lagrange polynomial through the (value, orbit state) points of ``history`` at ``value`` (None with fewer
    than two points): linear through two, quadratic through three."""
    if len(history) < 2:
        return None
    guess = np.zeros_like(history[-1][1])
    for i, (v_i, z_i) in enumerate(history):
        weight = 1.0
        for j, (v_j, _) in enumerate(history):
            if j != i:
                weight *= (value - v_j) / (v_i - v_j)
        guess += weight * z_i
    return guess


def _smooth(branch: Branch) -> bool:
    """The last two orbits are stable period-1 orbits on one branch: no jump between them, i.e. their state norms
    within 20 % (the state at t = 0 of a large orbit may turn fast with the value, its size does not)."""
    if branch.stability[-1] != STABLE or branch.stability[-2] != STABLE:
        return False
    a, b = (float(np.linalg.norm(z)) for z in branch.states[-2:])
    return bool(abs(a - b) <= 0.2 * max(a, b, 1e-300))


def _append(branch: Branch, system, value, orbit: PeriodicOrbit, steps, orders, outputs, periods_run=0):
    branch.values.append(float(value))
    branch.responses.append(orbit_response(system, orbit, steps, orders, outputs))
    branch.stability.append(orbit.stability)
    branch.max_multiplier.append(orbit.max_multiplier if orbit.converged else float("nan"))
    branch.states.append(orbit.state)
    branch.periods_run.append(periods_run)


def settle_by_time(system: ContactSystem, state: np.ndarray, steps: int, tolerance: float,
                   max_periods: int = 5000, chunk: int = 8) -> tuple[np.ndarray, int, bool]:
    """Integrate until the extrapolated remaining change delta rho / (1 - rho) (delta the relative
    period-to-period change of the state, rho its decay ratio) is below ``tolerance``: (state, periods, settled).
    Runs ``chunk`` periods per compiled call, recording the state once per period."""
    z = np.asarray(state, dtype=float)
    previous, done = None, 0
    while done < max_periods:
        run = integrate(system, z, chunk, steps, stride=steps)
        states = np.concatenate([run.q, run.q_rate], axis=1)
        for index in range(1, states.shape[0]):
            change = residual_norm(system, states[index], states[index] - states[index - 1])
            if previous is not None and done + index >= 3:
                rho = min(change / previous, 0.999) if previous > 0 else 0.0
                if change * max(rho, 1e-3) / (1.0 - rho) < tolerance and change < 10 * tolerance:
                    return states[index], done + index, True
            previous = change
        z = states[-1]
        done += chunk
    return z, done, False


def time_sweep(build: Callable[[float], ContactSystem], values: Sequence[float], steps: int, start: np.ndarray,
               direction: str = "both", orders: int = 5, outputs: Sequence[str] | None = None,
               tolerance: float = 1e-6, max_periods: int = 5000) -> dict[str, Branch]:
    """Brute-force sweeps: time integration to steady state from the previous value's state (no shooting)."""
    branches = {}
    state = np.asarray(start, dtype=float)
    for sequence in sweep_order(values, direction):
        branch = Branch("up" if sequence[0] <= sequence[-1] else "down")
        for value in sequence:
            system = build(value)
            state, periods, settled = settle_by_time(system, state, steps, tolerance, max_periods)
            orbit = PeriodicOrbit(state, np.full(1, np.nan), 1, settled, periods, 0.0)
            _append(branch, system, value, orbit, steps, orders, outputs, periods)
            branch.stability[-1] = STABLE if settled else APERIODIC
        branches[branch.direction] = branch
    return branches
