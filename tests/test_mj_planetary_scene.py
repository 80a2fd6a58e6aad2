"""Scenes of planetary sets, planar and helical: the sun's, the planets' and the ring's teeth, as MuJoCo places them
at t = 0, mesh without interference in every transverse section over the face.

Independent check: the solids are cut at face positions z (trimesh) and each planet's section is tested against the
sun's and the ring's by point-in-section (even-odd) and distance: no tooth enters another's metal by more than a
small fraction of a module, and each pair touches (zero-backlash centre distance) -- the hands must be opposite for
the external sun-planet mesh and equal for the internal ring-planet mesh, and each planet's teeth must follow its
phase lag (Parker & Lin), else the twist of z tan(beta) (5.5 mm at the face ends here) or the lag shows as
penetration. The controls, the sun's and the ring's hands flipped or the planets without their lags, enter by about a
module.
"""

from __future__ import annotations

import io
import json

import mujoco
import numpy as np
import pytest
import trimesh

import gearmj.mj.planetary
from gearmj.mj.builder import build_mjcf
from gearmj.model.loader import load_train
from gearmj.model.planetary import at_helical_dof
from gearmj.system import compile_system

from conftest import model_path

#: measured: penetration 0 (planar 2.7e-4 module, the chords of the 12-point flanks), largest gap 6.7e-3 module;
#: the controls (flipped hands, no lags) enter by 0.96-1.10 module
PENETRATION, GAP = 0.01, 0.02  # module


def world_meshes(system) -> dict[str, trimesh.Trimesh]:
    """Every visual mesh of the system's MJCF in the world at qpos0 (MuJoCo's kinematics), by its body name."""
    xml, assets = build_mjcf(system, 1e-6)
    model = mujoco.MjModel.from_xml_string(xml, assets)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    meshes = {}
    for name, blob in assets.items():
        body = model.body(name[:-len(".stl")]).id
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = data.xmat[body].reshape(3, 3), data.xpos[body]
        meshes[name[:-len(".stl")]] = trimesh.load(io.BytesIO(blob), file_type="stl").apply_transform(pose)
    return meshes


def section(mesh: trimesh.Trimesh, z: float) -> np.ndarray:
    """(S, 2, 2) segments of the solid's section by the plane at height z, m."""
    return trimesh.intersections.mesh_plane(mesh, [0.0, 0.0, 1.0], [0.0, 0.0, z])[:, :, :2]


