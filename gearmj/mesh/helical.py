"""The helical mesh law with sliding friction (He Ch. 6, Eqs. 6.1-6.37) on the physical coordinates of both gears.

Coordinates (He 6.3), in the mesh frame (x along the LOA, y off it, z axial): per gear three translations
u_x, u_y, u_z and three small rotations theta_x, theta_y (rocking, right-handed about the mesh x, y axes) and
theta_z, positive in the gear's direction of nominal rotation (pinion about -z, gear about +z; He's pinion
theta_zp is about +z, which is why his composite displacement reads r_bp theta_zp + r_bg theta_zg). The law
sees the two theta_z only through cos beta_b (r_bp theta_zp - r_bg theta_zg), so the free rigid-body rotation
(which friction would drive) never enters it; :mod:`gearmj.system` places the 12 coordinates of a mesh on the
coordinates of a train (``FULL_AXES`` of the pinion, then of the gear).

Mesh (He 6.3-6.22). In the pinion frame a contact point is r_p = (x, r_bp, z); seen from the gear centre
r_g = (x - L_XY, -r_bg, z). The normal of the flanks lies in the plane of action, perpendicular to the
contact lines (direction (sin beta_b, 0, cos beta_b), :mod:`gearmj.geometry.helical`):
n = (cos beta_b, 0, -sin beta_b). The mesh-spring compression at the point (He 6.4) is

    Delta(x, z) = n . (u_pc - u_gc) = h(x, z) . q,   u_pc = u_p + theta_p x r_p,  u_gc = u_g + theta_g x r_g,

and the load on the pinion per unit line length (He 6.7) is k Delta f, f = -n + mu sgn(x - x_P) e_y
(Coulomb friction opposing the sliding velocity of He 6.6, reversing at the pitch line x_P = L_XP);
the gear carries -k Delta f. The generalized load of a point force F at r is (F, r x F) by virtual
work, so the mesh adds

    K_mesh(t) = -k sum_lines int_line w(x, z) h(x, z)^T dl,   w = (G_p^T f, -G_g^T f)

with G the point Jacobians. This is He 6.8-6.22 in matrix form: He evaluates the same line integrals in
closed form over his Regions 1-3 and Zones 1-8 (Eqs. 6.9-6.19, 6.23-6.24); several of those printed
expressions are scrambled in the extraction (e.g. the x_e in 6.10b/6.18e, which must be the gear-centre
x_g, and the mixed signs of 6.4 vs 6.39c). Here the integrand is a quadratic polynomial in the position
along the line, so two-point Gauss-Legendre quadrature on each side of the pitch line (the split of He
6.13, 6.19c-d) integrates it exactly. The compression reproduces He 6.4 and the moments He 6.20 and 6.22 term by
term (He's direction is -n and his pinion theta_z points along +z). With mu = 0, w = -h and K_mesh = k int h h^T dl is symmetric; the torsional row of the
reduced system is then r_bp m_e / J_p times the pinion theta_z row minus r_bg m_e / J_g times the gear
row, exactly as in the spur engine, so the 12-DOF model tends to the 6-DOF one as beta_b -> 0.

Stiffness density (He 6.2, reconstructed): He divides the FE pair stiffness K_i = N_i / (r_bp Theta_zp)
(normal load over transverse approach) by the contact length. gearmj's mesh stiffness is transverse
(force along the LOA over approach along the LOA, sum of loads = T_p / r_bp), and a transverse approach
delta gives a normal compression delta cos beta_b whose normal load has the LOA component cos beta_b
again, so k = k_mean / (L_mean cos^2 beta_b) with L_mean = eps_alpha W / cos beta_b. This keeps the cycle
mean of the model's transverse stiffness equal to the input mean and the axial mesh force equal to
tan beta_b times the LOA force.

Damping. Supports: diagonal 2 zeta_B sqrt(K m) on the translations (He 6.32-6.33) and
2 zeta_B sqrt(K_theta J_d) on rocking (He 6.34-6.35). Mesh: He 6.36-6.37 (scrambled; only the theta_z
diagonal) is replaced by the law of :mod:`gearmj.mesh` (``damping.mesh_law``): proportional, C_mesh(t) =
(2 zeta_m / omega_m) K_mesh(t), omega_m = sqrt(k_mean / m_e); constant and per-pair, each contact line is a
pair whose damping c_i of :func:`gearmj.mesh.mesh_damping` scales its own stiffness matrix. In the spur
limit it is exactly the spur engine's mesh damping; it loads every direction of the mesh force, as the
mesh spring itself does.

Supports (He 6.25-6.35) are springs of the train (:mod:`gearmj.mesh.supports`, :mod:`gearmj.system`): the
LOA and OLOA values of :func:`gearmj.mesh.supports.support_stiffness` for a pair file, the axial
``bearing_stiffness_z`` and rocking ``tilt_stiffness``; He's shaft rocking terms and the Lim-Singh couplings
K_x theta_y, K_y theta_x of He 6.25-6.31 are not modelled.

The compiled form :func:`blended_helical_loads` (numba) is what both engines step with.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from gearmj.errors import ModelError
from gearmj.geometry.helical import HelicalGeometry, helical_geometry
from gearmj.jit import njit
from gearmj.mesh.spur import effective_mass, mesh_damping, periodic_cell, proportional_damping_factor
from gearmj.model.schema import Gear, GearPair

#: physical coordinates per gear (u_x, u_y, u_z, theta_x, theta_y, theta_z), pinion block then gear block
FULL_AXES = ("x", "y", "z", "tx", "ty", "tz")
#: Gauss-Legendre nodes on [0, 1] (two points: exact for the quadratic integrands of He 6.10-6.22)
GAUSS_NODES = np.array([0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)])
GAUSS_WEIGHTS = np.array([0.5, 0.5])


@dataclass(frozen=True)
class LineQuadrature:
    """Quadrature points on all contact lines over the cycle, arrays of shape (pairs, P, 4).

    Each line is split at the pitch line (He 6.13, 6.19c-d) and gets two Gauss points per part;
    ``weight`` is the line length each point stands for (m, 0 out of contact), ``sliding_sign`` is
    sgn(x - x_P) of the part (He 6.6).
    """

    x: np.ndarray
    z: np.ndarray
    weight: np.ndarray
    sliding_sign: np.ndarray


def line_quadrature(helical: HelicalGeometry, roll: np.ndarray, nodes: np.ndarray = GAUSS_NODES,
                    weights: np.ndarray = GAUSS_WEIGHTS) -> LineQuadrature:
    """Gauss points of the contact lines of He 6.9 / 6.24 at cycle roll distances ``roll`` (m); ``nodes`` and
    ``weights`` the Gauss-Legendre rule on [0, 1] of each part (default two points; the contact law of
    :mod:`gearmj.mesh.helical_contact` slices finer)."""
    lines = helical.contact_lines(roll)
    pitch = np.clip(helical.pitch_line_x, lines.x_m, lines.x_f)
    parts = ((lines.x_m, pitch, -1.0), (pitch, lines.x_f, 1.0))
    tan_b, sin_b = math.tan(helical.base_helix_angle), math.sin(helical.base_helix_angle)
    x, weight, sign = [], [], []
    for start, end, part_sign in parts:
        for node, share in zip(nodes, weights):
            x.append(start + node * (end - start))
            weight.append(share * (end - start) / sin_b)
            sign.append(np.full_like(start, part_sign))
    x = np.stack(x, axis=-1)
    z = lines.z_m[..., None] + (x - lines.x_m[..., None]) / tan_b
    return LineQuadrature(x, z, np.stack(weight, axis=-1), np.stack(sign, axis=-1))


def generalized_load(arm: np.ndarray, vector: np.ndarray, spin: float) -> np.ndarray:
    """G^T v for a point at ``arm`` (..., 3) of one gear: (v, (r x v)_x, (r x v)_y, spin (r x v)_z), shape (..., 6).

    ``spin`` is the sign of the gear's theta_z axis along +z (-1 pinion, +1 gear). Used both for the
    load of a point force v and, with v = n, for the compression row h (the same Jacobian).
    """
    vector = np.broadcast_to(vector, arm.shape)
    moment = np.cross(arm, vector)
    return np.concatenate([vector, moment[..., :2], spin * moment[..., 2:]], axis=-1)


def mesh_rows(helical: HelicalGeometry, quad: LineQuadrature, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """(h, w) at every quadrature point, shape (pairs, P, 4, 12): Delta = h.q (He 6.4) and the load per unit
    normal line load on the 12 physical coordinates (He 6.7, 6.16, 6.21)."""
    geo = helical.transverse
    beta_b = helical.base_helix_angle
    normal = np.array([math.cos(beta_b), 0.0, -math.sin(beta_b)])
    arm_p = np.stack([quad.x, np.full_like(quad.x, geo.pinion.base_radius), quad.z], axis=-1)
    arm_g = np.stack([quad.x - geo.L_XY, np.full_like(quad.x, -geo.gear.base_radius), quad.z], axis=-1)
    force = -normal + mu * quad.sliding_sign[..., None] * np.array([0.0, 1.0, 0.0])
    h = np.concatenate([generalized_load(arm_p, normal, -1.0), -generalized_load(arm_g, normal, 1.0)], axis=-1)
    w = np.concatenate([generalized_load(arm_p, force, -1.0), -generalized_load(arm_g, force, 1.0)], axis=-1)
    return h, w


def mesh_stiffness_matrices(helical: HelicalGeometry, roll: np.ndarray, density: float, mu: float) -> np.ndarray:
    """K_mesh(t_j) on the 12 physical coordinates (He 6.8-6.22 integrated over all lines), (P, 12, 12), SI."""
    quad = line_quadrature(helical, roll)
    h, w = mesh_rows(helical, quad, mu)
    return -density * np.einsum("ijq,ijqa,ijqb->jab", quad.weight, w, h)


def static_stiffness(model: GearPair, helical: HelicalGeometry | None = None):
    """The static stiffness analysis behind the helical model, a :class:`gearmj.stiffness.MeshStiffness`.

    ``pem`` uses the helical slice method; ``rectangular`` and ``table`` the transverse section (their
    warning that the face contact ratio is ignored does not apply: only the mean is used here).
    """
    from gearmj.stiffness import analysis_torque, mesh_stiffness
    from gearmj.stiffness.helical import helical_mesh_stiffness

    helical = helical_geometry(model) if helical is None else helical
    check_helix(model, helical)
    if model.stiffness.method == "pem":
        return helical_mesh_stiffness(model, analysis_torque(model, None), helical)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="helical model: mesh stiffness of the transverse section")
        return mesh_stiffness(model, helical.transverse)


def mean_transverse_stiffness(model: GearPair, helical: HelicalGeometry, stiffness=None) -> float:
    """Cycle mean of the transverse mesh stiffness of :func:`static_stiffness` (or ``stiffness``), N/m."""
    stiffness = static_stiffness(model, helical) if stiffness is None else stiffness
    return float(stiffness.total_stiffness.mean())


def stiffness_density(helical: HelicalGeometry, mean_stiffness: float) -> float:
    """Constant mesh stiffness per unit contact-line length k = k_mean / (L_mean cos^2 beta_b) (He 6.2 as
    reconstructed in the module docstring), N/m^2."""
    return mean_stiffness / (helical.mean_contact_length * math.cos(helical.base_helix_angle) ** 2)


def diametral_inertia(gear: Gear) -> float:
    """Rocking inertia J_d, kg m^2: ``diametral_inertia`` or, if not given, that of a thin disc J/2 + m b^2/12."""
    if gear.diametral_inertia is not None:
        return gear.diametral_inertia
    return gear.polar_inertia / 2 + gear.mass * gear.face_width**2 / 12



def check_helix(model: GearPair, helical: HelicalGeometry) -> None:
    """The 12-DOF model needs inclined contact lines (a spur pair gives no slices: NaN stiffness)."""
    if not helical.base_helix_angle > 0:
        raise ModelError(f"pair.helix_angle = {model.pair.helix_angle:.6g} rad: the 12-DOF helical model needs a "
                         "helix angle > 0 (use solver.dof = 6 for spur gears).")


def check_model(model: GearPair, helical: HelicalGeometry) -> None:
    """The 12-DOF model's assumptions: a helix, Coulomb friction (He 6.2, assumption 3), positive speed."""
    check_helix(model, helical)
    if model.friction.model != "coulomb":
        raise ModelError(f"friction.model = {model.friction.model!r} is not available in the 12-DOF helical model; "
                         "allowed: coulomb (constant mu, He 6.2).")
    if not model.operating.speed > 0:
        raise ModelError(f"operating.speed = {model.operating.speed:.6g} rad/s must be positive.")


