"""The compiled, engine-neutral system of a gear train: coordinates, springs, meshes, torques, bodies.

Coordinates are physical and small about the nominal motion: one hinge per gear station (gears of a shaft that
turn together; positive along the station's nominal rotation, the oscillatory part of the rotation) and per
separate rotor (a coupled motor), the translations x, y (and z for dof 12) of each shaft on its bearings and,
for dof 12, its rocking tx, ty about world x and y (a rigid direction has no coordinate). The mass matrix is
diagonal. Every spring or damper acts along a row: stretch = sum_j c_j q_j, load -row (k stretch + c stretch').
A mesh reads its 6 (spur) or 12 (helical) mesh coordinates as ``selection @ q[indices]``. Both engines build
from this: :mod:`gearmj.lumped` integrates it, :mod:`gearmj.mj` turns each coordinate into a MuJoCo joint of the
same name and each spring into a joint spring or a fixed tendon.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmj.geometry.spur import GearCircles
from gearmj.mesh.contact import MeshContact
from gearmj.mesh.helical import HelicalMeshTables
from gearmj.mesh.spur import MeshCycle
from gearmj.model.schema import GearPair


@dataclass(frozen=True)
class Coordinate:
    """One generalized coordinate (a MuJoCo joint of the same name)."""

    name: str          # "<shaft>_x", "<shaft>_tx", "<gear>_rot", "motor_rot", ...
    kind: str          # "slide" | "hinge"
    axis: str          # "x", "y", "z" (slides along world axes), "tx", "ty" (rocking), "spin"
    inertia: float     # kg (slides) or kg m^2 (hinges)
    speed: float = 0.0  # nominal velocity (hinges: the nominal speed, rad/s > 0)


@dataclass(frozen=True)
class Spring:
    """A linear spring-damper along a row of the coordinates (``stiffness`` 0: a damper).

    ``ground`` marks a damper to the housing on a hinge that acts on the speed deviation (a speed servo or a
    speed-dependent load): MuJoCo applies it as a velocity actuator about the nominal speed. ``offset`` is the
    stretch at which the spring is relaxed (a planet pin's position error): load -row (k (stretch - offset) + c
    stretch').
    """

    name: str
    kind: str                       # "bearing", "torsion", "coupling", "servo", "load"; planetary sets: "support",
                                    # "pin", "hold" (gearmj.system.planetary)
    indices: tuple[int, ...]
    coefficients: tuple[float, ...]
    stiffness: float
    damping: float
    ground: bool = False
    part: str = ""                  # the bearing, shaft or coupling it belongs to
    axis: str = ""                  # bearings: the world direction x, y, z, tx, ty
    offset: float = 0.0             # rest stretch, m or rad

    def row(self, size: int) -> np.ndarray:
        row = np.zeros(size)
        row[list(self.indices)] = self.coefficients
        return row


@dataclass(frozen=True)
class SystemMesh:
    """A mesh of the system: its law (spur tables or helical matrices) and where it reads the coordinates."""

    name: str
    kind: str                       # "spur" | "helical" (12-DOF law)
    pinion: str
    gear: str
    pair: GearPair                  # the pair model at this mesh's operating point
    indices: tuple[int, ...]        # coordinates the mesh reads
    selection: np.ndarray           # (6 | 12, len(indices)) mesh coordinates = selection @ q[indices]
    cycle: MeshCycle | None         # spur law (also the transverse law of a helical pair below dof 12)
    helical: HelicalMeshTables | None
    period: float                   # mesh period at the nominal speed, s
    roll_speed: float               # ds/dt = r_bp Omega_p, m/s
    roll_offset: float              # s at t = 0, m
    base_pitch: float               # lambda, m
    pinion_radius: float            # r_bp, m
    gear_radius: float              # r_bg, m
    pinion_hinge: int               # coordinate of the pinion's station (the actual phase)
    gear_hinge: int                 # coordinate of the gear's station
    frame: np.ndarray               # (2, 2) mesh x, y axes in the world
    cycles: int = 1                 # mesh cycles in the common period
    error_tables: np.ndarray | None = None   # (7, pairs, error_cycles P) spur law with eps_i over the error period
    error_cycles: int = 1           # mesh cycles after which the law repeats (the errors' period, gearmj.system.errors)
    contact: MeshContact | None = None  # the contact law (mesh.contact); None for the linear helical law
    error_loads: np.ndarray | None = None    # helical law: (error_cycles P, 2, 12) loads of eps (mesh.helical.error_loads)
    slices: np.ndarray | None = None  # helical law: (P, slices, SLICE_ROW) of one cycle (mesh.helical_contact; the
    #                                   unilateral law steps with them, the linear law's runs check face tension)
    slice_errors: np.ndarray | None = None  # helical law: (error_cycles P, slices, 2) eps_n, eps_n' per slice

    @property
    def nonlinear(self) -> bool:
        """The mesh has a contact law other than the linear one (``mesh.contact``)."""
        return self.contact is not None and self.contact.nonlinear

    @property
    def rows(self) -> int:
        return self.selection.shape[0]

    @property
    def tables(self) -> np.ndarray:
        """The spur law the engines read: the tables over the error period, else the one-cycle tables."""
        return self.cycle.tables if self.error_tables is None else self.error_tables

    @property
    def table_pitch(self) -> float:
        """Roll distance over which the law repeats (the period of :attr:`tables`), m."""
        return self.base_pitch * self.error_cycles

    @property
    def nodes(self) -> int:
        """Table positions over :attr:`table_pitch` (spur tables or helical samples)."""
        return self.tables.shape[2] if self.kind == "spur" else self.helical.stiffness.shape[0] * self.error_cycles

    def dte_row(self, size: int) -> np.ndarray:
        """(n,) delta = r_bp theta_p - r_bg theta_g + x_p - x_g along the LOA (He 2.17) as a row of the coordinates."""
        mesh = np.zeros(self.rows)
        if self.kind == "spur":
            mesh[:4] = self.pinion_radius, -self.gear_radius, 1.0, -1.0
        else:  # FULL_AXES of pinion then gear: x (LOA) at 0 and 6, theta_z at 5 and 11
            mesh[[5, 11, 0, 6]] = self.pinion_radius, -self.gear_radius, 1.0, -1.0
        row = np.zeros(size)
        np.add.at(row, list(self.indices), mesh @ self.selection)
        return row


@dataclass(frozen=True)
class GearBody:
    """A gear as a rigid body for the builders and scenes: visual geometry, inertia, axial place, tooth phase."""

    name: str
    circles: GearCircles
    reference_pressure_angle: float
    face_width: float
    visual_helix: float             # signed helix angle of the visual mesh about the world z axis, rad
    mass: float
    polar_inertia: float
    diametral_inertia: float
    axial: float                    # world z of the mid-face, m
    tooth_angle: float              # world polar angle of tooth 0 at t = 0, rad


@dataclass(frozen=True)
class StationBody:
    """Gears that turn together on one hinge, with the extra inertia turning with them (shaft, rotor, loads)."""

    coordinate: str
    gears: tuple[GearBody, ...]
    extra_inertia: float            # kg m^2
    spin: float                     # +1: nominal rotation about world +z


@dataclass(frozen=True)
class ShaftBody:
    """A shaft on its bearings: slides and rocking hinges (coordinate names, absent = rigid) and its stations."""

    name: str
    position: tuple[float, float]
    axial: float                    # world z of the translation and rocking reference point, m
    mass: float                     # own mass, kg
    slides: tuple[str, ...]         # coordinate names of the present slides (x, y, z order)
    tilts: tuple[str, ...]          # coordinate names of the present rocking hinges (tx, ty)
    tilt_inertia: float             # kg m^2
    stations: tuple[StationBody, ...]


@dataclass(frozen=True)
class RotorBody:
    """A separate rotor (the drive motor) on a coupling: its hinge, inertia and place."""

    coordinate: str
    inertia: float
    position: tuple[float, float]
    axial: float
    spin: float
    radius: float                   # drawn size, m


@dataclass(frozen=True)
class Period:
    """The common period T of all meshes (an integer number of cycles of each) or the reason there is none."""

    period: float | None            # s
    cycles: tuple[int, ...]         # mesh cycles of each mesh in T
    reason: str = ""
    repeats: int = 1                # periods of the coefficients (stiffness, damping) in T: > 1 when manufacturing
                                    # errors force the system over a longer period than its coefficients repeat


@dataclass(frozen=True)
class TrainSystem:
    """The compiled system of a train (module docstring), SI."""

    name: str
    dof: int                                        # model class: 1 (torsional), 6 (planar), 12 (spatial)
    coordinates: tuple[Coordinate, ...]
    springs: tuple[Spring, ...]
    meshes: tuple[SystemMesh, ...]
    torques: np.ndarray                             # (n,) constant loads along the coordinates, N or N m
    outputs: dict[str, tuple[np.ndarray, np.ndarray]]   # name -> (a, b): y = a.q + b.q'
    shafts: tuple[ShaftBody, ...]
    rotors: tuple[RotorBody, ...]
    period: Period
    single_pair: bool = False                       # one mesh on two shafts: pair output names
    planetary: tuple = ()                           # gearmj.system.planetary.SystemPlanetary of every set

    @property
    def size(self) -> int:
        return len(self.coordinates)

    @property
    def lumped_loads(self) -> np.ndarray:
        """(n,) the constant loads of the lumped equations: the torques, the springs' preloads k offset row and the
        centrifugal forces of turning planet carriers (MuJoCo applies the torques by actuators and has the rest
        from the springs' reference positions and its own dynamics)."""
        loads = self.torques.astype(float)
        for spring in self.springs:
            if spring.offset:
                loads += spring.stiffness * spring.offset * spring.row(self.size)
        for part in self.planetary:
            loads += part.frame_force
        return loads

    @property
    def mass(self) -> np.ndarray:
        return np.array([c.inertia for c in self.coordinates])

    @property
    def speeds(self) -> np.ndarray:
        """(n,) nominal velocities (the nominal motion about which the coordinates are small)."""
        return np.array([c.speed for c in self.coordinates])

    @property
    def reference(self) -> SystemMesh:
        return self.meshes[0]

    def index(self, name: str) -> int:
        return next(i for i, c in enumerate(self.coordinates) if c.name == name)
