"""Contact loss along a recorded run: pair loads with the mesh's contact law and the run JSON ``contact`` block.

For a mesh whose ``mesh.contact`` is ``unilateral`` or ``backlash`` (:mod:`gearmj.mesh.contact`) the pair loads of a
record are evaluated with the same rule the engines step with (:func:`gearmj.mesh.contact.flank_loads_along`) and
counted per pair: the fraction of its path-of-contact time in contact, separations (contact lost on the path),
impacts (contact regained on the path; on a coast pair a back-side impact), the peak load of each contact episode
that began with an impact and the smallest load on the path. A record counts changes between samples (a MuJoCo run,
or a lumped train run); the lumped engine's event-located pair runs count their located events instead
(:func:`gearmj.nonlinear.integrate.contact_statistics`), with the same JSON keys.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmj.mesh.contact import coast_row, flank_loads_along
from gearmj.mesh.helical_contact import slice_record


def _roll(mesh, time: np.ndarray, roll: dict | None) -> np.ndarray:
    if roll is not None and mesh.name in roll:
        return np.ascontiguousarray(roll[mesh.name], dtype=float)
    return np.ascontiguousarray(mesh.roll_speed * time + mesh.roll_offset, dtype=float)


def mesh_flank_loads(system, mesh, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray,
                     roll: dict | None = None) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """{"drive": (N, F, path), "coast": (N, F, path)} of a spur mesh with a contact law along a record (each
    (pairs, samples); the coast entry only for backlash). ``roll`` as in :func:`gearmj.system.evaluate`."""
    s = _roll(mesh, time, roll)
    size = system.size
    tables = mesh.tables  # over the error period: eps_i of the manufacturing errors
    dte = mesh.dte_row(size)
    contact = mesh.contact
    flanks = {"drive": flank_loads_along(tables, mesh.table_pitch, s, mesh.roll_speed, np.ascontiguousarray(q @ dte),
                                         np.ascontiguousarray(q_rate @ dte), contact.nonlinear)}
    if contact.coast.shape[1] > 0:
        local = np.zeros((6, size))
        local[:, list(mesh.indices)] = mesh.selection
        row = coast_row(mesh.pinion_radius, mesh.gear_radius, contact.pressure_angle) @ local
        flanks["coast"] = flank_loads_along(contact.coast, mesh.base_pitch, s, mesh.roll_speed,
                                            np.ascontiguousarray(-(q @ row) - contact.gap),
                                            np.ascontiguousarray(-(q_rate @ row)), True)
    return flanks


def flank_statistics(normal: np.ndarray, path: np.ndarray) -> dict[str, list]:
    """Per pair (rows of ``normal``, ``path``): time in contact (fraction of the path samples), separations, impacts,
    peak impact load (N) and smallest load on the path (N), from the samples of a record (module docstring)."""
    touching = normal > 0.0
    both = path[:, 1:] & path[:, :-1]
    lost = touching[:, :-1] & ~touching[:, 1:] & both
    regained = ~touching[:, :-1] & touching[:, 1:] & both
    fraction, peak, lowest = [], [], []
    for i in range(normal.shape[0]):
        on = path[i]
        fraction.append(float(touching[i, on].mean()) if on.any() else 0.0)
        lowest.append(float(normal[i, on].min()) if on.any() else 0.0)
        best = 0.0
        for start in np.flatnonzero(regained[i]) + 1:
            stop = start + int(np.argmax(~touching[i, start:])) if (~touching[i, start:]).any() else normal.shape[1]
            best = max(best, float(normal[i, start:stop].max()))
        peak.append(best)
    return {"time_in_contact": fraction, "separations": lost.sum(axis=1).tolist(), "impacts": regained.sum(axis=1).tolist(),
            "impact_load_n": peak, "min_pair_load_n": lowest}


def record_contact(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None,
                   located: bool = False) -> dict:
    """The run JSON ``contact`` block of every mesh with a contact law, keyed by mesh name (empty: all linear);
    ``located``: the record's contact changes were event-located (its ``event_located``)."""
    blocks = {}
    for mesh in system.meshes:
        if mesh.contact is None or not mesh.contact.nonlinear:
            continue
        if mesh.kind == "helical":
            blocks[mesh.name] = helical_contact_block(mesh, time, q, q_rate, roll)
            continue
        flanks = mesh_flank_loads(system, mesh, time, q, q_rate, roll)
        drive = flank_statistics(flanks["drive"][0], flanks["drive"][2])
        lost = bool(sum(drive["separations"]) > 0 or min(drive["time_in_contact"], default=1.0) < 1.0)
        names = [f"drive{i}" for i in range(flanks["drive"][0].shape[0])]
        back = 0
        if "coast" in flanks:
            coast = flank_statistics(flanks["coast"][0], flanks["coast"][2])
            names += [f"coast{i}" for i in range(flanks["coast"][0].shape[0])]
            back = int(sum(coast["impacts"]))
            drive = {key: drive[key] + coast[key] for key in drive}
        blocks[mesh.name] = contact_block(mesh.contact, names, drive, back, lost, located=located)
    return blocks


