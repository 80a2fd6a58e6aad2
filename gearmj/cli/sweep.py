"""``gearmj sweep MODEL --speed A:B:N | --torque A:B:N | --mu A:B:N``: steady-state harmonics vs a parameter.

With ``--out DIR`` each value's row is written to DIR (Parquet) as soon as it is done, so an interrupted sweep
(Ctrl-C: exit status 130) keeps what it finished; ``--resume`` continues it. ``--jobs``, ``--scheduler`` and
``--dask`` run the values on worker processes or a Dask cluster (gearmj.studies).
"""

from __future__ import annotations

import sys

import numpy as np

from gearmj import budget
from gearmj.analysis.sweeps import AXIS_UNITS, SweepResult
from gearmj.cli import common
from gearmj.cli.common import (add_command, add_executors, at_least, emit, parse_range, save_figure, show_progress,
                               train_from_args, warn)
from gearmj.lumped.sweep import AXES, SWEEP_METHODS
from gearmj.model.cost import sweep_value_cost, train_pairs
from gearmj.model.validate import check_orders


def register(sub) -> None:
    parser = add_command(sub, "sweep", "mesh-order harmonics of the steady state over speed, torque or mu", run)
    group = parser.add_mutually_exclusive_group(required=True)
    for axis, example in (("speed", '"500 rpm:6000 rpm:50" or "500:6000:50 rpm"'),
                          ("torque", '"500:900:5 lbf*in"'), ("mu", "0:0.2:5")):
        group.add_argument(f"--{axis}", metavar="A:B:N", help=f"sweep {axis} from A to B in N points, e.g. {example}")
    parser.add_argument("--method", choices=("auto", *SWEEP_METHODS), default="auto",
                        help="steady state by shooting (exact), time integration + FFT, harmonic balance, or "
                             "auto: shooting or harmonic balance, whichever is predicted cheaper")
    parser.add_argument("--direction", choices=("up", "down", "both"), default=None,
                        help="with a contact law (mesh.contact): sweep up, down or both ways, each value starting "
                             "from the previous periodic state (jumps, hysteresis; default both)")
    parser.add_argument("--harmonics", type=at_least(1), default=None, help="mesh orders reported (default solver.harmonics)")
    parser.add_argument("--dof", type=int, choices=(1, 6, 12), default=None,
                        help="1 = torsional, 6 = planar (spur), 12 = spatial (helical)")
    parser.add_argument("--plot", metavar="FILE.png", type=common.plot_file,
                        help="write every output against the swept value in one figure")
    parser.add_argument("--out", metavar="DIR", type=common.output_folder, help="results directory: each value's row "
                        "is written (Parquet) as soon as it is done; read it with pandas.read_parquet(DIR)")
    parser.add_argument("--resume", action="store_true", help="continue the sweep stored in --out DIR")
    add_executors(parser, "serial, in this process")


def run(args) -> int:
    from gearmj.api import sweep
    from gearmj.studies.steady_sweep import SweepOptions

    axis = next(a for a in AXES if getattr(args, a) is not None)
    model = train_from_args(args)
    values = parse_range(getattr(args, axis), AXES[axis][2], f"--{axis}", per_point=value_cost(model, axis, args))
    options = SweepOptions(method=args.method, dof=args.dof, harmonics=args.harmonics, progress=show_progress(args),
                           jobs=args.jobs, scheduler=args.scheduler, dask=args.dask, out=args.out, resume=args.resume,
                           direction=args.direction)
    try:
        result = sweep(model, axis, values, options)
    except KeyboardInterrupt:
        if args.out:
            print(f"gearmj: the values finished before the interrupt are in {args.out}; run the same command with "
                  "--resume to continue.", file=sys.stderr)
        raise
    if getattr(args, "verbosity", 0) > 0 and args.method == "auto" and isinstance(result, SweepResult):
        print(f"gearmj: method {result.method_reason}", file=sys.stderr)
    for message in result.warnings:
        warn(args, message)
    if args.plot:
        save_figure(result.plot(), args.plot)
    emit(args, result.to_json(), report(result))
    return 0


def value_cost(train, axis: str, args) -> budget.Cost:
    """The estimated cost of one swept value (:func:`gearmj.model.cost.sweep_value_cost`); ``--harmonics`` is
    checked against the Nyquist order of the first mesh (a planetary set's sun-planet mesh in a train of sets)."""
    if args.harmonics is not None:
        check_orders("--harmonics", args.harmonics, train_pairs(train)[0])
    return sweep_value_cost(train, axis == "torque", args.method == "time")


def report(result) -> str:
    """The text of a steady-state sweep, of the up and down sweeps with a contact law, or of the continued branch."""
    from gearmj.lumped.contact_continuation import ContinuedSweep

    if isinstance(result, SweepResult):
        return text_report(result)
    return continuation_report(result) if isinstance(result, ContinuedSweep) else contact_report(result)


def continuation_report(result) -> str:
    """The continued branch with a contact law: solutions, unstable ones and the folds (rpm)."""
    _, _, unit, factor = AXIS_UNITS["speed"]
    lines = [f"harmonic balance ({result.harmonics} harmonics) with continuation: {len(result.speed)} solutions, "
             f"{int(np.sum(~result.response.stable))} unstable"]
    return "\n".join(lines + [f"fold (jump) at {fold * factor:.6g} {unit}" for fold in result.folds])


def contact_report(result) -> str:
    """Per value of each branch: the RMS DTE about its mean, the first mesh order, separations and stability."""
    _, _, unit, factor = AXIS_UNITS[result.axis]
    heading = f"{result.axis} ({unit})" if unit else result.axis
    lines = []
    for direction, branch in result.branches.items():
        lines.append(f"{direction} sweep ({result.method}):")
        lines.append(f"{heading:>12} {'dte rms, m':>12} {'dte n=1, m':>12} {'sep/period':>10}  orbit  ({result.dte})")
        for value, response, label in zip(branch.values, branch.responses, branch.stability):
            lines.append(f"{value * factor:12.5g} {response.rms[result.dte]:12.4e} "
                         f"{response.harmonics[result.dte][0]:12.4e} {response.separations:10.3g}  {label}")
    for direction, pairs in result.jumps().items():
        for low, high in pairs:
            lines.append(f"jump on the {direction} sweep between {low * factor:.6g} and {high * factor:.6g}")
    return "\n".join(lines)


def text_report(result) -> str:
    """The first mesh order of the DTE and the first bearing forces at every value (a train: of each mesh)."""
    columns = []
    meshes = result.mesh_harmonics()
    for mesh, table in meshes.items():
        if len(meshes) == 1:
            names = [n for n in ("dte_m", "fpbx_n", "fpby_n") if n in table] or [
                n for n in table if n.endswith(("_planet1_m", "_sun_fz_n"))]  # a helical set: compressions, thrust
            columns += [(f"{name} n=1", table[name][:, 0]) for name in names]
        else:
            names = [f"{mesh}_dte_m"] + [n for n in table if n.endswith(("_fx_n", "_fy_n"))][:2]
            columns += [(f"{name} n=1 ({mesh})", table[name][:, 0]) for name in names]
    _, _, unit, factor = AXIS_UNITS[result.axis]
    heading = f"{result.axis} ({unit})" if unit else result.axis
    width = max(14, max(len(label) for label, _ in columns))
    lines = [f"{heading:>12} " + " ".join(f"{label:>{width}}" for label, _ in columns)]
    for j, value in enumerate(result.values):
        lines.append(f"{value * factor:12.5g} " + " ".join(f"{values[j]:{width}.4e}" for _, values in columns))
    return "\n".join(lines)
