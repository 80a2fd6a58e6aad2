"""Run-ups: a drive command against time (a speed ramp, a speed or torque profile from a CSV file) on a system.

Profile. :class:`DriveProfile` holds a command against time, linear between its points: ``speed`` (rad/s of the
drive shaft, held by the speed servo of a speed drive, ``[drive] type = "speed"`` or ``--drive motor``) or
``torque`` (N m on the drive, whose speed then follows from the loads: a torque drive).

On the system. A run-up's coordinates are absolute rotations (no nominal motion is subtracted) and the meshes
read their phase from the pinion hinges, s = r_bp theta_p + s_0 (the actual phase). The speed servo is a damper
k_v on the motor hinge about the commanded speed, -k_v (phi' - Omega_cmd(t)): its damping row stays in the system
and k_v Omega_cmd is the run-up's command along the direction k_v e_motor. A speed-dependent load
-c (phi' - Omega_nominal) keeps c Omega_nominal as a constant load. A torque profile replaces the drive torque:
the base loads lose it, the direction is e_drive and the command T(t). Each command is held over an RK4 step
(MuJoCo holds a control over its step), so the two engines take the same steps (:class:`RunUpLoads`).
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gearmj.errors import ModelError
from gearmj.system.model import TrainSystem
from gearmj.units import to_si

PROFILE_KINDS = {"speed": "speed", "torque": "torque"}
#: recorded samples per period of the highest tracked order at the top speed (the order tracking's band limit)
RECORD_SAMPLES_PER_PERIOD = 32
RPM = 30.0 / math.pi


@dataclass(frozen=True)
class DriveProfile:
    """A drive command against time: ``kind`` "speed" (rad/s) or "torque" (N m) at ``times`` (s, from 0)."""

    kind: str
    times: np.ndarray
    values: np.ndarray
    label: str = ""

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def at(self, time: np.ndarray) -> np.ndarray:
        """The command at ``time`` (s), linear between the points."""
        return np.interp(time, self.times, self.values)

    def angle(self, time: np.ndarray) -> np.ndarray:
        """Integral of a speed command from 0 to ``time`` (rad), exact for the piecewise-linear profile."""
        steps = 0.5 * (self.values[1:] + self.values[:-1]) * np.diff(self.times)
        cumulative = np.concatenate([[0.0], np.cumsum(steps)])
        time = np.asarray(time, dtype=float)
        k = np.clip(np.searchsorted(self.times, time, side="right") - 1, 0, self.times.size - 2)
        dt = time - self.times[k]
        slope = (self.values[k + 1] - self.values[k]) / (self.times[k + 1] - self.times[k])
        return cumulative[k] + self.values[k] * dt + 0.5 * slope * dt**2

    def to_dict(self) -> dict:
        unit, scale = ("rpm", RPM) if self.kind == "speed" else ("n_m", 1.0)
        return {"kind": self.kind, "source": self.label, "times_s": self.times.tolist(),
                f"values_{unit}": (self.values * scale).tolist()}


def check_profile(profile: DriveProfile, where: str) -> DriveProfile:
    """The profile's own ranges (ModelError naming ``where``): two or more increasing times from 0, positive
    speeds, finite values."""
    times, values = profile.times, profile.values
    if times.ndim != 1 or times.size < 2 or times.shape != values.shape:
        raise ModelError(f"{where}: a drive profile needs at least two (time, value) points.")
    if times[0] != 0.0 or np.any(np.diff(times) <= 0):
        raise ModelError(f"{where}: the times must start at 0 s and increase (got {times[0]:.6g} s first).")
    if not np.all(np.isfinite(values)):
        raise ModelError(f"{where}: the values must be finite.")
    if profile.kind == "speed" and not np.all(values > 0):
        raise ModelError(f"{where}: speeds must be positive (lowest {values.min() * RPM:.6g} rpm); the mesh phase "
                         "follows a rotation in the nominal direction.")
    return profile


def linear_ramp(start: float, stop: float, duration: float) -> DriveProfile:
    """A speed ramp from ``start`` to ``stop`` (rad/s) over ``duration`` (s)."""
    if not duration > 0:
        raise ModelError(f"--duration {duration:.6g} s must be positive.")
    label = f"ramp {start * RPM:.6g}:{stop * RPM:.6g} rpm over {duration:.6g} s"
    return check_profile(DriveProfile("speed", np.array([0.0, duration]), np.array([start, stop]), label), "--ramp")


def parse_ramp(text: str, duration: str) -> DriveProfile:
    """``--ramp A:B`` (speeds with units: ``500:8000rpm``, ``500 rpm:8000 rpm``; plain numbers rad/s) and
    ``--duration T`` (``2s``, ``1.5 s``)."""
    parts = text.split(":")
    if len(parts) != 2:
        raise ModelError(f"--ramp {text!r} is not of the form A:B (e.g. 500:8000rpm).")
    unit = re.sub(r"^[\s0-9.eE+-]*", "", parts[1]).strip()

    def speed(part: str) -> float:
        part = part.strip()
        if unit and not re.search(r"[A-Za-z]", part):
            part = f"{part} {unit}"
        return to_si(_number(part), "speed", "--ramp")

    return linear_ramp(speed(parts[0]), speed(parts[1]), to_si(_number(duration), "time", "--duration"))


def _number(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return re.sub(r"^([0-9.eE+-]+)([A-Za-z])", r"\1 \2", text.strip())


#: a CSV header cell: name and unit, "speed [rpm]", "speed (rpm)", "time [s]"
HEADER = re.compile(r"^\s*(\w+)\s*[\[(]\s*([^\])]*)\s*[\])]\s*$")


def read_profile(path: str | Path) -> DriveProfile:
    """A profile from a CSV file: a header ``time [s], speed [rpm]`` (or ``torque [N*m]``, units in brackets or
    parentheses, any unit of the dimension), then one row per point (docs/orders.md)."""
    path = Path(path)
    try:
        rows = [row for row in csv.reader(path.read_text().splitlines()) if row and not row[0].startswith("#")]
    except FileNotFoundError:
        raise ModelError(f"profile file {str(path)!r} does not exist.") from None
    if len(rows) < 3 or len(rows[0]) != 2:
        raise ModelError(f"profile file {str(path)!r}: expected a header 'time [s], speed [rpm]' (or 'torque "
                         "[N*m]') and at least two rows of two numbers.")
    header = [HEADER.match(cell) for cell in rows[0]]
    if not all(header) or header[0].group(1).lower() != "time" or header[1].group(1).lower() not in PROFILE_KINDS:
        raise ModelError(f"profile file {str(path)!r}: header {rows[0]!r} must name 'time [unit]' and 'speed [unit]' "
                         "or 'torque [unit]'.")
    kind = header[1].group(1).lower()
    scales = []
    for match, dimension in zip(header, ("time", PROFILE_KINDS[kind])):
        scales.append(to_si(f"1 {match.group(2)}", dimension, f"{path.name} header {match.group(0).strip()!r}"))
    try:
        data = np.array([[float(cell) for cell in row] for row in rows[1:]])
    except ValueError as exc:
        raise ModelError(f"profile file {str(path)!r}: {exc} (every row after the header holds two numbers).") from None
    if data.shape[1] != 2:
        raise ModelError(f"profile file {str(path)!r}: every row holds two numbers.")
    profile = DriveProfile(kind, data[:, 0] * scales[0], data[:, 1] * scales[1], str(path))
    return check_profile(profile, f"profile file {str(path)!r}")


@dataclass(frozen=True)
class RunUpLoads:
    """The loads of a run-up on the system's coordinates: ``base`` + command ``direction`` (module docstring);
    ``actuator`` is the MuJoCo actuator whose control is the command, ``drive`` the driven hinge."""

    base: np.ndarray
    direction: np.ndarray
    actuator: str
    drive: int


def run_up_loads(system: TrainSystem, profile: DriveProfile, drive: int) -> RunUpLoads:
    """The run-up loads of ``profile`` on ``system`` driven at hinge ``drive`` (the motor rotor or the drive
    station); ModelError when the drive type does not fit the profile."""
    if any(part.turning for part in system.planetary):
        raise ModelError("a run-up of a train with a turning planet carrier is not supported (the lumped model holds "
                         "the carrier frame at its nominal speed); fix the carrier or run at constant speeds.")
    servo = [s for s in system.springs if s.kind == "servo"]
    base = system.lumped_loads.copy()  # the torques, the springs' preloads (MuJoCo has them from its springs)
    direction = np.zeros(system.size)
    for spring in system.springs:
        if spring.kind == "load" and spring.ground:
            at = spring.indices[0]
            base[at] += spring.damping * system.coordinates[at].speed
    if profile.kind == "speed":
        if not servo:
            raise ModelError("a speed profile drives a speed-holding motor: give [drive] type = \"speed\" or "
                             "--drive motor.")
        direction[servo[0].indices[0]] = servo[0].damping
        return RunUpLoads(base, direction, servo[0].name, drive)
    if servo:
        raise ModelError("a torque profile sets the drive torque: it needs a torque drive ([drive] type = "
                         "\"torque\"), not a speed-holding motor.")
    if system.torques[drive] == 0.0:
        raise ModelError("a torque profile needs a nonzero nominal drive torque (drive.torque or operating.torque): "
                         "MuJoCo applies it through the drive's torque actuator.")
    base[drive] -= system.torques[drive]
    direction[drive] = 1.0
    return RunUpLoads(base, direction, f"{system.coordinates[drive].name}_torque", drive)


def top_speed(system: TrainSystem, profile: DriveProfile, drive: int) -> float:
    """Highest drive speed of the run-up (rad/s): the profile's for a speed profile, else the nominal speed."""
    return float(profile.values.max()) if profile.kind == "speed" else system.coordinates[drive].speed


