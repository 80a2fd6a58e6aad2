"""Physics of the lumped LTV spur model (He 2.11-2.21, 4.18): limits, modes, He's reported trends."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from gearmj import ModelError
from gearmj.geometry.spur import spur_geometry
from gearmj.lumped import assemble
from gearmj.lumped.integrate import integrate, static_state
from gearmj.lumped.modal import averaged_modes
from gearmj.lumped.run import run_lumped
from gearmj.mesh.supports import support_stiffness
from gearmj.mesh import effective_mass, make_cycle, mesh_cycle
from gearmj.model import load_model
from gearmj.stiffness import mesh_stiffness
from conftest import model_path

RECTANGULAR = 'stiffness.method="rectangular"'


def example(name: str, *overrides: str):
    return load_model(model_path(name), list(overrides))


def test_no_friction_no_off_line_of_action_motion():
    """mu = 0: y_p, y_g and the OLOA bearing forces vanish to round-off (He Fig. 2.7a-b, Eqs. 2.15-2.16)."""
    result = run_lumped(example("nasa_art_spur", RECTANGULAR, "friction.mu=0"), 6, "shooting")
    line = np.abs(result.outputs["fpbx_n"]).max()
    for name in ("yp_m", "yg_m"):
        assert np.abs(result.outputs[name]).max() < 1e-14 * np.abs(result.outputs["xp_m"]).max()
    assert np.abs(result.outputs["fpby_n"]).max() < 1e-12 * line
    friction = example("nasa_art_spur", RECTANGULAR, "friction.mu=0.2")
    assert np.abs(run_lumped(friction, 6, "shooting").outputs["fpby_n"]).max() > 0.1 * line


def test_stiff_bearings_give_the_sdof_dte():
    """K_B >> k_m: the 6-DOF DTE tends to the SDOF DTE (He 2.4, 4.5), the gap falling like k_m / K_B."""
    steps = 8192   # the stiffest support mode is near 300 kHz
    sdof = run_lumped(example("nasa_art_spur", RECTANGULAR), 1, "shooting", steps_per_cycle=steps).outputs["dte_m"]
    gaps = []
    for factor in (1e2, 1e3):
        k_b = f"{factor * 20e6} lbf/in"
        sets = [f"{m}.support.bearing_stiffness_{a}={k_b!r}".replace("'", '"') for m in ("pinion", "gear") for a in "xy"]
        six = run_lumped(example("nasa_art_spur", RECTANGULAR, *sets), 6, "shooting", steps_per_cycle=steps)
        six = six.outputs["dte_m"]
        gaps.append(np.abs(six - sdof).max() / np.ptp(sdof))
    assert gaps[1] < 3e-3
    assert 8 < gaps[0] / gaps[1] < 12


def test_constant_stiffness_free_vibration_at_the_analytic_frequency():
    """k_i constant, undamped SDOF: u(t) = u_s + A cos(omega t), omega = sqrt(k / m_e)."""
    model = example("nasa_art_spur", RECTANGULAR, "friction.mu=0")
    geom = spur_geometry(model)
    k = np.zeros((geom.pairs, 64))
    k[0] = 4e8
    zeros = np.zeros_like(k)
    cycle = make_cycle(geom, k, zeros, zeros, zeros, zeros, np.zeros(64), model.operating.torque)
    system = assemble(model, 1, cycle=cycle)
    omega = math.sqrt(4e8 / effective_mass(model, geom))
    u_static = model.operating.torque / geom.pinion.base_radius / 4e8
    amplitude = 1e-6
    trajectory = integrate(system, np.array([u_static + amplitude]), np.zeros(1), cycles=4, steps_per_cycle=2048)
    exact = u_static + amplitude * np.cos(omega * trajectory.time)
    assert np.abs(trajectory.q[:, 0] - exact).max() < 1e-5 * amplitude  # RK4 phase error ~ 4e-6
    # and the frequency independently, from the upward zero crossings of u - u_s
    x = trajectory.q[:, 0] - u_static
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    crossings = trajectory.time[up] - x[up] * (trajectory.time[up + 1] - trajectory.time[up]) / (x[up + 1] - x[up])
    assert 2 * math.pi / np.diff(crossings).mean() == pytest.approx(omega, rel=1e-5)


def test_averaged_modes_match_he_4_18_and_the_oloa_frequency():
    """Unity-ratio pair (Example II-A, mu = 0): LOA modes by the closed form He 4.18, OLOA sqrt(K_By / m)."""
    model = example("nasa_spur_perfect", RECTANGULAR, 'friction.model="coulomb"', "friction.mu=0")
    system = assemble(model, 6)
    modes = averaged_modes(system)
    geom = spur_geometry(model)
    k_m = system.mesh.stiffness.sum(axis=0).mean()
    m_e, mass = effective_mass(model, geom), model.pinion.mass
    assert m_e == pytest.approx(model.pinion.polar_inertia / (2 * geom.pinion.base_radius**2), rel=1e-12)
    k_bx, k_by = support_stiffness(model.pinion, "pinion")
    b = k_m * mass + (2 * k_m + k_bx) * m_e
    root = math.sqrt(b * b - 4 * mass * m_e * k_m * k_bx)
    loa = np.sqrt([(b - root) / (2 * mass * m_e), k_bx / mass, (b + root) / (2 * mass * m_e)]) / (2 * math.pi)
    oloa = math.sqrt(k_by / mass) / (2 * math.pi)
    expected = np.sort(np.concatenate([loa, [oloa, oloa]]))
    assert np.allclose(modes.frequencies_hz, expected, rtol=1e-9)


def test_series_shaft_bearing_and_he_stiffness_ratio():
    """Example II-B: the shaft (1.29e5 lbf/in, He Table 5.1) in series with the bearing (2.8e6 lbf/in) gives
    K_B = 1.233e5 lbf/in. He 4.5 quotes K_B / k_m = 0.37, i.e. k_m = 58 N/um at 550 lb-in, which his own 500 lb-in
    STE optimum and 6716 Hz (Example I) contradict (docs/stiffness.md); gearmj's mesh, validated against the
    independent references of tests/test_stiffness_reference.py, gives 0.295 (consistency check)."""
    model = example("nasa_spur_tip_relief")
    k_b, _ = support_stiffness(model.pinion, "pinion")
    assert k_b == pytest.approx(1 / (1 / 1.29e5 + 1 / 2.8e6) * 4.4482216152605 / 0.0254, rel=1e-9)
    k_m = mesh_stiffness(model, torque=550 * 0.1129848290276167).total_stiffness.mean()
    assert k_b / k_m == pytest.approx(0.295, rel=0.02)


@pytest.fixture(scope="module")
def slow_example_i():
    """Example I at He's quasi-static 2.4 rpm (He Fig. 2.8), 6-DOF, steady state by shooting (each mu run once for
    the module: 2^17 steps per cycle)."""
    @functools.cache
    def run(mu: float):
        model = example("nasa_art_spur", "operating.speed=\"2.4 rpm\"", f"friction.mu={mu}")
        return model, run_lumped(model, 6, "shooting", steps_per_cycle=2**17, harmonics=4)
    return run


@pytest.mark.slow
def test_quasi_static_dte_equals_loaded_ste(slow_example_i):
    """mu = 0 at 2.4 rpm: the DTE equals the stiffness analysis' loaded STE within 1% (He Fig. 2.8)."""
    model, result = slow_example_i(0.0)
    ste = mesh_stiffness(model).ste
    dte = result.outputs["dte_m"][:: 2**17 // ste.size]
    assert np.abs(dte - ste).max() < 0.01 * np.abs(ste).max()


@pytest.mark.slow
def test_friction_shapes_the_quasi_static_dte_like_he_fig_2_8(slow_example_i):
    """mu = 0.1: more load (DTE) before the pitch point, less after it, a larger 2nd harmonic (He 2.5.2)."""
    model, plain = slow_example_i(0.0)
    _, rough = slow_example_i(0.1)
    geom = spur_geometry(model)
    s = np.mod(plain.time * plain.mesh_frequency_hz, 1.0) * geom.base_pitch
    single = s > geom.L_AB + 0.02 * geom.base_pitch
    approach = single & (s < geom.L_AP - 0.02 * geom.base_pitch)
    recess = single & (s > geom.L_AP + 0.02 * geom.base_pitch)
    diff = rough.outputs["dte_m"] - plain.outputs["dte_m"]
    assert (diff[approach] > 0).all() and (diff[recess] < 0).all()
    assert rough.harmonics["dte_m"][1] > 1.03 * plain.harmonics["dte_m"][1]


def test_oloa_bearing_force_grows_in_proportion_to_mu():
    """Consistency check (the model is linear in the friction forces): the OLOA bearing force, driven by
    sum mu_i N_i (He 2.15), about doubles with mu."""
    amplitudes = [run_lumped(example("nasa_art_spur", f"friction.mu={mu}"), 6, "shooting").harmonics["fpby_n"][0]
                  for mu in (0.1, 0.2)]
    assert amplitudes[1] / amplitudes[0] == pytest.approx(2.0, rel=0.1)


def test_friction_raises_the_second_loa_bearing_harmonic_of_example_i():
    """He 2.5.1 (Fig. 2.6): sliding friction enhances F_pBx, especially at the second mesh harmonic (measured
    x28.7 at mu = 0.2: off resonance the mu = 0 mesh force ripple is small, the friction moments are not)."""
    plain, rough = (run_lumped(example("nasa_art_spur", f"friction.mu={mu}"), 6, "shooting").harmonics["fpbx_n"]
                    for mu in (0.0, 0.2))
    assert rough[1] > 10 * plain[1]


def test_bad_dof_and_speed_are_model_errors():
    model = example("nasa_art_spur", RECTANGULAR)
    with pytest.raises(ModelError, match="dof"):
        assemble(model, 3)
    with pytest.raises(ModelError, match="speed"):
        assemble(load_model(model_path("nasa_art_spur"), ["operating.speed=0"]), 6)
