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
``<set>_sun_planet<n>_normal_n`` / ``<set>_ring_planet<n>_normal_n``; harmonics at the carrier-frame mesh orders
(:func:`helical_result`). MuJoCo and ``gearmj compare`` take the set through the train system at dof 12
(:mod:`gearmj.system.helical_planetary`: six-DOF bodies, the compiled callback), as ``gearmj run --dof 12`` does on
the lumped engine. Everything else is refused with one sentence: other stages or several sets below dof 12, time
integration, a motor drive, and (by :func:`gearmj.system.planetary.compile_set`) a scene (``gearmj campbell`` and
``gearmj sweep`` have their own paths: :mod:`gearmj.planetary.helical_campbell`, :mod:`gearmj.planetary.helical_sweep`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from gearmj.analysis.result import RunResult
from gearmj.analysis.spectra import mesh_harmonics
from gearmj.errors import ModelError
from gearmj.lumped.shooting import periodic_steady_state
from gearmj.planetary.helical_set import HelicalSet
from gearmj.planetary.helical_system import HelicalPlanetaryLTV, helical_planetary_system
from gearmj.system.outputs import assumption_warnings
from gearmj.system.timestep import check_rk4_stability


def helical_part(train):
    """The train's helical set (a :class:`gearmj.model.planetary.PlanetaryPart`) for this module's own six-DOF run, or
    None when it has none or the train asks for ``solver.dof = 12`` (the train system then takes it,
    :mod:`gearmj.system.helical_planetary`); a helical set among other stages below dof 12 is refused."""
    helical = [part for part in train.planetary.values() if part.pset.helix is not None]
    if not helical or train.solver.dof == 12:
        return None
    if len(train.planetary) > 1 or train.meshes:
        raise ModelError(f"planetary.{helical[0].name}: a helical set with other stages or sets runs in the train "
                         f"system at solver.dof = 12 (here {train.solver.dof}); set solver.dof = 12.")
    for member, given in helical[0].members.items():
        if given.shaft is not None and np.isfinite(given.joint_stiffness):
            raise ModelError(f"planetary.{helical[0].name}.{member}.torsional_stiffness: a helical set's members turn "
                             "rigidly with their gearless shafts; leave the joint stiffness out.")
    return helical[0]


def check_options(part, engine: str, options) -> None:
    """The run options a helical set takes on the lumped engine: shooting, the torque drive and six DOF (one sentence
    each)."""
    prefix = f"planetary.{part.name}"
    if engine == "lumped" and options.method not in (None, "shooting"):
        raise ModelError(f"{prefix}: a helical set is shot to its periodic steady state by its six-DOF model; leave "
                         "out --method (shooting only).")
    if options.dof not in (None, 6):
        raise ModelError(f"{prefix}: --dof {options.dof}: a helical set has six degrees of freedom per member; leave "
                         "out --dof (its own model) or give --dof 12 (the train system, lumped engine).")
    if options.drive != "torque":
        raise ModelError(f"{prefix}: --drive {options.drive}: a helical set runs on the torque drive only.")


@dataclass(frozen=True)
class HelicalRun:
    """A helical set's system at its operating point in the train and the RK4 step of a run of it."""

    part: object                 # gearmj.model.planetary.PlanetaryPart
    ltv: HelicalPlanetaryLTV
    steps: int                   # RK4 steps per carrier-frame mesh period
    f_max: float                 # highest frozen-time natural frequency, Hz

    @property
    def h(self) -> float:
        return self.ltv.system.period / self.steps


def helical_setup(train, engine: str, options, helical: HelicalSet | None = None) -> HelicalRun:
    """The checked set of ``train``, its LTV system and the RK4 step (``solver.steps_per_cycle`` per period);
    ``helical`` the set's parameters when already built (a sweep shares them over speed)."""
    part = helical_part(train)
    check_options(part, engine, options)
    ltv = helical_planetary_system(part.pset, helical=helical)
    run = HelicalRun(part, ltv, options.steps_per_cycle or train.solver.steps_per_cycle, highest_frequency(ltv.system))
    check_rk4_stability(run.h, run.f_max)
    return run


def helical_result(run: HelicalRun, engine: str, time: np.ndarray, q: np.ndarray, rate: np.ndarray, periods: int,
                   orders: int, multiplier: float | None, extra: dict) -> RunResult:
    """The run result from ``periods`` whole periods of reduced coordinates (q, q') at ``time``: every output, the
    mesh-order harmonics and the assumption warnings."""
    system, prefix = run.ltv.system, f"{run.part.name}_"
    outputs = {prefix + name: system.output(name, q, rate) for name in system.outputs}
    outputs |= {f"{prefix}{name}_normal_n": values for name, values in run.ltv.mesh_loads(time, q).items()}
    spectra = mesh_harmonics(time, outputs, [(f"{prefix}sun_planet1", system.period, 1)], periods, orders,
                             run.steps)
    warnings = assumption_warnings(outputs, multiplier, run.h, run.f_max)
    extra = {"steps_per_cycle": run.steps, "integrator": "rk4",
             "model": "six-DOF helical planetary set (Eritenel & Parker 2009; docs/planetary.md)",
             "natural_frequencies_hz": averaged_frequencies(system).tolist()} | extra
    return RunResult(engine, 6, time, outputs, 1.0 / system.period, spectra, multiplier, warnings, extra)


def highest_frequency(system) -> float:
    """The highest natural frequency (Hz) of the frozen-time undamped systems at every sample."""
    inverse = np.linalg.inv(system.mass)
    largest = max(np.abs(np.linalg.eigvals(inverse @ k)).max() for k in system.stiffness)
    return float(np.sqrt(largest) / (2 * np.pi))


def averaged_frequencies(system) -> np.ndarray:
    """Natural frequencies (Hz) of the time-averaged, undamped system without the frame's gyroscopic terms."""
    values = scipy.linalg.eigvals(system.stiffness.mean(axis=0), system.mass).real
    return np.sort(np.sqrt(np.clip(values, 0.0, None))) / (2 * np.pi)


def run_helical_set(train, engine: str, options, helical: HelicalSet | None = None) -> RunResult:
    """The steady-state run of the helical set of ``train`` on the lumped engine (module doc); ``helical`` as for
    :func:`helical_setup`."""
    if engine != "lumped":
        raise ModelError(f"engine = {engine!r}: this is the lumped run of a helical set (MuJoCo takes it through "
                         "the train system: gearmj.studies.run.run).")
    run = helical_setup(train, engine, options, helical)
    steady = periodic_steady_state(run.ltv.system, run.steps)
    trajectory = steady.trajectory
    return helical_result(run, "lumped", trajectory.time[:-1], trajectory.q[:-1], trajectory.q_rate[:-1], 1,
                          options.harmonics or train.solver.harmonics, steady.max_multiplier, {"method": "shooting"})
