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


def set_line_loads(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray, roll: dict | None = None
                   ) -> dict[str, float]:
    """{mesh: the smallest load per unit contact-line length (N/m) on the path along a record} of every mesh of the
    system's helical planetary sets (module docstring); ``roll`` the meshes' actual roll distances (m) where given,
    else the nominal roll_speed t + roll_offset."""
    meshes = {mesh.name: mesh for mesh in system.meshes}
    out = {}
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
            lines = geometry.contact_lines(line_rolls)
            rows = affine_rows(params, law.planet, law.central)
            parts = [(local @ row + law.damping * (local_rate @ row))[None, :] for row in (rows.h0, rows.hl, rows.hz)]
            lowest = np.inf
            for x, z in ((lines.x_m, lines.z_m), (lines.x_f, lines.z_f)):
                ell = x if law.central == "sun" else -(x + geometry.transverse.L_T)
                load = law.density * (parts[0] + ell * parts[1] - params.hand * z * parts[2])
                if lines.in_contact.any():                              # (lines, K)
                    lowest = min(lowest, float(load[lines.in_contact].min()))
            out[name] = lowest
    return out
