"""Time runs of a contact system with event-located RK4, and the contact statistics of a run.

:func:`integrate` records every ``stride`` steps; :func:`period_map` gives the state after one or more periods
and, with ``variational``, the monodromy matrix with the saltation matrices of the crossings (used by the
shooting). Steps per period are rounded up to a multiple of the table samples, so that every table node (where
the piecewise-linear coefficients have kinks) is a step boundary, as in :func:`gearmj.lumped.integrate.step_size`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from gearmj.errors import ModelError
from gearmj.nonlinear.kernel import CONTACT, SEPARATION, contact_modes, event_rk4
from gearmj.nonlinear.system import ContactSystem

#: most events kept in a run's log
MAX_EVENTS = 200_000


def steps_per_period(system: ContactSystem, requested: int) -> int:
    """``requested`` rounded up to a multiple of the table samples (at least 4)."""
    if requested < 4:
        raise ModelError(f"solver.steps_per_cycle = {requested} is too small; use at least 4.")
    return system.samples * math.ceil(requested / system.samples)


def contact_set(system: ContactSystem, state: np.ndarray, time: float = 0.0) -> np.ndarray:
    """(pairs,) int64 contact set at (time, state) by the contact rule (bilateral pairs always in contact)."""
    arrays = system.arrays
    z = np.ascontiguousarray(state, dtype=float).reshape(-1, 1)
    return contact_modes(float(time), system.period, z, arrays.unilateral, arrays.pair_stiffness, arrays.pair_damping,
                         arrays.pair_offset, arrays.pair_offset_slope, arrays.gap_rows)


@dataclass(frozen=True)
class ContactEvents:
    """Log of the contact changes: time (s), pair index, kind (+1 contact, -1 separation), the pair's linear load
    L at the crossing (N; the load jump of an impact) and its penetration rate g' (m/s)."""

    time: np.ndarray
    pair: np.ndarray
    kind: np.ndarray
    load: np.ndarray
    gap_rate: np.ndarray

    def count(self, pair: int, kind: int) -> int:
        return int(np.count_nonzero((self.pair == pair) & (self.kind == kind)))


@dataclass(frozen=True)
class ContactRun:
    """A recorded run: ``time`` (N,), ``q``, ``q_rate`` (N, n), contact sets ``modes`` (N, pairs), the event log,
    contact and path-of-contact time per pair (s), grazing crossings (S not applied), and the end state."""

    time: np.ndarray
    q: np.ndarray
    q_rate: np.ndarray
    modes: np.ndarray
    events: ContactEvents
    contact_time: np.ndarray
    path_time: np.ndarray
    grazing: int
    final_state: np.ndarray
    final_modes: np.ndarray


def _propagate(system, z0, modes, steps, h, t0, stride, locate):
    arrays = system.arrays.as_tuple()
    forced = np.zeros(z0.shape[1])
    forced[0] = 1.0
    capacity = min(MAX_EVENTS, 4 * system.pairs * steps + 16)        # a pair crosses a few times per step at most
    return event_rk4(arrays, system.period, t0, h, steps, np.ascontiguousarray(z0, dtype=float), forced,
                     np.ascontiguousarray(modes, dtype=np.int64), stride, 1 if locate else 0, capacity)


def _run(system: ContactSystem, out: tuple, t0: float, h: float, stride: int) -> ContactRun:
    """The :class:`ContactRun` of column 0 of a kernel output."""
    n = system.size
    states, recorded_modes, final_modes, e_time, e_pair, e_kind, e_load, e_rate, contact, path, grazing = out
    time = t0 + h * stride * np.arange(states.shape[0])
    return ContactRun(time, states[:, :n, 0], states[:, n:, 0], recorded_modes,
                      ContactEvents(e_time, e_pair, e_kind, e_load, e_rate), contact, path, int(grazing),
                      states[-1, :, 0].copy(), final_modes)


def integrate(system: ContactSystem, state: np.ndarray, periods: int, steps: int, t0: float = 0.0,
              stride: int = 1, locate: bool = True, modes: np.ndarray | None = None) -> ContactRun:
    """Run ``periods`` periods of ``steps`` RK4 steps from ``state`` = (q, q') at ``t0``, recorded every
    ``stride`` steps. ``locate`` = False smears the contact changes (the stateless law at every stage)."""
    if periods < 1:
        raise ModelError(f"solver.cycles = {periods} must be at least 1.")
    z0 = np.asarray(state, dtype=float).reshape(-1, 1)
    modes = contact_set(system, z0[:, 0], t0) if modes is None else modes
    h = system.period / steps
    return _run(system, _propagate(system, z0, modes, periods * steps, h, t0, stride, locate), t0, h, stride)


@dataclass(frozen=True)
class PeriodMap:
    """The period map at a start state: z(kT), the monodromy Phi(kT) (None without variations), the number of
    contact changes, and (when recorded) the run of the orbit itself, every step, with the variations along it
    (N, 2n, 2n: dz(t)/dz(0), saltation included; None without variations)."""

    state: np.ndarray
    monodromy: np.ndarray | None
    crossings: int
    run: ContactRun | None
    variations: np.ndarray | None = None

    def shifted(self, system: ContactSystem, step: np.ndarray) -> tuple[np.ndarray, ContactRun]:
        """The map and the recorded run from the start state plus ``step``, to first order (the variations; the
        contact sets, events and contact times of the recorded run): a Newton-corrected orbit without a second
        integration."""
        n = system.size
        shift = self.variations @ step
        run = replace(self.run, q=self.run.q + shift[:, :n], q_rate=self.run.q_rate + shift[:, n:],
                      final_state=self.run.final_state + shift[-1])
        return self.state + self.monodromy @ step, run


