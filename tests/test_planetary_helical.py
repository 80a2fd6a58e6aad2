"""Helical planetary sets, six DOF per member (Eritenel & Parker 2009): the spur limit against Lin & Parker's
published frequencies, the modal structure, hand statics of the axial and tilting loads, the contact-line mesh
stiffness against closed forms and against the 12-DOF helical pair, and the refusals."""

from __future__ import annotations

import dataclasses
import functools
import math
from collections import Counter

import numpy as np
import pytest

from gearmj.errors import ModelError
from gearmj.model.schema import Support
from gearmj.planetary.examples import example_set, lin_parker_1999, lin_parker_helical
from gearmj.planetary.helical_lumped import central_index, planet_index
from gearmj.planetary.helical_modes import natural_modes, spring_forces, static_deflection
from gearmj.planetary.helical_set import Helix, helical_parameters, planet_hand
from gearmj.planetary.helical_system import helical_planetary_system
from gearmj.planetary.modes import natural_modes as planar_modes
from test_planetary_lumped import PUBLISHED

BETA = math.radians(20.0)


def helical_example(tilt: float = 1e7, pin_tilt: float = 1e7, fixed: str = "ring", mu: float = 0.0,
                    face: float | None = None, **options):
    """The bundled 28/26/80 example set (module 2 mm, 4 planets, 200 N m) with axial bearings 1e8 N/m and tilting
    stiffnesses ``tilt`` (central members), ``pin_tilt`` (planet pins), N m/rad."""
    pset = example_set(**options)
    central = Support(bearing_stiffness_x=1e8, bearing_stiffness_y=1e8, bearing_stiffness_z=1e8, tilt_stiffness=tilt)
    pin = dataclasses.replace(central, tilt_stiffness=pin_tilt)
    faces = {} if face is None else {"face_width": face}
    return dataclasses.replace(
        pset, sun=dataclasses.replace(pset.sun, support=central, **faces),
        planet=dataclasses.replace(pset.planet, support=pin, **faces),
        ring=dataclasses.replace(pset.ring, support=central, **faces),
        carrier=dataclasses.replace(pset.carrier, support=central),
        operating=dataclasses.replace(pset.operating, fixed=fixed),
        friction=dataclasses.replace(pset.friction, mu=mu))


@functools.lru_cache(maxsize=None)
def default_system(mu: float = 0.0):
    """The example set's time-varying system (cached: several tests read it)."""
    return helical_planetary_system(helical_example(mu=mu), Helix(BETA))


def out_of_plane(shape: np.ndarray) -> np.ndarray:
    """z, tilts of every member of a six-DOF shape."""
    return shape.reshape(-1, 6)[:, 2:5]


@pytest.mark.parametrize("planets", [3, 4, 5])
def test_spur_limit_reproduces_lin_parker_and_decouples_the_out_of_plane_modes(planets):
    """beta_b = 0: the modes without axial or tilting motion are Lin & Parker's planar ones, Table 2 (published,
    rtol 1e-3; measured as the planar model, max 3.7e-4) and the planar model's own (1e-10); every other mode has
    no in-plane motion at all (decoupled, < 1e-9)."""
    modes = natural_modes(lin_parker_helical(planets, 0.0))
    in_plane, outside = [], 0
    for i, f in enumerate(modes.frequencies_hz):
        shape = modes.shapes[:, i] / np.abs(modes.shapes[:, i]).max()
        if np.abs(out_of_plane(shape)).max() < 1e-9:
            in_plane.append(f)
        else:
            outside += 1
            assert np.abs(np.delete(shape.reshape(-1, 6), [2, 3, 4], axis=1)).max() < 1e-9
    planar = planar_modes(lin_parker_1999(planets)).frequencies_hz
    assert len(in_plane) == len(planar) and outside == 3 * (planets + 3)
    assert np.allclose(np.sort(in_plane)[1:], planar[1:], rtol=1e-10)
    rotational, translational, planet = PUBLISHED[planets]
    for f in rotational + translational + planet:
        assert np.min(np.abs(np.array(in_plane) - f)) / f < 1e-3


