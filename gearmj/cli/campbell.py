"""``gearmj campbell MODEL``: natural frequencies against speed, the order lines and their crossings."""

from __future__ import annotations

from gearmj.cli.common import add_command, emit, parse_range, plot_file, save_figure, train_from_args


def register(sub) -> None:
    parser = add_command(sub, "campbell", "Campbell diagram: time-averaged natural frequencies against speed, the "
                         "mesh- and shaft-order lines and their crossings", campbell)
    parser.add_argument("--speed", metavar="A:B:N", help="drive speeds, e.g. \"500:20000:101 rpm\" (default: up to 1.1 "
                        "times the highest mode on the first mesh order)")
    parser.add_argument("--orders", type=int, default=3, metavar="N", help="mesh orders 1..N of every mesh (default 3)")
    parser.add_argument("--dof", type=int, choices=(1, 6, 12), default=None, help="model class (default solver.dof)")
    parser.add_argument("--plot", metavar="FILE.png", type=plot_file, help="write the diagram (.png, .pdf, .svg, ...)")


def campbell(args) -> int:
    from gearmj.api import campbell as campbell_diagram

    speeds = parse_range(args.speed, "speed", "--speed", 2) if args.speed else None
    result = campbell_diagram(train_from_args(args), speeds, args.orders, args.dof)
    if args.plot:
        save_figure(result.plot(), args.plot)
    emit(args, result.to_json(), text_report(result.diagram, result.labels))
    return 0


def text_report(diagram, labels) -> str:
    lines = [f"natural frequencies of the time-averaged system (Hz): "
             + ", ".join(f"{f:.1f}" for f in diagram.natural_frequencies_hz[0]),
             f"crossings of the order lines with the modes, {diagram.speeds_rpm[0]:.0f} to "
             f"{diagram.speeds_rpm[-1]:.0f} rpm:"]
    names = dict(zip(diagram.orders.tolist(), labels))
    for c in diagram.crossings:
        lines.append(f"  {names.get(c.order, ''):>22} (order {c.order:8.4g}) x mode {c.mode}: {c.speed_rpm:9.1f} rpm, "
                     f"{c.frequency_hz:9.1f} Hz")
    return "\n".join(lines)
