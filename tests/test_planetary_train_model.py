"""Planetary sets in train files: loading, kinematics and static torques from tooth counts (Willis), the common
period with a parallel stage, ``gearmj info``, and one-line errors naming the part for sets that cannot be built."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gearmj import ModelError
from gearmj.cli import main
from gearmj.model.loader import load_train
from gearmj.system import compile_system
from gearmj.system.period import common_period

from conftest import MODELS

SET = MODELS / "planetary_set.toml"
TWO = MODELS / "planetary_two_stage.toml"


def test_set_kinematics_and_torques_from_the_tooth_counts():
    """Ring held: w_c = w_s z_s / (z_s + z_r) in the sun's sense, the carrier's load T_s (1 + z_r / z_s); the
    two-stage train's output turns at w_s z_s / (z_s + z_r) z_p2 / z_g2 against the input, with the spur stage's
    pinion torque the carrier's."""
    train = load_train(SET)
    part = train.planetary["stage"]
    assert part.members["carrier"].speed == pytest.approx(train.drive.speed * 28 / 108, rel=1e-12)
    assert train.shafts["output"].spin == train.shafts["input"].spin
    assert train.loads["output"].torque == pytest.approx(200.0 * 108 / 28, rel=1e-12)
    two = load_train(TWO)
    assert two.shafts["output"].speed == pytest.approx(two.drive.speed * 28 / 108 * 20 / 57, rel=1e-12)
    assert two.shafts["output"].spin == -two.shafts["input"].spin
    assert two.meshes["stage2"].pair.operating.torque == pytest.approx(200.0 * 108 / 28, rel=1e-12)
    assert two.loads["wheels"].torque == pytest.approx(200.0 * 108 / 28 * 57 / 20, rel=1e-12)


def test_star_set_turns_its_ring_against_the_sun():
    """Carrier held: w_r = -w_s z_s / z_r, the ring's load T_s z_r / z_s."""
    text = SET.read_text().replace('fixed = true\ntorsional_stiffness = "1.890625e7 N*m/rad"', 'shaft = "output"')
    text = text.replace('[planetary.stage.carrier]\nshaft = "output"', '[planetary.stage.carrier]\nfixed = true')
    star = load_train(_write(text))
    assert star.shafts["output"].speed == pytest.approx(star.drive.speed * 28 / 80, rel=1e-12)
    assert star.shafts["output"].spin == -star.shafts["input"].spin
    assert star.loads["output"].torque == pytest.approx(200.0 * 80 / 28, rel=1e-12)


def test_common_period_of_a_set_and_a_parallel_stage():
    """The set meshes at z_s z_r / (z_s + z_r) f_sun in the carrier frame, the spur stage at z_p2 f_carrier: their
    ratio z_r / z_p2 = 80 / 20 = 4, so the common period is one spur cycle (four set cycles)."""
    system = compile_system(load_train(TWO))
    assert system.period.cycles == (1,) + (4,) * 8
    assert system.period.period == pytest.approx(system.meshes[0].period, rel=1e-12)
    assert system.meshes[1].period == pytest.approx(1 / (28 * 80 / 108 * 50), rel=1e-12)


