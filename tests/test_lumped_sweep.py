"""Sweeps (He 2.6.3, Figs. 2.17-2.19): torque trends of Example II, shooting vs HBM vs time integration."""

from __future__ import annotations

import numpy as np
import pytest

from gearmj.lumped.sweep import model_at, sweep
from gearmj.model import load_model
from gearmj.stiffness import mesh_stiffness
from conftest import model_path

LBF_IN = 0.1129848290276167     # N m
TORQUES = np.arange(150.0, 1051.0, 100.0) * LBF_IN


@pytest.fixture(scope="module")
def example_ii():
    tip_relief = load_model(model_path("nasa_spur_tip_relief"))
    perfect = load_model(model_path("nasa_spur_perfect"))
    return {name: (model, sweep(model, "torque", TORQUES, harmonics=3))
            for name, model in (("II-B", tip_relief), ("II-A", perfect))}


def test_loa_harmonics_are_smallest_at_the_optimal_torque(example_ii):
    """II-B at 4875 rpm: the first LOA harmonics (DTE, x_p, F_pBx) are smallest where the loaded STE's first
    harmonic is smallest -- the optimal torque of the tip relief (He Figs. 2.10, 2.17, 2.19)."""
    model, result = example_ii["II-B"]
    ste = np.array([mesh_stiffness(model_at(model, "torque", t)).ste_harmonics(1)[0] for t in TORQUES])
    optimum = int(np.argmin(ste))
    assert 0 < optimum < len(TORQUES) - 1          # an interior optimum
    for name in ("dte_m", "xp_m", "fpbx_n"):
        first = result.harmonics[name][:, 0]
        assert int(np.argmin(first)) == optimum, name
        assert first[optimum] < 0.5 * first.max()


def test_perfect_involute_dte_grows_with_torque_and_exceeds_tip_relief_at_the_optimum(example_ii):
    """II-A: DTE harmonics grow monotonically with torque, well above II-B near the optimal torque (He Fig. 2.19)."""
    _, perfect = example_ii["II-A"]
    _, relief = example_ii["II-B"]
    first = perfect.harmonics["dte_m"][:, 0]
    assert (np.diff(first) > 0).all()
    optimum = int(np.argmin(relief.harmonics["dte_m"][:, 0]))
    assert first[optimum] > 3 * relief.harmonics["dte_m"][optimum, 0]


def test_first_oloa_harmonic_grows_with_torque(example_ii):
    """II-B: the first OLOA harmonic grows monotonically with mean torque (He Fig. 2.18)."""
    _, result = example_ii["II-B"]
    window = (TORQUES >= 500 * LBF_IN - 1e-9) & (TORQUES <= 900 * LBF_IN + 1e-9)
    for name in ("yp_m", "fpby_n"):
        assert (np.diff(result.harmonics[name][window, 0]) > 0).all(), name


def test_shooting_hbm_and_time_sweeps_agree():
    """Three independent steady-state methods on a speed sweep of Example I (SDOF, mu = 0.1)."""
    model = load_model(model_path("nasa_art_spur"), ['stiffness.method="rectangular"', "friction.mu=0.1",
                                                     "solver.cycles=60", "solver.steps_per_cycle=1024"])
    speeds = np.array([300.0, 700.0, 1500.0]) * np.pi / 30
    results = {method: sweep(model, "speed", speeds, method, harmonics=3, dof=1) for method in ("shooting", "time")}
    for method in ("time",):
        a, b = results[method].harmonics["dte_m"], results["shooting"].harmonics["dte_m"]
        assert np.abs(a - b).max() < 1e-5 * np.abs(b).max(), method
    hbm = sweep(model, "speed", speeds, "hbm", harmonics=40, dof=1).harmonics["dte_m"][:, :3]
    assert np.abs(hbm - results["shooting"].harmonics["dte_m"]).max() < 5e-3 * np.abs(hbm).max()  # 1.5e-3 measured


@pytest.mark.parametrize("friction", ["coulomb", "benedict-kelley"])
def test_speed_sweep_builder_equals_assembly_at_each_speed(friction):
    """Sharing one static stiffness analysis over a speed sweep changes nothing (the loaded k_i depend on the load
    only, not on the speed)."""
    from gearmj.lumped.assembly import assemble
    from gearmj.lumped.sweep import model_at, system_builder

    model = load_model(model_path("nasa_art_spur"), [f"friction.model={friction}"])
    build = system_builder(model, "speed", 6)
    for speed in (30.0, 400.0):
        reused, direct = build(speed), assemble(model_at(model, "speed", speed), 6)
        assert reused.period == pytest.approx(direct.period, rel=1e-14)
        for name in ("mass", "damping", "stiffness", "force"):
            assert np.allclose(getattr(reused, name), getattr(direct, name), rtol=1e-12, atol=0), name


def _assert_same(scaled, built, path: str = "system") -> None:
    """Equal field by field: floats and arrays to 1e-14 relative, everything else exactly."""
    import dataclasses

    if dataclasses.is_dataclass(built) and not isinstance(built, type):
        assert type(scaled) is type(built), path
        for field in dataclasses.fields(built):
            _assert_same(getattr(scaled, field.name), getattr(built, field.name), f"{path}.{field.name}")
    elif isinstance(built, (tuple, list)):
        assert len(scaled) == len(built), path
        for k, (a, b) in enumerate(zip(scaled, built)):
            _assert_same(a, b, f"{path}[{k}]")
    elif isinstance(built, dict):
        assert scaled.keys() == built.keys(), path
        for key in built:
            _assert_same(scaled[key], built[key], f"{path}[{key!r}]")
    elif isinstance(built, np.ndarray):
        assert scaled.shape == built.shape and np.allclose(scaled, built, rtol=1e-14, atol=0), path
    elif isinstance(built, float):
        assert scaled == pytest.approx(built, rel=1e-14, abs=0), path
    else:
        assert scaled == built, path


@pytest.mark.parametrize("name, dof, overrides", [
    ("nasa_art_spur", 6, []), ("nasa_art_spur", 1, []), ("nasa_art_helical", 12, []), ("nasa_art_helical", 6, []),
    ("nasa_spur_perfect", 6, ['friction.model="coulomb"']), ("nasa_art_spur_train", 6, []),
    ("two_stage_drivetrain", 6, ['mesh.stage2.friction.model="coulomb"']), ("three_stage_reduction", 6, [])])
def test_speed_scaled_train_system_equals_the_compiled_one(name, dof, overrides):
    """Consistency: a speed sweep's systems scaled from the first (:func:`scaled_train`: speeds and periods only)
    equal, field by field, the systems compiled from the model at each speed."""
    from gearmj.lumped.sweep import scaled_train, speed_invariant, train_builder
    from gearmj.model.loader import load_train

    train = load_train(model_path(name), overrides)
    assert speed_invariant(train, "speed")
    build, speed = train_builder(train, "speed", dof), train.drive.speed
    scaled = scaled_train(build(speed), speed)
    for factor in (0.37, 2.9):
        _assert_same(scaled(factor * speed), build(factor * speed))
