"""Plausibility ranges of ``[<gear>.errors]`` (gearmj.model.limits.ERRORS): one ModelError naming field, value, range.

Regression/contract tests (no physics): the bounds come from ISO 1328-1:2013 formulae at class 11 for a 10 m gear
(limits.py says how), a bare number in the wrong unit gets the unit to write, and values inside the ranges load.
"""

from __future__ import annotations

import pytest

from gearmj import ModelError
from gearmj.model.loader import load_model

from conftest import MODELS

SPUR = MODELS / "nasa_art_spur.toml"


@pytest.mark.parametrize("override, message", [
    ("pinion.errors.pitch=[0.002, -0.002" + ", 0" * 23 + "]",
     r"pinion.errors.pitch\[0\] = 2000 um is outside the plausible range \[-500, 500\] um .*write "
     r"pinion.errors.pitch\[0\] = \"0.002 mm\""),
    ("gear.errors.runout=0.003", r"gear.errors.runout = 3000 um is outside the plausible range \[0, 1000\] um"),
    ('gear.errors.runout="-1 um"', r"gear.errors.runout = -1 um is outside the plausible range \[0, 1000\] um"),
    ("gear.errors.runout_phase=90", r"runout_phase = 5156.62 deg is outside .*\[-360, 360\] deg.*\"90 deg\""),
    ("pinion.errors.profile_slope=-8", r"profile_slope = -8e\+06 um is outside .*\[-500, 500\] um.*\"-8 um\""),
    ("pinion.errors.profile_form=0.001", r"profile_form = 1000 um is outside .*\[-500, 500\] um"),
    ("pinion.errors.profile_form_waves=0", r"profile_form_waves = 0 is outside the plausible range \[1, 100\]"),
    ("gear.errors.lead_slope=12", r"gear.errors.lead_slope = 1.2e\+07 um is outside .*\[-500, 500\] um.*\"12 um\""),
    ("gear.errors.misalignment=0.05", r"misalignment = 50 mrad is outside .*\[-10, 10\] mrad.*\"0.05 deg\""),
    ("gear.errors.grade=0", r"gear.errors.grade = 0 is outside the plausible range \[1, 11\]"),
])
def test_implausible_errors_name_the_field_the_value_and_the_range(override, message):
    with pytest.raises(ModelError, match=message):
        load_model(SPUR, [override])


def test_plausible_errors_load():
    model = load_model(SPUR, ['gear.errors.runout="440 um"', 'gear.errors.runout_phase="-350 deg"',
                              'pinion.errors.lead_slope="-0.5 mm"', 'pinion.errors.misalignment="0.5 deg"',
                              "pinion.errors.grade=11", 'pinion.errors.profile_form="20 um"'])
    assert model.gear.errors.runout == pytest.approx(440e-6)
    assert model.pinion.errors.misalignment == pytest.approx(0.5 * 3.141592653589793 / 180)
