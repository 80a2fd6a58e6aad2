"""The frequency response of a pair with a contact law by harmonic balance and continuation (``gearmj sweep
--method hbm`` with ``mesh.contact`` unilateral or backlash).

AFT harmonic balance of the event-located contact system (:class:`gearmj.nonlinear.hbm.HarmonicBalance`) continued
over the mesh frequency by pseudo-arclength continuation through the turning points
(:func:`gearmj.nonlinear.response.continued_response`); each solution's stability is the Floquet spectrum of the
exact orbit a shooting check converges to from it (saltation matrices at the contact changes). The up and down
sweeps are read off the stable segments (:func:`gearmj.nonlinear.response.sweeps_from_response`), the folds are the
jump speeds. The contact system is built once at the model's speed: friction that depends on speed keeps its
value there (said in the warnings).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from gearmj.analysis.export import Exportable, frame, variable, xarray
from gearmj.blas import single_blas_thread
from gearmj.errors import ModelError
from gearmj.friction import depends_on_speed
from gearmj.lumped.assembly import as_train
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.nonlinear.continuation import ContinuationOptions
from gearmj.nonlinear.gear import system_contact_model
from gearmj.nonlinear.response import FrequencyResponse, continued_response, sweeps_from_response
from gearmj.system import compile_system

#: harmonics of the balance unless asked (1e-3 to 1e-2 on impacting orbits of He Example II-B)
DEFAULT_HARMONICS = 20


@dataclass(frozen=True)
class ContinuedSweep(Exportable):
    """The continued branch over speed (``speed`` rad/s along the branch), its folds (rad/s) and the up and down
    sweeps read off its stable segments at ``values`` (RMS of the DTE about its mean, m; NaN off the branch).

    ``to_dataframe()``: one row per continued solution; ``to_xarray()``: the branch over ``point``, the sweeps over
    (``branch``, ``value``), the folds; ``save(path)`` by extension (:class:`gearmj.analysis.export.Exportable`)."""

    values: np.ndarray
    response: FrequencyResponse
    speed: np.ndarray
    folds: np.ndarray
    sweeps: dict[str, np.ndarray]
    harmonics: int
    warnings: list[str]

    def plot(self):
        """Figure: the continued branch, its folds and the up and down sweeps
        (:func:`gearmj.plots.contact.plot_continuation`)."""
        from gearmj.plots.contact import plot_continuation

        return plot_continuation(self)

    def stability(self) -> list[str]:
        """``stable`` / ``unstable`` per continued solution (the shooting check's Floquet multipliers)."""
        return ["stable" if s else "unstable" for s in self.response.stable]

    def to_dataframe(self):
        """One row per continued solution in branch order: ``speed_rad_per_s``, ``speed_rpm``, ``rms_dte_m``,
        ``stability``, ``max_floquet_multiplier``; ``attrs["units"]`` giving each column's unit."""
        columns = {"speed_rad_per_s": self.speed, "speed_rpm": self.speed * 30.0 / np.pi,
                   "rms_dte_m": self.response.amplitude, "stability": self.stability(),
                   "max_floquet_multiplier": self.response.max_multiplier}
        return frame(columns, {"speed_rad_per_s": "rad/s", "speed_rpm": "rpm", "rms_dte_m": "m"})

    def to_xarray(self):
        """Dataset: the continued branch over ``point`` (``continuation_speed_rad_per_s``, ``continuation_rms_dte_m``,
        ``continuation_stability``, ``continuation_max_floquet_multiplier``), the up and down sweeps ``sweep_rms_dte_m``
        over (``branch``, ``value``; values ascending), ``folds_rad_per_s`` over ``fold``; terms and warnings in the
        attributes."""
        xr = xarray()
        names = list(self.sweeps)
        sweeps = np.stack([self.sweeps[n] if n == "up" else np.asarray(self.sweeps[n])[::-1] for n in names])
        data = {"continuation_speed_rad_per_s": variable("point", self.speed, "speed", "rad/s", "pinion speed"),
                "continuation_rms_dte_m": variable("point", self.response.amplitude, "dte_m", "m",
                                                   "dynamic transmission error, RMS about the mean"),
                "continuation_stability": ("point", np.asarray(self.stability(), dtype=str),
                                           {"units": "", "long_name": "solution stability"}),
                "continuation_max_floquet_multiplier": variable("point", self.response.max_multiplier,
                                                                "max_floquet_multiplier", "",
                                                                "largest |Floquet multiplier|"),
                "sweep_rms_dte_m": variable(("branch", "value"), sweeps, "dte_m", "m",
                                            "dynamic transmission error, RMS about the mean, on the stable branch"),
                "folds_rad_per_s": variable("fold", self.folds, "folds", "rad/s", "pinion speed at the folds")}
        coords = {"branch": ("branch", names, {"units": "", "long_name": "sweep direction"}),
                  "value": ("value", self.values, {"units": "rad/s", "long_name": "pinion speed"}),
                  "speed_rpm": ("value", self.values * 30.0 / np.pi, {"units": "rpm", "long_name": "pinion speed"})}
        return xr.Dataset(data, coords=coords, attrs={"axis": "speed", "method": "hbm",
                                                      "harmonic_balance_terms": self.harmonics,
                                                      "warnings": list(self.warnings)})

    def to_json(self) -> dict:
        stability = self.stability()
        return {"axis": "speed", "method": "hbm", "direction": "both", "values": self.values.tolist(),
                "harmonic_balance_terms": self.harmonics,
                "continuation": {"speed": self.speed.tolist(), "dte_rms_m": self.response.amplitude.tolist(),
                                 "stability": stability,
                                 "max_floquet_multiplier": self.response.max_multiplier.tolist()},
                "folds": self.folds.tolist(),
                "branches": {name: {"values": (self.values if name == "up" else self.values[::-1]).tolist(),
                                    "dte_rms_m": sweep.tolist()} for name, sweep in self.sweeps.items()},
                "warnings": list(self.warnings)}


@single_blas_thread
def contact_continuation(model: GearPair | GearTrain, values: Iterable[float], harmonics: int | None = None,
                         dof: int | None = None, steps_per_cycle: int | None = None) -> ContinuedSweep:
    """The continued frequency response of a pair with its contact law over the speeds ``values`` (rad/s)."""
    values = np.sort(np.asarray(list(values), dtype=float))
    if values.size < 2 or values[0] == values[-1]:
        raise ModelError("--speed: harmonic-balance continuation needs a range of two or more speeds.")
    train = as_train(model)
    terms = DEFAULT_HARMONICS if harmonics is None else harmonics
    gear = system_contact_model(compile_system(train, dof))
    per_speed = 2 * np.pi / gear.period(1.0)                          # mesh frequency per unit pinion speed
    system = gear.system
    steps = max(steps_per_cycle or train.solver.steps_per_cycle, system.samples)
    scale = float(np.abs(system.force).max())
    response = continued_response(system, values[0] * per_speed, values[-1] * per_speed, terms, "dte_m",
                                  steps=steps, options=ContinuationOptions(step=0.02, max_step=0.05,
                                                                           residual_scale=scale))
    sweeps = sweeps_from_response(response, values * per_speed)
    warnings = []
    if any(depends_on_speed(m.pair) for m in train.meshes.values()):
        warnings.append(f"friction.model = {train.reference_mesh.pair.friction.model!r} depends on speed: the "
                        "continuation keeps the friction coefficients of operating.speed (use --method shooting "
                        "for speed-dependent friction).")
    reached, last = response.omega.max() / per_speed, response.omega[-1] / per_speed
    if last <= values[0] * (1 + 1e-9) and len(response.folds):
        warnings.append(f"the branch turned back at the fold near {response.folds[0] / per_speed:.6g} rad/s and left "
                        "the range at its low end: widen the speed range to reach the other fold and upper branch.")
    elif reached < values[-1] * (1 - 1e-9):
        warnings.append(f"continuation stopped at {reached:.6g} rad/s before the end of the range "
                        "(the corrector failed; raise the harmonics or use --method shooting).")
    return ContinuedSweep(values, response, response.omega / per_speed, np.asarray(response.folds) / per_speed,
                          sweeps, terms, warnings)
