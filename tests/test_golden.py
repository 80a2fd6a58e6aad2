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
#: runs over 1 s (the six-DOF helical planetary set's shooting, 2 s; the planetary + spur train, 1.5 s; the helical
#: planetary + helical pair train, 3 s) are slow
SLOW_RUNS = {("planetary_helical", "run"), ("planetary_two_stage", "run"), ("planetary_helical_two_stage", "run")}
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


def _channels(tree: dict, prefix: tuple = ()):
    """(path, amplitudes) of every channel list (``<name>_<unit>``) of a run's ``harmonics`` or spectrum amplitudes."""
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from _channels(value, prefix + (key,))
        else:
            yield prefix + (key,), value


def _dig(tree: dict, path: tuple):
    for key in path:
        tree = tree[key]
    return tree


def _lines(run: dict) -> dict:
    """{section: tree of channel lists} of a run: its ``harmonics`` and, when it has one, its spectrum amplitudes."""
    spectrum = run.get("spectrum")
    return {"harmonics": run["harmonics"]} | ({"spectrum": spectrum["amplitude"]} if isinstance(spectrum, dict) else {})


def _without_lines(run: dict) -> dict:
    """The run without its harmonics, their phases and the spectrum amplitudes (compared by :func:`compare_run`)."""
    rest = {k: v for k, v in run.items() if k not in ("harmonics", "harmonic_phases_rad")}
    if isinstance(rest.get("spectrum"), dict):
        rest["spectrum"] = {k: v for k, v in rest["spectrum"].items() if k != "amplitude"}
    return rest


def _unit(path: tuple) -> str:
    return path[-1].rsplit("_", 1)[-1]


def compare_run(value: dict, golden: dict, where: str) -> None:
    """:func:`compare` with the harmonics and spectrum lines of a run held to the floor of their unit, negligible
    phases skipped."""
    if "harmonic_phases_rad" not in golden:
        return compare(value, golden, where)
    assert set(value) == set(golden), f"{where}: keys {sorted(set(value) ^ set(golden))}"
    sections, mine = _lines(golden), _lines(value)
    floors: dict[str, float] = {}
    for tree in sections.values():
        for path, amplitudes in _channels(tree):
            floors[_unit(path)] = max(floors.get(_unit(path), 0.0), LIST_ATOL * max(map(abs, amplitudes), default=0.0))
    for section, tree in sections.items():
        for path, amplitudes in _channels(tree):
            floor, name, lines = floors[_unit(path)], f"{where}.{section}.{'.'.join(path)}", _dig(mine[section], path)
            assert len(lines) == len(amplitudes), f"{name}: length"
            for k, (a, g) in enumerate(zip(lines, amplitudes)):
                assert math.isclose(a, g, rel_tol=RTOL, abs_tol=floor), f"{name}[{k}]: {a!r} != {g!r}"
                if section == "harmonics" and abs(g) > floor:
                    compare(_dig(value["harmonic_phases_rad"], path)[k], _dig(golden["harmonic_phases_rad"], path)[k],
                            f"{name} phase[{k}]", math.pi)
    compare(_without_lines(value), _without_lines(golden), where)


@pytest.mark.parametrize("name, command", [pytest.param(*case, marks=pytest.mark.slow) if case in SLOW_RUNS else case
                                           for case in CASES], ids=[f"{n}-{c}" for n, c in CASES])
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
