"""A planetary set as a part of a gear train: its checks, kinematics, static torques and resolved form.

In the train a set is an edge between the shafts of its two turning members; the third member is held by the
housing. Kinematics (Willis, z_s (w_s - w_c) = -z_r (w_r - w_c)), each as (forward input -> forward output):

* ring held (sun -> carrier): w_c = w_s z_s / (z_s + z_r), same sense as the sun;
* carrier held, a star set (sun -> ring): w_r = -w_s z_s / z_r, the opposite sense;
* sun held (carrier -> ring): w_r = w_c (1 + z_s / z_r), same sense as the carrier.

Either end may be the drive side. Driven at the forward input the power flows sun -> planets -> ring in the
carrier frame; driven at the forward output (the carrier driving the sun with the ring held: the step-up stage of
a wind turbine; the ring driving the sun or the carrier) the set is the same set running backwards
(:mod:`gearmj.planetary.model`, ``direction = -1``), with the same static loads on the same flanks. Static torques
(frictionless, Willis): T_s : T_r : T_c = 1 : z_r / z_s : -(1 + z_r / z_s); the train's power balance gives the
torque of the member on the load side, and :data:`SUN_SHARE` the sun's. A differential (no member held) and two
held members are refused with a sentence naming the part. :func:`planetary_part` builds the phase-A description
(:class:`gearmj.planetary.model.PlanetarySet`) of a set at its operating point in the train and runs the phase-A
geometry checks (assembly, centre distances, interference, neighbours), their errors named by the part.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from fractions import Fraction

from gearmj.errors import ModelError
from gearmj.model.planetary_schema import MEMBERS, PlanetaryInput
from gearmj.model.schema import Gear, Support

#: members that may be held, and the (input, output) members of each when the power flows sun -> ring in the
#: carrier frame (direction +1)
FORWARD = {"ring": ("sun", "carrier"), "carrier": ("sun", "ring"), "sun": ("carrier", "ring")}
#: |T_s / T_m| of each member (Willis, T_s : T_r : T_c = 1 : z_r / z_s : -(1 + z_r / z_s)) as a function of z_s, z_r
SUN_SHARE = {"sun": lambda z_s, z_r: Fraction(1), "ring": lambda z_s, z_r: Fraction(z_s, z_r),
             "carrier": lambda z_s, z_r: Fraction(z_s, z_s + z_r)}


@dataclass(frozen=True)
class MemberPart:
    """A central member: the train shaft it turns with (None when held), its joint or hold, its nominal speed."""

    name: str                       # "sun" | "ring" | "carrier"
    shaft: str | None
    fixed: bool
    joint_stiffness: float          # to its shaft, or of the hold, N m/rad (inf: rigid)
    joint_damping_ratio: float
    speed: float                    # nominal speed in the sense of the sun's static torque, rad/s
    bearing_stiffness: float        # isotropic housing bearing, N/m (inf: rigid, 0: floating)


@dataclass(frozen=True)
class PlanetaryPart:
    """A resolved planetary set: the phase-A set at its operating point, its members and its place in the world."""

    name: str
    pset: object                    # gearmj.planetary.model.PlanetarySet (sun torque and speed, held member)
    geometry: object                # gearmj.planetary.geometry.PlanetaryGeometry (checked)
    members: dict[str, MemberPart]
    output: str                     # the member on the load side (FORWARD's output, or its input running backwards)
    sense: float                    # +1: the sun's static torque is about world +z (counter-clockwise)
    position: tuple[float, float]   # the set's axis in the world xy plane, m
    axial: float                    # world z of the mid-face, m
    angle: float                    # world polar angle of planet 1 at t = 0, rad
    rim_radius: float               # outside radius of the ring's rim, m
    pin_errors: tuple[tuple[float, float], ...]   # (radial, tangential) per planet, m

    @property
    def planets(self) -> int:
        return self.pset.planets

    @property
    def fixed(self) -> str:
        return self.pset.operating.fixed

    @property
    def direction(self) -> int:
        """+1: driven at FORWARD's input; -1: driven at its output, the set running backwards (module doc)."""
        return self.pset.operating.direction

    @property
    def input(self) -> str:
        """The driven member (on the drive side)."""
        return next(m for m in FORWARD[self.fixed] if m != self.output)

    @property
    def sun_shaft(self) -> str | None:
        return self.members["sun"].shaft

    @property
    def forward_shafts(self) -> tuple[str, str]:
        """The shafts of FORWARD's (input, output) members."""
        return tuple(self.members[m].shaft for m in FORWARD[self.fixed])

    @property
    def output_shaft(self) -> str:
        return self.members[self.output].shaft

    @property
    def mesh_period(self) -> float:
        """The period of every mesh of the set in the carrier frame, lambda / (r_bs |w_s - w_c|), s."""
        sun = self.geometry.sun_mesh
        relative = abs(self.members["sun"].speed - self.members["carrier"].speed)
        return sun.base_pitch / (sun.pinion.base_radius * relative)

    def world_angle(self, psi: float) -> float:
        """World polar angle at t = 0 of the carrier-frame angle ``psi`` (measured in the sun's sense), rad."""
        return self.angle + self.sense * psi


