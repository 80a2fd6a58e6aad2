"""Steady-state sweeps of a train that is one helical planetary set over the drive speed, the torque or mu.

Each swept value is the lumped run of :func:`gearmj.planetary.helical_run.run_helical_set` (the six-DOF model of
Eritenel & Parker 2009, shot to its periodic steady state with ``solver.steps_per_cycle`` RK4 steps per
carrier-frame mesh period) of the train at that value (:func:`gearmj.lumped.sweep.model_at`: the drive's speed or
torque with the set's member speeds and torques scaled, or every mesh's mu). The result is the
:class:`gearmj.analysis.sweeps.SweepResult` of every other sweep: the complex harmonics of mesh orders 1..n of the
set's outputs (one mesh, the sun-planet mesh 1's carrier-frame period), their steady-state means (``means``: the
thrusts and tilting moments), the largest Floquet multiplier and the warnings per value, so ``--plot``, ``--json``
and ``to_dataframe()`` work unchanged.

Shared over a speed sweep: the set's geometry, static mesh analyses and contact-line parameters
(:class:`gearmj.planetary.helical_set.HelicalSet`). With Coulomb friction and proportional damping nothing of them but
the speeds depends on speed, so the set is built once and its speeds scaled (:func:`set_at_speed`, as the Campbell
diagram does); a torque or mu sweep rebuilds it at every value (its static analyses are those of the value's
load; sharing it over mu is not done). Refused with one sentence: another method than shooting, ``--dof`` other than 6, the study
machinery (workers, ``--out``), ``--cycles`` and ``--direction`` (no contact law).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from gearmj.analysis.sweeps import SweepResult, SweepRows
from gearmj.blas import single_blas_thread
from gearmj.errors import ModelError
from gearmj.planetary.helical_campbell import at_speed
from gearmj.planetary.helical_run import helical_part, run_helical_set
from gearmj.planetary.helical_set import HelicalSet, helical_parameters


def check_sweep_options(name: str, options) -> None:
    """The sweep options a helical set takes (a :class:`gearmj.studies.steady_sweep.SweepOptions`; one sentence)."""
    prefix = f"planetary.{name}: a helical set's sweep"
    if options.method not in ("auto", "shooting"):
        raise ModelError(f"{prefix} shoots its six-DOF model at every value; --method {options.method} is not "
                         "available (use shooting or leave --method out).")
    if options.dof not in (None, 6):
        raise ModelError(f"{prefix} uses its own six-DOF-per-member model; --dof {options.dof}: leave --dof out.")
    if options.as_study or options.resume:
        raise ModelError(f"{prefix} runs in this process; leave out --jobs, --scheduler, --dask, --out and --resume.")
    if options.cycles is not None or options.direction is not None:
        raise ModelError(f"{prefix} is linear and shot to its periodic state; leave out --cycles and --direction.")


def set_at_speed(helical: HelicalSet, factor: float) -> HelicalSet:
    """``helical`` at ``factor`` times its speeds: the frame and spin terms of the parameters and the transverse
    set's operating speed (which gives the mesh period); geometry and stiffness are those of the load."""
    operating = helical.transverse.operating
    transverse = dataclasses.replace(helical.transverse, operating=dataclasses.replace(
        operating, sun_speed=operating.sun_speed * factor))
    return dataclasses.replace(helical, params=at_speed(helical.params, factor), transverse=transverse)


@single_blas_thread
def helical_sweep(train, axis: str, values: np.ndarray, options) -> SweepResult:
    """Mesh-order harmonics of the helical set of ``train`` at each ``values`` (SI) of ``axis`` (module doc)."""
    from tqdm import tqdm

    from gearmj.lumped.sweep import model_at
    from gearmj.studies.run import RunOptions

    part = helical_part(train)
    check_sweep_options(part.name, options)
    run_options = RunOptions(steps_per_cycle=options.steps_per_cycle, harmonics=options.harmonics)
    shared = helical_parameters(part.pset) if axis == "speed" else None
    speed = part.pset.operating.sun_speed
    rows = SweepRows(means={})
    for value in tqdm(values, disable=not options.progress, desc="shooting sweep", unit="pt"):
        swept = model_at(train, axis, value)
        helical = None
        if shared is not None:
            helical = set_at_speed(shared, helical_part(swept).pset.operating.sun_speed / speed)
        rows.add(run_helical_set(swept, "lumped", run_options, helical))
    return rows.result(axis, values, "shooting")
