"""User mistakes on the command line: one ``gearmj: error: ...`` line on stderr, exit status 2, nothing on
stdout, no traceback (README "Commands", DESIGN.md CLI contract)."""

from __future__ import annotations

import pytest

from gearmj.cli import main
from conftest import model_path

SPUR = str(model_path("nasa_art_spur"))
RECT = ["--set", 'stiffness.method="rectangular"']


def exit_status(argv: list[str]) -> int:
    """``main(argv)``, with argparse's usage exits turned into their status."""
    try:
        return main(argv)
    except SystemExit as exc:
        return int(exc.code)


def assert_one_error_line(capsys, argv: list[str]) -> str:
    assert exit_status(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gearmj: error: "), captured.err
    return lines[0]


MISTAKES = {
    "missing model file": ["info", "models/no_such_model.toml"],
    "--set without =": ["run", SPUR, "--set", "operating.torque"],
    "misspelled engine": ["run", SPUR, "--engine", "mujo"],
    "misspelled stiffness method": ["stiffness", SPUR, "--method", "fem"],
    "misspelled command": ["frobnicate", SPUR],
    "negative cycles, MuJoCo": ["run", SPUR, "--engine", "mujoco", "--cycles", "-3"],
    "zero steps, compare": ["compare", SPUR, "--steps", "0"],
    "zero cycle points": ["info", SPUR, "--cycle-points", "0"],
    "zero harmonics": ["sweep", SPUR, "--torque", "300:900:2", "--harmonics", "0"],
    "sweep A > B": ["sweep", SPUR, "--torque", "900:300:5"],
    "sweep N = 0": ["sweep", SPUR, "--torque", "300:900:0"],
    "sweep without N": ["sweep", SPUR, "--torque", "300:900"],
    "sweep to zero speed": ["sweep", SPUR, "--speed", "0:600:2 rpm"],
    "sweep to negative mu": ["sweep", SPUR, "--mu=-0.1:0.3:3"],
    "stiffness sweep A > B": ["stiffness", SPUR, "--torque", "900:300:5"],
    "stiffness sweep N = 1": ["stiffness", SPUR, "--torque", "300:900:1"],
    "stability ratio A > B": ["stability", SPUR, "--ratio", "2.5:1.5:11"],
    "train file to a pair command": ["stiffness", str(model_path("two_stage_drivetrain"))],
    "unknown mesh of a train": ["friction", str(model_path("two_stage_drivetrain")), "--mesh", "stage3"],
    # the range checks of every train part (they used to run for the drive table only)
    "bearing damping ratio above 1": ["info", str(model_path("two_stage_drivetrain")), "--set",
                                      "bearing.input.damping_ratio=1.5"],
    "negative shaft damping ratio": ["info", str(model_path("two_stage_drivetrain")), "--set",
                                     "shaft.input.torsional_damping_ratio=-0.1"],
    "MuJoCo option on the lumped engine": ["run", SPUR, "--engine", "lumped", "--phase", "actual"],
    "lumped option on MuJoCo": ["run", SPUR, "--engine", "mujoco", "--method", "time"],
    "SDOF on MuJoCo": ["run", SPUR, "--engine", "mujoco", "--dof", "1"],
}


def test_helical_dof_on_a_spur_pair_names_the_helix_angle(capsys):
    """``stability --dof 12`` on a spur pair used to report "operating.speed = nan" (NaN slice stiffness)."""
    for command in (["stability", SPUR, "--dof", "12"], ["run", SPUR, "--dof", "12"]):
        assert "pair.helix_angle" in assert_one_error_line(capsys, command)


@pytest.mark.parametrize("argv", MISTAKES.values(), ids=MISTAKES.keys())
def test_mistake_gives_one_error_line(capsys, argv):
    assert_one_error_line(capsys, argv)


def test_model_file_that_is_a_directory_or_empty(capsys, tmp_path):
    for command in ("info", "run", "noise"):
        assert str(tmp_path) in assert_one_error_line(capsys, [command, str(tmp_path)])
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert "pinion" in assert_one_error_line(capsys, ["stiffness", str(empty)])


def test_unwritable_outputs(capsys, tmp_path):
    """Output paths that are directories or lie under a missing directory name the path."""
    directory = str(tmp_path)
    assert directory in assert_one_error_line(capsys, ["stiffness", SPUR, *RECT, "--save-table", directory])
    missing = str(tmp_path / "missing" / "k.png")
    assert missing in assert_one_error_line(capsys, ["friction", SPUR, *RECT, "--speed-points", "2", "--plot", missing])
    assert directory in assert_one_error_line(capsys, ["scene", SPUR, "-o", directory])


def test_sweep_rejects_the_out_of_range_end_by_its_model_field(capsys):
    """The model's own range check applies to the swept values: the error names the model field."""
    assert "operating.speed" in assert_one_error_line(capsys, ["sweep", SPUR, "--speed", "0:600:2 rpm"])
    assert "friction.mu" in assert_one_error_line(capsys, ["sweep", SPUR, "--mu=-0.1:0.3:3"])
