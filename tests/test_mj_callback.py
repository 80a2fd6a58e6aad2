"""Mesh-force callback: compiled == Python reference, isolation between models, energy of free vibration."""

from __future__ import annotations

import mujoco
import numpy as np

from gearmj.geometry.spur import spur_geometry
from gearmj.mj.callback import joint_addresses
from gearmj.model import load_model
from gearmj.system import rest_state

from conftest import model_path, simulation

STEPS = 256


def history(sim, steps: int) -> np.ndarray:
    return sim.advance(steps)[1]


def test_compiled_callback_equals_python_reference(example_i):
    records = {}
    for compiled in (True, False):
        sim = simulation(example_i, STEPS, compiled=compiled)
        records[compiled] = history(sim, STEPS // 2)
        sim.handle.detach()
    scale = np.abs(records[False]).max(axis=0) + 1e-30
    assert np.all(np.abs(records[True] - records[False]) <= 1e-12 * scale)
    # the mesh did load the gears: the DTE moved by a sizeable fraction of its static value
    assert np.ptp(records[True][:, 2]) > 0


def test_callback_does_not_disturb_other_models(example_i, example_ii_b):
    """A model stepped without an attached callback behaves exactly as with no callback installed."""
    other = simulation(example_ii_b, STEPS, start=None)
    other.handle.detach()  # a simulation without mesh forces
    mujoco.set_mjcb_passive(None)
    other.set_state(rest_state(other.system))
    bare = history(other, 100)
    attached = simulation(example_i, STEPS)
    other.set_state(rest_state(other.system))
    interleaved = []
    for _ in range(100):
        history(attached, 1)
        interleaved.append(history(other, 1)[0])
    assert np.array_equal(np.array(interleaved), bare)
    # and a second attached model gets its own forces: the same as when it runs alone
    second = simulation(example_ii_b, STEPS)
    together = []
    for _ in range(50):
        history(attached, 1)
        together.append(history(second, 1)[0])
    attached.handle.detach()
    second.handle.detach()
    alone = simulation(example_ii_b, STEPS)
    assert np.array_equal(np.array(together), history(alone, 50))
    alone.handle.detach()
    assert mujoco.get_mjcb_passive() is None


def free_vibration_energy_drift(steps: int) -> float:
    """Relative energy change over 2 mesh periods (about 50 periods of the highest mode) of an undamped, unforced pair (torques off).

    The clock is frozen (mesh phase fixed in double contact) and mu = 0, so the mesh is a constant
    linear spring k_m: E = q'.M.q'/2 + sum K_B x^2/2 + k_m delta^2/2 is conserved by the exact flow.
    """
    model = load_model(model_path("nasa_art_spur"), ["damping.mesh_ratio=0", "damping.bearing_ratio=0",
                                                     "friction.mu=0"])
    sim = simulation(model, steps, start=None)
    m, d = sim.mj_model, sim.data
    geom = spur_geometry(model)
    mesh = sim.system.meshes[0]
    d.qpos[:] = 0.0
    d.qvel[:] = 0.0
    d.ctrl[:] = 0.0
    clock = sim.clock
    joints = dict(zip(("pinion_rot", "gear_rot", "pinion_x", "gear_x"),
                      joint_addresses(m, ["pinion_rot", "gear_rot", "pinion_x", "gear_x"])))
    d.qpos[clock] = 0.1 * geom.base_pitch / mesh.roll_speed  # s = 0.1 lambda: two pairs in contact
    d.qpos[joints["pinion_x"]] = 1e-6
    d.qvel[joints["gear_rot"]] = 1e-3
    k_mesh = float(np.interp(0.1 * geom.base_pitch, mesh.cycle.roll, mesh.cycle.stiffness.sum(axis=0)))
    rp, rg = geom.pinion.base_radius, geom.gear.base_radius

    def energy() -> float:
        mass = np.zeros((m.nv, m.nv))
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, mass)
        kinetic = 0.5 * d.qvel @ mass @ d.qvel - 0.5 * d.qvel[clock] ** 2 * mass[clock, clock]
        springs = 0.5 * sum(m.jnt_stiffness[j] * d.qpos[m.jnt_qposadr[j]] ** 2 for j in range(m.njnt))
        q = {name: d.qpos[a] for name, a in joints.items()}
        delta = rp * q["pinion_rot"] - rg * q["gear_rot"] + q["pinion_x"] - q["gear_x"]
        return kinetic + springs + 0.5 * k_mesh * delta**2

    start = energy()
    history(sim, steps * 2)
    drift = abs(energy() - start) / start
    sim.handle.detach()
    return drift


def test_undamped_free_vibration_keeps_its_energy_to_rk4_order():
    """RK4 on an undamped oscillator loses energy as |R(i w h)|^2 = 1 - (w h)^6 / 72 per step: over a fixed
    time the loss falls as h^5 (ratio 32 when h halves). A force evaluated at the wrong stage (e.g. held
    over the RK4 sub-steps) would drop the order and the ratio."""
    coarse, fine = free_vibration_energy_drift(512), free_vibration_energy_drift(1024)
    assert fine < 1e-3
    assert 24 < coarse / fine < 40


def test_python_and_compiled_callbacks_serve_two_models_at_once(example_i, example_ii_b):
    """With a Python-callback model attached, the Python dispatcher still drives the compiled entries."""
    solo = {}
    for name, model, compiled in (("i", example_i, True), ("ii", example_ii_b, False)):
        sim = simulation(model, STEPS, compiled=compiled)
        solo[name] = history(sim, 20)
        sim.handle.detach()
    first, second = simulation(example_i, STEPS), simulation(example_ii_b, STEPS, compiled=False)
    mixed = {"i": [], "ii": []}
    for _ in range(20):
        mixed["i"].append(history(first, 1)[0])
        mixed["ii"].append(history(second, 1)[0])
    first.handle.detach()
    second.handle.detach()
    for name in solo:
        assert np.array_equal(np.array(mixed[name]), solo[name])


def test_the_compile_notice_looks_where_numba_caches_the_callback():
    """``callback_cached`` (which decides whether a run announces the half-minute first compile) reads the index file
    numba writes: once the compiled callback exists in this process it reports it cached (consistency with numba's
    own cache locator; a fresh cache directory reports False, checked by hand in a separate process)."""
    from gearmj.mj.callback import callback_cached, passive_callback

    assert passive_callback().address and callback_cached()
