"""Train files with a planetary set for the tests: Lin & Parker's (1999) Table 1 system with real teeth."""

from __future__ import annotations

import math
from pathlib import Path

#: Lin & Parker (1999) Table 1 as a train file with teeth. Module 3 mm, by default 36/24/84 (z_r = z_s + 2 z_p,
#: (z_s + z_r) divisible by 3, 4 and 5), cut at 24.6 deg so that both meshes work at Table 1's 24.6 deg at the
#: standard centre distance. Masses and I/r^2 of Table 1 (I = (I/r^2) r^2 with these base radii and the carrier's
#: centre distance); bearings and pins 1e8 N/m; the held member on k = 1e9 N/m on its u (1e9 r^2 N m/rad); sun and
#: output free (their gearless shafts carry the drive and the load). Lin & Parker's equations hold the radii only in
#: u = r theta, so the teeth change nothing but the mesh tables: rectangular stiffness, and the ring's tip diameter
#: gives the ring mesh the sun mesh's length of contact, so both meshes have (nearly) the same mean stiffness.
TEMPLATE = """
name = "Lin & Parker (1999) Table 1 with teeth"
[drive]
shaft = "{drive_shaft}"
torque = "{torque} N*m"
speed = "{speed} rpm"
[load.out]
shaft = "{load_shaft}"
[shaft.input]
[shaft.output]
[friction]
mu = {mu}
[damping]
bearing_ratio = {bearing_ratio}
[stiffness]
method = "rectangular"
single_pair = "{single_pair} N/m"
positions = {positions}
[solver]
steps_per_cycle = {steps}
[planetary.lp]
planets = {planets}
module = "3 mm"
pressure_angle = "24.6 deg"
[planetary.lp.sun]
{sun_connection}
teeth = {z_s}
face_width = "30 mm"
mass = "0.4 kg"
polar_inertia = "{sun_inertia} kg*m^2"
{sun_bearing}
[planetary.lp.planet]
teeth = {z_p}
face_width = "30 mm"
mass = "0.66 kg"
polar_inertia = "{planet_inertia} kg*m^2"
radial_stiffness = "1e8 N/m"
tangential_stiffness = "1e8 N/m"
{pin_errors}
[planetary.lp.ring]
{ring_connection}
teeth = {z_r}
tip_diameter = "{ring_tip} m"
face_width = "30 mm"
mass = "2.35 kg"
polar_inertia = "{ring_inertia} kg*m^2"
{ring_bearing}
[planetary.lp.carrier]
{carrier_connection}
mass = "5.43 kg"
polar_inertia = "{carrier_inertia} kg*m^2"
{carrier_bearing}
"""


def lin_parker_train(tmp_path: Path, planets: int = 4, *, single_pair: float = 1e8, speed: float = 1.0,
                     torque: float = 100.0, mu: float = 0.0, positions: int = 240, steps: int = 480,
                     teeth: tuple[int, int, int] = (36, 24, 84), held: str = "ring", hold: float | None = 1e9,
                     sun_bearing: float = 1e8, ring_bearing: float = 1e8, carrier_bearing: float = 1e8,
                     tangential_pin_errors: tuple[float, ...] = (), bearing_ratio: float = 0.02,
                     driven: str = "sun") -> Path:
    """Write :data:`TEMPLATE` (``held``: "ring", "carrier" or "sun", on ``hold`` N/m on its u, None: rigid; the
    forward input, the sun or with the sun held the carrier, on shaft "input", the other member on "output";
    ``driven``: "sun" for the drive on "input" and the load on "output", "other" for the reverse) and return its
    path; ``torque`` and ``speed`` are the drive's."""
    z_s, z_p, z_r = teeth
    module, alpha = 3e-3, math.radians(24.6)
    base = {z: z * module / 2 * math.cos(alpha) for z in teeth}
    carrier = (z_s + z_p) * module / 2
    tip = {z: z * module / 2 + module for z in (z_s, z_p)}
    l_xy = carrier * math.sin(alpha)
    l_xd = math.sqrt(tip[z_p] ** 2 - base[z_p] ** 2)
    contact = math.sqrt(tip[z_s] ** 2 - base[z_s] ** 2) - (l_xy - l_xd)      # the sun mesh's length L_AD
    ring_tip = math.sqrt((l_xd - contact + l_xy) ** 2 + base[z_r] ** 2)      # the ring mesh's L_XA = L_XD - L_AD
    radius = {"ring": base[z_r], "carrier": carrier, "sun": base[z_s]}[held]
    held_text = "fixed = true" + ("" if hold is None else f'\ntorsional_stiffness = "{hold * radius**2} N*m/rad"')
    out_text = 'shaft = "output"'
    errors = ("tangential_pin_errors = [" + ", ".join(f'"{e} m"' for e in tangential_pin_errors) + "]"
              if tangential_pin_errors else "")
    text = TEMPLATE.format(
        drive_shaft="input" if driven == "sun" else "output", load_shaft="output" if driven == "sun" else "input",
        planets=planets, single_pair=single_pair, bearing_ratio=bearing_ratio, speed=speed, torque=torque, mu=mu, positions=positions,
        steps=steps, pin_errors=errors, z_s=z_s, z_p=z_p, z_r=z_r, sun_inertia=0.39 * base[z_s] ** 2,
        planet_inertia=0.61 * base[z_p] ** 2, ring_inertia=3.00 * base[z_r] ** 2, carrier_inertia=6.29 * carrier**2,
        ring_tip=2 * ring_tip, sun_bearing=_bearing(sun_bearing), ring_bearing=_bearing(ring_bearing),
        carrier_bearing=_bearing(carrier_bearing),
        sun_connection=held_text if held == "sun" else 'shaft = "input"',
        ring_connection=held_text if held == "ring" else out_text,
        carrier_connection=held_text if held == "carrier" else 'shaft = "input"' if held == "sun" else out_text)
    path = tmp_path / f"lin_parker_{planets}_{held}_{driven}.toml"
    path.write_text(text)
    return path


def _bearing(stiffness: float) -> str:
    """The ``bearing_stiffness`` line of a member (omitted: rigid)."""
    return "" if math.isinf(stiffness) else f'bearing_stiffness = "{stiffness} N/m"'
