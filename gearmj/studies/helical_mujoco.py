"""``gearmj run --engine mujoco`` of a train that is one helical planetary set (docs/planetary.md, "Helical sets").

The set at its operating point (:func:`gearmj.planetary.helical_run.helical_setup`) starts from ``initial``: the
lumped periodic steady state (``"shooting"``, whose Floquet multiplier is reported), the static deflection of the
time-averaged system (``"static"``) or the undeformed set at its nominal speeds (``"rest"``). MuJoCo then runs
:func:`gearmj.mj.helical_run.run_helical_mujoco` and the result has the lumped run's outputs, harmonics and warnings
(:func:`gearmj.planetary.helical_run.helical_result`), from the last two periods.
"""

from __future__ import annotations

import numpy as np

from gearmj.analysis.result import RunResult
from gearmj.errors import ModelError
from gearmj.lumped.shooting import periodic_steady_state
from gearmj.planetary.helical_run import helical_result, helical_setup

INITIAL_STATES = ("shooting", "static", "rest")


def run_helical_on_mujoco(train, options) -> RunResult:
    """The MuJoCo run of the helical set of ``train`` with the run ``options`` (module doc)."""
    from gearmj.mj.helical_run import run_helical_mujoco

    run = helical_setup(train, "mujoco", options)
    if options.initial not in INITIAL_STATES:
        raise ModelError(f"initial = {options.initial!r} is not one of {', '.join(INITIAL_STATES)}.")
    system, multiplier = run.ltv.system, None
    if options.initial == "shooting":
        steady = periodic_steady_state(system, run.steps)
        q0, rate0, multiplier = steady.trajectory.q[0], steady.trajectory.q_rate[0], steady.max_multiplier
    elif options.initial == "static":
        _, _, stiffness = system.averaged()
        q0, rate0 = np.linalg.solve(stiffness, system.force.mean(axis=0)), np.zeros(system.size)
    else:
        q0 = rate0 = np.zeros(system.size)
    cycles = options.cycles or train.solver.cycles
    record = run_helical_mujoco(run.ltv, q0, rate0, run.steps, cycles, options.tolerance)
    notes = [] if record.steady else [
        f"MuJoCo run: no steady state within {record.cycles_run} mesh cycles (the sun mesh's compression changes "
        f"more than {options.tolerance:g} of its swing); the spectra may contain transient residue."]
    extra = {"initial": options.initial, "cycles_run": record.cycles_run, "compiled_callback": False,
             "highest_natural_frequency_hz": run.f_max}
    return helical_result(run, "mujoco", record.time, record.q, record.rate, record.periods,
                          options.harmonics or train.solver.harmonics, multiplier, extra, notes)
