"""Event-located contact changes in MuJoCo runs of meshes with a contact law (``mesh.contact``).

MuJoCo integrates with a fixed-step RK4 and the compiled mesh callback decides each pair's contact by the rule of
:func:`gearmj.mesh.contact.blended_contact_loads` (g > 0 and L > 0) at every stage, so a contact change inside a
step is smeared over it (some stages see the old contact set, some the new): first/second order. This module steps
such a run so that every contact change is located, as the lumped engine's event-located RK4 does
(:mod:`gearmj.nonlinear.kernel`), and the global error stays fourth order:

1. ``mujoco.rollout`` steps on with the stateless rule (no Python in the loop); the recorded states are scanned for
   the first step whose end disagrees with the *mode* at its start -- per pair on its path of contact the rule
   there, a pair off its path (k = c = 0 at the step start) takes g > 0 -- through the contact function
   h_i = min(s g_i, L_i) (:func:`gearmj.mesh.contact.contact_functions`; positive exactly in contact);
2. the state before that step is restored (``mj_setState``) and the step retaken in held modes
   (:attr:`gearmj.mj.callback.MeshForceHandle.holds`: every stage sees the same contact set): the crossing is
   located by Illinois regula falsi on h_i along the RK4 substep z(tau) (``opt.timestep`` = tau, one ``mj_step``)
   to 1e-12 of a mesh period, the state advanced to the bracket end just past it, the pair's mode flipped
   (simultaneous crossings flipped together) and the rest of the step taken in the new mode (several crossings
   in one step in time order);
3. the rollout resumes, first only up to a few steps past the next change a scan predicted (or, with none
   predicted, the last spacing between changes), so little of it is thrown away.

Only runs with a contact law take this path (the linear law keeps the plain rollout, bit for bit). A system with
planetary sets (its meshes read mapped coordinates) is stepped with the stateless rule. Limitation (as in the
lumped engine): a grazing contact that opens and closes within one step is not seen.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import mujoco.rollout
import numpy as np

from gearmj.jit import njit
from gearmj.mesh.contact import contact_functions
from gearmj.mj.callback import MeshForceHandle
from gearmj.system import TrainSystem

#: root-finding tolerance on a crossing time, in mesh periods (that of the lumped engine)
EVENT_TOLERANCE = 1e-12
#: fewest steps rolled out at once while no contact change is predicted
MIN_CHUNK = 16
STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


@njit(cache=True)
def _record_functions(qpos, qvel, clock, addresses, selection, tables, coast, base_pitch, r_bp, r_bg, pressure_angle,
                      law, gap, scale, roll_speed, roll_offset, actual, hinge, h, g, path):
    """:func:`contact_functions` of one mesh along a record of joint values (N, nq), (N, nv) into (N, pairs) arrays;
    the mesh coordinates gathered through ``selection`` (6, k) from the joints ``addresses``, the roll distance from
    the clock joint (nominal phase) or the pinion hinge (``actual``), as the callback does."""
    local = np.zeros(6)
    local_rate = np.zeros(6)
    for j in range(qpos.shape[0]):
        for r in range(6):
            local[r] = 0.0
            local_rate[r] = 0.0
            for k in range(addresses.shape[0]):
                local[r] += selection[r, k] * qpos[j, addresses[k]]
                local_rate[r] += selection[r, k] * qvel[j, addresses[k]]
        if actual:
            roll, rate = r_bp * qpos[j, hinge] + roll_offset, r_bp * qvel[j, hinge]
        else:
            roll, rate = roll_speed * qpos[j, clock] + roll_offset, roll_speed
        contact_functions(tables, coast, base_pitch, r_bp, r_bg, pressure_angle, roll, rate, local, local_rate, law,
                          gap, scale, h[j], g[j], path[j])


@dataclass(frozen=True)
class _Watch:
    """One mesh with a contact law as the event locator reads it from MuJoCo's joints."""

    addresses: np.ndarray    # qpos/qvel addresses of the mesh's coordinates
    selection: np.ndarray    # (6, k) mesh coordinates = selection @ joints
    mesh: object             # the SystemMesh
    scale: float             # N/m: weighs the penetration against the load in h
    hinge: int               # qpos address of the pinion hinge
    hold: np.ndarray         # the callback's held modes of this mesh

    @property
    def pairs(self) -> int:
        return self.hold.shape[0]


