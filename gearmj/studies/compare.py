"""Cross-check of the MuJoCo and lumped engines on the same model: mesh-order harmonics and time histories.

Both engines integrate the same system with the same RK4 steps and the same compiled mesh law, from the same
start (the lumped periodic steady state), so they agree to round-off: this is the project's consistency check
of the two builds (MJCF bodies, joints, tendons and callback against the lumped kernel), not a physics test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmj.analysis.export import Exportable, frame, variable, xarray
from gearmj.analysis.quantities import unit_of
from gearmj.analysis.result import RunResult
from gearmj.lumped.assembly import as_train
from gearmj.model.planetary import at_helical_dof
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.studies.run import RunOptions

#: the outputs compared for a pair (DESIGN.md harmonic output names); a train compares all its linear outputs
OUTPUTS = ("dte_m", "xp_m", "xg_m", "yp_m", "yg_m", "fpbx_n", "fpby_n", "fgbx_n", "fgby_n",
           "zp_m", "zg_m", "fpbz_n", "fgbz_n")
#: outputs whose lines stay below this fraction of the largest line of the same unit are zero in the model (the
#: OLOA motion at mu = 0: exactly 0 in the lumped engine, 1e-21 of x in MuJoCo) or cancelled by symmetry (a
#: phased planetary set's carrier tilting moment: 1e-13 N m lumped, 2e-11 N m in MuJoCo's exact dynamics, against
#: pin couples of 0.8 N m); their differences are measured against this floor
NEGLIGIBLE = 1e-6


def relative_difference(a: np.ndarray, b: np.ndarray, floor: float = 0.0) -> float:
    """max_k |a_k - b_k| / max(max_k |a_k|, max_k |b_k|, ``floor``) (0 when all vanish)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = max(float(np.abs(b).max()), float(np.abs(a).max()), floor)
    return float(np.abs(a - b).max() / scale) if scale > 0 else 0.0


def history_difference(mj: RunResult, lumped: RunResult, name: str, floor: float = 0.0) -> float:
    """Largest difference of one steady-state period of ``name``, relative to its peak-to-peak and at least
    ``floor`` (in the output's unit; dimensionless result).

    MuJoCo records after each step (t = h .. T of a period), the lumped steady state from t = 0; by
    periodicity the MuJoCo record is rotated by one sample.
    """
    reference = np.asarray(lumped.outputs[name])
    steps = reference.shape[0]
    record = np.roll(np.asarray(mj.outputs[name])[-steps:], 1)
    scale = max(float(np.ptp(reference)), floor) or float(np.abs(reference).max()) or 1.0
    return float(np.abs(record - reference).max() / scale)


def compare_results(mj: RunResult, lumped: RunResult, orders: int) -> dict:
    """The ``gearmj compare`` JSON: per output (a train: per output and mesh, ``"<mesh>/<output>"``) the first
    ``orders`` amplitudes of both engines and their relative difference, the time-history difference, and the
    maximum over outputs. Differences are relative to the largest line of that output's spectrum over all meshes
    and at least :data:`NEGLIGIBLE` of the largest line of any output of the same unit; time-history differences
    to the output's peak-to-peak and at least :data:`NEGLIGIBLE` of the largest peak-to-peak of the same unit (an
    output that vanishes by symmetry, e.g. a planetary ring's bearing force cancelled by the mesh phasing, would
    otherwise divide its round-off difference by its own round-off). The outputs compared: a pair's :data:`OUTPUTS`,
    a train's all."""
    meshes_mj, meshes_lumped = mj.mesh_harmonics(), lumped.mesh_harmonics()
    single = len(meshes_lumped) == 1
    names = [n for n in (OUTPUTS if single else next(iter(meshes_lumped.values())))
             if all(n in table for table in (*meshes_lumped.values(), *meshes_mj.values()))
             and "normal_" not in n and "friction_" not in n]
    scale = {n: max(float(np.abs(table[n][:orders]).max()) for table in meshes_lumped.values()) for n in names}
    largest: dict[str, float] = {}  # per unit (suffix _m, _n, _rad): the largest line of the lumped engine
    spread: dict[str, float] = {}   # and the largest peak-to-peak of its time histories
    for name in names:
        unit = name.rsplit("_", 1)[1]
        largest[unit] = max(largest.get(unit, 0.0), scale[name])
        spread[unit] = max(spread.get(unit, 0.0), float(np.ptp(np.asarray(lumped.outputs[name]))))
    per_output = {}
    for mesh, table in meshes_lumped.items():
        for name in names:
            a, b = np.asarray(meshes_mj[mesh][name][:orders]), np.asarray(table[name][:orders])
            floor = max(scale[name], NEGLIGIBLE * largest[name.rsplit("_", 1)[1]])
            per_output[name if single else f"{mesh}/{name}"] = {
                "mujoco": a, "lumped": b, "relative_difference": relative_difference(a, b, floor),
                "time_history_difference": history_difference(mj, lumped, name,
                                                              NEGLIGIBLE * spread[name.rsplit("_", 1)[1]])}
    return {"max_relative_difference": max(v["relative_difference"] for v in per_output.values()),
            "max_time_history_difference": max(v["time_history_difference"] for v in per_output.values()),
            "orders": orders, "mesh_frequency_hz": mj.mesh_frequency_hz,
            "steps_per_cycle": mj.extra["steps_per_cycle"], "per_output": per_output}


