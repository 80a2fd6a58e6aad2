"""Mesh damping laws (He 2.8, damping.mesh_law) against the exact SDOF steady state of He 2.19.

With rectangular stiffness (equal load sharing) and mu = 0 every coefficient of He 2.19,
m_e d'' + c(t) d' + k(t) d = T_p / r_bp, is piecewise constant over the mesh cycle (two pairs on
[0, t_B), one on [t_B, t_c)), for all three laws. The periodic steady state then follows exactly from
matrix exponentials over the two segments, y(t + tau) = e^{A tau} y + A^-1 (e^{A tau} - I) b, and the
fixed point y0 = (I - Phi)^-1 p -- a solution that shares nothing with gearmj's integrators, Hill
matrices or tables. Inputs: He Example I (Table 2.1), 2000 lb-in, 1000 rpm, zeta_m = 5 %, and a single-pair
stiffness of 2.5e6 lbf/in (about ISO 6336's c' b of this pair).
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import expm

from gearmj.analysis.spectra import mesh_order_amplitudes
from gearmj.geometry.helical import helical_geometry
from gearmj.hbm import BalanceOptions, output_harmonics
from gearmj.lumped import assemble
from gearmj.lumped.run import run_lumped
from gearmj.mesh.helical import helical_mesh_tables
from gearmj.geometry.spur import spur_geometry
from gearmj.mesh import effective_mass, mesh_cycle, mesh_damping
from gearmj.model import load_model

from conftest import model_path

IN, LBF = 0.0254, 4.4482216152605
LBF_IN = LBF * IN
SINGLE_PAIR = 2.5e6 * LBF / IN
ZETA = 0.05


def example_i_inputs(rpm: float = 1000.0):
    """He Table 2.1 in SI: m_e, contact ratio by the textbook closed form, W = T_p / r_bp, mesh period at ``rpm``."""
    P, alpha = 8 / IN, math.radians(25.0)
    r_bp, r_bg = 25 / P / 2 * math.cos(alpha), 31 / P / 2 * math.cos(alpha)
    r_ap, r_ag, a = 3.372 * IN / 2, 4.117 * IN / 2, 3.5 * IN
    j_p, j_g = 8.48e-3 * LBF_IN, 2.00e-2 * LBF_IN   # lbf s^2 in
    m_e = j_p * j_g / (j_p * r_bg**2 + j_g * r_bp**2)
    base_pitch = 2 * math.pi * r_bp / 25
    alpha_w = math.acos((r_bp + r_bg) / a)
    path = math.sqrt(r_ap**2 - r_bp**2) + math.sqrt(r_ag**2 - r_bg**2) - a * math.sin(alpha_w)
    omega_p = rpm * 2 * math.pi / 60
    return m_e, path / base_pitch, 2000 * LBF_IN / r_bp, base_pitch / (omega_p * r_bp)


def exact_dte(law: str, samples: int, rpm: float = 1000.0) -> np.ndarray:
    """He 2.19 steady-state DTE at t_j = j t_c / samples by matrix exponentials (module docstring)."""
    m_e, sigma, load, period = example_i_inputs(rpm)
    k_mean = SINGLE_PAIR * sigma                      # (sigma - 1) of the cycle in double contact
    omega_m = math.sqrt(k_mean / m_e)
    damping = {"proportional": lambda n: 2 * ZETA * n * SINGLE_PAIR / omega_m,
               "constant": lambda n: 2 * ZETA * math.sqrt(k_mean * m_e),
               "per-pair": lambda n: 2 * ZETA * n * math.sqrt(SINGLE_PAIR * m_e)}[law]

    def flow(pairs: int, tau: float) -> np.ndarray:
        """3x3 augmented exponential of [[A, b], [0, 0]] tau for n pairs in contact."""
        block = np.zeros((3, 3))
        block[0, 1] = 1.0
        block[1] = [-pairs * SINGLE_PAIR / m_e, -damping(pairs) / m_e, load / m_e]
        return expm(block * tau)

    t_b = (sigma - 1) * period
    y = np.append(np.linalg.solve(np.eye(2) - (flow(1, period - t_b) @ flow(2, t_b))[:2, :2],
                                  (flow(1, period - t_b) @ flow(2, t_b))[:2, 2]), 1.0)
    step = period / samples
    steps = {n: flow(n, step) for n in (1, 2)}
    dte = np.empty(samples)
    for j in range(samples):
        dte[j] = y[0]
        t0, t1 = j * step, (j + 1) * step
        if t1 <= t_b:
            y = steps[2] @ y
        elif t0 >= t_b:
            y = steps[1] @ y
        else:                                   # the step that crosses the end of double contact
            y = flow(1, t1 - t_b) @ flow(2, t_b - t0) @ y
    return dte


def rectangular_model(law: str, positions: int = 2048):
    return load_model(model_path("nasa_art_spur"), [
        "friction.mu=0", "stiffness.method=rectangular", f"stiffness.single_pair=\"{2.5e6} lbf/in\"",
        f"stiffness.positions={positions}", f"damping.mesh_ratio={ZETA}", f"damping.mesh_law=\"{law}\"",
        "solver.dof=1"])


def resonance_rpm() -> float:
    """Pinion speed whose mesh frequency equals the averaged natural frequency sqrt(k_m / m_e) / 2 pi."""
    m_e, sigma, _, _ = example_i_inputs()
    return math.sqrt(SINGLE_PAIR * sigma / m_e) / (2 * math.pi) / 25 * 60


@pytest.mark.parametrize("law, rpm", [("constant", 1000.0), ("constant", None), ("proportional", None),
                                      ("per-pair", None)])
def test_lumped_sdof_gives_he_2_19_exact_steady_state(law, rpm):
    """Lumped SDOF shooting (RK4, 2048 steps) against the exact solution at 1000 rpm (He's Example I point) and
    at the primary resonance f_m = f_n, where the laws differ by up to 14 %: mean and mesh orders 1-5 within
    0.1 % of the first order (the residue is the linear ramp of the tables over one of 4096 cells at each
    jump of the rectangular stiffness: 0.07 % measured, 0.14 % with 2048 cells)."""
    rpm = resonance_rpm() if rpm is None else rpm
    exact = exact_dte(law, 2048, rpm)
    model = rectangular_model(law, 4096)
    model = dataclasses.replace(model, operating=dataclasses.replace(model.operating, speed=rpm * math.pi / 30))
    result = run_lumped(model, dof=1, steps_per_cycle=2048, harmonics=5)
    reference = mesh_order_amplitudes(exact, 1, 5)
    assert np.abs(result.harmonics["dte_m"] - reference).max() < 1e-3 * reference[0]
    assert abs(result.outputs["dte_m"].mean() - exact.mean()) < 1e-3 * reference[0]


def test_hbm_gives_he_2_19_exact_steady_state():
    """Hill's method with 40 mesh orders on the same SDOF system (constant law, 1000 rpm): orders 1-3 within
    0.2 % of the first order (measured 0.09 %)."""
    reference = mesh_order_amplitudes(exact_dte("constant", 2048), 1, 3)
    system = assemble(rectangular_model("constant", 1024), dof=1)
    hbm = output_harmonics(system, 3, options=BalanceOptions(terms=40))["dte_m"]
    assert np.abs(hbm - reference).max() < 2e-3 * reference[0]


def test_the_laws_differ_as_their_damping_does():
    """Exact solution at the primary resonance: the resonant amplitude goes as 1 / c, so per-pair over constant
    is close to the ratio of their cycle-mean damping, sqrt(k_m) / mean(sum sqrt(k_i)) = 0.835 (measured 0.859);
    proportional and constant share that mean and differ by 1.2 % there."""
    rpm = resonance_rpm()
    first = {law: mesh_order_amplitudes(exact_dte(law, 1024, rpm), 1, 1)[0]
             for law in ("proportional", "constant", "per-pair")}
    _, sigma, _, _ = example_i_inputs()
    damping_ratio = math.sqrt(sigma) / (2 * (sigma - 1) + (2 - sigma))
    assert first["per-pair"] / first["constant"] == pytest.approx(damping_ratio, rel=0.05)
    assert first["proportional"] / first["constant"] == pytest.approx(1.0, abs=0.02)


def test_cycle_mean_damping_of_the_laws(example_i):
    """Proportional and constant have the same cycle mean of sum c_i = 2 zeta sqrt(k_m m_e); per-pair exceeds it
    by the cycle mean of sum_i sqrt(k_i) / sqrt(k_m) (both computed here from the stiffness rows)."""
    k = mesh_cycle(example_i).stiffness
    m_e = 0.5
    means = {law: mesh_damping(k, 0.02, m_e, law).sum(axis=0).mean() for law in ("proportional", "constant", "per-pair")}
    k_m = k.sum(axis=0).mean()
    assert means["proportional"] == pytest.approx(2 * 0.02 * math.sqrt(k_m * m_e), rel=1e-12)
    assert means["constant"] == pytest.approx(means["proportional"], rel=1e-12)
    assert means["per-pair"] / means["constant"] == pytest.approx(np.sqrt(k).sum(axis=0).mean() / math.sqrt(k_m),
                                                                  rel=1e-12)


def test_default_law_is_unchanged(example_i):
    """Consistency: the default tables are c_i = 2 zeta k_i / omega_m bit for bit (the law before mesh_law)."""
    cycle = mesh_cycle(example_i)
    k = cycle.stiffness
    omega_m = math.sqrt(float(k.sum(axis=0).mean()) / effective_mass(example_i, spur_geometry(example_i)))
    assert np.array_equal(cycle.damping, 2.0 * example_i.damping.mesh_ratio * k / omega_m)


@pytest.mark.slow
def test_helical_tables_follow_the_law(helical_art):
    """Helical tables, mu = 0: with the constant law the gear's torsional mesh damping is one value over the
    cycle, 2 zeta sqrt(k_m m_e) r_bg^2 (C = (c / k(t)) K(t) and K_tz,tz = k(t) r_bg^2); proportional has the
    same cycle mean, per-pair a larger one."""
    model = dataclasses.replace(helical_art, friction=dataclasses.replace(helical_art.friction, mu=0.0))
    tables = {law: helical_mesh_tables(dataclasses.replace(model, damping=dataclasses.replace(model.damping, mesh_law=law)))
              for law in ("proportional", "constant", "per-pair")}
    constant = tables["constant"]
    r_bg = helical_geometry(model).transverse.gear.base_radius
    expected = 2 * model.damping.mesh_ratio * math.sqrt(constant.mean_stiffness * constant.effective_mass) * r_bg**2
    np.testing.assert_allclose(constant.damping[:, 11, 11], expected, rtol=1e-9)
    assert tables["proportional"].damping[:, 11, 11].mean() == pytest.approx(expected, rel=1e-5)
    assert tables["per-pair"].damping[:, 11, 11].mean() > 1.2 * expected


def test_mujoco_reads_the_law_from_the_same_tables(example_i):
    """Consistency check (plumbing, not physics): per-pair law on Example I, MuJoCo and lumped 6-DOF agree to 1e-8."""
    from conftest import mujoco_run

    model = dataclasses.replace(example_i, damping=dataclasses.replace(example_i.damping, mesh_law="per-pair"))
    mj = mujoco_run(model, steps_per_cycle=256, cycles=6, tolerance=1e-6)
    lumped = run_lumped(model, 6, "shooting", steps_per_cycle=256)
    a, b = np.asarray(mj.harmonics["dte_m"][:5]), np.asarray(lumped.harmonics["dte_m"][:5])
    assert np.all(np.abs(a - b) <= 1e-8 * b)
    proportional = run_lumped(example_i, 6, "shooting", steps_per_cycle=256).harmonics["dte_m"][:5]
    assert np.abs(b / proportional - 1).max() > 1e-3   # off resonance the laws differ by 0.04-0.4 % only
