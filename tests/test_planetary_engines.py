"""MuJoCo and the lumped engine on a planetary set.

MuJoCo integrates the sun and the ring on world slides and the planets on the turning carrier body (its multibody
dynamics give their Coriolis, centripetal and Euler forces); the lumped engine has Lin & Parker's linearisation in
the carrier frame. Consistency checks (not physics; both step the same compiled mesh law): a star set with a rigidly
held carrier is linear in both and they agree to round-off; the compiled callback against its Python reference.
With the carrier turning (or held on a spring) MuJoCo's exact rigid-body dynamics differ from the linearisation by
terms of the order of the deflections over the carrier radius: the test checks that the difference falls with the
load as it must, and that without the lumped engine's frame terms it is far larger.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearmj.lumped.run import run_lumped
from gearmj.model.loader import load_train
from gearmj.studies.compare import compare, compare_results
from gearmj.studies.run import RunOptions, run_on_mujoco
from gearmj.system import compile_system

from planetary_fixtures import lin_parker_train

#: a sequentially phased three-planet set (29 mod 3 = 2), so that the central members' translations are excited
TEETH = (29, 25, 79)


def test_mujoco_matches_lumped_on_a_star_set_to_round_off(tmp_path):
    """Consistency: carrier held rigidly, ring out, Coulomb 0.1, 3000 rpm: every output of every mesh at orders 1-5
    (central members' bearing forces in the carrier frame, pins, mesh deflections, the ring's output) agrees to
    1e-8 (measured 5.2e-10)."""
    train = load_train(lin_parker_train(tmp_path, 3, teeth=TEETH, held="carrier", hold=None, mu=0.1, speed=3000.0,
                                        single_pair=3e8))
    result = compare(train, orders=5)
    assert result.max_relative_difference < 1e-8
    assert not result.mujoco.warnings


def _difference(train, system, lumped_system=None) -> float:
    """Largest relative difference of the pin and mesh outputs between MuJoCo (``system``) and the lumped engine
    (``lumped_system``, default the same) at orders 1-5."""
    mujoco_run = run_on_mujoco(train, RunOptions(), 480, system)
    lumped = run_lumped(train, 6, "shooting", steps_per_cycle=480, system=lumped_system or system)
    per_output = compare_results(mujoco_run, lumped, 5)["per_output"]
    return max(v["relative_difference"] for k, v in per_output.items() if "_pin_" in k or "_dte_" in k)


@pytest.mark.slow
def test_turning_carrier_mujoco_converges_to_the_lumped_linearisation(tmp_path):
    """Ring held, carrier turning, frictionless. MuJoCo's difference from Lin & Parker's linearisation comes from the
    deflections (static load over the carrier radius) and the carrier speed (m_p Omega_c^2 / k), so it falls when
    both do: 9.4e-5 at 200 N m and 3000 rpm on the sun, 2.3e-6 at 2 N m and 300 rpm. The lumped engine without its
    Coriolis, centripetal and centrifugal terms misses MuJoCo by 0.28 at 3000 rpm: MuJoCo's multibody dynamics and
    the lumped frame terms are the same physics."""
    def case(torque: float, rpm: float):
        train = load_train(lin_parker_train(tmp_path, 3, teeth=TEETH, torque=torque, speed=rpm, single_pair=3e8))
        return train, compile_system(train)

    train, system = case(200.0, 3000.0)
    loaded = _difference(train, system)
    assert loaded < 1e-3
    assert _difference(*case(2.0, 300.0)) < 0.1 * loaded
    frameless = dataclasses.replace(system, planetary=tuple(
        dataclasses.replace(part, frame_stiffness=0 * part.frame_stiffness, frame_damping=0 * part.frame_damping,
                            frame_force=0 * part.frame_force) for part in system.planetary))
    assert _difference(train, system, frameless) > 100 * loaded


@pytest.mark.slow
def test_compiled_callback_matches_its_python_reference(tmp_path):
    """Consistency: the numba callback (map of the joints to the carrier frame, meshes, rigid-rotation hold) and its
    numpy reference give the same MuJoCo run (turning carrier, friction) to round-off."""
    train = load_train(lin_parker_train(tmp_path, 3, teeth=TEETH, mu=0.1, speed=3000.0, single_pair=3e8))
    system = compile_system(train)
    runs = [run_on_mujoco(train, RunOptions(compiled=compiled, cycles=3), 480, system) for compiled in (True, False)]
    for name, values in runs[1].outputs.items():
        if "_pin_" in name or "_dte_" in name:
            np.testing.assert_allclose(runs[0].outputs[name], values, rtol=0, atol=1e-9 * np.abs(values).max())
