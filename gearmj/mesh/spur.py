"""The mesh force law shared by both engines (He 2.6-2.10, 3.3-3.5).

One mesh cycle is tabulated per tooth pair on the uniform periodic grid of cycle roll distance
s_j = j lambda / P (``MeshCycle``); both the lumped assembly (:mod:`gearmj.lumped`) and the MuJoCo
callback interpolate these tables at s = mod(r_bp Omega_p t, lambda) (nominal kinematics) and apply
the same law, pair by pair:

    delta   = r_bp theta_p - r_bg theta_g + x_p - x_g                       (He 2.17)
    N_i     = k_i(s) (delta - eps_i(s)) + c_i(s) (delta' - eps_i'(s))        (He 2.9)
    F_fi    = mu_i(s) N_i,   mu_i signed by sgn(X_pi - L_XP)                  (He 2.10, 3.3)

Axes and signs (He Fig. 2.4; checked against He's narrative in 2.5.2, since the extracted signs of
He 2.11-2.16 are scrambled). x runs along the LOA from the pinion's tangency point T1 to the gear's
T2; y is the OLOA direction in which the friction force on the pinion is F_fi = +mu_i N_i (so the
pinion centre lies on the -y side of the LOA); theta_p, theta_g are positive in each gear's direction
of nominal rotation. Then the mesh loads of pair i on the six coordinates
(theta_p, theta_g, x_p, x_g, y_p, y_g) are N_i times

    d_i = (-r_bp - mu_i X_pi,  r_bg + mu_i X_gi,  -1,  +1,  +mu_i,  -mu_i)      (He 2.11-2.16)

with the moment arms X_pi (He 2.6) and X_gi = L_XY - X_pi (He 2.7). In the approach (mu_i < 0) the
friction moment on the pinion helps the drive and a larger normal load is needed for equilibrium;
in the recess it opposes the drive -- the behaviour He describes for Fig. 2.8.

Mesh damping (He 2.8; ``damping.mesh_law``). The extraction reads "c_i = 2 zeta_m k_i J_e"; it drops
square roots consistently (He 2.13-2.16 print "2 zeta K m" for 2 zeta sqrt(K m)). Three laws, with
m_e = J_p J_g / (J_p r_bg^2 + J_g r_bp^2), k_m the cycle mean of sum_i k_i and omega_m = sqrt(k_m / m_e):

* ``proportional`` (default): c_i(s) = 2 zeta_m k_i(s) / omega_m. zeta_m is exactly the damping ratio of
  the time-averaged torsional (SDOF) mode, sum_i c_i is proportional to the stiffness and c_i vanishes
  with k_i out of contact;
* ``constant``: one value c = 2 zeta_m sqrt(k_m m_e) over the cycle (He 2.19 with a constant c, the
  classical SDOF model), shared among the pairs in contact in proportion to their stiffness
  (c_i = c k_i / sum_j k_j) so that each pair's damping still vanishes out of contact;
* ``per-pair``: He 2.8 as reconstructed, c_i = 2 zeta_m sqrt(k_i m_e); in double contact the sum exceeds
  2 zeta_m sqrt(k m_e): for Example I a cycle-mean sum some 20 % above the other two laws' (the numbers
  on the bundled models are in docs/stiffness.md).

The proportional and constant laws have the same cycle mean of sum_i c_i, hence the same Floquet decay
rate det Phi(T) = exp(-zeta_m omega_m T)^2 (Liouville).

The hot-path functions (:func:`interpolate`, :func:`mesh_forces`, :func:`mesh_loads`) are numba
``njit`` functions on plain float arrays: they can be called from Python, from other njit code and
from a numba ``cfunc`` MuJoCo callback, given ``MeshCycle.tables`` (one contiguous array); numba is imported
on their first use (:mod:`gearmj.jit`). :func:`pair_loads_along` is :func:`mesh_forces` along a trajectory in
numpy (post-processing needs no compiler), with the same operations, so the same floats.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.geometry.spur import SpurGeometry, spur_geometry
from gearmj.jit import njit
from gearmj.model.schema import DampingSettings, GearPair

#: rows of :attr:`MeshCycle.tables`
STIFFNESS, DAMPING, MU, PINION_ARM, GEAR_ARM, ERROR, ERROR_SLOPE = range(7)
TABLE_NAMES = ("stiffness", "damping", "mu", "pinion_arm", "gear_arm", "error", "error_slope")



@dataclass(frozen=True)
class MeshCycle:
    """Per-pair functions of the cycle roll distance s over one mesh cycle (uniform periodic grid).

    ``tables[row, i, j]`` holds, for pair i at s_j = j * base_pitch / P, the quantity named by
    ``TABLE_NAMES[row]``: stiffness k_i (N/m), damping c_i (N s/m), signed friction coefficient mu_i,
    pinion arm X_pi (m, He 2.6), gear arm X_gi (m, He 2.7), unloaded error eps_i (m) and its slope
    d eps_i / ds (-). ``static_load`` (N) and ``ste`` (m) are the static analysis the tables come from.
    """

    tables: np.ndarray          # (7, pairs, P), C-contiguous float64
    base_pitch: float           # lambda, m
    pinion_base_radius: float   # r_bp, m
    gear_base_radius: float     # r_bg, m
    static_load: np.ndarray     # (pairs, P) static normal loads N_i, N
    ste: np.ndarray             # (P,) loaded static transmission error, m
    torque: float               # pinion torque of the static analysis, N m

    @property
    def pairs(self) -> int:
        return self.tables.shape[1]

    @property
    def positions(self) -> int:
        return self.tables.shape[2]

    @property
    def roll(self) -> np.ndarray:
        """(P,) grid s_j = j lambda / P, m."""
        return np.arange(self.positions) * (self.base_pitch / self.positions)

    def __getattr__(self, name: str) -> np.ndarray:
        if name in TABLE_NAMES:
            return self.tables[TABLE_NAMES.index(name)]
        raise AttributeError(name)

    def load_directions(self) -> np.ndarray:
        """(6, pairs, P) generalized-force direction d_i(s) of pair i per unit normal load (see module doc)."""
        return load_directions(self.tables, self.pinion_base_radius, self.gear_base_radius)


def effective_mass(model: GearPair, geom: SpurGeometry) -> float:
    """m_e = J_p J_g / (J_p r_bg^2 + J_g r_bp^2), kg (He 2.8, 2.19, 2.21)."""
    jp, jg = model.pinion.polar_inertia, model.gear.polar_inertia
    rp, rg = geom.pinion.base_radius, geom.gear.base_radius
    return jp * jg / (jp * rg**2 + jg * rp**2)


#: values of ``damping.mesh_law``
MESH_LAWS = DampingSettings.__dataclass_fields__["mesh_law"].metadata["choices"]


def proportional_damping_factor(mean_stiffness: float, damping_ratio: float, effective_mass_kg: float) -> float:
    """2 zeta_m / omega_m (s) of the proportional law: C = factor * K for any stiffness matrix K."""
    return 2.0 * damping_ratio / math.sqrt(mean_stiffness / effective_mass_kg)


def mesh_damping(pair_stiffness: np.ndarray, damping_ratio: float, effective_mass_kg: float,
                 law: str = "proportional", mean_stiffness: float | None = None) -> np.ndarray:
    """Mesh damping c_i (N s/m) of pairs with stiffness ``pair_stiffness`` (pairs, P) under ``law`` (module doc).

    ``mean_stiffness`` k_m (N/m) defaults to the cycle mean of sum_i k_i (the helical tables pass theirs).
    """
    if mean_stiffness is None:
        mean_stiffness = float(pair_stiffness.sum(axis=0).mean())
    if not mean_stiffness > 0:
        raise ModelError(f"mean mesh stiffness = {mean_stiffness:.6g} N/m must be positive.")
    if law == "proportional":
        omega_m = math.sqrt(mean_stiffness / effective_mass_kg)
        return 2.0 * damping_ratio * pair_stiffness / omega_m
    if law == "constant":
        total = pair_stiffness.sum(axis=0)
        share = np.divide(pair_stiffness, total, out=np.zeros_like(pair_stiffness), where=total > 0)
        return 2.0 * damping_ratio * math.sqrt(mean_stiffness * effective_mass_kg) * share
    if law == "per-pair":
        return 2.0 * damping_ratio * np.sqrt(np.maximum(pair_stiffness, 0.0) * effective_mass_kg)
    raise ModelError(f"damping.mesh_law = {law!r} is not one of {', '.join(MESH_LAWS)}.")


def mesh_cycle(model: GearPair, geom: SpurGeometry | None = None, stiffness=None) -> MeshCycle:
    """Tabulate the mesh of ``model`` over one cycle on the stiffness grid (``stiffness.positions`` points).

    ``stiffness`` is a precomputed :class:`gearmj.stiffness.MeshStiffness` (for sweeps that do not
    change the load); by default :func:`gearmj.stiffness.mesh_stiffness` is called. He's k_i of 2.2 are
    loaded stiffnesses that already contain the profile modifications (k_i = N_i / STE), so the
    unloaded error eps_i is zero and the quasi-static DTE equals the loaded STE.
    """
    from gearmj.friction import signed_friction_coefficient
    from gearmj.stiffness import mesh_stiffness

    geom = spur_geometry(model) if geom is None else geom
    stiffness = mesh_stiffness(model, geom) if stiffness is None else stiffness
    k = np.asarray(stiffness.pair_stiffness, dtype=float)
    positions = geom.pair_positions(stiffness.roll)
    mu = signed_friction_coefficient(model, geom, positions, stiffness.pair_load)
    c = mesh_damping(k, model.damping.mesh_ratio, effective_mass(model, geom), model.damping.mesh_law)
    zeros = np.zeros_like(k)
    return make_cycle(geom, k, c, mu, zeros, stiffness.pair_load, stiffness.ste, stiffness.torque)


def make_cycle(geom: SpurGeometry, stiffness: np.ndarray, damping: np.ndarray, mu: np.ndarray, error: np.ndarray,
               static_load: np.ndarray, ste: np.ndarray, torque: float) -> MeshCycle:
    """Assemble a :class:`MeshCycle` from per-pair arrays (pairs, P) on the uniform grid of ``geom``'s cycle.

    The moment arms come from the geometry (He 2.6-2.7); the error slope d eps/ds by periodic central
    differences.
    """
    stiffness = np.asarray(stiffness, dtype=float)
    pairs, count = stiffness.shape
    if pairs != geom.pairs:
        raise ModelError(f"mesh tables have {pairs} pair rows; the geometry tracks {geom.pairs} pairs.")
    ds = geom.base_pitch / count
    roll = np.arange(count) * ds
    arm_p = geom.pair_positions(roll)
    error = np.asarray(error, dtype=float)
    slope = (np.roll(error, -1, axis=1) - np.roll(error, 1, axis=1)) / (2 * ds)
    tables = np.ascontiguousarray(np.stack([stiffness, damping, mu, arm_p, geom.gear_arm(arm_p), error, slope]))
    return MeshCycle(tables, geom.base_pitch, geom.pinion.base_radius, geom.gear.base_radius,
                     np.asarray(static_load, dtype=float), np.asarray(ste, dtype=float), float(torque))


def load_directions(tables: np.ndarray, r_bp: float, r_bg: float) -> np.ndarray:
    """(6, pairs, P) loads per unit normal force on (theta_p, theta_g, x_p, x_g, y_p, y_g) (He 2.11-2.16)."""
    mu, arm_p, arm_g = tables[MU], tables[PINION_ARM], tables[GEAR_ARM]
    one = np.ones_like(mu)
    return np.stack([-r_bp - mu * arm_p, r_bg + mu * arm_g, -one, one, mu, -mu])


@njit(cache=True, inline="always")
def periodic_cell(phase: float, count: int) -> tuple[int, int, float]:
    """Cell of a uniform periodic grid of ``count`` nodes at ``phase`` (in periods): (j0, j1, weight of j1)."""
    x = phase * count
    j = math.floor(x)
    j0 = int(j) % count
    j1 = j0 + 1
    return j0, j1 if j1 < count else 0, x - j


@njit(cache=True, inline="always")
def interpolate(tables: np.ndarray, row: int, base_pitch: float, roll: float) -> np.ndarray:
    """Linear periodic interpolation of ``tables[row]`` (pairs, P) at roll distance ``roll`` (m).

    Inlined into compiled callers: they pass the row constants (STIFFNESS, ...), and numba would compile a separate
    copy for every literal integer argument (seconds of compile time)."""
    j0, j1, w = periodic_cell(roll / base_pitch, tables.shape[2])
    return (1.0 - w) * tables[row, :, j0] + w * tables[row, :, j1]


@njit(cache=True)
def mesh_forces(tables: np.ndarray, base_pitch: float, roll: float, roll_rate: float, delta: float,
                delta_rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Normal loads N_i and friction forces F_fi (N) of every pair (He 2.9-2.10).

    ``roll`` is the cycle roll distance s (m), ``roll_rate`` = ds/dt = r_bp Omega_p (m/s), ``delta`` and
    ``delta_rate`` the DTE (m) and its rate (m/s) of He 2.17. N_i < 0 means tooth separation: the law is
    linear and reports it rather than clipping (the LTV model's assumption).
    """
    k = interpolate(tables, STIFFNESS, base_pitch, roll)
    c = interpolate(tables, DAMPING, base_pitch, roll)
    mu = interpolate(tables, MU, base_pitch, roll)
    eps = interpolate(tables, ERROR, base_pitch, roll)
    eps_rate = interpolate(tables, ERROR_SLOPE, base_pitch, roll) * roll_rate
    normal = k * (delta - eps) + c * (delta_rate - eps_rate)
    return normal, mu * normal


