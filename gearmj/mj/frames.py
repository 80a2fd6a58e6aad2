"""The map between MuJoCo's joints and the system's coordinates of a planetary set, and the callback that uses it.

MuJoCo integrates a set as bodies (:mod:`gearmj.mj.planetary`): the sun, ring and carrier on slides along world x
and y with a hinge each, the planets on the carrier body, with slides along the carrier's radius and tangent at
their pin and a hinge relative to the carrier. The system (:mod:`gearmj.system.planetary`) has Lin & Parker's
coordinates in the frame turning at the nominal carrier speed. About the nominal motion (joint values minus
their nominal speed times t) the two are linked by q = T(t) q_mj, linear:

* a member's translations: the world slides turned into the frame, (x, y)_frame = F(t)^T (x, y)_world, with F(t)
  the frame's axes in the world at the angle theta_0 + w Omega_c t (w = +-1: the sun's sense about world z);
* planet n: zeta_n = zeta'_n + e_n . c, eta_n = eta'_n + e_n^perp . c + r_c theta_c (c the carrier's translation
  in the frame), theta_n = theta'_n - theta_c (relative to the frame instead of the carrier);
* every other coordinate (hinges of members and shafts, the rest of the train): the joint itself.

Each entry of T is a + b cos(w Omega_c t) + c sin(w Omega_c t). The callback gathers q and q' (with T' q) from
``qpos``/``qvel``, applies every mesh with :func:`gearmj.system.compiled.packed_mesh_loads` -- the body of the
function the lumped engine steps with -- and adds T^T Q to ``qfrc_passive``. With a turning carrier it also holds the train's rigid
rotation at the nominal speed as the lumped engine does (:mod:`gearmj.lumped.kernel`): it removes from the loads
their component along the rigid rotation r, including that of the lumped frame terms, which MuJoCo's own
Coriolis and centripetal forces carry in its dynamics.

Only the members' world slides turn with time: T(t) = P R(t), R(t) turning each free member's world (x, y) into the
frame and P constant (a planet's coordinates read the carrier's frame translation and hinge). Where every mesh is a
linear spur mesh, :func:`fold_frames` writes P into the meshes' load rows at packing (a planet mesh then reads its
6 coordinates and the carrier's 3), so the callback maps only the members' slides (12 entries for a set with three
free members; the 4-planet set's full map has 48): the same sums in another order, equal to round-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from gearmj.model.planetary_schema import MEMBERS
from gearmj.system import TrainSystem, reduction
from gearmj.system.compiled import SPUR, PackedMeshes, inlined_mesh_loads, slot_rows, write_slot_rows
from gearmj.system.planetary import SystemPlanetary, member_sense


@dataclass(frozen=True)
class FrameMap:
    """q = T(t) q_mj on the system's coordinates: ``mapped`` targets are sums of entries, the others the joint."""

    mapped: np.ndarray       # (n,) int64: 1 where the coordinate is a sum of entries
    targets: np.ndarray      # (E,) int64 system index
    sources: np.ndarray      # (E,) int64 system index of the joint read (the joint named like that coordinate)
    terms: np.ndarray        # (E, 4): a, b, c, rate -- a + b cos(rate t) + c sin(rate t)
    hold: np.ndarray         # (4, n): r, M r / r.M r, r^T K_frame, r^T C_frame; (0, n) without a turning carrier

    def matrices(self, time: float, size: int) -> tuple[np.ndarray, np.ndarray]:
        """(T, T') at ``time`` as dense (n, n) arrays."""
        t, rate = np.diag(1.0 - self.mapped.astype(float)), np.zeros((size, size))
        a, b, c, w = self.terms.T
        cos, sin = np.cos(w * time), np.sin(w * time)
        np.add.at(t, (self.targets, self.sources), a + b * cos + c * sin)
        np.add.at(rate, (self.targets, self.sources), w * (c * cos - b * sin))
        return t, rate


    def apply(self, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T q, T q' + T' q) along a record: ``time`` (K,), ``q`` and ``q_rate`` (K, n) about the nominal motion."""
        keep = 1.0 - self.mapped.astype(float)
        out, out_rate = q * keep, q_rate * keep
        a, b, c, w = (column[None, :] for column in self.terms.T)
        phase = w * np.asarray(time, dtype=float)[:, None]
        cos, sin = np.cos(phase), np.sin(phase)
        coefficient, coefficient_rate = a + b * cos + c * sin, w * (c * cos - b * sin)
        source, source_rate = q[:, self.sources], q_rate[:, self.sources]
        for e, target in enumerate(self.targets):
            out[:, target] += coefficient[:, e] * source[:, e]
            out_rate[:, target] += coefficient[:, e] * source_rate[:, e] + coefficient_rate[:, e] * source[:, e]
        return out, out_rate


def frame_map(system: TrainSystem) -> FrameMap | None:
    """The map of ``system``'s planetary sets (module docstring), or None for a train without one."""
    if not system.planetary:
        return None
    entries: list[tuple[int, int, float, float, float, float]] = []
    mapped = np.zeros(system.size, dtype=np.int64)
    index = {c.name: i for i, c in enumerate(system.coordinates)}
    for record in system.planetary:
        entries += _set_entries(record, index, mapped)
    entries.sort(key=lambda entry: entry[0])  # grouped by target (stable): the callback sums a target's entries once
    targets, sources = (np.array([e[k] for e in entries], dtype=np.int64) for k in (0, 1))
    terms = np.array([e[2:] for e in entries], dtype=float).reshape(-1, 4)
    return FrameMap(mapped, targets, sources, terms, _hold(system))


