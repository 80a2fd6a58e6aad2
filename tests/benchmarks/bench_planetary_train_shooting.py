"""Benchmark: steady state of a four-planet set through the train path, shooting (full period by the kernel and by
the dense form, and with the set's cyclic symmetry) against time integration to steady state (from the static deflection, and from a better start), the same
compiled RK4 kernel and step, at equal accuracy, interleaved per speed.

The set is ``models/planetary_set.toml`` with the sequentially phased 29/25/79 teeth (phase A's benchmark set,
here with the train's frame terms and the rigid-rotation hold), 24 sun speeds, mesh orders 1-5 of five outputs. The
time integration stops when the last period's spectrum changes by less than 1e-4 / 30 between two periods five
cycles apart (bench_shooting's rule). Better starts of the time integration: the quasi-static periodic state at
t = 0 (K(0)^-1 F(0), at rest about the nominal motion), and the previous speed's periodic state (a sweep's
continuation, the fastest baseline). The engine row is the sweep's path: ``steady_state`` with the reduction of the
first speed shared by all (as :func:`gearmj.lumped.sweep.sweep` does for a set), its first computation timed. Prints
the times, the ratios (overall and per band of speeds, with the load average) and every method's error against
shooting at half the step.

    python tests/benchmarks/bench_planetary_train_shooting.py [--speeds 24] [--rpm 500:6000] [--quick]

``--quick`` leaves out the slow full-period rows (kernel and dense shooting) and the two slower baselines.

Without ``--quick`` a second pass times, interleaved per speed with the engine again, time integration of one fixed
length for every speed (the sweep's longest settling from the static state, in cycles): the dissertation's method of
one transient length for a sweep, the baseline of the pairs' ratio in ``bench_shooting.py``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from gearmj.analysis.spectra import mesh_order_amplitudes
from gearmj.lumped.kernel import kernel_system, propagate
from gearmj.lumped.assembly import periodic_system
from gearmj.lumped.integrate import Trajectory
from gearmj.lumped.orbit import periodic_orbit, steady_state
from gearmj.lumped.shooting import periodic_steady_state
from gearmj.lumped.symmetry import cyclic_orbit
from gearmj.lumped.sweep import train_builder
from gearmj.model.loader import load_train
from gearmj.system import StartState, reduction, static_state
from gearmj.system.matrices import matrices_at
from gearmj.system.timestep import highest_natural_frequency

ROOT = Path(__file__).resolve().parents[2]
SEQUENTIAL = ["planetary.stage.sun.teeth=29", "planetary.stage.planet.teeth=25", "planetary.stage.ring.teeth=79"]
OUTPUTS = ("stage_sun_fx_n", "stage_ring_fx_n", "stage_sun_planet1_dte_m", "stage_ring_planet1_dte_m",
           "stage_planet1_pin_fr_n")
ORDERS, TOLERANCE, CHUNK = 5, 1e-4, 5
STEPS_PER_NATURAL_PERIOD = 40


def spectra(system, q: np.ndarray, q_rate: np.ndarray) -> np.ndarray:
    """(outputs, orders) amplitudes over one period (the record without its end point)."""
    rows = [system.outputs[name] for name in OUTPUTS]
    return np.array([mesh_order_amplitudes(q @ a + q_rate @ b, 1, ORDERS) for a, b in rows])


def relative_error(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b).max(axis=1) / np.abs(b).max(axis=1)))


def by_shooting(system, steps: int, how: str = "kernel", basis=None):
    """Shooting over the period by the compiled kernel (the engine's path for trains without symmetry), its dense
    periodic form, with the cyclic symmetry by exact columns, or the engine's path (``steady_state``: the cyclic
    symmetry with the Magnus start and correction) with a ready reduction ``basis``."""
    if how == "dense":
        steady = periodic_steady_state(periodic_system(system), steps)
        expansion = reduction(system).expansion
        trajectory = Trajectory(steady.trajectory.time, steady.trajectory.q @ expansion.T,
                                steady.trajectory.q_rate @ expansion.T)
    else:
        orbit = {"symmetric": lambda: cyclic_orbit(system, steps, preconditioned=False),
                 "krylov": lambda: steady_state(system, steps, basis=basis)}.get(how)
        trajectory = (orbit() if orbit else full_orbit(system, steps)).trajectory
    return spectra(system, trajectory.q[:-1], trajectory.q_rate[:-1]), trajectory


def full_orbit(system, steps: int):
    """The kernel's shooting over the whole period (what the engine does without the symmetry)."""
    return periodic_orbit(kernel_system(system), reduction(system), steps, system.period.period)


