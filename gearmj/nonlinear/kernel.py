"""Event-located fixed-step RK4 for a :class:`~gearmj.nonlinear.system.ContactSystem` (compiled with numba).

The state is z = (q, q'); between contact changes the field is linear in z (the pairs in contact are a fixed
set, the *mode*), z' = A_mode(t) z + b_mode(t). Each step of h (aligned with the table nodes, like the linear
engine) is first taken in the current mode; if at its end a pair's contact rule (g > 0 and L > 0) disagrees
with the mode, the crossing is located inside the step by root finding on the pair's contact function

    h_i(t, z) = min(s_i g_i, L_i)        (> 0 exactly when the pair is in contact; s_i a stiffness scale)

along the RK4 substep z(tau) = RK4(z, t, tau) (Illinois regula falsi to 1e-12 T), the state is advanced to just
past the crossing, the pair's mode flipped and the rest of the step taken in the new mode (several crossings in
one step are taken in time order). Nothing is smeared over a step: the global error stays fourth order.

Columns of z with ``forced`` = 0 are variations (the monodromy matrix): they are propagated with the same mode
fields and, at each crossing, multiplied by the saltation matrix

    S = I + (f+ - f-) grad(h)^T / (grad(h) . f- + dh/dt)

(f-, f+ the fields before and after, at the crossing). A separation (L_i -> 0) leaves the field continuous,
S = I; an impact (g_i -> 0 with g_i' > 0) switches on the damper force c_i g_i' and S != I.

``locate`` = 0 instead evaluates the contact rule statelessly at every RK4 stage (the nonsmooth right-hand
side as a fixed-step engine with a force callback sees it): the contact changes are then smeared over a step.
A pair out of the path of contact at a step start (k = c = 0 there) takes its mode from g > 0 without an event.
"""

from __future__ import annotations

import math

import numpy as np

from gearmj.jit import njit
from gearmj.nonlinear.tables import periodic_cell

#: event kinds in the log
CONTACT, SEPARATION = 1, -1
#: root-finding tolerance on the crossing time, in periods
EVENT_TOLERANCE = 1e-12


@njit(cache=True, inline="always")
def _rate(t, period, z, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, out):
    """out = A_mode(t) z + b_mode(t) forced (columnwise) for the contact set ``active``; each coefficient is
    interpolated once and applied to all columns."""
    n = K.shape[1]
    m = z.shape[1]
    j0, j1, u = periodic_cell(t / period, K.shape[0])
    v = 1.0 - u
    for a in range(n):
        force = v * F[j0, a] + u * F[j1, a]
        for h in range(HC.shape[0]):
            angle = 2.0 * math.pi * (h + 1) * t / period
            force += HC[h, a] * math.cos(angle) + HS[h, a] * math.sin(angle)
        for col in range(m):
            out[a, col] = z[n + a, col]
            out[n + a, col] = force * forced[col]
        for b in range(n):
            stiff = v * K[j0, a, b] + u * K[j1, a, b]
            damp = v * C[j0, a, b] + u * C[j1, a, b]
            if stiff != 0.0 or damp != 0.0:
                for col in range(m):
                    out[n + a, col] -= stiff * z[b, col] + damp * z[n + b, col]
    for p in range(PK.shape[0]):
        if active[p] == 0:
            continue
        k0, k1, c0, c1 = PK[p, j0], PK[p, j1], PC[p, j0], PC[p, j1]
        if k0 == 0.0 and k1 == 0.0 and c0 == 0.0 and c1 == 0.0:
            continue
        e0, e1, s0, s1 = PE[p, j0], PE[p, j1], PS[p, j0] / period, PS[p, j1] / period
        for col in range(m):
            f = forced[col]
            gq = 0.0
            gv = 0.0
            for b in range(n):
                gq += A[p, b] * z[b, col]
                gv += A[p, b] * z[n + b, col]
            load0 = v * (k0 * (gq - f * e0) + c0 * (gv - f * s0))
            load1 = u * (k1 * (gq - f * e1) + c1 * (gv - f * s1))
            for a in range(n):
                out[n + a, col] += load0 * W[p, j0, a] + load1 * W[p, j1, a]


