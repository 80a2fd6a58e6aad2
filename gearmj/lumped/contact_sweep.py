"""Sweeps up and down with a contact law (``gearmj sweep --direction up|down|both``): hysteresis and jumps.

Each value starts from the previous value's periodic state, so a softening resonance with contact loss shows both
jumps and the loop between them (Kahraman & Singh 1990). The pair's event-located contact system
(:func:`gearmj.nonlinear.gear.system_contact_model`) is followed by nonsmooth shooting with Floquet multipliers and
saltation matrices (``shooting``, :func:`gearmj.nonlinear.sweep.shooting_sweep`: each orbit labelled stable,
unstable, period-doubled or aperiodic) or, as the brute-force reference, integrated to steady state (``time``,
:func:`gearmj.nonlinear.sweep.time_sweep`). A speed sweep whose friction does not depend on speed only rescales
the period of a pair's contact system (the tables are functions of position); other axes and trains rebuild it per
value.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from gearmj.analysis.export import Exportable, frame, jsonable, variable, xarray
from gearmj.analysis.quantities import describe, unit_of
from gearmj.analysis.sweeps import AXIS_UNITS
from gearmj.blas import single_blas_thread
from gearmj.errors import ModelError
from gearmj.friction import depends_on_speed
from gearmj.lumped.assembly import as_train
from gearmj.lumped.sweep import train_builder
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.nonlinear.gear import contact_model_available, system_contact_model
from gearmj.nonlinear.integrate import steps_per_period
from gearmj.nonlinear.shooting import STABLE
from gearmj.nonlinear.sweep import Branch, shooting_sweep, sweep_order, time_sweep
from gearmj.nonlinear.system import static_state
from gearmj.units import DIMENSIONS

CONTACT_SWEEP_METHODS = ("shooting", "time")


@dataclass(frozen=True)
class ContactSweepResult(Exportable):
    """The branches of a sweep with a contact law: {"up": Branch, "down": Branch} as asked, and the warnings.

    ``to_dataframe()``: one row per branch and value; ``to_xarray()``: over (``branch``, ``value``, ``order``);
    ``save(path)`` by extension (:class:`gearmj.analysis.export.Exportable`)."""

    axis: str
    direction: str
    method: str
    branches: dict[str, Branch]
    warnings: list[str]

    @property
    def first(self) -> Branch:
        return next(iter(self.branches.values()))

    @property
    def values(self) -> np.ndarray:
        return np.array(self.first.values)

    @property
    def harmonics(self) -> dict[str, np.ndarray]:
        """(values, orders) amplitudes of every output along the first branch (the up branch of ``both``)."""
        return {name: np.array([r.harmonics[name] for r in self.first.responses]) for name in
                self.first.responses[0].harmonics}

    @property
    def dte(self) -> str:
        """The output of the first mesh's DTE (``dte_m`` for a pair, ``<mesh>_dte_m`` for a train)."""
        names = list(self.first.responses[0].harmonics)
        return "dte_m" if "dte_m" in names else next(n for n in names if n.endswith("_dte_m"))

    def jumps(self) -> dict[str, list[tuple[float, float]]]:
        """Per branch, the value intervals where the RMS of the first mesh's DTE changes by more than a quarter of
        its range and 5 % of its largest value."""
        found = {}
        for direction, branch in self.branches.items():
            rms = branch.measure(self.dte)
            steps = np.abs(np.diff(rms))
            big = np.flatnonzero((steps > 0.25 * max(float(np.ptp(rms)), 1e-300)) & (steps > 0.05 * rms.max()))
            found[direction] = [(branch.values[j], branch.values[j + 1]) for j in big]
        return found

    def plot(self, output: str = "dte_m"):
        """Figure: both branches of ``output``'s RMS against the swept value, stable orbits filled
        (:func:`gearmj.plots.contact.plot_branches`)."""
        from gearmj.plots.contact import plot_branches

        return plot_branches(self, output)

    def columns(self) -> dict[str, np.ndarray]:
        """One row per branch and value, in sweep order: ``branch``, the swept value (and rpm), ``stability``,
        ``max_floquet_multiplier``, ``separations_per_period``, ``min_pair_load_n``, ``rms_<output>`` (RMS about the
        mean over the orbit) and ``<output>_h<k>`` (mesh-order amplitudes), SI."""
        key, _, unit, factor = AXIS_UNITS[self.axis]
        rows = [(name, branch) for name, branch in self.branches.items()]
        values = np.concatenate([np.asarray(b.values, float) for _, b in rows])
        columns = {"branch": np.concatenate([[name] * len(b.values) for name, b in rows]), key: values}
        if unit == "rpm":
            columns["speed_rpm"] = values * factor
        columns["stability"] = np.concatenate([b.stability for _, b in rows])
        columns["max_floquet_multiplier"] = np.concatenate([b.max_multiplier for _, b in rows]).astype(float)
        columns["separations_per_period"] = np.array([r.separations for _, b in rows for r in b.responses], float)
        columns["min_pair_load_n"] = np.array([r.min_pair_load for _, b in rows for r in b.responses], float)
        for name in self.first.responses[0].harmonics:
            columns[f"rms_{name}"] = np.concatenate([b.measure(name) for _, b in rows])
            amplitudes = np.concatenate([[r.harmonics[name] for r in b.responses] for _, b in rows])
            for k in range(amplitudes.shape[1]):
                columns[f"{name}_h{k + 1}"] = amplitudes[:, k]
        return columns

    def to_dataframe(self):
        """:meth:`columns` as a DataFrame, ``attrs["units"]`` giving each column's unit."""
        columns = self.columns()
        units = {name: unit_of(name.rsplit("_h", 1)[0]) for name in columns}
        units.update({"branch": "", "stability": "", "max_floquet_multiplier": "", "separations_per_period": "",
                      "speed_rpm": "rpm"})
        return frame(columns, units)

    def to_xarray(self):
        """Dataset over (``branch``, ``value``, ``order``), the values ascending (a down branch reversed into that
        order): ``harmonics_<output>``, ``rms_<output>``, ``stability``, ``max_floquet_multiplier``,
        ``separations_per_period``, ``min_pair_load_n``; the swept value (and rpm) as coordinates; axis, direction,
        method, jumps (JSON) and warnings in the attributes."""
        xr = xarray()
        key, label, unit, factor = AXIS_UNITS[self.axis]
        names = list(self.branches)
        ordered = [_ascending(branch) for branch in self.branches.values()]
        values = np.asarray(ordered[0][0].values, float)
        dims = ("branch", "value")

        def stack(get):
            return np.stack([np.asarray([get(branch, j) for j in order]) for branch, order in ordered])

        outputs = list(self.first.responses[0].harmonics)
        data = {"stability": (dims, stack(lambda b, j: b.stability[j]).astype(str),
                              {"units": "", "long_name": "orbit stability"}),
                "max_floquet_multiplier": variable(dims, stack(lambda b, j: b.max_multiplier[j]).astype(float),
                                                   "max_floquet_multiplier", "", "largest |Floquet multiplier|"),
                "separations_per_period": variable(dims, stack(lambda b, j: b.responses[j].separations),
                                                   "separations_per_period", "", "tooth separations per period"),
                "min_pair_load_n": variable(dims, stack(lambda b, j: b.responses[j].min_pair_load), "min_pair_load_n",
                                            "N", "smallest pair load on the path of contact")}
        for name in outputs:
            data[f"rms_{name}"] = variable(dims, stack(lambda b, j, n=name: b.responses[j].rms[n]), name, unit_of(name),
                                           f"{describe(name)}, RMS about the mean")
            data[f"harmonics_{name}"] = variable(dims + ("order",), stack(lambda b, j, n=name: b.responses[j].harmonics[n]),
                                                 name, unit_of(name), f"{describe(name)}, mesh-order amplitudes")
        orders = data[f"harmonics_{outputs[0]}"][1].shape[2]
        coords = {"branch": ("branch", names, {"units": "", "long_name": "sweep direction"}),
                  "value": ("value", values, {"units": unit_of(key), "long_name": label}),
                  "order": ("order", np.arange(1, orders + 1), {"units": "", "long_name": "mesh order"})}
        if unit == "rpm":
            coords["speed_rpm"] = ("value", values * factor, {"units": "rpm", "long_name": label})
        jumps = {name: [list(pair) for pair in pairs] for name, pairs in self.jumps().items()}
        return xr.Dataset(data, coords=coords, attrs={"axis": self.axis, "direction": self.direction,
                                                      "method": self.method, "jumps": jsonable(jumps),
                                                      "warnings": list(self.warnings)})

    def to_json(self) -> dict:
        first = self.first.to_json()
        return {"axis": self.axis, "direction": self.direction, "method": self.method, "values": first["values"],
                "harmonics": first["harmonics"], "stability": first["stability"],
                "branches": {name: branch.to_json() for name, branch in self.branches.items()},
                "jumps": {name: [list(pair) for pair in pairs] for name, pairs in self.jumps().items()},
                "warnings": list(self.warnings)}


