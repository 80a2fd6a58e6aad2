"""The unit fast path (issue 18: start-up without pint) against pint, the reference it replaces.

Consistency checks against pint: every entry of ``FAST_UNITS`` is pint's own conversion factor (bit for bit, so a
model reads the same numbers with or without pint), every quantity string of every bundled model, example, plan and
test file converts to the same float by the fast path as by pint and takes the fast path, and whatever the fast path
does not know goes to pint with pint's errors. The factors themselves are checked against NIST SP 811 in
test_input_reading.py.
"""

from __future__ import annotations

import math
import tomllib

import pytest

from gearmj.errors import ModelError
from gearmj.units import DIMENSIONS, FAST_UNITS, OFFSET_UNITS, _fast_to_si, registry, split_quantity, to_si
from conftest import ROOT


def pint_si(magnitude: float, unit: str, dimension: str) -> float:
    """The conversion of gearmj.units without the fast path: pint's, with the rotational-frequency rule."""
    ureg = registry()
    quantity = ureg.Quantity(magnitude, ureg.parse_units(unit))
    si = DIMENSIONS[dimension][0]
    result = float(quantity.to(ureg.parse_units(si) if si else ureg.dimensionless).magnitude)
    if dimension == "speed" and "radian" not in str(quantity.to_root_units().units):
        result *= 2.0 * math.pi
    return result


@pytest.mark.parametrize("unit", sorted(FAST_UNITS))
def test_every_fast_unit_converts_as_pint_bit_for_bit(unit):
    dimension, _ = FAST_UNITS[unit]
    for magnitude in (1.0, 0.1, 1234.5, -3.7e-5):
        assert _fast_to_si(magnitude, unit, dimension) == pint_si(magnitude, unit, dimension)


@pytest.mark.parametrize("unit", sorted(OFFSET_UNITS))
def test_offset_temperatures_convert_as_pint_bit_for_bit(unit):
    for magnitude in (140.0, -40.0, 0.0, 99.9):
        assert _fast_to_si(magnitude, unit, "temperature") == pint_si(magnitude, unit, "temperature")


def bundled_quantities() -> list[tuple[str, str, str]]:
    """(file, key, quantity string) of every string with a unit in the TOML files of the repository."""
    found = []

    def walk(value, where, key):
        if isinstance(value, dict):
            for name, item in value.items():
                walk(item, where, f"{key}.{name}" if key else name)
        elif isinstance(value, list):
            for item in value:
                walk(item, where, key)
        elif isinstance(value, str):
            try:
                _, unit = split_quantity(value, key, "")
            except ModelError:
                return
            if unit:
                found.append((where, key, value))

    for folder in ("models", "examples", "plans", "tests"):
        for path in sorted((ROOT / folder).rglob("*.toml")):
            walk(tomllib.loads(path.read_text()), path.relative_to(ROOT).as_posix(), "")
    return found


def test_every_unit_of_the_bundled_files_takes_the_fast_path_and_reads_as_pint():
    """Each quantity string in the dimension of its unit's entry: the same float as pint."""
    quantities = bundled_quantities()
    assert len(quantities) > 300
    for where, key, text in quantities:
        magnitude, unit = split_quantity(text, key, "")
        dimension = "temperature" if unit in OFFSET_UNITS else FAST_UNITS.get(unit, (None,))[0]
        assert dimension is not None, f"{where}: {key} = {text!r} is not on the fast path"
        assert _fast_to_si(magnitude, unit, dimension) == pint_si(magnitude, unit, dimension), (where, key, text)


def test_other_units_and_wrong_dimensions_go_to_pint():
    assert to_si("2 yard", "length", "x") == pytest.approx(2 * 0.9144, rel=1e-12)
    assert to_si("3000 1/min", "speed", "x") == pytest.approx(100 * math.pi, rel=1e-12)
    assert to_si("7.3e-4 lbf s^2 / in^4", "density", "x") == pint_si(7.3e-4, "lbf*s**2/in**4", "density")
    with pytest.raises(ModelError, match="has units of"):
        to_si("3 lbf", "length", "pair.face_width")
    with pytest.raises(ModelError, match="unknown unit"):
        to_si("3 blorp", "length", "pair.face_width")
    with pytest.raises(ModelError, match="has units of"):
        to_si("140 degF", "length", "x")
