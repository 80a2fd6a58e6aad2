"""``gearmj run`` and ``gearmj sweep`` (DESIGN.md CLI contract): JSON objects, files, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gearmj.analysis import RunResult
from gearmj.cli import main
from conftest import model_path

EXAMPLE_I = str(model_path("nasa_art_spur"))
RECT = ["--set", 'stiffness.method="rectangular"']


def run_json(capsys, *argv: str) -> dict:
    assert main(list(argv) + ["--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    return json.loads(out)


def test_run_json_and_saved_result(capsys, tmp_path):
    payload = run_json(capsys, "run", EXAMPLE_I, *RECT, "--dof", "6", "--out", str(tmp_path / "r.npz"))
    assert {"engine", "dof", "mesh_frequency_hz", "harmonics", "max_floquet_multiplier", "warnings"} <= set(payload)
    assert payload["engine"] == "lumped" and payload["dof"] == 6
    assert payload["mesh_frequency_hz"] == pytest.approx(25 * 1000 / 60, rel=1e-12)
    assert len(payload["harmonics"]["dte_m"]) == 10 and 0 < payload["max_floquet_multiplier"] < 1
    saved = RunResult.load(tmp_path / "r.npz")
    assert np.allclose(saved.harmonics["fpby_n"], payload["harmonics"]["fpby_n"], rtol=1e-12)
    # the stored time history reproduces the reported spectrum
    dte = saved.outputs["dte_m"]
    first = 2 * abs(np.fft.rfft(dte)[1]) / dte.size
    assert first == pytest.approx(payload["harmonics"]["dte_m"][0], rel=1e-10)


def test_run_time_method_matches_shooting(capsys):
    shooting = run_json(capsys, "run", EXAMPLE_I, *RECT, "--dof", "1")
    time = run_json(capsys, "run", EXAMPLE_I, *RECT, "--dof", "1", "--method", "time", "--cycles", "60")
    assert np.allclose(time["harmonics"]["dte_m"], shooting["harmonics"]["dte_m"], rtol=1e-6, atol=1e-12)


def test_sweep_json_shape_and_si_values(capsys, tmp_path):
    payload = run_json(capsys, "sweep", EXAMPLE_I, *RECT, "--torque", "1000:2000:3 lbf*in", "--harmonics", "4",
                       "--plot", str(tmp_path / "sweep.png"))
    assert payload["axis"] == "torque"
    assert np.allclose(payload["values"], np.array([1000, 1500, 2000]) * 0.1129848290276167, rtol=1e-9)
    assert np.array(payload["harmonics"]["dte_m"]).shape == (3, 4)
    assert (tmp_path / "sweep.png").stat().st_size > 10_000


def test_bad_sweep_range_exits_2(capsys):
    assert main(["sweep", EXAMPLE_I, "--speed", "100:200"]) == 2
    assert "A:B:N" in capsys.readouterr().err


@pytest.mark.parametrize("engine", ["lumped", "mujoco"])
def test_timestep_beyond_rk4_stability_exits_2(capsys, engine):
    """Example I's highest mode is about 10.4 kHz: RK4 diverges above h = 2 sqrt(2)/omega = 43 us."""
    from gearmj.system.timestep import RK4_STABILITY_LIMIT

    z = 1j * RK4_STABILITY_LIMIT  # RK4 amplification of an undamped mode is exactly 1 at the limit
    assert abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24) == pytest.approx(1.0, abs=1e-12)
    argv = ["run", str(model_path("nasa_art_spur")), "--engine", engine, "--set", 'solver.timestep="1e-4 s"',
            "--set", "stiffness.positions=16"]
    # the lumped engine rounds steps up to multiples of the 16 table samples: h = t_c/16 = 150 us, still unstable
    assert main(argv) == 2
    assert "RK4 diverges" in capsys.readouterr().err


def test_run_text_has_one_table_per_mesh_frequency():
    """The text report groups meshes by mesh frequency (a mesh order of one frequency is the same frequency for each
    mesh, so the shared outputs' harmonics are one table): a planetary set's eight meshes under one label, a
    parallel stage alone, two stages that happen to share a frequency by their names."""
    from gearmj.cli.run import _frequency_groups, _group_label

    meshes = [{"name": "stage2", "mesh_frequency_hz": 259.26}]
    meshes += [{"name": f"stage1_{c}_planet{n}", "mesh_frequency_hz": 1037.04} for n in range(1, 5)
               for c in ("sun", "ring")]
    groups = _frequency_groups(meshes + [{"name": "stage3", "mesh_frequency_hz": 259.26}])
    assert [len(g) for g in groups] == [2, 8]
    assert [_group_label(g) for g in groups] == ["meshes stage2, stage3", "set stage1 (8 meshes)"]
    assert _group_label(groups[1][:1]) == "mesh stage1_sun_planet1"