def _ascending(branch: Branch) -> tuple[Branch, list[int]]:
    """``branch`` and the indices that put its values in ascending order."""
    return branch, [int(j) for j in np.argsort(branch.values, kind="stable")]


def contact_builder(model: GearPair | GearTrain, axis: str, dof: int | None = None):
    """``value -> ContactSystem`` of a pair with its contact law over the swept axis (module docstring)."""
    train = as_train(model)
    build = train_builder(train, axis, dof)
    reason = contact_model_available(build(getattr(train.drive, axis) if axis in ("speed", "torque") else
                                           train.reference_mesh.pair.friction.mu))
    if reason:
        raise ModelError(f"mesh.contact: a sweep up and down follows the periodic orbits of the event-located contact "
                         f"system, which this model does not have ({reason}); run single values with gearmj run "
                         "(the contact law at every RK4 stage).")
    if axis == "speed" and train.single_pair and not any(depends_on_speed(m.pair) for m in train.meshes.values()):
        base = system_contact_model(build(train.drive.speed))
        return lambda value: base.at_speed(float(value))
    return lambda value: system_contact_model(build(value)).system


@single_blas_thread
def contact_sweep(model: GearPair | GearTrain, axis: str, values: Iterable[float], direction: str = "both",
                  method: str = "shooting", harmonics: int | None = None, dof: int | None = None,
                  steps_per_cycle: int | None = None) -> ContactSweepResult:
    """Up and/or down sweeps of a pair with its ``mesh.contact`` law over ``values`` (SI) of ``axis``."""
    if method not in CONTACT_SWEEP_METHODS:
        raise ModelError(f"--method {method!r}: a sweep with a contact law or a --direction runs by "
                         f"{' or '.join(CONTACT_SWEEP_METHODS)}.")
    values = [float(v) for v in values]
    train = as_train(model)
    orders = train.solver.harmonics if harmonics is None else harmonics
    build = contact_builder(train, axis, dof)
    first = sweep_order(values, direction)[0][0]
    system = build(first)
    steps = steps_per_period(system, steps_per_cycle or train.solver.steps_per_cycle)
    run = shooting_sweep if method == "shooting" else time_sweep
    branches = run(build, values, steps, static_state(system), direction, orders)
    return ContactSweepResult(axis, direction, method, branches, _warnings(axis, branches))


def _warnings(axis: str, branches: dict[str, Branch]) -> list[str]:
    """Values whose orbit is not a stable period-1 orbit, and where contact was lost, per branch."""
    unit = DIMENSIONS[{"speed": "speed", "torque": "torque"}.get(axis, "dimensionless")][0]
    lines = []
    for direction, branch in branches.items():
        odd = [f"{v:.6g} ({s})" for v, s in zip(branch.values, branch.stability) if s != STABLE]
        if odd:
            lines.append(f"{direction} sweep: {axis} {', '.join(odd)} {unit}: not a stable period-1 orbit.".replace(
                "  ", " "))
        lost = [v for v, r in zip(branch.values, branch.responses) if r.separations > 0]
        if lost:
            lines.append(f"{direction} sweep: contact lost at {len(lost)} of {len(branch.values)} values "
                         f"({axis} {min(lost):.6g} to {max(lost):.6g} {unit}).".replace("  ", " "))
    return lines
