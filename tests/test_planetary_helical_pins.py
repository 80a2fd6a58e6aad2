"""Pin position errors in a helical planetary set: the load-sharing theory of the planar set (Lin & Parker's
tangential pin error; the floating-member result) holds for the transverse plane of the helical set, through the
train system at dof 12 (:mod:`gearmj.system.helical_planetary`: the errors are the rest stretch of the pins' radial
and tangential springs, as in the planar set)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from gearmj.model.loader import load_train
from gearmj.system import compile_system, static_state

from conftest import MODELS
from test_planetary_helical_system import STAR_ALONE, variant

HELICAL = MODELS / "planetary_helical.toml"


def mesh_loads(path, planets: int, tangential_error: float = 0.0) -> np.ndarray:
    """The mean total normal load (N) of every sun-planet mesh at the static state, frictionless, with a tangential
    pin error (m) on planet 1."""
    errors = ", ".join(f'"{tangential_error if n == 0 else 0.0} m"' for n in range(planets))
    train = load_train(path, ["friction.mu=0.0", f"planetary.stage.planets={planets}",
                              f"planetary.stage.planet.tangential_pin_errors=[{errors}]"])
    system = compile_system(train, 12)
    q = static_state(system).q
    rows = system.planetary[0].normal_rows
    return np.array([rows[f"stage_sun_planet{n}"][0].mean(axis=0) @ q for n in range(1, planets + 1)])


def held_centres(tmp_path) -> object:
    """The bundled set with the sun's, ring's and carrier's translations rigid (bearings omitted) and their axial and
    tilting supports at the top of their plausible ranges (1e13 N/m, 1e12 N m/rad)."""
    text = re.sub(r'bearing_stiffness = "1e8 N/m"\n', "", HELICAL.read_text())
    text = re.sub(r'(\[planetary\.stage\.(sun|ring|carrier)\][^\[]*?)axial_stiffness = "[^"]*"',
                  r'\1axial_stiffness = "1e13 N/m"', text)
    text = re.sub(r'(\[planetary\.stage\.(sun|ring|carrier)\][^\[]*?)tilt_stiffness = "[^"]*"',
                  r'\1tilt_stiffness = "1e12 N*m/rad"', text)
    path = tmp_path / "held_centres.toml"
    path.write_text(text)
    return path


@pytest.mark.slow
@pytest.mark.parametrize("planets", [3, 4])
def test_a_pin_error_shifts_the_load_as_the_planar_theory_says(tmp_path, planets):
    """Central members held in translation and tilt: the planets interact only through the three rotations, so a
    5 um tangential pin error on planet 1 unloads it by D and loads every other planet by D / (N - 1), the torque
    unchanged (the planar set's theory, tests/test_planetary_lumped.py). Measured off by 6.0e-6 (N = 3) and 4.3e-6
    (N = 4, the opposite planet) from the supports' finite 1e13 N/m and 1e12 N m/rad; the sum 1e-7; asserted 1e-4 and
    1e-6. The error is large: D = 5 % (N = 3) and 7 % (N = 4) of a planet's share."""
    path = held_centres(tmp_path)
    even, shifted = mesh_loads(path, planets), mesh_loads(path, planets, 5e-6)
    np.testing.assert_allclose(even, even.mean(), rtol=1e-9)
    change = shifted - even
    assert change[0] < -0.04 * even[0]
    np.testing.assert_allclose(change[1:], -change[0] / (planets - 1), rtol=1e-4)
    assert shifted.sum() == pytest.approx(even.sum(), rel=1e-6)


@pytest.mark.slow
def test_a_floating_sun_equalises_three_helical_planets_only(tmp_path):
    """A sun without a radial bearing balances its mesh forces' transverse components, N cos(beta_b) along each
    planet's transverse line of action (every contact-line slice pushes along the same transverse direction): at
    120 deg only equal loads balance, whatever a planet's pin error (20 um here); at 90 deg (four planets) they do not.
    The carrier is held (a star set: the turning frame's centripetal term on the sun's static offset would put the
    three planets 4e-5 apart). Measured spread 5.5e-14 (N = 3) and 0.198 (N = 4); asserted 1e-9."""
    floating = (('bearing_stiffness = "1e8 N/m"\naxial_stiffness = "1e8 N/m"      # the thrust bearing',
                 'bearing_stiffness = "0 N/m"\naxial_stiffness = "1e8 N/m"'),)
    path = variant(tmp_path, HELICAL, *STAR_ALONE, *floating, name="floating.toml")
    for planets, equal in ((3, True), (4, False)):
        loads = mesh_loads(path, planets, 20e-6)
        assert (np.ptp(loads) / loads.mean() < 1e-9) == equal, (planets, np.ptp(loads) / loads.mean())


@pytest.mark.slow
def test_both_engines_carry_the_pin_error():
    """The bundled set with a 5 um tangential pin error on planet 1, frictionless: the mean normal load of every
    sun-planet mesh of the MuJoCo run (the pin's joint spring reference is the error) equals the lumped run's
    (consistency of the engines: within 1e-5, MuJoCo's exact frame; asserted 1e-4), and planet 1 carries 3 % less
    than the opposite planet 3 (1825 against 1882 N), which carries 3 % less than planets 2 and 4 (1947 N, alike by
    symmetry)."""
    from gearmj.studies.run import RunOptions, run

    train = load_train(HELICAL, ['planetary.stage.planet.tangential_pin_errors=["5 um", "0 um", "0 um", "0 um"]',
                                 "friction.mu=0.0"])
    means = {}
    for engine in ("lumped", "mujoco"):
        outputs = run(train, engine, RunOptions()).outputs
        means[engine] = np.array([outputs[f"stage_sun_planet{n}_normal_n"].mean() for n in range(1, 5)])
    np.testing.assert_allclose(means["mujoco"], means["lumped"], rtol=1e-4)
    lumped = means["lumped"]
    assert lumped[0] < 0.98 * lumped[2] < 0.98 * lumped[1] and lumped[1] == pytest.approx(lumped[3], rel=1e-5)
