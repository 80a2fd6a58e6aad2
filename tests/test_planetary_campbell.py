"""The Campbell diagram of a planetary set (``gearmj campbell planetary_set``).

Independent of the code:

* the mesh-order line: with the ring held the carrier turns at Omega_s z_s / (z_s + z_r) (Willis), so the
  carrier-frame mesh frequency z_s (Omega_s - Omega_c) / 2 pi is sun order z_s z_r / (z_s + z_r) (20.74 for the
  bundled 28/80 set);
* the gyroscopic splitting (a theorem of gyroscopic systems with skew-symmetric G, here the carrier frame's Coriolis
  terms of Lin & Parker 1999): a doubly degenerate (translational) pair splits to first order in the carrier speed,
  a simple (rotational) mode moves only at second order -- the Coriolis term's first-order shift phi^T G phi vanishes
  for a real mode shape -- together with the centripetal softening, which is of second order too.

Consistency: each crossing lies on its order line at the interpolated mode frequency.
"""

from __future__ import annotations

import numpy as np

from gearmj.model.loader import load_train
from gearmj.studies.campbell import campbell_diagram, campbell_orders

from conftest import MODELS


def test_mesh_order_line_is_the_carrier_frame_mesh_order():
    train = load_train(MODELS / "planetary_set.toml")
    orders, labels = campbell_orders(train, mesh_orders=2)
    z_s, z_r = 28, 80
    mesh = z_s * z_r / (z_s + z_r)
    assert "mesh order 1" in labels[0]
    np.testing.assert_allclose(orders[:2], [mesh, 2 * mesh], rtol=1e-12)


def test_carrier_frame_splits_the_translational_pairs_linearly():
    train = load_train(MODELS / "planetary_set.toml")
    drive = train.drive.speed
    speeds = drive * np.array([1e-3, 0.05, 0.1, 0.2])
    diagram = campbell_diagram(train, speeds=speeds)
    f = diagram.natural_frequencies_hz
    # lowest pair: degenerate at rest (924.35 / 924.38 Hz at 3 rpm), split 1.22 / 2.45 / 4.89 Hz at 5 / 10 / 20 %
    assert abs(f[0, 1] - f[0, 0]) < 1e-4 * f[0, 0]
    split = f[1:, 1] - f[1:, 0]
    np.testing.assert_allclose(split[1:] / split[:-1], [2.0, 2.0], rtol=1e-3)  # measured 2 - 1e-6
    # the first rotational mode (2120 Hz, simple): second order, shift(20 %) / shift(10 %) = 4
    simple = int(np.argmin(np.abs(f[0] - 2120.0)))
    assert abs(f[0, simple] - 2120.0) < 5.0 and abs(f[0, simple + 1] - f[0, simple]) > 10.0
    shift = f[1:, simple] - f[0, simple]
    assert abs(shift[2]) < 1e-2 * split[2]  # measured 5.9e-3 Hz against 4.89 Hz
    np.testing.assert_allclose(shift[2] / shift[1], 4.0, rtol=1e-3)  # measured 4.0002
    for crossing in diagram.crossings:
        assert abs(crossing.frequency_hz - crossing.order * crossing.speed_rpm / 60.0) < 1e-9 * crossing.frequency_hz