def structure(planets: int, beta: float) -> Counter:
    return Counter((kind, multiplicity) for _, multiplicity, kind in
                   natural_modes(lin_parker_helical(planets, beta)).groups(rtol=1e-6))


@pytest.mark.parametrize("planets", [3, 4, 5])
def test_modal_structure_of_an_equally_spaced_helical_set(planets):
    """Eritenel & Parker (2009): with six coordinates per member every mode is rotational-axial (12, simple, the
    rigid rotation among them), translational-tilting (12 pairs) or a planet mode (6 frequencies of multiplicity
    N - 3); none is mixed. Checked at beta_b = 20 deg."""
    expected = Counter({("rigid", 1): 1, ("rotational-axial", 1): 11, ("translational-tilting", 2): 12})
    if planets > 3:
        expected[("planet", planets - 3)] = 6
    assert structure(planets, BETA) == expected


def test_planet_modes_do_not_depend_on_the_number_of_planets_and_the_helix_couples_rotation_with_axial_motion():
    """Planet modes leave the central members at rest, so their frequencies are those of one planet on its pin
    between held central members: the same for N = 4, 5, 6 (1e-9). The helix couples each central member's
    rotation with its axial motion: at 20 deg the rotational-axial modes move both, at 0 deg none does."""
    planet = [[f for f, m, kind in natural_modes(lin_parker_helical(n, BETA)).groups(1e-6) if kind == "planet"]
              for n in (4, 5, 6)]
    assert np.allclose(planet[0], planet[1], rtol=1e-9) and np.allclose(planet[0], planet[2], rtol=1e-9)
    for beta, coupled in ((BETA, True), (0.0, False)):
        modes = natural_modes(lin_parker_helical(4, beta))
        both = 0
        for i, kind in enumerate(modes.kinds):
            central = modes.shapes[:18, i].reshape(3, 6) / np.abs(modes.shapes[:, i]).max()
            if kind == "rotational-axial" and np.abs(central[:, 2]).max() > 1e-6 and np.abs(central[:, 5]).max() > 1e-6:
                both += 1
        assert (both > 5) if coupled else (both == 0)


def pitch_point_arms(geom, ring: bool, centroid: float) -> tuple[float, float]:
    """(radial, tangential) position of a mesh's contact-zone centre relative to the planet centre, in the planet's
    radial/tangential frame, from the transverse geometry (textbook trigonometry, not the model's rows): on the sun
    mesh the centre lies (L - l_c) before the planet's tangency point (L = a sin alpha, l_c from the sun's tangency),
    on the ring mesh X_c beyond it along the ring's line of action."""
    r_bp = geom.pinion.base_radius if ring else geom.gear.base_radius
    alpha = geom.operating_pressure_angle
    if ring:
        return r_bp * math.cos(alpha) + centroid * math.sin(alpha), r_bp * math.sin(alpha) - centroid * math.cos(alpha)
    back = geom.L_XY - centroid
    return -r_bp * math.cos(alpha) - back * math.sin(alpha), r_bp * math.sin(alpha) - back * math.cos(alpha)


