"""Lumped runs of a system whose meshes have a contact law (``mesh.contact`` = unilateral | backlash).

A pair or a train of spur meshes with a common period (dof 1 or 6, constant-torque drive) runs on its
event-located contact system (:func:`gearmj.nonlinear.gear.system_contact_model`): ``shooting`` finds the periodic
attractor over the common period by nonsmooth shooting from the static deflection (Floquet multipliers with the
saltation matrices; a period-doubled orbit over two periods), ``time`` integrates ``cycles`` cycles of the first
mesh and analyses the last half; the contact statistics count the located events. Any other system (no common
period, a speed-holding motor, the 12-DOF helical law) is integrated in time by the compiled kernel with the law
evaluated at every RK4 stage -- contact changes smeared over a step (MuJoCo locates them, :mod:`gearmj.mj.events`) --
and says so.
"""

from __future__ import annotations

import numpy as np

from gearmj.analysis.result import RunResult
from gearmj.analysis.spectra import mesh_harmonics
from gearmj.lumped.orbit import transient
from gearmj.nonlinear.gear import contact_model_available, system_contact_model
from gearmj.nonlinear.integrate import contact_statistics, integrate, steps_per_period
from gearmj.nonlinear.shooting import APERIODIC, UNSTABLE, attractor, orbit_run
from gearmj.nonlinear.system import static_state as contact_static_state
from gearmj.system import StartState, TrainSystem, assumption_warnings, evaluate, static_state
from gearmj.system.contact import contact_block, contact_messages, record_contact


def has_contact_law(system: TrainSystem) -> bool:
    """True when a mesh of ``system`` has a contact law other than the linear one."""
    return any(mesh.nonlinear for mesh in system.meshes)


def contact_orbit(system: TrainSystem, steps: int):
    """(contact model, periodic attractor, steps per common period) of a system with a contact law and an
    event-located contact system, ``steps`` RK4 steps per cycle of its first mesh (module docstring)."""
    model = system_contact_model(system)
    steps = steps_per_period(model.system, steps * system.period.cycles[0])
    with np.errstate(all="ignore"):  # a growing response overflows: reported by unbounded_warning
        return model, attractor(model.system, contact_static_state(model.system), steps), steps


def contact_start(system: TrainSystem, steps: int) -> tuple[StartState | None, float | None]:
    """The start of a MuJoCo run with a contact law: the lumped periodic attractor at t = 0 and its largest
    |Floquet multiplier| (a pair), or (None, None) when there is no event-located contact system."""
    if contact_model_available(system):
        return None, None
    model, orbit, _ = contact_orbit(system, steps)
    if not orbit.converged or not np.all(np.isfinite(orbit.state)):
        return None, None
    e = model.expansion
    n = model.system.size
    return StartState(e @ orbit.state[:n], e @ orbit.state[n:]), orbit.max_multiplier


