"""SweepResult: steady-state mesh harmonics over a swept speed, torque or friction coefficient, and its warnings.

The warnings of the runs at each value are summarised: a message that repeats (numbers aside) over several
values is one line naming the values it occurs at (speeds in rpm), with the numbers of the first of them.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from gearmj.analysis.export import Exportable, frame, variable, xarray
from gearmj.analysis.quantities import describe, unit_of
from gearmj.analysis.result import map_tables, per_mesh

#: swept axis -> (column name with its SI unit, shown name, shown unit, factor from SI to the shown unit)
AXIS_UNITS = {"speed": ("speed_rad_per_s", "pinion speed", "rpm", 30.0 / math.pi),
              "torque": ("torque_n_m", "pinion torque", "N m", 1.0),
              "mu": ("mu", "Coulomb friction coefficient mu", "", 1.0)}
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")


def shown_value(axis: str, value: float) -> str:
    """A swept value in its shown unit: ``2500 rpm``, ``56.5 N m``, ``0.04``."""
    _, _, unit, factor = AXIS_UNITS[axis]
    return f"{value * factor:.5g} {unit}".rstrip()


def _ranges(axis: str, values: np.ndarray, indices: list[int]) -> str:
    """Runs of consecutive indices as ``a-b`` in the shown unit: ``1000-1400 rpm, 2200 rpm``."""
    _, _, unit, factor = AXIS_UNITS[axis]
    runs, start = [], indices[0]
    for previous, index in zip(indices, indices[1:] + [None]):
        if index != previous + 1:
            a, b = values[start] * factor, values[previous] * factor
            runs.append(f"{a:.5g}" if start == previous else f"{a:.5g}-{b:.5g}")
            start = index
    return f"{', '.join(runs)} {unit}".rstrip()


def summarise_warnings(axis: str, values: Sequence[float], messages: Sequence[Sequence[str]]) -> list[str]:
    """One line per distinct warning of a sweep: ``messages[j]`` are the warnings of the run at ``values[j]``.

    A message that occurs at one value reads ``speed = 2500 rpm: <message>``; one that occurs (numbers aside) at
    several reads ``at 3 of 50 speeds (1000-1100 rpm, 2200 rpm): <message at the first>``.
    """
    values = np.asarray(values, float)
    groups: dict[str, list] = {}
    for j, per_value in enumerate(messages):
        for message in dict.fromkeys(per_value):
            entry = groups.setdefault(_NUMBER.sub("#", message), [message, []])
            entry[1].append(j)
    lines = []
    for message, indices in groups.values():
        if len(indices) == 1:
            lines.append(f"{axis} = {shown_value(axis, values[indices[0]])}: {message}")
        else:
            noun = {"speed": "speeds", "torque": "torques", "mu": "mu values"}[axis]
            first = shown_value(axis, values[indices[0]])
            lines.append(f"at {len(indices)} of {len(values)} {noun} ({_ranges(axis, values, indices)}): {message}"
                         f"{'' if _NUMBER.search(message) is None else f' (numbers at {first})'}")
    return lines


@dataclass
class SweepRows:
    """The rows of a sweep gathered run by run (:meth:`add`: one :class:`gearmj.analysis.result.RunResult` per swept
    value, in order) and turned into a :class:`SweepResult` (:meth:`result`)."""

    harmonics: dict = field(default_factory=dict)
    multipliers: list = field(default_factory=list)
    messages: list = field(default_factory=list)
    separation: list = field(default_factory=list)
    means: dict | None = None                # {output: [mean per value]} when kept (SweepRows(means={}))

    def add(self, run) -> None:
        """Keep the complex mesh-order harmonics, the largest Floquet multiplier, the warnings and whether a tooth
        pair separated (None when the run has no pair loads) of the run at the next value."""
        from gearmj.analysis.quantities import separation_mask

        for mesh, spectra in run.mesh_complex_harmonics().items():
            for name, harmonic in spectra.items():
                self.harmonics.setdefault(mesh, {}).setdefault(name, []).append(harmonic)
        self.multipliers.append(run.max_floquet_multiplier)
        self.messages.append(run.warnings)
        mask = separation_mask(run.outputs)
        self.separation.append(None if mask is None else bool(mask.any()))
        if self.means is not None:
            for name, values in run.outputs.items():
                self.means.setdefault(name, []).append(float(np.mean(values)))

    def result(self, axis: str, values: np.ndarray, method: str) -> "SweepResult":
        """The sweep of the runs added at ``values`` (SI) of ``axis``: one mesh's table flat, several by mesh."""
        table = {mesh: {name: np.array(row) for name, row in spectra.items()}
                 for mesh, spectra in self.harmonics.items()}
        table = next(iter(table.values())) if len(table) == 1 else table
        return SweepResult(axis, values, table, np.array(self.multipliers, dtype=float),
                           summarise_warnings(axis, values, self.messages),
                           None if None in self.separation else np.array(self.separation), method=method,
                           means={name: np.array(row) for name, row in (self.means or {}).items()})


