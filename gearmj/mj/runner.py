"""Headless MuJoCo runs of a pair or a train: RK4, mesh callback, ``mujoco.rollout``, steady-state detection.

The timestep fills a cycle of the first mesh with an integer number of RK4 steps, at least
``solver.steps_per_cycle`` and at least :data:`gearmj.system.timestep.STEPS_PER_NATURAL_PERIOD` steps per period
of the highest natural frequency of the frozen-time systems (``solver.timestep`` overrides). The run starts from
a given state about the nominal motion (the layer above passes the lumped periodic steady state, so there is no
transient to wait for), the static deflection of the averaged system (``initial="static"``) or the unloaded gears
at nominal speed (``"rest"``). It goes period by period (the common period of the meshes, else one cycle of the
first mesh) until the first mesh's DTE of two consecutive periods agrees within ``tolerance`` of its
oscillation or ``cycles`` cycles of the first mesh are done, then analyses the last whole periods.
"""

from __future__ import annotations

import math
import os
import sys

import mujoco
import mujoco.rollout
import numpy as np

from gearmj import budget
from gearmj.analysis.result import RunResult
from gearmj.analysis.spectra import mesh_harmonics, shaft_order_spectra
from gearmj.errors import ModelError, SimulationError
from gearmj.friction import is_frictionless
from gearmj.mj.builder import CLOCK_JOINT, build_mjcf
from gearmj.mj.callback import REGISTRY, attach, callback_cached, joint_addresses
from gearmj.mj.events import ContactEvents
from gearmj.mj.frames import frame_map
from gearmj.sanity import require_finite, resolution_change
from gearmj.system import StartState, TrainSystem, assumption_warnings, evaluate, rest_state, static_state
from gearmj.system.contact import contact_messages, lowest_line_loads, record_contact
from gearmj.system.outputs import mesh_summary
from gearmj.system.timestep import check_rk4_stability, highest_natural_frequency, mujoco_steps, table_positions

INITIAL_STATES = ("static", "rest")
ANALYSED_PERIODS = 2
#: the state MuJoCo rolls out: time, qpos, qvel, act, ...
STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


def compile_model(system: TrainSystem, timestep: float) -> mujoco.MjModel:
    """Compile the MJCF of ``system`` in memory (mesh assets passed as bytes); a model MuJoCo refuses is a
    ModelError with MuJoCo's first line (gearmj.model.validate should have caught it)."""
    xml, assets = build_mjcf(system, timestep)
    with REGISTRY.suspended():
        try:
            return mujoco.MjModel.from_xml_string(xml, assets)
        except ValueError as exc:
            raise ModelError(f"MuJoCo refuses the model: {str(exc).splitlines()[0].removeprefix('Error: ')}.") from None


def check_actual_phase(system: TrainSystem, phase: str) -> None:
    """Refuse the actual mesh phase under constant torques when any mesh has sliding friction.

    He's brake torque (T_p r_bg / r_bp) ignores the friction loss, so the train decelerates and the
    actual phase drifts (Example I at mu = 0.2: 104.7 -> 48.7 rad/s in 10 cycles).
    """
    if phase == "actual" and system.planetary:
        raise ModelError("phase = 'actual' is not available with a planetary set (its meshes run in the carrier "
                         "frame at the nominal phase); use the nominal phase.")
    servo = any(spring.ground for spring in system.springs)
    if phase == "actual" and not servo and not all(is_frictionless(m.pair) for m in system.meshes):
        raise ModelError(
            "phase = 'actual' with constant torques and sliding friction: He's brake torque T_p r_bg/r_bp ignores "
            "the friction loss, so the train decelerates and the actual mesh phase drifts; use drive = 'motor' "
            "(--drive motor) or the nominal phase.")


