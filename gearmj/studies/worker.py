"""The code a study runs in each worker: a batch of variants in, one result row per variant out.

Everything a worker receives is plain data (the base model and analysis dataclasses, the variants) and
the function is a module-level one, importable on any machine that has gearmj: no closure is pickled.
A worker keeps its :class:`~gearmj.studies.reuse.Reuse` memos for its life and runs its solves on one
BLAS thread (N workers on N cores). A variant that raises is recorded with its error; the batch goes
on. Every variant is computed the same way on every executor, so the results are bit-identical.
"""

from __future__ import annotations

import os
import time
import traceback
import warnings
from dataclasses import dataclass
from typing import Any

from gearmj.blas import one_blas_thread
from gearmj.studies.analyses import AnalysisSpec, analyse
from gearmj.studies.reuse import Reuse
from gearmj.studies.variants import Variant, with_settings

#: the memos of this process
_REUSE = Reuse()
#: glibc ``mallopt`` options (malloc.h)
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
#: glibc's default mmap threshold and the ceiling its dynamic rule raises it to on 64-bit
#: (DEFAULT_MMAP_THRESHOLD_MAX), bytes
DEFAULT_MMAP_THRESHOLD, DYNAMIC_MMAP_CEILING = 128 * 1024, 32 * 1024 * 1024


@dataclass(frozen=True)
class Batch:
    """Variants of one study sent to a worker together (a task lasts long enough to hide its overhead)."""

    base: Any                      # the base model (GearPair), SI
    analysis: AnalysisSpec
    variants: tuple[Variant, ...]


def error_text(exc: BaseException) -> str:
    """One line: the exception type, its message and where in gearmj it was raised."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if f"{os.sep}gearmj{os.sep}" in f.filename]
    where = f" (at {os.path.basename(frames[-1].filename)}:{frames[-1].lineno})" if frames else ""
    message = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {message}{where}"


def run_variant(base, analysis: AnalysisSpec, variant: Variant, reuse: Reuse = _REUSE) -> dict[str, Any]:
    """The result row of one variant: ``variant``, ``status`` ('ok' or 'failed'), ``error``, ``warnings`` (the
    run's own: separation, instability, ...), ``library_warnings`` (Python warnings raised meanwhile),
    ``elapsed_s`` and the analysis columns (absent for a failed variant)."""
    from gearmj.model.validate import validate_model

    start = time.perf_counter()
    row: dict[str, Any] = {"variant": variant.id}
    with warnings.catch_warnings(record=True) as caught, one_blas_thread():
        warnings.simplefilter("always")
        try:
            model = with_settings(base, variant.settings)
            validate_model(model)
            outcome = analyse(model, analysis, reuse)
        except Exception as exc:  # recorded, the study goes on
            if isinstance(exc.__context__, KeyboardInterrupt):  # Ctrl-C inside compiled code: stop, do not record
                raise KeyboardInterrupt from None
            row |= {"status": "failed", "error": error_text(exc), "warnings": []}
        else:
            row |= {"status": "ok", "error": None, "warnings": list(outcome.warnings), **outcome.values}
        row["library_warnings"] = list(dict.fromkeys(str(w.message) for w in caught))
    row["elapsed_s"] = time.perf_counter() - start
    return row


def run_batch(batch: Batch) -> list[dict[str, Any]]:
    """Result rows of every variant of ``batch`` (the task function of every executor)."""
    return [run_variant(batch.base, batch.analysis, variant) for variant in batch.variants]


def mallopt(option: int, value: int) -> bool:
    """glibc ``mallopt(option, value)``; False where there is no glibc (macOS, musl)."""
    import ctypes

    try:
        return bool(ctypes.CDLL(None).mallopt(option, value))
    except (OSError, AttributeError):
        return False


def worker_malloc() -> bool:
    """Fix glibc's malloc thresholds of a worker process at the ceiling of their dynamic rule: arrays up to
    32 MiB come from the heap and up to 64 MiB of freed heap is kept. A variant allocates and frees a few MB of
    arrays; with the thresholds where glibc happens to have moved them (a forked worker: ~1300 page faults and
    2 ms of system time per ~8 ms variant, measured in tests/benchmarks/bench_study_cpu.py) or frozen at 128 KiB
    (a Dask worker, :mod:`gearmj.studies.dask_worker`) the kernel maps and zeroes them again for every
    variant. No number changes. False without glibc."""
    return mallopt(M_MMAP_THRESHOLD, DYNAMIC_MMAP_CEILING) and mallopt(M_TRIM_THRESHOLD, 2 * DYNAMIC_MMAP_CEILING)


def worker_info() -> dict[str, Any]:
    """gearmj version and process id of this worker (checked by the Dask executor before a study)."""
    import gearmj

    return {"version": gearmj.__version__, "pid": os.getpid()}
