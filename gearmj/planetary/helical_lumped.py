"""The three-dimensional lumped model of a helical planetary set: six degrees of freedom per member.

Eritenel & Parker (2009, "Modal properties of three-dimensional helical planetary gears", J. Sound Vib. 325:397)
extend Lin & Parker's planar model (:mod:`gearmj.planetary.lumped`) by the axial translation and the two tilts of
every member. This module builds that model in gearmj's own form, re-derived here from the contact geometry
(the coordinates and the mesh rows are not those printed by Eritenel & Parker; the physics is).

Coordinates, in the frame turning with the carrier, z along the set's axis so that the sun's relative rotation
is positive about +z (the planar model's sense): each central member (sun, ring, carrier) has x, y, z, the tilts
tx, ty about the x, y axes (rad) and u = r theta_z (m); planet n at angle psi_n has its radial and tangential
translations, z, the tilts tr, tt about e_r(psi_n), e_t(psi_n) (rad) and u_n = r_bp theta_zn. Order: sun, ring,
carrier, planets, six each (``AXES``).

Mesh (one of planet n with the sun or the ring). The plane of action is tangent to the central member's base
circle at T = a e(psi_m), a the base radius, psi_m = psi_n - alpha_s (sun) or psi_n + alpha_r (ring); d = e(psi_m +
90 deg) is the transverse line of action of Lin & Parker. A contact point is p = T + l d + z e_z (l the roll from T,
z from the mid-plane). The tooth normal lies in the plane of action, perpendicular to the contact lines:

    n_sun = cos(beta_b) d + h sin(beta_b) e_z,     n_ring = cos(beta_b) d - h sin(beta_b) e_z,

with h = +1 for right-hand planets (then the sun is left-hand, the ring right-hand). Derivation: a helix of hand h
on the planet's base cylinder (radius r_bp) has the tangent h tan(beta_b) e_theta + e_z; at the planet's tangency
point with the sun line of action e_theta = -d_sun, with the ring line e_theta = +d_ring, and the normal is
perpendicular to the tangent within the plane. The sun (external mesh) is of the other hand, the ring (internal
mesh) of the same hand. The compression of the mesh spring at p is

    Delta = n . (U_central(p) - U_planet(p)),   U(p) = u + theta x (p - centre),

so its row on the coordinates is h(p) = G_central(p, n) - G_planet(p, n) with G(p, v) = (v.e1, v.e2, v.e3,
(rho x v).e1, (rho x v).e2, (rho x v).e3 / r) in each member's frame (rho = p - centre): the generalized load of
a unit force v at p (virtual work). At beta_b = 0 and z = 0 it is Lin & Parker's delta row. The row is affine in
(l, z): h = h_0 + l h_l + z h_z. Friction (He's law in the plane of action): mu N along o = e(psi_m) on the
driving member (sun; on the ring mesh the planet), signed by sgn(X - L_XP), row f = G_A(p, o) - G_B(p, o).

Time-averaged mesh (modes, statics). Over a mesh cycle the contact lines sweep the zone l_1 <= l <= l_2, |z| <=
W/2 uniformly, so the mean of the distributed stiffness is k_n E[h h^T] over the rectangle:

    K_mesh = k_n [h_c h_c^T + (l_2 - l_1)^2 / 12 h_l h_l^T + W^2 / 12 h_z h_z^T],   k_n = k_t / cos^2(beta_b),

h_c the row at the zone's centre, k_t the mean transverse mesh stiffness (Lin & Parker's k_sp, k_rp; a transverse
approach delta gives the normal compression delta cos beta_b and the LOA force k_n cos^2 beta_b delta). The two
variance terms are the mesh's tilting stiffness (Eritenel & Parker 2012, Mech. Mach. Theory 56: the moment of a
mesh spring distributed over the face).

Bearings: the planar ones (:func:`gearmj.planetary.lumped.bearing_rows`) plus, per central member, an axial spring
and a tilting spring on each of tx, ty; per planet pin an axial spring z_n - (z_c + r_c (tx_c sin psi_n - ty_c
cos psi_n)) and tilting springs tr_n - (tx_c cos psi_n + ty_c sin psi_n), tt_n - (-tx_c sin psi_n + ty_c cos
psi_n). Frame terms: Lin & Parker's Coriolis, centripetal and housing-circulation terms on the in-plane
translations, embedded from the planar model, and on every member's tilts the gyroscopic moments of its spin and
the turning frame's terms (:func:`tilt_frame_terms`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.planetary.lumped import CENTRAL, LumpedPlanetary
from gearmj.planetary.lumped import time_invariant_parts as planar_parts

#: the six coordinates of a central member; a planet's are radial, tangential, z, tr, tt, u
AXES = ("x", "y", "z", "tx", "ty", "u")
PLANET_AXES = ("radial", "tangential", "z", "tr", "tt", "u")
#: planar coordinate offset (x, y, u) -> offset in the six of a member
PLANAR_OFFSETS = (0, 1, 5)


@dataclass(frozen=True)
class OutOfPlane:
    """The axial and tilting parameters of a member: diametral inertia J_d (kg m^2), axial stiffness (N/m) and
    tilting stiffness (N m/rad) of its bearing (of a planet: its pin, relative to the carrier), viscous dampings
    (N s/m, N m s/rad)."""

    diametral_inertia: float
    axial_stiffness: float
    tilt_stiffness: float
    axial_damping: float = 0.0
    tilt_damping: float = 0.0


@dataclass(frozen=True)
class MeshZone:
    """The contact zone of a mesh in its plane of action: roll l (m) from the central member's tangency point,
    l_1 <= l <= l_2, and the face width W (m) centred on the mid-plane."""

    start: float
    end: float
    face_width: float

    @property
    def centre(self) -> float:
        return 0.5 * (self.start + self.end)


@dataclass(frozen=True)
class HelicalPlanetary:
    """Parameters of the six-DOF model (module doc): the planar Lin & Parker parameters, the out-of-plane ones per
    member, the base helix angle beta_b (rad), the planets' hand h (+1 right, -1 left), both mesh zones and each
    member's absolute spin (rad/s in the sense of the sun's static torque, for the gyroscopic moments)."""

    planar: LumpedPlanetary
    sun: OutOfPlane
    ring: OutOfPlane
    carrier: OutOfPlane
    planet: OutOfPlane
    base_helix_angle: float
    hand: int
    sun_zone: MeshZone
    ring_zone: MeshZone
    spins: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # absolute spin of sun, ring, carrier, planets

    @property
    def planets(self) -> int:
        return self.planar.planets

    @property
    def size(self) -> int:
        return 6 * (3 + self.planets)


def coordinate_names(planets: int) -> tuple[str, ...]:
    """Names of the 6 (N + 3) coordinates in model order."""
    names = [f"{member}_{axis}" for member in CENTRAL for axis in AXES]
    for n in range(1, planets + 1):
        names += [f"planet{n}_{axis}" for axis in PLANET_AXES]
    return tuple(names)


def central_index(member: str) -> int:
    """Index of a central member's x coordinate (y, z, tx, ty, u follow)."""
    return 6 * CENTRAL.index(member)


