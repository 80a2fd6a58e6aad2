"""Harmonic balance of periodic gear systems (He Ch. 4) and the sub-harmonic instability determinant.

* :func:`balance`, :func:`output_harmonics` -- multi-term HBM / Hill's method on any ``PeriodicSystem``
  (He 4.14-4.15 for n DOF) with the number of Fourier terms chosen for a tolerance
  (:mod:`gearmj.hbm.adaptive`), solved through the low-rank mesh coupling (:mod:`gearmj.hbm.lowrank`);
  :func:`spectra` -- its period-free part, shared by systems that differ in period only; :func:`solve` --
  the balance with a fixed number of terms;
* :func:`harmonic_sweep`, :func:`sweep_harmonics` -- mesh-order amplitudes of the named outputs over a
  sweep, the entry point of ``gearmj sweep --method hbm``; :mod:`gearmj.hbm.choice` -- shooting or HBM by
  predicted cost (``--method auto``);
* :func:`determinant` -- normalised sub-harmonic determinant |K_u| (He 4.16-4.17); :func:`instability_signs`
  -- signs of the T and 2T Hill determinants (a real Floquet multiplier beyond +1 or -1);
* :mod:`gearmj.hbm.sdof` -- He's two-pair Coulomb form of the SDOF model (He 4.2-4.6; the general SDOF
  system is ``gearmj.lumped.assemble(model, 1)``); :mod:`gearmj.hbm.direct` -- He's one-term
  and direct multi-term HBM (He 4.3.1-4.3.2); :mod:`gearmj.hbm.extension` -- He's transfer-function
  extension to 6 DOF (He 4.18-4.24).

A "system" is a ``gearmj.lumped.PeriodicSystem`` (``gearmj.lumped.assemble(model, dof)``, or built
from arrays).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from gearmj.blas import single_blas_thread
from gearmj.errors import AssumptionWarning, ModelError
from gearmj.hbm.adaptive import AdaptiveBalance, Balance, BalanceOptions
from gearmj.hbm.hill import CoefficientSpectra, HarmonicSolution
from gearmj.hbm.lowrank import HillSolver, MeshCoupling

#: values of a sweep solved together (vectorised) while they share their coefficients
BATCH = 64

__all__ = ["Balance", "BalanceOptions", "HarmonicSolution", "HarmonicSweep", "CoefficientSpectra", "spectra",
           "balance", "solve", "output_harmonics", "harmonic_sweep", "sweep_harmonics", "sweep_complex_harmonics", "output_complex_harmonics",
           "instability_signs",
           "determinant"]


def spectra(system) -> HillSolver:
    """The period-free part of the harmonic balance of ``system``: the mean system, its low-rank mesh coupling
    and their coefficient DFTs (:mod:`gearmj.hbm.lowrank`), gathered arrays cached as they are needed.
    Systems that differ in period only share it (a speed sweep with speed-independent friction)."""
    return HillSolver(MeshCoupling.of(system))


@single_blas_thread
def balance(system, orders: int, options: BalanceOptions = BalanceOptions(),
            coefficients: HillSolver | None = None) -> Balance:
    """Harmonics 1..``orders`` of every output of ``system`` with their error estimate, the Fourier terms chosen
    for ``options.tolerance`` (:mod:`gearmj.hbm.adaptive`); ``coefficients`` = :func:`spectra` of a system with
    the same samples, when already known."""
    return AdaptiveBalance(system, orders, options, coefficients).balance(system)


@single_blas_thread
def solve(system, harmonics: int) -> HarmonicSolution:
    """Periodic steady state of ``system`` with mesh orders -N..N, N = ``harmonics`` fixed (He 4.15)."""
    if not 1 <= harmonics <= BalanceOptions.max_terms:
        raise ModelError(f"harmonics = {harmonics} is out of range; the harmonic balance takes between 1 and "
                         f"{BalanceOptions.max_terms} terms.")
    solver = spectra(system)
    solution, _, _ = solver.solve(2.0 * np.pi / system.period, harmonics)
    q = solver.response([solution], np.arange(harmonics + 1))[0, 0]
    orders = np.arange(-harmonics, harmonics + 1, dtype=float)
    return HarmonicSolution(float(solution.frequency[0]), orders, np.concatenate([np.conj(q[:0:-1]), q]))


def output_complex_harmonics(system, harmonics: int, coefficients: HillSolver | None = None,
                             options: BalanceOptions = BalanceOptions()) -> dict[str, np.ndarray]:
    """Complex harmonics a_k exp(i phi_k) of every named output of ``system`` at mesh orders 1..K, K =
    ``harmonics`` (:meth:`gearmj.hbm.adaptive.Balance.complex_harmonics`), by HBM with the terms chosen for
    ``options.tolerance`` (:func:`balance`); its warnings (instability, tooth separation, no convergence) are raised
    as :class:`gearmj.AssumptionWarning`."""
    result = balance(system, harmonics, options, coefficients)
    for message in result.warnings:
        warnings.warn(f"harmonic balance at mesh frequency {result.frequency / (2 * np.pi):.6g} Hz: {message}",
                      AssumptionWarning, stacklevel=2)
    return result.complex_harmonics()


def output_harmonics(system, harmonics: int, coefficients: HillSolver | None = None,
                     options: BalanceOptions = BalanceOptions()) -> dict[str, np.ndarray]:
    """Amplitudes of :func:`output_complex_harmonics`."""
    return {name: np.abs(c) for name, c in output_complex_harmonics(system, harmonics, coefficients, options).items()}


def same_coefficients(a, b) -> bool:
    """True when two systems have identical sampled M, C(t), K(t), F(t) (they may differ in period)."""
    return all(np.array_equal(getattr(a, f), getattr(b, f)) for f in ("mass", "stiffness", "damping", "force"))


@dataclass(frozen=True)
class HarmonicSweep:
    """HBM over a sweep: complex Y_1..Y_K per output and value, the terms and error estimate per value."""

    values: np.ndarray
    coefficients: dict[str, np.ndarray]     # (len(values), K) complex; amplitudes are 2 |Y_k|
    terms: np.ndarray
    error_estimate: np.ndarray
    messages: list[list[str]]               # per value: instability, tooth or face separation, no convergence

    @property
    def warnings(self) -> list[str]:
        """Every value's messages as "value = v: message" (v in SI)."""
        return [f"value = {value:.6g}: {message}" for value, found in zip(self.values, self.messages)
                for message in found]

    @property
    def complex_harmonics(self) -> dict[str, np.ndarray]:
        """a_k exp(i phi_k) = 2 Y_k, (len(values), K) per output (:meth:`Balance.complex_harmonics`)."""
        return {name: 2.0 * c for name, c in self.coefficients.items()}

    @property
    def harmonics(self) -> dict[str, np.ndarray]:
        """Amplitudes (len(values), K) of mesh orders 1..K per output."""
        return {name: np.abs(c) for name, c in self.complex_harmonics.items()}


