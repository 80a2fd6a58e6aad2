"""``gearmj study PLAN``: run a design study (grids, sampled designs, tolerances) and summarize it.

Parses the options, calls :func:`gearmj.studies.study.run_study` and prints: counts, timing, where the
results are, the sensitivities, the best variant and the failures. See docs/studies.md.
"""

from __future__ import annotations

import argparse
import signal
from contextlib import contextmanager

from gearmj.cli.common import add_executors, add_verbosity, emit, show_progress, warn
from gearmj.cli.examples import epilog


#: distinct variant warnings printed (the rest are counted)
SHOWN_WARNINGS = 5


def register(sub) -> None:
    help_text = "run a design study: factors, designs, tolerances, on every core or a Dask cluster"
    parser = sub.add_parser("study", help=help_text, description=help_text, epilog=epilog("study"),
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("plan", help="study plan file (TOML; docs/studies.md)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a value of the base model (changes every variant's id)")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout, nothing else")
    parser.add_argument("--out", metavar="DIR", help="results directory (default: the plan's study.out)")
    parser.add_argument("--resume", action="store_true", help="continue a study: skip the variants already stored")
    parser.add_argument("--retry-failed", action="store_true", help="with --resume, run failed variants again")
    add_executors(parser, "serial, or the Dask cluster size")
    parser.add_argument("--output", dest="responses", action="append", default=None, metavar="COLUMN",
                        help="result column to summarize (repeatable; default: first mesh order of each output)")
    parser.add_argument("--plot", metavar="DIR", help="write response surfaces, main effects and distributions")
    add_verbosity(parser, default=argparse.SUPPRESS)
    parser.set_defaults(func=run)


@contextmanager
def terminate_as_interrupt():
    """SIGTERM stops the study like Ctrl-C: the finished rows are written before the exit (status 130)."""
    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run(args) -> int:
    from gearmj.studies.executors import executor_for
    from gearmj.studies.plan import read_plan
    from gearmj.studies.study import default_responses, run_study
    from gearmj.studies.worker import worker_malloc

    worker_malloc()  # this process runs variants too (serial, the pilot): the workers' malloc thresholds
    plan = read_plan(args.plan, tuple(args.overrides))
    executor = executor_for(args.jobs, args.scheduler, args.dask)
    with terminate_as_interrupt():
        result = run_study(plan, args.out, resume=args.resume, retry_failed=args.retry_failed, executor=executor,
                           progress=show_progress(args))
    responses = args.responses or default_responses(plan)
    summary = result.summary(responses)
    for message in result.warnings:
        warn(args, message)
    variant_warnings = result.variant_warnings()
    for message, indices in list(variant_warnings.items())[:SHOWN_WARNINGS]:
        listed = ", ".join(map(str, indices[:5])) + (", ..." if len(indices) > 5 else "")
        warn(args, f"{message} ({len(indices)} variant{'s' if len(indices) > 1 else ''}: {listed})")
    if len(variant_warnings) > SHOWN_WARNINGS:
        warn(args, f"{len(variant_warnings) - SHOWN_WARNINGS} more distinct warnings: see the 'warnings' and "
                   "'library_warnings' columns of the results")
    if args.plot:
        from gearmj.plots.study import save_plots

        save_plots(result, args.plot, responses)
    payload = report(result, summary)
    emit(args, payload, text_report(payload))
    return 0


def report(result, summary: dict) -> dict:
    """The JSON object: counts, timing, results path, failures and the summary."""
    table = result.table
    failures = [{"index": row["index"], "variant": row["variant"], "error": row["error"]}
                for row in table.select(["index", "variant", "status", "error"]).to_pylist() if row["status"] != "ok"]
    return {"name": result.plan.name, "variants": len(table), "ran": result.ran, "skipped": result.skipped,
            "failed": len(failures), "executor": result.executor, "elapsed_s": result.elapsed_s,
            "startup_s": result.startup_s, "seconds_per_variant": result.seconds_per_variant,
            "results": None if result.path is None else str(result.path), "failures": failures,
            "summary": summary, "warnings": result.warnings, "variant_warnings": result.variant_warnings()}


def text_report(payload: dict) -> str:
    lines = [f"study {payload['name']!r}: {payload['variants']} variants ({payload['ran']} run, "
             f"{payload['skipped']} skipped, {payload['failed']} failed) on {payload['executor']}"]
    if payload["ran"]:
        lines.append(f"  {payload['elapsed_s']:.2f} s, {1e3 * payload['seconds_per_variant']:.2f} ms per variant "
                     f"(executor start {payload['startup_s']:.2f} s)")
    if payload["results"]:
        lines.append(f"  results: {payload['results']}")
    summary = payload["summary"]
    for response, factors in summary.get("sensitivity", {}).items():
        ranked = sorted(factors.items(), key=lambda item: -item[1]["share"])
        lines.append(f"  {response}: " + ", ".join(f"{name} {entry['share']:.2f} (range {entry['effect']:.3g})"
                                                   for name, entry in ranked))
    for response, groups in summary.get("sobol", {}).items():
        for label, indices in groups.items():
            text = "incomplete (a variant failed)" if indices is None else ", ".join(
                f"{name} S1 {v['first']:.2f} ST {v['total']:.2f}" for name, v in indices.items())
            lines.append(f"  Sobol {response} [{label}]: {text}")
    for response, groups in summary.get("distribution", {}).items():
        for label, stats in groups.items():
            lines.append(f"  {response} [{label}]: mean {stats['mean']:.4g}, std {stats['std']:.3g}, "
                         f"p5 {stats['p5']:.4g}, p95 {stats['p95']:.4g}")
    best = summary.get("best")
    if best:
        setting = ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
                            for k, v in best["factors"].items())
        over = f" over {', '.join(best['over'])}" if best["over"] else ""
        lines.append(f"  best ({best['goal']} {best['aggregate']} of {best['output']}{over}): {setting or '-'} -> "
                     f"{best['value']:.6g}")
    for failure in payload["failures"][:10]:
        lines.append(f"  failed variant {failure['index']} ({failure['variant']}): {failure['error']}")
    if len(payload["failures"]) > 10:
        lines.append(f"  ... and {len(payload['failures']) - 10} more failed variants (see the results)")
    return "\n".join(lines)