def run_with_contact(system: TrainSystem, method: str, steps: int, cycles: int, orders: int, h: float, f_max: float,
                     extra: dict, progress: bool = False) -> RunResult:
    """The lumped :class:`RunResult` of ``system`` with its contact laws (module docstring)."""
    reason = contact_model_available(system)
    if reason:
        return _smeared_run(system, reason, steps, cycles, orders, h, f_max, extra, progress)
    first = system.period.cycles[0]
    warnings, multiplier = [], None
    if method == "shooting":
        model, orbit, steps = contact_orbit(system, steps)
        contact_system = model.system
        run, periods = orbit_run(contact_system, orbit, steps), orbit.periods
        multiplier = orbit.max_multiplier if orbit.converged else None
        extra = extra | {"orbit": orbit.stability}
        if orbit.stability == APERIODIC:
            warnings.append("contact law: no periodic orbit converged (the motion may be quasi-periodic or chaotic); "
                            "the spectra are those of the last shooting iterate. Try --method time.")
        elif orbit.stability == UNSTABLE:
            warnings.append(f"contact law: the periodic orbit found is unstable (|rho| = {orbit.max_multiplier:.4f}); "
                            "the motion settles elsewhere (try --method time).")
    else:
        model = system_contact_model(system)
        contact_system = model.system
        steps = steps_per_period(contact_system, steps * first)
        total = max(1, cycles // first)
        periods = max(1, total // 2)
        settled = integrate(contact_system, contact_static_state(contact_system), max(1, total - periods), steps)
        run = integrate(contact_system, settled.final_state, periods, steps, modes=settled.final_modes)
    e = model.expansion
    time, q, q_rate = run.time[:-1], run.q[:-1] @ e.T, run.q_rate[:-1] @ e.T
    warnings += unbounded_warning(system, q)
    with np.errstate(all="ignore"):
        outputs = evaluate(system, time, q, q_rate)
        meshes = [(mesh.name, mesh.period, mesh.cycles) for mesh in system.meshes]
        spectra = mesh_harmonics(time, outputs, meshes, periods, orders, steps // first)
    blocks = located_blocks(system, contact_statistics(contact_system, run).to_json())
    warnings += contact_messages(blocks) + assumption_warnings(outputs, multiplier, h, f_max)
    contact = next(iter(blocks.values())) if system.single_pair else blocks
    return RunResult("lumped", system.dof, time, outputs, 1.0 / system.reference.period, spectra, multiplier, warnings,
                     extra | {"method": method, "steps_per_cycle": steps // first,
                              "contact": contact})


def unbounded_warning(system: TrainSystem, q: np.ndarray) -> list[str]:
    """A warning when a mesh's DTE leaves the base pitch (or the record is not finite): the response grows without
    bound, which the contact laws do not limit (the tooth pairs' stiffness steps at the ends of their paths keep
    pumping energy at low damping once both flanks are struck)."""
    with np.errstate(all="ignore"):
        reach = [float(np.abs(q @ mesh.dte_row(system.size)).max()) / mesh.base_pitch for mesh in system.meshes]
    if all(np.isfinite(reach)) and max(reach) <= 1.0:
        return []
    return ["the response grows without bound (the DTE leaves the base pitch): parametric instability with the "
            "contact law, typically both flanks struck at low damping; the spectra are meaningless (raise "
            "damping.mesh_ratio, or check mesh.backlash)."]


def located_blocks(system: TrainSystem, statistics: dict) -> dict:
    """The ``contact`` block of every mesh with a contact law from the statistics of the located events of all
    pairs (pair names ``[<mesh>:]drive<i>`` / ``coast<j>``)."""
    blocks = {}
    for mesh in system.meshes:
        if not mesh.nonlinear:
            continue
        prefix = "" if system.single_pair else f"{mesh.name}:"
        rows = [i for i, name in enumerate(statistics["pairs"]) if name.startswith(prefix)
                and name[len(prefix):].startswith(("drive", "coast"))]
        names = [statistics["pairs"][i][len(prefix):] for i in rows]
        pick = {key: [statistics[key][i] for i in rows] for key in
                ("time_in_contact", "separations", "impacts", "impact_load_n", "min_pair_load_n")}
        drive = [k for k, name in enumerate(names) if name.startswith("drive")]
        lost = any(pick["separations"][k] > 0 or pick["time_in_contact"][k] < 1.0 for k in drive)
        back = int(sum(pick["impacts"][k] for k, name in enumerate(names) if name.startswith("coast")))
        blocks[mesh.name] = contact_block(mesh.contact, names, pick, back, lost, located=True)
    return blocks


def _smeared_run(system: TrainSystem, reason: str, steps: int, cycles: int, orders: int, h: float, f_max: float,
                 extra: dict, progress: bool) -> RunResult:
    """Time integration by the compiled kernel with the stateless contact law (module docstring)."""
    common = system.period
    per_period = steps * common.cycles[0] if common.period is not None else steps
    periods = max(1, cycles // 2 // common.cycles[0]) if common.period is not None else None
    cycles = max(cycles, periods * common.cycles[0]) if periods is not None else cycles
    full = transient(system, static_state(system), cycles * steps, h, progress=progress)
    count = periods * per_period if periods is not None else (cycles - cycles // 2) * steps
    time, q, q_rate = full.time[-count - 1:-1], full.q[-count - 1:-1], full.q_rate[-count - 1:-1]
    outputs = evaluate(system, time, q, q_rate)
    meshes = [(mesh.name, mesh.period, mesh.cycles) for mesh in system.meshes]
    spectra = mesh_harmonics(time, outputs, meshes, periods, orders, steps)
    blocks = record_contact(system, time, q, q_rate)
    warnings = [f"mesh.contact: {reason}; integrated in time with the contact law evaluated at every RK4 stage "
                "(contact changes are not event-located, no Floquet multipliers)."]
    warnings += contact_messages(blocks) + assumption_warnings(outputs, None, h, f_max)
    contact = next(iter(blocks.values())) if system.single_pair and len(blocks) == 1 else blocks
    return RunResult("lumped", system.dof, time, outputs, 1.0 / system.reference.period, spectra, None, warnings,
                     extra | {"method": "time", "steps_per_cycle": steps, "contact": contact})