def held_member(name: str, set_input: PlanetaryInput) -> str:
    """The held member of set ``name`` (checked: exactly one member held, the others on shafts)."""
    prefix = f"planetary.{name}"
    held = [m for m in MEMBERS if getattr(set_input, m).fixed]
    for m in MEMBERS:
        member = getattr(set_input, m)
        if member.fixed and member.shaft is not None:
            raise ModelError(f"{prefix}.{m}: give either shaft = {member.shaft!r} or fixed = true, not both.")
    if len(held) != 1:
        raise ModelError(f"{prefix}: {'no member is' if not held else ' and '.join(held) + ' are'} held; hold exactly "
                         "one of sun, ring and carrier (fixed = true) and connect the others to shafts (a "
                         "differential with two inputs is not supported).")
    for m in MEMBERS:
        if m not in held and getattr(set_input, m).shaft is None:
            raise ModelError(f"{prefix}.{m}.shaft is missing: the {m} must turn with a shaft of the train (or be the "
                             "held member).")
    return held[0]


def check_planetary(name: str, set_input: PlanetaryInput, shafts: dict) -> None:
    """The references and options of set ``name`` (module docstring); ``shafts`` the train's shaft tables."""
    from gearmj.model.validate import validate_planetary_keys

    prefix = f"planetary.{name}"
    validate_planetary_keys(name, set_input)  # ranges first: the train's kinematics use the tooth counts
    held_member(name, set_input)
    if set_input.helix_angle != 0.0:
        check_helix(name, set_input)
    if (set_input.module is None) == (set_input.diametral_pitch is None):
        raise ModelError(f"{prefix}: give exactly one of module and diametral_pitch.")
    used = {}
    for m in MEMBERS:
        member = getattr(set_input, m)
        if member.shaft is None:
            continue
        if member.shaft not in shafts:
            raise ModelError(f"{prefix}.{m}.shaft = {member.shaft!r} is not a shaft of the train; shafts: "
                             f"{', '.join(sorted(shafts))}.")
        if member.shaft in used:
            raise ModelError(f"{prefix}: the {used[member.shaft]} and the {m} turn with the same shaft "
                             f"{member.shaft!r}; give each its own shaft.")
        used[member.shaft] = m
        if member.torsional_stiffness is None and shafts[member.shaft].gears:
            raise ModelError(f"{prefix}.{m}.torsional_stiffness is missing: shaft {member.shaft!r} carries gears, so "
                             f"the {m} is joined to it by a torsional stiffness (a rigid joint would tie the {m}'s "
                             "lateral motion to the shaft's).")
    for m in MEMBERS:
        member = getattr(set_input, m)
        for key in ("torsional_stiffness", "bearing_stiffness"):
            value = getattr(member, key)
            if value is not None and not value >= 0 or (key == "torsional_stiffness" and value == 0):
                raise ModelError(f"{prefix}.{m}.{key} = {value!r} must be positive"
                                 f"{' (0: floating)' if key == 'bearing_stiffness' else ''}.")
        if not 0 <= member.torsional_damping_ratio < 1:
            raise ModelError(f"{prefix}.{m}.torsional_damping_ratio = {member.torsional_damping_ratio!r} must be >= 0 "
                             "and < 1.")
    planet = set_input.planet
    for key in ("radial_stiffness", "tangential_stiffness"):
        value = getattr(planet, key)
        if not (value > 0 and math.isfinite(value)):
            raise ModelError(f"{prefix}.planet.{key} = {value!r} must be positive and finite (the planet floats on "
                             "its pin bearing; a rigid pin is not supported).")
    for key in ("radial_pin_errors", "tangential_pin_errors"):
        values = getattr(planet, key)
        if values and len(values) != set_input.planets:
            raise ModelError(f"{prefix}.planet.{key} has {len(values)} values; the set has {set_input.planets} "
                             "planets.")