@dataclass(frozen=True)
class HelicalMeshTables:
    """The helical mesh law sampled over one mesh period on the 12 physical coordinates (FULL_AXES of the
    pinion, then of the gear; theta_z along each gear's nominal rotation), SI.

    The mesh load on those coordinates at t_j = j T / P is Q = -(stiffness[j] q + damping[j] q'); both
    engines interpolate the samples linearly (periodically) in t / T. ``stiffness`` is K_mesh of He
    6.8-6.22, ``damping`` = (2 zeta_m / omega_m) K_mesh (module docstring).
    """

    stiffness: np.ndarray  # (P, 12, 12), N/m, N, N m (rows loads, columns displacements)
    damping: np.ndarray  # (P, 12, 12), N s/m ...
    period: float  # mesh period T at operating.speed, s
    effective_mass: float  # m_e of He 4.2, kg
    mean_stiffness: float  # cycle mean of the transverse mesh stiffness, N/m


def helical_mesh_tables(model: GearPair, *, stiffness=None) -> HelicalMeshTables:
    """The mesh law of the 12-DOF helical model on its physical coordinates, shared by the lumped and MuJoCo
    engines. ``stiffness`` as in :func:`assemble_helical`; samples: ``stiffness.positions`` per period."""
    helical = helical_geometry(model)
    check_model(model, helical)
    geo = helical.transverse
    m_e = effective_mass(model, geo)
    k_mean = mean_transverse_stiffness(model, helical, stiffness)
    positions = model.stiffness.positions
    roll = np.arange(positions) * (geo.base_pitch / positions)
    density = stiffness_density(helical, k_mean)
    mesh_k = mesh_stiffness_matrices(helical, roll, density, model.friction.mu)
    if model.damping.mesh_law == "proportional":  # C = (2 zeta_m / omega_m) K_mesh
        mesh_c = proportional_damping_factor(k_mean, model.damping.mesh_ratio, m_e) * mesh_k
    else:
        mesh_c = line_damping_matrices(model, helical, roll, density, k_mean, m_e)
    return HelicalMeshTables(mesh_k, mesh_c, geo.mesh_period(model.operating.speed), m_e, k_mean)