@njit(cache=True)
def mesh_loads(tables: np.ndarray, base_pitch: float, r_bp: float, r_bg: float, roll: float, roll_rate: float,
               q: np.ndarray, q_rate: np.ndarray) -> np.ndarray:
    """Mesh loads on (theta_p, theta_g, x_p, x_g, y_p, y_g) at the state ``q``, ``q_rate`` (6,) (He 2.11-2.16).

    Returns torques (N m) on the two rotations and forces (N) on the four translations.
    """
    delta = r_bp * q[0] - r_bg * q[1] + q[2] - q[3]
    delta_rate = r_bp * q_rate[0] - r_bg * q_rate[1] + q_rate[2] - q_rate[3]
    normal, friction = mesh_forces(tables, base_pitch, roll, roll_rate, delta, delta_rate)
    out = np.empty(6)
    pair_sum_loads(tables, base_pitch, r_bp, r_bg, roll, normal, friction, out)
    return out


@njit(cache=True)
def pair_sum_loads(tables: np.ndarray, base_pitch: float, r_bp: float, r_bg: float, roll: float, normal: np.ndarray,
                   friction: np.ndarray, out: np.ndarray) -> None:
    """The loads (6,) on (theta_p, theta_g, x_p, x_g, y_p, y_g) of pair loads N_i, F_fi at ``roll`` into ``out``
    (He 2.11-2.16, the moment arms interpolated at s)."""
    arm_p = interpolate(tables, PINION_ARM, base_pitch, roll)
    arm_g = interpolate(tables, GEAR_ARM, base_pitch, roll)
    total = normal.sum()
    out[0] = -r_bp * total - (arm_p * friction).sum()
    out[1] = r_bg * total + (arm_g * friction).sum()
    out[2] = -total
    out[3] = total
    out[4] = friction.sum()
    out[5] = -friction.sum()


