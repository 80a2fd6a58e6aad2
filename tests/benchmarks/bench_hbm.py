"""Equal-accuracy benchmark: adaptive harmonic balance vs shooting vs time integration (scipy solve_ivp).

Target: 1e-4 on the first five harmonics -- orders 1..5 of every output (complex coefficients), relative to
each amplitude, amplitudes below 2 % of the output's largest counted at 2 %. Reference: shooting with 16
RK4 steps per coefficient sample (its change from 8 steps is printed). Model: He Example II-B (Coulomb
mu = 0.04), 6 DOF, S speeds 500-16000 rpm, one assembly (the sweep changes the period only). Each method
runs its fastest correct path for the target:

* **hbm**: ``gearmj.hbm.harmonic_sweep`` at tolerance 1e-4 (terms chosen per speed, batches vectorised
  over speeds, Hill-determinant and pair-load checks included); ``hbm-nocheck`` without the checks;
* **shooting**: ``periodic_steady_state`` with, at every speed, the fewest RK4 steps per cycle (1, 2, 4 or
  8 per sample) that meet the target there -- an oracle choice that favours shooting -- and the FFT of the
  orbit; its Floquet multipliers come with the monodromy matrix;
* **time**: He's method, a 4th-5th order Runge-Kutta (scipy ``solve_ivp`` RK45) from the mean system's
  static deflection until the slowest mean-system mode has decayed below half the target, then the FFT of
  the last period; the loosest rtol (1e-6, 1e-7, 1e-8) meeting the target at the ends of the subset; every
  k-th speed only (it is slow).

Timing: interleaved rounds (hbm sweep, shooting sweep, time subset, in turn), ratios per round, median and
range printed; BLAS on one thread (small matrices, shared machine). Also the user-level
``gearmj.lumped.sweep.sweep`` with ``hbm`` and ``shooting`` (what ``gearmj sweep`` runs, warnings included,
shooting at the model's steps), and the auto choice on this sweep and on a contrasting slow SDOF sweep.

    python tests/benchmarks/bench_hbm.py [--speeds 200] [--every 5] [--rounds 3]
    python tests/benchmarks/bench_hbm.py --choice [--fit] [--rounds 3]   # the --method auto table (and its fit)
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import subprocess  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from timing import interleaved  # noqa: E402  (sibling module of the benchmark scripts)

from gearmj.analysis.quantities import is_pair_load  # noqa: E402
from gearmj.hbm import BalanceOptions, harmonic_sweep  # noqa: E402
from gearmj.hbm.choice import choose_sweep_method  # noqa: E402
from gearmj.lumped.integrate import propagate  # noqa: E402
from gearmj.lumped.shooting import periodic_steady_state  # noqa: E402
from gearmj.lumped.sweep import sweep, system_builder  # noqa: E402
from gearmj.model import load_model  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
ORDERS = 5
TOLERANCE = 1e-4
FLOOR = 0.02


def coefficients(system, q: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Complex Y_1..Y_5 of every output from one period of states (uniform samples, end point excluded)."""
    return np.array([np.fft.fft(q @ a + rate @ b)[1:ORDERS + 1] / len(q) for a, b in system.outputs.values()])


def error(result: np.ndarray, reference: np.ndarray) -> float:
    """The target's measure: largest relative error, amplitudes below FLOOR of the output's largest at FLOOR."""
    scale = np.maximum(np.abs(reference), FLOOR * np.abs(reference).max(axis=1, keepdims=True))
    return float((np.abs(result - reference) / scale).max())


def by_shooting(system, steps: int) -> np.ndarray:
    trajectory = periodic_steady_state(system, steps).trajectory
    return coefficients(system, trajectory.q[:-1], trajectory.q_rate[:-1])


def by_hbm(build, speeds, checks: bool = True):
    """(complex Y (S, outputs, 5), terms per speed) by adaptive HBM at the target tolerance."""
    result = harmonic_sweep(build, speeds, ORDERS, BalanceOptions(TOLERANCE, checks=checks))
    return np.stack(list(result.coefficients.values()), axis=1), result.terms