def line_damping_matrices(model: GearPair, helical: HelicalGeometry, roll: np.ndarray, density: float,
                          k_mean: float, m_e: float) -> np.ndarray:
    """C_mesh(t_j) (P, 12, 12) for the laws of :func:`gearmj.mesh.mesh_damping` that are not proportional:
    each contact line is a pair of transverse stiffness k_i = density L_i cos^2(beta_b) whose damping c_i
    scales its own K_i, C = sum_i (c_i / k_i) K_i."""
    quad = line_quadrature(helical, roll)
    h, w = mesh_rows(helical, quad, model.friction.mu)
    per_line = -density * np.einsum("ijq,ijqa,ijqb->ijab", quad.weight, w, h)
    return np.einsum("ij,ijab->jab", line_damping_scale(model, helical, quad, density, k_mean, m_e), per_line)


def line_damping_scale(model: GearPair, helical: HelicalGeometry, quad: LineQuadrature, density: float,
                       k_mean: float, m_e: float) -> np.ndarray:
    """c_i / k_i (s) of every contact line at the quadrature's rolls, (pairs, P): the line damping of
    :func:`line_damping_matrices` over its stiffness k_i = density L_i cos^2(beta_b); for the proportional law the
    constant 2 zeta_m / omega_m of :func:`helical_mesh_tables`."""
    if model.damping.mesh_law == "proportional":
        beta = proportional_damping_factor(k_mean, model.damping.mesh_ratio, m_e)
        return np.full(quad.weight.shape[:2], beta)
    line_k = density * math.cos(helical.base_helix_angle) ** 2 * quad.weight.sum(axis=-1)
    line_c = mesh_damping(line_k, model.damping.mesh_ratio, m_e, model.damping.mesh_law, k_mean)
    return np.divide(line_c, line_k, out=np.zeros_like(line_k), where=line_k > 0)


