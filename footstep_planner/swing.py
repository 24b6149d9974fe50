"""Cycloid swing-foot trajectories (paper section IV: "a cycloid pattern is used").

Over a swing of duration T from S to E (m), with phase ``tau = t / T`` and
``theta = 2 pi tau``:

    horizontal  S + (E - S) (tau - sin(theta) / (2 pi))        (a cycloid: rest at both ends)
    height      h (1 - cos(theta)) / 2                          (peak h at mid-swing)
    accelerations  (E - S) 2 pi sin(theta) / T^2  and  h (2 pi / T)^2 cos(theta) / 2

so the foot leaves and lands with zero velocity. Here the trajectories are built on the
plan's sample grid for output and for the brute-force reference cost; the compiled
evaluation (cost.py) uses the same formulas incrementally.
"""
from __future__ import annotations

import math

import numpy as np

from footstep_planner import problem as pb
from footstep_planner.steps import step_positions

TWO_PI = 2.0 * math.pi


def cycloid(tau, distance_m, height_m: float, duration_s: float):
    """Offset along the swing (m), height (m), their velocities (m/s) and accelerations
    (m/s^2) at phase ``tau`` in [0, 1] (array or scalar), for a swing of ``distance_m``."""
    tau = np.asarray(tau, dtype=np.float64)
    th = TWO_PI * tau
    s, c = np.sin(th), np.cos(th)
    pos = distance_m * (tau - s / TWO_PI)
    vel = distance_m * (1.0 - c) / duration_s
    acc = distance_m * TWO_PI * s / duration_s ** 2
    z = 0.5 * height_m * (1.0 - c)
    zvel = 0.5 * height_m * TWO_PI * s / duration_s
    zacc = 0.5 * height_m * (TWO_PI / duration_s) ** 2 * c
    return pos, z, vel, zvel, acc, zacc


def swing_segment(start_xy, end_xy, k_start: int, k_end: int, dt_s: float,
                  height_m: float, n: int):
    """Sole position (n, 3) m and acceleration (n, 3) m/s^2 on the sample grid for one swing
    from ``start_xy`` at sample ``k_start`` to ``end_xy`` at ``k_end``; the foot rests at
    the start before and at the end after. Also the contact flags (n,) (False in the air:
    samples k_start + 1 .. k_end - 1; lift-off and touch-down samples touch the floor)."""
    start = np.asarray(start_xy, dtype=np.float64)
    end = np.asarray(end_xy, dtype=np.float64)
    pos = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    pos[:, :2] = start
    pos[k_end:, :2] = end
    contact = np.ones(n, dtype=bool)
    length = k_end - k_start
    k = np.arange(k_start, min(k_end, n))
    tau = (k - k_start) / length
    d = end - start
    s, z, _, _, a, za = cycloid(tau, 1.0, height_m, length * dt_s)
    pos[k, 0] = start[0] + d[0] * s
    pos[k, 1] = start[1] + d[1] * s
    pos[k, 2] = z
    acc[k, 0] = d[0] * a
    acc[k, 1] = d[1] * a
    acc[k, 2] = za
    contact[k_start + 1:k_end] = False
    return pos, acc, contact


def sole_trajectories(prob: np.ndarray, z, n: int):
    """Both soles over the plan for search parameters ``z = (x1, y1, t1)``.

    Returns ``(a_pos, a_acc, a_contact, b_pos, b_acc, b_contact)`` for foot A (steps
    first: lifts at sample 2, lands at P1 at k1, swings again P1 -> P3 over k2..k3) and foot
    B (swings from its sole to P2 over k1..k2). Positions (n, 3) m, accelerations (n, 3)
    m/s^2, contacts (n,) bool.
    """
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    dt, h = prob[pb.DT], prob[pb.STEP_H]
    k_lift = int(prob[pb.K_LIFT])
    a0 = (prob[pb.AX], prob[pb.AY])
    b0 = (prob[pb.BX], prob[pb.BY])
    a1_pos, a1_acc, a1_c = swing_segment(a0, p1, k_lift, k1, dt, h, n)
    a2_pos, a2_acc, a2_c = swing_segment(p1, p3, k2, k3, dt, h, n)
    a_pos = np.where(np.arange(n)[:, None] < k2, a1_pos, a2_pos)
    a_acc = a1_acc + a2_acc
    a_contact = a1_c & a2_c
    b_pos, b_acc, b_contact = swing_segment(b0, p2, k1, k2, dt, h, n)
    return a_pos, a_acc, a_contact, b_pos, b_acc, b_contact