def inside(segments: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Which ``points`` (P, 2) lie inside the section bounded by ``segments`` (even-odd rule on a ray along +x)."""
    (x1, y1), (x2, y2) = segments[:, 0].T, segments[:, 1].T
    px, py = points[:, :1], points[:, 1:]
    crossing = (y1 > py) != (y2 > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = x1 + (py - y1) * (x2 - x1) / (y2 - y1)
    return (crossing & (x > px)).sum(axis=1) % 2 == 1


def distance(segments: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance of each of ``points`` (P, 2) to the nearest of ``segments``, m."""
    a, d = segments[:, 0], segments[:, 1] - segments[:, 0]
    t = np.clip(np.einsum("pij,ij->pi", points[:, None] - a, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
    return np.hypot(*(a + t[..., None] * d - points[:, None]).transpose(2, 0, 1)).min(axis=1)


def penetration_and_gap(planet: np.ndarray, other: np.ndarray, centre: np.ndarray, reach: float):
    """(deepest entry of either section into the other, closest approach) near the mesh at ``centre``, m."""
    def near(segments, radius):
        return segments[np.hypot(*(segments[:, 0] - centre).T) < radius]

    a, b = near(planet, reach)[:, 0], near(other, reach)[:, 0]
    in_other, in_planet = inside(other, a), inside(planet, b)
    close_planet, close_other = near(planet, 2 * reach), near(other, 2 * reach)
    deepest = max(distance(close_other, a[in_other]).max(initial=0.0),
                  distance(close_planet, b[in_planet]).max(initial=0.0))
    return deepest, distance(close_other, a).min()


def worst_mesh(system) -> dict[str, float]:
    """Largest penetration and gap (module) over every planet's sun and ring mesh and five sections over the face."""
    meshes = world_meshes(system)
    part = system.planetary[0].part
    geom, module = part.geometry, part.pset.module
    centre = np.array(part.position)
    worst = {"sun_penetration": 0.0, "sun_gap": 0.0, "ring_penetration": 0.0, "ring_gap": 0.0}
    width = min(part.pset.sun.face_width, part.pset.planet.face_width, part.pset.ring.face_width)
    for z in part.axial + np.linspace(-0.45, 0.45, 5) * width:
        sun, ring = section(meshes[f"{part.name}_sun"], z), section(meshes[f"{part.name}_ring"], z)
        for n, psi in enumerate(geom.planet_angles):
            planet = section(meshes[f"{part.name}_planet{n + 1}"], z)
            beta = part.world_angle(psi)
            axis = np.array([np.cos(beta), np.sin(beta)])
            for name, other, radius in (("sun", sun, geom.sun_mesh.pinion.reference_radius),
                                        ("ring", ring, geom.ring_mesh.gear.reference_radius)):
                deepest, gap = penetration_and_gap(planet, other, centre + radius * axis, 3 * module)
                worst[f"{name}_penetration"] = max(worst[f"{name}_penetration"], deepest / module)
                worst[f"{name}_gap"] = max(worst[f"{name}_gap"], gap / module)
    return worst


def scene_system(path):
    """The scene's system (as ``gearmj scene`` compiles it) of the model file at ``path``."""
    return compile_system(at_helical_dof(load_train(path), None), laws=False)


@pytest.fixture(scope="module")
def three_planets(tmp_path_factory):
    """planetary_helical with three planets: lags 0, 1/3, 2/3 (z_s = 28; four planets have all lags 0)."""
    path = tmp_path_factory.mktemp("sets") / "three_planets.toml"
    path.write_text(model_path("planetary_helical").read_text().replace("planets = 4\n", "planets = 3\n"))
    return path


@pytest.mark.slow
@pytest.mark.parametrize("name", ["planetary_set", "planetary_helical", "three_planets"])
def test_teeth_of_every_planet_mesh_with_the_sun_and_the_ring_over_the_face(name, three_planets):
    system = scene_system(three_planets if name == "three_planets" else model_path(name))
    if name == "three_planets":
        assert len(system.planetary[0].part.geometry.planet_angles) == 3
    worst = worst_mesh(system)
    assert worst["sun_penetration"] < PENETRATION and worst["ring_penetration"] < PENETRATION, worst
    assert worst["sun_gap"] < GAP and worst["ring_gap"] < GAP, worst


@pytest.mark.slow
def test_flipped_hands_of_the_sun_and_the_ring_interfere(monkeypatch):
    """The control: the sun with the planets' hand and the ring with the other -- the teeth cross at the face ends."""
    helix = gearmj.mj.planetary.SetBuilder._helix
    monkeypatch.setattr(gearmj.mj.planetary.SetBuilder, "_helix",
                        lambda self, member: helix(self, member) * (1.0 if member == "planet" else -1.0))
    worst = worst_mesh(scene_system(model_path("planetary_helical")))
    assert worst["sun_penetration"] > 0.5 and worst["ring_penetration"] > 0.5, worst


@pytest.mark.slow
def test_planets_without_their_lags_interfere(monkeypatch, three_planets):
    """The control: every planet phased as planet 1 (sun lags 0) -- planets 2 and 3 cross the sun's and ring's teeth."""
    lags = gearmj.mj.planetary.mesh_lags
    monkeypatch.setattr(gearmj.mj.planetary, "mesh_lags", lambda geom: (0.0 * lags(geom)[0], lags(geom)[1]))
    worst = worst_mesh(scene_system(three_planets))
    assert worst["sun_penetration"] > 0.5 and worst["ring_penetration"] > 0.5, worst


@pytest.mark.slow
def test_cli_scene_and_picture_of_the_helical_set(tmp_path, capsys):
    """``gearmj scene planetary_helical -o --png``: the set's file has solver.dof 6, the scene takes dof 12; the MJCF
    loads with plain MuJoCo (sun, ring, carrier plate, four planets) and the picture shows the gears inside its frame."""
    from matplotlib.image import imread

    from gearmj.cli import main

    png = tmp_path / "set.png"
    assert main(["scene", "planetary_helical", "-o", str(tmp_path / "set.xml"), "--png", str(png), "--size",
                 "240x160", "--renderer", "software", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert len(payload["assets"]) == 7 and payload["renderer"] == "software (matplotlib)"
    model = mujoco.MjModel.from_xml_path(payload["scene"])
    joints = {model.joint(i).name for i in range(model.njnt)}
    assert model.nmesh == 7 and {f"stage_{member}_{axis}" for member in ("sun", "ring", "carrier")
                                 for axis in ("x", "y", "z", "tx", "ty")} <= joints
    assert {f"stage_planet{n}_{axis}" for n in range(1, 5) for axis in ("radial", "tangential", "z", "tr", "tt",
                                                                          "rot")} <= joints
    rgb = imread(png)[..., :3]
    gears = rgb.max(axis=-1) - rgb.min(axis=-1) > 0.08
    rows, columns = np.nonzero(gears)
    assert rows.min() > 0 and columns.min() > 0 and rows.max() < 159 and columns.max() < 239
    assert 0.2 < gears.mean() < 0.8
