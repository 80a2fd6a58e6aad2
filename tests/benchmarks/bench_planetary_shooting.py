"""Benchmark: steady-state spectra of a 4-planet set (Lin & Parker model with PEM/LTCA meshes, Coulomb
friction, sequential phasing 29/25/79), shooting vs time integration to steady state, same RK4 and step,
at equal accuracy (1e-4 relative on mesh orders 1-5). Interleaved timing: at every speed the two methods
run back to back, in alternating order. Prints the ratio and both methods' errors.

The baseline takes its fastest correct path: it starts from the static deflection of the averaged system
(not from rest) and stops as soon as the spectrum of the last period changes by less than 1e-4 / 30.

The shooting here is phase A's standalone dense periodic form over the whole period (no cyclic symmetry, no Magnus
map; 1.50x at load 2.5 on 2026-12-16). The engine's path for a set (shooting over T/N with the Magnus start, the
issue's 100x goal) is measured by bench_planetary_train_shooting.py.

    python tests/benchmarks/bench_planetary_shooting.py [--speeds 24] [--rpm 500:6000]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time

import numpy as np

from bench_shooting import by_transient as transient_spectrum, relative_error   # sibling benchmark script
from gearmj.analysis.spectra import mesh_order_amplitudes
from gearmj.lumped.integrate import Trajectory, static_state, step_size
from gearmj.lumped.modal import highest_natural_frequency
from gearmj.lumped.run import evaluate_outputs
from gearmj.lumped.shooting import periodic_steady_state
from gearmj.planetary.examples import example_set
from gearmj.planetary.system import planetary_system

ORDERS = 5
OUTPUTS = ("sun_x_m", "sun_y_m", "ring_u_m", "sun_planet1_m", "ring_planet1_m")
TOLERANCE = 1e-4   # the stopping rule of bench_shooting.by_transient uses its own TOLERANCE, the same value
STEPS_PER_NATURAL_PERIOD = 40


def spectra(system, trajectory):
    outputs = evaluate_outputs(system, trajectory)
    return np.array([mesh_order_amplitudes(outputs[name], 1, ORDERS) for name in OUTPUTS])


def by_shooting(system, steps):
    trajectory = periodic_steady_state(system, steps).trajectory
    return spectra(system, Trajectory(trajectory.time[:-1], trajectory.q[:-1], trajectory.q_rate[:-1]))


def by_transient(system, steps, max_cycles=5000):
    """Time integration from the static state until the last period's spectrum settles (bench_shooting's rule)."""
    q0, v0 = static_state(system)
    return transient_spectrum(system, steps, max_cycles=max_cycles, spectrum=spectra, start=np.concatenate([q0, v0]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=24)
    parser.add_argument("--rpm", default="500:6000", help="sun speed range, rpm")
    args = parser.parse_args()
    low, high = (float(v) for v in args.rpm.split(":"))
    base = example_set(planets=4, sun_teeth=29, planet_teeth=25, ring_teeth=79)
    systems = []
    for rpm in np.linspace(low, high, args.speeds):
        operating = dataclasses.replace(base.operating, sun_speed=rpm * math.pi / 30)
        systems.append(planetary_system(dataclasses.replace(base, operating=operating)).system)
    f_max = highest_natural_frequency(systems[0])
    steps = [step_size(s, math.ceil(STEPS_PER_NATURAL_PERIOD * f_max * s.period))[0] for s in systems]
    by_shooting(systems[0], steps[0]), by_transient(systems[0], steps[0], max_cycles=10)   # compile first

    t_shoot = t_time = 0.0
    shot, transient, cycles = [], [], []
    for index, (system, count) in enumerate(zip(systems, steps)):
        order = (0, 1) if index % 2 == 0 else (1, 0)
        for which in order:
            start = time.perf_counter()
            if which == 0:
                shot.append(by_shooting(system, count))
                t_shoot += time.perf_counter() - start
            else:
                spectrum, used = by_transient(system, count)
                t_time += time.perf_counter() - start
                transient.append(spectrum)
                cycles.append(used)
    refined = [by_shooting(s, 2 * n) for s, n in zip(systems, steps)]
    shooting_error = max(relative_error(a, b) for a, b in zip(shot, refined))
    transient_error = max(relative_error(a, b) for a, b in zip(transient, refined))
    difference = max(relative_error(a, b) for a, b in zip(transient, shot))
    print(f"4-planet set 29/25/79, {args.speeds} sun speeds {low:g}-{high:g} rpm, {systems[0].size} DOF, "
          f"orders 1-{ORDERS} of {', '.join(OUTPUTS)}")
    print(f"RK4: {STEPS_PER_NATURAL_PERIOD} steps per period of the highest natural frequency {f_max:.0f} Hz "
          f"({min(steps)}-{max(steps)} steps per mesh cycle)")
    print(f"shooting:                        {t_shoot:8.3f} s ({t_shoot / args.speeds * 1e3:.1f} ms per speed)")
    print(f"time integration to steady state: {t_time:8.3f} s (cycles: median {np.median(cycles):.0f}, "
          f"max {max(cycles)})")
    print(f"ratio time integration / shooting: {t_time / t_shoot:.2f}x")
    print(f"max relative harmonic error vs shooting at half the step: shooting {shooting_error:.2e}, "
          f"time integration {transient_error:.2e} (target {TOLERANCE:g}; both are the RK4 step's error)")
    print(f"time integration vs shooting at the same step (what is left of the transient): {difference:.2e}")


if __name__ == "__main__":
    main()
