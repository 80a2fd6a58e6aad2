"""The linear spur laws on the RK4 half-step grid (gearmj.mj.grid): consistency checks of the compiled callback's
grid path against its interpolating path (the same law, tested against independent references elsewhere), not
physics."""

from __future__ import annotations

import warnings

import mujoco
import numpy as np
import pytest

from gearmj.mj.builder import CLOCK_JOINT
from gearmj.mj.callback import REGISTRY, _dispatch, joint_addresses
from gearmj.mj.frames import fold_frames, frame_map
from gearmj.mj.grid import attach_grids, grid_length, grid_rows
from gearmj.mj.runner import Simulation
from gearmj.model.loader import load_train
from gearmj.system import compile_system
from gearmj.mesh.spur import RATE_CONDENSED, condensed_tables, rate_condensed
from gearmj.system.compiled import GRID, GRIDDED, pack_meshes

from conftest import model_path


#: the 4-planet set phased sequentially: 29/25/79 teeth (29 sun teeth over 4 planets: the planets' meshes lag by n/4
#: of a mesh cycle, the tables shifted by whole cells)
SEQUENTIAL = {"teeth = 28": "teeth = 29", "teeth = 26": "teeth = 25", "teeth = 80": "teeth = 79"}


def sequential_set(folder) -> str:
    """The path of ``planetary_set.toml`` with the teeth of :data:`SEQUENTIAL`, written into ``folder``."""
    text = model_path("planetary_set").read_text()
    for old, new in SEQUENTIAL.items():
        assert old in text
        text = text.replace(old, new, 1)
    path = folder / "planetary_sequential.toml"
    path.write_text(text)
    return str(path)


@pytest.fixture(scope="module", params=["nasa_art_spur", "two_stage_drivetrain", "planetary_set",
                                        "planetary_sequential"])
