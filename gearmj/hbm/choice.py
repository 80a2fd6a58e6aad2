"""Shooting or harmonic balance: the cheaper method for a sweep at the requested tolerance (``--method auto``).

Both methods give the same periodic steady state of the same interpolated system; the choice predicts what
each costs per value in the library sweep (:func:`gearmj.lumped.sweep.sweep`, every check included):

* **shooting** multiplies the RK4 step maps of one mesh period (``gearmj.lumped.stepmap``: S steps of
  (2n + 1)^2 maps, products of order S (2n + 1)^3) and evaluates the outputs and pair loads at every step. A
  sweep whose systems differ only in speed (:func:`gearmj.lumped.sweep.speed_invariant`) shares the step maps'
  terms, the natural frequencies and the system; any other sweep rebuilds them at every value (the terms,
  order S (2n + 1)^3, and P frozen-time eigenvalue problems, P n^3). The cost does not depend on how many
  Fourier terms the response has, so shooting wins at low speed and at the default steps per cycle.
* **HBM** (``gearmj.hbm.adaptive``) costs a real LU of size 2r(N + 1) (r mesh rows, N terms for the
  tolerance) plus the assembly, of order N^2 n r, and the pair-load check; N is predicted by the a priori
  truncation estimate (``gearmj.hbm.truncation``) at a few values of the sweep. HBM solves the orbit whether or
  not it is stable, so every value also gets a Floquet check (:func:`gearmj.hbm.stability.orbit_stability`): a
  monodromy matrix with omega_max h <= 1 (S' = max(2, ceil(omega_max T / P)) P steps) and two highest-frequency
  computations (2 P n^3). Above a few thousand rpm that check costs more than the balance.

Each prediction is a sum of features times seconds per unit (:data:`SHOOTING_COST`, :data:`HBM_COST`), fitted by
``python tests/benchmarks/bench_hbm.py --choice --fit`` to the library sweeps of eleven contrasting cases on this
project's 2-core machine (docs/benchmarks-hbm.md: predicted against measured, both methods); only the ratio of the
two predictions decides, so a faster or slower machine moves both alike.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from gearmj.blas import single_blas_thread
from gearmj.hbm.adaptive import AdaptiveBalance, BalanceOptions

#: seconds per unit of each feature of :func:`shooting_features` / :func:`hbm_features` (fitted, module docstring)
SHOOTING_COST = {"value": 1.8e-3, "step": 4.3e-8, "product": 1.9e-9, "rebuild": 0.0, "frozen": 0.0, "terms": 2.6e-8,
                 "setup": 3.1e-2}
HBM_COST = {"value": 0.0, "position": 0.0, "entry": 3.8e-7, "flop": 5.7e-11, "check": 0.0, "frozen": 2.9e-8,
            "product": 5.4e-10, "terms": 2.7e-8, "rebuild": 0.0, "setup": 9.9e-2}
#: values of a sweep at which the number of terms is predicted
SAMPLES = 5


@dataclass(frozen=True)
class MethodChoice:
    """The method chosen for a sweep, why, and the predicted cost of each (seconds per value)."""

    method: str                 # "hbm" or "shooting"
    reason: str
    hbm_seconds: float          # inf where HBM is predicted not to reach the tolerance within max_terms
    shooting_seconds: float
    terms: tuple[int, ...]      # predicted HBM terms at the sampled values
    features: dict = field(default_factory=dict, repr=False)  # method -> mean features per value (None: no HBM)


def shooting_features(system, steps: int, shared: bool, count: int) -> dict[str, float]:
    """Per value of a shooting sweep of ``count`` values of ``system`` with ``steps`` RK4 steps per period
    (``shared``: the values differ only in speed): a value's fixed work, steps, step-map products S (2n + 1)^3 and,
    when nothing is shared, the rebuild, the P frozen-time eigenvalue problems and the maps' terms; the sweep's
    setup over its values."""
    n, m = system.size, 2 * system.size + 1
    return {"value": 1.0, "step": float(steps), "product": float(steps * m**3),
            "rebuild": 0.0 if shared else 1.0, "frozen": 0.0 if shared else float(system.samples * n**3),
            "terms": 0.0 if shared else float(steps * m**3), "setup": 1.0 / count}


def check_steps(system, highest_hz: float) -> int:
    """RK4 steps per period of the Floquet check of an HBM orbit (omega_max h <= 1, a multiple of P, at least 2P)."""
    return max(2, math.ceil(2.0 * math.pi * highest_hz * system.period / system.samples)) * system.samples


def hbm_features(system, terms: int, rank: int, highest_hz: float, shared: bool, count: int) -> dict[str, float]:
    """Per value of an HBM sweep of ``count`` values with N = ``terms`` (r = ``rank`` mesh rows): the balance (a
    value's fixed work, the pair-load check at P positions, the assembly (N + 1)^2 (n + 4) / 5 and the flops of the
    real LUs of 2 r (N + 1) unknowns: fine, coarse and the 2T signs), the Floquet check (its fixed work, 2 P n^3,
    the products of S' steps, their terms when the values share nothing or S' changes with the speed) and, when
    nothing is shared, the rebuild; the sweep's setup over its values."""
    n, m = system.size, 2 * system.size + 1
    flops = 2.0 / 3.0 * (2 * rank * (terms + 1)) ** 3 * (1.0 + 1.0 / 8.0 + 1.0 / 8.0)
    steps = check_steps(system, highest_hz)
    fresh = not shared or steps > 2 * system.samples
    return {"value": 1.0, "position": float(system.mesh.positions if system.mesh is not None else 0),
            "entry": (terms + 1) ** 2 * (n + 4) / 5.0, "flop": flops, "check": 1.0,
            "frozen": 2.0 * system.samples * n**3, "product": float(steps * m**3),
            "terms": float(steps * m**3) if fresh else 0.0, "rebuild": 0.0 if shared else 1.0, "setup": 1.0 / count}


