"""Behaviour checks of the start-up cost (issue 18): a command imports only what it uses, and the BLAS cap.

Measured timings are in tests/benchmarks/bench_startup.py (never asserted here). These checks run the CLI in a
fresh interpreter and look at ``sys.modules`` afterwards: a pair's ``run`` (shooting by the numpy step maps),
``info``, ``stiffness`` and ``friction`` must not import numba, scipy.linalg, matplotlib, mujoco or pint (the
bundled models' units take the fast path of gearmj.units).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import ROOT

HEAVY = ("numba", "scipy.linalg", "matplotlib", "mujoco", "pint", "gearmj.lumped.kernel", "gearmj.system.compiled")

PROBE = """
import contextlib, io, json, sys
from gearmj.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    status = main(sys.argv[1:])
print(json.dumps({"status": status, "loaded": [m for m in %r if m in sys.modules]}))
""" % (HEAVY,)


def loaded_after(*argv: str) -> dict:
    done = subprocess.run([sys.executable, "-c", PROBE, *argv], cwd=ROOT, capture_output=True, text=True,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("command", ["run", "info", "stiffness", "friction"])
def test_pair_commands_import_no_compiler_plotting_mujoco_or_pint(command):
    probe = loaded_after(command, str(ROOT / "models" / "nasa_art_spur.toml"))
    assert probe["status"] == 0
    assert probe["loaded"] == []


def test_one_blas_thread_caps_a_blas_loaded_inside_the_block():
    """scipy.linalg imported inside the block: its BLAS is capped at the next nested block, and every library gets
    its thread count back on exit."""
    code = """
import json
from gearmj.blas import one_blas_thread
from threadpoolctl import ThreadpoolController
counts = lambda: {lib.filepath: lib.num_threads for lib in ThreadpoolController().lib_controllers
                  if lib.user_api == "blas"}
with one_blas_thread():
    import scipy.linalg
    with one_blas_thread():
        inner = counts()
print(json.dumps({"inner": inner, "after": counts()}))
"""
    env = {"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin", "OPENBLAS_NUM_THREADS": "2"}
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, env=env, check=True)
    result = json.loads(done.stdout)
    assert len(result["inner"]) >= 1 and set(result["inner"].values()) == {1}
    assert result["after"] == {path: 2 for path in result["after"]}
