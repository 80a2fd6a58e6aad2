"""Sweeps of the steady-state mesh harmonics over speed, torque or friction coefficient (He 2.6-2.7, 4.4).

A sweep rebuilds the system at every value from a copy of the pair or train: the speed of the drive (every shaft
and mesh scales with it), the drive torque (every load and mesh torque scales with it), or the Coulomb
coefficient of every mesh. The static stiffness analysis depends on the load only, so speed and mu sweeps compute
it once; a torque sweep redoes it at every torque (the loaded k_i and STE change with load, He Fig. 2.10). HBM
balances the harmonics of the common period T; mesh k's order j is T's harmonic j n_k.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable

import numpy as np

from gearmj.analysis.sweeps import SweepResult, SweepRows, summarise_warnings
from gearmj.blas import single_blas_thread
from gearmj.errors import ModelError
from gearmj.friction import depends_on_speed
from gearmj.mesh.spur import ERROR, ERROR_SLOPE
from gearmj.lumped.assembly import as_train, node_samples, periodic_system, static_analysis
from gearmj.lumped.orbit import dense
from gearmj.lumped.run import natural_frequencies, run_lumped
from gearmj.lumped.system import PeriodicSystem
from gearmj.model.schema import GearPair
from gearmj.model.planetary import planetary_at
from gearmj.model.train import GearTrain, mesh_pair_error, train_from_pair
from gearmj.system import TrainSystem, compile_system, reduction
from gearmj.system.errors import has_errors
from gearmj.system.planetary import static_analysis as planetary_static

#: swept axis -> (model table, field, unit dimension)
AXES = {"speed": ("operating", "speed", "speed"), "torque": ("operating", "torque", "torque"),
        "mu": ("friction", "mu", "dimensionless")}
SWEEP_METHODS = ("shooting", "time", "hbm")
#: largest HBM problem over a common period, (2 N + 1) x coordinates unknowns
MAX_HBM_UNKNOWNS = 4000


def model_at(model: GearPair | GearTrain, axis: str, value: float) -> GearPair | GearTrain:
    """A copy of the pair or train with the swept quantity set to ``value`` (SI): a train's drive speed or torque
    (the rest scaled with it) or every mesh's mu."""
    if axis not in AXES:
        raise ModelError(f"sweep axis {axis!r} is not one of {', '.join(AXES)}.")
    table, name, _ = AXES[axis]
    if isinstance(model, GearPair):
        return dataclasses.replace(model, **{table: dataclasses.replace(getattr(model, table), **{name: float(value)})})
    if model.pair is not None and model.drive.type == "torque":  # a pair file: its own keys (operating.speed, mu)
        return train_from_pair(model_at(model.pair, axis, value))
    base = {"speed": model.drive.speed, "torque": model.drive.torque}.get(axis)
    if base == 0.0:
        raise ModelError(f"drive.{axis} = 0: a {axis} sweep scales the train's {axis}s with the drive's.")
    factor = None if base is None else float(value) / base

    def mesh_at(mesh):
        pair = mesh.pair
        if axis == "mu":
            return dataclasses.replace(mesh, pair=dataclasses.replace(pair, friction=dataclasses.replace(
                pair.friction, mu=float(value))))
        return dataclasses.replace(mesh, pair=dataclasses.replace(pair, operating=dataclasses.replace(
            pair.operating, **{name: getattr(pair.operating, name) * factor})))

    changes = {"meshes": {n: mesh_at(m) for n, m in model.meshes.items()}}
    scaled = {"speed": {"speed_factor": factor}, "torque": {"torque_factor": factor}, "mu": {"mu": value}}[axis]
    changes["planetary"] = {n: planetary_at(part, **scaled) for n, part in model.planetary.items()}
    if axis == "speed":
        changes["shafts"] = {n: dataclasses.replace(s, speed=s.speed * factor) for n, s in model.shafts.items()}
        changes["drive"] = dataclasses.replace(model.drive, speed=float(value))
    elif axis == "torque":
        changes["loads"] = {n: dataclasses.replace(load, torque=load.torque * factor) for n, load in model.loads.items()}
        changes["drive"] = dataclasses.replace(model.drive, torque=float(value))
    return dataclasses.replace(model, **changes)


def check_value(model: GearPair | GearTrain, axis: str, value: float) -> None:
    """The model's own range checks at a swept value (ModelError naming the key)."""
    from gearmj.model.validate import validate_model

    if isinstance(model, GearTrain) and model.pair is not None:
        model = model.pair
    swept = model_at(model, axis, value)
    if isinstance(swept, GearPair):
        validate_model(swept)
        return
    for name, mesh in swept.meshes.items():
        try:
            validate_model(mesh.pair)
        except ModelError as exc:
            raise mesh_pair_error(exc, name, mesh.pinion, mesh.gear) from None