@njit(cache=True, inline="always")
def pair_values(t, period, z, p, PK, PC, PE, PS, A):
    """(g, L, in path, L at node j0, L at node j1, j0, j1, u) of pair ``p`` at the state column 0 of ``z``."""
    n = A.shape[1]
    j0, j1, u = periodic_cell(t / period, PK.shape[1])
    v = 1.0 - u
    gq = 0.0
    gv = 0.0
    for b in range(n):
        gq += A[p, b] * z[b, 0]
        gv += A[p, b] * z[n + b, 0]
    load0 = PK[p, j0] * (gq - PE[p, j0]) + PC[p, j0] * (gv - PS[p, j0] / period)
    load1 = PK[p, j1] * (gq - PE[p, j1]) + PC[p, j1] * (gv - PS[p, j1] / period)
    gap = gq - (v * PE[p, j0] + u * PE[p, j1])
    stiff = v * PK[p, j0] + u * PK[p, j1]
    damp = v * PC[p, j0] + u * PC[p, j1]
    return gap, v * load0 + u * load1, stiff > 0.0 or damp > 0.0, load0, load1, j0, j1, u


@njit(cache=True)
def contact_modes(t, period, z, UNI, PK, PC, PE, PS, A):
    """(pairs,) int64 contact set at (t, state column 0 of ``z``) by the contact rule: bilateral pairs 1, a pair off
    its path of contact takes g > 0."""
    active = np.ones(PK.shape[0], dtype=np.int64)
    for p in range(PK.shape[0]):
        if UNI[p] != 0:
            gap, load, path, _, _, _, _, _ = pair_values(t, period, z, p, PK, PC, PE, PS, A)
            active[p] = 1 if (gap > 0.0 and (load > 0.0 or not path)) else 0
    return active


@njit(cache=True)
def _refresh(t, period, z, active, UNI, PK, PC, PE, PS, A):
    """Stateless contact rule at the state column 0: the mode every unilateral pair should have."""
    for p in range(PK.shape[0]):
        if UNI[p] != 0:
            gap, load, _, _, _, _, _, _ = pair_values(t, period, z, p, PK, PC, PE, PS, A)
            active[p] = 1 if (gap > 0.0 and load > 0.0) else 0


@njit(cache=True, inline="always")
def _axpy(z, scale, k, out):
    """out = z + scale k (elementwise, no allocation)."""
    for a in range(z.shape[0]):
        for col in range(z.shape[1]):
            out[a, col] = z[a, col] + scale * k[a, col]


@njit(cache=True)
def _rk4(t, tau, period, z, forced, active, locate, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, k1, k2, k3, k4,
         trial, out):
    """One classical RK4 step of ``tau`` from (t, z) into ``out`` (k1..k4, trial: scratch like z)."""
    if locate == 0:
        _refresh(t, period, z, active, UNI, PK, PC, PE, PS, A)
    _rate(t, period, z, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, k1)
    _axpy(z, 0.5 * tau, k1, trial)
    if locate == 0:
        _refresh(t + 0.5 * tau, period, trial, active, UNI, PK, PC, PE, PS, A)
    _rate(t + 0.5 * tau, period, trial, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, k2)
    _axpy(z, 0.5 * tau, k2, trial)
    if locate == 0:
        _refresh(t + 0.5 * tau, period, trial, active, UNI, PK, PC, PE, PS, A)
    _rate(t + 0.5 * tau, period, trial, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, k3)
    _axpy(z, tau, k3, trial)
    if locate == 0:
        _refresh(t + tau, period, trial, active, UNI, PK, PC, PE, PS, A)
    _rate(t + tau, period, trial, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, k4)
    sixth = tau / 6.0
    for a in range(z.shape[0]):
        for col in range(z.shape[1]):
            out[a, col] = z[a, col] + sixth * (k1[a, col] + 2.0 * k2[a, col] + 2.0 * k3[a, col] + k4[a, col])


@njit(cache=True, inline="always")
def _contact_function(t, period, z, p, PK, PC, PE, PS, A, SCALE):
    """(h_p = min(s_p g_p, L_p), in contact, in path) at the state column 0 of ``z``."""
    gap, load, path, _, _, _, _, _ = pair_values(t, period, z, p, PK, PC, PE, PS, A)
    return min(SCALE[p] * gap, load), gap > 0.0 and load > 0.0, path


