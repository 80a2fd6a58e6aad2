"""Helical planetary sets in train files: ``gearmj info`` against closed forms, ``gearmj run`` of the bundled
``planetary_helical`` against the periodic momentum balance and Parker's phasing rule, and the refusals."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gearmj.cli import main
from gearmj.errors import ModelError
from gearmj.model.loader import load_train
from gearmj.studies.run import RunOptions, run

from conftest import MODELS

HELICAL = MODELS / "planetary_helical.toml"
#: the bundled set: normal module 2 mm, 20 deg normal pressure angle and helix, 28 sun teeth, 30 mm face, 4 planets
M_N, ALPHA_N, BETA, Z_S, FACE, TORQUE = 2e-3, math.radians(20.0), math.radians(20.0), 28, 0.03, 200.0


def closed_forms() -> dict:
    """ISO 21771 helical relations: tan alpha_t = tan alpha_n / cos beta, tan beta_b = tan beta cos alpha_t, the sun's
    base radius z m_n cos alpha_t / (2 cos beta), the face contact ratio b sin beta / (pi m_n), the thrust
    T tan beta_b / r_bs."""
    alpha_t = math.atan(math.tan(ALPHA_N) / math.cos(BETA))
    beta_b = math.atan(math.tan(BETA) * math.cos(alpha_t))
    r_bs = Z_S * M_N * math.cos(alpha_t) / (2 * math.cos(BETA))
    return {"beta_b": beta_b, "face": FACE * math.sin(BETA) / (math.pi * M_N), "thrust": TORQUE * math.tan(beta_b) / r_bs}


def test_info_gives_the_helix_against_iso_21771(capsys):
    """Base helix angle, face contact ratio of both meshes and the sun's thrust as ISO 21771 gives them (1e-12)."""
    assert main(["info", str(HELICAL), "--json"]) == 0
    helix = json.loads(capsys.readouterr().out)["planetary"][0]["helix"]
    expected = closed_forms()
    assert math.radians(helix["base_helix_angle_deg"]) == pytest.approx(expected["beta_b"], rel=1e-12)
    for mesh in ("sun", "ring"):
        assert helix["face_contact_ratio"][mesh] == pytest.approx(expected["face"], rel=1e-12)
    assert helix["sun_thrust_n"] == pytest.approx(expected["thrust"], rel=1e-12)
    assert helix["hands"] == {"sun": "left", "planet": "right", "ring": "right"}


@pytest.mark.slow
def test_run_holds_the_mean_thrust_and_parkers_rule():
    """The bundled set, frictionless, shot to its periodic steady state (2 s):

    * the cycle mean of the sun's axial bearing force is T tan(beta_b) / r_bs (the periodic axial momentum of the
      sun and the mean torque balance r_bs cos(beta_b) sum N = T; measured -1.3e-6 and the ring -3.5e-6 through the
      train system, the linearised turning frame; the six-DOF model's own run, retired, had -4.9e-6 and -1.3e-5;
      MuJoCo's exact frame 1.3e-9; asserted 1e-5);
    * the teeth are in phase (28 z_s / 4 integer): every harmonic excites only rotational-axial modes, so the sun's,
      ring's and carrier's in-plane bearing forces and tilting moments cancel (Parker 2000, in three dimensions:
      Eritenel & Parker 2009) to < 1e-9 of the sun's axial force, while the axial ones do not."""
    train = load_train(HELICAL, ["friction.mu=0.0"])
    result = run(train, "lumped", RunOptions())
    thrust = closed_forms()["thrust"]
    assert result.outputs["stage_sun_fz_n"].mean() == pytest.approx(thrust, rel=1e-5)
    assert result.outputs["stage_ring_fz_n"].mean() == pytest.approx(-thrust, rel=1e-5)
    table = result.harmonics["stage_sun_planet1"]
    axial = np.abs(table["stage_sun_fz_n"]).max()
    assert axial > 1.0
    for member in ("sun", "ring", "carrier"):
        for name in ("fx_n", "fy_n", "mx_nm", "my_nm"):
            key = f"stage_{member}_{name}"
            if key in table:
                assert np.abs(table[key]).max() < 1e-9 * axial, key
    # the soft pins' tilt lets part of every face pull (tests/test_planetary_helical_faces.py): the only warning
    assert result.max_floquet_multiplier < 1.0 and [w.split(':')[0] for w in result.warnings] == ['face separation']


@pytest.mark.parametrize("setting, message", [
    (['planetary.stage.sun_hand="right"'], "sun_hand = 'right' and planet_hand = 'right'"),
    (['planetary.stage.ring_hand="left"'], "ring_hand = 'left' and planet_hand = 'right'"),
    (['planetary.stage.helix_angle="-20 deg"'], "give the angle positive"),
    (['planetary.stage.helix_angle="60 deg"'], r"outside \(0, 45\] deg"),
])
def test_inconsistent_helical_files_are_refused(setting, message):
    with pytest.raises(ModelError, match=message):
        load_train(HELICAL, setting)