def speed_invariant(model: GearPair | GearTrain, axis: str) -> bool:
    """True when the swept systems differ only in speed: a speed sweep without speed-dependent friction (the mesh
    tables k_i, c_i, mu_i, eps_i and M, K(s) are the same functions of the mesh position at every value)."""
    train = as_train(model)
    return axis == "speed" and not train.planetary and not any(depends_on_speed(m.pair) for m in train.meshes.values())


def train_builder(model: GearPair | GearTrain, axis: str, dof: int | None = None) -> Callable[[float], TrainSystem]:
    """``value -> TrainSystem`` for the sweep; the stiffness analysis of every mesh is shared unless torque is swept,
    and the spur mesh cycles too when the systems differ only in speed (:func:`speed_invariant`)."""
    train = as_train(model)
    dof = train.solver.dof if dof is None else dof
    shared = None if axis == "torque" else {name: static_analysis(mesh.pair, 12 if dof == 12 and mesh.pair.is_helical
                                                                  else 6) for name, mesh in train.meshes.items()}
    if shared is not None:  # a planetary set: both meshes' analyses, keyed by the set's name
        shared |= {name: planetary_static(part) for name, part in train.planetary.items()}
    cycles = None
    if speed_invariant(train, axis):
        first = compile_system(train, dof, stiffness=shared)
        cycles = {mesh.name: mesh.cycle for mesh in first.meshes if mesh.cycle is not None}

    def build(value: float) -> TrainSystem:
        return compile_system(as_train(model_at(train, axis, value)), dof, stiffness=shared, cycles=cycles)

    return build


def scaled_periodic(system: TrainSystem, speed: float) -> Callable[[float], PeriodicSystem] | None:
    """``value -> PeriodicSystem`` at drive speed ``value`` from ``system`` at ``speed`` by scaling the period, for a
    :func:`speed_invariant` sweep: mu_i, k_i, c_i and the mean load do not depend on speed, so only the period scales
    as 1/speed -- unless a transmission error excites the mesh (its rate term scales with ds/dt): then None."""
    if any(m.cycle is not None and np.any(m.tables[[ERROR, ERROR_SLOPE]]) for m in system.meshes):
        return None
    base = periodic_system(system)
    return lambda value: dataclasses.replace(base, period=base.period * speed / float(value))


def scaled_train(system: TrainSystem, speed: float) -> Callable[[float], TrainSystem]:
    """``value -> TrainSystem`` at drive speed ``value`` from ``system`` at drive speed ``speed``, for a
    :func:`speed_invariant` sweep: only the nominal speeds (of the coordinates, each mesh's operating speed and roll
    speed) and the periods (each mesh's, a helical law's and the common one) depend on speed; the laws, springs,
    outputs and bodies are shared (tested field by field against :func:`train_builder` on every bundled model)."""

    def mesh_at(mesh, factor: float):
        operating = dataclasses.replace(mesh.pair.operating, speed=mesh.pair.operating.speed * factor)
        helical = (None if mesh.helical is None else
                   dataclasses.replace(mesh.helical, period=mesh.helical.period / factor))
        return dataclasses.replace(mesh, pair=dataclasses.replace(mesh.pair, operating=operating), helical=helical,
                                   period=mesh.period / factor, roll_speed=mesh.roll_speed * factor)

    def at(value: float) -> TrainSystem:
        factor = float(value) / speed
        coordinates = tuple(dataclasses.replace(c, speed=c.speed * factor) if c.speed else c
                            for c in system.coordinates)
        common = system.period
        period = common if common.period is None else dataclasses.replace(common, period=common.period / factor)
        return dataclasses.replace(system, coordinates=coordinates, meshes=tuple(mesh_at(m, factor) for m in
                                                                                 system.meshes), period=period)

    return at


def system_builder(model: GearPair | GearTrain, axis: str, dof: int | None = None
                   ) -> Callable[[float], PeriodicSystem]:
    """``value -> PeriodicSystem`` (the dense form of :func:`train_builder`: HBM, Campbell diagrams)."""
    build = train_builder(model, axis, dof)
    train = as_train(model)
    if speed_invariant(train, axis):
        scaled = scaled_periodic(build(train.drive.speed), train.drive.speed)
        if scaled is not None:
            return scaled
    return lambda value: periodic_system(build(value))


