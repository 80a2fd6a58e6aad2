"""Mesh-order spectra over an integer number of mesh periods (DESIGN.md, Results).

Harmonics are complex and one-sided: an output y(t) = mean + sum_k Re(c_k exp(i k w_m t)) has the harmonic
c_k = a_k exp(i phi_k) at mesh order k (amplitude a_k, phase phi_k of a_k cos(k w_m t + phi_k)).
:func:`mesh_harmonics` refers the phase to t = 0, where the mesh cycle starts (roll distance s = 0 of the
nominal kinematics), whatever time the analysed record starts at.
"""

from __future__ import annotations

import numpy as np

from gearmj.errors import ModelError
from gearmj.stiffness.result import complex_harmonics


def mesh_order_harmonics(samples: np.ndarray, periods: int, orders: int) -> np.ndarray:
    """Complex harmonics of mesh orders 1..``orders`` of a signal sampled uniformly over ``periods`` mesh periods,
    the phase referred to the first sample.

    The last axis holds ``periods * P`` samples (no repeated end point). The DFT bin of order k over m
    periods equals the order-k bin of the period-averaged signal, so the spectrum is taken of the
    mean period: leakage-free, and non-integer orders (transient residue) are rejected.
    """
    samples = np.asarray(samples, dtype=float)
    count = samples.shape[-1]
    if periods < 1 or count % periods:
        raise ModelError(f"{count} samples do not cover an integer number of {periods} mesh periods.")
    mean_period = samples.reshape(samples.shape[:-1] + (periods, count // periods)).mean(axis=-2)
    return complex_harmonics(mean_period, orders)


def mesh_order_amplitudes(samples: np.ndarray, periods: int, orders: int) -> np.ndarray:
    """Amplitudes of mesh orders 1..``orders`` (the moduli of :func:`mesh_order_harmonics`)."""
    return np.abs(mesh_order_harmonics(samples, periods, orders))


def order_harmonics(samples: np.ndarray, cycles: int, orders: int) -> np.ndarray:
    """Complex harmonics of mesh orders 1..``orders`` of a signal sampled uniformly over exactly ``cycles`` mesh cycles
    whose sample count need not be a multiple of ``cycles`` (a mesh of a train over the common period): DFT bins
    k * cycles of the whole record, phase at the first sample; as :func:`mesh_order_harmonics` when it is a
    multiple."""
    samples = np.asarray(samples, dtype=float)
    count = samples.shape[-1]
    if count % cycles == 0:
        return mesh_order_harmonics(samples, cycles, orders)
    spectrum = np.fft.rfft(samples, axis=-1) / count
    bins = cycles * np.arange(1, orders + 1)
    harmonics = np.zeros(samples.shape[:-1] + (orders,), complex)
    inside = bins <= count // 2
    harmonics[..., inside] = 2.0 * spectrum[..., bins[inside]]
    if count % 2 == 0 and np.any(bins == count // 2):  # the Nyquist bin holds the whole cosine
        harmonics[..., bins == count // 2] /= 2.0
    return harmonics


def resampled_periods(time: np.ndarray, values: np.ndarray, period: float, per_period: int) -> tuple[np.ndarray, int]:
    """The last whole periods of ``values`` (recorded at ``time``) resampled linearly onto ``per_period`` points per
    ``period``, ending at the last sample: a record for :func:`mesh_order_harmonics` of a mesh whose period is not a
    multiple of the step. Returns (samples, periods)."""
    periods = int((time[-1] - time[0]) / period + 1e-9)
    if periods < 1:
        raise ModelError(f"the record ({time[-1] - time[0]:.4g} s) is shorter than one mesh period ({period:.4g} s).")
    return np.interp(_resampled_grid(time, period, per_period, periods), time, values), periods


def _resampled_grid(time: np.ndarray, period: float, per_period: int, periods: int) -> np.ndarray:
    return time[-1] - periods * period + (np.arange(periods * per_period) + 1) * (period / per_period)


def mesh_harmonics(time: np.ndarray, outputs: dict[str, np.ndarray], meshes: list[tuple[str, float, int]],
                   periods: int | None, orders: int, per_period: int) -> dict:
    """Complex harmonics of every output at mesh orders 1..``orders`` of every mesh, phases referred to t = 0.

    ``meshes``: (name, mesh period in s, mesh cycles in the common period). ``periods``: whole common periods in
    the record (spectra exact, :func:`order_harmonics`), or None without a common period (each mesh over its own
    last whole periods, :func:`resampled_periods` with ``per_period`` points). One mesh: {output: harmonics};
    several: {mesh: {output: harmonics}}.
    """
    result = {}
    stacked = np.array(list(outputs.values()), dtype=float) if periods is not None else None
    for name, period, cycles in meshes:
        if periods is not None:  # every output in one transform (row by row the same numbers as one by one)
            shift = np.exp(-2j * np.pi * np.arange(1, orders + 1) * time[0] / period)
            result[name] = dict(zip(outputs, order_harmonics(stacked, periods * cycles, orders) * shift))
            continue
        count = int((time[-1] - time[0]) / period + 1e-9)
        start = _resampled_grid(time, period, per_period, max(count, 1))[0]
        shift = np.exp(-2j * np.pi * np.arange(1, orders + 1) * start / period)
        spectra = {}
        for output, values in outputs.items():
            record, count = resampled_periods(time, values, period, per_period)
            spectra[output] = mesh_order_harmonics(record, count, orders) * shift
        result[name] = spectra
    return next(iter(result.values())) if len(meshes) == 1 else result



def shaft_order_spectra(outputs: dict[str, np.ndarray], mesh_cycles: int, pinion_teeth: int, harmonics: int) -> dict:
    """The run JSON's ``spectrum``: every output over a steady record of ``mesh_cycles`` cycles of the first mesh (a
    whole number of periods of the response: with manufacturing errors their hunting period) at the shaft orders of
    that mesh's pinion, k z_p / mesh_cycles, up to mesh order ``harmonics`` + 1/2 (the sidebands of the last):
    ``orders``, ``amplitude`` {output: list} (:func:`gearmj.analysis.orders.order_spectrum`) and ``revolutions``."""
    from gearmj.analysis.orders import order_spectrum

    revolutions = mesh_cycles / pinion_teeth
    amplitude, orders = {}, np.zeros(0)
    for name, values in outputs.items():
        spectrum = order_spectrum(values, revolutions, (harmonics + 0.5) * pinion_teeth)
        orders, amplitude[name] = spectrum.orders, spectrum.amplitude.tolist()
    return {"orders": orders.tolist(), "amplitude": amplitude, "revolutions": revolutions}
