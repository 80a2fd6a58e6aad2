"""``gearmj info MODEL``: geometry and kinematics of the pair or train (:func:`gearmj.studies.info.info`)."""

from __future__ import annotations

import math

from gearmj import budget
from gearmj.cli.common import add_command, add_outputs, at_least, emit, train_from_args, write_outputs
from gearmj.geometry.spur import spur_geometry


def register(sub) -> None:
    parser = add_command(sub, "info", "geometry and kinematics of a gear pair or a gear train", run)
    parser.add_argument("--cycle-points", type=at_least(1), default=8,
                        help="positions per mesh cycle in the pair-position table (default 8)")
    add_outputs(parser)


def run(args) -> int:
    from gearmj.api import info

    train = train_from_args(args)
    if train.pair is not None:
        budget.require(f"--cycle-points {args.cycle_points}", budget.json_cost(
            5.0 * args.cycle_points * spur_geometry(train.pair).pairs), "use fewer positions in the pair-position table")
    result = info(train, args.cycle_points)
    write_outputs(args, result)
    payload = result.to_json()
    emit(args, payload, info_text(payload) if result.kind == "pair" else train_text(payload))
    return 0


def train_text(p: dict) -> str:
    lines = [p["name"] or "gear train"]
    if p["meshes"]:
        lines.append("  meshes:")
    for m in p["meshes"]:
        lines.append(f"    {m['name']:10s} {m['pinion']} -> {m['gear']}  {m['type']:7s} contact ratio "
                     f"{m['contact_ratio']:.4f}  f_m {m['mesh_frequency_hz']:.2f} Hz  ratio {m['gear_ratio']:.4f}  "
                     f"T_p {m['pinion_torque_n_m']:.4g} N m")
    for s in p["planetary"]:
        phases = " ".join(f"{v:.3f}" for v in s["sun_mesh_phases"])
        ring = " ".join(f"{v:.3f}" for v in s["ring_mesh_phases"])
        lines += [f"  planetary set {s['name']}: {s['sun_teeth']}/{s['planet_teeth']}/{s['ring_teeth']} teeth, "
                  f"{s['planets']} planets, {s['fixed']} held, {s['output']} out on {s['output_shaft']}, ratio "
                  f"{s['ratio']:.4f}",
                  f"    carrier {s['carrier_speed_rpm']:.2f} rpm, mesh frequency {s['mesh_frequency_hz']:.2f} Hz "
                  f"(carrier frame), contact ratios sun {s['sun_mesh']['contact_ratio']:.4f} / ring "
                  f"{s['ring_mesh']['contact_ratio']:.4f}",
                  f"    mesh phases (cycles): sun-planet {phases}; ring-planet {ring}"]
        if s["sun_excitation"]:
            lines.append("    sun excitation of mesh orders 1-5 (Parker 2000): " + ", ".join(s["sun_excitation"]))
        if "helix" in s:
            h = s["helix"]
            lines.append(f"    helix {h['helix_angle_deg']:.4g} deg (base {h['base_helix_angle_deg']:.4g} deg): sun "
                         f"{h['hands']['sun']}, planets {h['hands']['planet']}, ring {h['hands']['ring']}; face contact "
                         f"ratios sun {h['face_contact_ratio']['sun']:.4f} / ring {h['face_contact_ratio']['ring']:.4f};"
                         f" sun thrust {h['sun_thrust_n']:.4g} N")
            face = h.get("static_face")
            if face:
                pulls = "; part of the faces would pull (the linear law lets them)" if face[
                    "min_line_load_n_per_m"] < 0 else ""
                lines.append(f"    static face load: line loads {face['min_line_load_n_per_m']:.4g} to "
                             f"{face['max_line_load_n_per_m']:.4g} N/m, mean {face['mean_line_load_n_per_m']:.4g}, face "
                             f"load factor {face['face_load_factor']:.3g}{pulls}")
    lines.append("  shafts:")
    for s in p["shafts"]:
        lines.append(f"    {s['name']:12s} {', '.join(s['gears']) or '-':24s} {s['speed_rpm']:10.2f} rpm {s['direction']:17s}"
                     f" at ({s['position_m'][0] * 1e3:.2f}, {s['position_m'][1] * 1e3:.2f}) mm  bearings: "
                     f"{', '.join(s['bearings']) or '-'}")
    if p["common_period_s"] is not None:
        cycles = ", ".join(f"{m['name']} {m['cycles_per_period']}" for m in p["meshes"] + p["planetary"])
        lines.append(f"  common period {p['common_period_s'] * 1e3:.4f} ms ({cycles} mesh cycles)")
    else:
        lines.append(f"  no common period: {p['common_period_note']}")
    return "\n".join(lines)