def set_helix(set_input: PlanetaryInput):
    """The :class:`gearmj.planetary.model.Helix` of a set (None for a spur set); absent member hands follow the
    planets' (the sun the other hand, the ring the same)."""
    from gearmj.planetary.model import Helix

    if set_input.helix_angle == 0.0:
        return None
    other = "left" if set_input.hand == "right" else "right"
    return Helix(abs(set_input.helix_angle), set_input.sun_hand or other, set_input.hand,
                 set_input.ring_hand or set_input.hand, set_input.pitch_plane)


def check_helix(name: str, set_input: PlanetaryInput) -> None:
    """A helical set: consistent hands and angle (:func:`gearmj.planetary.helical_set.planet_hand`), and its planets'
    axial and tilting pin stiffnesses given (one ModelError sentence each)."""
    from gearmj.planetary.helical_set import planet_hand

    prefix = f"planetary.{name}"
    if set_input.helix_angle < 0:
        raise ModelError(f"{prefix}.helix_angle = {math.degrees(set_input.helix_angle):.6g} deg: give the angle "
                         "positive and the planets' helix as hand = \"right\" or \"left\".")
    planet_hand(set_helix(set_input), prefix)
    for key in ("axial_stiffness", "tilt_stiffness"):
        value = getattr(set_input.planet, key)
        if value is None or not (value > 0 and math.isfinite(value)):
            raise ModelError(f"{prefix}.planet.{key} = {value!r}: a helical set needs it positive and finite (the "
                             "planet's axial and tilting freedom on its pin; a rigid pin is not supported).")


def speed_ratio(sun_teeth: int, ring_teeth: int, fixed: str) -> Fraction:
    """FORWARD's output speed over its input speed, signed about the same axis (module docstring), exactly."""
    if fixed == "ring":
        return Fraction(sun_teeth, sun_teeth + ring_teeth)
    if fixed == "sun":
        return 1 + Fraction(sun_teeth, ring_teeth)
    return -Fraction(sun_teeth, ring_teeth)


def mesh_frequency_ratio(sun_teeth: int, ring_teeth: int, fixed: str) -> Fraction:
    """The set's mesh frequency (carrier frame) over FORWARD's input speed in revolutions per second, exactly:
    z_s |w_s - w_c| / |w_in| (z_s z_r / (z_s + z_r) with the ring held, z_s otherwise)."""
    return sun_teeth * (1 - speed_ratio(sun_teeth, ring_teeth, fixed) if fixed == "ring" else 1)


def _module(set_input: PlanetaryInput) -> float:
    return set_input.module if set_input.module is not None else 1.0 / set_input.diametral_pitch


