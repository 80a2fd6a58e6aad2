"""``gearmj.campbell`` and ``gearmj.run_up``: the public functions and the Campbell result's tables and files.

Independent check: the crossings of the SDOF pair's only mode with mesh orders 1 and 2 lie at 60 f_n / (j z_p) rpm
with f_n = sqrt(k_m / m_e) / 2 pi built here from the mean mesh stiffness and the effective mass (He 2.19, 2.21).
Consistency checks (labelled): the DataFrame, the Dataset and a saved ``.npz`` carry the same numbers; a run-up given
as ``(start, stop, duration)`` strings is the run-up of the same :func:`linear_ramp` in SI.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gearmj
from gearmj.analysis.export import read_npz
from gearmj.geometry.spur import spur_geometry
from gearmj.mesh.spur import effective_mass
from gearmj.stiffness import mesh_stiffness
from gearmj.studies.ramp import RunUpOptions
from gearmj.system.drive import linear_ramp

RPM = math.pi / 30


def test_campbell_crossings_of_the_sdof_pair_and_its_tables(tmp_path):
    pair = gearmj.load("nasa_art_spur", friction__mu=0)
    result = gearmj.campbell(pair, speeds=["1000 rpm", "40000 rpm"], mesh_orders=2, dof=1)
    k_m = float(mesh_stiffness(pair).total_stiffness.mean())
    f_n = math.sqrt(k_m / effective_mass(pair, spur_geometry(pair))) / (2 * math.pi)
    table = result.to_dataframe()
    mesh = table[table["label"].str.startswith("mesh order")]
    z_p = pair.pinion.teeth
    expected = sorted(60 * f_n / (j * z_p) for j in (1, 2))
    np.testing.assert_allclose(sorted(mesh["speed_rpm"]), expected, rtol=1e-9)
    saved = read_npz(result.save(tmp_path / "campbell.npz"))
    np.testing.assert_array_equal(saved["crossing_speed_rpm"].values, table["speed_rpm"].to_numpy())
    np.testing.assert_array_equal(saved["natural_frequency"].values, result.diagram.natural_frequencies_hz)
    assert saved["natural_frequency"].attrs["units"] == "Hz"
    assert result.to_json()["dof"] == 1 and len(result.to_json()["crossings"]) == len(table)


@pytest.mark.slow
def test_run_up_takes_a_ramp_of_quantity_strings():
    options = RunUpOptions(dof=1, mesh_orders=1, steps_per_cycle=32, outputs=("dte_m",))
    given = gearmj.run_up("nasa_art_spur", ("2000 rpm", "2500 rpm", "0.4 s"), "lumped", options)
    built = gearmj.run_up("nasa_art_spur", linear_ramp(2000 * RPM, 2500 * RPM, 0.4), "lumped", options)
    np.testing.assert_array_equal(given.outputs["dte_m"], built.outputs["dte_m"])
    speeds = np.asarray(given.extra["run_up"]["tracks"][0]["speeds_rpm"])
    assert speeds.size >= 2 and 2000 < speeds.min() and speeds.max() < 2500     # block centres inside the ramp


def test_run_up_refuses_a_profile_it_cannot_read():
    with pytest.raises(gearmj.ModelError, match="DriveProfile"):
        gearmj.run_up("nasa_art_spur", 3000.0)
