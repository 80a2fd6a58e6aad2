"""The contact law in both engines: model keys, the compiled law, runs, the run JSON ``contact`` block, sweeps.

Independent: He Example II-B at 100 lb-in, 7800 rpm, zeta_m 0.01 -- the linear LTV model predicts a negative pair
load (separation) and with the unilateral law the pair loads stay >= 0 and the teeth separate and re-impact; the
impact load against momentum balance over the contact episode (the impulse of the pair load equals the change of
the relative momentum m_e delta' plus the impulse of the mean load); the jumps of the CLI up/down sweep bracket the
folds of the harmonic-balance continuation (a second method); the jump vanishing when the torque rises.
Consistency (labelled): the linear default is bit-identical to an explicit ``mesh.contact = "linear"`` and to
the linear law; the compiled contact law equals the linear law with every pair in contact and zero with none;
MuJoCo's event-located run agrees with the lumped event-located run on a separating run.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import model_path
from gearmj.cli import main
from gearmj.errors import ModelError
from gearmj.model import load_model
from gearmj.model.train import train_from_pair
from gearmj.system import compile_system
from gearmj.system.compiled import apply_meshes, pack_meshes

LBF_IN = 0.112984829  # N m
LIGHT = ["operating.torque=100 lbf*in", "operating.speed=7800 rpm", "damping.mesh_ratio=0.01"]


def cli_json(capsys, *argv: str) -> dict:
    assert main(list(argv) + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


def light(*more: str):
    return load_model(model_path("nasa_spur_tip_relief"), LIGHT + list(more))


def test_contact_keys_default_linear_and_bad_values():
    """``mesh.contact`` defaults to linear; a bad law names the key and the choices; a negative gap names the key."""
    assert light().mesh.contact == "linear" and light().mesh.backlash is None
    assert light("mesh.contact=backlash", "mesh.backlash=0.1 mm").mesh.backlash == pytest.approx(1e-4)
    with pytest.raises(ModelError, match="contact"):
        light("mesh.contact=sticky")
    with pytest.raises(ModelError, match="mesh.backlash"):
        compile_system(train_from_pair(light("mesh.contact=backlash", "mesh.backlash=-1 um")), 6)


def test_train_meshes_take_the_contact_key():
    """Every mesh of a train has its own ``contact`` key (``mesh.<name>.contact``)."""
    from gearmj.model.loader import load_train

    path = model_path("two_stage_drivetrain")
    raw = load_train(path)
    name = next(iter(raw.meshes))
    train = load_train(path, [f"mesh.{name}.contact=unilateral"])
    system = compile_system(train, 6)
    assert [m.nonlinear for m in system.meshes] == [m == name for m in train.meshes]


def test_train_mesh_with_contact_law_runs_in_time_and_equals_the_linear_run_without_separation():
    """Consistency: a train mesh with the unilateral law runs by time integration with the law at every RK4 stage
    (and says that the changes are not event-located); at the design load no pair separates, and the mesh-order
    spectra (pair loads included) equal those of the linear time run to round-off."""
    from gearmj.lumped.run import run_lumped
    from gearmj.model.loader import load_train

    path = model_path("two_stage_drivetrain")
    linear = run_lumped(load_train(path), 6, "time")
    contact = run_lumped(load_train(path, ["mesh.stage1.contact=unilateral"]), 6, "time")
    block = contact.to_json()["contact"]
    assert set(block) == {"stage1"} and not block["stage1"]["contact_lost"]
    assert any("not event-located" in w for w in contact.warnings)
    for mesh, table in linear.mesh_harmonics().items():
        for name, amplitudes in table.items():
            assert np.allclose(contact.mesh_harmonics()[mesh][name], amplitudes, rtol=1e-9,
                               atol=1e-9 * np.abs(amplitudes).max()), name


@pytest.mark.slow
def test_train_with_a_common_period_runs_event_located_and_matches_the_linear_kernel_without_separation():
    """Consistency: the three-stage reduction (4, 2, 2, 1 mesh cycles in the common period) with the unilateral
    law on stage1 runs on the event-located contact system of the whole train (shooting over the common period,
    nonsmooth Floquet multipliers); at the design load nothing separates and the DTE spectra and the largest
    multiplier agree with the linear kernel's shooting to the interpolation of the friction-arm products on the
    common phase grid (measured 4e-4 on the DTE, 1e-5 on the multiplier); a speed sweep of the train reports the
    first mesh's orders."""
    from gearmj.lumped.run import run_lumped
    from gearmj.model.loader import load_train

    path = model_path("three_stage_reduction")
    linear = run_lumped(load_train(path), 6, "shooting")
    contact = run_lumped(load_train(path, ["mesh.stage1.contact=unilateral"]), 6, "shooting")
    block = contact.to_json()["contact"]["stage1"]
    assert block["event_located"] and not block["contact_lost"] and contact.extra["orbit"] == "stable"
    assert contact.max_floquet_multiplier == pytest.approx(linear.max_floquet_multiplier, rel=1e-4)
    for mesh, table in linear.mesh_harmonics().items():
        name = f"{mesh}_dte_m"
        assert np.allclose(contact.mesh_harmonics()[mesh][name][:3], table[name][:3], rtol=2e-3)
    from gearmj.lumped.contact_sweep import contact_sweep

    train = load_train(path, ["mesh.stage1.contact=unilateral"])
    swept = contact_sweep(train, "speed", [train.drive.speed, 1.05 * train.drive.speed], "up", dof=6)
    assert swept.dte == "stage1_dte_m" and swept.branches["up"].stability == ["stable", "stable"]
    assert np.allclose(swept.harmonics["stage1_dte_m"][0][:3], linear.mesh_harmonics()["stage1"]["stage1_dte_m"][:3],
                       rtol=2e-3)                               # the first mesh's orders, not the common period's


