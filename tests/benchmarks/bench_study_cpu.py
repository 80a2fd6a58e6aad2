"""CPU per variant of each study executor, where it goes, and the page faults: the load-independent evidence.

On a 2-core machine shared with other work, wall-time ratios of parallel runs say more about the others' load
than about the executors (bench_study.py prints them with the load). What an executor costs per variant does
not depend on the load much: the CPU seconds of its worker processes (user and system), of the study process
(for a LocalCluster it hosts the scheduler and the nannies) and the minor page faults of the workers, read from
/proc (Linux) around the same batches of the bench_study plan (He Example II-B, 6-DOF shooting, 3 outputs x 5
orders), after every executor has run a few batches (imports, memos):

* serial -- this process;
* jobs 1, jobs 2 -- gearmj's local processes (one: the serial work in a worker process);
* dask defaults -- a LocalCluster of 2 single-threaded worker processes with Dask's defaults, the batches
  mapped onto it directly: the Dask executor as it was before (main b88a7df);
* dask study -- gearmj's Dask executor (LocalCluster of 2): the study's worker plugin and settings
  (gearmj/studies/dask_worker.py).

Configurations alternate in rounds; the median round is shown, with the load average (1 min) at its start and
the largest difference of every result from the serial rows (0: bit-identical).

    python tests/benchmarks/bench_study_cpu.py [--rounds 3] [--reliefs 10] [--torques 40] [--batch 12]
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_study import MODEL, PLAN  # noqa: E402

TICK = os.sysconf("SC_CLK_TCK")


def counters(pid: int) -> tuple[float, float, int]:
    """(user s, system s, minor page faults) of process ``pid`` from /proc/<pid>/stat."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return int(fields[11]) / TICK, int(fields[12]) / TICK, int(fields[7])


def descendants() -> list[int]:
    import psutil

    return [child.pid for child in psutil.Process().children(recursive=True)]


def snapshot(pids: list[int]) -> np.ndarray:
    """Summed (user s, system s, faults) of ``pids`` (gone ones count 0), then this process's own three."""
    total = np.zeros(3)
    for pid in pids:
        try:
            total += counters(pid)
        except (FileNotFoundError, ProcessLookupError):
            continue
    return np.array([*total, *counters(os.getpid())])


def measure(name: str, batches: list, warm: list) -> tuple[dict, list]:
    """Run ``batches`` on the configuration ``name``; returns (per-variant costs, rows)."""
    from gearmj.studies.executors import Dask, Processes, Serial
    from gearmj.studies.worker import run_batch

    variants = sum(len(batch.variants) for batch in batches)
    load = os.getloadavg()[0]
    if name == "dask defaults":
        import distributed

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                      silence_logs=logging.ERROR) as cluster, distributed.Client(cluster) as client:
            client.gather(client.map(run_batch, warm, pure=False))
            pids = descendants()
            before, start = snapshot(pids), time.perf_counter()
            rows = [row for future in distributed.as_completed(client.map(run_batch, batches, pure=False))
                    for row in future.result()]
            wall, after = time.perf_counter() - start, snapshot(pids)
    else:
        executor = {"serial": Serial(), "jobs 1": Processes(1), "jobs 2": Processes(2),
                    "dask study": Dask(workers=2)}[name]
        with executor:
            list(executor.run(warm))
            pids = descendants()
            before, start = snapshot(pids), time.perf_counter()
            rows = [row for done in executor.run(batches) for row in done]
            wall, after = time.perf_counter() - start, snapshot(pids)
    user, system, faults, own_user, own_system, own_faults = (after - before) / variants
    if name == "serial":  # the worker is this process
        user, system, faults, own_user, own_system = own_user, own_system, own_faults, 0.0, 0.0
    study = own_user + own_system
    return {"load": load, "wall": wall / variants, "user": user, "system": system, "faults": faults,
            "study": study}, rows


def largest_difference(reference: list[dict], rows: list[dict]) -> float:
    """Largest |difference| of every float result (elapsed time aside), rows matched by variant id."""
    by_id = {row["variant"]: row for row in rows}
    worst = 0.0
    for row in reference:
        other = by_id[row["variant"]]
        for key, value in row.items():
            if key != "elapsed_s" and isinstance(value, float) and value != other[key]:
                worst = max(worst, abs(value - other[key]) if np.isfinite(value) else np.inf)
    return worst


def main() -> None:
    from gearmj.studies.plan import read_plan
    from gearmj.studies.study import batches_of

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--reliefs", type=int, default=10)
    parser.add_argument("--torques", type=int, default=40)
    parser.add_argument("--batch", type=int, default=12, help="variants per task (a study picks ~0.1 s of work)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "plan.toml"
        path.write_text(PLAN.format(model=MODEL, reliefs=args.reliefs, torques=args.torques))
        plan = read_plan(path)
    items = plan.variants()
    batches, warm = (batches_of(plan, chosen, [args.batch] * len(chosen)) for chosen in (items, items[:4 * args.batch]))
    names = ["serial", "jobs 1", "jobs 2", "dask defaults", "dask study"]
    costs: dict[str, list[dict]] = {name: [] for name in names}
    reference, differences = None, {name: 0.0 for name in names}
    for round_index in range(args.rounds):
        for name in names[round_index % len(names):] + names[:round_index % len(names)]:
            cost, rows = measure(name, batches, warm)
            costs[name].append(cost)
            if name == "serial" and reference is None:
                reference = rows
            elif reference is not None:
                differences[name] = max(differences[name], largest_difference(reference, rows))
    print(f"{len(items)} variants of the bench_study plan in tasks of {args.batch}, {os.cpu_count()} cores, "
          f"{args.rounds} interleaved rounds, median round shown (ms per variant; faults per variant)")
    print(f"{'configuration':>14} {'load':>5} {'wall':>7} {'worker user':>12} {'worker sys':>11} {'faults':>7} "
          f"{'study proc':>11} {'CPU total':>10} {'/ serial':>9} {'max diff':>9}")
    serial_total = None
    for name in names:
        median = {key: statistics.median(c[key] for c in costs[name]) for key in costs[name][0]}
        total = median["user"] + median["system"] + median["study"]
        serial_total = serial_total or total
        print(f"{name:>14} {median['load']:5.2f} {1e3 * median['wall']:7.2f} {1e3 * median['user']:12.2f} "
              f"{1e3 * median['system']:11.2f} {median['faults']:7.0f} {1e3 * median['study']:11.2f} "
              f"{1e3 * total:10.2f} {total / serial_total:9.2f} {differences[name]:9.1e}")


if __name__ == "__main__":
    main()
