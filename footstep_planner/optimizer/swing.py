# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Cycloid swing-foot trajectories (paper section IV: "a cycloid pattern is used").

Over a swing of duration T from S to E (m), with phase ``tau = t / T`` and
``theta = 2 pi tau``:

    horizontal  S + (E - S) (tau - sin(theta) / (2 pi))        (a cycloid: rest at both ends)
    height      h (1 - cos(theta)) / 2                          (peak h at mid-swing)
    accelerations  (E - S) 2 pi sin(theta) / T^2  and  h (2 pi / T)^2 cos(theta) / 2

so the foot leaves and lands with zero velocity. Here the trajectories are built on the
plan's sample grid (compiled, ``fill_swing``) for output and for the brute-force
reference cost; the compiled evaluation (cost.py) reads the same formulas from tables.

A foot already in the air when the replan acts (``problem.AIR``) does not go back to the
floor: its first swing starts at sample 0 from its position ``s0`` and velocity ``v0`` and
lands on P1 at the first landing, T = k1 dt later, at rest. Per axis a quintic in
``tau = t / T`` with zero acceleration at both ends (``airborne_swing``):

    s0 + v0 T tau + (10 h - 6 v0 T) tau^3 + (-15 h + 8 v0 T) tau^4 + (6 h - 3 v0 T) tau^5

with ``h = end - s0``. Its height: the same from ``z0`` to 0, which stays above the floor
when ``vz0 T >= -2.5 z0`` (the rate is clamped to that), plus, while the foot still rises,
a bump ``64 H tau^3 (1 - tau)^3`` (H = step height - z0 / 2: at mid-swing the foot is at
least at the step height, the cycloid's clearance) that leaves both ends unchanged to the
second derivative.
"""
from __future__ import annotations

import math

from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.steps import step_positions
import numba
import numpy as np

TWO_PI = 2.0 * math.pi
#: the quintic height from z0 (vz0 T >= -FLOOR_RATE z0) stays >= 0 over the swing
FLOOR_RATE = 2.5


@numba.njit(cache=True, nogil=True)
def fill_swing(pos, acc, contact, sx, sy, ex, ey, k_start, k_end, dt_s, height_m,
               k_from, k_to):
    """
    Write one swing into rows k_from ..

    k_to-1 of ``pos``/``acc`` (n, 3) and ``contact`` (n,): the foot rests at (sx, sy) up to
    ``k_start``, follows the cycloid, rests at (ex, ey) from ``k_end`` on; in the air (contact
    False) strictly between the two.
    """
    length = k_end - k_start
    t_sw = length * dt_s
    dx, dy = ex - sx, ey - sy
    gain = TWO_PI / (t_sw * t_sw)
    zgain = 0.5 * height_m * (TWO_PI / t_sw) ** 2
    for k in range(k_from, k_to):
        contact[k] = True
        if k <= k_start or k >= k_end:
            x, y = (sx, sy) if k <= k_start else (ex, ey)
            pos[k, 0], pos[k, 1], pos[k, 2] = x, y, 0.0
            acc[k, 0], acc[k, 1], acc[k, 2] = 0.0, 0.0, 0.0
            if k == k_start:   # lift-off sample: on the floor, vertical accel starts
                acc[k, 2] = zgain
        else:
            tau = (k - k_start) / length
            th = TWO_PI * tau
            sn, cs = math.sin(th), math.cos(th)
            u = tau - sn / TWO_PI
            pos[k, 0], pos[k, 1], pos[k, 2] = sx + dx * u, sy + dy * u, 0.5 * height_m * (1 - cs)
            acc[k, 0], acc[k, 1], acc[k, 2] = dx * gain * sn, dy * gain * sn, zgain * cs
            contact[k] = False


@numba.njit(cache=True, nogil=True, inline='always')
def _quintic(s0, v0_t, end):
    """Return the position coefficients (tau^0 .. tau^6) of the module docstring's quintic."""
    h = end - s0
    return (s0, v0_t, 0.0, 10.0 * h - 6.0 * v0_t, -15.0 * h + 8.0 * v0_t, 6.0 * h - 3.0 * v0_t,
            0.0)


@numba.njit(cache=True, nogil=True)
def airborne_swing(prob, x1, y1, k1):
    """
    Return the airborne foot A's first swing to (x1, y1) m at sample ``k1`` (module docstring).

    Three tuples (x, y, height) of seven position coefficients (m) of tau^0 .. tau^6,
    tau = k / k1, from A's state at sample 0 (``problem.AX``, ``AY``, ``AZ``, ``AV*``).
    """
    dur = k1 * prob[pb.DT]
    cx = _quintic(prob[pb.AX], prob[pb.AVX] * dur, x1)
    cy = _quintic(prob[pb.AY], prob[pb.AVY] * dur, y1)
    z0 = max(prob[pb.AZ], 0.0)
    vz_t = max(prob[pb.AVZ] * dur, -FLOOR_RATE * z0)
    z = _quintic(z0, vz_t, 0.0)
    bump = 64.0 * max(prob[pb.STEP_H] - 0.5 * z0, 0.0) if prob[pb.AVZ] > 0.0 else 0.0
    cz = (z[0], z[1], z[2], z[3] + bump, z[4] - 3.0 * bump, z[5] + 3.0 * bump, -bump)
    return cx, cy, cz


@numba.njit(cache=True, nogil=True, inline='always')
def accel_coefficients(c, dur_s):
    """Return the acceleration coefficients (m/s^2, tau^0 .. tau^4) of position ``c``."""
    g = 1.0 / (dur_s * dur_s)
    return (2.0 * c[2] * g, 6.0 * c[3] * g, 12.0 * c[4] * g, 20.0 * c[5] * g, 30.0 * c[6] * g)


@numba.njit(cache=True, nogil=True, inline='always')
def poly4(c, tau):
    """Return c0 + c1 tau + ... + c4 tau^4 (Horner)."""
    return c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * c[4])))