def planetary_part(name: str, set_input: PlanetaryInput, sun_torque: float, sun_speed: float, sense: float,
                   position: tuple[float, float], oil_temperature: float, direction: int = 1) -> PlanetaryPart:
    """The resolved set ``name`` with the static torque ``sun_torque`` (N m) on its sun about ``sense`` (world z),
    the sun turning relative to the carrier at ``sun_speed`` (rad/s > 0) along it (``direction`` +1, driven at
    FORWARD's input) or against it (-1, driven at its output), on the axis ``position``; phase-A checks with the
    part named in the errors."""
    from gearmj.planetary.geometry import planetary_geometry
    from gearmj.planetary.helical_set import transverse_set
    from gearmj.planetary.meshes import check_method
    from gearmj.planetary.model import Carrier, PlanetaryOperating, PlanetarySet, RingGear, kinematics

    prefix = f"planetary.{name}"
    fixed = held_member(name, set_input)
    if not sun_torque > 0:
        raise ModelError(f"{prefix}: the static torque on the sun is {sun_torque:.6g} N m; the set must transmit "
                         "a positive torque (from the drive side to a load).")

    def support(member) -> Support:
        return Support(bearing_stiffness_x=member.bearing_stiffness, bearing_stiffness_y=member.bearing_stiffness,
                       bearing_stiffness_z=member.axial_stiffness, tilt_stiffness=member.tilt_stiffness)

    def gear(given, bearing: Support) -> Gear:
        fields = {f.name: getattr(given, f.name) for f in dataclasses.fields(Gear) if f.name != "support"}
        return Gear(**fields, support=bearing)

    for member in ("sun", "planet"):  # Gear's errors table: the planetary meshes have no error law (docs/orders.md)
        if getattr(set_input, member).errors is not None:
            raise ModelError(f"{prefix}.{member}.errors: manufacturing errors of planetary gears are not modelled; "
                             "leave the table out (errors enter the spur and helical meshes of the train).")
    planet = set_input.planet
    sun = gear(set_input.sun, support(set_input.sun))
    pin = {key: value for key, value in (("bearing_stiffness_z", planet.axial_stiffness),
                                         ("tilt_stiffness", planet.tilt_stiffness)) if value is not None}
    planet_gear = gear(planet, Support(bearing_stiffness_x=planet.radial_stiffness,
                                       bearing_stiffness_y=planet.tangential_stiffness, **pin))
    ring_in = set_input.ring
    ring = RingGear(teeth=ring_in.teeth, face_width=ring_in.face_width, mass=ring_in.mass,
                    polar_inertia=ring_in.polar_inertia, tip_diameter=ring_in.tip_diameter,
                    root_diameter=ring_in.root_diameter, addendum_factor=ring_in.addendum_factor,
                    dedendum_factor=ring_in.dedendum_factor, profile_shift=ring_in.profile_shift,
                    roughness=ring_in.roughness, material=ring_in.material, support=support(ring_in))
    carrier = Carrier(mass=set_input.carrier.mass, polar_inertia=set_input.carrier.polar_inertia,
                      support=support(set_input.carrier))
    hold = getattr(set_input, fixed).torsional_stiffness
    operating = PlanetaryOperating(sun_torque=sun_torque, sun_speed=sun_speed, fixed=fixed,
                                   fixed_stiffness=math.inf if hold is None else hold,
                                   oil_temperature=oil_temperature, direction=direction)
    pset = PlanetarySet(sun=sun, planet=planet_gear, ring=ring, carrier=carrier, planets=set_input.planets,
                        module=_module(set_input), operating=operating, pressure_angle=set_input.pressure_angle,
                        planet_angles=set_input.planet_angles, center_distance=set_input.center_distance,
                        friction=set_input.friction, lubricant=set_input.lubricant, damping=set_input.damping,
                        stiffness=set_input.stiffness, name=name, helix=set_helix(set_input))
    pset = _checked_members(pset)
    try:
        check_method(pset)
        geom = planetary_geometry(pset if pset.helix is None else transverse_set(pset, pset.helix))
    except ModelError as exc:
        raise ModelError(f"{prefix}: {exc}") from None
    speeds = kinematics(pset)
    members = {}
    for m in MEMBERS:
        given = getattr(set_input, m)
        joint = given.torsional_stiffness
        members[m] = MemberPart(m, given.shaft, given.fixed, math.inf if joint is None else joint,
                                given.torsional_damping_ratio, getattr(speeds, m), given.bearing_stiffness)
    module = _module(set_input)
    rim = ring_in.rim_diameter / 2 if ring_in.rim_diameter is not None else \
        geom.ring_mesh.gear.root_radius + 6 * module
    count = set_input.planets
    errors = tuple(zip(planet.radial_pin_errors or (0.0,) * count, planet.tangential_pin_errors or (0.0,) * count))
    output = FORWARD[fixed][1 if direction > 0 else 0]
    return PlanetaryPart(name, pset, geom, members, output, sense, position, set_input.position,
                         set_input.angle, rim, errors)