class TimeIntegration:
    """He's method on one system: from the static deflection of the mean system, integrate period after period
    until the transient is below the target, then the FFT of the last period.

    The transient decays by rho per period (rho from the slowest mode of the mean system, within 1e-4 of the
    largest Floquet multiplier here). The change of the harmonics over the second period, e_1, puts the start
    at about e_1 / (1 - rho) from the periodic orbit, so the run ends after 2 + log(target / 2 / that) /
    log(rho) periods (the change between two later periods would drown in the integrator's own error long
    before it reaches target (1 - rho)). ``method`` is a scipy ``solve_ivp`` method (with ``rtol``) or
    "rk4": gearmj's compiled fixed-step RK4 with ``steps`` per period (as ``gearmj sweep --method time``).
    """

    POINTS = 512                    # samples of a period for scipy (128 alias the high orders into 1..5 at 1e-3)
    MAX_PERIODS = 5000

    def __init__(self, system, method: str = "RK45", rtol: float = 1e-8, steps: int = 0):
        self.system, self.method, self.rtol, self.steps = system, method, rtol, steps
        self.stiff, self.damp, self.force = system.first_order()
        mass, damping, stiffness = system.averaged()
        n = system.size
        a0 = np.block([[np.zeros((n, n)), np.eye(n)],
                       [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)]])
        self.contraction = float(np.exp(np.max(np.linalg.eigvals(a0).real) * system.period))
        self.periods = 0

    def rate(self, t: float, z: np.ndarray) -> np.ndarray:
        """z' = A(t) z + b(t), coefficients interpolated linearly between the samples (the PeriodicSystem)."""
        points, n = self.stiff.shape[0], self.system.size
        x = (t / self.system.period % 1.0) * points
        j = int(x) % points
        w = x - int(x)
        k, c, f = ((1 - w) * a[j] + w * a[(j + 1) % points] for a in (self.stiff, self.damp, self.force))
        return np.concatenate([z[n:], f - k @ z[:n] - c @ z[n:]])

    def period(self, z: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(states over one period from t (end excluded), state at its end)."""
        if self.method == "rk4":
            states = propagate(self.system, z.reshape(-1, 1), np.ones(1), self.steps, self.system.period / self.steps,
                               t)[:, :, 0]
            return states[:-1], states[-1]
        from scipy.integrate import solve_ivp

        grid = t + np.arange(self.POINTS + 1) / self.POINTS * self.system.period
        sol = solve_ivp(self.rate, (t, grid[-1]), z, method=self.method, t_eval=grid, rtol=self.rtol,
                        atol=self.rtol * 1e-3 * np.abs(z).max())
        return sol.y.T[:-1], sol.y[:, -1]

    def run(self) -> np.ndarray:
        system, n = self.system, self.system.size
        _, _, stiffness = system.averaged()
        z = np.concatenate([np.linalg.solve(stiffness, system.force.mean(axis=0)), np.zeros(n)])
        history = []
        self.periods = self.MAX_PERIODS
        period = 0
        while period < self.periods:
            states, z = self.period(z, period * system.period)
            period += 1
            history = history[-1:] + [coefficients(system, states[:, :n], states[:, n:])]
            if period == 2:
                start = error(history[0], history[1]) / (1.0 - self.contraction)
                self.periods = 2 + max(0, int(np.ceil(np.log(0.5 * TOLERANCE / start) / np.log(self.contraction))))
        return history[-1]


def load() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def summary(name: str, seconds: float, errors: np.ndarray) -> str:
    return (f"{name:>20} {1e3 * seconds:10.3f} {np.max(errors):10.2e} {np.percentile(errors, 95):10.2e} "
            f"{np.median(errors):10.2e}")


def fewest_steps(systems, reference) -> list[int]:
    """Shooting's fastest correct path: per speed, the fewest RK4 steps per cycle (1, 2, 4, 8 per coefficient
    sample) meeting the target there (an oracle choice, in shooting's favour)."""
    steps = []
    for system, exact in zip(systems, reference):
        for per_sample in (1, 2, 4, 8):
            if error(by_shooting(system, per_sample * system.samples), exact) <= TOLERANCE:
                break
        steps.append(per_sample * system.samples)
    return steps


def main_run(args) -> None:
    print(f"load before: {load()}")
    model = load_model(ROOT / "models" / "nasa_spur_tip_relief.toml", ["friction.model=coulomb",
                                                                         "friction.mu=0.04"])
    build = system_builder(model, "speed", 6)
    rpm = np.linspace(500, 16000, args.speeds)
    speeds = rpm * np.pi / 30
    systems = [build(v) for v in speeds]
    points = systems[0].samples
    reference = np.array([by_shooting(s, 16 * points) for s in systems])
    check = np.array([by_shooting(s, 8 * points) for s in systems])
    print(f"reference: shooting with {16 * points} RK4 steps per cycle; change from {8 * points} steps: "
          f"{max(error(a, b) for a, b in zip(check, reference)):.1e}")
    steps = fewest_steps(systems, reference)
    every = np.arange(0, len(speeds), args.every)                        # RK4 time integration
    slow = np.flatnonzero(np.isin(np.arange(len(speeds)),
                                  np.unique(np.linspace(0, np.searchsorted(rpm, 4000.0), 3).astype(int))))
    scipy_method = None
    for rtol in (1e-7, 1e-8, 1e-9):                                     # the loosest rtol meeting the target
        found = [TimeIntegration(systems[j], "RK45", rtol).run() for j in slow]
        worst = max(error(f, reference[j]) for f, j in zip(found, slow))
        print(f"scipy RK45 rtol {rtol:.0e} on {', '.join(f'{rpm[j]:.0f}' for j in slow)} rpm: max error {worst:.2e}")
        if worst <= TOLERANCE:
            scipy_method = rtol
            break
    results: dict[str, np.ndarray] = {}

    def hbm(name, rows, checks=True):
        results[name], results[f"{name}-terms"] = by_hbm(build, speeds[rows], checks)

    def shooting(name, rows):
        results[name] = np.array([by_shooting(systems[j], steps[j]) for j in rows])

    def time(name, rows, method):
        results[name] = np.array([method(j).run() for j in rows])

    everything = np.arange(len(speeds))
    runs = {"hbm": lambda: hbm("hbm", everything), "hbm-nocheck": lambda: hbm("hbm-nocheck", everything, False),
            "shooting": lambda: shooting("shooting", everything),
            "time-rk4": lambda: time("time-rk4", every, lambda j: TimeIntegration(systems[j], "rk4", steps=steps[j]))}
    fast = np.flatnonzero(rpm >= 8000.0)
    runs.update({"hbm (>= 8000)": lambda: hbm("hbm (>= 8000)", fast),
                 "shooting (>= 8000)": lambda: shooting("shooting (>= 8000)", fast)})
    if scipy_method is not None:
        runs.update({"hbm (slow 3)": lambda: hbm("hbm (slow 3)", slow),
                     "shooting (slow 3)": lambda: shooting("shooting (slow 3)", slow),
                     "time-scipy": lambda: time("time-scipy", slow,
                                                lambda j: TimeIntegration(systems[j], "RK45", scipy_method))})
    rows = {"time-rk4": every, "hbm (slow 3)": slow, "shooting (slow 3)": slow, "time-scipy": slow,
            "hbm (>= 8000)": fast, "shooting (>= 8000)": fast}
    for name in ("hbm", "hbm-nocheck", "shooting"):
        runs[name]()                                                    # warm-up (numba, caches)
    times = interleaved(runs, args.rounds)
    per_value = {name: np.array(t) / len(rows.get(name, everything)) for name, t in times.items()}
    print(f"\n6-DOF Example II-B, {len(speeds)} speeds {rpm[0]:.0f}-{rpm[-1]:.0f} rpm, target {TOLERANCE:.0e} on "
          f"orders 1..{ORDERS} of {len(systems[0].outputs)} outputs, {args.rounds} interleaved rounds")
    print(f"HBM terms per speed: {int(results['hbm-terms'].min())}-{int(results['hbm-terms'].max())} (median "
          f"{int(np.median(results['hbm-terms']))}); shooting steps per cycle: {min(steps)}-{max(steps)}; "
          f"time-rk4 on every {args.every}th speed; time-scipy (RK45, rtol {scipy_method}) on "
          f"{', '.join(f'{rpm[j]:.0f}' for j in slow)} rpm")
    print(f"{'method':>20} {'ms/speed':>10} {'max err':>10} {'95% err':>10} {'median err':>10}")
    for name in runs:
        errors = np.array([error(results[name][k], reference[j]) for k, j in enumerate(rows.get(name, everything))])
        print(summary(name, float(np.median(per_value[name])), errors))
    pairs = [("shooting", "hbm"), ("shooting", "hbm-nocheck"), ("time-rk4", "hbm"), ("time-rk4", "shooting"),
             ("shooting (>= 8000)", "hbm (>= 8000)")]
    if scipy_method is not None:
        pairs += [("time-scipy", "hbm (slow 3)"), ("time-scipy", "shooting (slow 3)"),
                  ("shooting (slow 3)", "hbm (slow 3)")]
    for slow_name, fast in pairs:
        ratio = per_value[slow_name] / per_value[fast]
        print(f"{slow_name} / {fast}: {np.median(ratio):.1f}x (rounds {', '.join(f'{r:.1f}' for r in ratio)})")
    user_level(model, speeds, reference, args.rounds)
    contrasting(args.rounds)
    print(f"load after: {load()}")


def user_level(model, speeds, reference, rounds: int) -> None:
    """What ``gearmj sweep`` runs (warnings, pair loads, modes; shooting at the model's steps) and the auto choice."""
    results = {}

    def run(method):
        results[method] = sweep(model, "speed", speeds, method, ORDERS, 6)

    times = interleaved({"hbm": lambda: run("hbm"), "shooting": lambda: run("shooting")}, rounds)
    choice = choose_sweep_method(model, "speed", speeds, ORDERS, 6)
    print(f"\nuser level (gearmj.lumped.sweep.sweep, amplitudes; shooting at solver.steps_per_cycle = "
          f"{model.solver.steps_per_cycle}):")
    for method in ("hbm", "shooting"):
        amplitudes = np.stack([results[method].harmonics[name] for name in results[method].harmonics
                               if not name.startswith(("normal_", "friction_"))], axis=1)
        errors = [error(a, 2 * np.abs(r)) for a, r in zip(amplitudes, reference)]
        print(summary(method, np.median(times[method]) / len(speeds), np.array(errors)))
    ratio = np.array(times["shooting"]) / np.array(times["hbm"])
    print(f"shooting / hbm: {np.median(ratio):.1f}x; auto chose {choice.method}: {choice.reason}")


def contrasting(rounds: int) -> None:
    """A sweep where shooting should win: Example I SDOF, rectangular stiffness, 100-400 rpm."""
    model = load_model(ROOT / "models" / "nasa_art_spur.toml", ['stiffness.method="rectangular"'])
    speeds = np.linspace(100, 400, 20) * np.pi / 30
    build = system_builder(model, "speed", 1)
    systems = [build(v) for v in speeds]
    reference = np.array([by_shooting(s, 16 * s.samples) for s in systems])
    steps = fewest_steps(systems, reference)
    results = {}

    def hbm():
        results["hbm"], results["terms"] = by_hbm(build, speeds)

    def shooting():
        results["shooting"] = np.array([by_shooting(s, k) for s, k in zip(systems, steps)])

    hbm(), shooting()
    times = interleaved({"hbm": hbm, "shooting": shooting}, rounds)
    choice = choose_sweep_method(model, "speed", speeds, ORDERS, 1)
    print(f"\ncontrasting sweep: Example I SDOF, rectangular stiffness, 20 speeds 100-400 rpm (HBM terms "
          f"{int(results['terms'].min())}-{int(results['terms'].max())}, shooting steps {min(steps)}-{max(steps)})")
    for method in ("hbm", "shooting"):
        errors = np.array([error(a, b) for a, b in zip(results[method], reference)])
        print(summary(method, np.median(times[method]) / len(speeds), errors))
    ratio = np.array(times["shooting"]) / np.array(times["hbm"])
    print(f"shooting / hbm: {np.median(ratio):.2f}x; auto chose {choice.method}: {choice.reason}")


RPM, LBF_IN = np.pi / 30, 0.1129848290276167
MU = ["friction.model=coulomb", "friction.mu=0.04"]
#: (case, model, overrides, axis, values, dof) of the auto-choice table: library sweeps, every check
CHOICE_CASES = [
    ("I 6-DOF, 200 speeds 500-12000 rpm", "nasa_art_spur", [], "speed", np.linspace(500, 12000, 200) * RPM, 6),
    ("I 6-DOF, 3 speeds 1000-3000 rpm", "nasa_art_spur", [], "speed", np.array([1e3, 2e3, 3e3]) * RPM, 6),
    ("I 6-DOF, 50 speeds 6000-12000 rpm", "nasa_art_spur", [], "speed", np.linspace(6000, 12000, 50) * RPM, 6),
    ("I 6-DOF, 20 speeds 100-400 rpm, 2048 steps", "nasa_art_spur", ["solver.steps_per_cycle=2048"], "speed",
     np.linspace(100, 400, 20) * RPM, 6),
    ("I SDOF rectangular, 20 speeds 100-400 rpm, 2048 steps", "nasa_art_spur",
     ['stiffness.method="rectangular"', "solver.steps_per_cycle=2048"], "speed", np.linspace(100, 400, 20) * RPM, 1),
    ("I 6-DOF, 10 torques 200-1000 lbf in", "nasa_art_spur", [], "torque", np.linspace(200, 1000, 10) * LBF_IN, 6),
    ("II-B 6-DOF Benedict-Kelley, 20 speeds 1000-16000 rpm", "nasa_spur_tip_relief", [], "speed",
     np.linspace(1000, 16000, 20) * RPM, 6),
    ("II-B 6-DOF mu 0.04, 200 speeds 500-16000 rpm", "nasa_spur_tip_relief", MU, "speed",
     np.linspace(500, 16000, 200) * RPM, 6),
    ("II-B 6-DOF mu 0.04, 7 speeds 4000-16000 rpm", "nasa_spur_tip_relief", MU, "speed",
     np.linspace(4000, 16000, 7) * RPM, 6),
    ("II-B 6-DOF mu 0.04, 50 speeds 8000-16000 rpm, 2048 steps", "nasa_spur_tip_relief",
     MU + ["solver.steps_per_cycle=2048"], "speed", np.linspace(8000, 16000, 50) * RPM, 6),
    ("II-B 6-DOF mu 0.04, 50 speeds 8000-16000 rpm, 8192 steps", "nasa_spur_tip_relief",
     MU + ["solver.steps_per_cycle=8192"], "speed", np.linspace(8000, 16000, 50) * RPM, 6),
    ("helical 12-DOF, 20 speeds 1000-6000 rpm", "nasa_art_helical", [], "speed", np.linspace(1000, 6000, 20) * RPM, 12),
]


def amplitude_error(result, reference) -> float:
    """Largest error of the amplitudes of orders 1..5 of every output, relative to the output's largest (not the
    pair loads: their contact steps alias into orders 1..5 differently at each sampling)."""
    return max(float(np.abs(result.harmonics[k][:, :ORDERS] - r[:, :ORDERS]).max() / np.abs(r[:, :ORDERS]).max())
               for k, r in reference.harmonics.items() if k in result.harmonics and not is_pair_load(k))


def choice_table(rounds: int, fit: bool) -> None:
    """Predicted (gearmj.hbm.choice) against measured per-value cost of the library sweep by HBM and by shooting
    (interleaved rounds, median) on :data:`CHOICE_CASES`, both errors against shooting at 4x the steps (at most
    16384); ``fit``: the nonnegative least-squares fit of the costs per feature (relative residuals)."""
    import dataclasses

    from gearmj.hbm import choice as costs

    print(f"load before: {load()}")
    print(f"{'case':58s} {'hbm pred':>9} {'meas':>7} {'err':>8} {'shoot pred':>10} {'meas':>7} {'err':>8}  choice")
    rows, wins = [], 0
    for label, name, overrides, axis, values, dof in CHOICE_CASES:
        model = load_model(ROOT / "models" / f"{name}.toml", overrides)
        fine = dataclasses.replace(model, solver=dataclasses.replace(
            model.solver, steps_per_cycle=min(16384, 4 * model.solver.steps_per_cycle)))
        reference = sweep(fine, axis, values, "shooting", ORDERS, dof)
        results = {}

        def run(method):
            results[method] = sweep(model, axis, values, method, ORDERS, dof)

        times = interleaved({method: lambda method=method: run(method) for method in ("hbm", "shooting")}, rounds)
        measured = {method: float(np.median(t)) / len(values) for method, t in times.items()}
        choice = choose_sweep_method(model, axis, values, ORDERS, dof)
        faster = min(measured, key=measured.get)
        wins += choice.method == faster
        errors = {method: amplitude_error(results[method], reference) for method in results}
        print(f"{label:58s} {1e3 * choice.hbm_seconds:9.2f} {1e3 * measured['hbm']:7.2f} {errors['hbm']:8.1e} "
              f"{1e3 * choice.shooting_seconds:10.2f} {1e3 * measured['shooting']:7.2f} {errors['shooting']:8.1e}  "
              f"{choice.method} ({'right' if choice.method == faster else 'WRONG'}: {faster} "
              f"{max(measured.values()) / min(measured.values()):.1f}x faster)", flush=True)
        rows.append((choice.features, measured))
    print(f"ms per value; the choice is right in {wins} of {len(CHOICE_CASES)} cases. load after: {load()}")
    if fit:
        from scipy.optimize import nnls

        for method, cost in (("hbm", costs.HBM_COST), ("shooting", costs.SHOOTING_COST)):
            used = [(f[method], m[method]) for f, m in rows if f.get(method) is not None]
            names = list(cost)
            a = np.array([[f[n] / seconds for n in names] for f, seconds in used])
            solution, _ = nnls(a, np.ones(len(used)))
            print(f"{method} fit: {{{', '.join(f'{n!r}: {v:.2g}' for n, v in zip(names, solution))}}}; relative "
                  f"residuals {', '.join(f'{r:+.2f}' for r in a @ solution - 1)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=200)
    parser.add_argument("--every", type=int, default=5, help="RK4 time integration on every k-th speed")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--choice", action="store_true", help="only the --method auto table: predicted vs measured")
    parser.add_argument("--fit", action="store_true", help="with --choice: fit the cost per feature")
    args = parser.parse_args()
    if args.choice:
        choice_table(args.rounds, args.fit)
    else:
        main_run(args)


if __name__ == "__main__":
    main()
