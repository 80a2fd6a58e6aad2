"""MuJoCo runs of a helical planetary set: period by period from a lumped state until the motion is periodic.

The set is built by :func:`gearmj.mj.helical_planetary.build_mujoco_set` (six-DOF bodies, the contact-line mesh law
and the rigid-rotation hold in a Python ``mjcb_passive``) with ``steps`` RK4 steps per carrier-frame mesh period T.
The run goes one period at a time, as :func:`gearmj.mj.runner.run_mujoco` does for the spur sets, until the first
sun mesh's compression of two consecutive periods agrees within ``tolerance`` of its oscillation or ``cycles``
periods are done; the last :data:`ANALYSED_PERIODS` periods are returned in the lumped model's reduced coordinates
p = E^T (q - r q_d) (the rigid rotation's drift removed, :mod:`gearmj.planetary.reduction`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gearmj.mj.helical_planetary import HelicalSimulation, build_mujoco_set

if TYPE_CHECKING:
    from gearmj.planetary.helical_system import HelicalPlanetaryLTV

ANALYSED_PERIODS = 2
#: the output whose periodicity ends the run
PERIODIC_OUTPUT = "sun_planet1_m"


@dataclass(frozen=True)
class HelicalRecord:
    """The last whole periods of a MuJoCo run: time (s) and reduced coordinates with their rates."""

    time: np.ndarray
    q: np.ndarray
    rate: np.ndarray
    periods: int          # whole periods in the record
    cycles_run: int       # periods integrated
    steady: bool          # the periodicity test passed


def reduced_coordinates(ltv: HelicalPlanetaryLTV, full: np.ndarray) -> np.ndarray:
    """p = E^T (q - r q_d) of full coordinates (..., n_full): the lumped model's reduced coordinates."""
    reduction = ltv.reduction
    if reduction.rigid_mode is not None:
        full = full - full[..., reduction.output_index, None] * reduction.rigid_mode
    return full @ reduction.expansion


def run_helical_mujoco(ltv: HelicalPlanetaryLTV, q0: np.ndarray, rate0: np.ndarray, steps: int, cycles: int,
                       tolerance: float) -> HelicalRecord:
    """MuJoCo from the reduced state (q0, q0') at t = 0 with ``steps`` RK4 steps per period, for at most ``cycles``
    periods (at least ``ANALYSED_PERIODS`` + 1; module doc)."""
    sim = HelicalSimulation(build_mujoco_set(ltv, steps), ltv.full_state(q0), ltv.full_state(rate0))
    limit = max(ANALYSED_PERIODS + 1, cycles)
    records, done, steady = [], 0, False
    while done < limit:
        time, q, rate = sim.advance(steps)
        record = (time, reduced_coordinates(ltv, q), reduced_coordinates(ltv, rate))
        records = records[-ANALYSED_PERIODS + 1:] + [record]
        done += 1
        if done > ANALYSED_PERIODS and _periodic(ltv, records[-2:], tolerance):
            steady = True
            break
    time, q, rate = (np.concatenate([record[k] for record in records]) for k in range(3))
    return HelicalRecord(time, q, rate, len(records), done, steady)


def _periodic(ltv: HelicalPlanetaryLTV, last_two: list, tolerance: float) -> bool:
    """True when the first sun mesh's compression of the two periods agrees within ``tolerance`` of its swing."""
    values = [ltv.system.output(PERIODIC_OUTPUT, q, rate) for _, q, rate in last_two]
    scale = float(np.ptp(values[1])) or 1.0
    return float(np.abs(values[1] - values[0]).max()) <= tolerance * scale
