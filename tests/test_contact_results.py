"""Tables and files of the sweeps with a contact law (ContactSweepResult, ContinuedSweep): to_dataframe, to_xarray
and save by extension, read back (round trips). Consistency checks of the export, not physics: the values written
are those of the result's own to_json()."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

import gearmj
from conftest import model_path
from gearmj.analysis.export import read_npz
from gearmj.model import load_model

SPEEDS = [f"{rpm} rpm" for rpm in (7600, 7900, 8200, 8500)]


@pytest.fixture(scope="module")
def model():
    """He II-B, SDOF, 200 lb-in, zeta_m 0.1, unilateral contact (the jump of docs/contact-loss.md)."""
    return load_model(model_path("nasa_spur_tip_relief"), ["operating.torque=200 lbf*in", "damping.mesh_ratio=0.1",
                                                           "mesh.contact=unilateral", "solver.dof=1"])


@pytest.fixture(scope="module")
def branches(model):
    return gearmj.sweep(model, "speed", SPEEDS, gearmj.SweepOptions(direction="both", harmonics=3))


def test_contact_sweep_table_and_dataset_hold_both_branches(branches):
    """Consistency: one row per branch and value, in sweep order, with the JSON's numbers; the Dataset puts the down
    branch on the ascending value axis."""
    payload = branches.to_json()
    table = branches.to_dataframe()
    assert list(table["branch"]) == ["up"] * 4 + ["down"] * 4
    up, down = payload["branches"]["up"], payload["branches"]["down"]
    assert np.allclose(table["speed_rad_per_s"], up["values"] + down["values"])
    assert np.allclose(table["speed_rpm"][:4], [7600, 7900, 8200, 8500])
    assert list(table["stability"]) == up["stability"] + down["stability"]
    assert np.allclose(table["dte_m_h1"], [h[0] for h in up["harmonics"]["dte_m"] + down["harmonics"]["dte_m"]])
    assert table.attrs["units"]["rms_dte_m"] == "m" and table.attrs["units"]["min_pair_load_n"] == "N"
    dataset = branches.to_xarray()
    assert dict(dataset.sizes) == {"branch": 2, "value": 4, "order": 3}
    assert np.allclose(dataset["harmonics_dte_m"].sel(branch="down").values[:, 0],
                       [h[0] for h in down["harmonics"]["dte_m"]][::-1])
    assert dataset["rms_dte_m"].attrs["units"] == "m"
    assert json.loads(json.dumps(dataset.attrs["jumps"])) == payload["jumps"]


def test_contact_sweep_save_round_trips(branches, tmp_path):
    """Consistency: .json, .csv and .npz written by save() read back equal to the result."""
    written = {suffix: branches.save(tmp_path / f"sweep{suffix}") for suffix in (".json", ".csv", ".npz")}
    assert json.loads(written[".json"].read_text())["branches"]["down"]["stability"] == \
        branches.to_json()["branches"]["down"]["stability"]
    table = pd.read_csv(written[".csv"])
    expected = branches.to_dataframe()
    assert list(table.columns) == list(expected.columns)
    assert np.allclose(table["rms_dte_m"], expected["rms_dte_m"], rtol=1e-15)
    assert list(table["stability"]) == list(expected["stability"])
    back, dataset = read_npz(written[".npz"]), branches.to_xarray()
    assert np.array_equal(back["harmonics_dte_m"].values, dataset["harmonics_dte_m"].values)
    assert list(back["stability"].values.ravel()) == list(dataset["stability"].values.ravel())
    assert back["value"].attrs["units"] == "rad/s" and back.attrs["direction"] == "both"


@pytest.mark.slow
def test_continued_sweep_table_dataset_and_round_trip(model, tmp_path):
    """Consistency: the HBM continuation's branch (one row per solution), its sweeps and folds, written and read."""
    result = gearmj.sweep(model, "speed", ["7000 rpm", "9000 rpm"], gearmj.SweepOptions(method="hbm"))
    payload = result.to_json()
    table = result.to_dataframe()
    assert np.allclose(table["rms_dte_m"], payload["continuation"]["dte_rms_m"])
    assert list(table["stability"]) == payload["continuation"]["stability"]
    dataset = result.to_xarray()
    assert np.allclose(dataset["folds_rad_per_s"].values, payload["folds"])
    down = np.asarray(payload["branches"]["down"]["dte_rms_m"], float)
    assert np.allclose(dataset["sweep_rms_dte_m"].sel(branch="down").values, down[::-1], equal_nan=True)
    back = read_npz(result.save(tmp_path / "hbm.npz"))
    assert np.array_equal(back["continuation_rms_dte_m"].values, dataset["continuation_rms_dte_m"].values)
    assert list(pd.read_csv(result.save(tmp_path / "hbm.csv"))["stability"]) == payload["continuation"]["stability"]