@pytest.mark.slow
@pytest.mark.parametrize("hand", ["right", "left"])
def test_static_axial_and_tilting_loads_against_hand_statics(hand):
    """Star set (carrier held, so no frame terms), frictionless, tilts 1e13 N m/rad (uniform load over the face),
    200 N m on the sun, quasi-static at every sample of the time-varying system:

    * every mesh's normal load N = T_s / (N_p r_bs cos beta_b), its axial component W tan beta_b;
    * the sun's bearing takes the thrust T_s tan beta_b / r_bs, along +z for right-hand planets (a left-hand sun
      driving counter-clockwise: the left-hand rule puts the driver's thrust along -z, so its bearing pushes +z),
      the ring's the opposite, the planets none (their two axial forces cancel);
    * each pin reacts the planet's tilting couple: the moments of the two axial forces W tan beta_b at the zone
      centres (arms by textbook trigonometry, :func:`pitch_point_arms`), against the planet; checked on the
      time-averaged model (:func:`gearmj.planetary.helical_modes.static_deflection`), whose load is spread over the
      zone. In the time-varying system the couple follows the contact lines' moving centroid (here -34.23 to
      -34.33 N m against the zone's -33.62 N m);
    * equally spaced planets leave the central members without a tilting moment.
    Measured: 1e-12 relative (loads, thrusts), 1.2e-9 (the tilting couples: the tilts' own compliance)."""
    sign = 1 if hand == "right" else -1
    helix = Helix(BETA, sun="left" if hand == "right" else "right", planet=hand, ring=hand)
    pset = helical_example(tilt=1e13, pin_tilt=1e13, fixed="carrier")
    ltv = helical_planetary_system(pset, helix)
    system, params = ltv.system, ltv.params
    q = np.linalg.solve(system.stiffness, system.force[..., None])[..., 0]
    beta_b, r_bs, torque = params.base_helix_angle, params.planar.sun.radius, pset.operating.sun_torque
    load = torque / (pset.planets * r_bs * math.cos(beta_b))
    full = ltv.full_state(q)   # the quasi-static state at every sample, and each mesh's load rows there
    for mesh in ltv.meshes:
        assert np.allclose(np.einsum("ja,ja->j", mesh.load_rows, full), load, rtol=1e-10), mesh.name

    def out(name):
        return system.output(name, q, np.zeros_like(q))

    thrust = torque * math.tan(beta_b) / r_bs
    assert np.allclose(out("sun_fz_n"), sign * thrust, rtol=1e-10)
    assert np.allclose(out("ring_fz_n"), -sign * thrust, rtol=1e-10)
    for n in range(1, pset.planets + 1):
        assert np.allclose(out(f"planet{n}_pin_fz_n"), 0.0, atol=1e-9 * thrust)
    axial = sign * load * math.sin(beta_b)   # on the planet: +axial from the sun mesh, -axial from the ring mesh
    geom = ltv.helical.geometry
    sun_r, sun_t = pitch_point_arms(geom.sun_mesh, False, 0.5 * (geom.sun_mesh.L_XA + geom.sun_mesh.L_XD))
    ring_r, ring_t = pitch_point_arms(geom.ring_mesh, True, 0.5 * (geom.ring_mesh.L_XA + geom.ring_mesh.L_XD))
    moment_t = -(axial * sun_r - axial * ring_r)      # (rho x F_z e_z) . e_t = -rho_r F_z
    moment_r = axial * sun_t - axial * ring_t         # (rho x F_z e_z) . e_r = rho_t F_z
    static = spring_forces(params, static_deflection(params, torque))
    central, pins = static[:9], np.array(static[9:]).reshape(pset.planets, 3)
    assert np.abs(pins[:, 0]).max() < 1e-9 * thrust
    assert np.allclose(pins[:, 2], moment_t, rtol=1e-8)   # the spring's load on the planet is minus this
    assert np.allclose(pins[:, 1], moment_r, rtol=1e-8, atol=1e-8 * abs(moment_t))
    assert central[0] == pytest.approx(-sign * thrust, rel=1e-10)   # sun axial spring: k z_s = -(force on the sun)
    for member in range(3):
        assert max(abs(central[3 * member + 1]), abs(central[3 * member + 2])) < 1e-9 * abs(moment_t)


