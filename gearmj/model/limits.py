"""Plausible physical ranges of the model keys, in one table per model table (used by :mod:`gearmj.model.validate`).

A range is wide enough for every gear a user may model, from instrument gears to mill drives, and narrow
enough to catch a value in the wrong unit: a bare number is SI, so ``pair.module = 4`` is 4 m, outside
[0.05, 100] mm, and the error suggests ``"4 mm"``. Each range says why it is what it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gearmj.errors import ModelError

DEG = math.pi / 180.0
RPM = math.pi / 30.0
MM = 1e-3
UM = 1e-6
INCH = 0.0254

#: units a bare number might have been meant in, per display unit of a range
LENGTH_HINTS = (("mm", MM), ("in", INCH))
ANGLE_HINTS = (("deg", DEG),)


@dataclass(frozen=True)
class Limit:
    """A closed range [low, high] (``high_open``: [low, high)) of a SI value shown in ``unit`` (``scale`` SI per
    unit); ``rigid``: infinity (a rigid support) is also allowed, ``free``: zero too; ``why``: the reason."""

    low: float
    high: float
    unit: str = ""
    scale: float = 1.0
    why: str = ""
    hints: tuple[tuple[str, float], ...] = ()
    high_open: bool = False
    rigid: bool = False
    free: bool = False  # 0 (no support in that direction) is also allowed

    def holds(self, value: float) -> bool:
        if (self.rigid and value == math.inf) or (self.free and value == 0):
            return True
        return self.low <= value < self.high if self.high_open else self.low <= value <= self.high

    def text(self, value: float) -> str:
        """``value`` in the display unit."""
        return f"{value / self.scale:.6g} {self.unit}".rstrip()

    def check(self, value: float | None, field: str) -> None:
        """Raise :class:`ModelError` naming ``field``, the value, the range and (for a value that is plausible
        in another unit) the unit to write."""
        if value is None or self.holds(value):
            return
        bracket = ")" if self.high_open else "]"
        span = f"[{self.low / self.scale:.6g}, {self.high / self.scale:.6g}{bracket} {self.unit}".rstrip()
        hint = next((f"; a bare number is read in SI units: for {value:g} {name} write {field} = \"{value:g} {name}\""
                     for name, factor in self.hints if self.holds(value * factor)), "")
        why = f" ({self.why})" if self.why else ""
        raise ModelError(f"{field} = {self.text(value)} is outside the plausible range {span}{why}{hint}.")


def length(low_mm: float, high_mm: float, why: str = "", unit: str = "mm") -> Limit:
    scale = {"mm": MM, "um": UM, "m": 1.0}[unit]
    return Limit(low_mm * MM, high_mm * MM, unit, scale, why, LENGTH_HINTS)


def stiffness(why: str = "", free: bool = False) -> Limit:
    return Limit(1e3, 1e13, "N/m", 1.0, why or f"1 kN/m to 10^13 N/m, or inf for rigid{', 0 for free' if free else ''}",
                 rigid=True, free=free)


GEAR = {
    "teeth": Limit(5, 1000, "", 1.0, "an involute pair needs 5 teeth; the largest girth gears have a few hundred"),
    "face_width": length(0.1, 3000, "instrument gears to mill drives"),
    "outside_diameter": length(0.5, 20000),
    "root_diameter": length(0.3, 20000),
    "addendum_factor": Limit(0.3, 2.0, "", 1.0, "stub (0.8) to high-addendum teeth, in modules"),
    "dedendum_factor": Limit(0.5, 2.5, "", 1.0, "1.25 standard, 1.4-1.6 for deep teeth, in modules"),
    "profile_shift": Limit(-1.5, 1.5, "", 1.0, "ISO 21771 shifts are within about -1..+1"),
    "tooth_thickness": length(0.01, 1000),
    "mass": Limit(1e-6, 1e6, "kg"),
    "polar_inertia": Limit(1e-15, 1e6, "kg m^2"),
    "diametral_inertia": Limit(1e-15, 1e6, "kg m^2"),
    "roughness": Limit(0.01 * UM, 50 * UM, "um", UM, "superfinished (0.02 um) to rough-cast flanks",
                       (("um", UM),)),
}
MATERIAL = {
    "youngs_modulus": Limit(0.5e9, 1000e9, "GPa", 1e9, "polymers (1-3 GPa) to carbides (600 GPa)"),
    "poisson_ratio": Limit(0.0, 0.5, "", 1.0, "an isotropic solid", high_open=True),
    "density": Limit(500.0, 25000.0, "kg/m^3", 1.0, "foamed polymers to tungsten alloys"),
    "tensile_strength": Limit(1e6, 5e9, "MPa", 1e6, "polymers (50 MPa) to maraging steels (2.5 GPa)"),
}
WEB = {"thickness": length(0.05, 3000), "rim_diameter": length(0.3, 20000), "hub_diameter": length(0.1, 20000)}
SUPPORT = {
    "bearing_stiffness_x": stiffness(), "bearing_stiffness_y": stiffness(), "bearing_stiffness_z": stiffness(),
    "shaft_diameter": length(0.5, 5000), "span_a": length(0.5, 20000), "span_b": length(0.5, 20000),
    "shaft_stiffness": stiffness(),
    "tilt_stiffness": Limit(1.0, 1e12, "N m/rad", 1.0, "1 N m/rad to 10^12 N m/rad, or inf for rigid", rigid=True),
}
TIP_RELIEF = {"depth": Limit(0.01 * UM, 10 * MM, "um", UM, "a profile modification of microns",
                             (("um", UM), ("mm", MM))),
              "start_roll_angle": Limit(0.1 * DEG, 90 * DEG, "deg", DEG, "", ANGLE_HINTS)}
#: ``[<gear>.errors]`` (:mod:`gearmj.deviations`): bounds from ISO 1328-1:2013 formulae (5)-(12) at its coarsest class
#: 11 for a 10 m, module 50 mm, 3 m wide gear (f_pT 0.28 mm, F_pT 0.98 mm so runout e = F_r / 2 = 0.44 mm, f_Ha 0.27 mm,
#: f_fa 0.26 mm, f_Hb 0.23 mm), rounded up; a shaft misalignment of 10 mrad is 1 mm across a 100 mm face
ERROR_LENGTH_HINTS = (("mm", MM), ("um", UM))
ISO_DEVIATION = "the ISO 1328-1 class 11 tolerance of a 10 m gear is about 0.3 mm"
ERRORS = {
    "pitch": Limit(-0.5 * MM, 0.5 * MM, "um", UM, f"single pitch deviations of microns; {ISO_DEVIATION}",
                   ERROR_LENGTH_HINTS),
    "grade": Limit(1, 11, "", 1.0, "the ISO 1328-1:2013 flank tolerance classes"),
    "runout": Limit(0.0, 1 * MM, "um", UM, "eccentricity e >= 0 (its direction is runout_phase); ISO 1328-1 class 11 "
                    "F_r = 2 e of a 10 m gear is about 0.9 mm", ERROR_LENGTH_HINTS),
    "runout_phase": Limit(-2 * math.pi, 2 * math.pi, "deg", DEG, "one turn either way", ANGLE_HINTS),
    "profile_slope": Limit(-0.5 * MM, 0.5 * MM, "um", UM, ISO_DEVIATION, ERROR_LENGTH_HINTS),
    "profile_form": Limit(-0.5 * MM, 0.5 * MM, "um", UM, ISO_DEVIATION, ERROR_LENGTH_HINTS),
    "profile_form_waves": Limit(1, 100, "", 1.0, "whole waves over the active profile"),
    "lead_slope": Limit(-0.5 * MM, 0.5 * MM, "um", UM, ISO_DEVIATION, ERROR_LENGTH_HINTS),
    "misalignment": Limit(-10e-3, 10e-3, "mrad", 1e-3, "shaft misalignments in the plane of action are fractions of "
                          "a mrad; 10 mrad is 1 mm across a 100 mm face", (("deg", DEG), ("mrad", 1e-3))),
}
PAIR = {
    "module": length(0.05, 100, "watch gears (0.05 mm) to mill drives (100 mm)"),
    "diametral_pitch": Limit(1 / (100 * MM), 1 / (0.05 * MM), "1/in", 1 / INCH, "module 0.05-100 mm",
                             (("1/in", 1 / INCH),)),
    "pressure_angle": Limit(10 * DEG, 40 * DEG, "deg", DEG, "14.5, 20 and 25 deg are standard", ANGLE_HINTS),
    "helix_angle": Limit(0.0, 45 * DEG, "deg", DEG, "0 for spur gears", ANGLE_HINTS, high_open=True),
    "center_distance": length(0.5, 50000),
}
OPERATING = {
    "torque": Limit(0.0, 1e8, "N m", 1.0, "the pinion drives; 0 to 100 MN m"),
    "speed": Limit(1e-6 * RPM, 1e6 * RPM, "rpm", RPM, "positive; 1e-6 rpm for quasi-static limits of sets and trains"),
    "oil_temperature": Limit(223.15, 473.15, "K", 1.0, "-50 to 200 C, where oil viscosity laws are fitted"),
}
FRICTION = {
    "mu": Limit(0.0, 1.0, "", 1.0, "a sliding friction coefficient of lubricated gears is 0.01-0.2"),
    "smoothing_factor": Limit(0.1, 1e5, "", 1.0, "He uses 50"),
    "roughness_cutoff": Limit(0.01 * MM, 25 * MM, "mm", MM, "ISO 4288 cut-offs 0.08-8 mm", LENGTH_HINTS),
}
DAMPING = {"mesh_ratio": Limit(0.0, 1.0, "", 1.0, "viscous damping ratio", high_open=True),
           "bearing_ratio": Limit(0.0, 1.0, "", 1.0, "viscous damping ratio", high_open=True)}
LUBRICANT = {
    "viscosity_1": Limit(1e-7, 0.1, "cSt", 1e-6, "0.1 to 100 000 cSt"),
    "viscosity_2": Limit(1e-7, 0.1, "cSt", 1e-6, "0.1 to 100 000 cSt"),
    "temperature_1": Limit(223.15, 473.15, "K"), "temperature_2": Limit(223.15, 473.15, "K"),
    "density": Limit(500.0, 2000.0, "kg/m^3"),
    "pressure_viscosity": Limit(1e-10, 1e-7, "1/GPa", 1e-9, "mineral and synthetic oils 5-35 1/GPa"),
}
STIFFNESS = {"single_pair": Limit(1.0, 1e15, "N/m", 1.0, "about 14 N/(mm um) times the face width; 1 N/m for "
                                                     "decoupled-mesh and 1e15 for rigid-tooth limit studies")}
SOLVER = {"timestep": Limit(1e-12, 1.0, "s")}
MESH = {"backlash": length(0.0, 10.0, "0 (no gap) to a few tenths of a module")}
HOUSING = {
    "length_x": length(10, 10000, unit="m"), "length_y": length(10, 10000, unit="m"),
    "thickness": length(0.1, 200), "youngs_modulus": MATERIAL["youngs_modulus"],
    "poisson_ratio": MATERIAL["poisson_ratio"], "density": MATERIAL["density"],
    "modal_damping": Limit(0.0, 1.0, "", 1.0, "viscous damping ratio", high_open=True),
    "air_density": Limit(0.01, 100.0, "kg/m^3"), "sound_speed": Limit(100.0, 2000.0, "m/s"),
}

TORSIONAL = Limit(1.0, 1e12, "N m/rad", 1.0, "1 N m/rad to 10^12 N m/rad")
INERTIA = Limit(0.0, 1e6, "kg m^2")
#: a train file's own tables (its gears and cutting data are checked as each mesh's pair model)
TRAIN = {
    "bearing": {"stiffness_x": stiffness(free=True), "stiffness_y": stiffness(free=True),
                "stiffness_z": stiffness(free=True),  # a floating bearing: 0 axially
                "tilt_stiffness": Limit(1.0, 1e12, "N m/rad", 1.0, "1 N m/rad to 10^12 N m/rad, inf for rigid, 0 "
                                        "when the shaft's bearing spacing carries the tilt", rigid=True, free=True)},
    "shaft": {"torsional_stiffness": TORSIONAL, "mass": Limit(0.0, 1e6, "kg"), "polar_inertia": INERTIA,
              "diametral_inertia": INERTIA, "bending_stiffness": stiffness(), "diameter": SUPPORT["shaft_diameter"],
              "span_a": SUPPORT["span_a"], "span_b": SUPPORT["span_b"], "youngs_modulus": MATERIAL["youngs_modulus"]},
    "coupling": {"stiffness": TORSIONAL},
    "drive": {"speed": OPERATING["speed"], "torque": OPERATING["torque"], "inertia": INERTIA,
              "coupling_stiffness": TORSIONAL},
    "load": {"inertia": INERTIA},
}

#: a train file's planetary sets (the sun and the planet are checked as the gears of the sun-planet pair)
PLANETARY = {
    "set": {"planets": Limit(1, 64, "", 1.0, "sets have 2-12 planets")},
    "member": {"torsional_stiffness": TORSIONAL, "bearing_stiffness": stiffness(free=True),
               "axial_stiffness": stiffness(), "tilt_stiffness": SUPPORT["tilt_stiffness"]},
    "ring": {**{key: GEAR[key] for key in ("teeth", "face_width", "mass", "polar_inertia", "addendum_factor",
                                           "dedendum_factor", "profile_shift", "roughness")},
             "tip_diameter": GEAR["outside_diameter"], "root_diameter": GEAR["outside_diameter"],
             "rim_diameter": GEAR["outside_diameter"]},
    "carrier": {"mass": GEAR["mass"], "polar_inertia": GEAR["polar_inertia"]},
    "planet": {"radial_stiffness": stiffness(), "tangential_stiffness": stiffness(), "axial_stiffness": stiffness(),
               "tilt_stiffness": SUPPORT["tilt_stiffness"],
               "radial_pin_errors": length(-1, 1, "pin position errors of microns", "um"),
               "tangential_pin_errors": length(-1, 1, "pin position errors of microns", "um")},
}

#: model table -> limits of its keys (a gear's material, web, support and tip relief are checked with it)
TABLES = {"pair": PAIR, "mesh": MESH, "operating": OPERATING, "friction": FRICTION, "damping": DAMPING, "lubricant": LUBRICANT,
          "stiffness": STIFFNESS, "solver": SOLVER, "housing": HOUSING}
GEAR_TABLES = {"": GEAR, "material": MATERIAL, "web": WEB, "support": SUPPORT, "tip_relief": TIP_RELIEF,
               "errors": ERRORS}

#: a given mass or polar inertia may differ from the blank's by this factor (webs, hubs, shafts carried along)
BLANK_FACTOR = 10.0
#: plausibility bound on the pitch-point Hertz pressure: the mean contact pressure of a fully plastic
#: indentation is about 3 times the yield stress (Johnson, Contact Mechanics, 1985, 6.2), a peak Hertz
#: pressure of 4/pi of it; taken against the tensile strength (>= yield), a generous upper bound
HERTZ_LIMIT_FACTOR = 4.0
#: a count option or key is at least this (plus its own minimum)
MIN_POSITIONS = 16


def check_table(obj: object, limits: dict[str, Limit], label: str) -> None:
    """Check every key of ``obj`` (a schema dataclass) that has a range in ``limits`` (each value of a list key)."""
    for name, limit in limits.items():
        value = getattr(obj, name)
        for index, item in enumerate(value) if isinstance(value, tuple) else ((None, value),):
            limit.check(item, f"{label}.{name}" + ("" if index is None else f"[{index}]"))
