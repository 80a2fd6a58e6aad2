"""Manufacturing errors with a contact law (mesh.contact = unilateral): the pair load k_i (delta - eps_i) while positive.

Independent check: the quasi-static load sharing of a tooth standing e proud with its neighbour in the double-contact
zone, k_0 (delta + e) + k_n delta = W, unloads the neighbour when e > W / k_0 (k_0 <= max k_i). On the lightly
loaded NASA pair (10 N m, 1000 rpm, event-located shooting over the revolution) a tooth 3 W / max k_i proud makes
the teeth separate in one episode per revolution, at that tooth's engagement (the run's ``contact`` block counts the
separations, the bounces after the impact included); 0.3 W / max k_i (below the threshold even with a dynamic
overshoot of 2) gives none.
Consistency check (labelled): the compiled contact law over the error period against the numpy reference.
"""

from __future__ import annotations

import numpy as np

from gearmj.lumped.run import run_lumped
from gearmj.mesh.spur import STIFFNESS
from gearmj.model.loader import load_train
from gearmj.system import compile_system
from gearmj.system.compiled import apply_meshes, pack_meshes
from gearmj.system.reference_loads import reference_loads

from test_errors_engines import SPUR, displaced_tooth

LIGHT = ['mesh.contact="unilateral"', 'operating.torque="10 N*m"', 'operating.speed="1000 rpm"', "friction.mu=0"]


def proud_tooth_run(share: float):
    """(result, mesh) of a run with pinion tooth 0 standing ``share`` W / max k_i proud."""
    perfect = compile_system(load_train(SPUR, LIGHT), 6).meshes[0]
    threshold = perfect.pair.operating.torque / perfect.pinion_radius / perfect.cycle.tables[STIFFNESS].max()
    train = load_train(SPUR, LIGHT + [f"pinion.errors.pitch={displaced_tooth(25, share * threshold)}"])
    system = compile_system(train, 6)
    return run_lumped(train, 6, system=system), system.meshes[0]


def lost_rolls(result, mesh) -> np.ndarray:
    """Roll distances (in base pitches since the start of the revolution) of the samples at which a pair on its path
    (stiffness above 1 % of the largest) carries no load."""
    roll = np.mod(mesh.roll_speed * result.time + mesh.roll_offset, mesh.table_pitch)
    nodes = mesh.tables.shape[2]
    grid = np.arange(nodes) * (mesh.table_pitch / nodes)
    peak = mesh.tables[STIFFNESS].max()
    lost = []
    for i in range(mesh.tables.shape[1]):
        on_path = np.interp(roll, grid, mesh.tables[STIFFNESS, i], period=mesh.table_pitch) > 0.01 * peak
        lost.append(roll[on_path & (result.outputs[f"normal_{i}_n"] <= 0)])
    return np.concatenate(lost) / mesh.base_pitch


def test_a_large_pitch_error_separates_the_teeth_once_per_revolution():
    """3 W / max k_i: contact lost, separations counted (measured 21 events in the episode), all within the first
    2.3 mesh cycles of the 25 (the proud tooth meshes over the first 1.43, then the next pair bounces)."""
    result, mesh = proud_tooth_run(3.0)
    contact = result.extra["contact"]
    assert contact["contact_lost"] and sum(contact["separations"]) >= 1 and mesh.error_cycles == 25
    lost = lost_rolls(result, mesh)
    assert lost.size > 0 and lost.max() < 3.0
    assert any("contact lost" in w for w in result.warnings)


def test_a_small_pitch_error_keeps_the_teeth_in_contact():
    result, mesh = proud_tooth_run(0.3)
    contact = result.extra["contact"]
    assert not contact["contact_lost"] and sum(contact["separations"]) == 0 and sum(contact["impacts"]) == 0
    assert lost_rolls(result, mesh).size == 0


def test_compiled_contact_law_reads_the_errors():
    """Consistency (plumbing): apply_meshes on the unilateral law over the error period equals the reference at
    random states near contact, and the errors change the loads."""
    errors = [f"pinion.errors.pitch={displaced_tooth(25, 2e-6)}", 'gear.errors.runout="3 um"']
    system = compile_system(load_train(SPUR, LIGHT + errors), 6)
    packed = pack_meshes(system)
    plain = pack_meshes(compile_system(load_train(SPUR, LIGHT), 6))
    rng = np.random.default_rng(5)
    row = system.meshes[0].dte_row(system.size)
    for _ in range(6):
        q = rng.normal(size=system.size) * 1e-7 + row / (row @ row) * 1e-6   # about 1 um approach
        rate, clock = rng.normal(size=system.size) * 1e-4, rng.uniform(0, 0.06)
        out, bare = np.zeros(system.size), np.zeros(system.size)
        apply_meshes(q, rate, clock, 1.0, out, packed.ints, packed.floats, packed.work)
        apply_meshes(q, rate, clock, 1.0, bare, plain.ints, plain.floats, plain.work)
        reference = reference_loads(system, q, rate, clock)
        assert np.abs(out - reference).max() <= 1e-12 * np.abs(reference).max()
        assert np.abs(out - bare).max() > 1e-3 * np.abs(bare).max()
