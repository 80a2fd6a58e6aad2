"""``gearmj compare MODEL``: MuJoCo and the lumped engine on the same pair or train (a consistency check)."""

from __future__ import annotations

from gearmj.cli import common

#: mesh orders compared
ORDERS = 5


def register(sub) -> None:
    parser = common.add_command(sub, "compare", "run MuJoCo and the lumped engine on the same model and compare", run)
    parser.add_argument("--steps-per-cycle", "--steps", dest="steps_per_cycle", type=common.at_least(1), default=None,
                        help="RK4 steps per cycle of the first mesh for both engines")
    parser.add_argument("--python-callback", action="store_true", help="use the Python reference mesh callback")
    common.add_outputs(parser)


def run(args) -> int:
    from gearmj.api import compare
    from gearmj.studies.run import RunOptions

    options = RunOptions(steps_per_cycle=args.steps_per_cycle, compiled=not args.python_callback,
                         progress=common.show_progress(args))
    train = common.train_from_args(args)
    result = compare(train, options, ORDERS)
    for message in result.mujoco.warnings:
        common.warn(args, message)
    common.write_outputs(args, result)
    common.emit(args, result.to_json(), report(result.to_json()))
    return 0


def report(payload: dict) -> str:
    """The text table: first-order amplitude of both engines and the relative difference per output."""
    width = max(10, max(len(name) for name in payload["per_output"]))
    lines = [f"{'output':{width}s} {'mujoco h1':>14s} {'lumped h1':>14s} {'rel. diff':>10s} {'history':>10s}"]
    for name, entry in payload["per_output"].items():
        lines.append(f"{name:{width}s} {entry['mujoco'][0]:14.5g} {entry['lumped'][0]:14.5g} "
                     f"{entry['relative_difference']:10.2e} {entry['time_history_difference']:10.2e}")
    lines.append(f"max relative difference over mesh orders 1..{ORDERS}: {payload['max_relative_difference']:.3e}")
    if "note" in payload:
        lines.append(payload["note"])
    return "\n".join(lines)