def planet_index(n: int) -> int:
    """Index of planet n's radial coordinate (0-based n)."""
    return 18 + 6 * n


def planar_embedding(planets: int) -> np.ndarray:
    """(6 (N + 3), 3 (N + 3)) selection placing the planar coordinates (x, y, u per member) in the six."""
    members = 3 + planets
    out = np.zeros((6 * members, 3 * members))
    for m in range(members):
        for planar, offset in enumerate(PLANAR_OFFSETS):
            out[6 * m + offset, 3 * m + planar] = 1.0
    return out


def _e(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle), 0.0])


def member_load(size: int, index: int, frame: tuple[np.ndarray, np.ndarray], radius: float, arm: np.ndarray,
                vector: np.ndarray) -> np.ndarray:
    """G(p, v): the generalized load on the six coordinates at ``index`` of a unit force ``vector`` at ``arm`` from
    the member's centre (``frame`` its in-plane axes e1, e2; ``radius`` the r of u = r theta_z)."""
    e1, e2 = frame
    moment = np.cross(arm, vector)
    row = np.zeros(size)
    row[index:index + 6] = (vector @ e1, vector @ e2, vector[2], moment @ e1, moment @ e2, moment[2] / radius)
    return row


@dataclass(frozen=True)
class AffineRows:
    """Rows of a mesh affine in the contact position: h = h0 + l hl + z hz (compression), f likewise (friction)."""

    h0: np.ndarray
    hl: np.ndarray
    hz: np.ndarray
    f0: np.ndarray
    fl: np.ndarray
    fz: np.ndarray

    def compression(self, roll: np.ndarray, z: np.ndarray) -> np.ndarray:
        """h at contact points (roll l, z arrays), shape (..., size)."""
        return self.h0 + roll[..., None] * self.hl + z[..., None] * self.hz

    def friction(self, roll: np.ndarray, z: np.ndarray) -> np.ndarray:
        return self.f0 + roll[..., None] * self.fl + z[..., None] * self.fz


