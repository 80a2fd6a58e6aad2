"""Per-call cost of the compiled MuJoCo mesh callback, whole and per mesh, and what ``rollout`` pays for it.

For each model (default: the NASA-ART spur and helical pairs, the three-stage train and the 4-planet set):

1. ns per call of the callback's compiled dispatch (:func:`gearmj.mj.callback._dispatch`: registry look-up, the
   frame map of a planetary set, :func:`gearmj.system.compiled.apply_meshes`) in a compiled loop of
   :data:`CALLS` calls with the clock advancing by half an RK4 step per call (the stage times of RK4, on the grid of
   :mod:`gearmj.mj.grid`; warm caches: the floor of the code), the shortest of :data:`REPEATS`; for a train without planetary sets also each mesh alone (its registry
   row pointed at that mesh's blocks).
2. ``rollout`` with no callback (bare), with an empty ``cfunc`` installed, and with the compiled callback, as
   interleaved triples, median of :data:`PAIRS`: the ratios to bare and the extra us per step and ns per callback
   call (4 calls per RK4 step). The difference to 1. is what the callback costs beyond its warm-cache floor (cold
   caches after MuJoCo's own stage).

Load average printed next to every figure (the machine is shared). Run:
``python tests/benchmarks/bench_callback_calls.py [MODEL ...]``.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import mujoco
import mujoco.rollout
import numba
import numpy as np
from numba import types

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_mujoco import prepare, rollout_runner, timed  # noqa: E402

from gearmj.mj.builder import CLOCK_JOINT  # noqa: E402
from gearmj.mj.callback import REGISTRY, _dispatch, attach, joint_addresses  # noqa: E402
from gearmj.system.compiled import FLOAT_BLOCK, INT_BLOCK  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
MODELS = ("nasa_art_spur", "nasa_art_helical", "three_stage_reduction", "planetary_set")
CALLS = 200_000
REPEATS = 7
PAIRS = 11


@numba.njit
def _calls(registry: int, data: int, count: int, qpos: np.ndarray, clock: int, dt: float) -> None:
    """``count`` callback dispatches with the clock joint advanced by ``dt`` each (restored afterwards)."""
    start = qpos[clock]
    for i in range(count):
        qpos[clock] = start + dt * i
        _dispatch(registry, data)
    qpos[clock] = start


@numba.cfunc(types.void(types.intp, types.intp))
def _empty(model, data):
    """A passive callback that does nothing: the cost of having one installed."""


def per_call(registry: int, data, clock: int, dt: float) -> float:
    """Shortest ns per dispatch over :data:`REPEATS` loops of :data:`CALLS`."""
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        _calls(registry, data._address, CALLS, data.qpos, clock, dt)
        times.append(time.perf_counter() - start)
    return min(times) / CALLS * 1e9


def main(path: str) -> None:
    bench = prepare(path)
    system, m = bench.system, bench.sim.mj_model
    data, bare_data, empty_data = mujoco.MjData(m), mujoco.MjData(m), mujoco.MjData(m)
    mujoco.mj_setState(m, data, bench.state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    handle = attach(m, data, system, compiled=True)
    registry, clock = int(REGISTRY.rows.ctypes.data), int(joint_addresses(m, [CLOCK_JOINT])[0])
    dt = m.opt.timestep / 2
    _calls(registry, data._address, 10, data.qpos, clock, dt)
    print(f"{Path(path).stem}: {len(system.meshes)} meshes; compiled dispatch {per_call(registry, data, clock, dt):.0f} "
          f"ns per call, warm caches (load {os.getloadavg()[0]:.2f})")
    row = int(np.flatnonzero(REGISTRY.rows[:, 0] == data._address)[0])
    saved = REGISTRY.rows[row].copy()
    if saved[11] == 0:  # no planetary map: each mesh alone through the same dispatch
        for k, mesh in enumerate(system.meshes):
            REGISTRY.rows[row, 6:9] = 1, saved[7] + 8 * INT_BLOCK * k, saved[8] + 8 * FLOAT_BLOCK * k
            print(f"  mesh {mesh.name} ({mesh.kind}, {np.count_nonzero(mesh.selection)} selection "
                  f"entries): {per_call(registry, data, clock, dt):.0f} ns per call")
        REGISTRY.rows[row] = saved
    mesh_data = mujoco.MjData(m)
    handle.detach()
    handle = attach(m, mesh_data, system, compiled=True)
    bare, compiled = rollout_runner(bench, bare_data, False), rollout_runner(bench, mesh_data)

    def empty():
        mujoco.set_mjcb_passive(_empty.ctypes)
        return mujoco.rollout.rollout(m, empty_data, bench.state, bench.control, nstep=bench.steps)

    bare(), empty(), compiled()
    rows = [(timed(bare), timed(empty), timed(compiled)) for _ in range(PAIRS)]
    handle.detach()
    median = [statistics.median(r[k] for r in rows) for k in range(3)]
    ratio = [statistics.median(r[0] / r[k] for r in rows) for k in range(3)]
    extra = [(median[k] - median[0]) / bench.steps * 1e6 for k in range(3)]
    print(f"  rollout: bare {median[0] / bench.steps * 1e6:.2f} us per step; empty cfunc / bare {ratio[1]:.3f}; "
          f"compiled / bare {ratio[2]:.3f} (+{extra[2]:.2f} us per step = {extra[2] / 4 * 1e3:.0f} ns per call; "
          f"median of {PAIRS} interleaved triples; load {os.getloadavg()[0]:.2f})")


if __name__ == "__main__":
    for name in sys.argv[1:] or [str(ROOT / "models" / f"{m}.toml") for m in MODELS]:
        main(name)
