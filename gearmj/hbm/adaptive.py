"""Harmonic balance with the number of Fourier terms chosen for a requested accuracy.

The balance with N terms is checked two ways, both on the reported output harmonics Y_k, k = 1..K:

* **convergence**: the same balance with N/2 terms (the leading block of the same matrix,
  :meth:`gearmj.hbm.lowrank.HillSolver.solve`) and the change |Y_k(N) - Y_k(N/2)|. Whenever doubling N
  at least halves the error, this bounds the error of Y(N): |Y(N) - Y| <= |Y(N/2) - Y| - |Y(N) - Y|.
  The truncation error falls like N^-3 to N^-4 for mesh stiffness with kinks, but not while a
  resonance of the system lies beyond both N/2 and N: both miss it alike;
* **residual of the highest harmonics**: the equations of the orders N < |l| <= max(2N, 2 w_max / w) left
  out of the balance, driven by the computed solution, give the first-order change of Y(N)
  (:meth:`~gearmj.hbm.lowrank.HillSolver.truncation_change`), which sees such a resonance; it reads
  0.45-1.1 of the true error on Example II-B, hence the safety factor TAIL_SAFETY.

The error estimate is

    e = max over outputs and k of max(|Y_k(N) - Y_k(N/2)|, 3 |dY_k|) / max(|Y_k(N)|, floor max_j |Y_j(N)|),

and N is accepted when e <= tolerance; Y(N) is reported. N runs over the ladder N_j = 2 ceil(K 2^(j/2))
(N/2 >= K, so the coarse balance holds every reported order); the first rung tried comes from the a
priori estimate of :mod:`gearmj.hbm.truncation` and the balances that fail move up one rung at a time.
A sweep solves its values in batches, vectorised over their periods.

After acceptance the solution is checked like a shooting run: the sign of the Hill determinants
(:mod:`gearmj.hbm.lowrank`: a real Floquet multiplier beyond +1 or -1) and the pair loads along the
periodic DTE (tooth separation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from gearmj.errors import ModelError
from gearmj.hbm.lowrank import HillSolver, MeshCoupling, MeshSolution
from gearmj.hbm.truncation import TruncationEstimate
from gearmj.system.outputs import face_separation_warnings, separation_warning

#: balances solved at once are split so that each batch holds at most this many (N + 1)^2 n entries (memory)
CHUNK_ENTRIES = 2_000_000
#: the short a priori estimate covers balances of up to this many coarse terms
SHORT_TAIL = 24
#: the residual estimate covers the orders up to this multiple of the mean system's highest natural frequency
TAIL_REACH = 2.0
#: safety factor on the residual (first-order) estimate: it reads 0.45-1.1 of the true error on Example II-B
TAIL_SAFETY = 3.0


@dataclass(frozen=True)
class BalanceOptions:
    """How the harmonic balance chooses its Fourier terms (module docstring)."""

    tolerance: float = 1e-4     # estimated relative error of the reported harmonics
    floor: float = 0.02         # amplitudes below floor x the output's largest count as that (relative errors)
    max_terms: int = 256        # largest N tried
    terms: int | None = None    # a fixed N instead of the adaptive choice (its estimate is still computed)
    checks: bool = True         # report instability and tooth separation (the Hill determinants, pair loads)

    def __post_init__(self):
        if not 0.0 < self.tolerance < 1.0:
            raise ModelError(f"harmonic balance tolerance = {self.tolerance!r} must be between 0 and 1.")
        if self.terms is not None and not 2 <= self.terms <= self.max_terms:
            raise ModelError(f"harmonics = {self.terms} is out of range; the harmonic balance takes between 2 "
                             f"and {self.max_terms} terms.")


@dataclass(frozen=True)
class Balance:
    """Harmonic balance of one system: reported output harmonics, the terms used and the checks."""

    frequency: float                    # w = 2 pi / T, rad/s
    terms: int                          # N balanced
    coefficients: dict[str, np.ndarray]  # complex Y_1..Y_K of every output (amplitude 2|Y_k|)
    error_estimate: float               # e of the module docstring
    tolerance: float
    warnings: tuple[str, ...] = field(default=())

    @property
    def converged(self) -> bool:
        return self.error_estimate <= self.tolerance

    def complex_harmonics(self) -> dict[str, np.ndarray]:
        """a_k exp(i phi_k) = 2 Y_k of mesh orders 1..K per output: x(t) = sum a_k cos(k w t + phi_k) with t = 0 at
        the start of the system's period (gearmj.analysis.result's convention for the runs' harmonics)."""
        return {name: 2.0 * y for name, y in self.coefficients.items()}

    def amplitudes(self) -> dict[str, np.ndarray]:
        """Amplitudes 2|Y_k| of mesh orders 1..K per output."""
        return {name: np.abs(c) for name, c in self.complex_harmonics().items()}


