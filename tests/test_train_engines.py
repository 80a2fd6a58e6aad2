"""Gear trains in both engines and through the CLI.

Consistency checks (not physics: both engines integrate the same system with the same steps and the same compiled
mesh law, so their agreement proves the two builds -- MJCF bodies, joints, tendons and callback against the lumped
kernel): every bundled train agrees between MuJoCo and the lumped engine to 1e-8. Regression checks: the pair
written as a train gives the pair file's numbers, and the bundled pairs give the numbers of the engines before the
gear-train refactor (tests/data/pair_runs_before_trains.json) to 1e-10.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from gearmj.cli import main
from gearmj.lumped.run import run_lumped
from gearmj.model import load_model
from gearmj.model.loader import load_train
from gearmj.studies import compare

from conftest import MODELS, ROOT, model_path, mujoco_run

TRAINS = ("two_stage_drivetrain", "three_stage_reduction", "nasa_art_spur_train")
GOLDEN = json.loads((ROOT / "tests" / "data" / "pair_runs_before_trains.json").read_text())["runs"]


def relative(a, b) -> float:
    """max |a - b| over the largest |b| of the same output (a spectrum's own scale)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n == "three_stage_reduction" else n
                                  for n in TRAINS])
@pytest.mark.slow
def test_both_engines_agree_on_every_bundled_train(name):
    """Consistency: every output at every mesh order 1-5 of every mesh, and the steady period's time histories;
    measured 1e-11 (pair), 2e-11 (two-stage), 8e-12 (three-stage)."""
    result = compare(load_train(model_path(name)))
    payload, mj, lumped = result.summary, result.mujoco, result.lumped
    assert payload["max_relative_difference"] < 1e-8
    assert payload["max_time_history_difference"] < 1e-8
    assert mj.extra["steps_per_cycle"] == lumped.extra["steps_per_cycle"]
    assert not [w for w in mj.warnings if "no steady state" in w]
    if name != "nasa_art_spur_train":
        meshes = {key.split("/")[0] for key in payload["per_output"]}
        assert meshes == set(load_train(model_path(name)).meshes)


def test_the_pair_written_as_a_train_gives_the_pair_files_numbers():
    pair, train = load_model(model_path("nasa_art_spur")), load_train(model_path("nasa_art_spur_train"))
    for engine in ("lumped", "mujoco"):
        a = run_lumped(pair) if engine == "lumped" else mujoco_run(pair, cycles=4)
        b = run_lumped(train) if engine == "lumped" else mujoco_run(train, cycles=4)
        assert set(a.harmonics) == set(b.harmonics)
        for key in a.harmonics:
            assert relative(b.harmonics[key], a.harmonics[key]) < 1e-10, (engine, key)


