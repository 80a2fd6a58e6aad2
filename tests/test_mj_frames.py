"""The compiled planetary callback's frame map folded into the meshes (gearmj.mj.frames.fold_frames): consistency
checks against the dense numpy reference (q = T q_mj, loads T^T Q, the hold), not physics."""

from __future__ import annotations

import warnings

import mujoco
import numpy as np
import pytest

from gearmj.mj.builder import CLOCK_JOINT
from gearmj.mj.callback import REGISTRY, _dispatch, joint_addresses, mapped_reference
from gearmj.mj.frames import fold_frames, frame_map
from gearmj.mj.runner import Simulation
from gearmj.model.loader import load_train
from gearmj.system import compile_system
from gearmj.system.compiled import pack_meshes

from conftest import model_path


@pytest.fixture(scope="module", params=["planetary_set", "planetary_two_stage"])
def planetary(request):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = compile_system(load_train(model_path(request.param)))
    sim = Simulation(system, 64)
    sim.handle.detach()
    return system, sim.mj_model


def test_the_folded_map_keeps_only_the_members_world_slides(planetary):
    system, _ = planetary
    frames = frame_map(system)
    packed = pack_meshes(system)
    turned = fold_frames(packed, system, frames)
    # T(t) = P R(t): R turns the sun's, ring's and carrier's world slides into the frame, the rest is constant
    names = {system.coordinates[i].name.rsplit("_", 1)[-1] for i in turned.targets}
    assert names <= {"x", "y"} and len(turned.targets) < len(frames.targets)
    assert np.all(packed.ints[:, 1] <= 9)  # a planet mesh reads its 6 coordinates and the carrier's 3


@pytest.mark.parametrize("fold", [True, False])
def test_compiled_planetary_callback_equals_the_numpy_reference(planetary, fold):
    """Per call, at random joint states and clock values, the compiled dispatch (the map folded or the full map)
    gives the loads of :func:`gearmj.mj.callback.mapped_reference` to 1e-12 of the largest."""
    system, model = planetary
    frames = frame_map(system)
    addresses = joint_addresses(model, [c.name for c in system.coordinates])
    clock = int(joint_addresses(model, [CLOCK_JOINT])[0])
    packed = pack_meshes(system)
    mapped = fold_frames(packed, system, frames) if fold else frames
    data = mujoco.MjData(model)
    row = REGISTRY.add_compiled(data, packed, clock, (addresses, system.speeds, mapped))
    rng = np.random.default_rng(7)
    try:
        for _ in range(40):
            time = rng.uniform(0.0, 20.0 * system.reference.period)
            data.qpos[addresses] = system.speeds * time + 1e-5 * rng.normal(size=system.size)
            data.qvel[addresses] = system.speeds + 1e-2 * rng.normal(size=system.size)
            data.qpos[clock], data.qfrc_passive[:] = time, 0.0
            _dispatch(int(REGISTRY.rows.ctypes.data), data._address)
            reference = mapped_reference(system, frames, data.qpos[addresses], data.qvel[addresses], time)
            np.testing.assert_allclose(data.qfrc_passive[addresses], reference, rtol=0,
                                       atol=1e-12 * np.abs(reference).max())
    finally:
        REGISTRY.remove(data._address, row)