def period_map(system: ContactSystem, state: np.ndarray, steps: int, periods: int = 1, variational: bool = True,
               locate: bool = True, record: bool = False) -> PeriodMap:
    """The period map from z(0) = ``state`` over ``periods`` periods of ``steps`` steps (:class:`PeriodMap`)."""
    size = 2 * system.size
    z0 = np.zeros((size, size + 1 if variational else 1))
    z0[:, 0] = state
    if variational:
        z0[:, 1:] = np.eye(size)
    modes = contact_set(system, z0[:, 0], 0.0)
    total, h = periods * steps, system.period / steps
    stride = 1 if record else total
    out = _propagate(system, z0, modes, total, h, 0.0, stride, locate)
    end = out[0][-1]
    return PeriodMap(end[:, 0].copy(), end[:, 1:].copy() if variational else None, len(out[3]),
                     _run(system, out, 0.0, h, stride) if record else None,
                     out[0][:, :, 1:] if record and variational else None)


def pair_loads(system: ContactSystem, run: ContactRun) -> np.ndarray:
    """(pairs, N) normal loads N_i along the record: the interpolated linear load where in contact, else 0, N."""
    arrays = system.arrays
    phase = np.mod(run.time / system.period, 1.0) * system.samples
    j0 = np.floor(phase).astype(int) % system.samples
    j1 = (j0 + 1) % system.samples
    u = phase - np.floor(phase)
    gq = run.q @ arrays.gap_rows.T                      # (N, pairs)
    gv = run.q_rate @ arrays.gap_rows.T
    k, c, e, s = arrays.pair_stiffness, arrays.pair_damping, arrays.pair_offset, arrays.pair_offset_slope
    loads = []
    for j in (j0, j1):
        loads.append(k[:, j] * (gq.T - e[:, j]) + c[:, j] * (gv.T - s[:, j] / system.period))
    linear = (1 - u) * loads[0] + u * loads[1]
    return np.where(run.modes.T != 0, linear, 0.0)


def in_path(system: ContactSystem, time: np.ndarray) -> np.ndarray:
    """(pairs, N) True where a pair is on its path of contact (interpolated k or c nonzero)."""
    phase = np.mod(np.asarray(time) / system.period, 1.0) * system.samples
    j0 = np.floor(phase).astype(int) % system.samples
    j1 = (j0 + 1) % system.samples
    u = phase - np.floor(phase)
    table = system.pair_stiffness + system.pair_damping
    return ((1 - u) * table[:, j0] + u * table[:, j1]) > 0


@dataclass(frozen=True)
class ContactStatistics:
    """Per pair: fraction of its path-of-contact time in contact, separations, contacts after a separation
    (impacts; on a coast pair these are back-side impacts), largest impact load (peak load of a contact episode
    that began with an impact, N) and smallest load on the path of contact (N)."""

    pair_names: tuple[str, ...]
    time_in_contact: np.ndarray
    separations: np.ndarray
    impacts: np.ndarray
    back_side_impacts: int
    impact_load: np.ndarray
    min_pair_load: np.ndarray

    def to_json(self) -> dict:
        """The per-pair statistics of the run JSON ``contact`` block (gearmj.system.contact.contact_block)."""
        return {"pairs": list(self.pair_names), "time_in_contact": self.time_in_contact.tolist(),
                "separations": self.separations.tolist(), "impacts": self.impacts.tolist(),
                "back_side_impacts": self.back_side_impacts, "impact_load_n": self.impact_load.tolist(),
                "min_pair_load_n": self.min_pair_load.tolist()}


def contact_statistics(system: ContactSystem, run: ContactRun) -> ContactStatistics:
    """The contact statistics of ``run`` (see :class:`ContactStatistics`)."""
    loads = pair_loads(system, run)
    path = in_path(system, run.time)
    events = run.events
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where(run.path_time > 0, run.contact_time / run.path_time, 0.0)
    separations = np.array([events.count(p, SEPARATION) for p in range(system.pairs)])
    impacts = np.array([events.count(p, CONTACT) for p in range(system.pairs)])
    impact_load = np.zeros(system.pairs)
    for index in np.flatnonzero(events.kind == CONTACT):
        p, start = events.pair[index], events.time[index]
        later = (events.pair == p) & (events.kind == SEPARATION) & (events.time > start)
        stop = events.time[later].min() if later.any() else run.time[-1]
        window = (run.time >= start) & (run.time <= stop)
        if window.any():
            impact_load[p] = max(impact_load[p], float(loads[p, window].max()))
    minimum = np.array([float(loads[p, path[p]].min()) if path[p].any() else 0.0 for p in range(system.pairs)])
    back = int(impacts[system.coast].sum())
    return ContactStatistics(system.pair_names, fraction, separations, impacts, back, impact_load, minimum)