def test_info_lists_the_set(capsys):
    """``gearmj info --json``: the set's tooth counts, arrangement, ratio 1 + z_r / z_s, the carrier-frame mesh
    frequency z_s z_r / (z_s + z_r) f_sun, the contact ratios and Parker & Lin's phases (in phase: z_s / N = 7; the
    ring-sun phase 0.1992, phase A's traced-involute value for 28/26/80)."""
    assert main(["info", str(SET), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    (entry,) = payload["planetary"]
    assert (entry["sun_teeth"], entry["planet_teeth"], entry["ring_teeth"], entry["planets"]) == (28, 26, 80, 4)
    assert (entry["fixed"], entry["output"]) == ("ring", "carrier")
    assert entry["ratio"] == pytest.approx(108 / 28, rel=1e-12)
    assert entry["mesh_frequency_hz"] == pytest.approx(28 * 80 / 108 * 50, rel=1e-12)
    assert entry["sun_mesh_phases"] == [0.0] * 4
    assert entry["ring_sun_phase"] == pytest.approx(0.1992, abs=5e-5)
    assert entry["ring_mesh_phases"] == pytest.approx([entry["ring_sun_phase"]] * 4, abs=1e-12)
    assert entry["sun_excitation"] == ["rotational"] * 5
    assert 1 < entry["sun_mesh"]["contact_ratio"] < entry["ring_mesh"]["contact_ratio"] < 2
    assert payload["shafts"][0]["gears"] == ["stage.sun"]


@pytest.mark.slow
def test_bundled_set_runs_and_compares_in_both_engines(capsys):
    """``gearmj run`` (lumped shooting, MuJoCo with the carrier body carrying the planets) and ``gearmj compare`` on
    the bundled set. Theory (independent of the code): the set is in phase (z_s / N = 7), so every planet's two meshes
    respond identically (1e-9) and by Parker's rule no mesh order loads the sun's translation (the sun's bearing force
    harmonics < 1e-9 of the mesh forces'). Consistency (not physics): MuJoCo's exact multibody dynamics against the
    lumped linearisation within 2e-2 (measured 8.3e-3, the pins' tangential load; time histories 6.5e-3), with
    the note saying why."""
    payloads = {}
    for engine in ("lumped", "mujoco"):
        assert main(["run", "planetary_set", "--engine", engine, "--json"]) == 0
        payloads[engine] = json.loads(capsys.readouterr().out)
        harmonics = payloads[engine]["harmonics"]
        for kind in ("sun", "ring"):
            first = np.array(harmonics[f"stage_{kind}_planet1"][f"stage_{kind}_planet1_dte_m"])
            for n in (2, 3, 4):
                other = np.array(harmonics[f"stage_{kind}_planet{n}"][f"stage_{kind}_planet{n}_dte_m"])
                np.testing.assert_allclose(other, first, rtol=0, atol=1e-9 * first.max())
        mesh = harmonics["stage_sun_planet1"]
        if engine == "lumped":
            scale = max(max(mesh[f"stage_sun_planet1_normal_{i}_n"]) for i in (0, 1))
            assert max(max(mesh["stage_sun_fx_n"]), max(mesh["stage_sun_fy_n"])) < 1e-9 * scale
        assert not payloads[engine]["warnings"]
    assert payloads["mujoco"]["compiled_callback"]
    assert main(["compare", "planetary_set", "--json"]) == 0
    compared = json.loads(capsys.readouterr().out)
    assert compared["max_relative_difference"] < 2e-2
    # dimensionless, floored like the spectra: the ring's bearing force vanishes by the phasing (5e-12 N) and its
    # round-off no longer divides by its own peak-to-peak (was 263; measured 6.5e-3)
    assert compared["max_time_history_difference"] < 2e-2
    assert "Lin & Parker's linearisation" in compared["note"]


def _write(text: str, name: str = "variant.toml"):
    import tempfile
    from pathlib import Path

    path = Path(tempfile.mkdtemp(prefix="gearmj-planetary-")) / name
    path.write_text(text)
    return path


BASE = SET.read_text()
BROKEN = {
    "equal spacing impossible": (["planetary.stage.planets=5"], BASE,
                                 "planetary.stage: planets = 5 cannot be equally spaced"),
    "two members held": (["planetary.stage.carrier.fixed=true"], BASE.replace('[planetary.stage.carrier]\nshaft = '
                                                                              '"output"', '[planetary.stage.carrier]'),
                         "planetary.stage: ring and carrier are held"),
    "sun and ring held": (["planetary.stage.sun.fixed=true"], BASE.replace('shaft = "input"\nteeth = 28',
                                                                           'teeth = 28'),
                          "planetary.stage: sun and ring are held"),
    "helical set without pin stiffnesses": (['planetary.stage.helix_angle="15 deg"'], BASE,
                                            "planetary.stage.planet.axial_stiffness = None: a helical set needs it"),
    "no member held": (["planetary.stage.ring.fixed=false", 'planetary.stage.ring.shaft="input"'], BASE,
                       "planetary.stage: no member is held"),
    "pin errors of the wrong length": (['planetary.stage.planet.tangential_pin_errors=["5 um"]'], BASE,
                                       "planetary.stage.planet.tangential_pin_errors has 1 values; the set has 4"),
    "ring table stiffness": (['stiffness.method="table"'], BASE, "planetary.stage: stiffness.method = 'table'"),
    "unknown member key": (["planetary.stage.sun.teth=28"], BASE, "did you mean 'planetary.stage.sun.teeth'"),
    "interference": (["planetary.stage.ring.teeth=60", "planetary.stage.planet.teeth=16"], BASE,
                     "planetary.stage"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_sets_that_cannot_be_built_give_one_error_naming_the_part(case, capsys):
    overrides, text, message = BROKEN[case]
    path = _write(text)
    with pytest.raises(ModelError, match=None) as error:
        load_train(path, overrides)
    assert message in str(error.value) and "\n" not in str(error.value)
    argv = ["info", str(path)] + [item for o in overrides for item in ("--set", o)]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.startswith("gearmj: error: ") and "Traceback" not in captured.err


def test_options_the_set_does_not_take_are_refused():
    """A torsional (dof 1) model would need rigid pins; a speed-holding drive with a turning carrier would damp the
    rigid rotation the carrier frame holds; the actual mesh phase has no meaning in the carrier frame."""
    from gearmj.mj.runner import check_actual_phase

    train = load_train(SET)
    with pytest.raises(ModelError, match="solver.dof = 1: the planetary set 'stage'"):
        compile_system(train, 1)
    with pytest.raises(ModelError, match="speed drive or a speed-dependent load with a turning carrier"):
        compile_system(load_train(TWO, ['drive.type="speed"']))
    with pytest.raises(ModelError, match="phase = 'actual' is not available with a planetary set"):
        check_actual_phase(compile_system(train), "actual")
    assert math.isfinite(common_period(train, train.planetary["stage"].mesh_period).period)
