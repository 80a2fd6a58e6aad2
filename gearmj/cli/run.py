"""``gearmj run MODEL``: one dynamic run of a pair or a train by the lumped engine or by MuJoCo."""

from __future__ import annotations

import math
import re
from pathlib import Path

from gearmj.analysis.result import RunResult
from gearmj.cli import common
from gearmj.cli.common import (add_command, add_outputs, at_least, emit, show_progress, train_from_args, warn,
                               write_outputs)
from gearmj.errors import ModelError

#: the name of a planetary set's mesh after its set's name (gearmj.system.planetary)
SET_MESH = r"_(sun|ring)_planet\d+$"
#: outputs shown in the text table of a pair, in order
TEXT_OUTPUTS = ("dte_m", "xp_m", "yp_m", "zp_m", "fpbx_n", "fpby_n", "fpbz_n", "fgbx_n", "fgby_n", "fgbz_n")


def register(sub) -> None:
    parser = add_command(sub, "run", "one dynamic run: periodic steady state or transient, mesh-order spectra", run)
    parser.add_argument("--engine", choices=("lumped", "mujoco"), default=None, help="engine (default solver.engine)")
    parser.add_argument("--dof", type=int, choices=(1, 6, 12), default=None,
                        help="1 = torsional, 6 = planar (spur), 12 = spatial (helical meshes by He Ch. 6)")
    parser.add_argument("--method", choices=("shooting", "time", "closed-form"), default=None,
                        help="lumped: exact periodic steady state (shooting), transient integration (time), or "
                             "the SDOF closed form of He Ch. 7 (a pair, --dof 1)")
    parser.add_argument("--cycles", type=at_least(1), default=None,
                        help="cycles of the first mesh integrated (time method, MuJoCo)")
    parser.add_argument("--steps-per-cycle", type=at_least(1), default=None,
                        help="RK4 steps per cycle of the first mesh")
    parser.add_argument("--integrator", choices=("rk4", "scipy"), default=None,
                        help="lumped: compiled fixed-step RK4 or scipy solve_ivp (DOP853); default solver.integrator")
    parser.add_argument("--phase", choices=("nominal", "actual"), default="nominal",
                        help="MuJoCo mesh phase: nominal kinematics (the LTV model) or the actual pinion rotation")
    parser.add_argument("--drive", choices=("torque", "motor"), default="torque",
                        help="constant torques (He) or a speed-holding motor through a compliant coupling")
    parser.add_argument("--view", action="store_true", help="MuJoCo: open the viewer (needs a display)")
    parser.add_argument("--ramp", metavar="A:B", help="run-up: the drive speed ramps linearly from A to B over "
                        "--duration (e.g. 500:8000rpm; a speed-holding motor drives), outputs resampled to orders")
    parser.add_argument("--duration", metavar="T", help="duration of the --ramp, with its unit (e.g. 2s)")
    parser.add_argument("--profile", metavar="CSV", help="run-up under a drive speed or torque profile: a CSV file "
                        "with the header 'time [s], speed [rpm]' or 'time [s], torque [N*m]' (docs/orders.md)")
    parser.add_argument("--plot", metavar="FILE.png", type=common.plot_or_folder,
                        help="write the run's figure (.png, .pdf, .svg, ...); a run-up: a folder for its order "
                             "tracks and waterfalls")
    add_outputs(parser, plot=False)


def run(args) -> int:
    from gearmj.api import run as run_model
    from gearmj.studies.run import RunOptions

    if args.ramp or args.profile or args.duration:
        from gearmj.cli.run_up import run_up_command

        return run_up_command(args)
    if args.plot and not Path(args.plot).suffix:
        raise ModelError(f"--plot {args.plot!r}: a run writes one figure; give a file name such as 'run.png' (a "
                         "folder is for the figures of a run-up, --ramp or --profile).")
    options = RunOptions(dof=args.dof, method=args.method, cycles=args.cycles, steps_per_cycle=args.steps_per_cycle,
                         integrator=args.integrator, phase=args.phase, progress=show_progress(args), view=args.view,
                         drive=args.drive)
    train = train_from_args(args)
    result = run_model(train, args.engine, options)
    for message in result.warnings:
        warn(args, message)
    write_outputs(args, result)
    emit(args, result.to_json(), text_report(result))
    return 0


def text_report(result: RunResult) -> str:
    """Human-readable summary: engine, Floquet multiplier and the first mesh harmonics (a train: per mesh frequency,
    the DTE of its meshes and the bearing forces; a planetary set's meshes share theirs, so the set has one table)."""
    multiplier = result.max_floquet_multiplier
    meshes = result.extra.get("meshes", [{"name": "mesh", "mesh_frequency_hz": result.mesh_frequency_hz}])
    groups = _frequency_groups(meshes)
    if len(meshes) > 1:
        head = ", ".join(f"{_group_label(g)} {g[0]['mesh_frequency_hz']:.2f} Hz" for g in groups)
    else:
        head = f"mesh frequency {result.mesh_frequency_hz:.2f} Hz"
    lines = [f"engine {result.engine}, {result.dof} DOF, {head}",
             f"max |Floquet multiplier| {multiplier:.6f}" if multiplier is not None else "Floquet: not computed"]
    tables = result.mesh_harmonics()
    for group in groups:
        names = [m["name"] for m in group if m["name"] in tables]
        if not names:
            continue
        table = tables[names[0]]
        if len(meshes) > 1:
            rows = {f"{m}_dte_m": tables[m][f"{m}_dte_m"] for m in names if f"{m}_dte_m" in tables[m]}
            rows |= {n: v for n, v in table.items() if n.endswith(("_fx_n", "_fy_n", "_fz_n"))}
            lines.append(f"{_group_label(group)} (orders of {'their' if len(names) > 1 else 'its'} mesh frequency):")
        else:
            rows = {n: table[n] for n in TEXT_OUTPUTS if n in table} or {  # a helical planetary set's run
                n: v for n, v in table.items()
                if n.endswith(("_fx_n", "_fy_n", "_fz_n", "planet1_normal_n", "planet1_pin_mt_nm"))}
        orders = min(5, len(next(iter(rows.values()))))
        width = max(10, max(len(n) for n in rows))
        lines.append(f"{'output':>{width}} " + " ".join(f"{'n=' + str(k + 1):>11}" for k in range(orders)))
        for name, values in rows.items():
            lines.append(f"{name:>{width}} " + " ".join(f"{v:11.4e}" for v in values[:orders]))
    return "\n".join(lines)


def _frequency_groups(meshes: list[dict]) -> list[list[dict]]:
    """The meshes by mesh frequency, in order of first appearance: a mesh order of one frequency is the same
    frequency for each of them, so one table of the shared outputs serves the group (a planetary set's meshes)."""
    groups: list[list[dict]] = []
    for mesh in meshes:
        group = next((g for g in groups if math.isclose(g[0]["mesh_frequency_hz"], mesh["mesh_frequency_hz"],
                                                        rel_tol=1e-12)), None)
        if group is None:
            groups.append([mesh])
        else:
            group.append(mesh)
    return groups


def _group_label(group: list[dict]) -> str:
    """``mesh NAME``, ``set NAME (k meshes)`` for the meshes of one planetary set, else ``meshes A, B``."""
    names = [m["name"] for m in group]
    if len(names) == 1:
        return f"mesh {names[0]}"
    sets = {re.sub(SET_MESH, "", name) for name in names}
    if len(sets) == 1 and all(re.search(SET_MESH, name) for name in names):
        return f"set {sets.pop()} ({len(names)} meshes)"
    return "meshes " + ", ".join(names)
