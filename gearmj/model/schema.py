"""Model dataclasses: every quantity is SI after parsing (m, kg, s, N, rad, K).

Each field carries its physical dimension in ``metadata["dim"]`` so that one generic reader
(:mod:`gearmj.model.loader`) turns TOML tables with unit strings into these objects. Field names are
the TOML keys. Values marked ``None`` are optional: derived from the others when absent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from gearmj.model.materials import MATERIALS


def quantity(dim: str, default=..., doc: str = ""):
    """A dataclass field holding a quantity of dimension ``dim`` (see :data:`gearmj.units.DIMENSIONS`)."""
    meta = {"dim": dim, "doc": doc}
    if default is ...:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def choice(options: tuple[str, ...], default: str, doc: str = ""):
    """A dataclass field holding one of ``options``."""
    return field(default=default, metadata={"choices": options, "doc": doc})


def table(cls, doc: str = "", optional: bool = False):
    """A nested TOML table parsed into ``cls`` (``None`` when optional and absent)."""
    meta = {"table": cls, "doc": doc, "optional": optional}
    if optional:
        return field(default=None, metadata=meta)
    return field(default_factory=cls, metadata=meta)


@dataclass(frozen=True, kw_only=True)
class Material:
    """Material of a gear body (default He Table 2.1's steel: 30e6 psi, 0.3; see :mod:`gearmj.model.materials`).

    A gear table may say ``material = "steel"`` (a preset) or give ``[<gear>.material]`` with a ``preset``
    whose values the other keys override.
    """

    PRESETS: ClassVar[dict] = MATERIALS  # name -> key values, applied by the reader under the keys given

    preset: str | None = field(default=None, metadata={"choices": tuple(MATERIALS), "doc": "named material "
                               "(gearmj.model.materials; the keys given override it; also written "
                               "<gear>.material = \"steel\"); none: He's steel"})
    youngs_modulus: float = quantity("pressure", 206.8e9, "Young's modulus E, Pa")
    poisson_ratio: float = quantity("dimensionless", 0.3, "Poisson's ratio")
    density: float = quantity("density", 7833.0, "mass density, kg/m^3")
    tensile_strength: float = quantity("pressure", 1080e6, "tensile strength R_m (plausibility bounds on speed "
                                       "and torque), Pa")


@dataclass(frozen=True, kw_only=True)
class Web:
    """A webbed gear blank (for the mass and inertia computed from the blank): hub, web disc and rim."""

    thickness: float = quantity("length", doc="axial thickness of the web disc, m")
    rim_diameter: float = quantity("length", doc="inner diameter of the rim (outer edge of the web), m")
    hub_diameter: float | None = quantity("length", None, "outer diameter of the hub (inner edge of the web); "
                                          "default the bore (no hub)")


@dataclass(frozen=True, kw_only=True)
class TipRelief:
    """Profile modification at the tooth tip (He Table 2.2, Example II-B).

    The relief starts at pinion/gear roll angle ``start_roll_angle`` (angle of the involute
    generating line at the start point, He's convention) and grows to ``depth`` at the tip, linearly
    or parabolically with roll angle.
    """

    start_roll_angle: float = quantity("angle", doc="roll angle where the relief starts, rad")
    depth: float = quantity("length", doc="relief at the tip (normal to the profile), m")
    shape: str = choice(("linear", "parabolic"), "linear", "growth of the relief with roll angle")


@dataclass(frozen=True, kw_only=True)
class Support:
    """Shaft and bearing supporting one gear (He 2.3.1, Eq. 2.5).

    Bearing stiffness is per gear (both bearings together). The shaft, if given, is a simply
    supported Euler beam of diameter ``shaft_diameter`` with the gear at distances ``span_a`` and
    ``span_b`` from the two bearings (He 2.5); ``shaft_stiffness`` overrides that formula.
    ``inf`` means rigid.
    """

    bearing_stiffness_x: float = quantity("stiffness", math.inf, "bearing stiffness along the LOA, N/m")
    bearing_stiffness_y: float = quantity("stiffness", math.inf, "bearing stiffness off the LOA, N/m")
    bearing_stiffness_z: float = quantity("stiffness", math.inf, "axial bearing stiffness (helical), N/m")
    shaft_diameter: float | None = quantity("length", None, "shaft diameter for He 2.5, m")
    span_a: float | None = quantity("length", None, "gear to first bearing, m")
    span_b: float | None = quantity("length", None, "gear to second bearing, m")
    shaft_stiffness: float | None = quantity("stiffness", None, "lateral shaft stiffness (overrides He 2.5), N/m")
    tilt_stiffness: float = quantity("torsional_stiffness", math.inf, "rocking stiffness (helical), N*m/rad")


@dataclass(frozen=True, kw_only=True)
class GearErrors:
    """Manufacturing and assembly deviations of one gear, ``[<gear>.errors]`` (docs/orders.md).

    A deviation moves the working flank along the line of action, positive for plus material; teeth are
    numbered 0..z-1 in the order they enter the mesh. Resolved by :func:`gearmj.deviations.gear_deviations`.
    """

    pitch: tuple[float, ...] | None = field(default=None, metadata={
        "list": "length",
        "doc": "single pitch deviations f_pt,j of teeth 0..z-1 (ISO 1328-1 3.2.1: f_pt,j = e_j - e_(j-1), "
               "e_j the position deviation of tooth j), m; they must close (sum to zero)"})
    grade: int | None = field(default=None, metadata={
        "integer": True, "doc": "ISO 1328-1:2013 flank tolerance class 1..11: random pitch deviations within it"})
    seed: int = field(default=0, metadata={"integer": True, "doc": "seed of the random pitch deviations"})
    runout: float = quantity("length", 0.0, "eccentricity e of the running axis, m (ISO radial runout F_r = 2 e)")
    runout_phase: float = quantity("angle", 0.0, "rotation of this gear from t = 0 at which the eccentricity most "
                                   "closes the mesh (in a train: the gear's first mesh, the one that drives it), rad")
    profile_slope: float = quantity("length", 0.0, "profile slope deviation f_Ha over the active profile "
                                    "(plus material at the tip positive), m")
    profile_form: float = quantity("length", 0.0, "profile form deviation f_fa, peak to valley of a waviness "
                                   "(positive: plus material at mid-profile for one wave), m")
    profile_form_waves: int = field(default=1, metadata={
        "integer": True, "doc": "whole waves of the profile form deviation over the active profile (>= 1)"})
    lead_slope: float = quantity("length", 0.0, "helix slope deviation f_Hb over the face width "
                                 "(plus material at +z positive), m; zero mean over the face: only the 12-DOF "
                                 "helical law takes it (K_Hbeta)")
    misalignment: float = quantity("angle", 0.0, "tilt of this gear's axis in the plane of action "
                                   "(plus material growing towards +z positive), rad; as lead_slope")


@dataclass(frozen=True, kw_only=True)
class Gear:
    """One gear of a pair (pinion or gear)."""

    teeth: int = field(metadata={"integer": True, "doc": "number of teeth (>= 5)"})
    face_width: float = quantity("length", doc="face width b, m")
    outside_diameter: float | None = quantity("length", None, "tip diameter; default from addendum_factor")
    root_diameter: float | None = quantity("length", None, "root diameter; default from dedendum_factor")
    addendum_factor: float = quantity("dimensionless", 1.0, "addendum / module")
    dedendum_factor: float = quantity("dimensionless", 1.25, "basic-rack dedendum h_fP / module (ISO 53 A: 1.25); sets the root when root_diameter is absent")
    fillet_radius_factor: float | None = quantity("dimensionless", None, "basic-rack root-fillet radius rho_fP / module = cutter tip radius, no protuberance; default ISO 53 A 0.38, or derived from root_diameter (gearmj.geometry.fillet)")
    profile_shift: float = quantity("dimensionless", 0.0, "profile shift coefficient x")
    tooth_thickness: float | None = quantity("length", None, "transverse circular tooth thickness at the reference circle")
    mass: float | None = quantity("mass", None, "mass, kg; default from the blank (gearmj.model.blank)")
    polar_inertia: float | None = quantity("inertia", None, "polar moment of inertia J, kg m^2; default from the blank")
    diametral_inertia: float | None = quantity("inertia", None, "diametral moment of inertia (rocking), kg m^2")
    bore_diameter: float = quantity("length", 0.0, "bore / rim inner diameter, m; 0 = not given: a bore of a "
                                    "third of the root diameter is assumed (with a warning)")
    roughness: float = quantity("length", 0.4e-6, "flank roughness R_avg, m: Benedict-Kelley's R_avg and, as He uses it, the roughness of the film parameter")
    material: Material = table(Material, "material: a preset name or a table")
    web: Web | None = table(Web, "webbed blank (optional; mass and inertia from the blank)", optional=True)
    tip_relief: TipRelief | None = table(TipRelief, "tip relief (optional)", optional=True)
    support: Support = table(Support, "shaft and bearings")
    errors: GearErrors | None = table(GearErrors, "manufacturing and assembly deviations (optional; docs/orders.md)",
                                      optional=True)
    derived: tuple[str, ...] = field(default=(), metadata={"internal": True})  # keys computed at loading


@dataclass(frozen=True, kw_only=True)
class OperatingPoint:
    """Nominal operating point: pinion torque and speed (the pinion drives), oil temperature."""

    torque: float = quantity("torque", doc="pinion input torque T_p, N m")
    speed: float = quantity("speed", doc="pinion speed Omega_p, rad/s")
    oil_temperature: float = quantity("temperature", 333.15, "oil inlet temperature, K")


@dataclass(frozen=True, kw_only=True)
class FrictionSettings:
    """Sliding-friction formulation (He Ch. 3, models I-V)."""

    model: str = choice(("coulomb", "benedict-kelley", "xu", "smooth-coulomb", "composite"), "coulomb")
    mu: float = quantity("dimensionless", 0.04, "Coulomb coefficient (models I, IV and the boundary regime)")
    smoothing_factor: float = quantity("dimensionless", 50.0, "Phi of the arctan law (He 3.20)")
    regime_boundaries: tuple[float, float, float] = field(
        default=(1.0, 4.0, 10.0), metadata={"tuple": 3, "doc": "film-parameter boundaries of model V"}
    )
    roughness_cutoff: float = quantity("length", 0.8e-3, "roughness filter cutoff L_X of the film parameter (He 3.22a; ISO 4288: 0.8 mm for 0.1 < Ra <= 2 um)")


@dataclass(frozen=True, kw_only=True)
class Lubricant:
    """Lubricant: a named preset, or two kinematic viscosities (ASTM D341) and a density."""

    preset: str = field(default="mil-prf-23699", metadata={"doc": "named oil (see gearmj.friction.lubricant)"})
    viscosity_1: float | None = quantity("kinematic_viscosity", None, "kinematic viscosity at temperature_1")
    temperature_1: float | None = quantity("temperature", None, "first reference temperature")
    viscosity_2: float | None = quantity("kinematic_viscosity", None, "kinematic viscosity at temperature_2")
    temperature_2: float | None = quantity("temperature", None, "second reference temperature")
    density: float | None = quantity("density", None, "density at 15 C")
    pressure_viscosity: float | None = quantity("inverse_pressure", None, "pressure-viscosity coefficient alpha")


@dataclass(frozen=True, kw_only=True)
class DampingSettings:
    """Viscous damping ratios of the mesh (He 2.8) and of the shaft-bearing supports (He 2.13-2.16)."""

    mesh_ratio: float = quantity("dimensionless", 0.02, "mesh damping ratio zeta_m")
    mesh_law: str = choice(("proportional", "constant", "per-pair"), "proportional",
                           "mesh damping law (gearmj.mesh): 2 zeta k_i / omega_m, 2 zeta sqrt(k_m m_e) shared, 2 zeta sqrt(k_i m_e) (He 2.8)")
    bearing_ratio: float = quantity("dimensionless", 0.02, "shaft-bearing damping ratio zeta_B")


#: ``mesh.contact`` and ``mesh.backlash`` (a pair's [mesh] table and every train mesh): choice / quantity arguments
CONTACT_CHOICE = (("linear", "unilateral", "backlash"), "linear",
                  "tooth contact: linear (He's LTV law, loads may go negative), unilateral (teeth separate), "
                  "backlash (separation and coast-flank impacts across the gap)")
BACKLASH_QUANTITY = ("length", None, "gap between drive and coast flanks along the line of action, m; default from "
                     "the tooth thicknesses and centre distance (gearmj info)")


@dataclass(frozen=True, kw_only=True)
class MeshSettings:
    """The contact law of the mesh (gearmj.mesh.contact, docs/contact-loss.md)."""

    contact: str = choice(*CONTACT_CHOICE)
    backlash: float | None = quantity(*BACKLASH_QUANTITY)


@dataclass(frozen=True, kw_only=True)
class StiffnessSettings:
    """How the tooth-pair stiffness k_i(t) is obtained (He 2.2.3)."""

    method: str = choice(("pem", "rectangular", "table"), "pem")
    table: str | None = field(default=None, metadata={"doc": "CSV file for method = table (relative to the model)"})
    single_pair: float | None = quantity("stiffness", None, "single-pair stiffness for method = rectangular")
    positions: int = field(default=256, metadata={"integer": True, "doc": "positions per mesh cycle"})
    fillet_foundation: bool = field(default=True, metadata={"doc": "include the Sainsot fillet-foundation term"})


@dataclass(frozen=True, kw_only=True)
class SolverSettings:
    """Dynamic-run settings."""

    engine: str = choice(("lumped", "mujoco"), "lumped")
    dof: int = field(default=6, metadata={"integer": True, "doc": "1 (SDOF), 6 (spur) or 12 (helical)"})
    method: str = choice(("shooting", "time"), "shooting")
    integrator: str = choice(("rk4", "scipy"), "rk4", "lumped: compiled fixed-step RK4 or scipy solve_ivp (DOP853)")
    cycles: int = field(default=40, metadata={"integer": True, "doc": "mesh cycles for time integration"})
    steps_per_cycle: int = field(default=512, metadata={"integer": True, "doc": "RK4 steps per mesh cycle"})
    harmonics: int = field(default=10, metadata={"integer": True, "doc": "mesh orders reported"})
    timestep: float | None = quantity("time", None, "fixed timestep (overrides steps_per_cycle)")


def point(count: int, doc: str):
    """An optional list of ``count`` lengths (a point), ``None`` = derived."""
    return field(default=None, metadata={"tuple": count, "dim": "length", "doc": doc})


@dataclass(frozen=True, kw_only=True)
class HousingSettings:
    """Source-path-receiver settings of He 5.3-5.4: one simply supported housing plate, bearings, receiver.

    The plate is the open replacement of He's FE housing model (gearmj.acoustics). Points are (x, y) on
    the plate from one corner, the field point (x, y, z) with z > 0 in front of the plate, m.
    """

    length_x: float = quantity("length", 0.30, "plate edge along x, m")
    length_y: float = quantity("length", 0.25, "plate edge along y, m")
    thickness: float = quantity("length", 6e-3, "plate thickness, m")
    youngs_modulus: float = quantity("pressure", 206e9, "plate Young's modulus, Pa")
    poisson_ratio: float = quantity("dimensionless", 0.3, "plate Poisson's ratio")
    density: float = quantity("density", 7850.0, "plate density, kg/m^3")
    modal_damping: float = quantity("dimensionless", 0.02, "modal damping ratio of the plate")
    pinion_bearing: tuple[float, float] | None = point(2, "pinion bearing on the plate; default (0.25 L_x, 0.4 L_y)")
    gear_bearing: tuple[float, float] | None = point(2, "gear bearing; default the pinion's + centre distance along x")
    sensor: tuple[float, float] | None = point(2, "velocity sensor on the plate; default its centre")
    field_point: tuple[float, float, float] | None = point(3, "receiver; default 1 m above the plate centre")
    normal_angle: float | None = quantity("angle", None, "LOA to plate-normal angle; default the transverse pressure angle")
    bearing_share: float = quantity("dimensionless", 0.5, "share of a shaft's bearing force through this plate (He 5.12)")
    substitute_sources: int = field(default=100, metadata={"integer": True, "doc": "substitute monopoles (1-250)"})
    frf: str | None = field(default=None, metadata={"doc": "CSV of measured/FE sensor mobilities (relative to the model)"})
    air_density: float = quantity("density", 1.204, "air density, kg/m^3 (20 C)")
    sound_speed: float = quantity("velocity", 343.2, "speed of sound, m/s (20 C)")


@dataclass(frozen=True, kw_only=True)
class PairGeometryInput:
    """Shared cutting data of the pair."""

    module: float | None = quantity("length", None, "module m (give module or diametral_pitch)")
    diametral_pitch: float | None = quantity("inverse_length", None, "diametral pitch P = 1/m, 1/m")
    pressure_angle: float = quantity("angle", math.radians(20.0), "reference pressure angle")
    helix_angle: float = quantity("angle", 0.0, "reference helix angle beta (0 for spur)")
    pitch_plane: str = choice(("transverse", "normal"), "transverse", "plane of module and pressure angle")
    center_distance: float | None = quantity("length", None, "operating centre distance; default standard")


@dataclass(frozen=True, kw_only=True)
class GearPair:
    """A complete gear-pair model: geometry, inertia, supports and operating point, all SI."""

    pinion: Gear = field(metadata={"table": Gear, "required": True, "doc": "the driving gear"})
    gear: Gear = field(metadata={"table": Gear, "required": True, "doc": "the driven gear"})
    pair: PairGeometryInput = field(metadata={"table": PairGeometryInput, "required": True, "doc": "cutting data"})
    operating: OperatingPoint = field(metadata={"table": OperatingPoint, "required": True, "doc": "torque, speed"})
    name: str = field(default="", metadata={"doc": "title of the model"})
    friction: FrictionSettings = table(FrictionSettings, "sliding friction")
    lubricant: Lubricant = table(Lubricant, "lubricant")
    damping: DampingSettings = table(DampingSettings, "damping ratios")
    stiffness: StiffnessSettings = table(StiffnessSettings, "mesh stiffness method")
    mesh: MeshSettings = table(MeshSettings, "tooth contact law: linear, unilateral, backlash")
    solver: SolverSettings = table(SolverSettings, "dynamic-run settings")
    housing: HousingSettings = table(HousingSettings, "housing plate and receiver (gearmj noise)")
    source: Path | None = field(default=None, metadata={"internal": True})

    @property
    def transverse_module(self) -> float:
        """Transverse module m_t, m."""
        m = self.pair.module if self.pair.module is not None else 1.0 / self.pair.diametral_pitch
        if self.pair.pitch_plane == "normal":
            return m / math.cos(self.pair.helix_angle)
        return m

    @property
    def transverse_pressure_angle(self) -> float:
        """Transverse reference pressure angle alpha_t, rad."""
        if self.pair.pitch_plane == "normal":
            return math.atan(math.tan(self.pair.pressure_angle) / math.cos(self.pair.helix_angle))
        return self.pair.pressure_angle

    @property
    def normal_module(self) -> float:
        """Normal module m_n = m_t cos(beta), m."""
        return self.transverse_module * math.cos(self.pair.helix_angle)

    @property
    def normal_pressure_angle(self) -> float:
        """Normal reference pressure angle alpha_n, tan(alpha_n) = tan(alpha_t) cos(beta), rad."""
        return math.atan(math.tan(self.transverse_pressure_angle) * math.cos(self.pair.helix_angle))

    @property
    def is_helical(self) -> bool:
        return abs(self.pair.helix_angle) > 0.0
