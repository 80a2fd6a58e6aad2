"""Involute gear bodies as triangle meshes (trimesh) for MuJoCo visual geoms.

The transverse outline of a gear is built from its circles (:class:`gearmj.geometry.spur.GearCircles`):
each tooth has two involute flanks from max(base, root) radius to the tip, a tip land, and a root
land on the root circle (the flank is radial below the base circle; fillets are not drawn). The half
tooth angle at radius r is psi(r) = s/(2 r) from ``GearCircles.thickness_at`` (involute relation
s_r = 2 r (s/(2 r_ref) + inv(alpha_t) - inv(alpha_r))). A spur gear is this outline extruded over the
face width; a helical gear twists each transverse section by z tan(beta)/r_ref (the reference helix), an
internal (ring) gear too, with beta signed by the hand (> 0 right).
The meshes are visual only: they never collide and carry no mass.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

from gearmj.geometry.spur import GearCircles

FLANK_POINTS = 12  # points per involute flank
LAND_POINTS = 3  # points on each tip and root land


def transverse_outline(circles: GearCircles, reference_pressure_angle: float, first_tooth_angle: float) -> np.ndarray:
    """Closed outline (K, 2) of the gear in its body frame, counter-clockwise, m.

    ``first_tooth_angle`` is the polar angle of the centre line of tooth 0, rad.
    """
    r_low = max(circles.base_radius, circles.root_radius)
    radii = np.linspace(r_low, circles.tip_radius, FLANK_POINTS)
    half = circles.half_angle(radii, reference_pressure_angle)
    pitch = 2 * math.pi / circles.teeth
    tip_half = half[-1]
    points: list[tuple[float, float]] = []
    radial_foot = circles.root_radius < r_low  # flank continues radially down to the root circle
    for k in range(circles.teeth):
        centre = first_tooth_angle + k * pitch
        if radial_foot:
            points.append((circles.root_radius, centre - half[0]))
        points.extend((r, centre - h) for r, h in zip(radii, half))
        points.extend((circles.tip_radius, a)
                      for a in np.linspace(centre - tip_half, centre + tip_half, LAND_POINTS + 2)[1:-1])
        points.extend((r, centre + h) for r, h in zip(radii[::-1], half[::-1]))
        if radial_foot:
            points.append((circles.root_radius, centre + half[0]))
        points.extend((circles.root_radius, a)
                      for a in np.linspace(centre + half[0], centre + pitch - half[0], LAND_POINTS + 2)[1:-1])
    polar = np.array(points)
    return np.column_stack([polar[:, 0] * np.cos(polar[:, 1]), polar[:, 0] * np.sin(polar[:, 1])])


def gear_mesh(circles: GearCircles, reference_pressure_angle: float, face_width: float, helix_angle: float = 0.0,
              first_tooth_angle: float = 0.0, layers: int | None = None) -> trimesh.Trimesh:
    """Watertight mesh of a spur (helix_angle = 0) or helical gear, centred on its axis (z), m.

    The outline is star-shaped about the axis, so the end faces are triangle fans from the centre.
    A helical gear gets ``layers`` transverse sections (default 8) each twisted by z tan(beta)/r_ref.
    """
    outline = transverse_outline(circles, reference_pressure_angle, first_tooth_angle)
    count = len(outline)
    z_levels, twist = twist_levels(face_width, helix_angle, circles.reference_radius, layers)
    layers = len(z_levels)
    rings = [np.column_stack([rotated(outline, angle), np.full(count, z)]) for z, angle in zip(z_levels, twist)]
    vertices = np.vstack(rings + [np.array([[0.0, 0.0, z_levels[0]], [0.0, 0.0, z_levels[-1]]])])
    idx = np.arange(count)
    nxt = (idx + 1) % count
    faces = []
    for layer in range(layers - 1):
        lo, hi = layer * count, (layer + 1) * count
        faces.append(np.column_stack([lo + idx, lo + nxt, hi + nxt]))
        faces.append(np.column_stack([lo + idx, hi + nxt, hi + idx]))
    bottom_centre, top_centre = layers * count, layers * count + 1
    top = (layers - 1) * count
    faces.append(np.column_stack([np.full(count, bottom_centre), nxt, idx]))
    faces.append(np.column_stack([np.full(count, top_centre), top + idx, top + nxt]))
    return trimesh.Trimesh(vertices=vertices, faces=np.vstack(faces), process=True)


def twist_levels(face_width: float, helix_angle: float, reference_radius: float, layers: int | None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """(z, twist): the transverse sections' axial positions over the face (m, centred) and their turn z tan(beta) /
    r_ref about the axis (rad, the reference helix; counter-clockwise seen from +z for a right hand, beta > 0):
    ``layers`` sections, by default 2 for a spur gear and 8 for a helical one."""
    if layers is None:
        layers = 2 if helix_angle == 0.0 else 8
    z_levels = np.linspace(-face_width / 2, face_width / 2, layers)
    return z_levels, z_levels * math.tan(helix_angle) / reference_radius


def rotated(points: np.ndarray, angle: float) -> np.ndarray:
    """``points`` (K, 2) turned counter-clockwise by ``angle`` (rad) about the origin."""
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]])


def stl_bytes(mesh: trimesh.Trimesh) -> bytes:
    """Binary STL of ``mesh`` (the format MuJoCo reads for mesh assets)."""
    return mesh.export(file_type="stl")


def ring_mesh(circles, reference_pressure_angle: float, face_width: float, rim_radius: float,
              first_tooth_angle: float = 0.0, helix_angle: float = 0.0, layers: int | None = None) -> trimesh.Trimesh:
    """Watertight mesh of an internal (ring) gear with a rim of outside radius ``rim_radius``, centred on its axis.

    ``circles`` is a :class:`gearmj.geometry.internal.RingCircles`: each internal tooth has two involute flanks from
    the root (outer) circle in to the tip (inner) circle, with the half tooth angle growing outwards; the root lands
    lie on the root circle. The toothed inner outline and the rim circle are joined at equal polar angles. A helical
    ring (``helix_angle`` signed by its hand as :func:`gear_mesh`'s) twists its sections as an external gear does:
    meshing with a planet on a parallel axis needs the planet's hand (the tooth surfaces at the contact move alike).
    """
    r_root = circles.root_radius
    radii = np.linspace(circles.tip_radius, r_root, FLANK_POINTS)
    half = circles.half_angle(radii, reference_pressure_angle)
    pitch = 2 * math.pi / circles.teeth
    points: list[tuple[float, float]] = []
    for k in range(circles.teeth):
        centre = first_tooth_angle + k * pitch
        points.extend((r, centre - h) for r, h in zip(radii[::-1], half[::-1]))
        points.extend((circles.tip_radius, a) for a in np.linspace(centre - half[0], centre + half[0],
                                                                   LAND_POINTS + 2)[1:-1])
        points.extend((r, centre + h) for r, h in zip(radii, half))
        points.extend((r_root, a) for a in np.linspace(centre + half[-1], centre + pitch - half[-1],
                                                       LAND_POINTS + 2)[1:-1])
    polar = np.array(points)
    inner = np.column_stack([polar[:, 0] * np.cos(polar[:, 1]), polar[:, 0] * np.sin(polar[:, 1])])
    outer = np.column_stack([rim_radius * np.cos(polar[:, 1]), rim_radius * np.sin(polar[:, 1])])
    count = len(polar)
    z_levels, twist = twist_levels(face_width, helix_angle, circles.reference_radius, layers)
    top = len(z_levels) - 1
    # per section: its inner outline, then its rim; vertex (section j, wall w, point i) at (2 j + w) count + i
    vertices = np.vstack([np.column_stack([rotated(points, angle), np.full(count, z)])
                          for z, angle in zip(z_levels, twist) for points in (inner, outer)])
    idx = np.arange(count)
    nxt = (idx + 1) % count
    faces = []
    # (a, b): quads a_i b_i b_i+1 a_i+1 face +z for the top, the axis for the inner wall; flipped: bottom, outer wall
    walls = [(0, count, True), (2 * top * count, (2 * top + 1) * count, False)]
    for j in range(top):
        walls += [(2 * j * count, 2 * (j + 1) * count, False), ((2 * j + 1) * count, (2 * j + 3) * count, True)]
    for a, b, flip in walls:
        quads = [np.column_stack([a + idx, b + idx, b + nxt]), np.column_stack([a + idx, b + nxt, a + nxt])]
        faces += [q[:, ::-1] if flip else q for q in quads]
    return trimesh.Trimesh(vertices=vertices, faces=np.vstack(faces), process=True)


def plate_mesh(radius: float, thickness: float, sections: int = 64) -> trimesh.Trimesh:
    """A disc of ``radius`` and ``thickness`` (a planet carrier's plate), centred on its axis."""
    return trimesh.creation.cylinder(radius=radius, height=thickness, sections=sections)