def _set_entries(record: SystemPlanetary, index: dict[str, int], mapped: np.ndarray) -> list:
    """The entries of one set (module docstring)."""
    part = record.part
    w, rate = part.sense, part.sense * record.carrier_speed
    c0, s0 = math.cos(part.angle), math.sin(part.angle)
    # (x, y)_frame from (x, y)_world: row k, column l -> (b, c) of b cos + c sin
    turn = {(0, 0): (c0, -s0), (0, 1): (s0, c0), (1, 0): (-w * s0, -w * c0), (1, 1): (w * c0, -w * s0)}
    slides = _member_slides(part.name, index)
    entries = []

    def add(target: int, source: int, a: float = 0.0, b: float = 0.0, c: float = 0.0) -> None:
        mapped[target] = 1
        entries.append((target, source, a, b, c, rate))

    for m in MEMBERS:
        if slides[m][0] is None:
            continue
        for k in range(2):
            for col in range(2):
                add(slides[m][k], slides[m][col], 0.0, *turn[(k, col)])
    carrier = record.hinges.get("carrier")
    r_c = record.params.carrier.radius
    for n, psi in enumerate(record.params.planet_angles):
        radial, tangential, spin = (index[f"{part.name}_planet{n + 1}_{kind}"] for kind in ("radial", "tangential",
                                                                                            "rot"))
        add(radial, radial, 1.0)
        add(tangential, tangential, 1.0)
        add(spin, spin, 1.0)
        if slides["carrier"][0] is not None:  # e_n . c and e_n^perp . c, c = F^T c_world
            for target, weights in ((radial, (math.cos(psi), math.sin(psi))), (tangential, (-math.sin(psi),
                                                                                           math.cos(psi)))):
                for col in range(2):
                    b = weights[0] * turn[(0, col)][0] + weights[1] * turn[(1, col)][0]
                    c = weights[0] * turn[(0, col)][1] + weights[1] * turn[(1, col)][1]
                    add(target, slides["carrier"][col], 0.0, b, c)
        if carrier is not None:
            sense = member_sense(part, "carrier")
            add(tangential, carrier, r_c * sense)
            add(spin, carrier, -sense * part.direction)  # the planet's hinge turns along -direction
        if f"{part.name}_planet{n + 1}_z" in index:  # a helical set (gearmj.system.helical_planetary): the pin's
            _six_dof_planet(part.name, n, psi, r_c, index, add, turn)  # axial slide and tilts on the carrier's
    for m in MEMBERS:  # a helical set's member tilts turn into the frame as its slides
        tilts = [index.get(f"{part.name}_{m}_{axis}") for axis in ("tx", "ty")]
        if tilts[0] is not None:
            for k in range(2):
                for col in range(2):
                    add(tilts[k], tilts[col], 0.0, *turn[(k, col)])
    return entries