def by_transient(system, steps: int, start: StartState, max_cycles: int = 3000, fixed: bool = False):
    """Time integration from ``start`` until the last period's spectrum settles (module docstring), or for
    ``max_cycles`` cycles whatever it does (``fixed``)."""
    kernel, n = kernel_system(system), system.size
    h = system.period.period / steps
    z = np.concatenate([start.q, start.q_rate])[None, :]
    previous, cycles, t = None, 0, 0.0
    while cycles < max_cycles:
        z = propagate(kernel, z, np.ones(1), (CHUNK - 1) * steps, h, t, (CHUNK - 1) * steps)[-1]
        t += (CHUNK - 1) * steps * h
        last = propagate(kernel, z, np.ones(1), steps, h, t, 1)[:, 0]
        z, t, cycles = last[-1][None, :], t + steps * h, cycles + CHUNK
        current = spectra(system, last[:-1, :n], last[:-1, n:])
        if not fixed and previous is not None and relative_error(current, previous) < TOLERANCE / 30:
            return current, cycles
        previous = current
    return current, cycles


def quasi_static_start(system) -> StartState:
    """K(0) q = F(0) on the relative coordinates (the quasi-static periodic state at t = 0), at rest."""
    basis = reduction(system)
    stiffness, _, force = (a[0] for a in matrices_at(system, np.zeros(1)))
    e = basis.expansion
    return StartState(e @ np.linalg.solve(e.T @ stiffness @ e, e.T @ force), np.zeros(system.size))


