"""MJCF builder, involute meshes and scenes: every bundled model compiles with the system's inertias, meshes are
sound, teeth mesh in every mesh of every train."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import trimesh

from gearmj.geometry.spur import spur_geometry
from gearmj.mj.frames import frame_map
from gearmj.mj.builder import build_mjcf
from gearmj.mj.callback import joint_addresses
from gearmj.geometry.internal import ring_circles
from gearmj.mj.meshes import gear_mesh, ring_mesh, transverse_outline
from gearmj.mj.scene import write_scene
from gearmj.model.layout import first_tooth_angles
from gearmj.model.loader import load_train
from gearmj.model.planetary import at_helical_dof
from gearmj.system import compile_system

from conftest import MODELS, ROOT

#: every bundled model (a helical planetary set at dof 12, as gearmj scene and run take it: docs/planetary.md)
MODEL_FILES = sorted(MODELS.glob("*.toml"))
#: bundled models without a committed scene: the helical sets' twisted meshes are 7-9 MB of STL, built here instead
NO_SCENE = ("planetary_helical", "planetary_helical_two_stage")


@pytest.fixture(scope="module", params=MODEL_FILES, ids=lambda p: p.stem)
def system(request):
    return compile_system(at_helical_dof(load_train(request.param), None)), request.param


def test_every_bundled_model_compiles_with_the_system_inertias_and_the_nominal_keyframe(system):
    system, _ = system
    xml, assets = build_mjcf(system, 1e-6)
    model = mujoco.MjModel.from_xml_string(xml, assets)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    # gravity and contacts off, RK4, every gear geom visual only
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert np.all(model.geom_contype == 0) and np.all(model.geom_conaffinity == 0)
    # the keyframe turns every station at its nominal speed
    at = joint_addresses(model, [c.name for c in system.coordinates])
    np.testing.assert_allclose(data.qvel[at], system.speeds, rtol=1e-15)
    # MuJoCo's mass matrix on the system's coordinates is the system's diagonal mass: the bodies carry the
    # inertias the lumped engine uses (subtree masses on the slides, station inertias on the hinges)
    mujoco.mj_forward(model, data)
    mass = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass)
    mass = mass[np.ix_(at, at)]
    frames = frame_map(system)
    if frames is not None:  # a planetary set: MuJoCo's joints are q_mj = T^-1 q (gearmj.mj.frames)
        inverse = np.linalg.inv(frames.matrices(0.0, system.size)[0])
        mass = inverse.T @ mass @ inverse
    np.testing.assert_allclose(mass, np.diag(system.mass), rtol=1e-12, atol=1e-12 * system.mass.max())


def test_committed_scene_is_current_and_loads_with_plain_mujoco(system, tmp_path):
    system, path = system
    scene = ROOT / "scenes" / f"{path.stem}.xml"
    fresh = write_scene(system, tmp_path / scene.name)
    if path.stem in NO_SCENE:  # not committed: the scene written here, its meshes closed solids
        assert not scene.exists(), f"{scene.name} is committed: drop it from NO_SCENE"
        scene = fresh[0]
        assert all(trimesh.load(f).is_watertight for f in fresh[1:])
    elif not scene.exists():
        pytest.fail(f"scene {scene.name} is missing: run gearmj scene {path} -o {scene}")
    else:
        assert scene.read_text() == fresh[0].read_text(), "scene is stale: regenerate it with gearmj scene"
    model = mujoco.MjModel.from_xml_path(str(scene))
    assert model.nmesh == sum(len(station.gears) for shaft in system.shafts for station in shaft.stations) + sum(
        3 + part.part.planets for part in system.planetary)  # a set: sun, ring, carrier plate, planets


def test_spur_and_helical_meshes_are_closed_and_have_the_gear_area(example_i):
    geom = spur_geometry(example_i)
    circles, b = geom.pinion, example_i.pinion.face_width
    spur = gear_mesh(circles, geom.reference_pressure_angle, b)
    helical = gear_mesh(circles, geom.reference_pressure_angle, b, math.radians(21.5))
    assert spur.is_watertight and spur.is_volume and helical.is_watertight and helical.is_volume
    # twisting each section keeps its area: equal volumes up to the chords of the twisted side walls
    assert helical.volume == pytest.approx(spur.volume, rel=2e-3)
    # area of the outline by the shoelace formula equals volume / face width, and lies between the
    # root and tip disks, close to the reference disk (tooth and gap share the pitch circle)
    x, y = transverse_outline(circles, geom.reference_pressure_angle, 0.0).T
    area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    assert spur.volume == pytest.approx(area * b, rel=1e-9)
    assert math.pi * circles.root_radius**2 < area < math.pi * circles.tip_radius**2
    assert area == pytest.approx(math.pi * circles.reference_radius**2, rel=0.03)


def test_helical_ring_mesh_is_closed_and_has_the_ring_volume():
    """The internal ring of planetary_helical (80 teeth, 2.13 mm transverse module, 30 mm face, 12 mm rim): twisting
    its sections keeps its volume, which lies close to the annulus between the reference circle and the rim (teeth
    and spaces share the reference circle)."""
    module, alpha, face = 2e-3 / math.cos(math.radians(20)), math.radians(20), 0.03
    circles = ring_circles(80, module, alpha)
    rim = circles.root_radius + 0.012
    spur = ring_mesh(circles, alpha, face, rim)
    helical = ring_mesh(circles, alpha, face, rim, 0.1, math.radians(20))
    assert spur.is_watertight and spur.is_volume and helical.is_watertight and helical.is_volume
    assert helical.volume == pytest.approx(spur.volume, rel=1e-3)
    assert spur.volume == pytest.approx(math.pi * (rim**2 - circles.reference_radius**2) * face, rel=0.01)
    # the twist of the top section against the bottom one: face tan(beta) / r_ref about the axis, counter-clockwise
    # (a right hand): the phase of the tooth pattern, arg sum exp(i z theta) / z over the tip lands' vertices
    # (consistency: the mesh's own formula)
    tip = helical.vertices[np.isclose(np.hypot(*helical.vertices[:, :2].T), circles.tip_radius, rtol=1e-9)]
    phase = [np.angle(np.exp(80j * np.arctan2(v[:, 1], v[:, 0])).sum()) / 80 for v in
             (tip[tip[:, 2] < -face / 2 + 1e-9], tip[tip[:, 2] > face / 2 - 1e-9])]
    pitch = 2 * math.pi / 80
    expected = face * math.tan(math.radians(20)) / circles.reference_radius
    assert (phase[1] - phase[0]) % pitch == pytest.approx(expected % pitch, rel=1e-9)


def test_outline_flanks_are_involutes_with_the_reference_thickness(example_i):
    geom = spur_geometry(example_i)
    circles = geom.pinion
    outline = transverse_outline(circles, geom.reference_pressure_angle, 0.0)
    radius = np.hypot(*outline.T)
    angle = np.arctan2(outline[:, 1], outline[:, 0])
    # points of tooth 0 at the reference radius: their angular spread is the reference thickness
    flank = (np.abs(angle) < math.pi / circles.teeth) & (radius > circles.base_radius) & (radius < circles.tip_radius)
    r_ref = circles.reference_radius
    half = np.interp(r_ref, radius[flank & (angle > 0)][::-1], angle[flank & (angle > 0)][::-1])
    assert 2 * half * r_ref == pytest.approx(circles.reference_thickness, rel=2e-3)


def distance_to_outline(outline: np.ndarray, point: np.ndarray) -> float:
    """Shortest distance from ``point`` to the closed polyline ``outline`` (K, 2)."""
    start, end = outline, np.roll(outline, -1, axis=0)
    along = np.clip(np.einsum("ij,ij->i", point - start, end - start) / np.einsum("ij,ij->i", end - start,
                                                                              end - start), 0.0, 1.0)
    return float(np.hypot(*(start + along[:, None] * (end - start) - point).T).min())


@pytest.mark.parametrize("roll", ["L_XA", "L_XP", "L_XD"])
def test_teeth_touch_at_the_contact_point_on_the_line_of_action(example_i, roll):
    geom = spur_geometry(example_i)
    x = getattr(geom, roll)
    tooth_p, tooth_g = first_tooth_angles(geom, x)
    pinion = transverse_outline(geom.pinion, geom.reference_pressure_angle, tooth_p) + [0.0, -geom.pinion.base_radius]
    gear = transverse_outline(geom.gear, geom.reference_pressure_angle, tooth_g) + [geom.L_XY, geom.gear.base_radius]
    for outline in (pinion, gear):
        # the outline passes through the contact point (within the chord error of the flank polyline)
        assert distance_to_outline(outline, np.array([x, 0.0])) < 2e-3 * example_i.transverse_module


def test_teeth_touch_on_the_line_of_action_of_every_mesh_in_the_world(system, monkeypatch):
    """Every mesh of every bundled model, in its (possibly mirrored, rotated) frame: the teeth of both gears pass
    through the contact point of the entering pair at t = 0, X = L_XA + s_0 -- also where an idler's second mesh
    has its phase s_0 fixed by the idler's teeth. Outlines with 200 points per flank: the distance is then below
    2e-5 module (the chord error; 12 points give 2.6e-3 on the 20-tooth pinions)."""
    import gearmj.mj.meshes

    monkeypatch.setattr(gearmj.mj.meshes, "FLANK_POINTS", 200)
    system, path = system
    train = load_train(path)
    bodies = {g.name: (g, shaft) for shaft in system.shafts for station in shaft.stations for g in station.gears}
    for mesh in train.meshes.values():
        geom = spur_geometry(mesh.pair)
        centre_p = np.array(train.shaft_of(mesh.pinion).position)
        # T1 is r_bp from the pinion centre along the mesh y axis; the entering pair is L_XA + s_0 along the LOA
        point = centre_p + mesh.frame @ np.array([geom.L_XA + mesh.roll_offset, geom.pinion.base_radius])
        for name in (mesh.pinion, mesh.gear):
            gear, shaft = bodies[name]
            outline = transverse_outline(gear.circles, gear.reference_pressure_angle, gear.tooth_angle)
            assert distance_to_outline(outline + shaft.position, point) < 2e-5 * mesh.pair.transverse_module, name
