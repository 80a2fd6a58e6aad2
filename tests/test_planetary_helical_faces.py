"""The face check of a helical planetary set's meshes (:mod:`gearmj.system.helical_set_faces`): the load per unit
contact-line length of the linear law, its integral, its uniform limit, and the warning of the bundled set, whose
soft planet pins (1e4 N m/rad) let the helical couple tilt the planets until part of every face would pull."""

from __future__ import annotations

import numpy as np
import pytest

from gearmj.mesh.helical import line_quadrature
from gearmj.model.loader import load_train
from gearmj.planetary.helical_lumped import affine_rows
from gearmj.system import compile_system, static_state
from gearmj.system.helical_set_faces import line_roll, set_line_loads

from conftest import MODELS

HELICAL = MODELS / "planetary_helical.toml"
STIFF_PINS = ['planetary.stage.planet.tilt_stiffness="1e12 N*m/rad"']


def static_set(settings: list[str]):
    """The bundled set, frictionless, at its static state: (system, q, the table sample times of one mesh cycle)."""
    system = compile_system(load_train(HELICAL, settings + ["friction.mu=0.0"]), 12)
    mesh = system.meshes[0]
    samples = system.planetary[0].normal_rows[mesh.name][0].shape[0]
    return system, static_state(system).q, np.arange(samples) / samples * mesh.base_pitch / mesh.roll_speed


def per_sample(system, q, times) -> dict[str, np.ndarray]:
    """{mesh: the smallest line load at each time} at the static state."""
    rows = [set_line_loads(system, times[i:i + 1], q[None], np.zeros((1, system.size))) for i in range(len(times))]
    return {name: np.array([row[name] for row in rows]) for name in rows[0]}


@pytest.mark.slow
def test_line_loads_integrate_to_the_normal_load_and_are_lowest_at_the_line_ends():
    """Consistency with the set's validated normal loads (tests/test_planetary_helical_system.py): the line load of
    the face check, integrated over the contact lines by a 200-point midpoint rule per part at every table sample, is
    the mesh's total normal load to 1e-12 (measured 9e-15); the fine points' smallest value lies above the line ends'
    and within 0.5 % of it (a straight line's load is linear: measured -8.890e4 against -8.920e4 N/m)."""
    system, q, times = static_set([])
    record = system.planetary[0]
    local = record.expand(system.size) @ q
    ends = per_sample(system, q, times)
    for name in ("stage_sun_planet1", "stage_ring_planet1"):
        law = record.line_laws[name]
        samples = len(times)
        geometry, roll = line_roll(record, law, np.arange(samples) / samples, record.part.pset.operating.direction)
        nodes = (np.arange(200) + 0.5) / 200
        quad = line_quadrature(geometry, roll, nodes, np.full(200, 1 / 200))
        x, z, weight = (np.moveaxis(a, 1, 0).reshape(samples, -1) for a in (quad.x, quad.z, quad.weight))
        ell = x if law.central == "sun" else -(x + geometry.transverse.L_T)
        rows = affine_rows(record.helical.params, law.planet, law.central)
        line = law.density * (rows.h0 @ local + ell * (rows.hl @ local) - record.helical.params.hand * z * (
            rows.hz @ local))
        normal = record.normal_rows[name][0] @ q
        np.testing.assert_allclose((weight * line).sum(axis=1), normal, rtol=1e-12)
        fine = np.where(weight > 0, line, np.inf).min()
        assert ends[name].min() <= fine <= ends[name].min() * (1 - 5e-3)


@pytest.mark.slow
def test_a_planet_that_cannot_tilt_carries_a_uniform_line_load():
    """Pins rigid in tilt (1e12 N m/rad): the planets take their helical couple on the pins, and every contact line
    carries the uniform load N(t) / L(t), N the mesh's normal load and L the contact lines' total length (He 6.9's
    lengths, an independent geometric quantity): measured within 1.1e-7 at every table sample; no face pulls."""
    system, q, times = static_set(STIFF_PINS)
    record = system.planetary[0]
    lowest = per_sample(system, q, times)
    for name in ("stage_sun_planet1", "stage_ring_planet3"):
        law = record.line_laws[name]
        samples = len(times)
        geometry, roll = line_roll(record, law, np.arange(samples) / samples, record.part.pset.operating.direction)
        uniform = (record.normal_rows[name][0] @ q) / geometry.contact_lines(roll).length.sum(axis=0)
        np.testing.assert_allclose(lowest[name], uniform, rtol=1e-6)
        assert lowest[name].min() > 0


@pytest.mark.slow
def test_the_bundled_set_says_its_faces_would_pull():
    """The bundled set's pins (1e4 N m/rad) let each planet tilt under the couple of its two opposite axial mesh
    forces (3.4 mrad), so the load along each face falls linearly to below zero at one end: the run warns, once for
    the eight meshes, at -9.6e4 N/m (statically -8.9e4; a uniform line load would be +3.5e4 to +4.0e4). The same set
    with pins of 1e6 N m/rad runs without it (statically at least +3.1e4 N/m)."""
    from gearmj.studies.run import RunOptions, run

    soft = run(load_train(HELICAL), "lumped", RunOptions())
    assert len(soft.warnings) == 1 and "face separation: a slice of 8 meshes'" in soft.warnings[0]
    assert float(soft.warnings[0].split("line load of ")[1].split(" N/m")[0]) < 0
    stiff = run(load_train(HELICAL, ['planetary.stage.planet.tilt_stiffness="1e6 N*m/rad"']), "lumped", RunOptions())
    assert not stiff.warnings


@pytest.mark.slow
def test_info_gives_the_static_face_load(capsys):
    """``gearmj info`` of a helical set reports the line loads at the static deflection over one mesh cycle: the
    bundled set's soft pins give -8.8e4 to 1.7e5 N/m, a face load factor (largest / mean) 4.5 > 2 and the sentence
    that part of the faces would pull; pins rigid in tilt give 1.07 (the cycle's variation of N / L only) and no such
    sentence. The mean line load is the torque's, whatever the pins do: equal in both to 1e-4 (measured 4e-5)."""
    import json

    from gearmj.cli import main

    faces = []
    for settings in ([], STIFF_PINS):
        assert main(["info", str(HELICAL), "--json", *(a for s in settings for a in ("--set", s))]) == 0
        faces.append(json.loads(capsys.readouterr().out)["planetary"][0]["helix"]["static_face"])
    soft, stiff = faces
    assert soft["min_line_load_n_per_m"] < 0 < stiff["min_line_load_n_per_m"]
    assert soft["face_load_factor"] > 2 > 1.1 > stiff["face_load_factor"]
    assert soft["mean_line_load_n_per_m"] == pytest.approx(stiff["mean_line_load_n_per_m"], rel=1e-4)
    assert main(["info", str(HELICAL)]) == 0
    assert "part of the faces would pull" in capsys.readouterr().out
