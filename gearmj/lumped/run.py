"""One lumped dynamic run of a pair or a train: periodic steady state (shooting) or transient (time), spectra.

The run integrates the engine-neutral system (:mod:`gearmj.system`) with the compiled RK4 of
:mod:`gearmj.lumped.kernel`. Shooting takes the common period of the meshes (one mesh period for a pair); when
the meshes have no common period of reasonable length the run says so and integrates in time instead. Spectra are
taken per mesh over whole periods (:func:`gearmj.analysis.spectra.mesh_harmonics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmj import budget
from gearmj.analysis.result import RunResult
from gearmj.analysis.spectra import mesh_harmonics, shaft_order_spectra
from gearmj.blas import single_blas_thread
from gearmj.errors import ModelError
from gearmj.lumped.assembly import as_train
from gearmj.lumped.contact import has_contact_law, run_with_contact
from gearmj.lumped.integrate import Trajectory
from gearmj.lumped.modal import averaged_frequencies
from gearmj.lumped.orbit import spectral_radius, steady_state, transient
from gearmj.lumped.system import PeriodicSystem
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.sanity import check_growth, require_finite, resolution_change
from gearmj.system import Reduction, TrainSystem, assumption_warnings, compile_system, evaluate, static_state
from gearmj.system.contact import lowest_line_loads
from gearmj.system.outputs import mesh_summary, pair_load_outputs
from gearmj.system.timestep import check_rk4_stability, highest_natural_frequency, lumped_steps, table_positions

METHODS = ("shooting", "time")


@dataclass(frozen=True)
class Frequencies:
    """The natural frequencies a run reports and checks its step against, Hz: the highest of the frozen-time
    systems and those of the time-averaged system. Systems that differ only in speed (a speed sweep without
    speed-dependent friction: the same M and K(s)) share them, so a sweep computes them once."""

    highest_hz: float
    averaged_hz: np.ndarray


def natural_frequencies(system: TrainSystem) -> Frequencies:
    """:class:`Frequencies` of ``system`` (three eigenvalue problems)."""
    return Frequencies(highest_natural_frequency(system), averaged_frequencies(system))


@single_blas_thread
def run_lumped(model: GearPair | GearTrain, dof: int | None = None, method: str | None = None,
               cycles: int | None = None, steps_per_cycle: int | None = None, harmonics: int | None = None,
               integrator: str = "rk4", system: TrainSystem | None = None, progress: bool = False,
               frequencies: Frequencies | None = None, periodic: PeriodicSystem | None = None,
               basis: Reduction | None = None, order_spectrum: bool = True) -> RunResult:
    """Dynamic response of a pair or a train by the lumped engine; unset arguments come from ``solver``.

    ``method = "shooting"`` gives the exact periodic steady state over the common period; ``"time"`` integrates
    ``cycles`` cycles of the first mesh from the static deflection of the time-averaged system and analyses the
    last half (whole common periods). A ready ``system`` skips the compilation, ready ``frequencies`` (of a system
    that differs from it only in speed) the modal analysis, a ready dense form ``periodic`` of ``system`` its
    sampling and a ready ``basis`` (its :func:`gearmj.system.reduction`) the reduction (shooting); ``progress``
    shows a tqdm bar for the time method. The JSON extras carry the time-averaged natural frequencies (He 2.21,
    4.18) and, with ``order_spectrum``, the shaft-order ``spectrum`` (a sweep keeps only the mesh harmonics and
    leaves it out).
    """
    train = as_train(model)
    solver = train.solver
    method = solver.method if method is None else method
    if method not in METHODS:
        raise ModelError(f"solver.method = {method!r} is not one of {', '.join(METHODS)} for the lumped engine.")
    system = compile_system(train, dof) if system is None else system
    requested = solver.steps_per_cycle if steps_per_cycle is None else steps_per_cycle
    timestep = solver.timestep if steps_per_cycle is None else None
    steps = lumped_steps(system, requested, timestep)
    h = system.reference.period / steps
    frequencies = natural_frequencies(system) if frequencies is None else frequencies
    f_max = frequencies.highest_hz
    if integrator == "rk4":
        check_rk4_stability(h, f_max)
    orders = solver.harmonics if harmonics is None else harmonics
    if has_contact_law(system):
        extra = {"integrator": integrator, "natural_frequencies_hz": averaged_frequencies(system).tolist()}
        cycles = solver.cycles if cycles is None else cycles
        if method == "time":
            budget.require(f"a time integration of {cycles} mesh cycles of {steps} steps",
                           budget.lumped_cost(system.size, steps, cycles), "use fewer solver.cycles or steps per cycle")
        # a contact run that grows without bound returns with its warning (the CLI flags the non-finite values)
        return run_with_contact(system, method, steps, cycles, orders, h, f_max, extra | mesh_summary(system),
                                progress)
    common = system.period
    changed = resolution_change(requested, timestep, steps, system.reference.period,
                                f"a multiple of the {table_positions(system)} stiffness table positions per mesh cycle")
    warnings: list[str] = [changed] if changed else []
    if method == "shooting" and common.period is None:
        warnings.append(f"{common.reason}: no periodic steady state by shooting; integrated in time instead.")
        method = "time"
    per_period = steps * common.cycles[0]
    if method == "shooting":
        if cycles is not None:
            warnings.append(f"cycles = {cycles} is not used: shooting finds the periodic orbit itself (cycles are "
                            "for --method time and MuJoCo).")
        steady = steady_state(system, per_period, integrator, periodic, basis)
        multiplier, trajectory, periods = steady.max_multiplier, _trim(steady.trajectory, per_period), 1
    else:
        cycles = solver.cycles if cycles is None else cycles
        if cycles < 1:
            raise ModelError(f"solver.cycles = {cycles} must be at least 1.")
        multiplier, periods = None, None
        if common.period is not None:
            multiplier = spectral_radius(system, per_period, integrator)
            periods = max(1, cycles // 2 // common.cycles[0])
            cycles = max(cycles, periods * common.cycles[0])
        full = transient(system, static_state(system), cycles * steps, h, integrator, progress)
        if periods is not None:
            trajectory = _trim(full, periods * per_period)
            warnings += _transient_warning(system, full, per_period)
        else:
            trajectory = _trim(full, (cycles - cycles // 2) * steps)
        check_growth(f"the time integration over {cycles} mesh cycles", trajectory.q @ system.reference.dte_row(
            system.size), per_period if periods is not None else steps,
            periods if periods is not None else cycles - cycles // 2, multiplier)
    outputs = evaluate(system, trajectory.time, trajectory.q, trajectory.q_rate)
    require_finite(f"the lumped {method} run", trajectory.time, outputs)
    meshes = [(mesh.name, mesh.period, mesh.cycles) for mesh in system.meshes]
    spectra = mesh_harmonics(trajectory.time, outputs, meshes, periods, orders, steps)
    warnings += assumption_warnings(outputs, multiplier, h, f_max, lowest_line_loads(system, trajectory.time,
                                                                                    trajectory.q, trajectory.q_rate))
    extra = {"method": method, "steps_per_cycle": steps, "integrator": integrator,
             "natural_frequencies_hz": frequencies.averaged_hz.tolist()}
    if periods is not None and order_spectrum:
        extra["spectrum"] = shaft_order_spectra(outputs, periods * common.cycles[0], system.reference.pair.pinion.teeth,
                                                orders)
    return RunResult("lumped", system.dof, trajectory.time, outputs, 1.0 / system.reference.period, spectra,
                     multiplier, warnings, extra | mesh_summary(system))


def _trim(trajectory: Trajectory, count: int) -> Trajectory:
    """The last ``count`` steps of a record, without the repeated end point of a period."""
    sl = slice(-count - 1, -1)
    return Trajectory(trajectory.time[sl], trajectory.q[sl], trajectory.q_rate[sl])


def _transient_warning(system: TrainSystem, trajectory: Trajectory, steps: int, tolerance: float = 1e-3) -> list[str]:
    """Warn when the first mesh's DTE still differs between the last two analysed periods."""
    if trajectory.q.shape[0] < 2 * steps:
        return []
    dte = trajectory.q @ system.reference.dte_row(system.size)
    last, previous = dte[-steps:], dte[-2 * steps:-steps]
    scale = np.abs(last - last.mean()).max() or 1.0
    change = float(np.abs(last - previous).max() / scale)
    if change > tolerance:
        return [f"time integration: the last two mesh periods of the DTE differ by {change:.2e} of its "
                "oscillation; the transient has not died out (increase solver.cycles or use shooting)."]
    return []


def evaluate_outputs(system: PeriodicSystem, trajectory: Trajectory) -> dict[str, np.ndarray]:
    """Named outputs of a dense :class:`PeriodicSystem` along a trajectory, plus the pair loads ``normal_<i>_n`` and
    ``friction_<i>_n`` of its mesh cycle (He 2.9-2.10) when it has one and a ``dte_m`` output."""
    outputs = {name: system.output(name, trajectory.q, trajectory.q_rate) for name in system.outputs}
    if system.mesh is not None and "dte_m" in system.outputs:
        a, _ = system.outputs["dte_m"]
        roll_rate = system.mesh.base_pitch / system.period
        outputs |= pair_load_outputs(system.mesh.tables, system.mesh.base_pitch,
                                     np.mod(trajectory.time * roll_rate, system.mesh.base_pitch),
                                     roll_rate, trajectory.q @ a, trajectory.q_rate @ a)
    return outputs