def error_loads(model: GearPair, tables: HelicalMeshTables, roll: np.ndarray, error: np.ndarray,
                error_slope: np.ndarray) -> np.ndarray:
    """The loads of the unloaded error on the 12 coordinates at the rolls ``roll`` (N,) (m since the start of the
    error period), (N, 2, 12): [j, 0] the stiffness part, [j, 1] the damping part per unit roll rate ds/dt.

    ``error`` and ``error_slope`` are the transverse unloaded error eps (m) and d eps / ds (-) of He 2.9 at the
    quadrature points of :func:`line_quadrature` at ``roll`` (pairs, N, 4): pitch, runout and profile deviations
    as in the spur law, and the lead slope and misalignment linear in z (:func:`gearmj.deviations.pair_error`).
    A slice of line length dl is compressed by Delta = h.q - eps_n, eps_n = eps cos(beta_b) (the transverse flank
    offset eps seen along the normal n), so its normal load is k (Delta) dl + c (Delta' ...) and the mesh adds to the
    loads of :class:`HelicalMeshTables` (Q = -K q - C q')

        Q_eps = -k sum_lines int w eps_n dl - ds/dt k sum_lines (c_i / k_i) int w (d eps_n / ds) dl

    with w of :func:`mesh_rows` and c_i / k_i of :func:`line_damping_scale`; d eps / ds is taken in the transverse
    section of the slice (the contact point moving with dx/ds = 1 at fixed z, as the spur law's eps_i'). The
    integrand is quadratic along a line for deviations linear in x and z, which the two Gauss points per part
    integrate exactly (the profile form's cosine to the quadrature's accuracy). A lead slope or misalignment thus
    loads one face end more than the other: the tilting moment of ISO 6336-1's K_Hbeta (docs/orders.md)."""
    helical = helical_geometry(model)
    quad = line_quadrature(helical, roll)
    _, w = mesh_rows(helical, quad, model.friction.mu)
    density = stiffness_density(helical, tables.mean_stiffness)
    cos_b = math.cos(helical.base_helix_angle)
    scale = line_damping_scale(model, helical, quad, density, tables.mean_stiffness, tables.effective_mass)
    stiffness = -density * cos_b * np.einsum("ijq,ijq,ijqa->ja", quad.weight, error, w)
    damping = -density * cos_b * np.einsum("ij,ijq,ijq,ijqa->ja", scale, quad.weight, error_slope, w)
    return np.ascontiguousarray(np.stack([stiffness, damping], axis=1))