def ladder(orders: int, max_terms: int) -> list[int]:
    """The terms tried: N_j = 2 ceil(K 2^(j/2)) below ``max_terms``, then ``max_terms`` itself."""
    rungs, j = [], 0
    while 2 * math.ceil(max(orders, 2) * 2 ** (j / 2)) < max_terms:
        rungs.append(2 * math.ceil(max(orders, 2) * 2 ** (j / 2)))
        j += 1
    return rungs + [max_terms]


class AdaptiveBalance:
    """Adaptive harmonic balance of systems that share their sampled coefficients (any periods: a sweep).

    :meth:`balances` solves a batch of periods together, vectorised over them (the per-value numpy
    overhead, which dominates at small N, is paid once per batch).
    """

    def __init__(self, system, orders: int, options: BalanceOptions = BalanceOptions(),
                 solver: HillSolver | None = None):
        self.solver = HillSolver(MeshCoupling.of(system)) if solver is None else solver
        self.coupling = self.solver.coupling
        self.names = list(system.outputs)
        self.rows = tuple(np.array([system.outputs[name][k] for name in self.names], float) for k in (0, 1))
        self.orders = orders
        self.options = options
        self.rungs = [options.terms] if options.terms is not None else ladder(orders, options.max_terms)
        # the a priori estimate, period-free and kept with the solver: a short tail for the first rungs (most
        # values stop there), the whole ladder for the others (the same rule for one value and for a batch)
        self._estimates = []
        reaches = {terms // 2 for terms in self.rungs if terms // 2 <= SHORT_TAIL}
        for largest in sorted(({max(reaches)} if reaches else set()) | {self.rungs[-1] // 2}):
            key = ("estimate", tuple(self.names), orders, largest, options.floor)
            if key not in self.solver.memo:
                self.solver.memo[key] = TruncationEstimate(self.coupling, self.rows, orders, largest, options.floor)
            self._estimates.append(self.solver.memo[key])
        if options.terms is not None and options.terms < 2 * orders:
            raise ModelError(f"harmonic balance with {options.terms} terms cannot report {orders} orders with an "
                             f"error estimate (it needs at least {2 * orders} terms).")

    def predicted_rungs(self, frequencies: np.ndarray) -> np.ndarray:
        """Index (V,) of the first rung whose coarse half meets the tolerance by the a priori estimate; -1 where
        none does. Rungs whose coarse half is within the short estimate's reach are judged by it."""
        frequencies = np.atleast_1d(frequencies)
        rungs = np.full(len(frequencies), -1)
        pending = np.arange(len(frequencies))
        for estimate in self._estimates:
            coarse = [terms // 2 for terms in self.rungs if terms // 2 <= estimate.largest]
            passing = estimate.errors(frequencies[pending], coarse) <= self.options.tolerance   # (V, rungs)
            found = passing.any(axis=1)
            rungs[pending[found]] = passing[found].argmax(axis=1)
            pending = pending[~found]
            if not pending.size:
                break
        return rungs

    def balance(self, system) -> Balance:
        """The balance of ``system`` (same coefficients as the one this was built from, any period)."""
        return self.balances([system])[0]

    def balances(self, systems: list) -> list[Balance]:
        """Balances of ``systems`` (same coefficients, any periods), each with the fewest rung terms that pass.

        Each starts at the rung predicted for it (a priori estimate; the same rung whether alone or in a
        batch); at every rung the systems that start there or failed below are solved together, vectorised
        over their periods.
        """
        frequencies = np.array([2.0 * np.pi / system.period for system in systems])
        tolerance = self.options.tolerance
        last = len(self.rungs) - 1
        start = np.zeros(len(systems), int) if self.options.terms is not None else self.predicted_rungs(frequencies)
        start[start < 0] = last
        results: list[Balance | None] = [None] * len(systems)
        done = np.zeros(len(systems), bool)
        for j in range(int(start.min()), last + 1):
            waiting = np.flatnonzero(~done & (start <= j))
            chunks = -(-len(waiting) * (self.rungs[j] + 1) ** 2 * self.coupling.size // CHUNK_ENTRIES)
            for pending in np.array_split(waiting, min(max(1, chunks), waiting.size)) if waiting.size else []:
                errors, coefficients, fine, sign = self._pairs(frequencies[pending], self.rungs[j])
                passed = (errors <= tolerance) | (j == last)
                accepted = pending[passed]
                warnings = self._checks([systems[k] for k in accepted], fine.pick(passed), sign[passed])
                for k, index in enumerate(accepted):
                    error = float(errors[passed][k])
                    if error > tolerance and self.options.terms is None:
                        warnings[k].append(f"harmonic balance did not reach the tolerance {tolerance:.1e}: "
                                           f"estimated error {error:.2e} with {self.rungs[j]} terms (the limit); "
                                           "use shooting here.")
                    results[index] = Balance(frequencies[index], self.rungs[j],
                                             {name: c[passed][k] for name, c in coefficients.items()}, error,
                                             tolerance, tuple(warnings[k]))
                done[accepted] = True
            if done.all():
                break
        return results

    def _pairs(self, frequencies: np.ndarray, terms: int):
        """(error estimates (V,), fine output coefficients {name: (V, K)}, fine solutions, T-signs) at
        ``frequencies`` with N = ``terms`` (module docstring)."""
        fine, coarse, sign = self.solver.solve(frequencies, terms, terms // 2)
        orders = np.arange(self.orders + 1)
        q_fine, q_coarse = self.solver.response([fine, coarse], orders)        # (V, K + 1, n)
        reach = self.coupling.highest_mode * TAIL_REACH / frequencies.min()
        tail = self.solver.truncation_change(fine, orders[1:], terms * max(2, int(np.ceil(reach / terms))))
        y_fine, y_coarse, y_tail = (self._outputs(q, frequencies, orders[1:])
                                    for q in (q_fine[:, 1:], q_coarse[:, 1:], tail))
        magnitude = np.abs(y_fine)                                               # (V, K, outputs)
        scale = np.maximum(magnitude, self.options.floor * magnitude.max(axis=1, keepdims=True))
        a, b = self.rows               # round-off is measured against |A| |Q_0| + |B| w |Q_0|, per output
        noise = 1e-12 * (np.abs(q_fine[:, 0]) @ np.abs(a).T + frequencies[:, None] * (np.abs(q_fine[:, 0])
                                                                                        @ np.abs(b).T))
        live = (magnitude.max(axis=1) > noise)[:, None, :]                     # (V, 1, outputs)
        change = np.maximum(np.abs(y_fine - y_coarse), TAIL_SAFETY * np.abs(y_tail))
        coefficients = {name: y_fine[:, :, k] for k, name in enumerate(self.names)}
        return np.where(live, change / scale, 0.0).max(axis=(1, 2)), coefficients, fine, sign

    def _outputs(self, q: np.ndarray, frequencies: np.ndarray, orders: np.ndarray) -> np.ndarray:
        """Y_m = A Q_m + i m w B Q_m, shape (V, orders, outputs)."""
        a, b = self.rows
        return q @ a.T + (1j * np.multiply.outer(frequencies, orders))[..., None] * (q @ b.T)

    def _checks(self, systems: list, fine: MeshSolution, sign: np.ndarray) -> list[list[str]]:
        """Parametric instability (Hill determinant signs) and tooth separation, as shooting reports them."""
        warnings: list[list[str]] = [[] for _ in systems]
        if not systems or not self.options.checks:
            return warnings
        subharmonic = self.solver.subharmonic_sign(fine.frequency, max(2, fine.terms // 2))
        lowest = lowest_pair_loads(systems, self.solver, fine)
        faces = lowest_face_loads(systems, self.solver, fine)
        for k in range(len(systems)):
            if sign[k] < 0:
                warnings[k].append("parametric instability: a real Floquet multiplier exceeds +1 (the Hill "
                                   "determinant is negative); the periodic solution is unstable and free "
                                   "vibration grows.")
            if subharmonic[k] < 0:
                warnings[k].append("parametric instability: a real Floquet multiplier is below -1 (the "
                                   "sub-harmonic determinant of He 4.16 is negative); the periodic solution is "
                                   "unstable and free vibration grows.")
            if lowest is not None and lowest[k] < 0.0:
                warnings[k].append(separation_warning(lowest[k]))
            warnings[k] += face_separation_warnings(faces[k])
        return warnings


def lowest_pair_loads(systems: list, solver: HillSolver, solution: MeshSolution) -> np.ndarray | None:
    """Smallest pair normal load N_i (N, He 2.9) along each periodic DTE of ``solution`` at the P table
    positions, (V,); None when the systems have no mesh cycle (they share it: same coefficients)."""
    system = systems[0]
    if system.mesh is None or "dte_m" not in system.outputs:
        return None
    from gearmj.mesh import pair_loads_along

    cycle = system.mesh
    orders = np.arange(solution.terms + 1)
    a, _ = system.outputs["dte_m"]
    rows = solver.coupling.rows
    if np.allclose(rows.T @ (rows @ a), a, rtol=0.0, atol=1e-12 * np.abs(a).max()):
        dte = solution.mesh @ (rows @ a)                                    # the DTE is a mesh coordinate
    else:
        dte = solver.response([solution], orders)[0] @ a                   # D_0..D_N (V, N + 1)
    rate = 1j * np.multiply.outer(solution.frequency, orders) * dte
    delta, delta_rate = (at_positions(c, cycle.positions) for c in (dte, rate))
    roll = np.ascontiguousarray(cycle.roll)
    return np.array([pair_loads_along(cycle.tables, cycle.base_pitch, roll,
                                      np.full(roll.shape, cycle.base_pitch / s.period),
                                      np.ascontiguousarray(x), np.ascontiguousarray(v))[0].min()
                     for s, x, v in zip(systems, delta, delta_rate)])


def lowest_face_loads(systems: list, solver: HillSolver, solution: MeshSolution) -> list[dict[str, float]]:
    """Per system, {mesh: smallest slice line load (N/m)} of its linear 12-DOF helical meshes along the periodic
    orbit of ``solution`` (mean included) at the system's P coefficient samples (:class:`gearmj.system.contact.
    FaceCheck`; empty without such meshes)."""
    if all(s.face is None for s in systems):
        return [{} for _ in systems]
    orders = np.arange(solution.terms + 1)
    q = solver.response([solution], orders)[0]                                   # (V, N + 1, n)
    rate = 1j * np.multiply.outer(solution.frequency, orders)[..., None] * q
    points = systems[0].samples
    w, w_rate = (np.moveaxis(at_positions(np.moveaxis(c, 1, 2), points), 1, 2) for c in (q, rate))
    phase = np.arange(points) / points
    return [{} if s.face is None else s.face.lowest(phase, x, v) for s, x, v in zip(systems, w, w_rate)]


def at_positions(coefficients: np.ndarray, points: int) -> np.ndarray:
    """x(t_j) = c_0 + 2 Re sum_{m=1..N} c_m exp(2 pi i m j / P) at the P sample times (orders folded mod P);
    ``coefficients`` (..., N + 1) -> (..., P)."""
    count = coefficients.shape[-1]
    padded = np.zeros(coefficients.shape[:-1] + (points * -(-count // points),), complex)
    padded[..., 1:count] = coefficients[..., 1:]
    folded = padded.reshape(coefficients.shape[:-1] + (-1, points)).sum(axis=-2)
    return coefficients[..., :1].real + 2.0 * (np.fft.ifft(folded, axis=-1) * points).real
