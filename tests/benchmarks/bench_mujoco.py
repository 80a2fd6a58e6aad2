"""MuJoCo engine benchmark for pairs and trains, one process, ratios printed.

For each model (default: the NASA-ART spur and helical pairs, the two-stage and the three-stage trains):

1. Steps per second of ``mujoco.rollout`` with the compiled mesh callback / bare ``rollout`` of the same model
   without it, as interleaved pairs of runs, median of the pair ratios, with the load average (issue 18 asks >= 0.95
   for every pair and train); the Python reference callback / bare (fewer pairs). The per-call cost of the callback
   itself: ``bench_callback_calls.py``.
2. ``rollout`` / a Python ``mj_step`` loop, both with the compiled callback (trains run through ``rollout``).
3. The MuJoCo run / the lumped RK4 (:mod:`gearmj.lumped.kernel`) over the same steps from the same start, with the
   largest difference of the two records (equal accuracy: the same RK4 steps of the same equations).

Run: ``python tests/benchmarks/bench_mujoco.py [MODEL ...]``.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import mujoco
import mujoco.rollout
import numpy as np

from gearmj.lumped.kernel import kernel_system, propagate
from gearmj.mj.callback import REGISTRY, attach
from gearmj.mj.runner import Simulation
from gearmj.model.loader import load_train
from gearmj.system import compile_system, static_state
from gearmj.system.timestep import highest_natural_frequency, mujoco_steps

ROOT = Path(__file__).resolve().parents[2]
STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
MODELS = ("nasa_art_spur", "nasa_art_helical", "two_stage_drivetrain", "three_stage_reduction")
CYCLES = 20
PAIRS = 11


def timed(function) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def interleaved(first, second, pairs: int) -> tuple[float, float, float]:
    """Median times of ``first`` and ``second`` run alternately, and the median of the pair ratios first / second."""
    times = [(timed(first), timed(second)) for _ in range(pairs)]
    return (statistics.median(a for a, _ in times), statistics.median(b for _, b in times),
            statistics.median(a / b for a, b in times))


@dataclass(frozen=True)
class Bench:
    """A compiled model ready for timed rollouts from its static deflection."""

    system: object
    sim: Simulation
    start: object           # the static deflection (StartState)
    state: np.ndarray       # MuJoCo's full physics state of that start
    control: np.ndarray     # (steps, nu)
    steps: int
    steps_per_cycle: int


def prepare(path: str) -> Bench:
    """Compile ``path`` at the MuJoCo step of its highest natural frequency, :data:`CYCLES` cycles of rollout."""
    warnings.simplefilter("ignore")
    system = compile_system(load_train(path))
    steps_per_cycle = mujoco_steps(system, system.reference.pair.solver.steps_per_cycle,
                                   highest_natural_frequency(system))
    steps = CYCLES * steps_per_cycle
    sim = Simulation(system, steps_per_cycle)
    sim.handle.detach()
    m = sim.mj_model
    start = static_state(system)
    sim.set_state(start)
    state = np.empty(mujoco.mj_stateSize(m, STATE))
    mujoco.mj_getState(m, sim.data, state, STATE)
    return Bench(system, sim, start, state, np.tile(sim.data.ctrl, (steps, 1)), steps, steps_per_cycle)


def rollout_runner(bench: Bench, data, callback: bool = True):
    """A function running ``bench``'s rollout on ``data`` with the installed callbacks, or bare (none installed)."""
    def run():
        if callback:
            REGISTRY.install()
        else:
            mujoco.set_mjcb_passive(None)  # bare: no callback installed at all
        return mujoco.rollout.rollout(bench.sim.mj_model, data, bench.state, bench.control, nstep=bench.steps)
    return run


def report_callbacks(bench: Bench, path: str, timings: tuple[float, float, float], with_callback, bare_run,
                     pairs: int) -> None:
    """Time the Python reference callback against bare ``rollout`` and print the steps/s of all three with the
    ratios (``timings``: compiled, bare and their median pair ratio; ratios are time ratios)."""
    compiled, bare, ratio = timings
    system, steps, m = bench.system, bench.steps, bench.sim.mj_model
    data = mujoco.MjData(m)
    handle = attach(m, data, system, compiled=False)
    python, _, python_ratio = interleaved(rollout_runner(bench, data), bare_run, 3)
    handle.detach()
    print(f"{Path(path).stem}: {system.size} coordinates, {len(system.meshes)} meshes, nv = {m.nv}, {steps} RK4 steps "
          f"({steps // bench.steps_per_cycle} cycles of {bench.steps_per_cycle})")
    print(f"  bare rollout {steps / bare:10.0f} steps/s; compiled callback {steps / compiled:10.0f} steps/s; "
          f"Python callback {steps / python:8.0f} steps/s")
    print(f"  steps/s ratio, compiled callback / bare rollout (median of {pairs} interleaved pairs): {1 / ratio:.3f} "
          f"(load average {os.getloadavg()[0]:.2f})")
    print(f"  steps/s ratio, Python callback / bare rollout: {1 / python_ratio:.3f}")


def main(path: str) -> None:
    bench = prepare(path)
    system, sim, start, state, steps, steps_per_cycle = (bench.system, bench.sim, bench.start, bench.state,
                                                         bench.steps, bench.steps_per_cycle)
    m, spec, control = sim.mj_model, STATE, bench.control
    bare_data, mesh_data = mujoco.MjData(m), mujoco.MjData(m)

    def rollout(data, callback: bool = True):
        return rollout_runner(bench, data, callback)

    def loop():
        mujoco.mj_setState(m, mesh_data, state, spec)
        for _ in range(steps):
            mujoco.mj_step(m, mesh_data)

    rollout(bare_data, False)()  # warm up
    handle = attach(m, mesh_data, system, compiled=True)
    rollout(mesh_data)()
    compiled, bare, ratio = interleaved(rollout(mesh_data), rollout(bare_data, False), PAIRS)
    loop_time, roll_time, loop_ratio = interleaved(loop, rollout(mesh_data), 3)
    handle.detach()
    report_callbacks(bench, path, (compiled, bare, ratio), rollout(mesh_data), rollout(bare_data, False), PAIRS)
    print(f"  rollout / Python mj_step loop, compiled callback: {loop_ratio:.1f}x faster "
          f"({roll_time * 1e3:.1f} ms vs {loop_time * 1e3:.1f} ms)")
    kernel = kernel_system(system)
    z0 = np.concatenate([start.q, start.q_rate])[None, :]
    h = system.reference.period / steps_per_cycle
    lumped_time = statistics.median(timed(lambda: propagate(kernel, z0, np.ones(1), steps, h)) for _ in range(5))
    lumped = propagate(kernel, z0, np.ones(1), steps, h)[1:, 0, :system.size]
    handle = attach(m, mesh_data, system, compiled=True)
    record = mujoco.rollout.rollout(m, mesh_data, state, control, nstep=steps)[0][0]
    handle.detach()
    q = record[:, 1:1 + m.nq][:, sim.addresses] - record[:, :1] * system.speeds
    difference = float(np.abs(q - lumped).max() / np.abs(lumped).max())
    print(f"  MuJoCo rollout (compiled callback) / lumped RK4, same steps from the same start: "
          f"{compiled / lumped_time:.2f} ({compiled * 1e3:.1f} ms vs {lumped_time * 1e3:.1f} ms); records differ by "
          f"{difference:.1e} of the largest coordinate")


if __name__ == "__main__":
    for name in sys.argv[1:] or [str(ROOT / "models" / f"{m}.toml") for m in MODELS]:
        main(name)