def info_text(p: dict) -> str:
    loa = p["line_of_action"]
    lines = [
        p["name"] or "gear pair",
        f"  profile contact ratio      {p['contact_ratio']:.4f}   ({p['pairs']} tooth pairs tracked)",
        f"  base pitch                 {p['base_pitch_m'] * 1e3:.4f} mm",
        f"  operating pressure angle   {math.degrees(p['operating_pressure_angle_rad']):.3f} deg",
        f"  mesh frequency             {p['mesh_frequency_hz']:.2f} Hz   (period {p['mesh_period_s'] * 1e3:.4f} ms)",
        f"  t_B/t_c = {p['t_b_over_t_c']:.4f}   t_P/t_c = {p['t_p_over_t_c']:.4f}",
        "  line of action (mm):  " + "  ".join(f"{k[:-2]}={v * 1e3:.4f}" for k, v in loa.items()),
        "  roll angles (deg):    " + "  ".join(f"{k}={math.degrees(v):.2f}" for k, v in p["roll_angles_rad"].items()),
        f"  operating point            torque {p['operating']['torque_n_m']:.6g} N m, "
        f"speed {p['operating']['speed_rpm']:.6g} rpm",
        f"  backlash                   {backlash_text(p['backlash'])} (mesh.contact = {p['contact_law']})",
    ]
    for label, entry in p["inertia"].items():
        lines.append(f"  {label + ':':7s} mass {entry['mass_kg']:.4g} kg {_origin(entry, 'mass', 'kg')}, "
                     f"J {entry['polar_inertia_kg_m2']:.4g} kg m^2 {_origin(entry, 'polar_inertia', 'kg m^2')}, "
                     f"bore {entry['bore_diameter_m'] * 1e3:.4g} mm{' (assumed)' if entry['bore_assumed'] else ''}")
    if "total_contact_ratio" in p:
        lines += [
            f"  transverse / face / total contact ratio  {p['transverse_contact_ratio']:.4f} / "
            f"{p['face_contact_ratio']:.4f} / {p['total_contact_ratio']:.4f}",
            f"  base helix angle           {math.degrees(p['base_helix_angle_rad']):.3f} deg",
        ]
    return "\n".join(lines)


def backlash_text(backlash: dict) -> str:
    """The backlash line: the given one (``mesh.backlash``) with the geometric one beside it, or the geometric one."""
    used = (f"{backlash['circular_m'] * 1e3:.4f} mm circular, {backlash['line_of_action_m'] * 1e3:.4f} mm along the "
            "line of action")
    if backlash["source"] != "given":
        return f"{used} (from the tooth thicknesses)"
    return (f"{used} (given: mesh.backlash; from the tooth thicknesses "
            f"{backlash['geometric_line_of_action_m'] * 1e3:.4f} mm along the line of action)")


def _origin(entry: dict, name: str, unit: str) -> str:
    """"(from the blank)" or "(given; blank X unit)" for the info text."""
    if entry["source"][name] == "blank":
        return "(from the blank)"
    key = {"mass": "blank_mass_kg", "polar_inertia": "blank_polar_inertia_kg_m2"}[name]
    return f"(given; blank {entry[key]:.4g} {unit})"
