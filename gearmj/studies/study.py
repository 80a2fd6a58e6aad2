"""Run a study: expand the plan, skip what is done, run the rest in batches on an executor, store rows.

The first pending variant runs in this process before any worker starts: it compiles (or loads) the
numba kernels once, so that forked workers inherit them and the numba cache is written before other
processes read it, and its time sets the batch sizes (a task lasts 0.5 s while much is left, down to 0.1 s
at the end: :func:`batch_sizes`). Finished rows are written as they arrive, at least every
``flush_seconds``; an interrupted study (Ctrl-C, SIGTERM) writes what it has before it stops. Rerun
with ``resume=True``, it skips every variant whose id is stored (failed ones too, unless
``retry_failed``).
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gearmj.errors import ModelError
from gearmj.studies.analyses import columns, unit_of
from gearmj.studies.executors import Executor, Serial
from gearmj.studies.factors import GridFactor
from gearmj.studies.plan import PlannedVariant, StudyPlan, read_plan
from gearmj.studies.store import FIXED, ResultStore, done_variants
from gearmj.studies.variants import canonical
from gearmj.studies.worker import Batch, run_batch

#: duration of the shortest and the longest task, s
BATCH_SECONDS, LONG_BATCH_SECONDS = 0.1, 0.5
#: a task takes 1 / (this x workers) of the variants left (guided self-scheduling)
BATCHES_PER_WORKER = 4


@dataclass
class StudyResult:
    """A finished (or resumed) study: its rows in plan order and what this run did."""

    plan: StudyPlan
    table: Any                 # pyarrow Table, one row per planned variant
    path: Path | None
    ran: int                   # variants computed by this run
    skipped: int               # variants found done
    elapsed_s: float           # wall time of this run's variants (with the executor's start)
    startup_s: float           # executor start (cluster, pool)
    executor: str
    warnings: list[str]

    @property
    def failed(self) -> int:
        return sum(1 for s in self.table.column("status").to_pylist() if s != "ok")

    @property
    def seconds_per_variant(self) -> float:
        """Wall time per variant computed by this run, s (nan when nothing ran)."""
        return self.elapsed_s / self.ran if self.ran else math.nan

    def variant_warnings(self) -> dict[str, list[int]]:
        """Each distinct warning of the variants (the runs' own and the library's) -> the indices that gave it."""
        where: dict[str, list[int]] = {}
        for row in self.table.select(["index", "warnings", "library_warnings"]).to_pylist():
            for message in dict.fromkeys((row["warnings"] or []) + (row["library_warnings"] or [])):
                where.setdefault(message, []).append(row["index"])
        return where

    def summary(self, responses: list[str] | None = None) -> dict[str, Any]:
        """Sensitivities, Sobol indices, best variant and distributions (:mod:`gearmj.studies.summary`)."""
        from gearmj.studies.summary import summarize

        return summarize(self.plan, self.table, responses or default_responses(self.plan))

    def to_pandas(self):
        """The rows as a pandas DataFrame (needs pandas)."""
        return self.table.to_pandas()


def default_responses(plan: StudyPlan) -> list[str]:
    """The outputs a summary reports by default: the first mesh order of each output, the objective, ... ."""
    spec = plan.analysis
    names = {"stiffness": ["ste_m_h1", "ste_peak_to_peak_m", "mean_stiffness_n_per_m"],
             "steady": [f"{o}_h1" for o in spec.outputs] + (["max_floquet_multiplier"] if spec.method != "hbm"
                                                             and spec.engine == "lumped" else []),
             "sweep": [f"{o}_h1_max" for o in spec.outputs],
             "stability": ["max_floquet_multiplier", "subharmonic_determinant"],
             "noise": ["overall_spl_db", "spl_db_h1"]}[spec.kind]
    if plan.objective is not None and plan.objective.output not in names:
        names.insert(0, plan.objective.output)
    return names


def table_columns(plan: StudyPlan) -> dict[str, str]:
    """Every column of the study's table and its type, in order."""
    factor_types = {}
    for factor in plan.factors:
        kind = "float"
        if isinstance(factor, GridFactor):
            kind = "int" if all(isinstance(v, int) for v in factor.levels) else \
                "str" if all(isinstance(v, str) for v in factor.levels) else "float"
        factor_types[factor.name] = kind
    fixed = dict(FIXED)
    head = {name: fixed.pop(name) for name in ("index", "variant")}
    return {**head, **factor_types, "block": "str", "sample": "int", **fixed, **columns(plan.analysis)}