def _packed_loads(system, states, clock=1.3e-4):
    packed = pack_meshes(system)
    out = []
    for q, v in states:
        acc = np.zeros(system.size)
        apply_meshes(q, v, clock, 1.0, acc, packed.ints, packed.floats, packed.work)
        out.append(acc)
    return np.array(out)


def test_compiled_law_linear_bit_identical_and_unilateral_limits():
    """Consistency: the default and an explicit linear law give bit-identical packed loads; the unilateral law
    equals them with every pair pressed into contact (a large positive DTE) and is zero with the teeth apart."""
    rng = np.random.default_rng(3)
    default = compile_system(train_from_pair(light()), 6)
    explicit = compile_system(train_from_pair(light("mesh.contact=linear")), 6)
    unilateral = compile_system(train_from_pair(light("mesh.contact=unilateral")), 6)
    dte = default.meshes[0].dte_row(default.size)
    states = [(rng.normal(size=default.size) * 1e-6, rng.normal(size=default.size) * 1e-4) for _ in range(50)]
    base = _packed_loads(default, states)
    assert np.array_equal(base, _packed_loads(explicit, states))
    pressed = [(q + 5e-4 * dte / (dte @ dte), v) for q, v in states]
    apart = [(q - 5e-4 * dte / (dte @ dte), v) for q, v in states]
    linear_pressed = _packed_loads(default, pressed)
    assert np.allclose(_packed_loads(unilateral, pressed), linear_pressed, rtol=1e-12,
                       atol=1e-12 * np.abs(linear_pressed).max())
    assert not np.any(_packed_loads(unilateral, apart))