def model(request, tmp_path_factory):
    name = request.param
    path = sequential_set(tmp_path_factory.mktemp("models")) if name == "planetary_sequential" else model_path(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = compile_system(load_train(path))
    sim = Simulation(system, 512)
    sim.handle.detach()
    return system, sim.mj_model


def _packed(system, model, grids: bool):
    """The blocks the callback registers for ``system`` (planetary sets: folded map), with or without grids."""
    frames = frame_map(system)
    addresses = joint_addresses(model, [c.name for c in system.coordinates])
    packed = pack_meshes(system, None if frames is not None else addresses)
    mapped = None if frames is None else (addresses, system.speeds, fold_frames(packed, system, frames) or frames)
    return packed, mapped, attach_grids(packed, model.opt.timestep / 2) if grids else []


def _loads(system, model, clocks: np.ndarray, grids: bool) -> np.ndarray:
    """qfrc_passive of the compiled dispatch at random states (seeded) and the given clock values."""
    packed, mapped, arrays = _packed(system, model, grids)
    data = mujoco.MjData(model)
    addresses = joint_addresses(model, [c.name for c in system.coordinates])
    clock = int(joint_addresses(model, [CLOCK_JOINT])[0])
    row = REGISTRY.add_compiled(data, packed, clock, mapped, arrays)
    rng, out = np.random.default_rng(3), []
    try:
        for time in clocks:
            data.qpos[addresses] = system.speeds * time + 1e-5 * rng.normal(size=system.size)
            data.qvel[addresses] = system.speeds + 1e-2 * rng.normal(size=system.size)
            data.qpos[clock], data.qfrc_passive[:] = time, 0.0
            _dispatch(int(REGISTRY.rows.ctypes.data), data._address)
            out.append(data.qfrc_passive.copy())
    finally:
        REGISTRY.remove(data._address, row)
    return np.array(out)


def test_grid_rows_equal_the_interpolating_law_at_grid_times(model):
    """At grid times t = k h/2 the grid path gives the interpolating path's loads to round-off: 1e-13 of the
    largest within two periods of the first mesh (k from -L to 2L), 1e-11 at k up to 4e4 (there the interpolating
    path's phase s(t) carries a round-off of ~k eps: measured 1.6e-12); every mesh whose period holds a whole
    number of half steps has a grid, the others none."""
    system, mj_model = model
    half = mj_model.opt.timestep / 2
    packed, _, _ = _packed(system, mj_model, True)
    length = int(packed.ints[0, GRID])
    rng = np.random.default_rng(5)
    for clocks, tolerance in ((rng.integers(-length, 2 * length, size=20) * half, 1e-13),
                              (rng.integers(-3000, 40000, size=20) * half, 1e-11)):
        grid, interpolated = _loads(system, mj_model, clocks, True), _loads(system, mj_model, clocks, False)
        np.testing.assert_allclose(grid, interpolated, rtol=0, atol=tolerance * np.abs(interpolated).max())
    for m, mesh in enumerate(system.meshes):
        length = (mesh.table_pitch / mesh.roll_speed) / half
        whole = abs(length - round(length)) <= 1e-9 * length
        assert (packed.ints[m, GRID] > 0) == whole, mesh.name
    assert packed.ints[0, GRID] == round(system.meshes[0].table_pitch / system.meshes[0].roll_speed / half)


def test_meshes_with_equal_laws_share_a_grid_column(model):
    """Each mesh's grid pointer reads the rows of its own law (tabulated here alone, bit-identical); meshes with equal
    rows share one column (the 4-planet set's in-phase sun-planet meshes and its ring-planet meshes: 2 columns for
    8 meshes; a sequentially phased set's rows are shifted copies only to round-off, 1e-14, so they keep one column
    per mesh); the flag GRIDDED is set exactly where every mesh has a grid. Consistency, not physics."""
    system, mj_model = model
    half = mj_model.opt.timestep / 2
    packed, _, arrays = _packed(system, mj_model, True)
    for m, mesh in enumerate(system.meshes):
        if packed.ints[m, GRID] == 0:
            continue
        grid = next(a for a in arrays if a.ctypes.data <= packed.ints[m, GRID + 1] < a.ctypes.data + a.nbytes)
        assert packed.ints[m, GRID + 2] == grid.shape[1] * RATE_CONDENSED
        column = (packed.ints[m, GRID + 1] - grid.ctypes.data) // (8 * RATE_CONDENSED)
        clock = np.arange(packed.ints[m, GRID]) * half
        alone = rate_condensed(grid_rows(condensed_tables(np.asarray(mesh.tables, dtype=np.float64)),
                                         mesh.table_pitch, mesh.roll_speed, mesh.roll_offset, clock), mesh.roll_speed)
        np.testing.assert_array_equal(grid[:, column], alone)
    if len(system.meshes) == 8 and system.meshes[0].roll_offset == system.meshes[2].roll_offset:  # in phase
        assert sum(a.shape[1] for a in arrays) == 2
    assert packed.ints[0, GRIDDED] == int(all(packed.ints[m, GRID] > 0 for m in range(len(system.meshes))))


def test_clocks_off_the_grid_interpolate(model):
    """Clocks a third of a half step or 1e-6 half steps off the grid take the interpolating path: bit-identical
    loads with and without the grids."""
    system, mj_model = model
    half = mj_model.opt.timestep / 2
    k = np.random.default_rng(9).integers(0, 40000, size=10)
    clocks = np.concatenate([(k + 1.0 / 3.0) * half, (k + 1e-6) * half])
    np.testing.assert_array_equal(_loads(system, mj_model, clocks, True), _loads(system, mj_model, clocks, False))


def test_grid_length_needs_a_whole_number_of_half_steps():
    assert grid_length(3.0, 1.0, 0.5) == 6
    assert grid_length(3.0, -1.0, 0.5) == 6
    assert grid_length(3.0, 1.0, 0.7) == 0            # 4.29 half steps per period: interpolate
    assert grid_length(3.0, 0.0, 0.5) == 0            # a mesh at rest
    assert grid_length(3.0, 1.0, 3.0 / 20000) == 0    # longer than MAX_ROWS