def mesh_geometry(params: HelicalPlanetary, n: int, central: str) -> tuple[float, float, float, float]:
    """(psi_m, tangency radius a, centre distance a_m implied by the mesh, sign of the axial normal component)."""
    planar = params.planar
    if central == "sun":
        alpha, radius = planar.sun_pressure_angle, planar.sun.radius
        return (planar.planet_angles[n] - alpha, radius, (radius + planar.planet.radius) / math.cos(alpha), 1.0)
    alpha, radius = planar.ring_pressure_angle, planar.ring.radius
    return (planar.planet_angles[n] + alpha, radius, (radius - planar.planet.radius) / math.cos(alpha), -1.0)


def point_rows(params: HelicalPlanetary, n: int, central: str, roll: float, z: float) -> tuple[np.ndarray, np.ndarray]:
    """(h, f) of planet n's mesh with ``central`` at the contact point (roll l, z) (module doc)."""
    psi_m, radius, distance, axial = mesh_geometry(params, n, central)
    beta = params.base_helix_angle
    d = _e(psi_m + math.pi / 2)
    normal = math.cos(beta) * d + axial * params.hand * math.sin(beta) * np.array([0.0, 0.0, 1.0])
    o = _e(psi_m)
    point = radius * o + roll * d + np.array([0.0, 0.0, z])
    psi = params.planar.planet_angles[n]
    centre = distance * _e(psi)
    size = params.size
    c_index = central_index(central)
    c_frame = (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    p_frame = (_e(psi), _e(psi + math.pi / 2))
    p_index, r_bp = planet_index(n), params.planar.planet.radius

    def central_load(v):
        return member_load(size, c_index, c_frame, radius, point, v)

    def planet_load(v):
        return member_load(size, p_index, p_frame, r_bp, point - centre, v)

    h = central_load(normal) - planet_load(normal)
    f = central_load(o) - planet_load(o)
    return h, (f if central == "sun" else -f)


def affine_rows(params: HelicalPlanetary, n: int, central: str) -> AffineRows:
    """The affine rows of planet n's mesh with ``central`` (exact: the rows are affine in l and z)."""
    h0, f0 = point_rows(params, n, central, 0.0, 0.0)
    h1, f1 = point_rows(params, n, central, 1.0, 0.0)
    h2, f2 = point_rows(params, n, central, 0.0, 1.0)
    return AffineRows(h0, h1 - h0, h2 - h0, f0, f1 - f0, f2 - f0)


def zone(params: HelicalPlanetary, central: str) -> MeshZone:
    return params.sun_zone if central == "sun" else params.ring_zone


def mean_mesh_stiffness(params: HelicalPlanetary) -> np.ndarray:
    """K_mesh of the time-averaged, frictionless meshes (module doc), N/m, N, N m."""
    K = np.zeros((params.size, params.size))
    cos2 = math.cos(params.base_helix_angle) ** 2
    planar = params.planar
    for n in range(params.planets):
        for central, k_t in (("sun", planar.sun_mesh_stiffness), ("ring", planar.ring_mesh_stiffness)):
            rows, area = affine_rows(params, n, central), zone(params, central)
            centre = rows.h0 + area.centre * rows.hl
            K += k_t / cos2 * (np.outer(centre, centre) + (area.end - area.start) ** 2 / 12 * np.outer(rows.hl, rows.hl)
                               + area.face_width ** 2 / 12 * np.outer(rows.hz, rows.hz))
    return K


def out_of_plane_rows(params: HelicalPlanetary) -> list[tuple[np.ndarray, float, float]]:
    """The axial and tilting springs (module doc) as (deflection row, stiffness, damping)."""
    size, rows = params.size, []

    def row(entries: dict[int, float]) -> np.ndarray:
        out = np.zeros(size)
        for index, value in entries.items():
            out[index] += value
        return out

    for name in CENTRAL:
        i, member = central_index(name), getattr(params, name)
        rows.append((row({i + 2: 1.0}), member.axial_stiffness, member.axial_damping))
        rows.append((row({i + 3: 1.0}), member.tilt_stiffness, member.tilt_damping))
        rows.append((row({i + 4: 1.0}), member.tilt_stiffness, member.tilt_damping))
    c, pin, r_c = central_index("carrier"), params.planet, params.planar.carrier.radius
    for n, psi in enumerate(params.planar.planet_angles):
        p, cos, sin = planet_index(n), math.cos(psi), math.sin(psi)
        rows.append((row({p + 2: 1.0, c + 2: -1.0, c + 3: -r_c * sin, c + 4: r_c * cos}), pin.axial_stiffness,
                     pin.axial_damping))
        rows.append((row({p + 3: 1.0, c + 3: -cos, c + 4: -sin}), pin.tilt_stiffness, pin.tilt_damping))
        rows.append((row({p + 4: 1.0, c + 3: sin, c + 4: -cos}), pin.tilt_stiffness, pin.tilt_damping))
    return rows


def out_of_plane_matrices(params: HelicalPlanetary) -> tuple[np.ndarray, np.ndarray]:
    """(K, C) of the axial and tilting springs; rigid (``inf``) central ones are left out (held and removed)."""
    K, C = np.zeros((params.size, params.size)), np.zeros((params.size, params.size))
    for row, stiffness, damping in out_of_plane_rows(params):
        if not math.isinf(stiffness):
            K += stiffness * np.outer(row, row)
            C += damping * np.outer(row, row)
    return K, C


def mass_matrix(params: HelicalPlanetary) -> np.ndarray:
    """diag(m, m, m, J_d, J_d, I/r^2) per member, kg and kg m^2."""
    planar, diagonal = params.planar, []
    for name in CENTRAL:
        member = getattr(planar, name)
        tilt = getattr(params, name).diametral_inertia
        diagonal += [member.mass] * 3 + [tilt, tilt, member.rotational_mass]
    planet = planar.planet
    diagonal += ([planet.mass] * 3 + [params.planet.diametral_inertia] * 2 + [planet.rotational_mass]) * params.planets
    return np.diag(diagonal)


def tilt_frame_terms(diametral: float, polar: float, spin: float, frame: float) -> tuple[np.ndarray, np.ndarray]:
    """(G, K) on the tilts (t_1, t_2) of an axisymmetric member spinning at ``spin`` (absolute, rad/s), written in
    the frame turning at ``frame`` (rad/s) about the same axis: G = (2 J_d Omega - J_p s) J, K = (J_p s Omega -
    J_d Omega^2) I, J = [[0, -1], [1, 0]].

    Derivation: the inertial-frame tilt phi = t_1 + i t_2 of the member obeys J_d phi'' - i J_p s phi' = M (the
    angular momentum J_d a x a' + J_p s a of the symmetry axis a = (t_2, -t_1, 1)); with phi = phi_r exp(i Omega t)
    it becomes J_d phi_r'' + i (2 J_d Omega - J_p s) phi_r' + (J_p s Omega - J_d Omega^2) phi_r = M_r. At s = Omega
    = 0 nothing is added; the translations' Coriolis and centripetal terms of Lin & Parker are the same form with
    J_d -> m and J_p = 0."""
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    return (2 * diametral * frame - polar * spin) * J, (polar * spin * frame - diametral * frame**2) * np.eye(2)


def gyroscopic_parts(params: HelicalPlanetary) -> tuple[np.ndarray, np.ndarray]:
    """(C, K) of :func:`tilt_frame_terms` for every member: the spins' gyroscopic moments on the tilts and the
    turning frame's terms (the tilt springs of the central members are isotropic, so the frame leaves them)."""
    planar, frame = params.planar, params.planar.carrier_speed
    C, K = np.zeros((params.size, params.size)), np.zeros((params.size, params.size))
    members = [(central_index(name), getattr(params, name).diametral_inertia,
                getattr(planar, name).rotational_mass * getattr(planar, name).radius ** 2, spin)
               for name, spin in zip(CENTRAL, params.spins[:3])]
    planet = planar.planet
    members += [(planet_index(n), params.planet.diametral_inertia, planet.rotational_mass * planet.radius ** 2,
                 params.spins[3]) for n in range(params.planets)]
    for index, diametral, polar, spin in members:
        g, k = tilt_frame_terms(diametral, polar, spin, frame)
        C[index + 3:index + 5, index + 3:index + 5] += g
        K[index + 3:index + 5, index + 3:index + 5] += k
    return C, K


def time_invariant_parts(params: HelicalPlanetary) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(M, C0, K0, F0): the planar parts (bearings, Coriolis, centripetal, circulation, preloads) embedded, plus
    the axial and tilting springs and the tilts' gyroscopic and frame terms (:func:`gyroscopic_parts`)."""
    E = planar_embedding(params.planets)
    _, c_planar, k_planar, f_planar = planar_parts(params.planar)
    k_out, c_out = out_of_plane_matrices(params)
    c_gyro, k_gyro = gyroscopic_parts(params)
    return (mass_matrix(params), E @ c_planar @ E.T + c_out + c_gyro, E @ k_planar @ E.T + k_out + k_gyro,
            E @ f_planar)