def _six_dof_planet(name: str, n: int, psi: float, r_c: float, index: dict, add, turn: dict) -> None:
    """The entries of planet n's z, t_r, t_t of a helical set: its joints (relative to the carrier) plus the carrier's
    z and its tilts t = F^T t_world at the pin, z_n += r_c (t_x sin psi - t_y cos psi), t_r += t . e_r, t_t += t . e_t
    (the pin rows of :func:`gearmj.planetary.helical_lumped.out_of_plane_rows`)."""
    z, tr, tt = (index[f"{name}_planet{n + 1}_{axis}"] for axis in ("z", "tr", "tt"))
    for target in (z, tr, tt):
        add(target, target, 1.0)
    if f"{name}_carrier_z" in index:
        add(z, index[f"{name}_carrier_z"], 1.0)
    carrier = [index.get(f"{name}_carrier_{axis}") for axis in ("tx", "ty")]
    if carrier[0] is None:
        return
    cos, sin = math.cos(psi), math.sin(psi)
    for target, weights in ((z, (r_c * sin, -r_c * cos)), (tr, (cos, sin)), (tt, (-sin, cos))):
        for col in range(2):
            add(target, carrier[col], 0.0, *(weights[0] * turn[(0, col)][k] + weights[1] * turn[(1, col)][k]
                                            for k in range(2)))


def _member_slides(name: str, index: dict[str, int]) -> dict[str, list]:
    """The system indices of the x and y slides of set ``name``'s sun, ring and carrier (None: not free)."""
    return {m: [index.get(f"{name}_{m}_{axis}") for axis in ("x", "y")] for m in MEMBERS}


def _hold(system: TrainSystem) -> np.ndarray:
    """(4, n) rows r, M r / r.M r, r^T K_frame, r^T C_frame of a train with a turning carrier, else (0, n)."""
    if not any(record.turning for record in system.planetary):
        return np.zeros((0, system.size))
    rigid = reduction(system).rigid
    weighted = system.mass * rigid
    stiffness = sum(record.frame_stiffness for record in system.planetary)
    damping = sum(record.frame_damping for record in system.planetary)
    return np.array([rigid, weighted / (rigid @ weighted), rigid @ stiffness, rigid @ damping])


@numba.njit(cache=True, inline="always")
def mapped_meshes(qpos, qvel, qfrc, clock, addresses, speeds, mapped, targets, sources, terms, hold, hold_slots, ints,
                  floats, work, state) -> None:
    """The mesh loads of a system with planetary sets into ``qfrc`` (module docstring); ``state`` (4, max(n, E))
    scratch: q, q', Q and the entries' coefficients at ``clock``; ``hold`` the columns ``hold_slots`` of
    :attr:`FrameMap.hold` where it is not zero (the others add exact zeros). Inlined into the callback, as the mesh
    loads (:func:`gearmj.system.compiled.inlined_mesh_loads`): no reference counting of its 16 array arguments. The
    stored indices index as unsigned integers: no negative-index wraparound on each (measured in ``rollout``)."""
    n = addresses.shape[0]
    z, rate, loads, coefficients = state[0], state[1], state[2], state[3]
    for i in range(n):
        loads[i] = 0.0
        if mapped[i]:
            z[i] = 0.0
            rate[i] = 0.0
        else:
            z[i] = qpos[numba.uint64(addresses[i])] - speeds[i] * clock
            rate[i] = qvel[numba.uint64(addresses[i])] - speeds[i]
    last, cos, sin = math.nan, 1.0, 0.0
    target, total, total_rate = -1, 0.0, 0.0
    for e in range(targets.shape[0]):
        w = terms[e, 3]
        if w != last:  # the entries of one set share the frame's rate: one cosine and sine per set
            last, cos, sin = w, math.cos(w * clock), math.sin(w * clock)
        if targets[e] != target:  # a target's entries summed in registers (frame_map groups them)
            if target >= 0:
                z[numba.uint64(target)] += total
                rate[numba.uint64(target)] += total_rate
            target, total, total_rate = targets[e], 0.0, 0.0
        j = numba.uint64(sources[e])
        joint = numba.uint64(addresses[j])
        value, value_rate = qpos[joint] - speeds[j] * clock, qvel[joint] - speeds[j]
        coefficient = terms[e, 0] + terms[e, 1] * cos + terms[e, 2] * sin
        coefficients[e] = coefficient
        total += coefficient * value
        total_rate += coefficient * value_rate + w * (terms[e, 2] * cos - terms[e, 1] * sin) * value
    if target >= 0:
        z[numba.uint64(target)] += total
        rate[numba.uint64(target)] += total_rate
    inlined_mesh_loads(z, rate, clock, 1.0, loads, ints, floats, work)  # apply_meshes on carrays
    if hold.shape[0]:
        along = 0.0
        for k in range(hold_slots.shape[0]):
            i = numba.uint64(hold_slots[k])
            along += hold[0, k] * loads[i] - hold[2, k] * z[i] - hold[3, k] * rate[i]
        for k in range(hold_slots.shape[0]):
            loads[numba.uint64(hold_slots[k])] -= along * hold[1, k]
    for i in range(n):
        if not mapped[i]:
            qfrc[numba.uint64(addresses[i])] += loads[i]
    for e in range(targets.shape[0]):
        qfrc[numba.uint64(addresses[sources[e]])] += coefficients[e] * loads[numba.uint64(targets[e])]


