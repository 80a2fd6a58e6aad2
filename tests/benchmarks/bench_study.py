"""Throughput of a 2000-variant tip-relief x torque study: serial vs --jobs 2 vs Dask, against one steady run.

The study (He Example II-B, Coulomb friction, 40 relief depths on both gears x 50 torques, each variant the
6-DOF periodic steady state by shooting, 3 outputs x 5 mesh orders) runs as `gearmj study` in a fresh
process per configuration, the way a user runs it, timed the same way for every configuration:

* serial;
* --jobs 2 (local processes);
* --scheduler (Dask: a scheduler and 2 single-threaded workers started once with the `dask` command, as on
  a real cluster, with the Dask settings docs/studies.md recommends for study clusters, and warmed by one
  study before the rounds);
* --dask --jobs 2 (a LocalCluster started by the study; its start is part of the time).

Configurations alternate in rounds (each round in a rotated order), so a change of the machine's load hits
all of them; the best round of each is compared, and every round's ratios are printed with the load
average (1 min) at its start: on a shared 2-core machine the wall-time ratios mean little above a load of
~1, while the CPU per variant (study process, its workers, the Dask scheduler and nannies) does not depend
on the load much. Reported: process wall time (with Python's imports),
the study's own time (from its JSON: pilot, executor start, variants), variants per second, the ratios,
the CPU seconds of the study and its workers (and so the share of the machine each configuration got:
on a machine shared with other work, a parallel run cannot beat its share), the cost per variant next to
the cost of one steady-state run (`run_lumped` of the same model, best of 20, the fastest correct path of a
single run), the load average, and the largest difference of every result column from the serial run
(0: bit-identical).

    python tests/benchmarks/bench_study.py [--rounds 2] [--reliefs 40] [--torques 50]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "models" / "nasa_spur_tip_relief.toml"
PLAN = """
[study]
name = "tip relief x torque benchmark"
model = "{model}"
set = ['friction.model="coulomb"', "friction.mu=0.04"]
[analysis]
kind = "steady"
outputs = ["dte_m", "fpbx_n", "fpby_n"]
harmonics = 5
[[factor]]
name = "relief"
keys = ["pinion.tip_relief.depth", "gear.tip_relief.depth"]
levels = {{start = "1e-4 in", stop = "1.4e-3 in", count = {reliefs}}}
[[factor]]
key = "operating.torque"
levels = {{start = "100 lbf*in", stop = "1000 lbf*in", count = {torques}}}
"""


def environment() -> dict[str, str]:
    path = os.environ.get("PYTHONPATH", "")
    return dict(os.environ, PYTHONPATH=f"{ROOT}{os.pathsep}{path}" if path else str(ROOT))


def start_cluster(directory: Path) -> tuple[str, list[subprocess.Popen]]:
    """A Dask scheduler and 2 single-threaded workers, as on a real cluster; returns (address, processes)."""
    from gearmj.studies.dask_worker import QUIET
    from gearmj.studies.dask_worker import environment as dask_environment

    scheduler_file = directory / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL,
             "env": environment() | dask_environment(QUIET)}
    scheduler = subprocess.Popen(["dask", "scheduler", "--scheduler-file", str(scheduler_file), "--no-dashboard",
                                  "--port", "0"], **quiet)
    for _ in range(600):
        if scheduler_file.exists() and scheduler_file.stat().st_size:
            break
        time.sleep(0.1)
    address = json.loads(scheduler_file.read_text())["address"]
    workers = subprocess.Popen(["dask", "worker", address, "--nworkers", "2", "--nthreads", "1", "--no-dashboard"],
                               **quiet)
    from distributed import Client

    with Client(address) as client:
        client.wait_for_workers(2, timeout=120)
    return address, [workers, scheduler]


def tree_cpu(processes: list[subprocess.Popen]) -> float:
    """User + system CPU seconds of ``processes`` and all their descendants (the Dask cluster)."""
    import psutil

    total = 0.0
    for process in processes:
        root = psutil.Process(process.pid)
        for member in [root, *root.children(recursive=True)]:
            try:
                times = member.cpu_times()
            except psutil.NoSuchProcess:
                continue
            total += times.user + times.system
    return total


def run(plan: Path, out: Path, options: list[str], cluster: list[subprocess.Popen]) -> tuple[float, float, dict, float]:
    """One `gearmj study` process: (process wall time, CPU seconds of the study and its workers, its JSON, the
    1-min load average before it)."""
    import resource

    load = os.getloadavg()[0]
    before, cluster_before = resource.getrusage(resource.RUSAGE_CHILDREN), tree_cpu(cluster)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "gearmj.cli", "study", str(plan), "--out", str(out), "--json",
                           *options], env=environment(), capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    if "--scheduler" in options:  # the workers are the cluster's processes, not children of the study
        cpu += tree_cpu(cluster) - cluster_before
    return wall, cpu, json.loads(done.stdout), load


def single_run_cost() -> float:
    """Best of 20 wall times of one steady-state run (assembly with the LTCA, shooting, spectra), s."""
    from gearmj.lumped.run import run_lumped
    from gearmj.model import load_model

    model = load_model(MODEL, ['friction.model="coulomb"', "friction.mu=0.04", "solver.harmonics=5"])
    run_lumped(model)
    times = []
    for _ in range(20):
        start = time.perf_counter()
        run_lumped(model)
        times.append(time.perf_counter() - start)
    return min(times)


def largest_difference(reference: Path, other: Path) -> float:
    """Largest |difference| over every numeric result column (elapsed time aside); nan-aware."""
    import pyarrow.parquet as pq

    a, b = (pq.read_table(p / "results.parquet") for p in (reference, other))
    worst = 0.0
    for name in a.column_names:
        if name == "elapsed_s" or not str(a.schema.field(name).type).startswith("double"):
            continue
        x, y = (np.array(t.column(name).to_pylist(), dtype=float) for t in (a, b))
        same = (x == y) | (np.isnan(x) & np.isnan(y))
        worst = max(worst, float(np.nanmax(np.abs(x - y))) if not same.all() else 0.0)
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--reliefs", type=int, default=40)
    parser.add_argument("--torques", type=int, default=50)
    args = parser.parse_args()
    variants = args.reliefs * args.torques
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        plan = tmp / "plan.toml"
        plan.write_text(PLAN.format(model=MODEL, reliefs=args.reliefs, torques=args.torques))
        address, cluster = start_cluster(tmp)
        configs = {"serial": [], "jobs 2": ["--jobs", "2"], "dask scheduler": ["--scheduler", address],
                   "dask local": ["--dask", "--jobs", "2"]}
        load_before = os.getloadavg()
        baseline = single_run_cost()
        results: dict[str, list[tuple[float, float, dict, float]]] = {name: [] for name in configs}
        try:
            run(plan, tmp / "warm", [], cluster)     # numba cache written, files in the page cache
            cold = run(plan, tmp / "cold", ["--scheduler", address], cluster)   # fresh workers import gearmj once
            for round_index in range(args.rounds):
                names = list(configs)
                names = names[round_index % len(names):] + names[:round_index % len(names)]
                for name in names:
                    results[name].append(run(plan, tmp / f"{name.replace(' ', '_')}_{round_index}", configs[name],
                                             cluster))
        finally:
            for process in cluster:
                process.terminate()
                process.wait()
        load_after = os.getloadavg()
        best = {name: min(runs, key=lambda r: r[0]) for name, runs in results.items()}
        print(f"{variants}-variant tip relief x torque study (6-DOF shooting, 3 outputs x 5 orders), "
              f"{os.cpu_count()} cores, {args.rounds} interleaved rounds, best round shown")
        print(f"load average (1, 5, 15 min) before {', '.join(f'{v:.2f}' for v in load_before)}, "
              f"after {', '.join(f'{v:.2f}' for v in load_after)}")
        print(f"one steady-state run (run_lumped, best of 20): {1e3 * baseline:.2f} ms")
        print(f"first study on the fresh Dask workers (imports, numba): {cold[0]:.2f} s process, "
              f"{cold[2]['elapsed_s']:.2f} s study (not in the table: a cluster keeps its workers)")
        print(f"{'configuration':>16} {'load':>5} {'process s':>10} {'study s':>8} {'start s':>8} {'CPU s':>7} "
              f"{'cores':>6} {'variants/s':>11} {'ms/variant':>11} {'x 1 run':>8} {'CPU ms/var':>11} {'max diff':>9}")
        for name, (wall, cpu, payload, load) in best.items():
            index = results[name].index((wall, cpu, payload, load))
            reference = tmp / f"serial_{results['serial'].index(best['serial'])}"
            other = tmp / f"{name.replace(' ', '_')}_{index}"
            per_variant = wall / variants
            print(f"{name:>16} {load:5.2f} {wall:10.2f} {payload['elapsed_s']:8.2f} {payload['startup_s']:8.2f} "
                  f"{cpu:7.1f} {cpu / wall:6.2f} {variants / wall:11.1f} {1e3 * per_variant:11.3f} "
                  f"{per_variant / baseline:8.2f} {1e3 * cpu / variants:11.3f} {largest_difference(reference, other):9.1e}")
        serial, jobs, dask = best["serial"], best["jobs 2"], best["dask scheduler"]
        print(f"throughput ratios (process wall): jobs 2 / serial {serial[0] / jobs[0]:.2f}x, "
              f"dask scheduler / jobs 2 {jobs[0] / dask[0]:.2f}x, dask local / jobs 2 {jobs[0] / best['dask local'][0]:.2f}x")
        print(f"throughput ratios (study time): jobs 2 / serial {serial[2]['elapsed_s'] / jobs[2]['elapsed_s']:.2f}x, "
              f"dask scheduler / jobs 2 {jobs[2]['elapsed_s'] / dask[2]['elapsed_s']:.2f}x")
        print(f"CPU per variant relative to serial (parallel overhead): jobs 2 {jobs[1] / serial[1]:.2f}, "
              f"dask scheduler {dask[1] / serial[1]:.2f}, dask local {best['dask local'][1] / serial[1]:.2f}; "
              f"'cores' is CPU s / process s, the share of the machine the configuration got")
        print("every round (process s, CPU s):", {name: [(round(r[0], 2), round(r[1], 1)) for r in runs]
                                                  for name, runs in results.items()})
        for index in range(args.rounds):
            serial, jobs, dask, local = (results[name][index] for name in configs)
            print(f"round {index + 1}, load {min(r[3] for r in (serial, jobs, dask, local)):.2f}-"
                  f"{max(r[3] for r in (serial, jobs, dask, local)):.2f}: jobs 2 / serial {serial[0] / jobs[0]:.2f}x "
                  f"(study time {serial[2]['elapsed_s'] / jobs[2]['elapsed_s']:.2f}x), dask scheduler / jobs 2 "
                  f"{jobs[0] / dask[0]:.2f}x, dask local / jobs 2 {jobs[0] / local[0]:.2f}x; CPU per variant / serial: "
                  f"jobs 2 {jobs[1] / serial[1]:.2f}, dask scheduler {dask[1] / serial[1]:.2f}, "
                  f"dask local {local[1] / serial[1]:.2f}")


if __name__ == "__main__":
    main()