@pytest.mark.parametrize("case", sorted(GOLDEN))
def test_pair_numbers_are_those_of_the_engines_before_the_trains(case, capsys):
    """The bundled pairs through the new system layer: every harmonic as before the refactor (measured <= 3e-11)."""
    expected = GOLDEN[case]
    assert main([expected["argv"][0], str(ROOT / expected["argv"][1]), *expected["argv"][2:], "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    for key, values in expected["harmonics"].items():
        assert relative(payload["harmonics"][key], values) < 1e-10, key
    if "max_floquet_multiplier" in expected:
        assert payload["max_floquet_multiplier"] == pytest.approx(expected["max_floquet_multiplier"], rel=1e-10)


def test_lumped_and_mujoco_take_the_same_steps_from_the_static_deflection():
    """Consistency: the transient from the static deflection, every step of 4 cycles of the first mesh, on every
    coordinate of the two-stage train (the rigid rotation, which friction drives, included)."""
    from gearmj.lumped.kernel import kernel_system, propagate
    from gearmj.mj.runner import Simulation
    from gearmj.system import compile_system, static_state

    system = compile_system(load_train(MODELS / "two_stage_drivetrain.toml"))
    steps = 512
    h = system.reference.period / steps
    start = static_state(system)
    lumped = propagate(kernel_system(system), np.concatenate([start.q, start.q_rate])[None, :], np.ones(1),
                       4 * steps, h)[1:, 0, :system.size]
    sim = Simulation(system, steps)
    sim.set_state(start)
    time, qpos, qvel = sim.advance(4 * steps)
    sim.handle.detach()
    oscillation, _ = sim.coordinates(time, qpos, qvel)  # hinge angles minus the nominal rotation
    scale = np.ptp(lumped, axis=0) + 1e-30
    assert np.abs(oscillation - lumped).max(axis=0).max() / scale.max() < 1e-8
    for name in ("stage1_dte_m", "stage2_dte_m"):
        row = system.outputs[name][0]
        assert np.abs(oscillation @ row - lumped @ row).max() < 1e-8 * np.ptp(lumped @ row), name


@pytest.mark.slow
def test_speed_drive_runs_in_both_engines():
    """A servo motor on a coupling damps the rigid rotation (its angle still free): the lumped shooting keeps the
    speed among the periodic states; MuJoCo, started there, stays on the orbit (consistency, 1e-8)."""
    from gearmj.model.resolve import speed_driven

    train = speed_driven(load_train(MODELS / "two_stage_drivetrain.toml"))
    result = compare(train)
    payload, lumped = result.summary, result.lumped
    assert payload["max_relative_difference"] < 1e-8 and payload["max_time_history_difference"] < 1e-8
    assert lumped.max_floquet_multiplier < 1
    # the servo holds the speed: its torque deficit k_v (speed drop) covers the friction loss (a few % of T_in)
    assert 0 < lumped.outputs["motor_servo_n_m"].mean() < 0.1 * train.drive.torque


def test_meshes_without_a_common_period_fall_back_to_time_integration():
    """Tooth counts whose mesh frequencies repeat together only after 1763 first-mesh cycles: the run says so and
    integrates in time; its spectra come from each mesh's own whole periods."""
    train = load_train(MODELS / "three_stage_reduction.toml", ["gear.g1.teeth=41", "gear.g2.teeth=43",
                                                               "solver.cycles=16", "solver.dof=6"])
    result = run_lumped(train)
    assert result.extra["method"] == "time"
    assert any("repeat together only after 1763 cycles" in w for w in result.warnings)
    harmonics = result.mesh_harmonics()
    assert harmonics["stage3"]["stage3_dte_m"][0] > 0 and result.max_floquet_multiplier is None


@pytest.mark.slow
def test_cli_run_compare_sweep_and_scene_of_a_train(tmp_path, capsys):
    path = str(MODELS / "three_stage_reduction.toml")
    assert main(["run", path, "--json", "--dof", "6"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert set(run["harmonics"]) == {"stage1", "stage2a", "stage2b", "stage3"}
    assert len(run["harmonics"]["stage3"]["output_a_fx_n"]) == 10
    assert [m["cycles_per_period"] for m in run["meshes"]] == [4, 2, 2, 1]
    assert main(["sweep", path, "--json", "--dof", "6", "--speed", "1000:1500:2 rpm", "--harmonics", "3"]) == 0
    sweep = json.loads(capsys.readouterr().out)
    assert np.array(sweep["harmonics"]["stage1"]["stage1_dte_m"]).shape == (2, 3)
    assert main(["sweep", path, "--json", "--dof", "6", "--speed", "1500:1500:1 rpm", "--method", "hbm"]) == 0
    hbm = json.loads(capsys.readouterr().out)
    for mesh in ("stage1", "stage3"):  # HBM (40 harmonics of the common period) against shooting: orders 1-3
        a = np.array(hbm["harmonics"][mesh][f"{mesh}_dte_m"][0][:3])
        b = np.array(run["harmonics"][mesh][f"{mesh}_dte_m"][:3])
        assert relative(a, b) < 2e-2, mesh  # measured 7.5e-3 and 2.4e-3 (HBM truncation)
    assert main(["scene", path, "-o", str(tmp_path / "train.xml"), "--json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["assets"]) == 7


@pytest.mark.parametrize("command", (["stability"], ["noise"]))
def test_pair_only_commands_say_why_on_a_train(command, capsys):
    assert main([*command, str(MODELS / "two_stage_drivetrain.toml")]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "gear-train file" in captured.err and "Traceback" not in captured.err


def test_stability_says_why_on_a_planetary_set(capsys):
    """A train of one planetary set has no parallel-axis mesh to pick with --mesh: the message says so (it listed an
    empty set of meshes before)."""
    assert main(["stability", str(MODELS / "planetary_set.toml")]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "no parallel-axis mesh (planetary set 'stage' only)" in captured.err
    assert "Traceback" not in captured.err
