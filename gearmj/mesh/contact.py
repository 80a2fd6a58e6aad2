"""The nonsmooth mesh law as a pure function of the pair tables (linear, unilateral, backlash).

The tables are those of today's linear law (``MeshCycle.tables``, rows STIFFNESS, DAMPING, MU, PINION_ARM,
GEAR_ARM, ERROR, ERROR_SLOPE per pair over the mesh cycle). Per drive-flank pair i the linear load is

    L_i = k_i (delta - eps_i) + c_i (delta' - eps_i' ds/dt)                         (He 2.9)

and the three laws are

* ``linear`` (He's LTV model, the default): N_i = L_i, negative when the teeth would separate. This path is
  :func:`gearmj.mesh.mesh_forces` itself, so it is bit-identical to today;
* ``unilateral``: N_i = L_i while the pair is in contact, 0 when separated. A pair is in contact when its
  penetration g_i = delta - eps_i is positive **and** L_i > 0: the damper cannot pull the teeth together
  (a tooth leaving with g_i' < 0 separates when L_i reaches 0, before g_i does; a tooth arriving with
  g_i' > 0 takes the damper force c_i g_i' at once, the one discontinuity of the law);
* ``backlash``: the unilateral drive flanks plus the coast flanks across a gap b (m, along the line of
  action): coast pair j has the penetration g_cj = -delta_c - b - eps_cj and the same two-sided rule, with
  the coast-flank tables of :func:`gearmj.mesh.flanks.coast_tables` (positions on the mirror line of
  action, stiffness, damping and friction there). delta_c is the coast-side DTE, equal to delta in the
  torsional models (SDOF, and the rotations of the 6-DOF model; :func:`coast_dte` adds the translations).

Friction follows the normal load in all three: F_i = mu_i N_i (He 2.10, 3.3).

The functions are numba ``njit`` on plain float arrays (callable from Python, from njit code and from a
``cfunc`` MuJoCo callback). ``law`` is one of the integer constants below (:func:`contact_law` maps names).
:func:`contact_forces` / :func:`contact_loads` evaluate the law on the interpolated tables;
:func:`blended_contact_loads` is the allocation-free form both engines step with (through
:func:`gearmj.system.compiled.apply_meshes`): as :func:`gearmj.mesh.spur.blended_mesh_loads`, the node loads of the
two table positions around s are blended, and the contact rule is applied to the interpolated pair load -- the
definition of :class:`gearmj.nonlinear.system.ContactSystem`, whose event-located runs keep the contact set as state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.jit import njit
from gearmj.mesh.spur import (DAMPING, ERROR, ERROR_SLOPE, GEAR_ARM, MU, PINION_ARM, STIFFNESS, blended_mesh_loads,
                              interpolate, mesh_forces, pair_sum_loads, periodic_cell)

LINEAR, UNILATERAL, BACKLASH = 0, 1, 2
CONTACT_LAWS = {"linear": LINEAR, "unilateral": UNILATERAL, "backlash": BACKLASH}


def contact_law(name: str) -> int:
    """The integer code of the contact law ``name`` (``mesh.contact``)."""
    try:
        return CONTACT_LAWS[name]
    except KeyError:
        raise ModelError(f"mesh.contact = {name!r} is not one of {', '.join(CONTACT_LAWS)}.") from None


@njit(cache=True)
def in_contact(penetration: float, load: float) -> bool:
    """The unilateral contact rule of one pair: penetration g > 0 (m) and linear load L > 0 (N)."""
    return penetration > 0.0 and load > 0.0


@njit(cache=True)
def _clip(tables, base_pitch, roll, delta, normal, friction):
    """Zero the loads of the pairs of ``tables`` that are not in contact (in place)."""
    eps = interpolate(tables, ERROR, base_pitch, roll)
    for i in range(normal.shape[0]):
        if not in_contact(delta - eps[i], normal[i]):
            normal[i] = 0.0
            friction[i] = 0.0


@njit(cache=True)
def contact_forces(tables: np.ndarray, coast_tables: np.ndarray, base_pitch: float, roll: float, roll_rate: float,
                   delta: float, delta_rate: float, coast_delta: float, coast_delta_rate: float, law: int,
                   backlash: float):
    """Normal loads and friction forces (N) of the drive pairs and of the coast pairs: (N, F, N_c, F_c).

    ``tables`` (7, pairs, P) and ``coast_tables`` (7, coast pairs, P) share the cycle grid (roll distance s,
    m, ``roll_rate`` = ds/dt); ``delta``/``delta_rate`` are the DTE (m, m/s), ``coast_delta`` its coast-side
    form, ``backlash`` the gap b (m). The coast loads are zero unless ``law`` is BACKLASH. For LINEAR the
    drive loads are those of :func:`gearmj.mesh.mesh_forces`, bit for bit.
    """
    normal, friction = mesh_forces(tables, base_pitch, roll, roll_rate, delta, delta_rate)
    coast_normal = np.zeros(coast_tables.shape[1])
    coast_friction = np.zeros(coast_tables.shape[1])
    if law == LINEAR:
        return normal, friction, coast_normal, coast_friction
    _clip(tables, base_pitch, roll, delta, normal, friction)
    if law == BACKLASH and coast_tables.shape[1] > 0:
        coast_normal, coast_friction = mesh_forces(coast_tables, base_pitch, roll, roll_rate,
                                                   -coast_delta - backlash, -coast_delta_rate)
        _clip(coast_tables, base_pitch, roll, -coast_delta - backlash, coast_normal, coast_friction)
    return normal, friction, coast_normal, coast_friction


@njit(cache=True)
def coast_dte(q: np.ndarray, r_bp: float, r_bg: float, pressure_angle: float) -> float:
    """delta_c = r_bp th_p - r_bg th_g + cos(2 a)(x_p - x_g) - sin(2 a)(y_p - y_g), m, on the six coordinates.

    The coast line of action is the mirror of x in the line of centres, (-cos 2a, sin 2a) in He's (x, y)
    frame (a = operating pressure angle); g_c = -delta_c - b closes when the pinion lags the gear.
    """
    c2, s2 = math.cos(2.0 * pressure_angle), math.sin(2.0 * pressure_angle)
    return r_bp * q[0] - r_bg * q[1] + c2 * (q[2] - q[3]) - s2 * (q[4] - q[5])


@njit(cache=True)
def contact_loads(tables: np.ndarray, coast_tables: np.ndarray, base_pitch: float, r_bp: float, r_bg: float,
                  pressure_angle: float, roll: float, roll_rate: float, q: np.ndarray, q_rate: np.ndarray, law: int,
                  backlash: float) -> np.ndarray:
    """Mesh loads (6,) on (th_p, th_g, x_p, x_g, y_p, y_g) with the contact law (torques N m, forces N).

    Drive pairs: He 2.11-2.16 (for LINEAR bit-identical to :func:`gearmj.mesh.mesh_loads`). A coast pair j
    with normal load N_cj and friction F_cj = mu_cj N_cj (mu signed as on the drive flank at the same distance
    from the tangency point) loads the coordinates with

        N_cj (r_bp, -r_bg, c2, -c2, -s2, s2) + F_cj (-X_cj, X_gcj, -s2, s2, -c2, c2),  c2, s2 = cos 2a, sin 2a

    (mirror of He 2.11-2.16 in the line of centres with the sliding reversed: the gear drives the coast flanks).
    """
    delta = r_bp * q[0] - r_bg * q[1] + q[2] - q[3]
    delta_rate = r_bp * q_rate[0] - r_bg * q_rate[1] + q_rate[2] - q_rate[3]
    coast = coast_dte(q, r_bp, r_bg, pressure_angle)
    coast_rate = coast_dte(q_rate, r_bp, r_bg, pressure_angle)
    normal, friction, coast_normal, coast_friction = contact_forces(
        tables, coast_tables, base_pitch, roll, roll_rate, delta, delta_rate, coast, coast_rate, law, backlash)
    out = np.empty(6)
    pair_sum_loads(tables, base_pitch, r_bp, r_bg, roll, normal, friction, out)
    if law == BACKLASH and coast_tables.shape[1] > 0:
        c2, s2 = math.cos(2.0 * pressure_angle), math.sin(2.0 * pressure_angle)
        arm_p = interpolate(coast_tables, PINION_ARM, base_pitch, roll)
        arm_g = interpolate(coast_tables, GEAR_ARM, base_pitch, roll)
        n_c, f_c = coast_normal.sum(), coast_friction.sum()
        out[0] += r_bp * n_c - (arm_p * coast_friction).sum()
        out[1] += -r_bg * n_c + (arm_g * coast_friction).sum()
        out[2] += c2 * n_c - s2 * f_c
        out[3] += -c2 * n_c + s2 * f_c
        out[4] += -s2 * n_c - c2 * f_c
        out[5] += s2 * n_c + c2 * f_c
    return out


def coast_row(r_bp: float, r_bg: float, pressure_angle: float) -> np.ndarray:
    """g_c with delta_c = g_c . q6 on (th_p, th_g, x_p, x_g, y_p, y_g) (:func:`coast_dte` as a row)."""
    c2, s2 = math.cos(2 * pressure_angle), math.sin(2 * pressure_angle)
    return np.array([r_bp, -r_bg, c2, -c2, -s2, s2])


def coast_directions(coast: np.ndarray, r_bp: float, r_bg: float, pressure_angle: float) -> np.ndarray:
    """(6, slots, P) loads per unit coast normal load on (th_p, th_g, x_p, x_g, y_p, y_g), as in :func:`contact_loads`."""
    mu, arm_p, arm_g = coast[MU], coast[PINION_ARM], coast[GEAR_ARM]
    c2, s2 = math.cos(2 * pressure_angle), math.sin(2 * pressure_angle)
    one = np.ones_like(mu)
    return np.stack([r_bp * one - mu * arm_p, -r_bg * one + mu * arm_g, c2 - mu * s2, -(c2 - mu * s2),
                     -s2 - mu * c2, s2 + mu * c2])


@dataclass(frozen=True)
class MeshContact:
    """The contact law of one spur mesh (``mesh.contact``, ``mesh.backlash``): its code, the gap b along the line
    of action (m; 0 unless backlash), the coast-flank tables (7, slots, P) on the drive tables' grid (no slots
    unless backlash) and the operating pressure angle (rad) that places the coast line of action."""

    name: str
    law: int
    gap: float
    coast: np.ndarray
    pressure_angle: float

    @property
    def nonlinear(self) -> bool:
        return self.law != LINEAR


def mesh_contact(name: str, backlash: float | None, tables: np.ndarray, geom) -> MeshContact:
    """The :class:`MeshContact` of the law ``name`` for the drive ``tables`` of a pair with geometry ``geom``
    (a :class:`~gearmj.geometry.spur.SpurGeometry`); ``backlash`` overrides the geometric gap."""
    from gearmj.mesh.flanks import coast_tables, gap

    code = contact_law(name)
    if code == BACKLASH:
        return MeshContact(name, code, gap(geom, backlash), coast_tables(tables, geom), geom.operating_pressure_angle)
    return MeshContact(name, code, 0.0, np.zeros((7, 0, tables.shape[2])), geom.operating_pressure_angle)


@njit(cache=True, inline="always")
def _node_load(tables, i, grid, delta, delta_rate, forced, roll_rate):
    """The linear load k (delta - forced eps) + c (delta' - forced eps' ds/dt) of pair i at table node ``grid``."""
    return (tables[STIFFNESS, i, grid] * (delta - forced * tables[ERROR, i, grid])
            + tables[DAMPING, i, grid] * (delta_rate - forced * tables[ERROR_SLOPE, i, grid] * roll_rate))


@njit(cache=True, inline="always")
def _blended_flank(tables, j0, j1, w, delta, delta_rate, forced, roll_rate, sums, hold, offset):
    """Add to ``sums`` (normal, friction, pinion-arm moment, gear-arm moment) the blended node loads of the pairs of
    ``tables`` in contact by the unilateral rule on the interpolated penetration and load; where ``hold`` (pair
    ``offset + i``; an empty array: none) is 0 or 1 the pair is held apart or in contact instead (a held mode)."""
    for i in range(tables.shape[1]):
        load0 = _node_load(tables, i, j0, delta, delta_rate, forced, roll_rate)
        load1 = _node_load(tables, i, j1, delta, delta_rate, forced, roll_rate)
        mode = hold[offset + i] if hold.shape[0] > 0 else -1
        if mode < 0:
            penetration = delta - forced * ((1.0 - w) * tables[ERROR, i, j0] + w * tables[ERROR, i, j1])
            mode = 1 if in_contact(penetration, (1.0 - w) * load0 + w * load1) else 0
        if mode == 0:
            continue
        for grid, weight, load in ((j0, 1.0 - w, load0), (j1, w, load1)):
            friction = tables[MU, i, grid] * load
            sums[0] += weight * load
            sums[1] += weight * friction
            sums[2] += weight * tables[PINION_ARM, i, grid] * friction
            sums[3] += weight * tables[GEAR_ARM, i, grid] * friction


@njit(cache=True, inline="always")
def blended_contact_loads(tables: np.ndarray, coast_tables: np.ndarray, base_pitch: float, r_bp: float, r_bg: float,
                          pressure_angle: float, roll: float, roll_rate: float, q: np.ndarray, q_rate: np.ndarray,
                          forced: float, law: int, backlash: float, sums: np.ndarray, out: np.ndarray,
                          hold: np.ndarray) -> None:
    """Mesh loads (6,) on (th_p, th_g, x_p, x_g, y_p, y_g) into ``out`` with the contact ``law``, blended between the
    two table positions around s (module docstring); ``sums`` is a scratch array of 4. ``hold`` (int64, the drive
    pairs then the coast pairs; empty: the rule decides) holds each pair apart (0) or in contact (1), or leaves it
    to the rule (-1): the mode of an event-located step (:mod:`gearmj.mj.events`).

    LINEAR is :func:`gearmj.mesh.spur.blended_mesh_loads` itself (bit-identical). UNILATERAL: each drive pair's node
    loads count while its interpolated penetration and load are positive. BACKLASH adds the coast pairs across the
    gap ``backlash`` (m) with the coast loads of :func:`contact_loads`.
    """
    if law == LINEAR:
        blended_mesh_loads(tables, base_pitch, r_bp, r_bg, roll, roll_rate, q, q_rate, forced, out)
        return
    delta = r_bp * q[0] - r_bg * q[1] + q[2] - q[3]
    delta_rate = r_bp * q_rate[0] - r_bg * q_rate[1] + q_rate[2] - q_rate[3]
    j0, j1, w = periodic_cell(roll / base_pitch, tables.shape[2])
    sums[:] = 0.0
    _blended_flank(tables, j0, j1, w, delta, delta_rate, forced, roll_rate, sums, hold, 0)
    out[0] = -r_bp * sums[0] - sums[2]
    out[1] = r_bg * sums[0] + sums[3]
    out[2] = -sums[0]
    out[3] = sums[0]
    out[4] = sums[1]
    out[5] = -sums[1]
    if law == BACKLASH and coast_tables.shape[1] > 0:
        coast = coast_dte(q, r_bp, r_bg, pressure_angle)
        coast_rate = coast_dte(q_rate, r_bp, r_bg, pressure_angle)
        sums[:] = 0.0
        _blended_flank(coast_tables, j0, j1, w, -coast - backlash, -coast_rate, forced, roll_rate, sums, hold,
                       tables.shape[1])
        c2, s2 = math.cos(2.0 * pressure_angle), math.sin(2.0 * pressure_angle)
        out[0] += r_bp * sums[0] - sums[2]
        out[1] += -r_bg * sums[0] + sums[3]
        out[2] += c2 * sums[0] - s2 * sums[1]
        out[3] -= c2 * sums[0] - s2 * sums[1]
        out[4] += -s2 * sums[0] - c2 * sums[1]
        out[5] -= -s2 * sums[0] - c2 * sums[1]


@njit(cache=True, inline="always")
def _flank_functions(tables, j0, j1, w, delta, delta_rate, roll_rate, scale, h, g, path, offset):
    """Contact function, penetration and path flag of the pairs of ``tables`` (:func:`contact_functions`) into
    ``h``, ``g``, ``path`` from index ``offset``."""
    for i in range(tables.shape[1]):
        load = ((1.0 - w) * _node_load(tables, i, j0, delta, delta_rate, 1.0, roll_rate)
                + w * _node_load(tables, i, j1, delta, delta_rate, 1.0, roll_rate))
        g[offset + i] = delta - ((1.0 - w) * tables[ERROR, i, j0] + w * tables[ERROR, i, j1])
        h[offset + i] = min(scale * g[offset + i], load)
        path[offset + i] = ((1.0 - w) * (tables[STIFFNESS, i, j0] + tables[DAMPING, i, j0])
                            + w * (tables[STIFFNESS, i, j1] + tables[DAMPING, i, j1])) > 0.0


@njit(cache=True)
def contact_functions(tables: np.ndarray, coast_tables: np.ndarray, base_pitch: float, r_bp: float, r_bg: float,
                      pressure_angle: float, roll: float, roll_rate: float, q: np.ndarray, q_rate: np.ndarray,
                      law: int, backlash: float, scale: float, h: np.ndarray, g: np.ndarray, path: np.ndarray) -> None:
    """What an event-located step watches, per drive pair then coast pair (backlash) of one mesh at the state
    (``q``, ``q_rate``) on (th_p, th_g, x_p, x_g, y_p, y_g): the contact function h_i = min(``scale`` g_i, L_i) (N;
    positive exactly when :func:`blended_contact_loads`' rule puts the pair in contact, continuous in the state), the
    penetration g_i (m) and whether the pair is on its path of contact (interpolated k or c nonzero), into ``h``,
    ``g``, ``path``. ``scale`` (N/m) weighs the penetration against the load."""
    delta = r_bp * q[0] - r_bg * q[1] + q[2] - q[3]
    delta_rate = r_bp * q_rate[0] - r_bg * q_rate[1] + q_rate[2] - q_rate[3]
    j0, j1, w = periodic_cell(roll / base_pitch, tables.shape[2])
    _flank_functions(tables, j0, j1, w, delta, delta_rate, roll_rate, scale, h, g, path, 0)
    if law == BACKLASH and coast_tables.shape[1] > 0:
        coast = coast_dte(q, r_bp, r_bg, pressure_angle)
        coast_rate = coast_dte(q_rate, r_bp, r_bg, pressure_angle)
        _flank_functions(coast_tables, j0, j1, w, -coast - backlash, -coast_rate, roll_rate, scale, h, g, path,
                         tables.shape[1])


@njit(cache=True)
def flank_loads_along(tables: np.ndarray, base_pitch: float, roll: np.ndarray, roll_rate: float, delta: np.ndarray,
                      delta_rate: np.ndarray, unilateral: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Along a record: normal loads N_i and friction forces F_i (pairs, N) as :func:`gearmj.mesh.spur.mesh_forces`
    gives them (the outputs of the linear law), zero where a pair is out of contact by the rule of
    :func:`blended_contact_loads` (when ``unilateral``), and the mask (pairs, N) of the path of contact (interpolated
    k or c nonzero). ``delta`` is the flank's penetration coordinate (the DTE, or -delta_c - b on the coast
    flanks)."""
    pairs, count = tables.shape[1], roll.shape[0]
    normal = np.zeros((pairs, count))
    friction = np.zeros((pairs, count))
    path = np.zeros((pairs, count), dtype=np.bool_)
    for j in range(count):
        n_j, f_j = mesh_forces(tables, base_pitch, roll[j], roll_rate, delta[j], delta_rate[j])
        j0, j1, w = periodic_cell(roll[j] / base_pitch, tables.shape[2])
        for i in range(pairs):
            path[i, j] = ((1.0 - w) * (tables[STIFFNESS, i, j0] + tables[DAMPING, i, j0])
                          + w * (tables[STIFFNESS, i, j1] + tables[DAMPING, i, j1])) > 0.0
            if unilateral:
                load = ((1.0 - w) * _node_load(tables, i, j0, delta[j], delta_rate[j], 1.0, roll_rate)
                        + w * _node_load(tables, i, j1, delta[j], delta_rate[j], 1.0, roll_rate))
                penetration = delta[j] - ((1.0 - w) * tables[ERROR, i, j0] + w * tables[ERROR, i, j1])
                if not in_contact(penetration, load):
                    continue
            normal[i, j] = n_j[i]
            friction[i, j] = f_j[i]
    return normal, friction, path
