"""Sweeps of the steady state over speed, torque or mu with the options of the lumped engine family.

:class:`SweepOptions` uses the names of :class:`gearmj.studies.run.RunOptions` for the same things (``dof``,
``harmonics``, ``steps_per_cycle``, ``cycles``, ``progress``); ``method`` adds ``"hbm"`` (harmonic balance) to
shooting and time integration. The model's own range checks run at both ends of the swept range first.

A sweep runs in this process (:func:`gearmj.lumped.sweep.sweep`: complex harmonics, tooth separation per value)
unless it asks for the study machinery (:mod:`gearmj.studies.sweep`): worker processes or a Dask cluster
(``jobs``, ``scheduler``, ``dask``) or a results directory ``out``, where each value's row is written as soon as it
is done (Parquet, :mod:`gearmj.studies.store`) and ``resume`` continues an interrupted sweep. An interrupted sweep
(Ctrl-C) leaves the finished rows in ``out``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gearmj.analysis.sweeps import SweepResult
from gearmj.errors import ModelError
from gearmj.model.planetary import at_helical_dof
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain


@dataclass(frozen=True)
class SweepOptions:
    """Options of a sweep; ``None`` takes the model's ``solver`` value. ``method``: ``"auto"`` (shooting or harmonic
    balance, whichever :func:`gearmj.hbm.choice.choose_sweep_method` predicts cheaper), ``"shooting"`` (exact
    periodic steady state), ``"time"`` (integration + spectra) or ``"hbm"`` (harmonic balance). ``direction``
    (``"up"``, ``"down"``, ``"both"``): follow the branch value after value with the mesh contact law (hysteresis,
    jumps; :mod:`gearmj.lumped.contact_sweep`), also the default (``"both"``) of a model with a contact law."""

    method: str = "auto"
    dof: int | None = None
    harmonics: int | None = None
    steps_per_cycle: int | None = None
    cycles: int | None = None
    progress: bool = False
    jobs: int | None = None
    scheduler: str | None = None
    dask: bool = False
    out: str | Path | None = None
    resume: bool = False
    direction: str | None = None

    @property
    def as_study(self) -> bool:
        """True when the sweep runs on the study machinery (workers, a cluster or a results directory)."""
        return self.jobs is not None or self.scheduler is not None or self.dask or self.out is not None


def swept_values(axis: str, values: Iterable[float | str]) -> np.ndarray:
    """The swept values in SI: numbers as given, strings with their units (``"3000 rpm"``, ``"500 lbf*in"``)."""
    from gearmj.lumped.sweep import AXES
    from gearmj.units import to_si

    if axis not in AXES:
        raise ModelError(f"sweep axis {axis!r} is not one of {', '.join(AXES)}.")
    result = np.array([to_si(v, AXES[axis][2], f"sweep {axis}") for v in values], dtype=float)
    if result.size == 0:
        raise ModelError(f"sweep {axis}: give at least one value.")
    return result


def sweep(model: GearPair | GearTrain, axis: str, values: Iterable[float | str],
          options: SweepOptions = SweepOptions()):
    """Mesh-order harmonics of every output of ``model`` at each swept value of ``axis`` (``"speed"``, ``"torque"``,
    ``"mu"``): a :class:`~gearmj.analysis.sweeps.SweepResult`, or with a contact law or ``options.direction`` a
    :class:`~gearmj.lumped.contact_sweep.ContactSweepResult` (both branches; ``hbm``: a
    :class:`~gearmj.lumped.contact_continuation.ContinuedSweep`)."""
    from gearmj.lumped.sweep import check_value

    values = swept_values(axis, values)
    for value in values[[0, -1]]:
        check_value(model, axis, value)
    if isinstance(model, GearTrain) and model.planetary:  # a helical set: the train system at dof 12, shot
        model, options = helical_sweep(model, options)
    if options.direction is not None or uses_contact_law(model):
        return _contact_sweep(model, axis, values, options)
    options, reason = chosen_method(model, axis, values, options)
    return dataclasses.replace(_sweep(model, axis, values, options), method_reason=reason)


def helical_sweep(train: GearTrain, options: SweepOptions) -> tuple[GearTrain, SweepOptions]:
    """A train with a helical planetary set at dof 12 (:func:`gearmj.model.planetary.at_helical_dof`), swept by
    shooting (``auto``); HBM is refused with one sentence (far costlier than shooting for the set)."""
    helical = at_helical_dof(train, options.dof)
    if helical is train:
        return train, options
    if options.method == "hbm":
        raise ModelError(f"--method hbm: the helical planetary set {next(iter(train.planetary))!r} is swept by "
                         "shooting (its harmonic balance over 6 (N + 3) coordinates and the carrier-frame mesh "
                         "period took 3 min for two speeds against about 0.4 s by shooting); use --method shooting or "
                         "leave --method out.")
    return helical, dataclasses.replace(options, method="shooting" if options.method == "auto" else options.method)


def uses_contact_law(model: GearPair | GearTrain) -> bool:
    """True when a mesh of ``model`` has a contact law other than the linear one (``mesh.contact``)."""
    pairs = [model] if isinstance(model, GearPair) else [mesh.pair for mesh in model.meshes.values()]
    return any(pair.mesh.contact != "linear" for pair in pairs)


def _contact_sweep(model: GearPair | GearTrain, axis: str, values: np.ndarray, options: SweepOptions):
    """Up and/or down sweeps with the contact law (:func:`gearmj.lumped.contact_sweep.contact_sweep`; ``auto`` runs
    nonsmooth shooting), or with ``hbm`` the continued branch over speed
    (:func:`gearmj.lumped.contact_continuation.contact_continuation`)."""
    from gearmj.lumped.contact_sweep import contact_sweep

    if options.as_study or options.resume:
        raise ModelError("--jobs, --scheduler, --dask and --out: a sweep up and down follows one branch value after "
                         "value in this process; leave them out.")
    if options.cycles is not None:
        raise ModelError("--cycles: not used by a sweep with a contact law; leave it out.")
    method = "shooting" if options.method == "auto" else options.method
    if method == "hbm":
        from gearmj.lumped.contact_continuation import contact_continuation

        if axis != "speed" or options.direction not in (None, "both"):
            raise ModelError(f"--method hbm with a contact law continues the whole branch over --speed (both "
                             f"directions); got --{axis}" + (f" --direction {options.direction}" if options.direction
                                                              else "") + "; use --method shooting.")
        return contact_continuation(model, values, dof=options.dof)
    return contact_sweep(model, axis, values, options.direction or "both", method, options.harmonics, options.dof,
                         options.steps_per_cycle)


def chosen_method(model: GearPair | GearTrain, axis: str, values: np.ndarray,
                  options: SweepOptions) -> tuple[SweepOptions, str]:
    """``options`` with ``method = "auto"`` replaced by the method predicted cheaper, and why ("requested" when the
    method was given)."""
    if options.method != "auto":
        return options, "requested"
    from gearmj.hbm.choice import choose_sweep_method

    pair = model if isinstance(model, GearPair) else model.pair
    choice = choose_sweep_method(model if pair is None else pair, axis, values, options.harmonics, options.dof)
    return dataclasses.replace(options, method=choice.method), choice.reason


def _sweep(model: GearPair | GearTrain, axis: str, values: np.ndarray, options: SweepOptions) -> SweepResult:
    from gearmj.lumped.sweep import sweep as lumped_sweep

    if options.method == "hbm" and (options.steps_per_cycle is not None or options.cycles is not None):
        raise ModelError("--steps-per-cycle, --cycles: not used by the hbm sweep; leave them out.")
    if options.resume and options.out is None:
        raise ModelError("--resume continues the sweep stored in --out DIR; give --out.")
    if not options.as_study:
        return lumped_sweep(model, axis, values, options.method, options.harmonics, options.dof, options.progress,
                            options.steps_per_cycle, options.cycles)
    pair = model if isinstance(model, GearPair) else model.pair
    if pair is None:
        raise ModelError("--jobs, --scheduler, --dask and --out: a gear-train sweep runs in this process for now; "
                         "leave them out.")
    if options.steps_per_cycle is not None or options.cycles is not None:
        raise ModelError("--steps-per-cycle, --cycles: a sweep on workers or into --out takes the model's "
                         "solver.steps_per_cycle and solver.cycles (set them with --set).")
    from gearmj.studies.executors import executor_for
    from gearmj.studies.sweep import study_sweep

    return study_sweep(pair, axis, values, options.method, options.harmonics, options.dof,
                       executor_for(options.jobs, options.scheduler, options.dask), options.progress, options.out,
                       options.resume)