def test_compiled_contact_law_equals_the_python_reference_in_partial_contact():
    """Consistency: the compiled law of both engines (``apply_meshes``, MuJoCo's cfunc callback) equals the Python
    reference of the Python callback (``reference_loads``) for the unilateral and backlash laws at states around
    the static deflection, where some pairs are in contact and some are not, in the nominal and actual phase."""
    from gearmj.system.reference_loads import reference_loads
    from gearmj.system.reduction import static_state

    rng = np.random.default_rng(7)
    for law in ("unilateral", "backlash"):
        system = compile_system(train_from_pair(light(f"mesh.contact={law}", "mesh.backlash=1 um")), 6)
        mesh = system.meshes[0]
        dte = mesh.dte_row(system.size)
        start = static_state(system)
        scale = float(dte @ start.q) / (dte @ dte)
        packed = pack_meshes(system)
        touching = set()
        for _ in range(40):
            q = start.q + dte * scale * rng.uniform(-3.0, 2.0) + rng.normal(size=system.size) * 1e-8
            v = rng.normal(size=system.size) * 1e-3
            clock = rng.uniform(0, mesh.period)
            compiled = np.zeros(system.size)
            apply_meshes(q, v, clock, 1.0, compiled, packed.ints, packed.floats, packed.work)
            reference = reference_loads(system, q, v, clock)
            assert np.allclose(compiled, reference, rtol=1e-12, atol=1e-9 * max(np.abs(reference).max(), 1.0))
            touching.add(bool(np.any(reference)))
        assert touching == {True, False}


@pytest.fixture(scope="module")
def light_runs():
    """He II-B, 100 lb-in, 7800 rpm, zeta_m 0.01, 6 DOF: the linear and the unilateral lumped runs."""
    from gearmj.lumped.run import run_lumped

    return run_lumped(light(), 6, "shooting"), run_lumped(light("mesh.contact=unilateral"), 6, "shooting")


def test_light_load_example_separates_and_pair_loads_stay_non_negative(light_runs):
    """Independent: the linear LTV orbit has a negative pair load (the model's own separation criterion); with the
    unilateral law every pair load is >= 0, the contact block reports the separation and the impact, the orbit is
    stable, and the impact load exceeds the static pair load (a dynamic factor > 1)."""
    linear, contact = light_runs
    assert min(float(v.min()) for k, v in linear.outputs.items() if k.startswith("normal_")) < -10.0
    assert min(float(v.min()) for k, v in contact.outputs.items() if k.startswith("normal_")) >= 0.0
    block = contact.to_json()["contact"]
    assert block["law"] == "unilateral" and block["contact_lost"] and block["event_located"]
    assert sum(block["separations"]) >= 1 and sum(block["impacts"]) == sum(block["separations"])
    static = 100 * LBF_IN / (1.75 * 0.0254 * math.cos(math.radians(20)))  # T_p / r_bp, N
    assert max(block["impact_load_n"]) > 2 * static
    assert min(block["min_pair_load_n"]) == 0.0
    assert contact.extra["orbit"] == "stable" and contact.max_floquet_multiplier < 1.0
    assert any("contact lost" in w for w in contact.warnings)
    assert not any("contact loss is not modelled" in w for w in contact.warnings)


@pytest.mark.slow
def test_mean_pair_load_balances_the_torque_over_the_separating_orbit():
    """Independent: on a periodic orbit the pinion's speed returns, so over one mesh period the mean of
    r_bp sum_i N_i equals the pinion torque T_p (frictionless, J_p theta_p'' = T_p - r_bp sum_i N_i, He 2.11; 6 DOF):
    the pair loads recorded with the contact law -- zero while the teeth fly apart, the impact peak after -- carry
    exactly the static torque on average (to the quadrature of the recorded samples)."""
    from gearmj.geometry.spur import spur_geometry
    from gearmj.lumped.run import run_lumped

    model = light("mesh.contact=unilateral", "friction.model=coulomb", "friction.mu=0")
    result = run_lumped(model, 6, "shooting")
    assert result.extra["orbit"] == "stable"
    total = sum(v for k, v in result.outputs.items() if k.startswith("normal_"))
    assert result.to_json()["contact"]["contact_lost"] and float(total.min()) == 0.0
    r_bp = spur_geometry(model).pinion.base_radius
    assert float(total.mean()) * r_bp == pytest.approx(100 * LBF_IN, rel=1e-4)