def line_loads(model: GearPair, tables: HelicalMeshTables, roll: np.ndarray, q: np.ndarray,
               error: np.ndarray | float = 0.0) -> tuple[LineQuadrature, np.ndarray]:
    """The static normal load per unit contact-line length k (h.q - eps cos beta_b) (N/m) at the quadrature points
    (pairs, N, 4) of the rolls ``roll`` (N,) for the 12 mesh coordinates ``q`` (N, 12) and the transverse unloaded
    error ``error`` (m, broadcast to the points): the face load distribution of the law (:func:`error_loads`)."""
    helical = helical_geometry(model)
    quad = line_quadrature(helical, roll)
    h, _ = mesh_rows(helical, quad, model.friction.mu)
    density = stiffness_density(helical, tables.mean_stiffness)
    load = density * (np.einsum("ijqa,ja->ijq", h, q) - math.cos(helical.base_helix_angle) * np.asarray(error))
    return quad, np.where(quad.weight > 0, load, 0.0)


@njit(cache=True, inline="always")
def add_blended_error_loads(table: np.ndarray, phase: float, roll_rate: float, forced: float, out: np.ndarray) -> None:
    """Add forced (E_k(s) + ds/dt E_c(s)) of the (N, 2, 12) error loads of :func:`error_loads`, blended linearly at
    ``phase`` (error periods; periodic), to the 12 mesh loads ``out``."""
    j0, j1, w = periodic_cell(phase, table.shape[0])
    for a in range(12):
        below = table[j0, 0, a] + roll_rate * table[j0, 1, a]
        above = table[j1, 0, a] + roll_rate * table[j1, 1, a]
        out[a] += forced * ((1.0 - w) * below + w * above)




