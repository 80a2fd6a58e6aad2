"""The piecewise-linear periodic system with contact pairs, engine-neutral (multi-DOF, any pair count).

    M q'' + C0(t) q' + K0(t) q = F0(t) + sum_h (F_ch cos h w t + F_sh sin h w t) + sum_i N_i(t) w_i(t)

over one period T = 2 pi / w. The linear part (C0, K0, F0) is sampled on the phase grid t_j = j T / P like a
:class:`gearmj.lumped.PeriodicSystem` (supports, couplings, linear meshes); the harmonic forces are exact
(for the test oscillators). Each contact pair i has the penetration g_i = a_i . q - e_i(t) and the linear load
at the grid nodes L_ij = k_ij g_i(t) + c_ij g_i'(t) with g_i' = a_i . q' - e_i'(t); between nodes the pair load
is L_i(t) = (1 - u) L_ij + u L_i,j+1 and its generalized force the blended (1 - u) L_ij w_ij + u L_i,j+1 w_i,j+1
(u the position in the cell). With every pair always in contact this is exactly the linear interpolation of
K(t) = K0 - sum_i k_i w_i a_i^T, C(t) and F(t) between samples, i.e. the LTV system of :mod:`gearmj.lumped`.
A unilateral pair acts only while g_i > 0 and L_i > 0 (:mod:`gearmj.mesh.contact`).

The offsets e_i hold the unloaded errors and the gaps; their rates are stored per phase (m per period) so the
same system serves every speed: ``with_period`` only changes T (the tables are functions of position).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from gearmj.errors import ModelError


@dataclass(frozen=True)
class KernelArrays:
    """The first-order arrays of a :class:`ContactSystem` for the compiled kernels (all premultiplied by M^-1)."""

    stiffness: np.ndarray     # (P, n, n) M^-1 K0
    damping: np.ndarray       # (P, n, n) M^-1 C0
    force: np.ndarray         # (P, n) M^-1 F0
    harmonic_cos: np.ndarray  # (H, n)
    harmonic_sin: np.ndarray  # (H, n)
    pair_stiffness: np.ndarray
    pair_damping: np.ndarray
    pair_offset: np.ndarray
    pair_offset_slope: np.ndarray
    gap_rows: np.ndarray
    directions: np.ndarray    # (pairs, P, n) M^-1 w_i
    unilateral: np.ndarray    # (pairs,) int64
    scale: np.ndarray         # (pairs,) positive stiffness scale of the contact function min(scale g, L), N/m

    def as_tuple(self) -> tuple:
        return tuple(getattr(self, f.name) for f in dataclasses.fields(self))


@dataclass(frozen=True)
class ContactSystem:
    """A periodic system with contact pairs (module docstring); SI units, forces in N, coordinates in m or rad."""

    mass: np.ndarray                # (n, n)
    damping: np.ndarray             # (P, n, n) C0
    stiffness: np.ndarray           # (P, n, n) K0
    force: np.ndarray               # (P, n) F0
    period: float                   # T, s
    pair_stiffness: np.ndarray      # (pairs, P) k_i, N/m
    pair_damping: np.ndarray        # (pairs, P) c_i, N s/m
    pair_offset: np.ndarray         # (pairs, P) e_i, m
    pair_offset_slope: np.ndarray   # (pairs, P) d e_i / d phase, m per period
    gap_rows: np.ndarray            # (pairs, n) a_i
    pair_directions: np.ndarray     # (pairs, P, n) w_i, generalized force per unit normal load
    unilateral: np.ndarray          # (pairs,) bool: the pair can separate
    coast: np.ndarray               # (pairs,) bool: a coast-flank pair (its contacts are back-side impacts)
    harmonic_force: np.ndarray      # (H, 2, n) cos / sin amplitudes of harmonics 1..H, N
    dof_names: tuple[str, ...]
    pair_names: tuple[str, ...]
    outputs: dict[str, tuple[np.ndarray, np.ndarray]]   # name -> (a, b): y = a.q + b.q'
    cycles: int = 1                 # cycles of the first mesh in the period (its mesh orders: harmonics k cycles)

    def __post_init__(self):
        n, pairs, samples = self.mass.shape[0], self.pair_stiffness.shape[0], self.stiffness.shape[0]
        shapes = {"damping": (samples, n, n), "force": (samples, n), "pair_damping": (pairs, samples),
                  "pair_offset": (pairs, samples), "pair_offset_slope": (pairs, samples), "gap_rows": (pairs, n),
                  "pair_directions": (pairs, samples, n), "unilateral": (pairs,), "coast": (pairs,)}
        for name, shape in shapes.items():
            if getattr(self, name).shape != shape:
                raise ModelError(f"contact system: {name} has shape {getattr(self, name).shape}, expected {shape}.")
        if not self.period > 0:
            raise ModelError(f"contact system: period = {self.period:.6g} s must be positive.")

    @property
    def size(self) -> int:
        return self.mass.shape[0]

    @property
    def samples(self) -> int:
        return self.stiffness.shape[0]

    @property
    def pairs(self) -> int:
        return self.pair_stiffness.shape[0]

    def with_period(self, period: float) -> ContactSystem:
        """The same system at another period (speed): positions, not times (the kernel arrays carry over)."""
        other = dataclasses.replace(self, period=float(period))
        other.__dict__["arrays"] = self.arrays
        return other

    def with_force(self, force: np.ndarray) -> ContactSystem:
        """The same system with another constant or sampled force F0 (N): (n,) or (P, n)."""
        force = np.broadcast_to(np.asarray(force, dtype=float), (self.samples, self.size)).copy()
        return dataclasses.replace(self, force=force)

    @cached_property
    def arrays(self) -> KernelArrays:
        """First-order arrays for the kernels (independent of the period)."""
        inverse = np.linalg.inv(self.mass)
        scale = np.array([max(float(np.abs(k).max()), 1e-300) for k in self.pair_stiffness]) if self.pairs else \
            np.zeros(0)
        contiguous = np.ascontiguousarray
        harmonic = self.harmonic_force.reshape(-1, 2, self.size) @ inverse.T
        return KernelArrays(
            contiguous(inverse @ self.stiffness), contiguous(inverse @ self.damping),
            contiguous(self.force @ inverse.T), contiguous(harmonic[:, 0]), contiguous(harmonic[:, 1]),
            contiguous(self.pair_stiffness, dtype=float), contiguous(self.pair_damping, dtype=float),
            contiguous(self.pair_offset, dtype=float), contiguous(self.pair_offset_slope, dtype=float),
            contiguous(self.gap_rows, dtype=float), contiguous(self.pair_directions @ inverse.T),
            self.unilateral.astype(np.int64), scale)

    def output(self, name: str, q: np.ndarray, q_rate: np.ndarray) -> np.ndarray:
        """Output ``name`` along a trajectory (q, q' of shape (..., n))."""
        a, b = self.outputs[name]
        return q @ a + q_rate @ b


def constant_samples(matrix: np.ndarray, samples: int) -> np.ndarray:
    """A time-constant matrix or vector repeated over ``samples`` phase samples."""
    matrix = np.asarray(matrix, dtype=float)
    return np.ascontiguousarray(np.broadcast_to(matrix, (samples,) + matrix.shape))


def clearance_oscillator(mass: float, stiffness: float, damping: float, half_gap: float, mean_force: float,
                         force_amplitude: float, period: float, contact_damping: float = 0.0,
                         two_sided: bool = True) -> ContactSystem:
    """The SDOF oscillator with a clearance (Kahraman & Singh 1990, JSV 142, their Eq. for the gear pair):

        m x'' + c x' + k f(x) + c_k f'(x) = F_m + F_a cos(w t),  f(x) = x - b (x > b), 0 (|x| <= b), x + b (x < -b)

    ``half_gap`` b (m; the total backlash is 2 b), ``damping`` c always active, ``contact_damping`` c_k only
    in contact (unilateral rule). ``two_sided`` = False keeps only the x > b stop (a one-sided clearance). The
    drive pair has g = x - b, the coast pair g = -x - b.
    """
    rows = [(1.0, half_gap, -1.0, "drive")] + ([(-1.0, half_gap, 1.0, "coast")] if two_sided else [])
    pairs, samples = len(rows), 1
    return ContactSystem(
        mass=np.array([[mass]]), damping=constant_samples([[damping]], samples),
        stiffness=np.zeros((samples, 1, 1)), force=np.full((samples, 1), float(mean_force)), period=float(period),
        pair_stiffness=np.full((pairs, samples), float(stiffness)),
        pair_damping=np.full((pairs, samples), float(contact_damping)),
        pair_offset=np.array([[offset] for _, offset, _, _ in rows], dtype=float),
        pair_offset_slope=np.zeros((pairs, samples)), gap_rows=np.array([[a] for a, _, _, _ in rows]),
        pair_directions=np.array([[[w]] for _, _, w, _ in rows]), unilateral=np.ones(pairs, dtype=bool),
        coast=np.array([name == "coast" for *_, name in rows]), harmonic_force=np.array([[[force_amplitude], [0.0]]]),
        dof_names=("x",), pair_names=tuple(name for *_, name in rows), outputs={"x_m": (np.ones(1), np.zeros(1))})


def static_state(system: ContactSystem) -> np.ndarray:
    """(2n,) static state of the time-averaged system with every drive (non-coast) pair in contact: a start."""
    drive = ~system.coast
    k = system.pair_stiffness[drive][:, :, None, None]
    w = system.pair_directions[drive][:, :, :, None]
    a = system.gap_rows[drive][:, None, None, :]
    stiffness = system.stiffness.mean(axis=0) - (k * w * a).sum(axis=0).mean(axis=0)
    force = system.force.mean(axis=0) - (system.pair_stiffness[drive][:, :, None] * system.pair_offset[drive][:, :, None]
                                         * system.pair_directions[drive]).sum(axis=0).mean(axis=0)
    return np.concatenate([np.linalg.solve(stiffness, force), np.zeros(system.size)])
