"""The linear spur laws resampled on the half-step grid of MuJoCo's RK4 clock, for the compiled callback.

MuJoCo integrates with RK4 (:mod:`gearmj.mj.builder`): it evaluates the passive forces at t_n, t_n + h/2 (twice)
and t_n + h, so every stage time of a run from t = 0 lies on the grid t_k = k h/2. A linear spur mesh's law, the
16 node sums of :func:`gearmj.mesh.spur.condensed_tables` interpolated linearly in s = roll_speed t + roll_offset,
is periodic in t with the period of its tables, table_pitch / roll_speed. Where that period holds a whole number L
of half steps (the runner chooses h so that the first mesh's cycle holds a whole number of steps: every mesh of a
planetary set, whose meshes share the carrier-frame mesh period, and the train stages whose cycles are whole
multiples of h/2), :func:`attach_grids` tabulates the interpolated coefficients at the L grid times of one period
once, with the operations of :func:`gearmj.mesh.spur.blended_condensed` (blending the coefficients instead of the
loads: equal to round-off). At a grid time the callback then reads one row per mesh, with no cell search and no
blend, and one index k mod L per call serves every mesh of that period. The meshes of one period are stacked: row k
holds all their coefficients, one contiguous stream. A clock off the grid by more than
:data:`gearmj.system.compiled.GRID_TOLERANCE` half steps (a run starting between grid times, event location, a
timestep with no whole number of half steps per period) takes the interpolating path.
"""

from __future__ import annotations

import ctypes

import numpy as np

from gearmj.mesh.contact import LINEAR
from gearmj.mesh.spur import CONDENSED, RATE_CONDENSED, rate_condensed
from gearmj.system.compiled import GRID, GRID_RATE, GRIDDED, MAX_ENTRIES, NOMINAL, SPUR, TAIL, PackedMeshes

#: the longest grid (rows of 16 coefficients per mesh: 1 MB); meshes with longer periods interpolate
MAX_ROWS = 8192


def grid_rows(condensed: np.ndarray, pitch: float, speed: float, offset: float, clock: np.ndarray) -> np.ndarray:
    """(K, 16): the node sums ``condensed`` (P, 16) interpolated at s = speed clock + offset (m) for the times
    ``clock`` (K,), with the operations of :func:`gearmj.mesh.spur.periodic_cell`."""
    count = condensed.shape[0]
    x = (speed * clock + offset) / pitch * count
    j = np.floor(x)
    j0 = j.astype(np.int64) % count
    j1 = (j0 + 1) % count
    w = (x - j)[:, None]
    return (1.0 - w) * condensed[j0] + w * condensed[j1]


def grid_length(pitch: float, speed: float, half_step: float) -> int:
    """The whole number of half steps in the period ``pitch / speed`` (s), or 0 where it is not one (to 1e-9) or
    exceeds :data:`MAX_ROWS`."""
    if speed == 0.0 or half_step <= 0.0:
        return 0
    length = abs(pitch / speed) / half_step
    rows = round(length)
    return rows if 1 <= rows <= MAX_ROWS and abs(length - rows) <= 1e-9 * length else 0


def attach_grids(packed: PackedMeshes, half_step: float) -> list[np.ndarray]:
    """Write the half-step grids (``half_step`` = h/2, s) of the linear spur meshes with the nominal phase into
    ``packed``'s blocks in place (module docstring); returns the grid arrays, which must be kept alive with it."""
    ints, floats = packed.ints, packed.floats
    groups: dict[int, list[int]] = {}
    for m in range(len(ints)):
        if ints[m, 0] == SPUR and ints[m, TAIL + 6] == LINEAR and ints[m, TAIL + 4] == NOMINAL:
            rows = grid_length(floats[m, MAX_ENTRIES + 2], floats[m, MAX_ENTRIES + 3], half_step)
            if rows:
                groups.setdefault(rows, []).append(m)
    grids = []
    for rows, members in groups.items():
        clock = np.arange(rows) * half_step
        columns: list[np.ndarray] = []
        where = []
        for m in members:
            pointer = ctypes.cast(int(ints[m, TAIL + 2]), ctypes.POINTER(ctypes.c_double))
            condensed = np.ctypeslib.as_array(pointer, shape=(int(ints[m, TAIL + 1]), CONDENSED))
            pitch, speed, offset = floats[m, MAX_ENTRIES + 2:MAX_ENTRIES + 5]
            column = rate_condensed(grid_rows(condensed, pitch, speed, offset, clock), speed)
            same = [c for c, other in enumerate(columns) if np.array_equal(other, column)]
            where.append(same[0] if same else len(columns))
            if not same:
                columns.append(column)
        grid = np.ascontiguousarray(np.stack(columns, axis=1))  # (rows, distinct laws, RATE_CONDENSED)
        for m, column in zip(members, where):
            ints[m, GRID:GRID + 3] = rows, grid.ctypes.data + 8 * RATE_CONDENSED * column, RATE_CONDENSED * len(columns)
            floats[m, GRID_RATE] = 1.0 / half_step
        grids.append(grid)
    if sum(len(members) for members in groups.values()) == len(ints):  # else the slot keeps a contact law's holds
        ints[0, GRIDDED] = 1
    return grids