def predicted(features: dict[str, float], cost: dict[str, float]) -> float:
    """Seconds: the features times their costs."""
    return sum(cost[name] * value for name, value in features.items())


@single_blas_thread
def choose_method(systems: Sequence, orders: int, steps: Sequence[int], shared: bool = True, count: int | None = None,
                  options: BalanceOptions = BalanceOptions()) -> MethodChoice:
    """The cheaper of shooting and HBM over ``systems`` (samples of a sweep of ``count`` values, default their
    number), reporting ``orders`` orders.

    ``steps`` are the RK4 steps per cycle shooting would use for each system; HBM's terms are predicted
    for ``options.tolerance``; ``shared``: the sweep's values differ only in speed. The costs are averages per value.
    """
    from gearmj.lumped.modal import highest_natural_frequency

    count = len(systems) if count is None else count
    terms, features = [], {"hbm": [], "shooting": []}
    highest = highest_natural_frequency(systems[0]) if shared else None
    for system, steps_per_cycle in zip(systems, steps):
        adaptive = AdaptiveBalance(system, orders, options)
        rung = int(adaptive.predicted_rungs(2.0 * np.pi / system.period)[0])
        terms.append(adaptive.rungs[rung])
        highest_hz = highest if shared else highest_natural_frequency(system)
        features["hbm"].append(None if rung < 0 else hbm_features(system, terms[-1], adaptive.coupling.rank,
                                                                  highest_hz, shared, count))
        features["shooting"].append(shooting_features(system, steps_per_cycle, shared, count))
    mean = {method: None if None in rows else {name: float(np.mean([row[name] for row in rows])) for name in rows[0]}
            for method, rows in features.items()}
    hbm_cost = np.inf if mean["hbm"] is None else predicted(mean["hbm"], HBM_COST)
    shooting_cost = predicted(mean["shooting"], SHOOTING_COST)
    method = "hbm" if hbm_cost < shooting_cost else "shooting"
    span = f"{min(terms)}" if min(terms) == max(terms) else f"{min(terms)}-{max(terms)}"
    hbm_text = (f"harmonic balance with N = {span} terms for tolerance {options.tolerance:.0e} predicted "
                f"{1e3 * hbm_cost:.2g} ms per value" if np.isfinite(hbm_cost) else
                f"harmonic balance would need more than {options.max_terms} terms for tolerance "
                f"{options.tolerance:.0e} somewhere in the sweep")
    shooting_text = (f"shooting with {min(steps)}-{max(steps)} RK4 steps per mesh cycle {1e3 * shooting_cost:.2g} "
                     "ms per value" if min(steps) != max(steps) else
                     f"shooting with {steps[0]} RK4 steps per mesh cycle {1e3 * shooting_cost:.2g} ms per value")
    return MethodChoice(method, f"{method}: {hbm_text}; {shooting_text}", hbm_cost, shooting_cost, tuple(terms), mean)


def sample_values(values: Sequence[float], count: int = SAMPLES) -> np.ndarray:
    """Up to ``count`` values spread over a sweep (its ends included)."""
    values = np.asarray(values, dtype=float)
    return values[np.unique(np.linspace(0, len(values) - 1, min(count, len(values))).round().astype(int))]


def choose_sweep_method(model, axis: str, values: Sequence[float], harmonics: int | None = None,
                        dof: int | None = None, options: BalanceOptions = BalanceOptions()) -> MethodChoice:
    """``gearmj sweep --method auto``: shooting or HBM for this pair's (or one-mesh train's) sweep, by predicted
    cost; a train of several meshes runs shooting (the cost models cover one mesh period).

    Shooting's cost uses the model's ``solver.steps_per_cycle`` / ``solver.timestep`` (what the sweep runs);
    HBM's the terms predicted for ``options.tolerance`` at a few of the swept values.
    """
    from gearmj.lumped.assembly import as_train
    from gearmj.lumped.integrate import step_size
    from gearmj.lumped.sweep import speed_invariant, system_builder

    from gearmj.system.errors import has_errors

    train = as_train(model)
    errored = [name for name, mesh in train.meshes.items() if has_errors(mesh)]
    if errored:
        return MethodChoice("shooting", f"shooting: the manufacturing errors of mesh {errored[0]!r} repeat over their "
                            "hunting period, too long for a harmonic balance", np.nan, np.nan, ())
    if len(train.meshes) > 1:
        return MethodChoice("shooting", f"shooting: a train of {len(train.meshes)} meshes (the cost prediction "
                            "covers a single mesh)", np.nan, np.nan, ())
    build: Callable[[float], object] = system_builder(model, axis, dof)
    systems = [build(value) for value in sample_values(values)]
    steps = [step_size(s, train.solver.steps_per_cycle, train.solver.timestep)[0] for s in systems]
    orders = train.solver.harmonics if harmonics is None else harmonics
    return choose_method(systems, orders, steps, speed_invariant(train, axis), len(values), options)
