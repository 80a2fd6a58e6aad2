"""Golden files: the CLI JSON of every bundled model (info, run; pairs also stiffness) against tests/golden/.

These are regression checks (they pin the numbers, not the physics: a changed model or method must change them on
purpose). Numbers agree to a relative 1e-6 of the value, or to 1e-9 of the largest magnitude in the same list (the
round-off lines of a spectrum, e.g. an OLOA order at mu = 0); lists keep their lengths, objects their keys, strings
their text (numbers inside warnings to the same tolerance). A harmonic of a run is negligible where its amplitude is
below 1e-9 of the largest harmonic of the same unit in the run (e.g. the carrier force of a phased planetary set,
cancelled to 4e-12 N against kN mesh loads): its amplitude agrees to that floor and its phase, which round-off
alone decides, is not compared. Measured run to run on one machine: exact; the
tolerance leaves room for other BLAS builds and CPUs (shooting solves (I - Phi) x = b, condition ~1e2).

Regenerate after an intended change, and review the diff of tests/golden/ before committing it:

    GEARMJ_UPDATE_GOLDEN=1 pytest tests/test_golden.py
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import pytest

from gearmj.bundled import bundled_models
from gearmj.cli import main

GOLDEN = Path(__file__).parent / "golden"
RTOL, LIST_ATOL = 1e-6, 1e-9
_NUMBER = re.compile(r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?")
CASES = [(m.name, command) for m in bundled_models() for command in ("info", "run")] + \
        [(m.name, "stiffness") for m in bundled_models() if m.kind != "gear train"]


def compare(value, golden, where: str, scale: float | None = None) -> None:
    """Assert ``value`` equals ``golden`` within the module's tolerances (``scale``: largest magnitude of the list)."""
    if isinstance(golden, dict):
        assert isinstance(value, dict) and set(value) == set(golden), f"{where}: keys {sorted(set(value) ^ set(golden))}"
        for key in golden:
            compare(value[key], golden[key], f"{where}.{key}")
    elif isinstance(golden, list):
        assert isinstance(value, list) and len(value) == len(golden), f"{where}: length"
        numbers = [abs(g) for g in golden if isinstance(g, (int, float)) and not isinstance(g, bool)]
        largest = max(numbers, default=0.0)
        for k, (v, g) in enumerate(zip(value, golden)):
            compare(v, g, f"{where}[{k}]", largest)
    elif isinstance(golden, str):
        assert isinstance(value, str) and _NUMBER.sub("#", value) == _NUMBER.sub("#", golden), f"{where}: {value!r}"
        for v, g in zip(_NUMBER.findall(value), _NUMBER.findall(golden)):
            assert math.isclose(float(v), float(g), rel_tol=1e-3, abs_tol=1e-12), f"{where}: {value!r} vs {golden!r}"
    elif isinstance(golden, bool) or golden is None:
        assert value == golden, f"{where}: {value!r} != {golden!r}"
    else:
        atol = LIST_ATOL * scale if scale else 0.0
        assert math.isclose(value, golden, rel_tol=RTOL, abs_tol=atol), f"{where}: {value!r} != {golden!r}"


def _unit(channel: str) -> str:
    return channel.rsplit("_", 1)[-1]


def _channels(harmonics: dict, prefix: tuple = ()):
    """(path, channel name, amplitudes) of every harmonic list of a run's ``harmonics`` (nested by mesh or not)."""
    for key, value in harmonics.items():
        if isinstance(value, dict):
            yield from _channels(value, prefix + (key,))
        else:
            yield prefix + (key,), key, value


def _dig(payload: dict, path: tuple):
    for key in path:
        payload = payload[key]
    return payload