@njit(cache=True)
def _locate(p, t, tau_end, period, z, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, SCALE, k1, k2, k3,
            k4, trial, probe):
    """Crossing time of pair ``p`` in (0, tau_end]: the smallest bracket end on the new side (Illinois)."""
    want = active[p] == 0
    low, high = 0.0, tau_end
    h_low, _, _ = _contact_function(t, period, z, p, PK, PC, PE, PS, A, SCALE)
    _rk4(t, high, period, z, forced, active, 1, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, k1, k2, k3, k4, trial,
         probe)
    h_high, _, _ = _contact_function(t + high, period, probe, p, PK, PC, PE, PS, A, SCALE)
    side = 0
    for _ in range(200):
        if high - low <= EVENT_TOLERANCE * period:
            break
        if h_high != h_low:
            guess = high - h_high * (high - low) / (h_high - h_low)
        else:
            guess = 0.5 * (low + high)
        if not (low < guess < high):
            guess = 0.5 * (low + high)
        _rk4(t, guess, period, z, forced, active, 1, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, k1, k2, k3, k4,
             trial, probe)
        h_guess, contact, _ = _contact_function(t + guess, period, probe, p, PK, PC, PE, PS, A, SCALE)
        if contact == want:
            high, h_high = guess, h_guess
            if side == 1:
                h_low *= 0.5
            side = 1
        else:
            low, h_low = guess, h_guess
            if side == -1:
                h_high *= 0.5
            side = -1
    return high


@njit(cache=True)
def _flip(p, t, period, z, forced, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, SCALE, field_before, field_after):
    """Flip the mode of pair ``p`` at (t, z) and apply the saltation matrix to the variational columns.

    Returns (L_p, g_p' and whether the crossing was grazing: dh/dt ~ 0, S not applied)."""
    n = A.shape[1]
    state = z[:, 0:1]
    one = forced[0:1]
    _rate(t, period, state, one, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, field_before)
    active[p] = 1 - active[p]
    _rate(t, period, state, one, active, K, C, F, HC, HS, PK, PC, PE, PS, A, W, field_after)
    gap, load, _, load0, load1, j0, j1, u = pair_values(t, period, z, p, PK, PC, PE, PS, A)
    nodes = PK.shape[1] / period
    grad = np.zeros(2 * n)
    if SCALE[p] * gap <= load:        # h = s g: the impact branch
        for b in range(n):
            grad[b] = SCALE[p] * A[p, b]
        time_rate = -SCALE[p] * (PE[p, j1] - PE[p, j0]) * nodes
    else:                              # h = L: the separation branch
        stiff = (1.0 - u) * PK[p, j0] + u * PK[p, j1]
        damp = (1.0 - u) * PC[p, j0] + u * PC[p, j1]
        for b in range(n):
            grad[b] = stiff * A[p, b]
            grad[n + b] = damp * A[p, b]
        time_rate = (load1 - load0) * nodes
    gap_rate = 0.0
    for b in range(n):
        gap_rate += A[p, b] * z[n + b, 0]
    gap_rate -= ((1.0 - u) * PS[p, j0] + u * PS[p, j1]) / period
    denominator = time_rate
    size = 0.0
    for a in range(2 * n):
        denominator += grad[a] * field_before[a, 0]
        size += abs(grad[a] * field_before[a, 0])
    grazing = abs(denominator) <= 1e-12 * max(size, 1e-300)
    if not grazing:
        for col in range(z.shape[1]):
            if forced[col] != 0.0:
                continue
            projection = 0.0
            for a in range(2 * n):
                projection += grad[a] * z[a, col]
            projection /= denominator
            for a in range(2 * n):
                z[a, col] += (field_after[a, 0] - field_before[a, 0]) * projection
    return load, gap_rate, grazing


@njit(cache=True, inline="always")
def _log(events, t, p, contact, load, rate, event_time, event_pair, event_kind, event_load, event_rate):
    """Append a contact change of pair ``p`` at ``t`` to the event log (dropped once the log is full); the new
    length of the log."""
    if events >= event_time.shape[0]:
        return events
    event_time[events], event_pair[events] = t, p
    event_kind[events] = CONTACT if contact else SEPARATION
    event_load[events], event_rate[events] = load, rate
    return events + 1


