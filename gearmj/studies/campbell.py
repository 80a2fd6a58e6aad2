"""The Campbell diagram of a pair or a train: natural frequencies of the time-averaged system against the drive
speed, with the mesh-order and shaft-order lines and their crossings (He 2.21, 4.18; docs/orders.md, section 5).

The modes are those of the time-averaged lumped system in relative coordinates (the rigid rotation left out,
:func:`gearmj.lumped.modal.averaged_frequencies`), rebuilt at every speed when a mesh's friction depends on speed
(else computed once: they do not move), and when a planetary set's carrier turns: its frame's Coriolis and
centripetal terms (Lin & Parker 1999) split the degenerate translational modes in proportion to the carrier speed.
Otherwise neither engine has gyroscopic terms (He's LTV models neglect them), so the lines are flat without
speed-dependent friction. Orders are drive-shaft orders: mesh order j of a mesh whose
pinion turns at r times the drive speed is j z_p r; a shaft's first order is its speed ratio.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmj.analysis.campbell import Campbell, campbell
from gearmj.analysis.export import Exportable, frame, variable, xarray
from gearmj.blas import single_blas_thread
from gearmj.friction import depends_on_speed
from gearmj.lumped.assembly import as_train
from gearmj.lumped.modal import averaged_frequencies
from gearmj.lumped.sweep import train_builder
from gearmj.model.planetary import at_helical_dof
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.system.build import drive_hinge
from gearmj.system.drive import tracked_orders

RPM = 30.0 / math.pi


def campbell_orders(model: GearPair | GearTrain, dof: int | None = None, mesh_orders: int = 3
                    ) -> tuple[np.ndarray, list[str]]:
    """Drive orders of mesh orders 1..``mesh_orders`` of every mesh and the first order of every shaft, with labels."""
    train = as_train(model)
    system = train_builder(train, "speed", dof)(train.drive.speed)
    tracks = tracked_orders(system, drive_hinge(train, system), mesh_orders)
    return np.array([t.drive_order for t in tracks]), [t.label for t in tracks]


def default_speeds(model: GearPair | GearTrain, dof: int | None = None, count: int = 201) -> np.ndarray:
    """Drive speeds (rad/s) from 1 % of the top speed to the speed at which the first mesh order reaches 1.1 times the
    highest averaged natural frequency (every crossing of the first mesh order is in range)."""
    train = as_train(model)
    orders, _ = campbell_orders(train, dof, 1)
    top = 1.1 * float(averaged_frequencies(train_builder(train, "speed", dof)(train.drive.speed)).max())
    stop = 2 * math.pi * top / orders[0]
    return np.linspace(0.01 * stop, stop, count)


@single_blas_thread  # one small eigenproblem per speed: BLAS threads only contend (4-10x slower on 2 cores)
def campbell_diagram(model: GearPair | GearTrain, speeds: np.ndarray | None = None, orders=None,
                     dof: int | None = None) -> Campbell:
    """The Campbell diagram at drive ``speeds`` (rad/s; default :func:`default_speeds`) for drive ``orders`` (default
    :func:`campbell_orders`)."""
    train = as_train(model)
    speeds = default_speeds(train, dof) if speeds is None else np.asarray(speeds, dtype=float)
    orders = campbell_orders(train, dof)[0] if orders is None else orders
    build = train_builder(train, "speed", dof)
    turning = any(part.turning for part in build(train.drive.speed).planetary)
    if turning or any(depends_on_speed(m.pair) for m in train.meshes.values()):
        frequencies = np.stack([averaged_frequencies(build(float(v))) for v in speeds])
    else:
        frequencies = np.tile(averaged_frequencies(build(train.drive.speed)), (speeds.size, 1))
    return campbell(speeds * RPM, frequencies, orders)


@dataclass(frozen=True)
class CampbellResult(Exportable):
    """A Campbell diagram with the names of its order lines (``gearmj.campbell``; the ``gearmj campbell --json``
    object)."""

    diagram: Campbell
    labels: tuple[str, ...]
    dof: int

    def to_json(self) -> dict:
        return self.diagram.to_dict() | {"order_labels": list(self.labels), "dof": self.dof}

    def to_dataframe(self):
        """One row per crossing: ``order`` (drive orders), ``label``, ``mode``, ``speed_rpm``, ``frequency_hz``."""
        names = dict(zip(self.diagram.orders.tolist(), self.labels))
        crossings = self.diagram.crossings
        return frame({"order": [c.order for c in crossings], "label": [names.get(c.order, "") for c in crossings],
                      "mode": [c.mode for c in crossings], "speed_rpm": [c.speed_rpm for c in crossings],
                      "frequency_hz": [c.frequency_hz for c in crossings]}, {"speed_rpm": "rpm", "frequency_hz": "Hz"})

    def to_xarray(self):
        """``natural_frequency`` over (``speed``, ``mode``), the order lines over ``order`` and the crossings over
        ``crossing``."""
        table = self.to_dataframe()
        diagram = self.diagram
        data = {"natural_frequency": variable(("speed", "mode"), diagram.natural_frequencies_hz, "natural_frequency",
                                              "Hz", "natural frequency of the time-averaged system"),
                "order_label": variable("order", list(self.labels), "order_label", "", "order line"),
                **{f"crossing_{key}": variable("crossing", table[key].to_numpy(), f"crossing_{key}", unit,
                                               f"crossing: {key}")
                   for key, unit in (("order", ""), ("mode", ""), ("speed_rpm", "rpm"), ("frequency_hz", "Hz"))}}
        coords = {"speed": variable("speed", diagram.speeds_rpm, "speed", "rpm", "drive speed"),
                  "mode": ("mode", np.arange(diagram.natural_frequencies_hz.shape[1])),
                  "order": variable("order", diagram.orders, "order", "", "drive order")}
        return xarray().Dataset(data, coords=coords, attrs={"dof": self.dof})

    def plot(self):
        """The diagram with its order lines and crossings (a matplotlib Figure)."""
        from gearmj.plots.orders import plot_campbell

        return plot_campbell(self.diagram, list(self.labels))


def campbell_result(model: GearPair | GearTrain, speeds: np.ndarray | None = None, mesh_orders: int = 3,
                    dof: int | None = None) -> CampbellResult:
    """The Campbell diagram of ``model`` at drive ``speeds`` (rad/s; default :func:`default_speeds`) with mesh orders
    1..``mesh_orders`` of every mesh and every shaft's first order."""
    train = at_helical_dof(as_train(model), dof)  # a helical set: the train system at dof 12
    orders, labels = campbell_orders(train, dof, mesh_orders)
    return CampbellResult(campbell_diagram(train, speeds, orders, dof), tuple(labels),
                          train.solver.dof if dof is None else dof)
