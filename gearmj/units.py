"""Unit parsing: model quantities are strings with units, bare numbers are SI.

Everything inside gearmj is SI (m, kg, s, N, rad, K) after parsing. A quantity string is read by a
restricted grammar before pint sees it (:func:`split_quantity`): one decimal number, then a unit
expression of unit names joined by ``*``, ``/`` or spaces, each with an optional small integer power
(``lbf*s^2/in``, ``N m``, ``1/min``). No arithmetic on numbers and no unbounded power reaches pint, so
``"9**9**9 N*m"`` is refused instead of evaluated. The common units of model files (:data:`FAST_UNITS`: in, mm,
lbf*in, N*m, lbf/in, psi, rpm, deg, degF, ...) convert without pint, by pint's own factors recorded (the same
numbers); any other unit goes to pint, whose registry is built on first use (importing pint and building the
registry cost ~0.4 s, most of a warm ``gearmj run`` before this fast path).

A rotational speed given in a unit without an angle (``"3000 1/min"``, ``"50 Hz"``) is a rotational
frequency: revolutions per unit time, as ``min^-1`` is used on motor and gearbox nameplates.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

from gearmj.errors import ModelError

#: dimension name -> (SI unit string, human description)
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("m", "a length such as '1.25 in' or '0.03 m'"),
    "inverse_length": ("1/m", "an inverse length such as '8 1/in' (diametral pitch)"),
    "angle": ("rad", "an angle such as '20 deg'"),
    "mass": ("kg", "a mass such as '6.72e-3 lbf*s^2/in' or '3 kg'"),
    "inertia": ("kg*m^2", "a polar moment of inertia such as '8.48e-3 lbf*s^2*in'"),
    "torque": ("N*m", "a torque such as '500 lbf*in'"),
    "speed": ("rad/s", "a rotational speed such as '4875 rpm'"),
    "temperature": ("K", "a temperature such as '140 degF'"),
    "stiffness": ("N/m", "a stiffness such as '20e6 lbf/in'"),
    "pressure": ("Pa", "a pressure or modulus such as '30e6 psi'"),
    "density": ("kg/m^3", "a density such as '7.3e-4 lbf*s^2/in^4'"),
    "kinematic_viscosity": ("m^2/s", "a kinematic viscosity such as '25 cSt'"),
    "dynamic_viscosity": ("Pa*s", "a dynamic viscosity such as '0.01 Pa*s'"),
    "inverse_pressure": ("1/Pa", "a pressure-viscosity coefficient such as '1.1e-8 1/Pa'"),
    "time": ("s", "a time such as '2 us'"),
    "velocity": ("m/s", "a velocity such as '10 m/s'"),
    "torsional_stiffness": ("N*m/rad", "a torsional stiffness such as '1e5 N*m/rad'"),
    "rotational_damping": ("N*m*s/rad", "a rotational damping such as '0.5 N*m*s/rad'"),
    "dimensionless": ("", "a plain number"),
}

#: longest quantity string read, characters; most unit names and terms in one unit expression; largest power
MAX_LENGTH = 100
MAX_TERMS = 8
MAX_POWER = 4

#: a decimal number; nan and inf are read so that they can be refused as not finite
_NUMBER = r"[+-]?(?:(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|[nN][aA][nN]|[iI][nN][fF])"
_NAME = r"[A-Za-zµμ°Ωℓ_][A-Za-z0-9µμ°Ωℓ_]{0,31}"
_TERM = rf"{_NAME}(?:\s*(?:\^|\*\*)\s*[+-]?\d)?"
_UNIT = rf"(?:1\s*/\s*)?{_TERM}(?:\s*[*/]\s*{_TERM}|\s+{_TERM})*"
_QUANTITY = re.compile(rf"\s*({_NUMBER})\s*({_UNIT})?\s*")
_TERMS = re.compile(rf"({_NAME})(?:\s*(?:\^|\*\*)\s*([+-]?\d))?")


def split_quantity(text: str, field: str, expected: str) -> tuple[float, str]:
    """(magnitude, unit expression in pint syntax, '' for none) of a quantity string, by the restricted grammar.

    Raises :class:`ModelError` naming ``field`` for anything else: arithmetic, parentheses, powers above
    :data:`MAX_POWER`, more than :data:`MAX_TERMS` unit names, strings longer than :data:`MAX_LENGTH`.
    """
    shown = text if len(text) <= 60 else text[:57] + "..."
    if len(text) > MAX_LENGTH:
        raise ModelError(f"{field} = {shown!r} is longer than {MAX_LENGTH} characters; expected {expected}.")
    match = _QUANTITY.fullmatch(text)
    if match is None:
        raise ModelError(f"{field} = {shown!r} is not a number followed by a unit (e.g. '1.25 in', 'lbf*s^2/in': "
                         f"names joined by *, / or spaces, powers ^2); expected {expected}.")
    number, unit = match.group(1), (match.group(2) or "").strip()
    terms = _TERMS.findall(unit)
    if len(terms) > MAX_TERMS:
        raise ModelError(f"{field} = {shown!r} has {len(terms)} unit names; at most {MAX_TERMS} are read.")
    if any(power and abs(int(power)) > MAX_POWER for _, power in terms):
        raise ModelError(f"{field} = {shown!r}: unit powers are limited to -{MAX_POWER}..{MAX_POWER}.")
    magnitude = float(number)
    if not math.isfinite(magnitude):
        raise ModelError(f"{field} = {shown!r} is not finite; expected {expected}.")
    pint_unit = re.sub(r"\s*(?:\^|\*\*)\s*", "**", unit)
    pint_unit = re.sub(r"(?<=[A-Za-z0-9µμ°Ωℓ_])\s+(?=[A-Za-zµμ°Ωℓ_])", "*", pint_unit)
    return magnitude, pint_unit


#: unit expression (pint syntax, no spaces) -> (dimension, factor to the dimension's SI unit): pint's own conversion
#: factors, recorded (tested equal to pint's bit for bit, so a model reads the same numbers with or without pint)
FAST_UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0), "mm": ("length", 0.001), "cm": ("length", 0.01), "um": ("length", 1e-06),
    "in": ("length", 0.0254), "ft": ("length", 0.30479999999999996),
    "1/in": ("inverse_length", 39.37007874015748), "1/mm": ("inverse_length", 1000.0), "1/m": ("inverse_length", 1.0),
    "rad": ("angle", 1.0), "deg": ("angle", 0.017453292519943295),
    "kg": ("mass", 1.0), "g": ("mass", 0.001), "lb": ("mass", 0.4535923700000001),
    "lbf*s**2/in": ("mass", 175.12683524647645),
    "kg*m**2": ("inertia", 1.0), "kg*mm**2": ("inertia", 1e-06), "lbf*s**2*in": ("inertia", 0.11298482902761671),
    "N*m": ("torque", 1.0), "N*mm": ("torque", 0.001), "lbf*in": ("torque", 0.11298482902761671),
    "lbf*ft": ("torque", 1.3558179483314006),
    "rad/s": ("speed", 1.0), "rpm": ("speed", 0.10471975511965977), "rev/min": ("speed", 0.10471975511965977),
    "K": ("temperature", 1.0),
    "N/m": ("stiffness", 1.0), "N/mm": ("stiffness", 1000.0), "N/um": ("stiffness", 1000000.0),
    "lbf/in": ("stiffness", 175.12683524647645),
    "Pa": ("pressure", 1.0), "MPa": ("pressure", 1000000.0), "GPa": ("pressure", 1000000000.0),
    "N/mm**2": ("pressure", 1000000.0), "psi": ("pressure", 6894.7572931683635),
    "kg/m**3": ("density", 1.0), "lbf*s**2/in**4": ("density", 10686895.178201323),
    "m**2/s": ("kinematic_viscosity", 1.0), "mm**2/s": ("kinematic_viscosity", 1e-06),
    "cSt": ("kinematic_viscosity", 1.0000000000000002e-06),
    "Pa*s": ("dynamic_viscosity", 1.0), "mPa*s": ("dynamic_viscosity", 0.001), "cP": ("dynamic_viscosity", 0.001),
    "1/Pa": ("inverse_pressure", 1.0), "1/GPa": ("inverse_pressure", 1e-09),
    "s": ("time", 1.0), "ms": ("time", 0.001), "us": ("time", 1e-06), "m/s": ("velocity", 1.0),
    "N*m/rad": ("torsional_stiffness", 1.0), "lbf*in/rad": ("torsional_stiffness", 0.11298482902761671),
    "N*m*s/rad": ("rotational_damping", 1.0),
}
#: offset temperatures: name -> (scale, offset) to kelvin as pint converts them (degF = 5/9 K, offset 233.15 + 200/9)
OFFSET_UNITS = {"degC": (1.0, 273.15), "degF": (5 / 9, 233.15 + 200 / 9)}


def _fast_to_si(magnitude: float, unit: str, dimension: str) -> float | None:
    """The SI value of a :data:`FAST_UNITS` or :data:`OFFSET_UNITS` unit read as ``dimension``, or None (pint then
    converts it, and words any error)."""
    key = re.sub(r"\s*([*/])\s*", r"\1", unit)
    if key in OFFSET_UNITS:
        scale, offset = OFFSET_UNITS[key]
        return magnitude * scale + offset if dimension == "temperature" else None
    known, factor = FAST_UNITS.get(key, (None, 0.0))
    return magnitude * factor if known == dimension else None


@lru_cache(maxsize=1)
def registry():
    """The pint unit registry (built on first use: importing pint and its definitions costs ~0.2 s)."""
    import pint

    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    ureg.define("diametral_pitch_unit = 1 / inch")
    ureg.define("rev = revolution")
    return ureg


@lru_cache(maxsize=None)
def _parse_unit(unit: str):
    return registry().parse_units(unit)


def to_si(value: object, dimension: str, field: str) -> float:
    """Convert a model-file value to a float in SI units.

    ``value`` is a number (already SI) or a quantity string (see :func:`split_quantity`). Temperatures
    given as bare numbers are kelvin; speeds in a unit without an angle are revolutions per unit time.
    Raises :class:`ModelError` naming ``field`` when the value is not a quantity of ``dimension`` or
    is not finite (also after the conversion: ``"1e300 lbf*in"``).
    """
    if dimension not in DIMENSIONS:
        raise KeyError(dimension)
    expected = DIMENSIONS[dimension][1]
    if isinstance(value, bool):
        raise ModelError(f"{field} = {value!r} is a boolean; expected {expected}.")
    if isinstance(value, (int, float)):
        try:
            result = float(value)
        except OverflowError:
            result = math.inf
    elif isinstance(value, str):
        result = _string_to_si(value, dimension, field, expected)
    else:
        raise ModelError(f"{field} = {value!r} is not a number or a quantity string; expected {expected}.")
    if not math.isfinite(result):
        shown = value if not isinstance(value, int) else f"an integer of {len(str(abs(value)))} digits"
        raise ModelError(f"{field} = {shown!r} is not finite in SI units; expected {expected}.")
    return result


def _string_to_si(text: str, dimension: str, field: str, expected: str) -> float:
    magnitude, unit = split_quantity(text, field, expected)
    if not unit:
        if dimension == "dimensionless":
            return magnitude
        raise ModelError(f"{field} = {text!r} is a string without a unit; expected {expected} "
                         "(or a bare number, which is read as SI).")
    fast = _fast_to_si(magnitude, unit, dimension)
    if fast is not None:
        return fast
    import pint

    ureg = registry()
    try:
        units = _parse_unit(unit)
    except pint.UndefinedUnitError as exc:
        names = ", ".join(repr(n) for n in getattr(exc, "unit_names", ()) or (unit,))
        raise ModelError(f"{field} = {text!r}: unknown unit {names}; expected {expected}.") from None
    except Exception as exc:  # pint raises several unrelated types on bad unit text
        raise ModelError(f"{field} = {text!r}: the unit {unit!r} cannot be read ({exc}); "
                         f"expected {expected}.") from None
    si = DIMENSIONS[dimension][0]
    quantity = ureg.Quantity(magnitude, units)
    try:
        result = float(quantity.to(_parse_unit(si) if si else ureg.dimensionless).magnitude)
    except pint.DimensionalityError:
        raise ModelError(f"{field} = {text!r} has units of {quantity.dimensionality}; expected {expected}.") from None
    except OverflowError:
        return math.inf
    if dimension == "speed" and "radian" not in str(quantity.to_root_units().units):
        result *= 2.0 * math.pi  # a rotational frequency: revolutions per unit time
    return result
