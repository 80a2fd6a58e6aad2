"""Event-located contact changes in the MuJoCo engine (gearmj.mj.events).

Independent: a gear pair whose mesh is exactly a one-sided Kelvin-Voigt stop -- the torsional model (He 2.19) of
Example II-A with per-pair stiffness ramps that keep the combined stiffness constant, proportional mesh damping and
no friction, so m_e delta'' + N = T_p / r_bp with N = k delta + c delta' while delta > 0 and N > 0 -- released
with the teeth apart: MuJoCo against the exact piecewise solution (closed form in each mode, crossings of
min(k x, k x + c x') by Brent's method). The located run converges at fourth order; the stateless callback, which
smears each contact change over its step, at first order; the lumped engine's contact system of the same pair
reproduces the same solution at fourth order too. The II-B consistency check of the two engines is in
test_contact_engines.
"""

from __future__ import annotations


import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import model_path
from gearmj.geometry.spur import spur_geometry
from gearmj.model import load_model
from gearmj.model.train import train_from_pair
from gearmj.system import StartState, compile_system

STIFFNESS, POSITIONS = 2.0e8, 64  # N/m combined, table positions per mesh cycle


def exact_stop(mass, k, c, force, x0, v0, times, scan_points=20000):
    """Exact x(t) of m x'' + N = F with N = k x + c x' while x > 0 and k x + c x' > 0, else N = 0.

    In contact: x = F/k + A e^(r1 t) + B e^(r2 t) (roots of m r^2 + c r + k); apart: the parabola of F/m. Mode
    changes where h = min(k x, k x + c x') changes sign, bracketed on a scan and solved by Brent's method.
    Returns x at ``times`` and the event times."""
    def solution(contact, x0, v0):
        if not contact:
            return lambda tau: (x0 + v0 * tau + 0.5 * force / mass * tau ** 2, v0 + force / mass * tau)
        roots = np.roots([mass, c, k]).astype(complex)
        coef = np.linalg.solve(np.array([[1, 1], roots]), np.array([x0 - force / k, v0], dtype=complex))

        def state(tau):
            terms = coef[:, None] * np.exp(np.outer(roots, np.atleast_1d(tau)))
            shape = np.shape(tau)
            return force / k + terms.sum(0).real.reshape(shape), (roots[:, None] * terms).sum(0).real.reshape(shape)
        return state

    def h(x, v):
        return np.minimum(k * x, k * x + c * v)

    t, x, v = 0.0, x0, v0
    contact = bool(h(x, v) > 0)
    out, events, i = np.empty(len(times)), [], 0
    scan = np.linspace(0.0, times[-1] - times[0], scan_points + 1)
    while i < len(times):
        state = solution(contact, x, v)
        other = np.flatnonzero((h(*state(scan)) > 0) != contact)
        other = other[other > 0]
        hit = brentq(lambda s: h(*state(s)), scan[other[0] - 1], scan[other[0]], xtol=1e-16,
                     rtol=1e-15) if other.size else None
        end = t + hit if hit is not None else np.inf
        while i < len(times) and times[i] <= end:
            out[i] = float(state(times[i] - t)[0])
            i += 1
        if hit is None:
            break
        x, v = (float(value) for value in state(hit))
        t, contact = end, not contact
        events.append(t)
    return out, events


@pytest.fixture(scope="module")
def stop_system(tmp_path_factory):
    """He Example II-A, SDOF, frictionless, unilateral law; pair 0 ramps k -> 0 over the double-contact zone while
    pair 1 ramps 0 -> k, so the combined stiffness is k at every position (and between the table nodes)."""
    geom = spur_geometry(load_model(model_path("nasa_spur_perfect")))
    roll = np.arange(POSITIONS) * geom.base_pitch / POSITIONS
    double = (geom.contact_ratio - 1.0) * geom.base_pitch
    leaving = np.where(roll < double, STIFFNESS * (1.0 - roll / double), 0.0)
    path = tmp_path_factory.mktemp("stop") / "ramps.csv"
    path.write_text("roll_m,pair_0_n_per_m,pair_1_n_per_m\n" + "".join(
        f"{float(s)!r},{float(a)!r},{float(STIFFNESS - a)!r}\n" for s, a in zip(roll, leaving)))
    model = load_model(model_path("nasa_spur_perfect"), [
        "stiffness.method=table", f"stiffness.table={path}", f"stiffness.positions={POSITIONS}",
        "friction.model=coulomb", "friction.mu=0", "mesh.contact=unilateral", "damping.mesh_ratio=0.05"])
    return compile_system(train_from_pair(model), 1)