@pytest.mark.slow
def test_mujoco_agrees_with_the_lumped_event_located_run_on_a_separating_run(light_runs):
    """Consistency (plumbing, not physics): MuJoCo with its contact changes event-located (gearmj.mj.events), started
    from the lumped contact orbit, against the lumped event-located orbit -- DTE, x_p and bearing-force mesh orders
    1..5 and the impact load agree to 1e-9 (measured 2.4e-12; the stateless callback alone: 1.5e-5)."""
    from gearmj.studies import RunOptions, run

    _, lumped = light_runs
    mujoco = run(light("mesh.contact=unilateral"), "mujoco", RunOptions(cycles=4))
    for name in ("dte_m", "xp_m", "fpbx_n"):
        ours, reference = np.array(mujoco.harmonics[name][:5]), np.array(lumped.harmonics[name][:5])
        assert np.abs(ours - reference).max() <= 1e-9 * np.abs(reference).max()
    block, reference = mujoco.to_json()["contact"], lumped.to_json()["contact"]
    assert block["event_located"] and block["contact_lost"]
    assert not any("no steady state" in w for w in mujoco.warnings)
    assert max(block["impact_load_n"]) == pytest.approx(max(reference["impact_load_n"]), rel=1e-9)
    assert min(float(v.min()) for k, v in mujoco.outputs.items() if k.startswith("normal_")) >= 0.0


@pytest.mark.slow
def test_cli_sweep_up_and_down_jumps_bracket_the_continuation_folds(capsys, tmp_path):
    """Independent: the up and down sweeps of the CLI (nonsmooth shooting, II-B SDOF, 200 lb-in, zeta_m 0.1,
    Coulomb friction) jump inside the speed intervals that contain the folds of ``--method hbm`` (a different
    method: AFT harmonic balance with 20 harmonics and pseudo-arclength continuation); the up jump lies above the
    down jump (hysteresis); the shooting orbits are stable at every value; the continued branch is stable below the
    lower fold and above the upper one and unstable between the folds (the middle branch, Floquet multiplier > 1
    from the shooting checks); both plots are written."""
    settings = ["--set", "mesh.contact=unilateral", "--set", "damping.mesh_ratio=0.1", "--set",
                "operating.torque=200 lbf*in", "--set", "friction.model=coulomb", "--set", "solver.steps_per_cycle=256"]
    common = ["sweep", str(model_path("nasa_spur_tip_relief")), "--speed", "7000:9000:21 rpm", "--dof", "1",
              *settings]
    payload = cli_json(capsys, *common, "--direction", "both", "--plot", str(tmp_path / "contact_sweep_speed.png"))
    assert set(payload["branches"]) == {"up", "down"}
    for branch in payload["branches"].values():
        assert set(branch["stability"]) == {"stable"} and len(branch["harmonics"]["dte_m"]) == 21
    rpm = 30 / math.pi
    (up_low, up_high), = (np.array(pair) * rpm for pair in payload["jumps"]["up"])
    (down_high, down_low), = (np.array(pair) * rpm for pair in payload["jumps"]["down"])
    assert up_low > down_high
    continued = cli_json(capsys, *common, "--method", "hbm", "--plot", str(tmp_path / "contact_continuation_speed.png"))
    low, high = sorted(np.array(continued["folds"]) * rpm)
    assert down_low <= low <= down_high and up_low <= high <= up_high
    branch = continued["continuation"]
    speed, stable = np.array(branch["speed"]) * rpm, np.array(branch["stability"]) == "stable"
    multiplier = np.array(branch["max_floquet_multiplier"], dtype=float)
    upper_fold = int(np.argmax(speed >= high - 1.0))                       # reached first along the lower branch
    lower_fold = upper_fold + int(np.argmax(speed[upper_fold:] <= low + 1.0))
    middle = slice(upper_fold + 3, lower_fold - 2)
    assert lower_fold - upper_fold >= 8 and np.all((speed[middle] > low) & (speed[middle] < high))
    assert stable[:upper_fold - 2].all() and stable[lower_fold + 3:].all()
    assert not stable[middle].any() and np.all(multiplier[middle] > 1.0)
    assert (tmp_path / "contact_sweep_speed.png").exists() and (tmp_path / "contact_continuation_speed.png").exists()


