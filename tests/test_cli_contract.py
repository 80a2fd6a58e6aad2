"""DESIGN.md CLI contract details the command tests do not cover: A:B:N ranges (units, plain SI numbers),
warnings on stderr as ``gearmj: warning:`` lines while --json keeps stdout to one JSON object, and the
transient warning of a short time integration."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gearmj.cli import main
from gearmj.cli.common import parse_range
from conftest import model_path

SPUR = str(model_path("nasa_art_spur"))
HELICAL = str(model_path("nasa_art_helical"))
LBF_IN = 4.4482216152605 * 0.0254  # N m per lbf*in, exact by definition


def test_range_units_on_both_ends_after_n_or_none():
    per_end = parse_range("100 lbf*in:900 lbf*in:9", "torque", "--torque")
    after_n = parse_range("100:900:9 lbf*in", "torque", "--torque")
    assert np.allclose(per_end, after_n, rtol=1e-14)
    assert per_end == pytest.approx(np.arange(100, 901, 100) * LBF_IN, rel=1e-12)
    assert parse_range("300:900:3", "torque", "--torque") == pytest.approx([300, 600, 900], rel=1e-15)
    assert parse_range("500:6000:2 rpm", "speed", "--speed") == pytest.approx(
        [500 * np.pi / 30, 6000 * np.pi / 30], rel=1e-12)
    assert parse_range("0.1:0.1:1", "dimensionless", "--mu") == pytest.approx([0.1])


def test_plain_si_sweep_equals_the_same_sweep_in_units(capsys):
    outputs = []
    for text in ("56.49:113:2", "56.49 N*m:113 N*m:2", "0.05649:0.113:2 kN*m"):
        assert main(["sweep", SPUR, "--set", 'stiffness.method="rectangular"', "--dof", "1",
                     "--torque", text, "--json"]) == 0
        outputs.append(json.loads(capsys.readouterr().out))
    for other in outputs[1:]:
        assert other["values"] == pytest.approx(outputs[0]["values"], rel=1e-12)
        assert np.allclose(other["harmonics"]["dte_m"], outputs[0]["harmonics"]["dte_m"], rtol=1e-10, atol=0)


def test_library_warnings_are_gearmj_warning_lines_and_json_stays_alone(capsys):
    """A helical model in ``gearmj friction`` warns (transverse-section stiffness) from the library."""
    assert main(["friction", HELICAL, "--speed-points", "2", "--json"]) == 0
    captured = capsys.readouterr()
    assert captured.out.count("\n") == 1 and isinstance(json.loads(captured.out), dict)
    lines = captured.err.strip().splitlines()
    assert lines and all(line.startswith("gearmj: warning: ") for line in lines), captured.err
    assert "transverse section" in captured.err


@pytest.mark.parametrize("cycles, warned", [(3, True), (60, False)])
def test_time_integration_warns_while_the_transient_lasts(capsys, cycles, warned):
    """From the static deflection the last two of 3 periods still differ (ζ = 2 %); after 60 they agree."""
    assert main(["run", SPUR, "--set", 'stiffness.method="rectangular"', "--dof", "1", "--method", "time",
                 "--cycles", str(cycles), "--json"]) == 0
    captured = capsys.readouterr()
    payload = json.loads(captured.out)
    transient = [w for w in payload["warnings"] if "transient has not died out" in w]
    assert bool(transient) == warned
    assert ("transient has not died out" in captured.err) == warned


def test_units_and_labels_follow_the_output_names_and_the_swept_axis():
    from gearmj.analysis.quantities import describe, engineering_unit, unit_of
    from gearmj.analysis.sweeps import AXIS_UNITS

    assert [unit_of(n) for n in ("dte_m", "fpbz_n", "twist_rad", "normal_0_n", "k_n_per_m", "motor_servo_n_m")] == \
        ["m", "N", "rad", "N", "N/m", "N m"]
    assert describe("fpbx_n") == "pinion bearing force, LOA" and describe("yg_m") == "gear displacement, OLOA"
    assert describe("stage1_normal_0_n") == "normal load, pair #0, mesh stage1"
    assert describe("input_bearing_fy_n") == "input_bearing bearing force, y"
    assert engineering_unit("m", [3e-6]) == ("µm", 1e6) and engineering_unit("N", [2500.0]) == ("kN", 1e-3)
    assert engineering_unit("N/m", [5e8]) == ("N/µm", 1e-6)
    _, _, unit, factor = AXIS_UNITS["speed"]
    assert unit == "rpm" and 2 * np.pi * factor == pytest.approx(60.0, rel=1e-15)


def test_sweep_table_shows_the_swept_value_in_rpm(capsys):
    """The text table of a speed sweep is in rpm (JSON stays SI, rad/s)."""
    argv = ["sweep", SPUR, "--set", 'stiffness.method="rectangular"', "--dof", "1", "--speed", "500:1000:2 rpm"]
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:2] == ["speed", "(rpm)"]
    assert [float(line.split()[0]) for line in lines[1:]] == pytest.approx([500.0, 1000.0], rel=1e-12)
    assert main(argv + ["--json"]) == 0
    assert json.loads(capsys.readouterr().out)["values"] == pytest.approx([500 * np.pi / 30, 1000 * np.pi / 30])


def test_a_repeated_library_warning_is_printed_once(capsys):
    """``gearmj noise`` analyses the pair twice (with friction and µ = 0); the helical transverse-section
    warning of each analysis appears once."""
    assert main(["noise", HELICAL, "--no-substitute", "--orders", "1", "--json"]) == 0
    err = capsys.readouterr().err
    assert err.count("transverse section") == 1 and err.startswith("gearmj: warning: ")


def test_cycles_given_to_a_shooting_run_is_reported_unused(capsys):
    """Shooting finds the orbit itself: ``--cycles`` changes nothing and the run says so."""
    base = ["run", SPUR, "--set", 'stiffness.method="rectangular"', "--dof", "1", "--method", "shooting", "--json"]
    assert main(base) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(base + ["--cycles", "7"]) == 0
    captured = capsys.readouterr()
    given = json.loads(captured.out)
    assert given["harmonics"] == plain["harmonics"]
    assert "cycles = 7 is not used" in captured.err