@pytest.mark.slow
def test_unequal_spacing_loads_the_carrier_with_the_sum_of_the_pin_couples():
    """Planets at 0, 90, 200, 280 deg (28 + 80 = 108 teeth: every (z_s + z_r) psi / 2 pi integer): the pins' tilting
    couples no longer cancel, and the carrier's tilting bearing takes their vector sum (static, rigid tilts as
    above; 1e-9)."""
    angles = tuple(math.radians(a) for a in (0.0, 90.0, 200.0, 280.0))
    pset = helical_example(tilt=1e13, pin_tilt=1e13, fixed="carrier", planet_angles=angles)
    ltv = helical_planetary_system(pset, Helix(BETA))
    system = ltv.system
    q = np.linalg.solve(system.stiffness[0], system.force[0])
    zero = np.zeros_like(q)
    total = np.zeros(2)
    for n, psi in enumerate(angles):
        m_r = system.output(f"planet{n + 1}_pin_mr_nm", q, zero)
        m_t = system.output(f"planet{n + 1}_pin_mt_nm", q, zero)
        # the pin puts -M on the planet, so +M on the carrier: the couple M_r e_r + M_t e_t
        total -= m_r * np.array([math.cos(psi), math.sin(psi)]) + m_t * np.array([-math.sin(psi), math.cos(psi)])
    carrier = np.array([system.output("carrier_mx_nm", q, zero), system.output("carrier_my_nm", q, zero)])
    assert np.linalg.norm(total) > 1.0
    assert np.allclose(carrier, -total, rtol=1e-9, atol=1e-9 * np.linalg.norm(total))


@pytest.mark.slow
def test_integer_face_contact_ratio_gives_a_constant_mesh_stiffness():
    """A helical mesh whose face contact ratio eps_beta is an integer has a constant total contact-line length
    (closed form: every line leaving the zone is replaced by one entering), so both the sun-planet and the internal
    ring-planet mesh stiffness are constant over the cycle (measured 1e-15), while at eps_beta = 0.5 they vary
    (> 5 %)."""
    reference = default_system().helical.sun_mesh
    pitch, tan_b = reference.transverse.base_pitch, math.tan(reference.base_helix_angle)
    for ratio, constant in ((1.0, True), (0.5, False)):
        ltv = helical_planetary_system(helical_example(face=ratio * pitch / tan_b), Helix(BETA))
        assert ltv.helical.sun_mesh.face_contact_ratio == pytest.approx(ratio, rel=1e-12)
        assert ltv.helical.ring_mesh.face_contact_ratio == pytest.approx(ratio, rel=1e-12)
        for mesh, member in zip(ltv.meshes[:2], ("sun", "ring")):
            u = central_index(member) + 5
            torsion = mesh.stiffness[:, u, u]
            spread = np.ptp(torsion) / torsion.mean()
            assert (spread < 1e-12) if constant else (spread > 0.05), (mesh.name, spread)


def test_time_averaged_meshes_are_the_zone_average_and_the_transverse_mean():
    """The sample mean of K(t) over a cycle equals the zone average of the time-averaged model (256 samples:
    measured 4e-7, the trapezoidal error of the piecewise-smooth line lengths); its torsional entry on the sun is
    k_t cos^2(beta_b) / cos^2(beta_b) = k_t, the helical pair's mean transverse stiffness (1e-6)."""
    from gearmj.planetary.helical_lumped import mean_mesh_stiffness

    ltv = default_system()
    sampled = sum(mesh.stiffness for mesh in ltv.meshes).mean(axis=0)
    averaged = mean_mesh_stiffness(ltv.params)
    assert np.abs(sampled - averaged).max() < 2e-6 * np.abs(averaged).max()
    u = central_index("sun") + 5
    k_t = ltv.params.planar.sun_mesh_stiffness
    assert sum(m.stiffness[:, u, u] for m in ltv.meshes if m.name.startswith("sun")).mean() / ltv.params.planets \
        == pytest.approx(k_t, rel=1e-6)


