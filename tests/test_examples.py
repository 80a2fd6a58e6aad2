"""Every numbered script in examples/ runs with its quick budget, meets its own agreement check and writes its figure.

Each script compares two methods on one of He's examples and exits with status 1 when they disagree beyond its
stated tolerance (see examples/README.md for which comparisons are independent and which are consistency checks).
"""

from __future__ import annotations

import runpy
import sys

import pytest

from conftest import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("[0-9][0-9]_*.py"))
#: the examples that take seconds even with their quick budget (still run by default; not with -m "not slow")
SLOW = {"04_hbm_vs_shooting_sweep", "05_stability_floquet_vs_determinant", "08_whine_rayleigh_vs_substitute",
        "09_planetary_pin_tilt_face_load"}


def test_examples_are_numbered_and_listed():
    listed = (ROOT / "examples" / "README.md").read_text()
    assert [p.name[:2] for p in EXAMPLES] == [f"{k:02d}" for k in range(1, len(EXAMPLES) + 1)]
    assert all(f"`{p.name}`" in listed for p in EXAMPLES)


@pytest.mark.parametrize("script", [pytest.param(p, id=p.stem, marks=[pytest.mark.slow] if p.stem in SLOW else [])
                                    for p in EXAMPLES])
def test_example_agrees_and_writes_its_figure(script, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("GEARMJ_EXAMPLES_QUICK", "1")
    monkeypatch.syspath_prepend(str(script.parent))
    monkeypatch.setattr(sys, "argv", [str(script), "--out", str(tmp_path)])
    try:
        runpy.run_path(str(script), run_name="__main__")
    except SystemExit as exc:
        pytest.fail(f"{script.name} exited with status {exc.code}:\n{capsys.readouterr().out}")
    out = capsys.readouterr().out
    assert "-> agree" in out and "DISAGREE" not in out
    assert (tmp_path / f"{script.stem}.png").stat().st_size > 10_000