def _checked_members(pset):
    """``pset`` with its sun and planet checked as the gears of a pair (:func:`gearmj.model.validate.validate_model`
    on the sun-planet mesh: ranges, diameters, bore, mass and inertia against the blank, contact pressure, hoop
    stress) and a ``mass``/``polar_inertia`` left out computed from the blank, as for pair and train gears."""
    from gearmj.model.blank import with_blank_inertia
    from gearmj.model.train import renamed_pair_error
    from gearmj.model.validate import validate_model
    from gearmj.planetary.model import sun_pair

    prefix = f"planetary.{pset.name}"
    pair = sun_pair(pset)
    if pset.helix is not None:  # the helical sun-planet pair at the standard centre distance
        from gearmj.planetary.helical_set import helical_sun_pair

        pair = helical_sun_pair(pset, pset.helix, None)
    bare = {label: dataclasses.replace(getattr(pair, label), support=Support()) for label in ("pinion", "gear")}
    try:
        validate_model(dataclasses.replace(pair, **bare))  # the supports: bearing and pin keys, checked before
    except ModelError as exc:
        names = {"pinion": f"{prefix}.sun.", "gear": f"{prefix}.planet.", "pair": f"{prefix}.",
                 "operating": f"{prefix} (the sun-planet mesh's operating point) "}
        raise renamed_pair_error(exc, names, prefix) from None
    if None not in (pset.sun.mass, pset.sun.polar_inertia, pset.planet.mass, pset.planet.polar_inertia):
        return pset
    completed = with_blank_inertia(pair, (f"{prefix}.sun", f"{prefix}.planet"))
    return dataclasses.replace(pset, sun=completed.pinion, planet=completed.gear)


def planetary_at(part: PlanetaryPart, speed_factor: float = 1.0, torque_factor: float = 1.0,
                 mu: float | None = None) -> PlanetaryPart:
    """The set with its speeds and torques scaled (a sweep of the train's drive speed or torque) or every mesh's
    Coulomb coefficient set to ``mu``."""
    pset = part.pset
    operating = dataclasses.replace(pset.operating, sun_speed=pset.operating.sun_speed * speed_factor,
                                    sun_torque=pset.operating.sun_torque * torque_factor)
    friction = pset.friction if mu is None else dataclasses.replace(pset.friction, mu=float(mu))
    members = {name: dataclasses.replace(m, speed=m.speed * speed_factor) for name, m in part.members.items()}
    return dataclasses.replace(part, pset=dataclasses.replace(pset, operating=operating, friction=friction),
                               members=members)


def at_helical_dof(train, dof: int | None):
    """``train`` at ``solver.dof = 12`` when it holds a helical set (``helix_angle`` > 0), else ``train`` unchanged.

    A helical set has six coordinates per member, which the train system has at dof 12 only
    (:mod:`gearmj.system.helical_planetary`); so its runs, sweeps, Campbell diagrams and comparisons take dof 12
    whatever the file's ``solver.dof`` (default 6). ``dof`` is the one given on the command line or in the options:
    None or 12; another is refused with one :class:`ModelError` sentence."""
    helical = [name for name, part in train.planetary.items() if part.pset.helix is not None]
    if not helical:
        return train
    if dof not in (None, 12):
        raise ModelError(f"--dof {dof}: planetary.{helical[0]} is a helical set, whose members have six degrees of "
                         "freedom in the train system at dof 12; leave out --dof or give --dof 12.")
    return train.with_solver(dof=12)
