"""``gearmj run`` of a train that is one helical planetary set: the six-DOF lumped model, shot to its steady state.

A helical set (``helix_angle`` > 0) is not (yet) a part of the train system of :mod:`gearmj.system`: its members have
six coordinates (:mod:`gearmj.planetary.helical_lumped`) where the train's have three. A train file that holds one
helical set and gearless shafts (the sun, the carrier or the ring each on its own shaft, as ``planetary_set``) runs
here instead: the set at its operating point in the train (:class:`gearmj.model.planetary.PlanetaryPart`, the
drive's speed and the train's static torques) becomes :func:`gearmj.planetary.helical_system.helical_planetary_system`
over one carrier-frame mesh period, whose periodic steady state :func:`gearmj.lumped.shooting.periodic_steady_state`
finds with ``solver.steps_per_cycle`` RK4 steps. The shaft hinges are the members themselves (rigid joints), so the
set's own Lin & Parker coordinates are the train's.

Outputs, prefixed ``<set>_``: the system's (:mod:`gearmj.planetary.helical_system`: coordinates, bearing forces and
tilting moments, pin axial forces and couples, mesh compressions) and each mesh's total normal load
``<set>_sun_planet<n>_normal_n`` / ``<set>_ring_planet<n>_normal_n``; harmonics at the carrier-frame mesh orders.
Everything else is refused with one sentence: MuJoCo, other stages or several sets, time integration, a motor drive,
and (by :func:`gearmj.system.planetary.compile_set`) every analysis that compiles the train system (``gearmj
campbell`` has its own path: :mod:`gearmj.planetary.helical_campbell`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from gearmj.analysis.result import RunResult
from gearmj.analysis.spectra import mesh_harmonics
from gearmj.errors import ModelError
from gearmj.lumped.shooting import periodic_steady_state
from gearmj.planetary.helical_system import helical_planetary_system


def helical_part(train):
    """The train's helical set (a :class:`gearmj.model.planetary.PlanetaryPart`), or None when it has none; a helical
    set among other stages is refused."""
    helical = [part for part in train.planetary.values() if part.pset.helix is not None]
    if not helical:
        return None
    if len(train.planetary) > 1 or train.meshes:
        raise ModelError(f"planetary.{helical[0].name}: a helical set runs only as a train of its own (gearless shafts "
                         "on its members); other stages and sets with it are not supported yet.")
    for member, given in helical[0].members.items():
        if given.shaft is not None and np.isfinite(given.joint_stiffness):
            raise ModelError(f"planetary.{helical[0].name}.{member}.torsional_stiffness: a helical set's members turn "
                             "rigidly with their gearless shafts; leave the joint stiffness out.")
    return helical[0]


def check_options(part, engine: str, options) -> None:
    """The run options a helical set takes: the lumped engine, shooting, the torque drive (one sentence each)."""
    prefix = f"planetary.{part.name}"
    if engine != "lumped":
        raise ModelError(f"{prefix}: a helical set runs on the lumped engine only (the MuJoCo builder has no six-DOF "
                         "planetary bodies yet); use --engine lumped.")
    if options.method not in (None, "shooting") or options.dof not in (None, 6):
        raise ModelError(f"{prefix}: a helical set is shot to its periodic steady state by its six-DOF model; leave "
                         "out --method (shooting only) and --dof.")
    if options.drive != "torque":
        raise ModelError(f"{prefix}: --drive {options.drive}: a helical set runs on the torque drive only.")


def highest_frequency(system) -> float:
    """The highest natural frequency (Hz) of the frozen-time undamped systems at every sample."""
    inverse = np.linalg.inv(system.mass)
    largest = max(np.abs(np.linalg.eigvals(inverse @ k)).max() for k in system.stiffness)
    return float(np.sqrt(largest) / (2 * np.pi))


def averaged_frequencies(system) -> np.ndarray:
    """Natural frequencies (Hz) of the time-averaged, undamped system without the frame's gyroscopic terms."""
    values = scipy.linalg.eigvals(system.stiffness.mean(axis=0), system.mass).real
    return np.sort(np.sqrt(np.clip(values, 0.0, None))) / (2 * np.pi)


def run_helical_set(train, engine: str, options) -> RunResult:
    """The steady-state run of the helical set of ``train`` (module doc)."""
    from gearmj.system.outputs import assumption_warnings
    from gearmj.system.timestep import check_rk4_stability

    part = helical_part(train)
    check_options(part, engine, options)
    solver = train.solver
    ltv = helical_planetary_system(part.pset)
    system = ltv.system
    steps = options.steps_per_cycle or solver.steps_per_cycle
    h = system.period / steps
    f_max = highest_frequency(system)
    check_rk4_stability(h, f_max)
    steady = periodic_steady_state(system, steps)
    trajectory = steady.trajectory
    time, q, rate = trajectory.time[:-1], trajectory.q[:-1], trajectory.q_rate[:-1]
    prefix = f"{part.name}_"
    outputs = {prefix + name: system.output(name, q, rate) for name in system.outputs}
    outputs |= {f"{prefix}{name}_normal_n": values for name, values in ltv.mesh_loads(time, q).items()}
    orders = options.harmonics or solver.harmonics
    spectra = mesh_harmonics(time, outputs, [(f"{prefix}sun_planet1", system.period, 1)], 1, orders, steps)
    multiplier = steady.max_multiplier
    warnings = assumption_warnings(outputs, multiplier, h, f_max)
    extra = {"method": "shooting", "steps_per_cycle": steps, "integrator": "rk4",
             "model": "six-DOF helical planetary set (Eritenel & Parker 2009; docs/planetary.md)",
             "natural_frequencies_hz": averaged_frequencies(system).tolist()}
    return RunResult("lumped", 6, time, outputs, 1.0 / system.period, spectra, multiplier, warnings, extra)