def fold_frames(packed: PackedMeshes, system: TrainSystem, frames: FrameMap) -> FrameMap | None:
    """Fold the constant part of ``frames`` into the load rows of ``packed`` (packed on the system's coordinates) in
    place, and return the map that is left: T(t) = P R(t), R(t) turning the members' world slides into the frame
    (the entries of ``frames`` onto the members' slides) and P constant (the planets read the carrier's frame
    translation and hinge); a mesh's row on system slot u becomes rows P[u, j] on the slots j of R(t) q_mj, and the
    hold's vectors are carried over (P^-1 r, P^T M r / r.M r, P^T K_r, P^T C_r). None (``packed`` untouched) where
    a mesh is not linear spur or T is not of that form."""
    if any(packed.ints[m, 0] != SPUR or mesh.nonlinear for m, mesh in enumerate(system.meshes)):
        return None
    n, index = system.size, {c.name: i for i, c in enumerate(system.coordinates)}
    members = np.zeros(n, dtype=np.int64)
    for record in system.planetary:
        members[[i for pair in _member_slides(record.part.name, index).values() for i in pair if i is not None]] = 1
    turn = np.isin(frames.targets, np.flatnonzero(members))
    rest = FrameMap(members, frames.targets[turn], frames.sources[turn], frames.terms[turn], frames.hold)
    frame_t, turned = frames.matrices(0.0, n)[0], rest.matrices(0.0, n)[0]
    constant = np.linalg.solve(turned.T, frame_t.T).T  # P = T(0) R(0)^-1
    constant[np.abs(constant) <= 1e-14 * np.abs(constant).max()] = 0.0
    for time in np.array([0.37, 1.9]) / (1.0 + np.abs(frames.terms[:, 3]).max()):
        t, r = frames.matrices(time, n)[0], rest.matrices(time, n)[0]
        if np.abs(t - constant @ r).max() > 1e-12 * np.abs(t).max():
            return None
    for m in range(len(system.meshes)):
        slots, rows = slot_rows(packed.ints[m], packed.floats[m])
        folded = constant[slots].T @ rows  # (n, 4): the rows on every slot of R(t) q_mj
        used = np.flatnonzero(np.any(folded != 0.0, axis=1))
        write_slot_rows(packed.ints[m], packed.floats[m], used, folded[used])
    hold = frames.hold
    if hold.shape[0]:
        hold = np.array([np.linalg.solve(constant, hold[0]), constant.T @ hold[1], constant.T @ hold[2],
                         constant.T @ hold[3]])
    return FrameMap(members, rest.targets, rest.sources, rest.terms, hold)