def test_what_a_helical_set_does_not_run_is_refused(capsys):
    """Another dof than 12 is refused with one sentence, exit 2 (scenes: tests/test_mj_planetary_scene.py)."""
    assert main(["run", str(HELICAL), "--dof", "6"]) == 2
    assert "--dof 6: planetary.stage is a helical set" in capsys.readouterr().err


def arrangement(tmp_path, held: str):
    """The bundled file driven at the carrier with 800 N m at 800 rpm: a step-up stage (ring held, sun out, the set
    running backwards) or, with ``held = "sun"``, an overdrive (sun held, ring out)."""
    text = HELICAL.read_text().replace('[drive]\nshaft = "input"\ntorque = "200 N*m"\nspeed = "3000 rpm"',
                                       '[drive]\nshaft = "output"\ntorque = "800 N*m"\nspeed = "800 rpm"')
    text = text.replace('[load.output]\nshaft = "output"', '[load.out]\nshaft = "input"')
    if held == "sun":
        text = text.replace('[planetary.stage.sun]\nshaft = "input"',
                            '[planetary.stage.sun]\nfixed = true\ntorsional_stiffness = "1e6 N*m/rad"')
        text = text.replace('[planetary.stage.ring]\nfixed = true\ntorsional_stiffness = "1.890625e7 N*m/rad"',
                            '[planetary.stage.ring]\nshaft = "input"')
    path = tmp_path / f"helical_{held}.toml"
    path.write_text(text)
    return path


@pytest.mark.slow
@pytest.mark.parametrize("held", ["ring", "sun"])
def test_carrier_driven_arrangements_carry_the_willis_sun_torque_as_thrust(tmp_path, held):
    """Carrier in at 800 N m (frictionless): the ring-held step-up stage runs the forward set backwards, the sun-held
    overdrive forwards; in both the sun's static torque is Willis' 800 z_s / (z_s + z_r) and its bearing's mean
    axial force T_s tan(beta_b) / r_bs, with the sign of the sun-driven set (the same flanks are loaded). Measured
    through the train system -1.4e-6 (step-up) and 4.6e-6 (sun held): the turning frame's linearisation, as above
    (the six-DOF model's own run, retired: -5.2e-6, 1.7e-5); asserted 2e-5."""
    train = load_train(arrangement(tmp_path, held), ["friction.mu=0.0"])
    part = train.planetary["stage"]
    assert part.pset.operating.direction == (-1 if held == "ring" else 1)
    assert part.pset.operating.sun_torque == pytest.approx(800.0 * Z_S / (Z_S + 80), rel=1e-12)
    result = run(train, "lumped", RunOptions())
    thrust = closed_forms()["thrust"] * part.pset.operating.sun_torque / TORQUE
    assert result.outputs["stage_sun_fz_n"].mean() == pytest.approx(thrust, rel=2e-5)
    assert result.max_floquet_multiplier < 1.0


def test_campbell_of_the_helical_set():
    """``gearmj campbell`` of the bundled helical set through the train system (dof 12: carrier frame, gyroscopic
    tilt terms):

    * the first mesh order is z_s z_r / (z_s + z_r) = 20.7407 sun-shaft orders (Willis; 1e-12);
    * gyroscopic systems (skew G): the degenerate translational-tilting pairs split in proportion to the speed,
      simple modes move at second order: from 1 % to 2 %, 4 % and 8 % of the bundled speed every pair's split
      doubles at each step (measured 2 +- 2.5e-4) and every simple mode's shift from the previous speed quadruples
      (4 +- 5.4e-4; both asserted 1e-3)."""
    from gearmj.studies.campbell import campbell_result

    train = load_train(HELICAL)
    result = campbell_result(train, np.array([0.01, 0.02, 0.04, 0.08]) * train.drive.speed, 1)
    assert result.diagram.orders[0] == pytest.approx(Z_S * 80 / (Z_S + 80), rel=1e-12)
    assert result.labels[0] == "stage mesh order 1" and result.dof == 12
    rest, small, double, quadruple = result.diagram.natural_frequencies_hz
    paired = np.isclose(rest[1:], rest[:-1], rtol=5e-4)  # split 2.8e-4 at 1 %; the closest simple modes 7.8e-4
    pairs = list(np.flatnonzero(paired))
    simple = [i for i in range(rest.size) if not (i > 0 and paired[i - 1]) and not (i < paired.size and paired[i])]
    assert len(pairs) == 12 and len(simple) == rest.size - 24
    for i in pairs:
        split = [f[i + 1] - f[i] for f in (rest, small, double, quadruple)]
        assert split[2] / split[1] == pytest.approx(2.0, rel=1e-3) and split[3] / split[2] == pytest.approx(2.0, rel=1e-3)
    for i in simple:
        assert (quadruple[i] - double[i]) / (double[i] - small[i]) == pytest.approx(4.0, rel=1e-3)
