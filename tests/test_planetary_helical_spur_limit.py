"""The helical law at a vanishing helix angle against the spur models of the same data: forced response.

At beta -> 0 the contact-line law (:func:`gearmj.planetary.helical_system.mesh_tables`, He 6.2's constant stiffness
density) makes a rectangular mesh stiffness: the total contact length is the face width times the number of pairs in
contact, so the single-pair level is exactly half the double-pair one. The spur models' PEM + LTCA tables are not
rectangular (single-pair level 0.57 of the double-pair level at the sun mesh, 0.58 at the ring's), so the DTE
harmonics of the two differ by 14-34 % although the means and the Floquet multipliers agree (docs/planetary.md,
"Helical set at beta -> 0 against the planar set: forced response"). What does hold, and is pinned here:

* independent (closed form): the helical set's total mesh stiffness at beta = 0.01 deg is the rectangular law
  k_s n(t), two levels k_s and 2 k_s, the double-contact share of the cycle eps_alpha - 1 (Vaishya & Singh's
  equal load sharing, He Fig. 2.2b);
* limit between two models (a second method): with the spur models given that same rectangular law
  (``stiffness.method = "rectangular"``, the single-pair stiffness k_s of the helical sun mesh), the helical set
  (six DOF per member, Eritenel & Parker) and the planar set (Lin & Parker) give the same DTE harmonics of both
  meshes, and the 12-DOF helical pair the same as the 6-DOF spur pair, to the O(1/P) error of sampling the
  stiffness steps on P table positions (measured at P = 1024: 2.1e-3 of the largest harmonic, 1.7e-3 for the pair).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from gearmj.mesh.helical import line_quadrature, stiffness_density
from gearmj.model.loader import load_train
from gearmj.planetary.helical_set import helical_parameters, sun_mesh_stiffness
from gearmj.planetary.phasing import mesh_lags
from gearmj.studies.run import RunOptions, run

from conftest import MODELS

VANISHING = 'planetary.stage.helix_angle="0.01 deg"'
#: table positions and steps per mesh cycle of the limit runs: the stiffness steps are sampled to O(1/P)
FINE = ("stiffness.positions=1024", "solver.steps_per_cycle=1024")
ORDERS = 6


def contact_ratio(geom) -> float:
    """Transverse contact ratio eps_alpha = (L_XD - L_XA) / p_b of a spur or internal mesh geometry."""
    return (geom.L_XD - geom.L_XA) / geom.base_pitch


def total_stiffness(mesh_geom, mean_stiffness: float, lag: float, samples: int) -> np.ndarray:
    """Total transverse stiffness (N/m) of the contact-line law at the samples of one mesh cycle: the density times
    the contact length, cos^2 beta_b (the module doc of gearmj.mesh.helical)."""
    pitch = mesh_geom.transverse.base_pitch
    roll = np.mod((np.arange(samples) / samples - lag) * pitch + 0.5 * mesh_geom.axial_pitch_offset, pitch)
    weight = np.moveaxis(line_quadrature(mesh_geom, roll).weight, 1, 0).reshape(samples, -1).sum(1)
    return stiffness_density(mesh_geom, mean_stiffness) * weight * np.cos(mesh_geom.base_helix_angle) ** 2


def test_contact_lines_at_vanishing_helix_are_the_rectangular_law():
    """Independent (closed form): two levels k_s and 2 k_s, k_s = k_mean / eps_alpha, 2 k_s on eps_alpha - 1 of the
    cycle, for the sun and the ring mesh of the bundled set at beta = 0.01 deg."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        helical = helical_parameters(load_train(MODELS / "planetary_helical.toml", [VANISHING]).planetary["stage"].pset)
    sun_lags, ring_lags = mesh_lags(helical.geometry)
    planar = helical.params.planar
    samples = 1000
    for mesh_geom, mean, lag in ((helical.sun_mesh, planar.sun_mesh_stiffness, sun_lags[1]),
                                 (helical.ring_mesh, planar.ring_mesh_stiffness, ring_lags[1])):
        eps = contact_ratio(mesh_geom.transverse)
        single = mean / eps
        k = total_stiffness(mesh_geom, mean, lag, samples)
        steps = np.abs(k / single - np.rint(k / single))
        # away from the two steps (a ramp of b tan(beta_b) = 5 um of the 5.9 mm pitch) every sample is a level
        assert np.sort(steps)[-4] < 1e-9
        assert set(np.rint(k / single).astype(int)) == {1, 2}
        assert np.mean(np.rint(k / single) == 2) == pytest.approx(eps - 1, abs=2.5 / samples)
        assert k.mean() == pytest.approx(mean, rel=2e-3)


def dte_harmonics(path, overrides, keys) -> dict[str, np.ndarray]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = run(load_train(path, list(overrides)), "lumped", RunOptions())
    return {key: np.asarray(result.harmonics[key][f"{key}_dte_m"][:ORDERS] if key else result.harmonics["dte_m"][
        :ORDERS]) for key in keys}


@pytest.mark.slow
@pytest.mark.parametrize("mu", [0.0, 0.04])
def test_helical_set_with_the_rectangular_law_is_the_planar_set(mu):
    """Second method (limit, beta = 0.01 deg): equal rectangular stiffness tables give equal DTE harmonics of the
    six-DOF helical set and the planar set, orders 1-6 of both meshes of planet 1 (measured 2.1e-3 of the largest
    at mu = 0.04, 2.1e-3 at mu = 0; with PEM + LTCA in the planar set they differ by 14-34 %)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stage = load_train(MODELS / "planetary_helical.toml", [VANISHING]).planetary["stage"]
    single = sun_mesh_stiffness(stage.pset) / contact_ratio(stage.geometry.sun_mesh)
    common = (*FINE, 'stiffness.method="rectangular"', f"stiffness.single_pair={single!r}", f"friction.mu={mu}")
    keys = ("stage_sun_planet1", "stage_ring_planet1")
    planar = dte_harmonics(MODELS / "planetary_set.toml", common, keys)
    helical = dte_harmonics(MODELS / "planetary_helical.toml", (VANISHING, *common), keys)
    for key in keys:
        assert np.max(np.abs(planar[key] - helical[key])) < 4e-3 * np.max(np.abs(helical[key])), key


@pytest.mark.slow
def test_helical_pair_with_the_rectangular_law_is_the_spur_pair():
    """Second method (limit, the NASA-ART spur pair at beta = 0.01 deg, dof 12 against dof 6, mu = 0.04): the same
    limit for the 12-DOF pair law (measured 1.7e-3 of the largest harmonic; with PEM the pair differs by 5-26 %,
    so the set's difference is the helical law's, not the set's)."""
    common = (*FINE, 'stiffness.method="rectangular"', "stiffness.single_pair=3e8")
    spur = dte_harmonics(MODELS / "nasa_art_spur.toml", common, ("",))[""]
    helical = dte_harmonics(MODELS / "nasa_art_spur.toml", ('pair.helix_angle="0.01 deg"', "solver.dof=12", *common),
                            ("",))[""]
    assert np.max(np.abs(spur - helical)) < 4e-3 * np.max(np.abs(helical))