@numba.njit(cache=True, nogil=True, inline='always')
def poly6(c, tau):
    """Return c0 + c1 tau + ... + c6 tau^6 (Horner)."""
    return c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * (
        c[5] + tau * c[6])))))


@numba.njit(cache=True, nogil=True)
def fill_first_swing(prob, pos, acc, contact, x1, y1, k1, k2):
    """
    Write foot A's first swing to (x1, y1) m landing at ``k1`` into rows 0 .. k2-1.

    From the floor (``fill_swing`` from AX, AY, lifting at LIFT_SAMPLE), or, when A is in
    the air (``problem.AIR``), the airborne swing from sample 0 (module docstring): in the
    air (contact False) before ``k1``, at rest on (x1, y1) from ``k1`` on.
    """
    dt, h = prob[pb.DT], prob[pb.STEP_H]
    if prob[pb.AIR] == 0.0:
        fill_swing(pos, acc, contact, prob[pb.AX], prob[pb.AY], x1, y1, pb.LIFT_SAMPLE, k1,
                   dt, h, 0, k2)
        return
    coef = airborne_swing(prob, x1, y1, k1)
    dur = k1 * dt
    for k in range(k2):
        if k >= k1:
            pos[k, 0], pos[k, 1], pos[k, 2] = x1, y1, 0.0
            acc[k, 0], acc[k, 1], acc[k, 2] = 0.0, 0.0, 0.0
            contact[k] = True
            continue
        tau = k / k1
        for axis in range(3):
            pos[k, axis] = poly6(coef[axis], tau)
            acc[k, axis] = poly4(accel_coefficients(coef[axis], dur), tau)
        contact[k] = False


def swing_segment(start_xy, end_xy, k_start: int, k_end: int, dt_s: float,
                  height_m: float, n: int):
    """
    Return one swing's sole position, acceleration and contacts on the sample grid.

    From ``start_xy`` at sample ``k_start`` to ``end_xy`` at ``k_end``; the foot rests at
    the start before and at the end after. Position (n, 3) m, acceleration (n, 3) m/s^2,
    contact flags (n,) (False in the air: samples k_start + 1 .. k_end - 1; lift-off and
    touch-down samples touch the floor).
    """
    pos = np.empty((n, 3))
    acc = np.empty((n, 3))
    contact = np.empty(n, dtype=np.bool_)
    fill_swing(pos, acc, contact, float(start_xy[0]), float(start_xy[1]), float(end_xy[0]),
               float(end_xy[1]), int(k_start), int(k_end), float(dt_s), float(height_m), 0, n)
    return pos, acc, contact


def sole_state_at(sole: np.ndarray, t_rel_s: float, dt_s: float) -> tuple:
    """
    Return a sampled sole's position (3,) m and velocity (3,) m/s at ``t_rel_s``.

    ``sole`` (n >= 3, 3) m is sampled every ``dt_s`` (s) from t = 0; the parabola through
    the three samples around ``t_rel_s`` (s) gives both, second-order accurate, so a replan
    continues a swing where the running plan has it.
    """
    n = sole.shape[0]
    u = t_rel_s / dt_s
    k = min(max(int(math.floor(u)), 1), n - 2)
    f = u - k
    d1 = 0.5 * (sole[k + 1] - sole[k - 1])
    d2 = sole[k + 1] - 2.0 * sole[k] + sole[k - 1]
    return sole[k] + f * d1 + 0.5 * f * f * d2, (d1 + f * d2) / dt_s


def sole_trajectories(prob: np.ndarray, z, n: int):
    """
    Both soles over the plan for search parameters ``z = (x1, y1, t1)``.

    Returns ``(a_pos, a_acc, a_contact, b_pos, b_acc, b_contact)`` for foot A (steps
    first: lifts at sample 2, or is in the air from sample 0, lands at P1 at k1, swings
    again P1 -> P3 over k2..k3) and foot B (swings from its sole to P2 over k1..k2).
    Positions (n, 3) m, accelerations (n, 3) m/s^2, contacts (n,) bool.
    """
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    dt, h = prob[pb.DT], prob[pb.STEP_H]
    b0 = (prob[pb.BX], prob[pb.BY])
    a_pos, a_acc = np.empty((n, 3)), np.empty((n, 3))
    a_contact = np.empty(n, dtype=np.bool_)
    fill_first_swing(prob, a_pos, a_acc, a_contact, p1[0], p1[1], k1, k2)
    fill_swing(a_pos, a_acc, a_contact, p1[0], p1[1], p3[0], p3[1], k2, k3, dt, h, k2, n)
    b_pos, b_acc, b_contact = swing_segment(b0, p2, k1, k2, dt, h, n)
    return a_pos, a_acc, a_contact, b_pos, b_acc, b_contact
