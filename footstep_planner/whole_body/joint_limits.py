# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Joint trajectories against the URDF limits: the first frame and joint outside them.

Every frame a whole-body plan sends must be within the position range and the velocity
limit of every joint (HRP3L-JSK: 1000 deg/s, ``hrp3l_description``); the first one that is
not makes the plan infeasible, with the joint and the time named, so that nothing beyond
the limits reaches a motor. Velocities are the ones the plan sends: central differences
(forward at frame 0) of the positions, rad/s.
"""
from __future__ import annotations

import numba

LIMIT_OK, LIMIT_LOWER, LIMIT_UPPER, LIMIT_VELOCITY = 0, 1, 2, 3


@numba.njit(cache=True, nogil=True)
def limits_kernel(q_all, m, dt_s, lower, upper, vlim, vel):
    """
    Write the velocities of frames < m and return the first limit broken.

    Velocities (rad/s) into ``vel`` (m, J); returns ``(k, j, kind)`` of the first
    frame/joint outside the limits, kind ``LIMIT_OK`` (and k = j = -1) if none.

    ``q_all`` (>= m + 1, J) rad (frame m is read for the last difference); ``lower``,
    ``upper`` (J,) rad; ``vlim`` (J,) rad/s; ``dt_s`` the frame period (s).
    """
    n_j = q_all.shape[1]
    found_k, found_j, found = -1, -1, LIMIT_OK
    for k in range(m):
        for j in range(n_j):
            if k == 0:
                v = (q_all[1, j] - q_all[0, j]) / dt_s
            else:
                v = (q_all[k + 1, j] - q_all[k - 1, j]) / (2.0 * dt_s)
            vel[k, j] = v
            if found == LIMIT_OK:
                if q_all[k, j] < lower[j]:
                    found_k, found_j, found = k, j, LIMIT_LOWER
                elif q_all[k, j] > upper[j]:
                    found_k, found_j, found = k, j, LIMIT_UPPER
                elif abs(v) > vlim[j]:
                    found_k, found_j, found = k, j, LIMIT_VELOCITY
    return found_k, found_j, found


def describe_violation(kind: int, joint: str, t_s: float, position_rad: float,
                       velocity_rps: float, lower_rad: float, upper_rad: float,
                       velocity_limit_rps: float) -> str:
    """One line naming the joint, the time (s) and the limit ``kind`` broken."""
    if kind == LIMIT_VELOCITY:
        return (f'joint {joint} at t={t_s:.3f} s: velocity {velocity_rps:.3f} rad/s '
                f'beyond the limit {velocity_limit_rps:.3f} rad/s')
    if kind in (LIMIT_LOWER, LIMIT_UPPER):
        low = kind == LIMIT_LOWER
        return (f'joint {joint} at t={t_s:.3f} s: position {position_rad:.4f} rad beyond '
                f'its {"lower" if low else "upper"} limit '
                f'{lower_rad if low else upper_rad:.4f} rad')
    raise ValueError(f'not a limit violation: kind {kind!r}')