def compare_run(value: dict, golden: dict, where: str) -> None:
    """:func:`compare` with the harmonics of a run held to the floor of their unit, negligible phases skipped."""
    harmonics = golden.get("harmonics")
    if not isinstance(harmonics, dict) or "harmonic_phases_rad" not in golden:
        return compare(value, golden, where)
    floors: dict[str, float] = {}
    for _, channel, amplitudes in _channels(harmonics):
        floors[_unit(channel)] = max(floors.get(_unit(channel), 0.0), LIST_ATOL * max(map(abs, amplitudes), default=0))
    assert set(value) == set(golden), f"{where}: keys {sorted(set(value) ^ set(golden))}"
    rest = [k for k in golden if k not in ("harmonics", "harmonic_phases_rad")]
    compare({k: value[k] for k in rest}, {k: golden[k] for k in rest}, where)
    for path, channel, amplitudes in _channels(harmonics):
        floor, name = floors[_unit(channel)], f"{where}.harmonics.{'.'.join(path)}"
        mine, phases, golden_phases = (_dig(value["harmonics"], path), _dig(value["harmonic_phases_rad"], path),
                                       _dig(golden["harmonic_phases_rad"], path))
        assert len(mine) == len(amplitudes) and len(phases) == len(golden_phases), f"{name}: length"
        for k, (a, g) in enumerate(zip(mine, amplitudes)):
            assert math.isclose(a, g, rel_tol=RTOL, abs_tol=floor), f"{name}[{k}]: {a!r} != {g!r}"
            if abs(g) > floor:
                compare(phases[k], golden_phases[k], f"{name} phase[{k}]", math.pi)


@pytest.mark.parametrize("name, command", CASES, ids=[f"{n}-{c}" for n, c in CASES])
def test_cli_json_of_the_bundled_models_is_unchanged(name, command, capsys):
    assert main([command, name, "--json", "-q"]) == 0
    payload = json.loads(capsys.readouterr().out)
    path = GOLDEN / f"{name}.{command}.json"
    if os.environ.get("GEARMJ_UPDATE_GOLDEN"):
        GOLDEN.mkdir(exist_ok=True)
        path.write_text(json.dumps(payload, indent=1, sort_keys=True) + "\n")
    assert path.exists(), f"no golden file {path.name}: GEARMJ_UPDATE_GOLDEN=1 pytest tests/test_golden.py"
    compare_run(payload, json.loads(path.read_text()), f"{name} {command}")


def test_the_comparison_catches_a_small_change():
    golden = {"harmonics": {"dte_m": [3.8e-6, 1.2e-6, 1e-21]}, "warnings": ["a load of -35.71 N"], "dof": 6}
    compare({"harmonics": {"dte_m": [3.8e-6, 1.2e-6, 3e-16]}, "warnings": ["a load of -35.71 N"], "dof": 6},
            golden, "ok")                                           # round-off line: within 1e-9 of the largest
    for changed in ({"harmonics": {"dte_m": [3.8e-6 * (1 + 1e-5), 1.2e-6, 1e-21]}, "warnings": golden["warnings"],
                     "dof": 6},
                    {**golden, "warnings": ["a load of -40 N"]}, {**golden, "dof": 12}, {**golden, "extra": 1}):
        with pytest.raises(AssertionError):
            compare(changed, golden, "changed")


def test_a_negligible_harmonic_keeps_its_floor_and_drops_its_phase():
    golden = {"harmonics": {"m1": {"bearing_fx_n": [1e3, 4e-12], "dte_m": [1e-6, 2e-7]}},
              "harmonic_phases_rad": {"m1": {"bearing_fx_n": [0.5, -1.9], "dte_m": [0.1, 0.2]}}}
    round_off = {"harmonics": {"m1": {"bearing_fx_n": [1e3, 5e-12], "dte_m": [1e-6, 2e-7]}},
                 "harmonic_phases_rad": {"m1": {"bearing_fx_n": [0.5, -0.7], "dte_m": [0.1, 0.2]}}}
    compare_run(round_off, golden, "ok")
    for path, value in ((("harmonic_phases_rad", "dte_m", 1), 0.2 + 1e-5), (("harmonics", "bearing_fx_n", 1), 1e-5),
                        (("harmonic_phases_rad", "bearing_fx_n", 0), 0.5 + 1e-5)):
        changed = json.loads(json.dumps(golden))
        changed[path[0]]["m1"][path[1]][path[2]] = value
        with pytest.raises(AssertionError):
            compare_run(changed, golden, "changed")
