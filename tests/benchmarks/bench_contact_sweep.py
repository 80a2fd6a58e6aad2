"""Benchmark: a 200-speed up-and-down sweep of He's Example II-B with contact loss (unilateral mesh law),
by nonsmooth shooting and by harmonic-balance continuation, against brute-force time integration to steady
state (each speed from the previous speed's end state, the same event-located RK4 and step, 8 periods per
compiled call, stopped when the extrapolated period-to-period change is below a tolerance), at equal accuracy.

Accuracy: the RMS of the DTE at every speed of both sweeps against a reference (shooting with twice the steps
and tolerance 1e-12); the values adjacent to a jump are compared only when both land on the same branch (a
method that jumps one speed earlier is reported in its jump speeds instead). Timing: interleaved pairs (each
method once per round, rounds repeated), the best round of each printed, in wall-clock time and in the process's
CPU time (the machine is shared: the CPU time is the less load-dependent measure), with the load average.

    python tests/benchmarks/bench_contact_sweep.py [--dof 1|6] [--speeds 200] [--rounds 2]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from gearmj.model import load_model  # noqa: E402
from gearmj.nonlinear.continuation import ContinuationOptions  # noqa: E402
from gearmj.nonlinear.gear import gear_contact_model  # noqa: E402
from gearmj.nonlinear.response import continued_response, sweeps_from_response  # noqa: E402
from gearmj.nonlinear.sweep import shooting_sweep, time_sweep  # noqa: E402
from gearmj.nonlinear.system import static_state  # noqa: E402

OUTPUT = "dte_m"


def jump_speeds(values, amplitude):
    """Speeds bracketing the largest jump of a sweep (between consecutive values)."""
    index = int(np.argmax(np.abs(np.diff(amplitude))))
    return values[index], values[index + 1]


def errors(result, reference, values):
    """Max relative RMS error over the speeds where both are on the same branch (within 20 %)."""
    worst = 0.0
    for direction in ("up", "down"):
        a, b = np.asarray(result[direction]), np.asarray(reference[direction])
        same = np.abs(a - b) < 0.2 * np.abs(b)
        if not same.any():
            return float("nan")
        worst = max(worst, float(np.max(np.abs(a[same] - b[same]) / np.abs(b[same]))))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dof", type=int, default=1)
    parser.add_argument("--speeds", type=int, default=200)
    parser.add_argument("--rpm", default="6500:9500")
    parser.add_argument("--torque", default="200 lbf*in")
    parser.add_argument("--zeta", type=float, default=0.1)
    parser.add_argument("--steps", type=int, default=256)
    parser.add_argument("--harmonics", type=int, default=20)
    parser.add_argument("--time-tolerance", type=float, default=1e-7)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    model = load_model(ROOT / "models" / "nasa_spur_tip_relief.toml",
                       overrides=[f"operating.torque={args.torque}", f"damping.mesh_ratio={args.zeta}"])
    gear = gear_contact_model(model, args.dof, "unilateral")
    low, high = (float(v) for v in args.rpm.split(":"))
    rpm = np.linspace(low, high, args.speeds)
    start = static_state(gear.system)

    def build(r):
        return gear.at_speed(r * math.pi / 30)

    def mesh_omega(r):
        return 2 * math.pi / gear.period(r * math.pi / 30)

    def by_shooting(steps=args.steps, tolerance=1e-9):
        sweeps = shooting_sweep(build, rpm, steps, start, "both", outputs=[OUTPUT], tolerance=tolerance)
        return {d: sweeps[d].measure(OUTPUT) for d in sweeps}

    def by_time():
        sweeps = time_sweep(build, rpm, args.steps, start, "both", outputs=[OUTPUT], tolerance=args.time_tolerance)
        by_time.periods = sum(sum(b.periods_run) for b in sweeps.values())
        return {d: sweeps[d].measure(OUTPUT) for d in sweeps}

    def by_continuation():
        scale = float(np.abs(gear.system.force).max())
        response = continued_response(gear.system, mesh_omega(low), mesh_omega(high), args.harmonics, OUTPUT,
                                      samples=16 * args.harmonics, steps=args.steps,
                                      options=ContinuationOptions(step=0.02, max_step=0.05, residual_scale=scale))
        by_continuation.response = response
        return sweeps_from_response(response, np.array([mesh_omega(r) for r in rpm]))

    reference = by_shooting(2 * args.steps, 1e-12)
    for method in (by_shooting, by_time, by_continuation):       # compile and warm outside the clock
        method()
    best = {name: math.inf for name in ("shooting", "time", "continuation")}
    best_cpu = dict(best)
    ratios, cpu_ratios = [], []
    for round_ in range(args.rounds):
        seconds, cpu = {}, {}
        for name, method in (("shooting", by_shooting), ("time", by_time), ("continuation", by_continuation)):
            began, began_cpu = time.perf_counter(), time.process_time()
            result = method()
            seconds[name], cpu[name] = time.perf_counter() - began, time.process_time() - began_cpu
            best[name] = min(best[name], seconds[name])
            best_cpu[name] = min(best_cpu[name], cpu[name])
            if name == "shooting":
                shot = result
            elif name == "time":
                timed = result
            else:
                continued = result
        ratios.append(seconds["time"] / seconds["shooting"])
        cpu_ratios.append(cpu["time"] / cpu["shooting"])
        print(f"round {round_ + 1}: shooting {seconds['shooting']:.3f} s (CPU {cpu['shooting']:.3f} s), brute force "
              f"{seconds['time']:.3f} s (CPU {cpu['time']:.3f} s), continuation {seconds['continuation']:.3f} s; "
              f"shooting speed-up {ratios[-1]:.1f}x wall, {cpu_ratios[-1]:.1f}x CPU; "
              f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}", flush=True)
    print(f"He Example II-B, {args.dof} DOF, {args.torque}, zeta_m {args.zeta}, unilateral contact; "
          f"{args.speeds} speeds {low:g}-{high:g} rpm up and down; RK4 {args.steps} steps per mesh cycle")
    for name, result, seconds in (("shooting", shot, best["shooting"]), ("continuation", continued,
                                                                        best["continuation"]),
                                  ("time (brute force)", timed, best["time"])):
        up = jump_speeds(rpm, result["up"])
        down = jump_speeds(rpm[::-1], result["down"])
        print(f"{name:20s} {seconds:8.3f} s   max rel. error {errors(result, reference, rpm):.2e}   "
              f"jump up {up[0]:.0f}-{up[1]:.0f} rpm, jump down {down[0]:.0f}-{down[1]:.0f} rpm")
    folds = by_continuation.response.folds / mesh_omega(1.0)
    print(f"continuation folds: {', '.join(f'{f:.1f}' for f in sorted(folds))} rpm "
          f"({args.harmonics} harmonics, {len(by_continuation.response.omega)} branch points with shooting checks)")
    print(f"brute force: {by_time.periods} mesh periods integrated ({by_time.periods / (2 * args.speeds):.1f} per "
          f"speed), stop tolerance {args.time_tolerance:g}")
    print(f"speed-up shooting vs brute force:      {best['time'] / best['shooting']:.1f}x wall, "
          f"{best_cpu['time'] / best_cpu['shooting']:.1f}x CPU (best of each; per round "
          f"{', '.join(f'{r:.1f}x' for r in ratios)} wall, {', '.join(f'{r:.1f}x' for r in cpu_ratios)} CPU)")
    print(f"speed-up continuation vs brute force:  {best['time'] / best['continuation']:.1f}x")
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())} (2 cores shared)")


if __name__ == "__main__":
    main()
