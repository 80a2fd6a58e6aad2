"""MuJoCo model of a helical planetary set (ring or carrier held): six-DOF bodies and the contact-line mesh law.

A consistency check of the six-DOF lumped model (:mod:`gearmj.planetary.helical_system`) with a Python callback
(``gearmj run --engine mujoco`` takes the set through the train system instead: :mod:`gearmj.mj.planetary`, the
compiled callback). Bodies: the sun, the ring and the carrier, each on three world slides, two tilting hinges (x, y) and its spin hinge (z, last, so the tilt axes stay in
the housing frame); every planet a child body of the carrier at its pin, rotated by psi_n, on slides along its
radius, tangent and axis, tilting hinges about the radius and the tangent and its spin hinge. Every bearing and pin
is a joint spring and damper with the lumped model's values (a pin's joint coordinates are exactly the pin
deflections of :func:`gearmj.planetary.helical_lumped.out_of_plane_rows` and
:func:`gearmj.planetary.lumped.bearing_rows`). MuJoCo integrates the exact rigid-body motion of the deflected
bodies; the lumped model is its linearisation (the spins' gyroscopic moments on the tilts included).

Mesh law (``mjcb_passive``): the set's coordinates are q = A B(t) (qpos - nominal) with A the linear map of the joint
deviations onto Lin & Parker's carrier-frame coordinates (u = r theta; a planet's absolute coordinates are its joint
coordinates plus the carrier's motion at its pin), B(t) the turn of the central members' world translations and
tilts by -Omega_c t into the carrier frame, the nominal motion the spins at their kinematic speeds. The frame's
Coriolis, centripetal and gyroscopic effects and the planets' centrifugal force are MuJoCo's own multibody dynamics. The mesh
loads Q = -(K(t) q + C(t) q'), the tables of all meshes summed and interpolated linearly in t / T as the lumped
engine does, and the static forces F (the sun torque and the output's ideal reaction) enter as (A B)^T (Q + F).

Rigid-rotation hold: the lumped model eliminates the set's rigid rotation r with the projection I - M r r^T / (r^T M r)
(:mod:`gearmj.planetary.reduction`), so friction's loss and the frame terms' component along r do not change its
nominal speed. MuJoCo integrates the free rotation, so the callback removes from Q + F their component along r, less
that of the lumped frame terms r^T (K_0 q + C_0 q') which MuJoCo's own Coriolis and centripetal forces carry, as the
spur sets' callback does (:mod:`gearmj.mj.frames`): along = r . (Q + F) - r^T (K_0 q + C_0 q'), Q + F -= along M r /
(r^T M r). Without friction and with the carrier held this term is zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from gearmj.errors import ModelError, SimulationError
from gearmj.planetary.helical_lumped import CENTRAL, central_index, planet_index, time_invariant_parts
from gearmj.planetary.model import kinematics

if TYPE_CHECKING:  # the engines do not import each other: the lumped system is built by the caller
    from gearmj.planetary.helical_system import HelicalPlanetaryLTV

#: joints of a central member and of a planet, in the six coordinates' order
CENTRAL_JOINTS = (("x", "slide", "1 0 0"), ("y", "slide", "0 1 0"), ("z", "slide", "0 0 1"),
                  ("tx", "hinge", "1 0 0"), ("ty", "hinge", "0 1 0"), ("rot", "hinge", "0 0 1"))
PLANET_JOINTS = (("radial", "slide", "1 0 0"), ("tangential", "slide", "0 1 0"), ("z", "slide", "0 0 1"),
                 ("tr", "hinge", "1 0 0"), ("tt", "hinge", "0 1 0"), ("rot", "hinge", "0 0 1"))


@dataclass
class HelicalMujocoSet:
    """The MuJoCo model of a set and the map of its joints onto the lumped coordinates (module doc)."""

    model: mujoco.MjModel
    ltv: HelicalPlanetaryLTV
    joint_map: np.ndarray        # A: (42, nv) joint deviations (world axes) -> lumped coordinates at t = 0
    speeds: np.ndarray           # (nv,) nominal joint speeds, rad/s (0 for slides and tilts)
    stiffness: np.ndarray        # (P, n, n) summed mesh stiffness over the period, lumped coordinates
    damping: np.ndarray          # (P, n, n)
    force: np.ndarray            # (n,) static forces, lumped coordinates
    frame_speed: float = 0.0     # Omega_c, rad/s: the central members' world joints turned into the carrier frame
    hold: np.ndarray | None = None  # (4, n): r, M r / r.M r, r^T K_0, r^T C_0 (module doc); None without rigid rotation

    def frame(self, time: float) -> tuple[np.ndarray, np.ndarray]:
        """(B, B'): the central members' world x, y and tilts turned by -Omega_c t into the carrier frame."""
        B, rate = np.eye(self.joint_map.shape[1]), np.zeros((self.joint_map.shape[1],) * 2)
        angle = self.frame_speed * time
        c, s = math.cos(angle), math.sin(angle)
        turn = np.array([[c, s], [-s, c]])
        turn_rate = self.frame_speed * np.array([[-s, c], [-c, -s]])
        for name in CENTRAL:
            for start in (central_index(name), central_index(name) + 3):
                B[start:start + 2, start:start + 2] = turn
                rate[start:start + 2, start:start + 2] = turn_rate
        return B, rate

    def coordinates(self, qpos: np.ndarray, qvel: np.ndarray, time: float) -> tuple[np.ndarray, np.ndarray]:
        """(q, q') lumped coordinates of a MuJoCo state at ``time`` (s)."""
        B, rate = self.frame(time)
        deviation = qpos - self.speeds * time
        return self.joint_map @ B @ deviation, self.joint_map @ (B @ (qvel - self.speeds) + rate @ deviation)

    def passive(self, model, data) -> None:
        """``mjcb_passive``: the mesh loads and static forces as generalized forces (module doc)."""
        q, rate = self.coordinates(data.qpos, data.qvel, data.time)
        count = self.stiffness.shape[0]
        position = (data.time / self.ltv.system.period) % 1.0 * count
        j0 = int(position) % count
        w = position - math.floor(position)
        j1 = (j0 + 1) % count
        loads = -((1 - w) * self.stiffness[j0] + w * self.stiffness[j1]) @ q \
            - ((1 - w) * self.damping[j0] + w * self.damping[j1]) @ rate
        total = loads + self.force
        if self.hold is not None:
            rigid, weighted, k_row, c_row = self.hold
            total -= (rigid @ total - k_row @ q - c_row @ rate) * weighted
        data.qfrc_passive[:] += (self.joint_map @ self.frame(data.time)[0]).T @ total


def _body(name: str, joints, params_row, inertial: tuple[float, float, float], pos: str = "0 0 0",
          euler: str = "0 0 0", children: str = "") -> str:
    lines = [f'<body name="{name}" pos="{pos}" euler="{euler}">']
    for (axis, kind, vector), (stiffness, damping) in zip(joints, params_row):
        lines.append(f'<joint name="{name}_{axis}" type="{kind}" axis="{vector}" stiffness="{stiffness!r}" '
                     f'damping="{damping!r}" limited="false"/>')
    mass, tilt, polar = inertial
    lines.append(f'<inertial pos="0 0 0" mass="{mass!r}" diaginertia="{tilt!r} {tilt!r} {polar!r}"/>')
    return "\n".join(lines) + children + "</body>"


def _finite(value: float) -> float:
    if math.isinf(value):
        raise ModelError("the MuJoCo star set needs every bearing finite (a rigid bearing has no joint to hold).")
    return value


def build_mujoco_set(ltv: HelicalPlanetaryLTV, steps: int) -> HelicalMujocoSet:
    """The MuJoCo model of ``ltv``'s set (ring or carrier held) with ``steps`` RK4 steps per mesh period."""
    pset = ltv.helical.transverse
    if pset.operating.fixed == "sun":
        raise ModelError("sun.fixed = true: the MuJoCo helical set holds the ring or the carrier; use the lumped "
                         "engine for a held sun.")
    params = ltv.params
    planar = params.planar
    hold = {name: getattr(planar, name).torsional_stiffness for name in CENTRAL}
    hold_damping = {name: getattr(planar, name).torsional_damping for name in CENTRAL}
    bodies = {}
    for name in CENTRAL:
        member, out = getattr(planar, name), getattr(params, name)
        r = member.radius
        row = [(_finite(member.bearing_stiffness), member.bearing_damping)] * 2
        row += [(_finite(out.axial_stiffness), out.axial_damping)] + [(_finite(out.tilt_stiffness), out.tilt_damping)] * 2
        row += [(hold[name] * r * r, hold_damping[name] * r * r)]
        bodies[name] = (row, (member.mass, out.diametral_inertia, member.rotational_mass * r * r))
    planet, pin, r_bp = planar.planet, params.planet, planar.planet.radius
    pin_row = [(planet.radial_stiffness, planet.radial_damping), (planet.tangential_stiffness, planet.tangential_damping),
               (pin.axial_stiffness, pin.axial_damping), (pin.tilt_stiffness, pin.tilt_damping),
               (pin.tilt_stiffness, pin.tilt_damping), (0.0, 0.0)]
    r_c = planar.carrier.radius
    children = "".join(_body(f"planet{n + 1}", PLANET_JOINTS, pin_row,
                             (planet.mass, pin.diametral_inertia, planet.rotational_mass * r_bp * r_bp),
                             pos=f"{r_c * math.cos(psi)!r} {r_c * math.sin(psi)!r} 0", euler=f"0 0 {psi!r}")
                       for n, psi in enumerate(planar.planet_angles))
    world = "".join(_body(name, CENTRAL_JOINTS, *bodies[name], children=children if name == "carrier" else "")
                    for name in CENTRAL)
    h = ltv.system.period / steps
    xml = (f'<mujoco><compiler angle="radian"/><option timestep="{h!r}" integrator="RK4" gravity="0 0 0"/>'
           f"<worldbody>{world}</worldbody></mujoco>")
    model = mujoco.MjModel.from_xml_string(xml)
    return HelicalMujocoSet(model, ltv, joint_map(ltv), nominal_speeds(ltv), sum(m.stiffness for m in ltv.meshes),
                          sum(m.damping for m in ltv.meshes), ltv.reduction.balanced(sun_torque(ltv)),
                          planar.carrier_speed, rigid_hold(ltv))


def rigid_hold(ltv: HelicalPlanetaryLTV) -> np.ndarray | None:
    """(4, n) rows r, M r / (r^T M r), r^T K_0, r^T C_0 of the rigid-rotation hold (module doc), None without r."""
    rigid = ltv.reduction.rigid_mode
    if rigid is None:
        return None
    mass, damping, stiffness, _ = time_invariant_parts(ltv.params)
    weighted = mass @ rigid
    return np.array([rigid, weighted / (rigid @ weighted), rigid @ stiffness, rigid @ damping])


def sun_torque(ltv: HelicalPlanetaryLTV) -> np.ndarray:
    """The sun torque T_s / r_bs on u_s (lumped coordinates)."""
    force = np.zeros(ltv.params.size)
    force[central_index("sun") + 5] = ltv.helical.transverse.operating.sun_torque / ltv.params.planar.sun.radius
    return force


def joint_map(ltv: HelicalPlanetaryLTV) -> np.ndarray:
    """A: lumped coordinates of the joint deviations in MuJoCo's order (sun, ring, carrier, planets; module doc)."""
    params = ltv.params
    planar, size = params.planar, params.size
    A = np.zeros((size, size))
    for name in CENTRAL:
        i = central_index(name)
        A[i:i + 5, i:i + 5] = np.eye(5)
        A[i + 5, i + 5] = getattr(planar, name).radius
    c, r_c, r_bp = central_index("carrier"), planar.carrier.radius, planar.planet.radius
    for n, psi in enumerate(planar.planet_angles):
        p, cos, sin = planet_index(n), math.cos(psi), math.sin(psi)
        A[p:p + 5, p:p + 5] = np.eye(5)
        A[p + 5, p + 5] = r_bp
        A[p, c:c + 2] = cos, sin                                      # radial: + the carrier's translation
        A[p + 1, c:c + 2] = -sin, cos
        A[p + 1, c + 5] = r_c                                         # tangential: + r_c theta_c
        A[p + 2, c + 2], A[p + 2, c + 3], A[p + 2, c + 4] = 1.0, r_c * sin, -r_c * cos
        A[p + 3, c + 3], A[p + 3, c + 4] = cos, sin                   # tilts: + the carrier's tilt
        A[p + 4, c + 3], A[p + 4, c + 4] = -sin, cos
        A[p + 5, c + 5] = r_bp                                        # u_n: the carrier's rotation carries it
    return A


def nominal_speeds(ltv: HelicalPlanetaryLTV) -> np.ndarray:
    """Nominal joint speeds: the sun's and the ring's spins and the planets' spins relative to the (held) carrier."""
    pset = ltv.helical.transverse
    speeds = kinematics(pset)
    relative = speeds.relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    out = np.zeros(ltv.params.size)
    out[central_index("sun") + 5] = speeds.sun
    out[central_index("ring") + 5] = speeds.ring
    out[central_index("carrier") + 5] = speeds.carrier
    for n in range(ltv.params.planets):
        out[planet_index(n) + 5] = relative["planet"]
    return out


class HelicalSimulation:
    """MjData of a :class:`HelicalMujocoSet` started from the lumped state (q0, rate0) at t = 0 (full coordinates),
    stepped with the Python mesh callback attached only while stepping."""

    def __init__(self, star: HelicalMujocoSet, q0: np.ndarray, rate0: np.ndarray) -> None:
        self.star, self.data = star, mujoco.MjData(star.model)
        inverse = np.linalg.inv(star.joint_map)
        _, frame_rate = star.frame(0.0)
        self.data.qpos[:] = inverse @ q0
        self.data.qvel[:] = inverse @ rate0 - frame_rate @ self.data.qpos + star.speeds

    def advance(self, steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(time (steps,), q (steps, n), q' (steps, n)): lumped coordinates after each of ``steps`` RK4 steps."""
        star, data = self.star, self.data
        record = []
        mujoco.set_mjcb_passive(star.passive)
        try:
            for _ in range(steps):
                mujoco.mj_step(star.model, data)
                record.append((data.time, *star.coordinates(data.qpos, data.qvel, data.time)))
        finally:
            mujoco.set_mjcb_passive(None)
        if not np.all(np.isfinite(data.qpos)) or data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
            raise SimulationError(f"the MuJoCo simulation of the helical set diverged near t = {data.time:.6g} s; "
                                  "raise solver.steps_per_cycle.")
        time, q, rate = zip(*record)
        return np.array(time), np.array(q), np.array(rate)


def simulate(star: HelicalMujocoSet, q0: np.ndarray, rate0: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """(time (steps + 1,), lumped coordinates (steps + 1, n)) of MuJoCo from the lumped state (q0, rate0) at t = 0."""
    time, q, _ = HelicalSimulation(star, q0, rate0).advance(steps)
    return np.concatenate([[0.0], time]), np.concatenate([q0[None], q])