class ContactEvents:
    """Steps an attached MuJoCo model with event-located contact changes (module docstring)."""

    def __init__(self, mj_model: mujoco.MjModel, data: mujoco.MjData, system: TrainSystem, addresses: np.ndarray,
                 clock: int, phase: str, handle: MeshForceHandle) -> None:
        self.mj_model, self.data, self.clock, self.actual = mj_model, data, clock, phase == "actual"
        self.watches = [_Watch(np.ascontiguousarray(addresses[list(m.indices)], dtype=np.int64),
                               np.ascontiguousarray(m.selection, dtype=float), m, float(m.cycle.tables[0].max()),
                               int(addresses[m.pinion_hinge]), handle.holds[m.name])
                        for m in system.meshes if m.nonlinear and m.kind == "spur"]  # helical: not located
        self.timestep = float(mj_model.opt.timestep)
        self.tolerance = EVENT_TOLERANCE * system.reference.period
        self.nq, self.nv = mj_model.nq, mj_model.nv
        self.state_size = mujoco.mj_stateSize(mj_model, STATE)
        self.located = 0  # contact changes located so far
        self.spacing = 1 << 30  # steps rolled out while no change is predicted: the last spacing between changes
        self.last_event, self.stepped = -1, 0  # step of the last located change, steps advanced before this call

    @property
    def pairs(self) -> int:
        return sum(w.pairs for w in self.watches)

    def functions(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(h, g, path), each (N, pairs of every watched mesh), along full-physics ``states`` (N, size)."""
        states = np.atleast_2d(states)
        qpos = np.ascontiguousarray(states[:, 1:1 + self.nq])
        qvel = np.ascontiguousarray(states[:, 1 + self.nq:1 + self.nq + self.nv])
        count = states.shape[0]
        h, g = np.empty((count, self.pairs)), np.empty((count, self.pairs))
        path = np.empty((count, self.pairs), dtype=np.bool_)
        at = 0
        for w in self.watches:
            m, c = w.mesh, w.mesh.contact
            cut = slice(at, at + w.pairs)
            h_m, g_m, p_m = np.empty((count, w.pairs)), np.empty((count, w.pairs)), np.empty((count, w.pairs), bool)
            _record_functions(qpos, qvel, self.clock, w.addresses, w.selection, m.cycle.tables, c.coast, m.base_pitch,
                              m.pinion_radius, m.gear_radius, c.pressure_angle, c.law, c.gap, w.scale, m.roll_speed,
                              m.roll_offset, self.actual, w.hinge, h_m, g_m, p_m)
            h[:, cut], g[:, cut], path[:, cut] = h_m, g_m, p_m
            at += w.pairs
        return h, g, path

    def _hold(self, modes: np.ndarray | None) -> None:
        """Hold every pair in ``modes`` (bool per pair), or release them all to the rule (None)."""
        at = 0
        for w in self.watches:
            w.hold[:] = -1 if modes is None else modes[at:at + w.pairs].astype(np.int64)
            at += w.pairs

    def _substep(self, state: np.ndarray, tau: float) -> np.ndarray:
        """The full-physics state one RK4 step of ``tau`` (s) after ``state`` (held modes as they are)."""
        m, d = self.mj_model, self.data
        mujoco.mj_setState(m, d, state, STATE)
        m.opt.timestep = tau
        mujoco.mj_step(m, d)
        out = np.empty(self.state_size)
        mujoco.mj_getState(m, d, out, STATE)
        return out

    def advance(self, start: np.ndarray, control: np.ndarray) -> np.ndarray:
        """Full-physics states (steps, size) after each of ``len(control)`` steps from ``start``, with every contact
        change located (module docstring); ``control`` (steps, nu) the actuator controls of each step."""
        steps = control.shape[0]
        out = np.empty((steps, self.state_size))
        state, done = np.asarray(start, dtype=float), 0
        predicted: list[int] = []  # steps (from the start) where the last scans saw a contact change ahead
        while done < steps:
            ahead = predicted[0] - done + 3 if predicted else self.spacing
            count = min(steps - done, ahead)
            record = mujoco.rollout.rollout(self.mj_model, self.data, state, control[done:done + count],
                                            nstep=count)[0][0]
            if not np.all(np.isfinite(record[-1])):  # diverged: let the caller report it
                out[done:done + count] = record
                return out[:done + count]
            h, g, path = self.functions(np.vstack([state[None], record]))
            mode = np.where(path[:-1], h[:-1] > 0.0, g[:-1] > 0.0)
            changed = np.flatnonzero((path[1:] & ((h[1:] > 0.0) != mode)).any(axis=1))
            predicted = [done + int(k) for k in changed] + [p for p in predicted if p >= done + count]
            if not changed.size:
                out[done:done + count], state, done = record, record[-1], done + count
                continue
            k = int(changed[0])
            event = self.stepped + done + k
            if self.last_event >= 0:
                self.spacing = max(MIN_CHUNK, event - self.last_event)
            self.last_event = event
            out[done:done + k] = record[:k]
            self.data.ctrl[:] = control[done + k]
            state = self._located_step(record[k - 1] if k else state, mode[k])
            out[done + k] = state
            done += k + 1
            predicted = [p for p in predicted if p >= done]
        self.stepped += steps
        mujoco.mj_setState(self.mj_model, self.data, state, STATE)
        return out

    def _located_step(self, start: np.ndarray, mode: np.ndarray) -> np.ndarray:
        """One step of the model's timestep from ``start`` in held modes (``mode`` at its start), every crossing
        located and flipped (module docstring, 2.)."""
        modes = mode.copy()
        state, elapsed = start, 0.0
        try:
            for _ in range(8 * self.pairs + 8):
                remaining = self.timestep - elapsed
                if remaining <= 0.0:
                    break
                self._hold(modes)
                end = self._substep(state, remaining)
                h, _, path = self.functions(end)
                wrong = np.flatnonzero(path[0] & ((h[0] > 0.0) != modes))
                if not wrong.size:
                    state = end
                    break
                crossings = [self._locate(p, state, remaining, modes, h[0, p]) for p in wrong]
                tau = min(crossings)
                state = self._substep(state, tau) if tau < remaining else end
                elapsed = elapsed + tau if tau < remaining else self.timestep
                h, _, path = self.functions(state)
                flip = path[0] & ((h[0] > 0.0) != modes)
                flip[wrong[int(np.argmin(crossings))]] = True
                modes = np.where(flip, ~modes, modes)
                self.located += int(flip.sum())
            else:  # more crossings than the bound (chattering): the rest of the step in the modes reached
                if self.timestep - elapsed > 0.0:
                    self._hold(modes)
                    state = self._substep(state, self.timestep - elapsed)
        finally:
            self._hold(None)
            self.mj_model.opt.timestep = self.timestep
        return state

    def _locate(self, pair: int, state: np.ndarray, span: float, modes: np.ndarray, h_end: float) -> float:
        """Crossing time of ``pair`` in (0, ``span``] from ``state`` in the held ``modes``: the smallest bracket end
        on the new side (Illinois regula falsi on h along the substep)."""
        want = not modes[pair]
        low, high = 0.0, span
        h_low, h_high = float(self.functions(state)[0][0, pair]), h_end
        side = 0
        for _ in range(200):
            if high - low <= self.tolerance:
                break
            guess = high - h_high * (high - low) / (h_high - h_low) if h_high != h_low else 0.5 * (low + high)
            if not low < guess < high:
                guess = 0.5 * (low + high)
            value = float(self.functions(self._substep(state, guess))[0][0, pair])
            if (value > 0.0) == want:
                high, h_high = guess, value
                h_low *= 0.5 if side == 1 else 1.0
                side = 1
            else:
                low, h_low = guess, value
                h_high *= 0.5 if side == -1 else 1.0
                side = -1
        return high