def main() -> None:
    warnings.simplefilter("ignore")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=24)
    parser.add_argument("--rpm", default="500:6000", help="sun speed range, rpm")
    parser.add_argument("--quick", action="store_true", help="the engine row against the fastest baseline only")
    args = parser.parse_args()
    low, high = (float(v) for v in args.rpm.split(":"))
    train = load_train(ROOT / "models" / "planetary_set.toml", SEQUENTIAL)
    build = train_builder(train, "speed")
    speeds = np.linspace(low, high, args.speeds)
    systems = [build(rpm * math.pi / 30) for rpm in speeds]
    f_max = highest_natural_frequency(systems[0])
    count = train.planetary["stage"].planets * systems[0].meshes[0].cycle.positions
    steps = [count * math.ceil(STEPS_PER_NATURAL_PERIOD * f_max * s.period.period / count) for s in systems]
    by_shooting(systems[0], steps[0], "symmetric"), by_transient(systems[0], steps[0], static_state(systems[0]), 10)
    by_shooting(systems[0], steps[0], "krylov", reduction(systems[0]))
    methods = ("krylov", "previous") if args.quick else (
        "shooting", "dense", "symmetric", "krylov", "static", "quasi-static", "previous")
    if not args.quick:
        by_shooting(systems[0], steps[0], "dense")
    times = {key: np.zeros(len(systems)) for key in methods}
    results = {key: [] for key in methods}
    cycles = {key: [] for key in ("static", "quasi-static", "previous") if key in methods}
    previous_start, basis, loads = None, None, []
    for index, (system, count) in enumerate(zip(systems, steps)):
        order = list(methods) if index % 2 == 0 else list(methods)[::-1]
        for method in order:
            begin = time.perf_counter()
            if method == "krylov":
                basis = reduction(system) if basis is None else basis   # the sweep's shared reduction
                spectrum, orbit = by_shooting(system, count, method, basis)
            elif method in ("shooting", "dense", "symmetric"):
                spectrum, _ = by_shooting(system, count, method)
            else:
                start = {"static": static_state(system), "quasi-static": quasi_static_start(system),
                         "previous": previous_start or static_state(system)}[method]
                spectrum, used = by_transient(system, count, start)
                cycles[method].append(used)
            times[method][index] = time.perf_counter() - begin
            results[method].append(spectrum)
        previous_start = StartState(orbit.q[0], orbit.q_rate[0])
        loads.append(os.getloadavg()[0])
    fixed = None if args.quick else fixed_length_pass(systems, steps, max(cycles["static"]), basis)
    refined = [by_shooting(s, 2 * n)[0] for s, n in zip(systems, steps)]
    errors = {key: [relative_error(a, b) for a, b in zip(values, refined)] for key, values in results.items()}
    print(f"four-planet set 29/25/79 through the train path, {args.speeds} sun speeds {low:g}-{high:g} rpm, "
          f"{systems[0].size} coordinates, orders 1-{ORDERS} of {', '.join(OUTPUTS)}")
    print(f"RK4: {STEPS_PER_NATURAL_PERIOD} steps per period of the highest natural frequency {f_max:.0f} Hz "
          f"({min(steps)}-{max(steps)} steps per mesh cycle)")
    labels = {"shooting": "shooting (full period, kernel)", "dense": "shooting (full period, dense form)",
              "symmetric": "shooting (cyclic symmetry, T/N, exact columns)",
              "krylov": "engine: T/N, Magnus start + correction",
              "static": "time integration from the static state", "quasi-static": "time from the quasi-static state",
              "previous": "time from the previous speed's orbit"}
    for key in methods:
        extra = f"  cycles median {np.median(cycles[key]):.0f}, max {max(cycles[key])}" if key in cycles else ""
        print(f"  {labels[key]:48s} {times[key].sum():7.3f} s   error {max(errors[key]):.2e}{extra}")
    for base in cycles:
        rows = ", ".join(f"{m} {times[base].sum() / times[m].sum():.1f}x" for m in methods if m not in cycles)
        print(f"ratio time ({base}) / shooting: {rows}   (load {min(loads):.1f}-{max(loads):.1f})")
    if fixed is not None:
        engine, transient, spectra_fixed, loads_fixed, length = fixed
        error = max(relative_error(a, b) for a, b in zip(spectra_fixed, refined))
        print(f"  second pass: time integration of one fixed length ({length} cycles from the static state, the "
              f"sweep's longest) {transient.sum():.3f} s   error {error:.2e}; engine again {engine.sum():.3f} s")
        print(f"ratio fixed-length time / engine (bench_shooting's baseline for pairs): "
              f"{transient.sum() / engine.sum():.1f}x   (load {min(loads_fixed):.1f}-{max(loads_fixed):.1f})")
    print("per band (fastest baseline / engine, errors engine / baseline, load):")
    for band in np.array_split(np.arange(len(systems)), 3):
        ratio = times["previous"][band].sum() / times["krylov"][band].sum()
        print(f"  {speeds[band[0]]:5.0f}-{speeds[band[-1]]:5.0f} rpm: {ratio:6.1f}x  "
              f"({times['krylov'][band].sum() / len(band) * 1e3:.1f} ms vs "
              f"{times['previous'][band].sum() / len(band) * 1e3:.0f} ms per speed)  errors "
              f"{max(errors['krylov'][i] for i in band):.2e} / {max(errors['previous'][i] for i in band):.2e}  "
              f"load {min(loads[i] for i in band):.1f}-{max(loads[i] for i in band):.1f}")


def fixed_length_pass(systems, steps, length: int, basis):
    """(engine times, fixed-length transient times, their spectra, loads, length): every speed's time integration
    from the static state for ``length`` cycles, interleaved with the engine's solve of the same speed."""
    engine, transient = np.zeros(len(systems)), np.zeros(len(systems))
    spectra_fixed, loads = [], []
    for index, (system, count) in enumerate(zip(systems, steps)):
        for method in ("engine", "fixed") if index % 2 == 0 else ("fixed", "engine"):
            begin = time.perf_counter()
            if method == "engine":
                by_shooting(system, count, "krylov", basis)
                engine[index] = time.perf_counter() - begin
            else:
                spectra_fixed.append(by_transient(system, count, static_state(system), length, fixed=True)[0])
                transient[index] = time.perf_counter() - begin
        loads.append(os.getloadavg()[0])
    return engine, transient, spectra_fixed, loads, length


if __name__ == "__main__":
    sys.exit(main())
