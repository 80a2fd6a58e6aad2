"""Named outputs of a system along a trajectory, and the warnings when a run leaves the model's assumptions.

Outputs (SI, suffix = unit): per mesh the DTE (He 2.17) and, for the spur law, the pair loads N_i and friction
forces F_fi (He 2.9-2.10); per shaft the bearing displacements; per bearing the force on the shaft
-(k stretch + c stretch') along world x, y, z (He 2.18); per torsional segment or coupling the twist. A train of
one mesh on two shafts keeps the pair names in the mesh frame (``dte_m``, ``xp_m``, ``fpbx_n``, ...,
``normal_<i>_n``); other trains use part names (``<mesh>_dte_m``, ``<shaft>_x_m``, ``<bearing>_fx_n``,
``<shaft>_twist_rad``, ``<mesh>_normal_<i>_n``, and ``motor_servo_n_m`` / ``load_<name>_n_m`` for the torque
of a speed servo or a speed-dependent load about its nominal value) in the world frame.
"""

from __future__ import annotations

import numpy as np

from gearmj.mesh.spur import pair_loads_along
from gearmj.system.contact import mesh_flank_loads
from gearmj.model.train import GearTrain

#: fewer RK4 steps than this per period of the highest natural frequency triggers a warning
MIN_STEPS_PER_NATURAL_PERIOD = 10
#: |Floquet multiplier| above 1 + this is reported as parametric instability (undamped systems sit at 1)
MULTIPLIER_TOLERANCE = 1e-6
#: the unit suffix of a displacement output per axis
UNIT = {"x": "m", "y": "m", "z": "m", "tx": "rad", "ty": "rad"}


def output_rows(train: GearTrain, coordinates, springs, meshes) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The linear outputs y = a.q + b.q' of a system (module docstring)."""
    size = len(coordinates)
    zero = np.zeros(size)
    if train.single_pair:
        return _pair_rows(train, coordinates, springs, meshes[0])
    outputs = {f"{mesh.name}_dte_m": (mesh.dte_row(size), zero) for mesh in meshes}
    for j, c in enumerate(coordinates):
        if c.axis in UNIT:  # slides and rocking (a planetary set's planets have their own outputs)
            outputs[f"{c.name}_{UNIT[c.axis]}"] = (np.eye(size)[j], zero)
    for spring in springs:
        row = spring.row(size)
        if spring.kind == "bearing":
            name = {"x": "fx_n", "y": "fy_n", "z": "fz_n", "tx": "mx_n_m", "ty": "my_n_m"}[spring.axis]
            outputs[f"{spring.part}_{name}"] = (-spring.stiffness * row, -spring.damping * row)
        elif spring.kind in ("torsion", "coupling"):
            name = spring.name if spring.kind == "torsion" else f"{spring.name}_twist"
            outputs[f"{name}_rad"] = (row, zero)
        elif spring.ground:  # the speed servo's or a speed-dependent load's torque about its nominal value
            outputs[f"{spring.name}_n_m"] = (zero, -spring.damping * row)
    return outputs