def test_backlash_law_runs_with_back_side_impacts_and_info_reports_the_gap(capsys):
    """II-B SDOF at 8500 rpm with a 2 um gap (the geometric 0.255 mm is never reached at 200 lb-in): back-side
    impacts on the coast flanks appear in the run JSON and the coast pair loads are outputs; ``gearmj info``
    reports the gap from the tooth thicknesses (j_t = pi/P_d - 2 s for 0.191 in teeth at the standard centre
    distance: 0.01070 in circular, times cos 20 deg along the line of action)."""
    path = str(model_path("nasa_spur_tip_relief"))
    info = cli_json(capsys, "info", path)
    circular = (math.pi / 8 - 2 * 0.191) * 0.0254
    assert info["backlash"]["circular_m"] == pytest.approx(circular, rel=1e-6)
    assert info["backlash"]["line_of_action_m"] == pytest.approx(circular * math.cos(math.radians(20)), rel=1e-6)
    payload = cli_json(capsys, "run", path, "--dof", "1", "--set", "mesh.contact=backlash", "--set",
                       "mesh.backlash=2 um", "--set", "operating.speed=8500 rpm", "--set", "damping.mesh_ratio=0.1",
                       "--set", "operating.torque=200 lbf*in")
    block = payload["contact"]
    assert block["law"] == "backlash" and block["backlash_m"] == pytest.approx(2e-6)
    assert block["back_side_impacts"] >= 1 and any(name.startswith("coast") for name in block["pairs"])


def test_info_reports_a_given_backlash_and_says_it_is_given(capsys):
    """``mesh.backlash`` given: ``gearmj info`` reports that gap (along the line of action, and circular = b / cos 20
    deg at the standard centre distance), says it is given, and keeps the geometric value beside it."""
    path = str(model_path("nasa_spur_tip_relief"))
    info = cli_json(capsys, "info", path, "--set", "mesh.contact=backlash", "--set", "mesh.backlash=0.05 mm")
    backlash = info["backlash"]
    circular = (math.pi / 8 - 2 * 0.191) * 0.0254
    assert backlash["source"] == "given" and backlash["line_of_action_m"] == pytest.approx(5e-5, rel=1e-12)
    assert backlash["circular_m"] == pytest.approx(5e-5 / math.cos(math.radians(20)), rel=1e-6)
    assert backlash["geometric_circular_m"] == pytest.approx(circular, rel=1e-6)
    assert main(["info", path, "--set", "mesh.backlash=0.05 mm"]) == 0
    line = next(line for line in capsys.readouterr().out.splitlines() if "backlash" in line)
    assert "0.0500 mm along the line of action (given: mesh.backlash" in line and "0.2554 mm" in line
    assert main(["info", path]) == 0
    assert "(from the tooth thicknesses)" in capsys.readouterr().out
    assert cli_json(capsys, "info", path)["backlash"]["source"] == "tooth thicknesses"


@pytest.mark.slow
def test_backlash_run_that_grows_without_bound_says_so(capsys):
    """The model's limit, reported: II-B at 100 lb-in, 7800 rpm, zeta_m 0.01 with a 5 um gap (far below the
    vibration amplitude) strikes both flanks, and the tooth pairs' stiffness steps at the ends of their paths pump
    energy faster than the damping removes it -- the lumped run finds no periodic orbit and says that the response
    grows without bound (MuJoCo diverges on the same model and says so)."""
    from gearmj.lumped.run import run_lumped

    result = run_lumped(light("mesh.contact=backlash", "mesh.backlash=5 um"), 1, "shooting")
    assert result.extra["orbit"] == "aperiodic"
    assert any("grows without bound" in w for w in result.warnings)

