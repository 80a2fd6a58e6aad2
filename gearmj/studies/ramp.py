"""A run-up of a pair or a train on either engine, resampled to the order domain (docs/orders.md, section 8).

The drive follows a :class:`gearmj.system.drive.DriveProfile`: a speed profile drives the train's speed-holding
motor (a torque drive is given the default motor of ``--drive motor``, and the run says so); a torque profile sets
the drive torque of a torque drive. Both engines integrate the same system with the same RK4 steps in absolute
coordinates, the mesh phase following the pinions' actual rotation (:mod:`gearmj.lumped.ramp`,
:mod:`gearmj.mj.ramp`), from the static deflection turning at the profile's first speed. The outputs are those of a
steady run about the rigid motion (the command's for a speed profile, the drive's own for a torque profile), plus
every shaft's absolute angle ``<shaft>_angle_rad``; the order tracks and waterfalls
(:mod:`gearmj.analysis.run_up`) are the JSON's ``run_up``. The mesh laws are those of the nominal operating point
(the LTV model): loaded stiffness at the nominal torque, speed-dependent friction at the nominal speed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from gearmj.analysis.orders import TrackingOptions
from gearmj.analysis.result import RunResult
from gearmj.analysis.run_up import order_tracks, tracked_outputs, waterfalls
from gearmj.errors import ModelError
from gearmj.friction import depends_on_speed
from gearmj.lumped.assembly import as_train
from gearmj.model.resolve import speed_driven
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.system import TrainSystem, assumption_warnings, compile_system, evaluate, static_state
from gearmj.system.build import drive_hinge
from gearmj.system.contact import lowest_line_loads
from gearmj.system.drive import (RPM, DriveProfile, RunUpRecord, record_stride, rigid_motion, run_up_loads,
                                 run_up_timestep, shaft_angles, top_speed, tracked_orders)
from gearmj.system.timestep import STEPS_PER_NATURAL_PERIOD, check_rk4_stability, highest_natural_frequency

ENGINES = ("lumped", "mujoco")


@dataclass(frozen=True)
class RunUpOptions:
    """Options of a run-up: ``dof``, ``steps_per_cycle`` (RK4 steps per cycle of the first mesh at the top speed) and
    ``timestep`` (s) as for a run (None: the model's); ``mesh_orders`` tracked per mesh; the order tracking's
    blocks; ``outputs`` tracked (None: all but the pair loads); ``compiled`` MuJoCo callback."""

    dof: int | None = None
    steps_per_cycle: int | None = None
    timestep: float | None = None
    mesh_orders: int = 4
    tracking: TrackingOptions = TrackingOptions()
    outputs: tuple[str, ...] | None = None
    compiled: bool = True


@dataclass(frozen=True)
class RunUpSetup:
    """A run-up ready for an engine: the system, its loads, the command per step and the recording."""

    train: GearTrain
    system: TrainSystem
    profile: DriveProfile
    loads: object
    commands: np.ndarray
    h: float
    stride: int
    q0: np.ndarray
    q_rate0: np.ndarray
    f_max: float
    notes: tuple[str, ...]


def prepare(model: GearPair | GearTrain, profile: DriveProfile, options: RunUpOptions = RunUpOptions()) -> RunUpSetup:
    """Compile the system and everything both engines need for the run-up of ``profile`` (module docstring)."""
    train = as_train(model)
    notes = []
    if profile.kind == "speed" and train.drive.type != "speed":
        train = speed_driven(train)
        notes.append("speed profile: the torque drive is replaced by a speed-holding motor on a compliant coupling "
                     "(as --drive motor).")
    if any(depends_on_speed(m.pair) for m in train.meshes.values()):
        notes.append("run-up: the friction coefficients are those of the nominal speed (the mesh tables of the "
                     "LTV model are not recomputed along the ramp).")
    system = compile_system(train, options.dof)
    drive = drive_hinge(train, system)
    loads = run_up_loads(system, profile, drive)
    solver = train.solver
    f_max = highest_natural_frequency(system)
    h = run_up_timestep(system, profile, drive, options.steps_per_cycle or solver.steps_per_cycle, f_max,
                        options.timestep or solver.timestep, STEPS_PER_NATURAL_PERIOD)
    check_rk4_stability(h, f_max)
    steps = int(math.ceil(profile.duration / h))
    highest = max(t.drive_order for t in tracked_orders(system, drive, options.mesh_orders))
    stride = record_stride(h, (highest + 0.5 * highest / options.mesh_orders) * top_speed(system, profile, drive)
                           / (2 * math.pi))
    commands = profile.at(np.arange(steps) * h)
    ratio = (profile.values[0] if profile.kind == "speed" else system.coordinates[drive].speed) \
        / system.coordinates[drive].speed
    # the servo's command k_v Omega_cmd is balanced by its damping at the commanded speed; a drive torque is a load
    start_loads = loads.base + (loads.direction * commands[0] if profile.kind == "torque" else 0.0)
    q0 = static_state(dataclasses.replace(system, torques=start_loads)).q
    return RunUpSetup(train, system, profile, loads, commands, h, stride, q0, system.speeds * ratio, f_max,
                      tuple(notes))


def integrate(setup: RunUpSetup, engine: str, compiled: bool = True) -> RunUpRecord:
    """The run-up record of ``engine``."""
    if engine not in ENGINES:
        raise ModelError(f"engine = {engine!r} is not one of {', '.join(ENGINES)}.")
    args = (setup.system, setup.loads, setup.commands, setup.h, setup.stride, setup.q0, setup.q_rate0)
    if engine == "lumped":
        from gearmj.lumped.ramp import run_up_lumped

        return run_up_lumped(*args)
    if setup.system.dof == 1:
        raise ModelError("--dof 1: the MuJoCo engine models the shafts on their bearings (dof 6 or 12; use --engine "
                         "lumped for the torsional model).")
    from gearmj.mj.ramp import run_up_mujoco

    return run_up_mujoco(*args, compiled=compiled)


def relative_record(setup: RunUpSetup, record: RunUpRecord) -> tuple[np.ndarray, np.ndarray, dict, dict]:
    """The record about the rigid motion (q, q') and every mesh's actual roll distance and its rate {mesh: (m, m/s)}."""
    system, drive = setup.system, setup.loads.drive
    if setup.profile.kind == "speed":
        angle, speed = setup.profile.angle(record.time), setup.profile.at(record.time)
    else:
        angle, speed = record.q[:, drive], record.q_rate[:, drive]
    rigid, rigid_rate = rigid_motion(system, drive, angle, speed)
    roll = {m.name: m.pinion_radius * record.q[:, m.pinion_hinge] + m.roll_offset for m in system.meshes}
    rate = {m.name: m.pinion_radius * record.q_rate[:, m.pinion_hinge] for m in system.meshes}
    return record.q - rigid, record.q_rate - rigid_rate, roll, rate


def record_outputs(setup: RunUpSetup, record: RunUpRecord) -> dict[str, np.ndarray]:
    """Every output of the system about the rigid motion, and every shaft's absolute angle ``<shaft>_angle_rad``."""
    system = setup.system
    outputs = evaluate(system, record.time, *relative_record(setup, record))
    return outputs | {f"{shaft}_angle_rad": record.q[:, hinge] for shaft, hinge in shaft_angles(system).items()}


def face_line_loads(setup: RunUpSetup, record: RunUpRecord) -> dict[str, float]:
    """The smallest slice line load (N/m) of every linear 12-DOF helical mesh along the run-up
    (:func:`gearmj.system.contact.lowest_line_loads` at the meshes' actual roll): negative where the face pulls."""
    q, q_rate, roll, _ = relative_record(setup, record)
    return lowest_line_loads(setup.system, record.time, q, q_rate, roll)


def run_up(model: GearPair | GearTrain, profile: DriveProfile, engine: str | None = None,
           options: RunUpOptions = RunUpOptions()) -> RunResult:
    """The run-up of ``model`` under ``profile`` on ``engine`` (default ``solver.engine``) with its order analysis."""
    setup = prepare(model, profile, options)
    engine = setup.train.solver.engine if engine is None else engine
    record = integrate(setup, engine, options.compiled)
    outputs = record_outputs(setup, record)
    system, drive = setup.system, setup.loads.drive
    tracks = tracked_orders(system, drive, options.mesh_orders)
    names = list(options.outputs) if options.outputs is not None else tracked_outputs(outputs)
    unknown = [n for n in names if n not in outputs]
    if unknown:
        raise ModelError(f"run-up outputs {', '.join(unknown)} are not outputs of the model; outputs: "
                         f"{', '.join(tracked_outputs(outputs))}.")
    chosen = {name: outputs[name] for name in names}
    angles = {t.hinge: record.q[:, t.hinge] for t in tracks}
    dte = {name: values for name, values in chosen.items() if name.endswith("dte_m")}
    max_order = (options.mesh_orders + 0.5) * max(t.drive_order for t in tracks) / options.mesh_orders
    speed = record.q_rate[:, drive]
    followed, notes = order_tracks(record.time, chosen, angles, tracks, options.tracking)
    warnings = list(setup.notes) + assumption_warnings(outputs, None, setup.h, setup.f_max,
                                                       face_line_loads(setup, record)) + notes
    warnings += _resolution_warning(setup, speed)
    analysis = {"profile": setup.profile.to_dict(), "timestep_s": setup.h, "record_step_s": setup.h * setup.stride,
                "steps": len(setup.commands), "drive_speed_rpm": {"times_s": record.time[::64].tolist(),
                                                                  "values": (speed[::64] * RPM).tolist()},
                "tracks": followed,
                "waterfall": waterfalls(record.time, dte, record.q[:, drive], max_order, options.tracking)}
    first = system.reference
    return RunResult(engine, system.dof, record.time, outputs, 1.0 / first.period, {}, None, warnings,
                     {"method": "run-up", "run_up": analysis})


def _resolution_warning(setup: RunUpSetup, speed: np.ndarray) -> list[str]:
    """A torque profile whose speed went beyond the nominal, for which the step was chosen."""
    if setup.profile.kind != "torque":
        return []
    nominal = setup.system.coordinates[setup.loads.drive].speed
    top = float(speed.max())
    per_cycle = setup.system.reference.period * nominal / top / setup.h
    if per_cycle < 64:
        return [f"run-up: the drive reached {top * RPM:.6g} rpm, where a mesh cycle has only {per_cycle:.1f} RK4 steps "
                "(the step was chosen at the nominal speed); lower solver.timestep."]
    return []