@dataclass(frozen=True)
class SweepResult(Exportable):
    """Steady-state mesh harmonics over the swept ``values`` (SI) of ``axis`` (speed, torque, mu).

    ``harmonics[name]``: (len(values), orders) amplitudes (a train: ``harmonics[mesh][name]``);
    ``max_floquet_multiplier`` per value (None for HBM); ``warnings`` summarised (:func:`summarise_warnings`);
    ``separation`` per value True where a tooth pair's load turned negative (None when not known);
    ``method`` the steady-state method that ran and ``method_reason`` why ("requested", or the predicted costs of
    ``auto``); ``complex_harmonics`` as ``harmonics`` with phases (empty when the method gave amplitudes only; given complex
    ``harmonics``, their amplitudes are kept there and the complex values here); ``means[name]`` the steady-state mean
    of each output per value, SI (empty when the sweep does not keep them).
    """

    axis: str
    values: np.ndarray
    harmonics: dict
    max_floquet_multiplier: np.ndarray | None
    warnings: list[str]
    separation: np.ndarray | None = None
    complex_harmonics: dict = field(default_factory=dict, repr=False)
    method: str = ""
    method_reason: str = "requested"
    means: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        tables = per_mesh(self.harmonics)
        if not self.complex_harmonics and any(np.iscomplexobj(v) for t in tables.values() for v in t.values()):
            object.__setattr__(self, "complex_harmonics", self.harmonics)
        object.__setattr__(self, "harmonics", map_tables(self.harmonics, lambda v: np.abs(np.asarray(v))))

    def mesh_harmonics(self) -> dict[str, dict[str, np.ndarray]]:
        """``{mesh: {output: (values, orders) amplitudes}}`` for a pair (mesh "mesh") and a train alike."""
        return per_mesh(self.harmonics)

    @property
    def unstable(self) -> np.ndarray | None:
        """Per value True where the largest Floquet multiplier exceeds 1 (parametric instability)."""
        from gearmj.system.outputs import MULTIPLIER_TOLERANCE

        if self.max_floquet_multiplier is None:
            return None
        return np.asarray(self.max_floquet_multiplier, float) > 1.0 + MULTIPLIER_TOLERANCE

    def to_json(self) -> dict:
        """The ``gearmj sweep --json`` object (DESIGN.md CLI contract)."""
        payload = {"axis": self.axis, "values": self.values, "method": self.method, "method_reason": self.method_reason,
                   "harmonics": self.harmonics,
                   "max_floquet_multiplier": self.max_floquet_multiplier, "warnings": self.warnings}
        if self.separation is not None:
            payload["separation"] = self.separation
        if self.complex_harmonics:
            payload["harmonic_phases_rad"] = map_tables(self.complex_harmonics, np.angle)
        if self.means:
            payload["means"] = self.means
        return payload

    def columns(self) -> dict[str, np.ndarray]:
        """One row per value: the swept value, the Floquet multiplier and ``<output>_h<k>`` (a train:
        ``<mesh>/<output>_h<k>``) amplitudes, SI."""
        key, _, unit, factor = AXIS_UNITS[self.axis]
        columns = {key: np.asarray(self.values)}
        if unit == "rpm":
            columns["speed_rpm"] = np.asarray(self.values) * factor
        if self.max_floquet_multiplier is not None:
            columns["max_floquet_multiplier"] = np.asarray(self.max_floquet_multiplier, float)
        meshes = self.mesh_harmonics()
        for mesh, table in meshes.items():
            prefix = "" if len(meshes) == 1 else f"{mesh}/"
            for name, amplitudes in table.items():
                for k in range(np.asarray(amplitudes).shape[1]):
                    columns[f"{prefix}{name}_h{k + 1}"] = np.asarray(amplitudes)[:, k]
        columns |= {f"{name}_mean": np.asarray(values) for name, values in self.means.items()}
        return columns

    def to_dataframe(self):
        """:meth:`columns` as a DataFrame, ``attrs["units"]`` giving each column's unit."""
        columns = self.columns()
        units = {name: unit_of(name.removesuffix("_mean") if name.endswith("_mean") else name.rsplit("_h", 1)[0])
                 for name in columns}
        units.update({AXIS_UNITS[self.axis][0]: unit_of(AXIS_UNITS[self.axis][0]), "speed_rpm": "rpm",
                      "max_floquet_multiplier": ""})
        return frame(columns, units)

    def to_xarray(self):
        """Dataset over (``value``, ``mesh``, ``order``): ``harmonics_<output>`` (complex where phases are known),
        ``max_floquet_multiplier`` and ``separation`` over ``value``; the swept value and, for speed, rpm as
        coordinates."""
        xr = xarray()
        key, label, unit, factor = AXIS_UNITS[self.axis]
        meshes = self.mesh_harmonics()
        source = per_mesh(self.complex_harmonics) if self.complex_harmonics else meshes
        names = list(next(iter(meshes.values())))
        data = {f"harmonics_{n}": variable(("value", "mesh", "order"), np.stack([source[m][n] for m in meshes], 1), n,
                                           unit_of(n), f"{describe(n)}, mesh-order harmonics") for n in names}
        if self.max_floquet_multiplier is not None:
            data["max_floquet_multiplier"] = variable("value", np.asarray(self.max_floquet_multiplier, float),
                                                      "max_floquet_multiplier", "", "largest |Floquet multiplier|")
        if self.separation is not None:
            data["separation"] = variable("value", np.asarray(self.separation, bool).astype(np.int8), "separation",
                                          "", "tooth separation (1) in the steady state")
        data |= {f"mean_{n}": variable("value", np.asarray(v), n, unit_of(n), f"{describe(n)}, steady-state mean")
                 for n, v in self.means.items()}
        orders = np.asarray(next(iter(meshes.values()))[names[0]]).shape[1]
        coords = {"value": ("value", np.asarray(self.values), {"units": unit_of(key), "long_name": label}),
                  "mesh": ("mesh", list(meshes), {"units": "", "long_name": "mesh"}),
                  "order": ("order", np.arange(1, orders + 1), {"units": "", "long_name": "mesh order"})}
        if unit == "rpm":
            coords["speed_rpm"] = ("value", np.asarray(self.values) * factor, {"units": "rpm", "long_name": label})
        return xr.Dataset(data, coords=coords, attrs={"axis": self.axis, "method": self.method,
                                                      "warnings": list(self.warnings)})

    def plot(self, orders: int = 3, db: bool = False):
        """Figure: every response output against the swept value in one figure, unstable and separation values
        shaded (:func:`gearmj.plots.sweep.plot_sweep`)."""
        from gearmj.plots.sweep import plot_sweep

        return plot_sweep(self, orders=orders, db=db)