def pair_transform(params, n: int) -> np.ndarray:
    """(12, 6 (N + 3)): the 12-DOF pair coordinates (pinion = sun, gear = planet n; :mod:`gearmj.mesh.helical`:
    x along the line of action, y from the sun centre to its tangency point, z = x cross y = -e_z, theta_z along each
    gear's nominal rotation) in terms of the set's six-DOF coordinates."""
    psi = params.planar.planet_angles[n]
    psi_m = psi - params.planar.sun_pressure_angle
    d = np.array([-math.sin(psi_m), math.cos(psi_m)])
    o = np.array([math.cos(psi_m), math.sin(psi_m)])
    e_r, e_t = np.array([math.cos(psi), math.sin(psi)]), np.array([-math.sin(psi), math.cos(psi)])
    T = np.zeros((12, params.size))
    s, p = central_index("sun"), planet_index(n)
    for block, start, first, second, radius, spin in ((0, s, (1.0, 0.0), (0.0, 1.0), params.planar.sun.radius, 1.0),
                                                      (6, p, e_r, e_t, params.planar.planet.radius, -1.0)):
        frame = np.column_stack([first, second])  # member in-plane axes in the set frame
        T[block + 0, start:start + 2] = d @ frame
        T[block + 1, start:start + 2] = o @ frame
        T[block + 2, start + 2] = -1.0
        T[block + 3, start + 3:start + 5] = d @ frame
        T[block + 4, start + 3:start + 5] = o @ frame
        T[block + 5, start + 5] = spin / radius
    return T


@pytest.mark.parametrize("mu", [0.0, pytest.param(0.06, marks=pytest.mark.slow)])
def test_sun_mesh_matches_the_12_dof_helical_pair_law(mu):
    """Consistency with a second implementation: planet 1's sun mesh K(t) (rows from the set's contact geometry)
    equals the 12-DOF helical pair law of the same sun-planet pair (He 6.8-6.22 in the pair's own frame,
    :func:`gearmj.mesh.helical.mesh_stiffness_matrices`) mapped onto the set's coordinates, at every sample, with
    and without friction (measured 9e-16 relative)."""
    from gearmj.mesh.helical import mesh_stiffness_matrices, stiffness_density

    ltv = default_system(mu)
    helical, params = ltv.helical.sun_mesh, ltv.params
    samples = ltv.system.samples
    pitch = helical.transverse.base_pitch
    roll = np.arange(samples) * pitch / samples + 0.5 * helical.axial_pitch_offset
    pair = mesh_stiffness_matrices(helical, roll, stiffness_density(helical, params.planar.sun_mesh_stiffness), mu)
    T = pair_transform(params, 0)
    mapped = np.einsum("ai,jab,bk->jik", T, pair, T)
    mine = ltv.meshes[0].stiffness
    assert np.abs(mine - mapped).max() < 1e-12 * np.abs(mapped).max()


def test_slice_and_transverse_mean_stiffness_agree():
    """A second method for the mean mesh stiffness of the sun-planet mesh: the helical pair's slice method (used)
    against the transverse section's PEM + LTCA (the method the internal ring mesh uses): measured +1.6 %."""
    hs = default_system().helical
    transverse = float(hs.cycles.sun.stiffness.sum(0).mean())
    assert hs.params.planar.sun_mesh_stiffness == pytest.approx(transverse, rel=0.03)


