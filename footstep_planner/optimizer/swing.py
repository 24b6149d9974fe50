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
"""
from __future__ import annotations

import math

from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.steps import step_positions
import numba
import numpy as np

TWO_PI = 2.0 * math.pi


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


def sole_trajectories(prob: np.ndarray, z, n: int):
    """
    Both soles over the plan for search parameters ``z = (x1, y1, t1)``.

    Returns ``(a_pos, a_acc, a_contact, b_pos, b_acc, b_contact)`` for foot A (steps
    first: lifts at sample 2, lands at P1 at k1, swings again P1 -> P3 over k2..k3) and foot
    B (swings from its sole to P2 over k1..k2). Positions (n, 3) m, accelerations (n, 3)
    m/s^2, contacts (n,) bool.
    """
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    dt, h = prob[pb.DT], prob[pb.STEP_H]
    k_lift = pb.LIFT_SAMPLE
    a0 = (prob[pb.AX], prob[pb.AY])
    b0 = (prob[pb.BX], prob[pb.BY])
    a_pos, a_acc = np.empty((n, 3)), np.empty((n, 3))
    a_contact = np.empty(n, dtype=np.bool_)
    fill_swing(a_pos, a_acc, a_contact, a0[0], a0[1], p1[0], p1[1], k_lift, k1, dt, h, 0, k2)
    fill_swing(a_pos, a_acc, a_contact, p1[0], p1[1], p3[0], p3[1], k2, k3, dt, h, k2, n)
    b_pos, b_acc, b_contact = swing_segment(b0, p2, k1, k2, dt, h, n)
    return a_pos, a_acc, a_contact, b_pos, b_acc, b_contact
