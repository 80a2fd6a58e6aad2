"""The unit fast path (issue 18: start-up without pint) against pint, the reference it replaces.

Consistency checks against pint (an independent implementation of the unit definitions): every name of
``FAST_UNITS`` has pint's factor and dimension, every quantity string of every bundled model, example, plan and
test file converts to the same SI value by the fast path and by pint, and whatever the fast path does not know
goes to pint with pint's errors. The absolute factors are checked against NIST SP 811 in test_input_reading.py.
"""

from __future__ import annotations

import math
import tomllib

import pytest

from gearmj.errors import ModelError
from gearmj.units import (DIMENSIONS, FAST_UNITS, OFFSET_UNITS, _fast_to_si, registry, split_quantity,
                          to_si)
from conftest import ROOT

#: pint's base dimensions in the order of FAST_UNITS' exponents (radian is dimensionless in pint)
PINT_DIMENSIONS = ("[length]", "[mass]", "[time]", "[temperature]")


def pint_si(magnitude: float, unit: str, dimension: str) -> float:
    """The conversion of gearmj.units without the fast path: pint's, with the rotational-frequency rule."""
    ureg = registry()
    quantity = ureg.Quantity(magnitude, ureg.parse_units(unit))
    si = DIMENSIONS[dimension][0]
    result = float(quantity.to(ureg.parse_units(si) if si else ureg.dimensionless).magnitude)
    if dimension == "speed" and "radian" not in str(quantity.to_root_units().units):
        result *= 2.0 * math.pi
    return result


@pytest.mark.parametrize("name", sorted(FAST_UNITS))
def test_every_fast_unit_has_pints_factor_and_dimension(name):
    factor, exponents = FAST_UNITS[name]
    ureg = registry()
    root = ureg.Quantity(1.0, ureg.parse_units(name)).to_base_units()
    assert root.magnitude == pytest.approx(factor, rel=1e-15, abs=0)
    assert tuple(root.dimensionality.get(d, 0) for d in PINT_DIMENSIONS) == exponents[:4]
    assert dict(root.units._units).get("radian", 0) == exponents[4]


def bundled_quantities() -> list[tuple[str, str]]:
    """(file, quantity string) of every string with a unit in the TOML files of the repository."""
    found = []

    def walk(value, where):
        if isinstance(value, dict):
            for item in value.values():
                walk(item, where)
        elif isinstance(value, list):
            for item in value:
                walk(item, where)
        elif isinstance(value, str):
            try:
                magnitude, unit = split_quantity(value, "", "")
            except ModelError:
                return
            if unit:
                found.append((where, value))

    for folder in ("models", "examples", "plans", "tests"):
        for path in sorted((ROOT / folder).rglob("*.toml")):
            walk(tomllib.loads(path.read_text()), path.relative_to(ROOT).as_posix())
    return found


def test_every_unit_of_the_bundled_files_takes_the_fast_path_and_agrees_with_pint():
    """Each quantity string against pint in every dimension the fast path reads it as (an angle is also
    dimensionless, a rotational frequency a speed)."""
    quantities = bundled_quantities()
    assert len(quantities) > 300
    for where, text in quantities:
        magnitude, unit = split_quantity(text, "", "")
        read = {d: _fast_to_si(magnitude, unit, d) for d in DIMENSIONS}
        read = {d: value for d, value in read.items() if value is not None}
        assert read, (where, text)
        for dimension, fast in read.items():
            assert fast == pytest.approx(pint_si(magnitude, unit, dimension), rel=1e-15), (where, text, dimension)


@pytest.mark.parametrize(("text", "dimension"), [
    ("3000 1/min", "speed"), ("50 Hz", "speed"), ("20 deg/s", "speed"), ("3 N*m/deg", "torsional_stiffness"),
    ("2 lbf*s^2/in", "mass"), ("7.3e-4 lbf s^2 / in^4", "density"), ("25 cSt", "kinematic_viscosity"),
    ("1.5 ft", "length"), ("140 degF", "temperature"), ("60 degC", "temperature"), ("300 K", "temperature"),
    ("12 us", "time"), ("0.2 kN/mm", "stiffness"), ("210 GPa", "pressure"), ("8 1/in", "inverse_length"),
])
def test_compound_and_offset_units_agree_with_pint(text, dimension):
    magnitude, unit = split_quantity(text, "", "")
    assert to_si(text, dimension, "x") == pytest.approx(pint_si(magnitude, unit, dimension), rel=1e-15)


def test_other_units_and_wrong_dimensions_go_to_pint():
    assert to_si("2 yard", "length", "x") == pytest.approx(2 * 0.9144, rel=1e-12)
    assert to_si("2 mile", "length", "x") == pytest.approx(2 * 1609.344, rel=1e-12)
    with pytest.raises(ModelError, match="has units of"):
        to_si("3 lbf", "length", "pair.face_width")
    with pytest.raises(ModelError, match="unknown unit"):
        to_si("3 blorp", "length", "pair.face_width")
    with pytest.raises(ModelError, match="has units of"):
        to_si("140 degF", "length", "x")
