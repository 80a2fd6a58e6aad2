"""Where a study's batches run: in this process, in local worker processes, or on a Dask cluster.

Every executor runs the same task, :func:`gearmj.studies.worker.run_batch`, on plain data, and yields
each batch's rows as soon as that batch is done (in completion order; the study sorts the rows).

* :class:`Serial` -- in this process;
* :class:`Processes` -- ``jobs`` local processes (``concurrent.futures``): forked from this process
  when it runs no other thread (the numba functions it has compiled come along), else from a fork
  server that has imported gearmj (its first pool pays the imports once);
  each worker ignores Ctrl-C (the study stops them) and solves on one BLAS thread;
* :class:`Dask` -- a Dask distributed cluster at ``scheduler`` (``tcp://host:8786``), or a
  ``LocalCluster`` of ``workers`` processes with one thread each when no address is given. Workers
  must be processes, not threads: MuJoCo's callbacks are process-global, and gearmj caps BLAS per
  process. gearmj must be importable on the workers (same version; checked before the study). While the
  study runs, its workers use a default process's malloc thresholds and no statistical profiler
  (:mod:`gearmj.studies.dask_worker`: Dask's defaults cost 1.6-1.9x the CPU per variant).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections.abc import Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Any

from gearmj.errors import ModelError
from gearmj.studies.worker import Batch, run_batch, worker_info, worker_malloc

Rows = list[dict[str, Any]]


def cpu_count() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


@dataclass
class Serial:
    """Run every batch in this process."""

    workers: int = 1

    def __enter__(self) -> "Serial":
        return self

    def __exit__(self, *exc) -> None:
        return None

    def run(self, batches: Iterable[Batch]) -> Iterator[Rows]:
        for batch in batches:
            yield run_batch(batch)

    def describe(self) -> str:
        return "this process (serial)"


def _start_worker() -> None:
    """Worker initializer: Ctrl-C goes to the study, which shuts the pool down; fixed malloc thresholds
    (:func:`gearmj.studies.worker.worker_malloc`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    worker_malloc()


#: imported once by the fork server, so that its workers start with them (a second pool starts at once)
PRELOAD = ["gearmj.studies.worker", "gearmj.lumped.run", "gearmj.lumped.sweep", "gearmj.stiffness", "gearmj.hbm",
           "gearmj.floquet", "gearmj.model.validate"]


def pool_context():
    """``fork`` from a single-threaded process (instant, compiled code inherited), else a fork server that has
    imported gearmj (forking a process with other threads may deadlock the child), else ``spawn``."""
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    if "forkserver" in methods:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(PRELOAD)
        return context
    return multiprocessing.get_context("spawn")


@dataclass
class Processes:
    """Run batches on ``workers`` local processes."""

    workers: int
    method: str | None = None
    _pool: ProcessPoolExecutor | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if isinstance(self.workers, bool) or not isinstance(self.workers, int) or self.workers < 1:
            raise ModelError(f"--jobs = {self.workers!r} must be an integer of at least 1.")

    def __enter__(self) -> "Processes":
        context = multiprocessing.get_context(self.method) if self.method else pool_context()
        self._pool = ProcessPoolExecutor(self.workers, mp_context=context, initializer=_start_worker)
        return self

    def __exit__(self, *exc) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)

    def run(self, batches: Iterable[Batch]) -> Iterator[Rows]:
        futures = [self._pool.submit(run_batch, batch) for batch in batches]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            for future in futures:
                future.cancel()

    def describe(self) -> str:
        return f"{self.workers} local processes"


def _distributed():
    try:
        import distributed
    except ImportError:
        raise ModelError("the Dask executor needs the 'distributed' package: pip install 'gearmj[cluster]' "
                         "(or pip install 'dask[distributed]').") from None
    return distributed


@dataclass
class Dask:
    """Run batches on a Dask distributed cluster (``scheduler`` address) or a local one of ``workers``."""

    scheduler: str | None = None
    workers: int | None = None
    _client: Any = field(default=None, repr=False)
    _cluster: Any = field(default=None, repr=False)

    def __enter__(self) -> "Dask":
        import logging

        distributed = _distributed()
        import dask

        from gearmj.studies.dask_worker import QUIET, StudyWorker

        if self.scheduler is None:
            with dask.config.set(QUIET):  # the scheduler here and the workers read it as they start
                self._cluster = distributed.LocalCluster(n_workers=self.workers or cpu_count(), threads_per_worker=1,
                                                         processes=True, dashboard_address=None,
                                                         silence_logs=logging.ERROR)
            address = self._cluster
        else:
            address = self.scheduler
        try:
            self._client = distributed.Client(address, timeout="20s", set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise ModelError(f"--scheduler {self.scheduler!r}: cannot connect to a Dask scheduler there ({exc}).") \
                from None
        self.workers = self._check_workers()
        self._client.register_plugin(StudyWorker(), name=StudyWorker.name)
        return self

    def _check_workers(self) -> int:
        """Number of workers; each must import the same gearmj and run one thread."""
        import gearmj

        try:
            infos = self._client.run(worker_info)
        except Exception as exc:  # ImportError on a worker comes back wrapped
            raise ModelError(f"gearmj is not importable on the Dask workers ({exc}); install it there.") from None
        if not infos:
            raise ModelError(f"the Dask scheduler {self.scheduler!r} has no workers.")
        versions = {info["version"] for info in infos.values()}
        if versions != {gearmj.__version__}:
            raise ModelError(f"the Dask workers run gearmj {', '.join(sorted(versions))}, this process "
                             f"{gearmj.__version__}; install the same version on every worker.")
        threads = self._client.nthreads()
        if any(count > 1 for count in threads.values()):
            raise ModelError("the Dask workers run several threads each; start them with --nthreads 1 and one "
                             "process per core (MuJoCo callbacks and BLAS limits are per process).")
        return len(infos)

    def __exit__(self, *exc) -> None:
        from gearmj.studies.dask_worker import StudyWorker

        try:  # a shared cluster's workers get their own settings back
            self._client.unregister_worker_plugin(StudyWorker.name)
        except Exception:  # noqa: BLE001 (a worker gone or the scheduler unreachable: nothing to restore there)
            pass
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()

    def run(self, batches: Iterable[Batch]) -> Iterator[Rows]:
        distributed = _distributed()
        futures = self._client.map(run_batch, list(batches), pure=False)
        try:
            for future in distributed.as_completed(futures, loop=self._client.loop):
                yield future.result()
        finally:
            self._client.cancel(futures)

    def describe(self) -> str:
        where = self.scheduler or "a local Dask cluster"
        return f"Dask, {self.workers} workers at {where}"


Executor = Serial | Processes | Dask


def executor_for(jobs: int | None = None, scheduler: str | None = None, dask: bool = False) -> Executor:
    """The executor of the command-line options: ``--scheduler`` or ``--dask`` (Dask), ``--jobs N`` (processes)."""
    if scheduler is not None or dask:
        return Dask(scheduler, jobs)
    if jobs is None or jobs == 1:
        return Serial()
    return Processes(cpu_count() if jobs == 0 else jobs)
