"""Checks of a parsed train file before it is resolved: the ranges of the train's own keys and that every named part
exists and is connected (:func:`gearmj.model.resolve.resolve_train` calls them first)."""

from __future__ import annotations

import math

from gearmj.errors import ModelError
from gearmj.model import limits
from gearmj.model.planetary import check_planetary
from gearmj.model.train_schema import TrainFile


def check_range(key: str, value: float | None, low: float, strict: bool, high: float = math.inf,
                 unit: str = "") -> None:
    """``low < value`` (or ``<=`` when not ``strict``) and ``value < high``; None passes (a default)."""
    if value is None:
        return
    if not ((value > low if strict else value >= low) and (math.isinf(high) or value < high)):
        bound = f"{'>' if strict else '>='} {low:g}" + (f" and < {high:g}" if math.isfinite(high) else "")
        raise ModelError(f"{key} = {value!r}{unit} must be {bound}.")


#: train keys that must be positive (the other quantities of shafts, bearings, couplings, drive and loads: >= 0)
POSITIVE = ("torsional_stiffness", "bending_stiffness", "diameter", "span_a", "span_b", "youngs_modulus", "stiffness",
            "coupling_stiffness", "speed_gain", "speed")


def check_values(file: TrainFile) -> None:
    """The ranges of the train's own keys (the gears and cutting data are checked as each mesh's pair)."""
    ratio = ("damping_ratio", "torsional_damping_ratio", "coupling_damping_ratio")
    for kind, table in (("shaft", file.shaft), ("bearing", file.bearing), ("coupling", file.coupling),
                        ("load", file.load), ("drive", {"": file.drive})):
        for name, part in table.items():
            prefix = f"{kind}.{name}." if name else f"{kind}."
            limits.check_table(part, limits.TRAIN[kind], prefix.rstrip("."))  # plausible ranges (gearmj.model.limits)
            for key, value in vars(part).items():
                if key in ratio:
                    check_range(prefix + key, value, 0.0, False, 1.0)
                elif key in POSITIVE:
                    for k, v in enumerate(value if isinstance(value, tuple) else (value,)):
                        check_range(prefix + key + (f"[{k}]" if isinstance(value, tuple) else ""), v, 0.0, True)
                elif isinstance(value, float) and key != "position":
                    check_range(prefix + key, value, 0.0, False)
    for shaft in file.shaft:  # a direction no bearing of a shaft carries is a rigid-body mode (a singular system)
        carried = [b for b in file.bearing.values() if b.shaft == shaft]
        for axis in ("x", "y") + (("z",) if file.solver.dof == 12 else ()):
            if carried and not any(getattr(b, f"stiffness_{axis}") > 0 for b in carried):
                raise ModelError(f"shaft.{shaft}: every bearing on it has stiffness_{axis} = 0; one must carry the "
                                 f"shaft along {axis} (a free rigid-body motion makes the system singular).")


def check_references(file: TrainFile) -> None:
    """Every named part exists, every gear sits on one shaft and is in a mesh, every geared shaft has a bearing."""
    def known(kind: str, name: str, where: str, table: dict) -> None:
        if name not in table:
            raise ModelError(f"{where} = {name!r} is not a {kind} of the train; {kind}s: {', '.join(sorted(table))}.")

    seat = {}
    for s, shaft in file.shaft.items():
        for g in shaft.gears:
            known("gear", g, f"shaft.{s}.gears", file.gear)
            if g in seat:
                raise ModelError(f"gear {g!r} is on two shafts ({seat[g]!r} and {s!r}).")
            seat[g] = s
    for m, mesh in file.mesh.items():
        for role in ("pinion", "gear"):
            known("gear", getattr(mesh, role), f"mesh.{m}.{role}", file.gear)
        if mesh.pinion == mesh.gear:
            raise ModelError(f"mesh.{m}: pinion and gear are the same gear {mesh.pinion!r}.")
        if seat.get(mesh.pinion) is not None and seat.get(mesh.pinion) == seat.get(mesh.gear):
            raise ModelError(f"mesh.{m}: gears {mesh.pinion!r} and {mesh.gear!r} are on the same shaft.")
    in_mesh = {g for mesh in file.mesh.values() for g in (mesh.pinion, mesh.gear)}
    for g in file.gear:
        if g not in seat:
            raise ModelError(f"gear {g!r} is on no shaft; list it in a [shaft.<name>] table's gears.")
        if g not in in_mesh:
            raise ModelError(f"gear {g!r} is in no mesh; add a [mesh.<name>] table with it as pinion or gear.")
    if not file.mesh and not file.planetary:
        raise ModelError("the train has no meshes; add [mesh.<name>] or [planetary.<name>] tables.")
    for name, given in file.planetary.items():
        check_planetary(name, given, file.shaft)
    members = {m.shaft for given in file.planetary.values() for m in (given.sun, given.ring, given.carrier)
               if m.shaft is not None and m.torsional_stiffness is None}  # shafts that are a member
    carried = {b.shaft for b in file.bearing.values()}
    for b, bearing in file.bearing.items():
        known("shaft", bearing.shaft, f"bearing.{b}.shaft", file.shaft)
    for s, shaft in file.shaft.items():
        if shaft.gears and s not in carried:
            raise ModelError(f"shaft {s!r} has no bearing; add a [bearing.<name>] table with shaft = {s!r}.")
        if len(shaft.torsional_stiffness) not in (0, max(len(shaft.gears) - 1, 0)):
            raise ModelError(f"shaft.{s}.torsional_stiffness has {len(shaft.torsional_stiffness)} values; the shaft "
                             f"has {max(len(shaft.gears) - 1, 0)} segments between its {len(shaft.gears)} gears.")
        if not shaft.gears and s not in members and not shaft.polar_inertia > 0:
            raise ModelError(f"shaft.{s}.polar_inertia = {shaft.polar_inertia!r}: a shaft without gears needs a "
                             "positive polar inertia.")
    for c, coupling in file.coupling.items():
        if len(coupling.shafts) != 2 or coupling.shafts[0] == coupling.shafts[1]:
            raise ModelError(f"coupling.{c}.shafts = {list(coupling.shafts)!r} must name two different shafts.")
        for s in coupling.shafts:
            known("shaft", s, f"coupling.{c}.shafts", file.shaft)
    known("shaft", file.drive.shaft, "drive.shaft", file.shaft)
    if not file.load:
        raise ModelError("the train has no load; add a [load.<name>] table with the output shaft and its torque.")
    for name, load in file.load.items():
        known("shaft", load.shaft, f"load.{name}.shaft", file.shaft)
