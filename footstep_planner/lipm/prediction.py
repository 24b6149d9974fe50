# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Where the robot will be when a new command acts: the LIPM run forward.

From a measured sample to the execution time of the replan's first trajectory point.

Between the sample's stamp ``s`` and the execution time ``t_exec`` the robot still follows
the command it has. The prediction assumes its balance control keeps the ZMP offset from
that command's ZMP it had at ``s`` (what a saturated stabiliser does exactly, and what any
stabiliser does over the few tens of ms between a sample and its plan):
``p(t) = p_cmd(t) + (p_meas(s) - p_cmd(s))``, and integrates the paper's eq. 1,
``x'' = omega^2 (x - p)``, exactly over each piece on which ``p`` is constant. Standing (no
command running) ``p_cmd`` is constant, so the measured ZMP is held. Lengths in m, times
in s.
"""
from __future__ import annotations

import math


def lipm_forward(com, com_vel, zmp_pieces, omega: float):
    """
    ``(com (x, y), com_vel (x, y))`` after the ZMP pieces ``[((px, py), duration_s)]``.

    Args:
        com: COM position (x, y) m at the start.
        com_vel: COM velocity (x, y) m/s at the start.
        zmp_pieces: ZMP (x, y) m held for duration s, in order.
        omega: LIPM natural frequency sqrt(g / z_h) (1/s).

    """
    x, y = float(com[0]), float(com[1])
    vx, vy = float(com_vel[0]), float(com_vel[1])
    for (px, py), h in zmp_pieces:
        if h <= 0.0:
            continue
        c, s = math.cosh(omega * h), math.sinh(omega * h)
        dx, dy = x - px, y - py
        x, vx = px + dx * c + vx * s / omega, dx * omega * s + vx * c
        y, vy = py + dy * c + vy * s / omega, dy * omega * s + vy * c
    return (x, y), (vx, vy)


def command_zmp_pieces(zmp_meas, t_from_s: float, t_to_s: float, command=None):
    """
    Return the ZMP pieces (m) from ``t_from_s`` to ``t_to_s`` (s).

    The command's ZMP plus the offset measured at ``t_from_s``.

    Args:
        zmp_meas: measured ZMP (x, y) m at ``t_from_s``.
        t_from_s: the sample's time (s).
        t_to_s: the execution time (s); nothing is predicted if it is not later.
        command: ``(t0_s, dt_s, zmp_ref (N, 2) m)`` of the running plan, or None while
            standing (the measured ZMP is then held). Before ``t0_s`` and after the last
            sample the end values hold.

    """
    if t_to_s <= t_from_s:
        return []
    if command is None:
        return [((float(zmp_meas[0]), float(zmp_meas[1])), t_to_s - t_from_s)]
    t0, dt, ref = command
    last = ref.shape[0] - 1

    def index(t):
        return min(max(int(math.floor((t - t0) / dt + 1e-9)), 0), last)

    k = index(t_from_s)
    ox, oy = float(zmp_meas[0]) - ref[k, 0], float(zmp_meas[1]) - ref[k, 1]
    pieces, t = [], t_from_s
    while t < t_to_s:  # one piece per command sample; k grows every pass, so this ends
        end = t_to_s if k >= last else min(t0 + (k + 1) * dt, t_to_s)
        if end > t:
            pieces.append(((ref[k, 0] + ox, ref[k, 1] + oy), end - t))
            t = end
        k += 1
    return pieces