@dataclass(frozen=True)
class CompareResult(Exportable):
    """MuJoCo against the lumped engine on one model: :func:`compare_results` (``summary``) and both runs."""

    summary: dict
    mujoco: RunResult
    lumped: RunResult

    @property
    def max_relative_difference(self) -> float:
        return float(self.summary["max_relative_difference"])

    def to_json(self) -> dict:
        """The ``gearmj compare --json`` object."""
        return self.summary

    def to_dataframe(self):
        """One row per output (a train: per ``<mesh>/<output>``): first-order amplitude of both engines, relative
        spectrum and time-history differences."""
        rows = self.summary["per_output"]
        names = list(rows)
        columns = {"output": names, "mujoco_h1": [float(rows[n]["mujoco"][0]) for n in names],
                   "lumped_h1": [float(rows[n]["lumped"][0]) for n in names],
                   "relative_difference": [rows[n]["relative_difference"] for n in names],
                   "time_history_difference": [rows[n]["time_history_difference"] for n in names]}
        units = {"mujoco_h1": "", "lumped_h1": ""}
        return frame(columns, units)

    def to_xarray(self):
        """Dataset over (``output``, ``order``): both engines' amplitudes (``<output>`` unit in ``units``) and the
        differences over ``output``."""
        xr = xarray()
        rows = self.summary["per_output"]
        names = list(rows)
        orders = len(next(iter(rows.values()))["lumped"])
        data = {engine: variable(("output", "order"), [np.asarray(rows[n][engine], float) for n in names], engine,
                                 "SI", f"{engine} mesh-order amplitudes") for engine in ("mujoco", "lumped")}
        for key in ("relative_difference", "time_history_difference"):
            data[key] = variable("output", [rows[n][key] for n in names], key, "", key.replace("_", " "))
        coords = {"output": ("output", names), "order": ("order", np.arange(1, orders + 1)),
                  "unit": ("output", [unit_of(n) for n in names])}
        return xr.Dataset(data, coords=coords, attrs={"max_relative_difference": self.max_relative_difference})

    def plot(self, db: bool = True):
        """Figure: both engines' DTE spectra and the relative difference per output
        (:func:`gearmj.plots.compare.plot_compare`)."""
        from gearmj.plots.compare import plot_compare

        return plot_compare(self, db=db)


def compare(model: GearPair | GearTrain, options: RunOptions | None = None, orders: int = 5) -> CompareResult:
    """MuJoCo (started on the lumped periodic orbit) against the lumped shooting with the same RK4 steps
    (``options.steps_per_cycle``, default chosen for MuJoCo); mesh orders 1..``orders`` compared."""
    from gearmj.lumped.run import run_lumped
    from gearmj.studies.run import run_on_mujoco
    from gearmj.system import compile_system

    options = RunOptions() if options is None else options
    train = at_helical_dof(as_train(model).with_solver(dof=options.dof), options.dof)  # a helical set: dof 12
    system = compile_system(train, options.dof)
    mj = run_on_mujoco(train, options, system=system)
    lumped = run_lumped(train, mj.dof, "shooting", steps_per_cycle=mj.extra["steps_per_cycle"], system=system)
    payload = compare_results(mj, lumped, orders)
    if "meshes" in lumped.extra:
        payload["meshes"] = lumped.extra["meshes"]
    payload["warnings"] = list(mj.warnings)
    if any("carrier" in part.hinges for part in system.planetary):
        payload["note"] = PLANETARY_NOTE
    return CompareResult(payload, mj, lumped)


#: why the engines differ on a set whose carrier turns or rocks (docs/planetary.md, "MuJoCo and the lumped engine")
PLANETARY_NOTE = ("planetary set: MuJoCo integrates the exact rigid-body dynamics of the carrier and its planets, the "
                  "lumped engine Lin & Parker's linearisation about the undeformed nominal motion; they differ by "
                  "terms of the order of the deflections over the carrier radius (docs/planetary.md).")