@single_blas_thread
def sweep(model: GearPair | GearTrain, axis: str, values: Iterable[float], method: str = "shooting",
          harmonics: int | None = None, dof: int | None = None, progress: bool = False,
          steps_per_cycle: int | None = None, cycles: int | None = None) -> SweepResult:
    """Mesh-order harmonics of every output over the swept ``values`` (SI) by shooting, time integration or HBM;
    ``steps_per_cycle`` and ``cycles`` as for :func:`gearmj.lumped.run.run_lumped` (shooting and time)."""
    if method not in SWEEP_METHODS:
        raise ModelError(f"sweep method {method!r} is not one of {', '.join(SWEEP_METHODS)}.")
    values = np.asarray(list(values), dtype=float)
    train = as_train(model)
    orders = train.solver.harmonics if harmonics is None else harmonics
    if method == "hbm":
        table, multipliers, messages = _hbm(train, axis, dof, values, orders, progress)
        return SweepResult(axis, values, table, multipliers, summarise_warnings(axis, values, messages), method=method)
    build = train_builder(train, axis, dof)
    frequencies, scaled, basis = None, None, None
    if speed_invariant(train, axis) and len(values) > 1:  # computed once for the sweep (the systems share them)
        first = build(values[0])
        frequencies, basis = natural_frequencies(first), reduction(first)
        if not any(has_errors(mesh) for mesh in train.meshes.values()):  # scaled_train is tested without errors
            build = scaled_train(first, values[0])
        if method == "shooting" and dense(first, basis):
            scaled = scaled_periodic(first, values[0])
    shared = axis == "speed" and bool(train.planetary)  # the sets' reduction does not depend on speed (see below)
    from tqdm import tqdm

    rows = SweepRows(means={} if any(p.pset.helix is not None for p in train.planetary.values()) else None)  # thrusts
    for value in tqdm(values, disable=not progress, desc=f"{method} sweep", unit="pt"):
        system = build(value)
        if shared and basis is None:
            # the relative coordinates of a train with planetary sets are the same at every speed (the rigid
            # rotation scales with it, and the kernel's hold of it depends on its direction only)
            basis = reduction(system)
        rows.add(run_lumped(train, dof, method, cycles, steps_per_cycle, orders, system=system,
                            frequencies=frequencies, periodic=None if scaled is None else scaled(value),
                            basis=basis if scaled is not None or shared else None, order_spectrum=False))
    return rows.result(axis, values, method)


def _hbm(train: GearTrain, axis: str, dof: int | None, values: np.ndarray, orders: int,
         progress: bool) -> tuple[dict, np.ndarray, list[list[str]]]:
    """HBM over the common period at every value; mesh k's order j is the period's harmonic j n_k. With the
    Floquet multiplier of each orbit and a warning where it is unstable (:mod:`gearmj.hbm.stability`)."""
    from gearmj.hbm import harmonic_sweep
    from gearmj.hbm.stability import orbit_stability

    first = train_builder(train, axis, dof)(values[0])
    hunting = [(mesh.name, mesh.error_cycles) for mesh in first.meshes if mesh.error_cycles > 1]
    if hunting:
        name, count = hunting[0]
        raise ModelError(f"HBM: the manufacturing errors of mesh {name!r} repeat only after {count} mesh cycles (the "
                         "hunting period), too many harmonics for a harmonic balance; use --method shooting (or time).")
    cycles = [mesh.cycles for mesh in first.meshes]
    count = orders * max(cycles)
    unknowns = (2 * count + 1) * first.size
    if unknowns > MAX_HBM_UNKNOWNS:
        raise ModelError(f"HBM over the common period ({first.period.cycles} mesh cycles) needs {count} harmonics x "
                         f"{first.size} coordinates ({unknowns} unknowns, more than {MAX_HBM_UNKNOWNS}); use "
                         "--method shooting.")
    if node_samples(first) < 4 * count + 2:
        raise ModelError(f"HBM with {count} harmonics of the common period needs {4 * count + 2} samples per period; "
                         f"the mesh tables give {node_samples(first)} (raise stiffness.positions).")
    build, systems = system_builder(train, axis, dof), {}

    def dense(value: float):
        if value not in systems:
            systems[value] = build(value)
        return systems[value]

    balanced = harmonic_sweep(dense, values, count, progress=progress)
    table = balanced.complex_harmonics  # amplitudes and phases
    by_mesh = {mesh.name: {name: amplitudes[:, n - 1::n][:, :orders] for name, amplitudes in table.items()}
               for mesh, n in zip(first.meshes, cycles)}
    stability = [orbit_stability(dense(value)) for value in values]
    # the Floquet multiplier decides stability: the balance's own instability signs (Hill determinants) are left out,
    # its tooth and face separation and convergence messages kept
    kept = [[m for m in found if not m.startswith("parametric instability")] for found in balanced.messages]
    return (next(iter(by_mesh.values())) if len(by_mesh) == 1 else by_mesh,
            np.array([rho for rho, _ in stability]), [found + messages for found, (_, messages) in zip(kept, stability)])