def plan_metadata(plan: StudyPlan) -> dict[str, Any]:
    import gearmj

    return {"version": gearmj.__version__, "plan": {
        "name": plan.name, "base_model": str(getattr(plan.base, "source", "") or ""), "base_digest": plan.base_digest,
        "analysis": canonical(plan.analysis), "design": canonical(plan.design),
        "objective": canonical(plan.objective),
        "factors": [{"name": f.name, "keys": list(f.keys), "unit": f.unit, "type": type(f).__name__}
                    for f in plan.factors]}}


def make_store(plan: StudyPlan, out: str | Path | None) -> ResultStore:
    names = table_columns(plan)
    units = {name: unit_of(name) for name in columns(plan.analysis)} | plan.units() | {"elapsed_s": "s"}
    return ResultStore(out, names, units, plan_metadata(plan))


def batches_of(plan: StudyPlan, pending: list[PlannedVariant], sizes: list[int]) -> list[Batch]:
    """``pending`` cut into batches of ``sizes`` variants, in order."""
    ends = list(itertools.accumulate(sizes))
    return [Batch(plan.base, plan.analysis, tuple(p.variant for p in pending[end - size:end]))
            for size, end in zip(sizes, ends) if end - size < len(pending)]


def batch_sizes(seconds_per_variant: float, pending: int, workers: int) -> list[int]:
    """Variants per task, in order, by guided self-scheduling (Polychronopoulos & Kuck 1987): each task takes
    1 / (:data:`BATCHES_PER_WORKER` x ``workers``) of the variants left, kept between :data:`BATCH_SECONDS` and
    :data:`LONG_BATCH_SECONDS` of work -- long tasks while much is left (Dask's overhead per task is ~ms),
    short ones at the end, so the workers finish together -- and never more than 1 / (BATCHES_PER_WORKER x
    ``workers``) of the study."""
    cost, tasks = max(seconds_per_variant, 1e-6), BATCHES_PER_WORKER * workers
    shortest, longest = math.ceil(BATCH_SECONDS / cost), math.ceil(LONG_BATCH_SECONDS / cost)
    balanced = math.ceil(pending / tasks)  # a small study still gives every worker several tasks
    sizes: list[int] = []
    while pending > 0:
        size = min(pending, balanced, longest, max(shortest, math.ceil(pending / tasks)))
        sizes.append(size)
        pending -= size
    return sizes


class _Writer:
    """Adds the plan's columns to worker rows and writes them to the store at least every ``seconds``."""

    def __init__(self, store: ResultStore, planned: dict[str, PlannedVariant], seconds: float) -> None:
        self.store, self.planned, self.seconds = store, planned, seconds
        self.buffer: list[dict[str, Any]] = []
        self.last = time.perf_counter()
        self.count = 0
        self.bar = None

    def add(self, rows: list[dict[str, Any]]) -> None:
        for row in rows:
            planned = self.planned[row["variant"]]
            self.buffer.append({**row, "index": planned.variant.index, **planned.values, "block": planned.block,
                                "sample": planned.sample})
        self.count += len(rows)
        if self.bar is not None:
            self.bar.update(len(rows))
        if time.perf_counter() - self.last >= self.seconds:
            self.flush()

    def flush(self) -> None:
        self.store.write(self.buffer)
        self.buffer = []
        self.last = time.perf_counter()


