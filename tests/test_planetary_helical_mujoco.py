"""MuJoCo vs the six-DOF lumped model of a helical star set: a labelled consistency check (plumbing, not physics).

Both models are linear for a star set without friction (carrier held: no turning frame), but MuJoCo integrates the
exact rigid-body motion with the gyroscopic moments of the spinning sun, ring and planets on their tilts, which the
lumped model leaves out (docs/planetary.md). The difference therefore falls with the speed."""

from __future__ import annotations

import numpy as np
import pytest

from gearmj.lumped.shooting import periodic_steady_state
from gearmj.mj.helical_planetary import build_star_set, simulate
from gearmj.planetary.helical_lumped import affine_rows, zone
from gearmj.planetary.helical_set import Helix
from gearmj.planetary.helical_system import helical_planetary_system
from test_planetary_helical import BETA, helical_example


def mesh_difference(rpm: float, steps: int) -> float:
    """Largest difference of the eight mesh compressions (zone centres) over two periods of MuJoCo from the lumped
    periodic state, over each compression's swing."""
    ltv = helical_planetary_system(helical_example(fixed="carrier", mu=0.0, sun_rpm=rpm), Helix(BETA))
    steady = periodic_steady_state(ltv.system, steps)
    q, rate = ltv.full_state(steady.trajectory.q), ltv.full_state(steady.trajectory.q_rate)
    _, mujoco_q = simulate(build_star_set(ltv, steps), q[0], rate[0], 2 * steps)
    lumped = np.concatenate([q[:-1], q[:-1], q[-1:]])
    rows = np.array([rows.h0 + zone(ltv.params, central).centre * rows.hl
                     for n in range(ltv.params.planets) for central in ("sun", "ring")
                     for rows in [affine_rows(ltv.params, n, central)]])
    lumped_mesh, mujoco_mesh = lumped @ rows.T, mujoco_q @ rows.T
    return float((np.abs(mujoco_mesh - lumped_mesh).max(axis=0) / np.ptp(lumped_mesh, axis=0)).max())


@pytest.mark.slow
def test_mujoco_star_set_agrees_with_the_lumped_model_and_the_difference_falls_with_speed():
    """Measured 9.8e-6 of the swing at 3000 rpm on the sun, 3.3e-6 at 1500 rpm (and 1.4e-6 at 1000 rpm, 2.5e-7 at
    300 rpm): the gyroscopic moments MuJoCo has and the lumped model leaves out. Asserted < 3e-5 and falling."""
    fast, slow = mesh_difference(3000.0, 512), mesh_difference(1500.0, 1024)
    assert fast < 3e-5 and slow < 0.5 * fast