def stop_parameters(system) -> tuple[float, float, float, float]:
    """(m_e, c, F, gap) of the stop: m_e = 1 / (r_bp^2 / J_p + r_bg^2 / J_g) (He 2.19), c = c_i / k_i * k, F = T_p / r_bp,
    and the start 3 static deflections apart."""
    mesh = system.meshes[0]
    tables = mesh.cycle.tables
    assert np.allclose(tables[0].sum(axis=0), STIFFNESS, rtol=1e-14) and not np.any(tables[2]) and not np.any(tables[5])
    j_p, j_g = system.mass
    mass = 1.0 / (mesh.pinion_radius ** 2 / j_p + mesh.gear_radius ** 2 / j_g)
    force = float(system.lumped_loads[0]) / mesh.pinion_radius
    return mass, float(tables[1].max() / tables[0].max()) * STIFFNESS, force, 3.0 * force / STIFFNESS


def test_mujoco_reproduces_the_exact_kelvin_voigt_stop_at_fourth_order(stop_system):
    """Independent: released 3 static deflections apart, the teeth impact, rebound and re-impact (7 contact changes
    in 6 mesh cycles); the located MuJoCo run converges to the exact solution at fourth order (measured ratios 13.1
    and 14.6 per halving of the step; 15.3 at 1024 steps), the stateless callback at first order (1.2, 1.5)."""
    from gearmj.mj.runner import Simulation

    system = stop_system
    mesh = system.meshes[0]
    r_bp = mesh.pinion_radius
    mass, damping, force, gap = stop_parameters(system)
    errors = {}
    for steps in (128, 256, 512):
        for locate in (True, False):
            sim = Simulation(system, steps)
            if not locate:
                sim.events = None                                 # the stateless callback alone
            sim.set_state(StartState(np.array([-gap / r_bp, 0.0]), np.zeros(2)))
            time, qpos, qvel = sim.advance(6 * steps)
            delta = sim.coordinates(time, qpos, qvel)[0] @ mesh.dte_row(2)
            exact, events = exact_stop(mass, STIFFNESS, damping, force, -gap, 0.0, time)
            errors[steps, locate] = float(np.abs(delta - exact).max()) / gap
            sim.handle.detach()
    assert len(events) == 7
    located = [errors[steps, True] for steps in (128, 256, 512)]
    smeared = [errors[steps, False] for steps in (128, 256, 512)]
    assert located[2] < 1e-6
    assert located[0] / located[1] > 11 and located[1] / located[2] > 12     # fourth order: 2^4
    assert smeared[2] > 1000 * located[2] and max(smeared[0] / smeared[1], smeared[1] / smeared[2]) < 2.5


def test_lumped_contact_system_reproduces_the_same_exact_stop(stop_system):
    """Independent: the lumped engine's event-located contact system of the same gear pair against the same exact
    solution, fourth order (measured 4.0e-5, 3.0e-6, 2.1e-7 of the gap: the same as MuJoCo's, both engines taking
    the same RK4 steps with the same law)."""
    from gearmj.nonlinear.gear import system_contact_model
    from gearmj.nonlinear.integrate import integrate

    gear = system_contact_model(stop_system)
    mesh = stop_system.meshes[0]
    mass, damping, force, gap = stop_parameters(stop_system)
    start = np.linalg.lstsq(gear.expansion, np.array([-gap / mesh.pinion_radius, 0.0]), rcond=None)[0]
    errors = []
    for steps in (128, 256, 512):
        run = integrate(gear.system, np.concatenate([start, np.zeros_like(start)]), 6, steps)
        exact, _ = exact_stop(mass, STIFFNESS, damping, force, -gap, 0.0, run.time)
        errors.append(float(np.abs(gear.system.output("dte_m", run.q, run.q_rate) - exact).max()) / gap)
    assert errors[2] < 1e-6 and errors[0] / errors[1] > 11 and errors[1] / errors[2] > 12
