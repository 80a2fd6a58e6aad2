"""The contact lines' line loads of a helical planetary set's meshes along a record: the face check of the linear law.

Every sun-planet and ring-planet mesh of a helical set (:mod:`gearmj.system.helical_planetary`) is a linear spring
distributed along its contact lines: at a point (l, z) of a line the compression is h(l, z) . q with h affine in the
position, h = h0 + l hl + z hz (:class:`gearmj.planetary.helical_lumped.AffineRows`), and the load per unit line
length is k' h . (q + (c / k) q'), k' the mesh's stiffness density (:func:`gearmj.mesh.helical.stiffness_density`).
Along a straight contact line l and z change linearly, so the load per unit length does too and its smallest value
on a line is at one of its two ends (He 6.9's limits x_m, x_f). :func:`set_line_loads` evaluates the ends of every
line on the path at every time of a record, at the mesh's actual roll -- no table sampling -- and returns the
smallest per mesh: negative where the linear law lets part of a line pull (the face would lift there), which
:func:`gearmj.system.contact.lowest_line_loads` reports with the pair meshes' slices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmj.planetary.helical_lumped import affine_rows


@dataclass(frozen=True)
class LineLaw:
    """What the face check of one set mesh needs beyond the set's parameters."""

    central: str          # "sun" | "ring"
    planet: int           # 0-based planet index
    lag: float            # the mesh's phase lag, mesh cycles
    density: float        # stiffness per unit contact-line length, N/m^2
    damping: float        # c / k of the mesh, s


def line_roll(record, law: LineLaw, phase: np.ndarray, direction: int):
    """(the mesh's HelicalGeometry, the cycle roll distances (m) of its contact lines) at the fractions ``phase`` of
    the mesh cycle, as :func:`gearmj.planetary.helical_system.mesh_tables` samples them (lag and the axial pitch
    offset's half), for a set running in ``direction``."""
    geometry = record.helical.sun_mesh if law.central == "sun" else record.helical.ring_mesh
    pitch = geometry.transverse.base_pitch
    return geometry, np.mod((direction * phase - law.lag) * pitch + 0.5 * geometry.axial_pitch_offset, pitch)


def end_loads(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None):
    """Yield (set record, mesh name, the loads per unit length (N/m) at both ends of every contact line on the path
    along the record (a flat array), and the lines' total length (K,) m) for every mesh of the system's helical
    planetary sets (module docstring); ``roll`` the meshes' actual roll distances (m) where given, else the nominal
    roll_speed t + roll_offset."""
    meshes = {mesh.name: mesh for mesh in system.meshes}
    for record in system.planetary:
        laws = getattr(record, "line_laws", {})
        if not laws:
            continue
        expand = record.expand(system.size)
        local, local_rate = q @ expand.T, q_rate @ expand.T              # (K, six-DOF coordinates)
        params = record.helical.params
        direction = record.part.pset.operating.direction
        for name, law in laws.items():
            mesh = meshes[name]
            s = roll[name] if roll is not None and name in roll else mesh.roll_speed * time + mesh.roll_offset
            geometry, line_rolls = line_roll(record, law, np.mod(np.asarray(s, dtype=float) / mesh.base_pitch, 1.0),
                                             direction)
            lines = geometry.contact_lines(line_rolls)                   # (lines, K)
            rows = affine_rows(params, law.planet, law.central)
            parts = [(local @ row + law.damping * (local_rate @ row))[None, :] for row in (rows.h0, rows.hl, rows.hz)]
            loads = []
            for x, z in ((lines.x_m, lines.z_m), (lines.x_f, lines.z_f)):
                ell = x if law.central == "sun" else -(x + geometry.transverse.L_T)
                loads.append((law.density * (parts[0] + ell * parts[1] - params.hand * z * parts[2]))[lines.in_contact])
            yield record, name, np.concatenate(loads), lines.length.sum(axis=0)


def set_line_loads(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None
                   ) -> dict[str, float]:
    """{mesh: the smallest load per unit contact-line length (N/m) on the path along a record} of every mesh of the
    system's helical planetary sets (:func:`end_loads`)."""
    return {name: float(loads.min()) if loads.size else np.inf
            for _, name, loads, _ in end_loads(system, time, q, q_rate, roll)}


def static_face_loads(system, q: np.ndarray) -> dict[str, dict[str, float]]:
    """{set: the line loads (N/m) over one mesh cycle at the static deflection ``q`` (the time-averaged system's),
    the contact lines moving with the nominal roll at the table samples}: the smallest and largest of any mesh, the
    mean normal load over the lines' length, and the face load factor largest / mean (ISO 6336-1's K_Hbeta read
    off the linear law's distribution; above 2 part of a face would pull)."""
    out = {}
    for record in system.planetary:
        laws = getattr(record, "line_laws", {})
        if not laws:
            continue
        mesh = next(m for m in system.meshes if m.name in laws)
        samples = len(next(iter(record.normal_rows.values()))[0])
        time = np.arange(samples) / samples * mesh.base_pitch / mesh.roll_speed
        states = np.tile(q, (samples, 1))
        lowest, highest, mean = np.inf, -np.inf, []
        for own, name, loads, length in end_loads(system, time, states, np.zeros_like(states)):
            if own is record:
                lowest, highest = min(lowest, float(loads.min())), max(highest, float(loads.max()))
                mean.append((record.normal_rows[name][0] @ q) / length)
        average = float(np.mean(mean))
        out[record.name] = {"min_line_load_n_per_m": lowest, "max_line_load_n_per_m": highest,
                            "mean_line_load_n_per_m": average, "face_load_factor": highest / average}
    return out