def _pair_rows(train: GearTrain, coordinates, springs, mesh) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Pair names in the mesh frame: ``dte_m``, then per axis and member ``<axis><p|g>_m`` and ``f<p|g>b<axis>_n``."""
    size = len(coordinates)
    zero = np.zeros(size)
    index = {c.name: j for j, c in enumerate(coordinates)}
    frame, det = mesh.frame, float(np.linalg.det(mesh.frame))
    projection = {"x": {"x": frame[0, 0], "y": frame[1, 0]}, "y": {"x": frame[0, 1], "y": frame[1, 1]},
                  "z": {"z": det}}  # mesh-frame component <- world components
    outputs = {"dte_m": (mesh.dte_row(size), zero)}
    for axis in ("x", "y", "z"):
        for shaft, member in ((train.shaft_of(mesh.pinion).name, "p"), (train.shaft_of(mesh.gear).name, "g")):
            if f"{shaft}_{axis}" not in index:
                continue
            local, force_k, force_c = np.zeros(size), np.zeros(size), np.zeros(size)
            for world, weight in projection[axis].items():
                if f"{shaft}_{world}" in index:
                    local[index[f"{shaft}_{world}"]] += weight
                for spring in springs:
                    if spring.kind == "bearing" and spring.axis == world and train.bearings[spring.part].shaft == shaft:
                        force_k -= weight * spring.stiffness * spring.row(size)
                        force_c -= weight * spring.damping * spring.row(size)
            outputs[f"{axis}{member}_m"] = (local, zero)
            outputs[f"f{member}b{axis}_n"] = (force_k, force_c)
    return outputs


def evaluate(system, time: np.ndarray, q: np.ndarray, q_rate: np.ndarray,
             roll: dict[str, np.ndarray] | None = None, roll_rate: dict[str, np.ndarray] | None = None
             ) -> dict[str, np.ndarray]:
    """Every output along a trajectory (``q``, ``q_rate`` of shape (N, n) at ``time`` (N,)).

    ``roll`` maps mesh names to the roll distance s along the record (the actual phase of a MuJoCo run or a run-up);
    by default s = r_bp Omega_p t + s_0 (the nominal phase). ``roll_rate`` (a run-up) maps them to ds/dt along the
    record (default r_bp Omega_p), which the error term c_i eps_i' ds/dt of the pair loads takes.
    """
    outputs = {name: q @ a + q_rate @ b for name, (a, b) in system.outputs.items()}
    for mesh in system.meshes:
        if mesh.cycle is None:
            continue
        prefix = "" if system.single_pair else f"{mesh.name}_"
        if mesh.nonlinear:
            outputs |= contact_load_outputs(mesh_flank_loads(system, mesh, time, q, q_rate, roll), prefix)
            continue
        row = mesh.dte_row(system.size)
        s = mesh.roll_speed * time + mesh.roll_offset if roll is None or mesh.name not in roll else roll[mesh.name]
        rate = mesh.roll_speed if roll_rate is None else roll_rate[mesh.name]
        outputs |= pair_load_outputs(mesh.tables, mesh.table_pitch, s, rate, q @ row, q_rate @ row, prefix)
    if system.planetary:  # the helical sets' mesh loads (their 12-DOF meshes have no spur tables)
        from gearmj.system.helical_planetary import normal_load_outputs

        outputs |= normal_load_outputs(system, time, q, q_rate, roll)
    return outputs


def contact_load_outputs(flanks: dict, prefix: str = "") -> dict[str, np.ndarray]:
    """The pair loads of a mesh with a contact law (:func:`gearmj.system.contact.mesh_flank_loads`): the outputs
    of :func:`pair_load_outputs`, zero where a pair is out of contact, and ``<prefix>coast_normal_<j>_n`` /
    ``<prefix>coast_friction_<j>_n`` for the coast pairs of the backlash law."""
    outputs = {}
    for flank, label in (("drive", ""), ("coast", "coast_")):
        if flank in flanks:
            normal, friction, _ = flanks[flank]
            for i in range(normal.shape[0]):
                outputs[f"{prefix}{label}normal_{i}_n"] = normal[i]
                outputs[f"{prefix}{label}friction_{i}_n"] = friction[i]
    return outputs


def pair_load_outputs(tables: np.ndarray, pitch: float, roll: np.ndarray, roll_rate, dte: np.ndarray,
                      dte_rate: np.ndarray, prefix: str = "") -> dict[str, np.ndarray]:
    """``<prefix>normal_<i>_n`` and ``<prefix>friction_<i>_n``: N_i and F_fi of every pair (He 2.9-2.10) along a
    record of the roll distance (in the law ``tables`` of period ``pitch``), its rate (a value or one per sample),
    the DTE and its rate."""
    roll = np.ascontiguousarray(roll, dtype=float)
    rate = np.ascontiguousarray(np.broadcast_to(np.asarray(roll_rate, dtype=float), roll.shape))
    normal, friction = pair_loads_along(tables, pitch, roll, rate, np.ascontiguousarray(dte),
                                        np.ascontiguousarray(dte_rate))
    outputs = {}
    for i in range(tables.shape[1]):
        outputs[f"{prefix}normal_{i}_n"] = normal[i]
        outputs[f"{prefix}friction_{i}_n"] = friction[i]
    return outputs


def separation_warning(lowest_load: float) -> str:
    """The warning of a linear run whose lowest pair load ``lowest_load`` (N) is negative (He's LTV law)."""
    return (f"dynamic tooth separation: a pair load reaches {lowest_load:.4g} N < 0; the linear time-varying model "
            "no longer holds (contact loss is not modelled; set mesh.contact = \"unilateral\" to model it).")


def face_separation_warnings(line_loads: dict[str, float]) -> list[str]:
    """The warning (one, naming the lowest mesh and how many pull) of the linear 12-DOF helical meshes whose smallest
    line load (N/m) ``line_loads`` is negative (:func:`gearmj.system.contact.lowest_line_loads`)."""
    pulling = {mesh: lowest for mesh, lowest in line_loads.items() if lowest < 0.0}
    if not pulling:
        return []
    worst = min(pulling, key=pulling.get)
    where = f"mesh {worst}'s" if len(pulling) == 1 else f"{len(pulling)} meshes' (lowest: {worst})"
    return [f"face separation: a slice of {where} contact lines reaches a line load of {pulling[worst]:.4g} N/m < 0; "
            "the linear 12-DOF law lets that part of the face pull (a pair's mesh.contact = \"unilateral\" lets it "
            "lift; a planetary set's meshes have no contact law)."]


def assumption_warnings(outputs: dict[str, np.ndarray], multiplier: float | None, h: float, f_max: float,
                        line_loads: dict[str, float] | None = None) -> list[str]:
    """Tooth separation (a pair load, or with ``line_loads`` of :func:`gearmj.system.contact.lowest_line_loads` a
    slice of a linear 12-DOF helical mesh's contact lines, in tension), parametric instability and a timestep too
    coarse for the highest natural frequency."""
    warnings = []
    loads = [values for name, values in outputs.items() if "normal_" in name]
    if loads:
        lowest = min(float(values.min()) for values in loads)
        if lowest < 0.0:
            warnings.append(separation_warning(lowest))
    warnings += face_separation_warnings(line_loads or {})
    if multiplier is not None and multiplier > 1.0 + MULTIPLIER_TOLERANCE:
        warnings.append(f"parametric instability: largest Floquet multiplier |rho| = {multiplier:.6f} > 1; "
                        "the periodic solution is unstable and free vibration grows.")
    per_period = 1.0 / (h * f_max) if f_max > 0 else np.inf
    if per_period < MIN_STEPS_PER_NATURAL_PERIOD:
        warnings.append(f"timestep {h:.3g} s is too coarse for the highest natural frequency {f_max:.5g} Hz "
                        f"({per_period:.1f} steps per period, fewer than {MIN_STEPS_PER_NATURAL_PERIOD}); "
                        "increase solver.steps_per_cycle.")
    return warnings


def mesh_summary(system) -> dict:
    """The JSON extras of a train's run: every mesh's frequency and cycles in the common period (empty for one mesh)."""
    if len(system.meshes) == 1:
        return {}
    return {"meshes": [{"name": m.name, "mesh_frequency_hz": 1.0 / m.period, "cycles_per_period": m.cycles}
                       for m in system.meshes],
            "common_period_s": system.period.period}
