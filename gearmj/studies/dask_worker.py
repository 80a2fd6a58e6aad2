"""What a Dask worker undoes of Dask's defaults while it runs a study (a worker plugin, registered by the study).

Measured on the 2000-variant benchmark (docs/studies.md; the task thread's CPU and page faults per variant
inside the worker): a Dask worker spent 1.6-1.9x the CPU of a serial variant, for two Dask defaults meant
for data-frame work, not for many small numpy solves:

* the nanny starts each worker with ``MALLOC_TRIM_THRESHOLD_=65536`` (``distributed.nanny.pre-spawn-environ``).
  Setting any glibc malloc threshold also freezes the mmap threshold at 128 KiB, so every array above it is a
  fresh ``mmap`` given back to the OS when freed: ~2400 page faults and 3.5-4.5 ms of system time per variant
  of ~7 ms (a serial process: ~100 faults, 0.3 ms);
* the statistical profiler samples the task thread's stack every 10 ms (``distributed.worker.profile``):
  ~1 ms of CPU per variant, and it takes the GIL from the task.

:class:`StudyWorker` sets glibc's thresholds as every study process has them
(:func:`gearmj.studies.worker.worker_malloc`: mmap 32 MiB, the ceiling of glibc's dynamic rule on 64-bit;
trim twice that) and pauses the profiler; ``teardown`` (the study unregisters the plugin when it ends)
restores both where Dask had set them, so a shared cluster's workers go back to their settings.
Neither changes a number: results stay bit-identical.

A ``LocalCluster`` started by the study also runs with :data:`QUIET` (Dask's diagnostics and monitors at 1-2 s
instead of 20-500 ms): an idle 2-worker cluster took 7.6 % of a core for them, 1.7 % so, on a machine whose
two cores run the two workers. For a cluster of your own, set the same keys in its Dask configuration
(e.g. ``DASK_DISTRIBUTED__ADMIN__TICK__INTERVAL=1s``; docs/studies.md).
"""

from __future__ import annotations

import os

from distributed.diagnostics.plugin import WorkerPlugin

from gearmj.studies.worker import DEFAULT_MMAP_THRESHOLD, M_MMAP_THRESHOLD, M_TRIM_THRESHOLD, mallopt, worker_malloc

#: Dask configuration of a study's LocalCluster: event-loop tick check (20 ms), dashboard metrics (0.5 s),
#: worker memory monitor (0.1 s), work stealing (0.1 s) at 1-2 s
QUIET = {"distributed.admin.tick.interval": "1s", "distributed.admin.system-monitor.interval": "2s",
         "distributed.worker.memory.monitor-interval": "1s", "distributed.scheduler.work-stealing-interval": "1s"}


def environment(config: dict[str, str]) -> dict[str, str]:
    """``config`` as the environment variables Dask reads (``DASK_DISTRIBUTED__ADMIN__TICK__INTERVAL``, ...), for
    ``dask scheduler`` and ``dask worker`` processes of your own."""
    return {"DASK_" + "__".join(part.upper().replace("-", "_") for part in key.split(".")): value
            for key, value in config.items()}


#: the worker's periodic callbacks of Dask's statistical profiler
PROFILER = ("profile", "profile-cycle")


class StudyWorker(WorkerPlugin):
    """Worker plugin of a study: a study process's malloc thresholds, no statistical profiler (module docstring)."""

    name = "gearmj-study"

    def __init__(self) -> None:
        self._paused: list = []
        self._trim: str | None = None

    def setup(self, worker) -> None:
        self._trim = os.environ.get("MALLOC_TRIM_THRESHOLD_")   # the nanny's setting, restored at the end
        worker_malloc()
        callbacks = getattr(worker, "periodic_callbacks", {})
        self._paused = [callbacks[key] for key in PROFILER if key in callbacks and callbacks[key].is_running()]
        for callback in self._paused:
            callback.stop()

    def teardown(self, worker) -> None:
        if self._trim is not None:
            mallopt(M_TRIM_THRESHOLD, int(self._trim))
            mallopt(M_MMAP_THRESHOLD, DEFAULT_MMAP_THRESHOLD)
        for callback in self._paused:
            callback.start()
        self._paused = []
