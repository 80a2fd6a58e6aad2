"""The lumped linear time-varying system M q'' + C(t) q' + K(t) q = F(t) over one mesh period."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmj.mesh import MeshCycle
from gearmj.system.contact import FaceCheck


@dataclass(frozen=True)
class PeriodicSystem:
    """M q'' + C(t) q' + K(t) q = F(t), coefficients sampled at t_j = j*T/P, j = 0..P-1 (docs/interfaces.md).

    Between samples the coefficients are interpolated linearly in time (periodically). ``outputs``
    maps a harmonic output name to constant rows (a, b) with y = a.q + b.q'. ``mesh`` (optional) is the
    mesh cycle the system was assembled from; with the ``dte_m`` output it gives the pair loads N_i
    and friction forces F_fi along a trajectory; ``face`` (optional) the contact lines' line loads of its linear
    12-DOF helical meshes along a periodic record.
    """

    mass: np.ndarray          # (n, n)
    damping: np.ndarray       # (P, n, n)
    stiffness: np.ndarray     # (P, n, n)
    force: np.ndarray         # (P, n)
    period: float             # T, s (the mesh period)
    dof_names: tuple[str, ...]
    outputs: dict[str, tuple[np.ndarray, np.ndarray]]
    mesh: MeshCycle | None = None
    face: FaceCheck | None = None   # the line loads of its linear 12-DOF helical meshes (HBM's face check)

    @property
    def size(self) -> int:
        """Number of generalized coordinates n."""
        return self.mass.shape[0]

    @property
    def samples(self) -> int:
        """Number of samples P per period."""
        return self.stiffness.shape[0]

    def first_order(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M^-1 K, M^-1 C, M^-1 F) at the samples: the state-space form z' = A(t) z + b(t), z = (q, q')."""
        inverse = np.linalg.inv(self.mass)
        return (np.ascontiguousarray(inverse @ self.stiffness), np.ascontiguousarray(inverse @ self.damping),
                np.ascontiguousarray(self.force @ inverse.T))

    def averaged(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Time-averaged (M, C, K) of He 2.21 / 4.18 (piecewise-linear coefficients: the sample mean)."""
        return self.mass, self.damping.mean(axis=0), self.stiffness.mean(axis=0)

    def output(self, name: str, q: np.ndarray, q_rate: np.ndarray) -> np.ndarray:
        """Output ``name`` along a trajectory: q, q_rate of shape (..., n)."""
        a, b = self.outputs[name]
        return q @ a + q_rate @ b