@njit(cache=True, inline="always")
def blended_helical_loads(stiffness: np.ndarray, damping: np.ndarray, phase: float, q: np.ndarray,
                          q_rate: np.ndarray, out: np.ndarray) -> None:
    """Mesh load Q = -(K(s) q + C(s) q') on the 12 mesh coordinates into ``out`` (12,), the (P, 12, 12) tables
    blended linearly at ``phase`` (mesh periods; periodic): the compiled law both engines step with."""
    j0, j1, w = periodic_cell(phase, stiffness.shape[0])
    for a in range(12):
        below = 0.0
        above = 0.0
        for b in range(12):
            below += stiffness[j0, a, b] * q[b] + damping[j0, a, b] * q_rate[b]
            above += stiffness[j1, a, b] * q[b] + damping[j1, a, b] * q_rate[b]
        out[a] = -((1.0 - w) * below + w * above)


#: largest rank of the node stiffness matrices applied through their factors (:func:`stiffness_factors`)
MAX_FACTOR_RANK = 4


def stiffness_factors(stiffness: np.ndarray, tolerance: float = 1e-13) -> np.ndarray | None:
    """(P, 2, 12, r) factors K_j = L_j R_j^T of the node stiffness matrices (P, 12, 12): [j, 0] = L_j, [j, 1] = R_j,
    or None when their rank r exceeds :data:`MAX_FACTOR_RANK` or the factors miss K by more than ``tolerance`` of its
    largest entry.

    The deflection of a slice of the contact lines is affine in its axial position (the mesh deflection and the
    tilts), so each K_j has rank 2 (measured: the third singular value is 1e-17 of the first); the compiled law then
    reads 2 x 12 r numbers per node instead of 144 (:func:`blended_helical_factor_loads`)."""
    u, values, vt = np.linalg.svd(stiffness)
    rank = int((values > tolerance * values.max()).sum(axis=1).max())
    if rank > MAX_FACTOR_RANK:
        return None
    factors = np.ascontiguousarray(np.stack([u[:, :, :rank] * values[:, None, :rank],
                                             np.transpose(vt[:, :rank, :], (0, 2, 1))], axis=1))
    rebuilt = factors[:, 0] @ np.transpose(factors[:, 1], (0, 2, 1))
    return factors if np.abs(rebuilt - stiffness).max() <= tolerance * np.abs(stiffness).max() else None


@njit(cache=True, inline="always")
def blended_helical_factor_loads(factors: np.ndarray, phase: float, q: np.ndarray, out: np.ndarray) -> None:
    """-K(s) q into ``out`` (12,) with the node matrices given by their factors K_j = L_j R_j^T
    (:func:`stiffness_factors`), blended linearly at ``phase``: :func:`blended_helical_stiffness_loads` in 2 x 24 r
    products instead of 2 x 144."""
    j0, j1, w = periodic_cell(phase, factors.shape[0])
    for a in range(12):
        out[a] = 0.0
    for node, weight in ((j0, 1.0 - w), (j1, w)):
        for k in range(factors.shape[3]):
            along = 0.0
            for b in range(12):
                along += factors[node, 1, b, k] * q[b]
            along *= weight
            for a in range(12):
                out[a] -= factors[node, 0, a, k] * along


@njit(cache=True, inline="always")
def blended_helical_stiffness_loads(stiffness: np.ndarray, phase: float, q: np.ndarray, out: np.ndarray) -> None:
    """-K(s) q into ``out`` (12,), K blended linearly at ``phase``: :func:`blended_helical_loads` for damping tables
    proportional to the stiffness tables, called with q + beta q' (half the table reads)."""
    j0, j1, w = periodic_cell(phase, stiffness.shape[0])
    for a in range(12):
        below = 0.0
        above = 0.0
        for b in range(12):
            below += stiffness[j0, a, b] * q[b]
            above += stiffness[j1, a, b] * q[b]
        out[a] = -((1.0 - w) * below + w * above)
