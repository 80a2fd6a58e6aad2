"""The public API: load a model, describe its geometry, run it on either engine, compare the engines, sweep, map stability, and the pair
analyses (stiffness, friction, noise). Each function returns a result object with ``.plot()``, ``.to_dataframe()``,
``.to_xarray()`` and ``.save(path)`` (:mod:`gearmj.analysis.export`); the work is done in :mod:`gearmj.studies`.

A ``model`` argument is a loaded model (:func:`load`) or anything :func:`load` takes (a path, a bundled model's
name, a dict). The pair analyses take a pair, or a train with ``mesh=`` naming one of its meshes.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from gearmj.errors import ModelError
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain

Model = GearPair | GearTrain


def load(source: str | Path | dict, /, **overrides: Any) -> Model:
    """A validated model: a :class:`~gearmj.model.schema.GearPair` for a pair file, a
    :class:`~gearmj.model.train.GearTrain` for a train file.

    ``source`` is a model file, the name of a bundled model (``gearmj models``) or the dict of a model file.
    ``overrides`` set model keys: ``operating__torque="800 lbf*in"`` (``__`` separates tables) or, with the
    file's dotted names, ``**{"mesh.stage2.friction.mu": 0.1}``; values are numbers (SI) or quantity strings.
    """
    from gearmj.bundled import model_path
    from gearmj.model.loader import is_train, pair_from_dict, read_toml, set_key, train_from_dict

    if isinstance(source, dict):
        raw, path = copy.deepcopy(source), None
    elif isinstance(source, (str, Path)):
        path = model_path(source)
        raw = read_toml(path)
    else:
        raise ModelError(f"gearmj.load takes a model file, a bundled model's name or a dict, not "
                         f"{type(source).__name__}.")
    for key, value in overrides.items():
        set_key(raw, key.replace("__", "."), value)
    return train_from_dict(raw, path) if is_train(raw) else pair_from_dict(raw, path)


def as_model(model: Model | str | Path | dict) -> Model:
    """``model`` loaded when it is not a model yet."""
    return model if isinstance(model, (GearPair, GearTrain)) else load(model)


def as_pair(model: Model | str | Path | dict, mesh: str | None = None) -> GearPair:
    """The pair of ``model``: itself, the pair of a pair file's train, or the pair of mesh ``mesh`` of a train at its
    operating point in the train."""
    model = as_model(model)
    if isinstance(model, GearPair):
        if mesh is not None:
            raise ModelError(f"mesh = {mesh!r}: the model is a gear pair (one mesh); leave mesh out.")
        return model
    if mesh is None and model.pair is not None:
        return model.pair
    if mesh not in model.meshes:
        given = "" if mesh is None else f"mesh = {mesh!r} is not a mesh of the train; "
        raise ModelError(f"{given}the model is a gear train: give mesh = one of {', '.join(model.meshes)}.")
    return model.meshes[mesh].pair


def info(model, cycle_points: int = 8):
    """Geometry and kinematics of a pair or a train (contact ratios, line of action, mesh frequencies, inertias,
    the tooth pairs over one mesh cycle); returns a :class:`~gearmj.studies.info.InfoResult`."""
    from gearmj.studies.info import info as geometry

    return geometry(as_model(model), cycle_points)


def run(model, engine: str | None = None, options=None):
    """One dynamic run on ``engine`` (``"lumped"`` or ``"mujoco"``, default ``solver.engine``) with
    :class:`~gearmj.studies.run.RunOptions`; returns a :class:`~gearmj.analysis.result.RunResult`."""
    from gearmj.studies.run import RunOptions
    from gearmj.studies.run import run as run_study

    return run_study(as_model(model), engine, RunOptions() if options is None else options)


def compare(model, options=None, orders: int = 5):
    """MuJoCo against the lumped engine on the same model (a consistency check of the two builds); returns a
    :class:`~gearmj.studies.compare.CompareResult`."""
    from gearmj.studies.compare import compare as compare_engines

    return compare_engines(as_model(model), options, orders)


def sweep(model, axis: str, values: Iterable[float | str], options=None):
    """Steady-state mesh harmonics over ``values`` of ``axis`` (``"speed"``, ``"torque"``, ``"mu"``; SI numbers or
    quantity strings) with :class:`~gearmj.studies.steady_sweep.SweepOptions`; returns a
    :class:`~gearmj.analysis.sweeps.SweepResult`."""
    from gearmj.studies.steady_sweep import SweepOptions
    from gearmj.studies.steady_sweep import sweep as steady_sweep

    return steady_sweep(as_model(model), axis, values, SweepOptions() if options is None else options)


def stability(model, mesh: str | None = None, **options):
    """Parametric stability map of a pair (:func:`gearmj.studies.stability.stability`: ``ratios``,
    ``damping_ratios``, ``dof``, ``method``, ``terms``, ``mus``, ``check``, ``progress``)."""
    from gearmj.studies.stability import stability as stability_map

    return stability_map(as_pair(model, mesh), **options)


def stiffness(model, mesh: str | None = None, method: str | None = None, torques: Iterable[float] | None = None,
              progress: bool = False):
    """Mesh stiffness, load sharing, loaded STE and ISO 6336 of a pair, with an optional torque sweep (N m); returns a
    :class:`~gearmj.studies.stiffness.StiffnessResult`."""
    from gearmj.studies.stiffness import stiffness as stiffness_analysis

    return stiffness_analysis(as_pair(model, mesh), method, torques, progress)


def friction(model, mesh: str | None = None, speeds: Iterable[float] | None = None, equal_sharing: bool = False):
    """mu along the path of contact and against pinion speed (rad/s); returns a
    :class:`~gearmj.studies.friction.FrictionResult`."""
    from gearmj.studies.friction import friction as friction_analysis

    return friction_analysis(as_pair(model, mesh), speeds, equal_sharing)


def campbell(model, speeds: Iterable[float | str] | None = None, mesh_orders: int = 3, dof: int | None = None):
    """Campbell diagram: natural frequencies of the time-averaged system against the drive speed (``speeds``: SI
    numbers in rad/s or quantity strings such as ``"3000 rpm"``; default up to the first mesh order's last crossing),
    mesh orders 1..``mesh_orders`` of every mesh and every shaft's first order, and their crossings (He 2.21, 4.18);
    returns a :class:`~gearmj.studies.campbell.CampbellResult`."""
    import numpy as np

    from gearmj.studies.campbell import campbell_result
    from gearmj.units import to_si

    if speeds is not None:
        speeds = np.array([to_si(v, "speed", "speeds") for v in speeds], dtype=float)
    return campbell_result(as_model(model), speeds, mesh_orders, dof)


def run_up(model, profile, engine: str | None = None, options=None):
    """A run-up through ``profile`` (a :class:`~gearmj.system.drive.DriveProfile`, a CSV profile's path, or a ramp
    ``("500 rpm", "8000 rpm", "2 s")``) on ``engine`` with :class:`~gearmj.studies.ramp.RunUpOptions`; returns a
    :class:`~gearmj.analysis.result.RunResult` whose ``extra["run_up"]`` holds the order tracks and waterfalls."""
    from gearmj.studies.ramp import RunUpOptions
    from gearmj.studies.ramp import run_up as ramp
    from gearmj.system.drive import DriveProfile, linear_ramp, read_profile
    from gearmj.units import to_si

    if isinstance(profile, (str, Path)):
        profile = read_profile(profile)
    elif isinstance(profile, tuple) and len(profile) == 3:
        start, stop, duration = profile
        profile = linear_ramp(to_si(start, "speed", "ramp start"), to_si(stop, "speed", "ramp stop"),
                              to_si(duration, "time", "ramp duration"))
    elif not isinstance(profile, DriveProfile):
        raise ModelError("run_up: profile must be a DriveProfile, a CSV profile's path or (start, stop, duration) "
                         "such as (\"500 rpm\", \"8000 rpm\", \"2 s\").")
    return ramp(as_model(model), profile, engine, RunUpOptions() if options is None else options)


def noise(model, harmonics: int = 3, substitute: bool = True):
    """Gear whine at the housing field point with and without friction (He Ch. 5); returns a
    :class:`~gearmj.studies.noise.NoiseResult`."""
    from gearmj.studies.noise import noise as whine

    return whine(as_model(model), harmonics, substitute)