def pair_loads_along(tables: np.ndarray, base_pitch: float, roll: np.ndarray, roll_rate, delta: np.ndarray,
                     delta_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`mesh_forces` along a trajectory: N_i and F_fi of shape (pairs, len(roll)), N (``roll_rate`` one value or
    one per sample). numpy, vectorised over the samples, with the operations of :func:`periodic_cell`,
    :func:`interpolate` and :func:`mesh_forces` (tested equal to them bit for bit)."""
    count = tables.shape[2]
    x = np.asarray(roll, dtype=float) / base_pitch * count
    j = np.floor(x)
    j0 = j.astype(np.int64) % count
    j1 = (j0 + 1) % count
    w = x - j

    def at(row: int) -> np.ndarray:
        return (1.0 - w) * tables[row][:, j0] + w * tables[row][:, j1]

    normal = at(STIFFNESS) * (delta - at(ERROR)) + at(DAMPING) * (delta_rate - at(ERROR_SLOPE) * roll_rate)
    return normal, at(MU) * normal


@njit(cache=True, inline="always")
def blended_mesh_loads(tables: np.ndarray, base_pitch: float, r_bp: float, r_bg: float, roll: float,
                       roll_rate: float, q: np.ndarray, q_rate: np.ndarray, forced: float, out: np.ndarray) -> None:
    """Mesh loads on (theta_p, theta_g, x_p, x_g, y_p, y_g) into ``out`` (6,), blended linearly in s between the
    two table positions s_j <= s < s_j+1: the compiled law both engines step with.

    A scalar, allocation-free form of :func:`mesh_loads` at the two table positions, weighted 1 - w and w:
    N_i = k_i (delta - forced eps_i) + c_i (delta' - forced eps_i' ds/dt), F_fi = mu_i N_i (He 2.9-2.10), loads
    of He 2.11-2.16 with the arms X_pi, X_gi. The loads are affine in the state, so blending them is the linear
    interpolation of K(t), C(t), F(t) between the samples. ``forced`` scales the unloaded-error excitation (1 for
    a run; 0 for the homogeneous columns of a monodromy matrix).
    """
    delta = r_bp * q[0] - r_bg * q[1] + q[2] - q[3]
    delta_rate = r_bp * q_rate[0] - r_bg * q_rate[1] + q_rate[2] - q_rate[3]
    j0, j1, w = periodic_cell(roll / base_pitch, tables.shape[2])
    normal = 0.0
    friction = 0.0
    moment_p = 0.0
    moment_g = 0.0
    for grid, weight in ((j0, 1.0 - w), (j1, w)):
        for i in range(tables.shape[1]):
            n_i = (tables[STIFFNESS, i, grid] * (delta - forced * tables[ERROR, i, grid])
                   + tables[DAMPING, i, grid] * (delta_rate - forced * tables[ERROR_SLOPE, i, grid] * roll_rate))
            f_i = tables[MU, i, grid] * n_i
            normal += weight * n_i
            friction += weight * f_i
            moment_p += weight * tables[PINION_ARM, i, grid] * f_i
            moment_g += weight * tables[GEAR_ARM, i, grid] * f_i
    out[0] = -r_bp * normal - moment_p
    out[1] = r_bg * normal + moment_g
    out[2] = -normal
    out[3] = normal
    out[4] = friction
    out[5] = -friction


#: columns of :func:`condensed_tables`: for each weight w in (1, mu_i, mu_i X_pi, mu_i X_gi) the node sums of w k_i,
#: w c_i, w k_i eps_i and w c_i eps_i' (the normal load, friction force and the two friction moments)
CONDENSED = 16


def condensed_tables(tables: np.ndarray) -> np.ndarray:
    """(P, 16) node sums over the pairs of the spur law's coefficients (:data:`CONDENSED`): at a table node the
    normal load, friction force and friction moments of He 2.9-2.16 are sum_i w_i n_i with
    n_i = k_i (delta - f eps_i) + c_i (delta' - f eps_i' ds/dt), so each is A delta + B delta' - f (E + ds/dt D)
    with four node sums; the compiled law reads them instead of every pair's seven rows."""
    k, c, mu = tables[STIFFNESS], tables[DAMPING], tables[MU]
    columns = []
    for weight in (np.ones_like(mu), mu, mu * tables[PINION_ARM], mu * tables[GEAR_ARM]):
        columns += [(weight * k).sum(axis=0), (weight * c).sum(axis=0), (weight * k * tables[ERROR]).sum(axis=0),
                    (weight * c * tables[ERROR_SLOPE]).sum(axis=0)]
    return np.ascontiguousarray(np.array(columns).T)


@njit(cache=True, inline="always")
def blended_condensed(condensed: np.ndarray, base_pitch: float, roll: float, roll_rate: float, delta: float,
                      delta_rate: float, forced: float) -> tuple[float, float, float, float]:
    """(normal load, friction force, pinion and gear friction moments) of :func:`blended_mesh_loads` from the node
    sums of :func:`condensed_tables`, blended linearly in s between the two table positions around ``roll``."""
    j0, j1, w = periodic_cell(roll / base_pitch, condensed.shape[0])
    a0, a1, a2, a3 = condensed_loads(condensed[j0], roll_rate, delta, delta_rate, forced)
    b0, b1, b2, b3 = condensed_loads(condensed[j1], roll_rate, delta, delta_rate, forced)
    v = 1.0 - w
    return v * a0 + w * b0, v * a1 + w * b1, v * a2 + w * b2, v * a3 + w * b3


#: columns of a row of :func:`rate_condensed`: for each of the four loads A, B and E + ds/dt D
RATE_CONDENSED = 12


def rate_condensed(rows: np.ndarray, roll_rate: float) -> np.ndarray:
    """(K, 12) rows of 16 node sums (:data:`CONDENSED`) at one roll rate ds/dt (m/s): per load A, B, E + ds/dt D."""
    sums = rows.reshape(-1, 4, 4)
    return np.ascontiguousarray(np.concatenate([sums[:, :, :2], sums[:, :, 2:3] + roll_rate * sums[:, :, 3:]],
                                               axis=2).reshape(-1, RATE_CONDENSED))


@njit(cache=True, inline="always")
def rate_condensed_loads(row: np.ndarray, delta: float, delta_rate: float,
                         forced: float) -> tuple[float, float, float, float]:
    """The four loads of :func:`condensed_loads` from one row of :func:`rate_condensed` (its roll rate)."""
    return (row[0] * delta + row[1] * delta_rate - forced * row[2], row[3] * delta + row[4] * delta_rate - forced * row[5],
            row[6] * delta + row[7] * delta_rate - forced * row[8], row[9] * delta + row[10] * delta_rate - forced * row[11])


@njit(cache=True, inline="always")
def condensed_loads(row: np.ndarray, roll_rate: float, delta: float, delta_rate: float,
                    forced: float) -> tuple[float, float, float, float]:
    """(normal load, friction force, pinion and gear friction moments) from one row of 16 node sums
    (:func:`condensed_tables`): A delta + B delta' - forced (E + ds/dt D) for each."""
    return (row[0] * delta + row[1] * delta_rate - forced * (row[2] + roll_rate * row[3]),
            row[4] * delta + row[5] * delta_rate - forced * (row[6] + roll_rate * row[7]),
            row[8] * delta + row[9] * delta_rate - forced * (row[10] + roll_rate * row[11]),
            row[12] * delta + row[13] * delta_rate - forced * (row[14] + roll_rate * row[15]))