@single_blas_thread
def harmonic_sweep(build_system: Callable[[float], object], values: Iterable[float], orders: int,
                   options: BalanceOptions = BalanceOptions(), progress: bool = False) -> HarmonicSweep:
    """Adaptive HBM at every value; ``build_system(value)`` returns the ``PeriodicSystem`` there.

    Consecutive systems that share their sampled coefficients (a speed sweep with speed-independent friction
    changes the period only) share the coupling split, its DFTs and gathered arrays, and are solved in
    batches of up to BATCH values at once (:meth:`gearmj.hbm.adaptive.AdaptiveBalance.balances`).
    """
    from tqdm import tqdm

    values = np.asarray(list(values), dtype=float)
    results: list[Balance] = []
    adaptive = None
    with tqdm(total=len(values), disable=not progress, desc="hbm sweep", unit="pt") as bar:
        for batch in _batches((build_system(value) for value in values), BATCH):
            if adaptive is None or not same_coefficients(batch[0], reference):
                adaptive, reference = AdaptiveBalance(batch[0], orders, options), batch[0]
            results += adaptive.balances(batch)
            bar.update(len(batch))
    table = {name: np.array([r.coefficients[name] for r in results]) for name in results[0].coefficients}
    return HarmonicSweep(values, table, np.array([r.terms for r in results]),
                         np.array([r.error_estimate for r in results]), [list(r.warnings) for r in results])


def _batches(systems: Iterable, size: int):
    """Runs of at most ``size`` consecutive systems with the same sampled coefficients."""
    batch: list = []
    for system in systems:
        if batch and (len(batch) == size or not same_coefficients(system, batch[0])):
            yield batch
            batch = []
        batch.append(system)
    if batch:
        yield batch


def sweep_harmonics(build_system: Callable[[float], object], values: Iterable[float], harmonics: int,
                    progress: bool = False, options: BalanceOptions = BalanceOptions()) -> dict[str, np.ndarray]:
    """HBM harmonics over a sweep: ``{output name: array (len(values), harmonics)}`` of amplitudes.

    ``harmonics`` is K, the number of mesh orders reported; the number of terms balanced is chosen per value
    for ``options.tolerance`` (:func:`harmonic_sweep`). Runs that leave the model's assumptions (tooth
    separation, parametric instability, no convergence) raise one :class:`gearmj.AssumptionWarning` per kind.
    Used by ``gearmj sweep --method hbm``.
    """
    table = sweep_complex_harmonics(build_system, values, harmonics, progress, options)
    return {name: np.abs(c) for name, c in table.items()}


def sweep_complex_harmonics(build_system: Callable[[float], object], values: Iterable[float], harmonics: int,
                            progress: bool = False, options: BalanceOptions = BalanceOptions()
                            ) -> dict[str, np.ndarray]:
    """:func:`sweep_harmonics` with the phases: ``{output name: complex array (len(values), harmonics)}``."""
    result = harmonic_sweep(build_system, values, harmonics, options, progress)
    for message in summarise(result.warnings, len(result.values)):
        warnings.warn(message, AssumptionWarning, stacklevel=3)
    return result.complex_harmonics


def summarise(messages: list[str], count: int) -> list[str]:
    """One line per kind of "value = v: kind: detail" message: how many values, the first one in full."""
    kinds: dict[str, list[str]] = {}
    for message in messages:
        kinds.setdefault(message.split(": ")[1], []).append(message)
    return [f"harmonic balance sweep, {len(found)} of {count} values: {found[0]}" for found in kinds.values()]


@single_blas_thread
def instability_signs(system, terms: int = 16) -> tuple[float, float]:
    """Signs of the Hill determinants of ``system`` with ``terms`` orders: (T-periodic, sub-harmonic 2T).

    -1 in the first: an odd number of real Floquet multipliers above +1; in the second: below -1
    (:mod:`gearmj.hbm.lowrank`). Complex multipliers leaving the unit circle change neither sign.
    """
    solver = spectra(system)
    frequency = 2.0 * np.pi / system.period
    _, _, sign = solver.solve(frequency, terms)
    return float(sign[0]), float(solver.subharmonic_sign(frequency, terms)[0])


@single_blas_thread
def determinant(system, terms: int = 2) -> float:
    """Normalised sub-harmonic determinant |K_u| of ``system`` (He 4.16-4.17); zero at period doubling."""
    spectra_ = CoefficientSpectra.of(system.mass, system.damping, system.stiffness, system.force)
    return spectra_.subharmonic_determinant(system.period, terms)