def run_up_timestep(system: TrainSystem, profile: DriveProfile, drive: int, steps_per_cycle: int, f_max: float,
                    timestep: float | None, steps_per_natural_period: int) -> float:
    """RK4 step of a run-up (s): ``timestep`` if given, else ``steps_per_cycle`` per cycle of the first mesh at the top
    speed and at least ``steps_per_natural_period`` per period of the highest natural frequency ``f_max``."""
    if timestep is not None:
        return timestep
    scale = system.coordinates[drive].speed / top_speed(system, profile, drive)
    return min(system.reference.period * scale / steps_per_cycle, 1.0 / (steps_per_natural_period * f_max))


def record_stride(h: float, highest_frequency: float) -> int:
    """Steps between recorded samples: at least :data:`RECORD_SAMPLES_PER_PERIOD` per period of
    ``highest_frequency`` (Hz)."""
    return max(1, int(1.0 / (h * RECORD_SAMPLES_PER_PERIOD * highest_frequency)))


def start_state(system: TrainSystem, speed_ratio: float, static_q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q, q') at t = 0 in absolute coordinates: the static deflection ``static_q`` turning at ``speed_ratio`` times
    the nominal speeds."""
    return static_q.copy(), system.speeds * speed_ratio


def rigid_motion(system: TrainSystem, drive: int, angle: np.ndarray, speed: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The rigid rotation of every coordinate (N, n) when the drive hinge turns by ``angle`` at ``speed`` (N,): the
    nominal kinematics (each hinge at its nominal speed ratio), zero for the translations."""
    ratio = system.speeds / system.coordinates[drive].speed
    return np.outer(angle, ratio), np.outer(speed, ratio)


@dataclass(frozen=True)
class RunUpRecord:
    """A run-up as recorded by an engine: absolute coordinates ``q`` and rates ``q_rate`` (N, n) at ``time`` (N,)."""

    time: np.ndarray
    q: np.ndarray
    q_rate: np.ndarray


def chunks(steps: int, stride: int, size: int = 1 << 16) -> list[tuple[int, int]]:
    """(first step, step count) of the pieces an engine integrates a run-up in: whole multiples of ``stride``, about
    ``size`` recorded samples each (bounded memory), the last piece the remainder."""
    length = stride * size
    return [(start, min(length, steps - start)) for start in range(0, steps, length)]


@dataclass(frozen=True)
class Track:
    """An order followed through a run-up: ``order`` of the rotation of coordinate ``hinge`` (whose angle it is
    tracked on, so that it falls on the blocks' bins), ``drive_order`` the same in orders of the drive."""

    label: str
    hinge: int
    order: float
    drive_order: float


def tracked_orders(system: TrainSystem, drive: int, mesh_orders: int) -> list[Track]:
    """Mesh orders 1..``mesh_orders`` of every mesh (on its pinion's hinge) and the first order of every shaft (on
    its first station's hinge). A mesh order is its mesh frequency over the drive speed (a planetary mesh's, in the
    carrier frame, z_s (Omega_s - Omega_c)); the meshes of a planetary set share theirs, listed once as the set's."""
    names = {c.name: j for j, c in enumerate(system.coordinates)}
    speed = system.coordinates[drive].speed
    owner = {mesh: part.name for part in system.planetary for mesh in part.mesh_names}
    tracks, seen = [], set()
    for mesh in system.meshes:
        label = owner.get(mesh.name, "" if system.single_pair else mesh.name)
        if label in seen:
            continue
        seen.add(label)
        hinge = mesh.pinion_hinge
        if mesh.name in owner and system.coordinates[hinge].speed == 0.0:  # a held sun: tracked on the drive
            hinge = drive
        ratio = system.coordinates[hinge].speed / speed
        first = mesh.pair.pinion.teeth if mesh.name not in owner else 2.0 * math.pi / (mesh.period * speed) / ratio
        tracks += [Track(f"{label} mesh order {j}".lstrip(), hinge, j * first, j * first * ratio)
                   for j in range(1, mesh_orders + 1)]
    for shaft in system.shafts:
        hinge = names[shaft.stations[0].coordinate]
        tracks.append(Track(f"{shaft.name} 1x", hinge, 1.0, system.coordinates[hinge].speed / speed))
    return tracks


def shaft_angles(system: TrainSystem) -> dict[str, int]:
    """The hinge of every shaft's first station, by shaft name (its absolute angle is the shaft's rotation)."""
    names = {c.name: j for j, c in enumerate(system.coordinates)}
    return {shaft.name: names[shaft.stations[0].coordinate] for shaft in system.shafts}
