"""The Campbell diagram of a train with a helical planetary set: this tree against a baseline tree, ratios printed.

Each run is a fresh process (``python bench_planetary_campbell.py --one TREE``) that builds the default bundled
``planetary_helical_two_stage`` and times ``gearmj.studies.campbell.campbell_result`` over ``SPEEDS`` drive speeds
(the default diagram has 201); processes of the two trees alternate (interleaved pairs, each with its own
``NUMBA_CACHE_DIR``), the median of the pair ratios is the result, with the load average next to it. Equal accuracy:
the largest relative difference of the two trees' natural frequencies is printed (the same system at every speed).
The baseline is the tree of commit cccd96a (z17t: the system recompiled in full at every speed, the eigenproblems on
multi-threaded BLAS), exported with ``git archive cccd96a | tar -x -C /tmp/z17t-cccd96a``.

Run: ``python tests/benchmarks/bench_planetary_campbell.py [BASELINE_TREE]``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SPEEDS = 41
PAIRS = 10


def one(tree: str) -> None:
    """Time one diagram in this process (``tree`` on sys.path) and print {seconds, frequencies} as JSON."""
    sys.path.insert(0, tree)
    import numpy as np

    from gearmj.model.loader import load_train
    from gearmj.studies.campbell import campbell_result

    train = load_train(Path(tree) / "models" / "planetary_helical_two_stage.toml")
    speeds = np.linspace(0.05, 1.0, SPEEDS) * train.drive.speed
    campbell_result(train, speeds[:2])  # imports and JIT out of the timing
    start = time.perf_counter()
    result = campbell_result(train, speeds)
    seconds = time.perf_counter() - start
    print(json.dumps({"seconds": seconds, "frequencies": result.diagram.natural_frequencies_hz.tolist()}))


def run(tree: str, cache: str) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=tree, PYTHONWARNINGS="ignore")
    out = subprocess.run([sys.executable, __file__, "--one", tree], env=env, capture_output=True, text=True,
                         check=True, cwd=tree)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(baseline: str) -> None:
    import numpy as np

    ratios, ours, theirs = [], [], []
    for pair in range(PAIRS):
        base = run(baseline, "/tmp/bench-campbell-cache-base")
        new = run(str(ROOT), "/tmp/bench-campbell-cache-new")
        ratios.append(base["seconds"] / new["seconds"])
        ours.append(new["seconds"])
        theirs.append(base["seconds"])
        load = os.getloadavg()[0]
        print(f"pair {pair + 1}: baseline {base['seconds']:.2f} s, this tree {new['seconds']:.2f} s, "
              f"ratio {ratios[-1]:.2f} (load {load:.2f})")
    a, b = np.array(new["frequencies"]), np.array(base["frequencies"])
    print(f"{SPEEDS} speeds of planetary_helical_two_stage: median baseline {statistics.median(theirs):.2f} s, "
          f"this tree {statistics.median(ours):.2f} s, speed-up {statistics.median(ratios):.2f}x "
          f"(load {os.getloadavg()[0]:.2f}); frequencies agree to {np.max(np.abs(a - b) / b):.2e}")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--one":
        one(sys.argv[2])
    else:
        main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/z17t-cccd96a")