def _slice_record(mesh, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None) -> np.ndarray:
    """:func:`gearmj.mesh.helical_contact.slice_record` of a 12-DOF helical mesh along a record of the system."""
    local = q[:, list(mesh.indices)] @ mesh.selection.T
    local_rate = q_rate[:, list(mesh.indices)] @ mesh.selection.T
    return slice_record(mesh.slices, mesh.slice_errors, _roll(mesh, time, roll) / mesh.table_pitch, mesh.roll_speed,
                        np.ascontiguousarray(local), np.ascontiguousarray(local_rate), 1.0)


def lowest_line_loads(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None
                      ) -> dict[str, float]:
    """{mesh: the smallest load per unit contact-line length (N/m) of any slice on the path along a record} of the
    12-DOF helical meshes with the linear law: negative where part of a contact line pulls, which real teeth do not
    (the face lifts there: mesh.contact = "unilateral" models it); a helical planetary set's meshes at the ends of
    their contact lines (:mod:`gearmj.system.helical_set_faces`)."""
    from gearmj.system.helical_set_faces import set_line_loads

    return {mesh.name: float(_slice_record(mesh, time, q, q_rate, roll)[3].min()) for mesh in system.meshes
            if _sliced(mesh)} | set_line_loads(system, time, q, q_rate, roll)


def _sliced(mesh) -> bool:
    """A 12-DOF helical mesh of the linear law with slice tables (a pair's)."""
    return mesh.kind == "helical" and not mesh.nonlinear and mesh.slices is not None


@dataclass(frozen=True)
class FaceCheck:
    """:func:`lowest_line_loads` of a system's linear 12-DOF helical meshes for a method that works on its dense
    periodic form in the relative coordinates w (q = E w; the rigid rotation moves no mesh): harmonic balance."""

    system: object            # the TrainSystem the periodic form was assembled from
    expansion: np.ndarray     # (n, n_r) E
    period: float             # s, the system's common period

    def lowest(self, phase: np.ndarray, w: np.ndarray, w_rate: np.ndarray) -> dict[str, float]:
        """{mesh: smallest line load (N/m)} along w, w' (K, n_r) at the fractions ``phase`` (K,) of the period: the
        meshes' roll is taken at phase x the system's own period, so a system whose period was only scaled to another
        speed (:func:`gearmj.lumped.sweep.scaled_periodic`, no transmission error) is checked at its positions."""
        return lowest_line_loads(self.system, phase * self.period, w @ self.expansion.T, w_rate @ self.expansion.T)


def face_check(system, expansion: np.ndarray) -> FaceCheck | None:
    """The :class:`FaceCheck` of ``system`` (None without a linear 12-DOF helical mesh with slice tables)."""
    if not any(_sliced(mesh) for mesh in system.meshes):
        return None
    return FaceCheck(system, expansion, system.period.period)


def helical_contact_block(mesh, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None,
                          ) -> dict:
    """The ``contact`` JSON of a 12-DOF helical mesh with the unilateral law along a record: its one entry ``face``
    counts the onsets (``separations``) and ends (``impacts``) of a lift of any slice of the contact lines, the
    fraction of the line length on the path that is in contact (``time_in_contact``), the peak mesh normal load of
    an episode begun by an impact, the smallest mesh normal load (N) and ``min_line_load_n_per_m``, the smallest
    linear slice load per unit line length (negative: a slice the linear law would let pull); never event-located."""
    record = _slice_record(mesh, time, q, q_rate, roll)
    path, touching, normal = record[0], record[1], record[2]
    lifted = touching < path * (1.0 - 1e-9)
    lost, regained = ~lifted[:-1] & lifted[1:], lifted[:-1] & ~lifted[1:]
    peak = 0.0
    for start in np.flatnonzero(regained) + 1:
        stop = start + int(np.argmax(lifted[start:])) if lifted[start:].any() else len(normal)
        peak = max(peak, float(normal[start:stop].max()))
    statistics = {"time_in_contact": [float(touching.sum() / path.sum())], "separations": [int(lost.sum())],
                  "impacts": [int(regained.sum())], "impact_load_n": [peak], "min_pair_load_n": [float(normal.min())]}
    return contact_block(mesh.contact, ["face"], statistics, 0, bool(lifted.any()), located=False) | {
        "min_line_load_n_per_m": float(record[3].min())}


def contact_block(contact, names: list[str], statistics: dict, back_side_impacts: int, lost: bool,
                  located: bool) -> dict:
    """One mesh's ``contact`` JSON: law, gap, per-pair statistics, whether a drive pair lost contact on its path,
    and whether the changes were event-located."""
    return {"law": contact.name, "backlash_m": contact.gap, "pairs": names} | statistics | {
        "back_side_impacts": back_side_impacts, "contact_lost": lost, "event_located": located}


PAIR_PATH = "a pair's path"


def contact_messages(blocks: dict) -> list[str]:
    """The terminal lines of the meshes that lost contact (one per mesh)."""
    lines = []
    for name, block in blocks.items():
        if not block["contact_lost"]:
            continue
        separations, impacts = int(sum(block["separations"])), int(sum(block["impacts"]))
        where = "" if name in ("", "mesh") else f"mesh {name}: "
        lines.append(f"{where}contact lost ({block['law']} law): {separations} separation(s), {impacts} impact(s) "
                     f"({block['back_side_impacts']} back-side) in the analysed periods, peak impact load "
                     f"{max(block['impact_load_n']):.4g} N, least time in contact "
                     f"{100 * min(block['time_in_contact']):.1f} % of "
                     f"{'the contact lines on the path' if block['pairs'] == ['face'] else PAIR_PATH}.")
    return lines
