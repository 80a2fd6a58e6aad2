"""The same plan gives bit-identical rows on every executor: serial, local processes, Dask (a LocalCluster of
two worker processes, started once), and ``gearmj sweep --jobs 2`` the JSON of the serial sweep.
Consistency checks: they prove the executors run the same computation, not the physics."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gearmj.cli import main
from gearmj.studies.executors import Dask, Processes, Serial
from gearmj.studies.plan import plan_from_dict
from gearmj.studies.study import run_study

from conftest import model_path

pytestmark = pytest.mark.slow


@pytest.fixture(scope="session")
def cluster():
    """A Dask LocalCluster of 2 single-threaded worker processes for the session."""
    distributed = pytest.importorskip("distributed")
    import logging

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=logging.ERROR) as local:
        yield local


def study():
    """Tip relief x torque on a grid, the relief start angle as a tolerance (2 draws), one failing torque."""
    return plan_from_dict({
        "study": {"name": "executors", "model": str(model_path("nasa_spur_tip_relief")),
                  "set": ['friction.model="coulomb"']},
        "analysis": {"kind": "steady", "outputs": ["dte_m", "fpbx_n"], "harmonics": 3},
        "design": {"sampling": "lhs", "samples": 2, "seed": 11},
        "factor": [{"keys": ["pinion.tip_relief.depth", "gear.tip_relief.depth"], "name": "relief",
                    "levels": ["4e-4 in", "9e-4 in"]},
                   {"key": "operating.torque", "levels": ["300 lbf*in", "-1 lbf*in", "700 lbf*in"]},
                   {"key": "pinion.tip_relief.start_roll_angle", "tolerance": "0.5 deg"}]})


def bits(table) -> dict:
    """Every column but the timing, floats as their bit patterns."""
    out = {}
    for name in table.column_names:
        if name == "elapsed_s":
            continue
        values = table.column(name).to_pylist()
        if values and all(isinstance(v, float) or v is None for v in values):
            out[name] = np.array([np.nan if v is None else v for v in values]).view(np.int64).tolist()
        else:
            out[name] = values
    return out


def test_serial_processes_and_dask_give_bit_identical_rows(request):
    plan = study()
    serial = run_study(plan, executor=Serial())
    processes = run_study(plan, executor=Processes(2))         # before the cluster's threads: workers forked
    dask = run_study(plan, executor=Dask(request.getfixturevalue("cluster").scheduler_address))
    assert serial.table.num_rows == 12 and serial.failed == 4                     # -1 lbf*in fails, the rest runs
    assert dask.executor.startswith("Dask, 2 workers")
    reference = bits(serial.table)
    assert bits(processes.table) == reference
    assert bits(dask.table) == reference


def test_sweep_with_two_jobs_gives_the_json_of_the_serial_sweep(capsys):
    argv = ["sweep", str(model_path("nasa_spur_tip_relief")), "--set", 'friction.model="coulomb"', "--torque",
            "300:900:12 lbf*in", "--harmonics", "3", "--method", "shooting", "--json"]  # shooting: phases too
    assert main(argv) == 0
    serial = json.loads(capsys.readouterr().out)
    assert main([*argv, "--jobs", "2"]) == 0
    parallel = json.loads(capsys.readouterr().out)
    phases = [np.array(payload.pop("harmonic_phases_rad")["dte_m"]) for payload in (parallel, serial)]
    assert parallel == serial
    assert np.allclose(*phases, rtol=0, atol=1e-14)  # stored as amplitude and phase
    assert len(serial["values"]) == 12 and len(serial["harmonics"]["dte_m"][0]) == 3


def test_dask_study_workers_pause_the_profiler_and_get_it_back(request):
    """The study's worker plugin (gearmj.studies.dask_worker) pauses Dask's statistical profiler and restores
    glibc's default-process malloc thresholds while the study runs, and gives the workers their settings back
    when it ends (a shared cluster). Consistency check of the set-up, not physics."""
    distributed = pytest.importorskip("distributed")
    from gearmj.studies.dask_worker import StudyWorker

    def profiling(dask_worker):
        return [dask_worker.periodic_callbacks[key].is_running() for key in ("profile", "profile-cycle")]

    with distributed.Client(request.getfixturevalue("cluster").scheduler_address) as client:
        assert all(all(state) for state in client.run(profiling).values())
        with Dask(client.scheduler.address):
            assert StudyWorker.name in client.run(lambda dask_worker: list(dask_worker.plugins)).popitem()[1]
            assert not any(any(state) for state in client.run(profiling).values())
        assert all(all(state) for state in client.run(profiling).values())