@njit(cache=True)
def event_rk4(arrays, period, t0, h, steps, z0, forced, active0, stride, locate, max_events):
    """Integrate ``steps`` RK4 steps of ``h`` from (t0, z0) with the contact set ``active0`` (see module doc).

    Returns (states every ``stride`` steps incl. the start (N, 2n, m), contact sets there (N, pairs), final
    contact set, event log (time, pair, kind, load jump L, gap rate g') and its length, contact time and
    path time per pair (s), grazing count)."""
    K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, SCALE = arrays
    rows, m = z0.shape
    pairs = PK.shape[0]
    records = steps // stride + 1
    states = np.empty((records, rows, m))
    modes = np.empty((records, pairs), dtype=np.int64)
    z = z0.copy()
    active = active0.copy()
    work = np.empty((5, rows, m))
    k1, k2, k3, k4, trial = work[0], work[1], work[2], work[3], work[4]
    probe_work = np.empty((6, rows, 1))
    p1, p2, p3, p4, p_trial, probe = (probe_work[0], probe_work[1], probe_work[2], probe_work[3], probe_work[4],
                                      probe_work[5])
    nxt = np.empty((rows, m))
    before = np.empty((rows, 1))
    after = np.empty((rows, 1))
    event_time = np.empty(max_events)
    event_pair = np.empty(max_events, dtype=np.int64)
    event_kind = np.empty(max_events, dtype=np.int64)
    event_load = np.empty(max_events)
    event_rate = np.empty(max_events)
    events = 0
    grazing = 0
    contact_time = np.zeros(pairs)
    path_time = np.zeros(pairs)
    in_path = np.zeros(pairs, dtype=np.bool_)       # path flags at the current time
    contact = np.zeros(pairs, dtype=np.bool_)       # contact rule at the current time
    gaps = np.zeros(pairs)
    for p in range(pairs):
        gaps[p], load, in_path[p], _, _, _, _, _ = pair_values(t0, period, z, p, PK, PC, PE, PS, A)
        contact[p] = gaps[p] > 0.0 and load > 0.0
    states[0] = z
    modes[0] = active
    for step in range(steps):
        t = t0 + step * h
        end = t + h
        if locate == 0:
            _rk4(t, h, period, z, forced, active, 0, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, k1, k2, k3, k4,
                 trial, nxt)
            for p in range(pairs):
                path = pair_values(t, period, z, p, PK, PC, PE, PS, A)[2]
                if path:
                    path_time[p] += h
                    if active[p] != 0:
                        contact_time[p] += h
            z[:, :] = nxt
        else:
            for p in range(pairs):                   # a pair entering its path takes its mode from g > 0
                if UNI[p] != 0 and not in_path[p]:
                    active[p] = 1 if gaps[p] > 0.0 else 0
            for _ in range(8 * pairs + 8):
                remaining = end - t
                if remaining <= 0.0:
                    break
                # crossings already on the new side at t (simultaneous with the last one): flip now
                for p in range(pairs):
                    if UNI[p] != 0 and in_path[p] and contact[p] != (active[p] != 0):
                        load, rate, graze = _flip(p, t, period, z, forced, active, K, C, F, HC, HS, PK, PC, PE, PS,
                                                  A, W, SCALE, before, after)
                        events = _log(events, t, p, active[p] != 0, load, rate, event_time, event_pair,
                                      event_kind, event_load, event_rate)
                        grazing += graze
                _rk4(t, remaining, period, z, forced, active, 1, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, k1, k2,
                     k3, k4, trial, nxt)
                first, tau = -1, remaining
                for p in range(pairs):
                    if UNI[p] == 0:
                        continue
                    gap, load, path, _, _, _, _, _ = pair_values(end, period, nxt, p, PK, PC, PE, PS, A)
                    if path and (gap > 0.0 and load > 0.0) != (active[p] != 0):
                        crossing = _locate(p, t, remaining, period, z[:, 0:1], forced[0:1], active, K, C, F, HC, HS,
                                           PK, PC, PE, PS, A, W, UNI, SCALE, p1, p2, p3, p4, p_trial, probe)
                        if crossing < tau or first < 0:
                            first, tau = p, crossing
                for p in range(pairs):
                    if in_path[p]:
                        path_time[p] += tau
                        if active[p] != 0:
                            contact_time[p] += tau
                if first < 0:
                    z[:, :] = nxt
                    t = end
                else:
                    _rk4(t, tau, period, z, forced, active, 1, K, C, F, HC, HS, PK, PC, PE, PS, A, W, UNI, k1, k2,
                         k3, k4, trial, nxt)
                    z[:, :] = nxt
                    t = t + tau
                    load, rate, graze = _flip(first, t, period, z, forced, active, K, C, F, HC, HS, PK, PC, PE, PS,
                                              A, W, SCALE, before, after)
                    events = _log(events, t, first, active[first] != 0, load, rate, event_time, event_pair,
                                  event_kind, event_load, event_rate)
                    grazing += graze
                for p in range(pairs):
                    gaps[p], load, in_path[p], _, _, _, _, _ = pair_values(t, period, z, p, PK, PC, PE, PS, A)
                    contact[p] = gaps[p] > 0.0 and load > 0.0
        if (step + 1) % stride == 0:
            states[(step + 1) // stride] = z
            modes[(step + 1) // stride] = active
    return (states, modes, active, event_time[:events], event_pair[:events], event_kind[:events],
            event_load[:events], event_rate[:events], contact_time, path_time, grazing)