@pytest.mark.parametrize("helix, message", [
    (Helix(BETA, sun="right"), "sun_hand = 'right' and planet_hand = 'right'"),
    (Helix(BETA, ring="left"), "ring_hand = 'left' and planet_hand = 'right'"),
    (Helix(math.radians(50.0)), "outside (0, 45] deg"),
    (Helix(BETA, planet="up"), "planet_hand = 'up'"),
    (Helix(BETA, pitch_plane="axial"), "pitch_plane = 'axial'"),
])
def test_inconsistent_hands_and_angles_are_refused(helix, message):
    with pytest.raises(ModelError, match=message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
        planet_hand(helix)


def test_unsupported_options_are_refused():
    pset = helical_example()
    with pytest.raises(ModelError, match="friction.model = 'xu'"):
        helical_planetary_system(dataclasses.replace(pset, friction=dataclasses.replace(pset.friction, model="xu")),
                                 Helix(BETA))
    rigid = dataclasses.replace(pset.planet.support, tilt_stiffness=math.inf)
    with pytest.raises(ModelError, match="planet.support: bearing_stiffness_z"):
        helical_parameters(dataclasses.replace(pset, planet=dataclasses.replace(pset.planet, support=rigid)),
                           Helix(BETA))


@pytest.mark.slow
def test_parkers_phasing_rule_holds_for_the_axial_and_tilting_loads():
    """Sequentially phased 29/25/79 teeth, 4 planets, mu = 0.04, shot to the periodic steady state (phase A, 3 s):
    Parker's (2000) rule in three dimensions (Eritenel & Parker 2009: rotational-axial and translational-tilting
    modes take the roles of the planar rotational and translational ones). Mesh order l loads the sun's axial and
    rotational coordinates only when z_s l / N is an integer (l = 4 here), its in-plane force and tilting moment only
    when (z_s l +- 1) / N is (l odd), and neither at l = 2; the carrier likewise. The cancelled harmonics are
    < 1e-7 of the largest of the same kind (measured: in-plane forces and tilting moments <= 1e-12, axial forces
    <= 4.6e-10 (sun, ring) and 2.2e-9 (carrier): the round-off of a kN mean thrust against its N-size harmonics);
    the loaded ones >= 8e-4."""
    from gearmj.lumped.shooting import periodic_steady_state

    pset = helical_example(mu=0.04, sun_teeth=29, planet_teeth=25, ring_teeth=79)
    ltv = helical_planetary_system(pset, Helix(BETA))
    steady = periodic_steady_state(ltv.system, 256)
    q, rate = steady.trajectory.q[:-1], steady.trajectory.q_rate[:-1]

    def harmonics(name: str) -> np.ndarray:
        values = ltv.system.output(name, q, rate)
        return np.abs(np.fft.rfft(values)[1:6]) / len(values)

    for member in ("sun", "ring", "carrier"):
        axial = harmonics(f"{member}_fz_n")
        in_plane = np.maximum(harmonics(f"{member}_fx_n"), harmonics(f"{member}_fy_n"))
        tilting = np.maximum(harmonics(f"{member}_mx_nm"), harmonics(f"{member}_my_nm"))
        for values, loaded in ((axial, {4}), (in_plane, {1, 3, 5}), (tilting, {1, 3, 5})):
            scale = values.max()
            for order in range(1, 6):
                assert (values[order - 1] > 1e-7 * scale) == (order in loaded), (member, order, values)


@pytest.mark.parametrize("spin, frame", [(300.0, 0.0), (300.0, 80.0), (-200.0, 50.0), (0.0, 60.0)])
def test_tilt_terms_give_the_rotor_whirl_seen_from_the_turning_frame(spin, frame):
    """An axisymmetric member (J_d, J_p) on isotropic tilting springs k, spinning at s: in a fixed frame its whirl
    frequencies are the roots of J_d w^2 - J_p s w - k = 0 (forward and backward whirl, the classic rotor result);
    seen from a frame turning at Omega they are |w - Omega| (closed form; 1e-10)."""
    from gearmj.planetary.helical_lumped import tilt_frame_terms

    diametral, polar, k = 2e-4, 3e-4, 5e4
    gyroscopic, stiffness = tilt_frame_terms(diametral, polar, spin, frame)
    state = np.block([[np.zeros((2, 2)), np.eye(2)],
                      [-(stiffness + k * np.eye(2)) / diametral, -gyroscopic / diametral]])
    computed = np.sort(np.abs(np.linalg.eigvals(state).imag))[::2]
    roots = np.roots([diametral, -polar * spin, -k])
    assert np.allclose(computed, np.sort(np.abs(roots - frame)), rtol=1e-10)


@pytest.mark.parametrize("central", ["sun", "ring"])
def test_spur_limit_rows_are_lin_parkers_delta_and_hes_friction_rows(central):
    """beta_b = 0, mid-plane: the compression row of each mesh at any roll is Lin & Parker's delta row and the
    friction row is the planar model's He friction row h = h0 + X pinion_arm_row + X_g gear_arm_row (validated there
    by the friction power balance), with the arms of the mesh tables: X from the pinion's tangency point (the sun,
    resp. the planet), the gear's arm L_XY - X on the planet, -(X + L_T) on the ring (1e-15)."""
    from gearmj.planetary.helical_lumped import mesh_geometry, planar_embedding, point_rows
    from gearmj.planetary.lumped import mesh_rows

    params = lin_parker_helical(4, 0.0)
    E = planar_embedding(4)
    for n in range(4):
        planar = mesh_rows(params.planar, n, central)
        psi_m, radius, distance, _ = mesh_geometry(params, n, central)
        alpha = params.planar.sun_pressure_angle if central == "sun" else params.planar.ring_pressure_angle
        along = distance * math.sin(alpha)                    # L_XY (sun mesh) or L_T (ring mesh)
        for roll in (-0.02, 0.004, 0.013):
            h, f = point_rows(params, n, central, roll, 0.0)
            if central == "sun":
                pinion_arm, gear_arm = roll, along - roll
            else:
                x = -roll - along                               # the planet's roll X: l = -(X + L_T)
                pinion_arm, gear_arm = x, -(x + along)
            friction = planar.h0 + pinion_arm * planar.pinion_arm_row + gear_arm * planar.gear_arm_row
            assert np.allclose(h, E @ planar.g, atol=1e-15)
            assert np.allclose(f, E @ friction, atol=1e-14)


@pytest.mark.parametrize("central", ["sun", "ring"])
def test_friction_rows_oppose_the_sliding_of_the_nominal_motion(central):
    """Every contact point of both meshes, across the zone and the face: the friction row's power on the nominal
    motion (carrier frame: the sun, planets and ring turning at their relative speeds) is -mu |X - X_P| g, the
    sliding speed of He 2.10 with the gradient g = |Omega_s| (1 + r_bs / r_bp) on the sun mesh and |Omega_p|
    (1 - r_bp / r_br) on the internal mesh (concave ring flank, same-sense rolling): friction opposes sliding,
    zero at the pitch line, independent of the axial position (closed form; 1e-12)."""
    from gearmj.planetary.helical_lumped import affine_rows, central_index, mesh_geometry, planet_index, zone

    ltv = default_system()
    params = ltv.params
    planar = params.planar
    pset = ltv.helical.transverse
    from gearmj.planetary.model import kinematics

    rel = kinematics(pset).relative(pset.sun.teeth, pset.planet.teeth, pset.ring.teeth)
    velocity = np.zeros(params.size)
    velocity[central_index("sun") + 5] = planar.sun.radius * rel["sun"]
    velocity[central_index("ring") + 5] = planar.ring.radius * rel["ring"]
    for n in range(params.planets):
        velocity[planet_index(n) + 5] = planar.planet.radius * rel["planet"]
    area = zone(params, central)
    rolls = np.linspace(area.start, area.end, 41)
    for n in range(params.planets):
        rows = affine_rows(params, n, central)
        _, radius, distance, _ = mesh_geometry(params, n, central)
        if central == "sun":
            x, pitch = rolls, planar.sun.radius * math.tan(planar.sun_pressure_angle)
            gradient = abs(rel["sun"]) * (1 + planar.sun.radius / planar.planet.radius)
        else:
            x = -rolls - distance * math.sin(planar.ring_pressure_angle)
            pitch = planar.planet.radius * math.tan(planar.ring_pressure_angle)
            gradient = abs(rel["planet"]) * (1 - planar.planet.radius / planar.ring.radius)
        for z in (-0.5 * area.face_width, 0.0, 0.5 * area.face_width):
            power = np.sign(x - pitch) * (rows.friction(rolls, np.full_like(rolls, z)) @ velocity)
            assert np.allclose(power, -np.abs(x - pitch) * gradient, atol=1e-12 * gradient * area.face_width)