def run_study(plan: StudyPlan | str | Path, out: str | Path | None = None, *, resume: bool = False,
              retry_failed: bool = False, executor: Executor | None = None, progress: bool = False,
              flush_seconds: float = 1.0) -> StudyResult:
    """Run every variant of ``plan`` not yet in ``out`` (default the plan's ``study.out``; a plan without one
    keeps its results in memory).

    ``executor`` is :class:`~gearmj.studies.executors.Serial` (default), ``Processes(n)`` or ``Dask(...)``.
    An ``out`` that already holds results needs ``resume=True``. ``progress`` shows a bar on stderr.
    Returns the rows of every planned variant (this run's and the stored ones) in plan order.
    """
    plan = read_plan(plan) if isinstance(plan, (str, Path)) else plan
    out = plan.out if out is None else out
    executor = Serial() if executor is None else executor
    store = make_store(plan, out)
    items = plan.variants()
    planned: dict[str, PlannedVariant] = {}
    for item in items:
        planned.setdefault(item.variant.id, item)
    stored = store.read() if store.files() else None   # a new study starts without pyarrow's tables (and pandas)
    if stored is not None and len(stored) and not resume:
        raise ModelError(f"study output {str(out)!r} already holds {len(stored)} variant results; pass --resume "
                         "(resume=True) to continue the study, or choose another output directory.")
    done = set() if stored is None else done_variants(stored, retry_failed) & set(planned)
    foreign = 0 if stored is None else len(set(stored.column("variant").to_pylist()) - set(planned))
    warnings = [f"{foreign} stored variants belong to another plan (kept in {out}, not in this study's table)."] \
        if foreign else []
    pending = [item for key, item in planned.items() if key not in done]
    writer = _Writer(store, planned, flush_seconds)
    start = time.perf_counter()
    try:
        startup = _execute(plan, pending, executor, writer, progress)
    finally:
        writer.flush()
    elapsed = time.perf_counter() - start
    store.merge({key: item.variant.index for key, item in planned.items()})
    return StudyResult(plan, _plan_table(items, store), None if out is None else Path(out), writer.count, len(done),
                       elapsed, startup, executor.describe(), warnings)


def study(plan: StudyPlan | dict | str | Path, out: str | Path | None = None, *, jobs: int | None = None,
          scheduler: str | None = None, dask: bool = False, resume: bool = False, retry_failed: bool = False,
          progress: bool = False) -> StudyResult:
    """Run a design study (docs/studies.md) and return its :class:`StudyResult`.

    ``plan`` is a plan file, its dict or a :class:`~gearmj.studies.plan.StudyPlan`; ``out`` the results
    directory (default the plan's ``study.out``; none: in memory). ``jobs`` local processes (0 = every
    core), or Dask: ``scheduler`` (``"tcp://host:8786"``) or ``dask=True`` (a LocalCluster of ``jobs``
    workers). ``resume`` skips the stored variants (failed ones too, unless ``retry_failed``).
    """
    from gearmj.studies.executors import executor_for
    from gearmj.studies.plan import plan_from_dict

    if isinstance(plan, dict):
        plan = plan_from_dict(plan)
    return run_study(plan, out, resume=resume, retry_failed=retry_failed,
                     executor=executor_for(jobs, scheduler, dask), progress=progress)


def _execute(plan: StudyPlan, pending: list[PlannedVariant], executor: Executor, writer: _Writer,
             progress: bool) -> float:
    """Run ``pending``: pilot variants here, the rest on ``executor``; returns the executor's start time, s.

    The progress bar starts after the executor.
    """
    total, pending, cost = len(pending), list(pending), math.inf
    while pending and (writer.count == 0 or cost < 1.0) and writer.count < 2:  # the first also compiles numba
        rows = run_batch(batches_of(plan, pending[:1], [1])[0])
        cost = rows[0]["elapsed_s"]
        writer.add(rows)
        pending.pop(0)
    start = time.perf_counter()
    with executor if pending else Serial():
        startup = time.perf_counter() - start
        with _progress_bar()(total=total, initial=writer.count, disable=not progress, desc="study",
                             unit="variant") as bar:
            writer.bar = bar
            if pending:
                sizes = batch_sizes(cost, len(pending), executor.workers)
                for rows in executor.run(batches_of(plan, pending, sizes)):
                    writer.add(rows)
    return startup


def _progress_bar():
    """tqdm without its monitor thread (a thread left running would keep the next pool from forking)."""
    from tqdm import tqdm

    class Bar(tqdm):
        monitor_interval = 0

    return Bar


def _plan_table(items: list[PlannedVariant], store: ResultStore):
    """The stored rows of the planned variants ``items``, one per planned variant, in plan order."""
    import pyarrow as pa

    table = store.read()
    position = {v: i for i, v in enumerate(table.column("variant").to_pylist())}
    found = [(item.variant.index, position[item.variant.id]) for item in items if item.variant.id in position]
    table = table.take(pa.array([row for _, row in found], type=pa.int64()))
    return table.set_column(0, "index", pa.array([index for index, _ in found], type=pa.int64()))