class Simulation:
    """A compiled system with its MjData and attached mesh callback, stepped by ``mujoco.rollout`` -- with a contact law
    (and no planetary set) with its contact changes event-located (:class:`gearmj.mj.events.ContactEvents`)."""

    def __init__(self, system: TrainSystem, steps: int, phase: str = "nominal", compiled: bool = True,
                 timestep: float | None = None) -> None:
        self.system, self.steps, self.phase = system, steps, phase
        self.mj_model = compile_model(system, timestep or system.reference.period / steps)
        self.data = mujoco.MjData(self.mj_model)
        self.handle = attach(self.mj_model, self.data, system, phase, compiled)
        self.addresses = joint_addresses(self.mj_model, [c.name for c in system.coordinates])
        self.clock = int(joint_addresses(self.mj_model, [CLOCK_JOINT])[0])
        self.frames = frame_map(system)
        self.events = (ContactEvents(self.mj_model, self.data, system, self.addresses, self.clock, phase, self.handle)
                       if self.handle.holds else None)
        mujoco.mj_resetDataKeyframe(self.mj_model, self.data, 0)  # nominal speeds, torques, servo commands

    def set_state(self, start: StartState) -> None:
        """The nominal motion at t = 0 plus the state ``start`` about it (coordinates of the system; a planetary
        set's joints from them by the inverse of :mod:`gearmj.mj.frames`' map)."""
        d = self.data
        mujoco.mj_resetDataKeyframe(self.mj_model, d, 0)
        d.time = 0.0
        q, q_rate = start.q, start.q_rate
        if self.frames is not None:
            t, t_rate = self.frames.matrices(0.0, self.system.size)
            q = np.linalg.solve(t, q)
            q_rate = np.linalg.solve(t, q_rate - t_rate @ q)
        d.qpos[self.addresses] = q
        d.qvel[self.addresses] = self.system.speeds + q_rate
        d.qpos[self.clock], d.qvel[self.clock] = 0.0, 1.0

    def advance(self, steps: int, control: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Step ``steps`` times (``mujoco.rollout``, no Python in the loop); (time, qpos, qvel) after each step.
        ``control`` (steps, nu): the actuator controls of each step (default: the current ones held).

        Raises SimulationError when MuJoCo diverges (its bad-acceleration warning or a non-finite state).
        """
        m, d = self.mj_model, self.data
        start = np.empty(mujoco.mj_stateSize(m, STATE))
        mujoco.mj_getState(m, d, start, STATE)
        control = np.tile(d.ctrl, (steps, 1)) if control is None else control
        if self.events is not None:
            states = self.events.advance(start, control)
        else:
            states = mujoco.rollout.rollout(m, d, start, control, nstep=steps)[0][0]
        bad = int(d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)
        if bad or not np.all(np.isfinite(states[-1])):
            time = states[np.argmin(np.all(np.isfinite(states), axis=1)), 0] if not bad else states[-1, 0]
            raise SimulationError(f"the MuJoCo simulation diverged near t = {time:.6g} s (MuJoCo reset it {bad} times); "
                             f"the timestep {m.opt.timestep:.3g} s is too coarse or the model is unstable: raise "
                             "solver.steps_per_cycle or lower solver.timestep.")
        mujoco.mj_setState(m, d, states[-1], STATE)
        return states[:, 0], states[:, 1:1 + m.nq], states[:, 1 + m.nq:1 + m.nq + m.nv]

    def coordinates(self, time: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The system's coordinates and rates about the nominal motion (joint values minus the nominal rotation
        Omega t, joint rates minus Omega) along a record."""
        speeds = self.system.speeds
        q, q_rate = qpos[:, self.addresses] - time[:, None] * speeds, qvel[:, self.addresses] - speeds
        if self.frames is None:
            return q, q_rate
        return self.frames.apply(time, q, q_rate)

    def record(self, time: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> tuple:
        """(q, q', roll) of a record: the coordinates about the nominal motion and, with the actual phase, each
        mesh's roll distance from its pinion hinge (else None: the nominal phase)."""
        q, q_rate = self.coordinates(time, qpos, qvel)
        roll = None
        if self.phase == "actual":
            hinges = qpos[:, self.addresses]
            roll = {m.name: m.pinion_radius * hinges[:, m.pinion_hinge] + m.roll_offset for m in self.system.meshes}
        return q, q_rate, roll

    def outputs(self, time: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> dict[str, np.ndarray]:
        """Every output of the system along a record (:func:`gearmj.system.evaluate`)."""
        return evaluate(self.system, time, *self.record(time, qpos, qvel))

    def first_dte(self, time: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        return self.coordinates(time, qpos, qvel)[0] @ self.system.reference.dte_row(self.system.size)


def run_mujoco(system: TrainSystem, *, phase: str = "nominal", start: StartState | None = None,
               initial: str = "static", multiplier: float | None = None, cycles: int | None = None,
               steps: int | None = None, timestep: float | None = None, harmonics: int | None = None,
               tolerance: float = 1e-6, compiled: bool = True, progress: bool = False, view: bool = False) -> RunResult:
    """Dynamic response of ``system`` (a pair or a train, :func:`gearmj.system.compile_system`) by MuJoCo with the
    mesh-force callback.

    ``start`` is the state at t = 0 about the nominal motion (e.g. the lumped periodic steady state, whose largest
    Floquet multiplier ``multiplier`` is then reported); without it ``initial`` is ``"static"`` or ``"rest"``.
    ``steps`` fixes the RK4 steps per cycle of the first mesh (else chosen from the highest natural frequency, or
    from ``timestep``); ``cycles`` bounds the run in cycles of the first mesh (default ``solver.cycles``).
    ``phase`` is ``"nominal"`` (s = r_bp Omega_p t, the LTV model) or ``"actual"`` (s = r_bp phi_p).
    ``compiled=False`` uses the Python reference callback.
    """
    if initial not in INITIAL_STATES:
        raise ModelError(f"initial = {initial!r} is not one of {', '.join(INITIAL_STATES)}.")
    solver = system.meshes[0].pair.solver
    check_actual_phase(system, phase)
    f_max = highest_natural_frequency(system)
    requested_steps, requested_timestep = steps, None if steps else timestep or solver.timestep
    samples = table_positions(system)
    if steps:  # a whole number of steps per table interval, as the lumped engine
        steps = samples * math.ceil(steps / samples)
    else:
        steps = mujoco_steps(system, solver.steps_per_cycle, f_max, requested_timestep)
    h = system.reference.period / steps
    check_rk4_stability(h, f_max)
    if progress and compiled and not callback_cached():
        print("gearmj: compiling the MuJoCo mesh callback (once after install, about half a minute)",
              file=sys.stderr, flush=True)
    sim = Simulation(system, steps, phase, compiled)
    sim.set_state(start if start is not None else (static_state(system) if initial == "static" else rest_state(system)))
    common = system.period
    chunk = steps * common.cycles[0] if common.period is not None else steps
    cycles = solver.cycles if cycles is None else cycles
    limit = max(ANALYSED_PERIODS + 1, math.ceil(cycles * steps / chunk))
    kept, run = (budget.mujoco_cost(system.size, count * chunk, 1) for count in (ANALYSED_PERIODS + 1, limit))
    budget.require(f"a MuJoCo run of {limit * chunk} steps", budget.Cost(kept.memory, run.seconds),
                   "use fewer solver.cycles or steps per cycle")
    records, steady_reached, done = [], False, 0
    bar = _progress(limit, progress)
    while done < limit:
        records = records[-ANALYSED_PERIODS:] + [sim.advance(chunk)]  # the last periods only (long error periods)
        done += 1
        if bar is not None:
            bar.update(1)
        if view:
            _show(sim)
        if done >= ANALYSED_PERIODS + 1 and _periodic(sim, records[-2:], tolerance):
            steady_reached = True
            break
    if bar is not None:
        bar.close()
    sim.handle.detach()
    periods = min(ANALYSED_PERIODS, len(records))
    time, qpos, qvel = (np.concatenate([r[k] for r in records[-periods:]]) for k in range(3))
    record = sim.record(time, qpos, qvel)
    outputs = evaluate(system, time, *record)
    require_finite("the MuJoCo run", time, outputs)
    orders = solver.harmonics if harmonics is None else harmonics
    meshes = [(m.name, m.period, m.cycles) for m in system.meshes]
    spectra = mesh_harmonics(time, outputs, meshes, periods if common.period is not None else None, orders, steps)
    contact = record_contact(system, time, *record, located=sim.events is not None)
    warnings = contact_messages(contact) + assumption_warnings(outputs, multiplier, h, f_max,
                                                               lowest_line_loads(system, time, *record))
    if any(m.nonlinear and m.kind == "helical" for m in system.meshes):
        warnings.append("mesh.contact: the 12-DOF helical law's contact-line slices take the contact law at every RK4 "
                        "stage; their contact changes are not event-located.")
    changed = resolution_change(requested_steps, requested_timestep, steps, system.reference.period,
                                f"a multiple of the {samples} stiffness table positions per mesh cycle")
    warnings += [changed] if changed else []
    if not steady_reached:
        warnings.append(f"MuJoCo run: no steady state within {done * chunk // steps} mesh cycles (DTE change "
                        f"above {tolerance:g} of its oscillation); the spectra may contain transient residue.")
    extra = {"phase": phase, "initial": "given" if start is not None else initial, "steps_per_cycle": steps,
             "cycles_run": done * chunk // steps, "compiled_callback": compiled,
             "highest_natural_frequency_hz": f_max}
    if common.period is not None:
        extra["spectrum"] = shaft_order_spectra(outputs, periods * common.cycles[0], system.reference.pair.pinion.teeth,
                                                orders)
    if contact:
        extra["contact"] = next(iter(contact.values())) if system.single_pair else contact
    return RunResult("mujoco", system.dof, time, outputs, 1.0 / system.reference.period, spectra, multiplier,
                     warnings, extra | mesh_summary(system))


def _periodic(sim: Simulation, last_two: list, tolerance: float) -> bool:
    """True when the first mesh's DTE of the last two recorded periods agrees within ``tolerance`` of its oscillation."""
    dte = [sim.first_dte(time, qpos, qvel) for time, qpos, qvel in last_two]
    scale = float(np.ptp(dte[1])) or 1.0
    return float(np.abs(dte[1] - dte[0]).max()) <= tolerance * scale


def _progress(total: int, enabled: bool):
    if not (enabled and sys.stderr.isatty()):
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="period", desc="mujoco", file=sys.stderr)


def _show(sim: Simulation) -> None:
    """Open (once) and refresh the passive MuJoCo viewer, where a display exists."""
    if not hasattr(sim, "viewer"):
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or sys.platform == "darwin"):
            print("gearmj: warning: --view needs a display; running headless.", file=sys.stderr)
            sim.viewer = None
        else:
            import mujoco.viewer

            sim.viewer = mujoco.viewer.launch_passive(sim.mj_model, sim.data)
    if sim.viewer is not None:
        sim.viewer.sync()
