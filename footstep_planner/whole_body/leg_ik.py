# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Closed-form inverse kinematics of HRP3L-JSK's 6-joint legs (paper III-B, per frame).

Each leg is hip yaw (z) - hip roll (x) - hip pitch (y) meeting at the hip centre, a thigh of
length A to the knee pitch (y), a shank of length B to ankle pitch (y) - ankle roll (x)
meeting at the ankle centre, ``ankle_h`` above the sole. Intersecting axes make the
solution closed form (the classic position/orientation decoupling of such legs):

* ``r = R_sole^T (hip - ankle)`` is the hip seen from the foot; its length C fixes the knee
  ``cos k = (C^2 - A^2 - B^2) / (2 A B)`` (k >= 0, the knee bends forward);
* ankle roll ``atan(r_y / r_z)`` (within +-90 deg) and pitch
  ``atan2(-A sin k, A cos k + B) - atan2(r_x, sign(r_z) sqrt(r_y^2 + r_z^2))`` point the
  leg plane at the hip;
* the hip yaw, roll, pitch are the Z-X-Y Euler angles of
  ``R_body^T R_sole Rx(-roll_a) Ry(-(k + pitch_a))``.

Joint order per leg: hip yaw, hip roll, hip pitch, knee pitch, ankle pitch, ankle roll
(rad). No iteration, so no iteration cap is needed; targets the leg cannot reach are
reported by a status code (and ``InfeasibleTargetError`` from the Python API), and the
angles returned for them are the nearest straight-knee pose, finite, never NaN.
"""
from __future__ import annotations

import math

from footstep_planner.exceptions import InfeasibleTargetError
import hrp3l_description as hrp
import numba
import numpy as np

IK_OK = 0
IK_TOO_FAR = 1        # hip further from the ankle than thigh + shank
IK_TOO_CLOSE = 2      # hip (numerically) on the ankle: leg plane undefined
IK_SINGULAR = 3       # hip or ankle roll at +-90 deg: far outside the joint ranges
STATUS_TEXT = {IK_OK: 'ok', IK_TOO_FAR: 'target beyond full leg extension',
               IK_TOO_CLOSE: 'target on the ankle centre', IK_SINGULAR: 'singular hip posture'}
_REACH_SLACK_M = 1e-12  # rounding allowance at full extension


@numba.njit(cache=True, fastmath=False, nogil=True, inline='always')
def _q_row(body_R, sole_R, i, cr, sr, cp, sp):
    # row i of body_R^T sole_R Rx(-roll_a) Ry(t), with Rx = [[1,0,0],[0,cr,-sr],[0,sr,cr]]
    # and Ry = [[cp,0,sp],[0,1,0],[-sp,0,cp]]
    m0 = body_R[0, i] * sole_R[0, 0] + body_R[1, i] * sole_R[1, 0] + body_R[2, i] * sole_R[2, 0]
    m1 = body_R[0, i] * sole_R[0, 1] + body_R[1, i] * sole_R[1, 1] + body_R[2, i] * sole_R[2, 1]
    m2 = body_R[0, i] * sole_R[0, 2] + body_R[1, i] * sole_R[1, 2] + body_R[2, i] * sole_R[2, 2]
    n0, n1, n2 = m0, m1 * cr + m2 * sr, -m1 * sr + m2 * cr
    return n0 * cp - n2 * sp, n1, n0 * sp + n2 * cp


@numba.njit(cache=True, fastmath=False, nogil=True)
def leg_ik_kernel(hip_p, body_R, sole_p, sole_R, thigh_m, shank_m, ankle_h_m, out):
    """
    Joint angles (rad) of one leg into ``out[0:6]``; returns an ``IK_*`` status.

    ``hip_p`` (3,) hip centre (m, world), ``body_R`` (3,3) waist orientation, ``sole_p``
    (3,) and ``sole_R`` (3,3) the sole frame's pose (world).
    """
    a_, b_ = thigh_m, shank_m
    ax = sole_p[0] + sole_R[0, 2] * ankle_h_m
    ay = sole_p[1] + sole_R[1, 2] * ankle_h_m
    az = sole_p[2] + sole_R[2, 2] * ankle_h_m
    dx, dy, dz = hip_p[0] - ax, hip_p[1] - ay, hip_p[2] - az
    r0 = sole_R[0, 0] * dx + sole_R[1, 0] * dy + sole_R[2, 0] * dz
    r1 = sole_R[0, 1] * dx + sole_R[1, 1] * dy + sole_R[2, 1] * dz
    r2 = sole_R[0, 2] * dx + sole_R[1, 2] * dy + sole_R[2, 2] * dz
    c = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    status = IK_OK
    if c > a_ + b_ + _REACH_SLACK_M:
        status = IK_TOO_FAR
    if c < 1e-9:
        status = IK_TOO_CLOSE
        r2 = 1e-9  # any finite direction; the status says the result is meaningless
        c = 1e-9
    cos_k = (c * c - a_ * a_ - b_ * b_) / (2.0 * a_ * b_)
    cos_k = min(1.0, max(-1.0, cos_k))
    knee = math.acos(cos_k)
    sin_k = math.sin(knee)
    # ankle roll is kept within +-90 deg, so r_z's sign is the sign of the leg-plane z
    side = 1.0 if r2 >= 0.0 else -1.0
    roll_a = math.atan2(side * r1, side * r2)
    sz = side * math.sqrt(r1 * r1 + r2 * r2)
    if abs(r2) < 1e-12 and status == IK_OK:
        status = IK_SINGULAR
    pitch_a = math.atan2(-a_ * sin_k, a_ * cos_k + b_) - math.atan2(r0, sz)
    # Q = body_R^T sole_R Rx(-roll_a) Ry(-(knee + pitch_a)) = Rz(yaw) Rx(roll) Ry(pitch)
    cr, sr = math.cos(-roll_a), math.sin(-roll_a)
    t = -(knee + pitch_a)
    cp, sp = math.cos(t), math.sin(t)
    _, q01, _ = _q_row(body_R, sole_R, 0, cr, sr, cp, sp)
    _, q11, _ = _q_row(body_R, sole_R, 1, cr, sr, cp, sp)
    q20, q21, q22 = _q_row(body_R, sole_R, 2, cr, sr, cp, sp)
    yaw = math.atan2(-q01, q11)
    c_roll = -q01 * math.sin(yaw) + q11 * math.cos(yaw)
    if c_roll < 1e-9 and status == IK_OK:
        status = IK_SINGULAR
    out[0] = yaw
    out[1] = math.atan2(q21, c_roll)
    out[2] = math.atan2(-q20, q22)
    out[3] = knee
    out[4] = pitch_a
    out[5] = roll_a
    return status


@numba.njit(cache=True, fastmath=False, nogil=True)
def legs_ik_batch(waist_p, waist_R, sole_p, sole_R, hip_offset, thigh_m, shank_m,
                  ankle_h_m, out, status):
    """
    Run ``leg_ik_kernel`` for every frame; return the number of failed frames.

    ``waist_p`` (N,3) m, ``waist_R`` (N,3,3), ``sole_p`` (N,3) m, ``sole_R`` (N,3,3),
    ``hip_offset`` (3,) hip centre in the waist frame (m). Writes ``out`` (N,6) rad and
    ``status`` (N,).
    """
    hip = np.empty(3)
    failures = 0
    for k in range(waist_p.shape[0]):
        for i in range(3):
            hip[i] = (waist_p[k, i] + waist_R[k, i, 0] * hip_offset[0]
                      + waist_R[k, i, 1] * hip_offset[1] + waist_R[k, i, 2] * hip_offset[2])
        status[k] = leg_ik_kernel(hip, waist_R[k], sole_p[k], sole_R[k], thigh_m, shank_m,
                                  ankle_h_m, out[k])
        if status[k] != IK_OK:
            failures += 1
    return failures


def _frames(name: str, value, tail: tuple) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.shape == tail:
        arr = arr[None]
    if arr.ndim != len(tail) + 1 or arr.shape[1:] != tail:
        raise ValueError(f'{name} must have shape (N, {", ".join(map(str, tail))}) or '
                         f'{tail}, got {arr.shape}')
    if not np.all(np.isfinite(arr)):
        raise ValueError(f'{name} contains non-finite values')
    return np.ascontiguousarray(arr)


class LegIK:
    """
    Closed-form IK of one HRP3L-JSK leg (``side`` 'left' or 'right'), all frames at once.

    Geometry defaults to ``hrp3l_description``: thigh and shank 0.3 m, ankle 0.08 m above
    the sole, hip centre at (0, +-0.09, -0.09) m in the waist frame.
    """

    def __init__(self, side: str, thigh_m: float = hrp.THIGH_LENGTH_M,
                 shank_m: float = hrp.SHANK_LENGTH_M, ankle_h_m: float = hrp.ANKLE_HEIGHT_M,
                 hip_offset_m=None):
        if side not in ('left', 'right'):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        self.side = side
        sign = 1.0 if side == 'left' else -1.0
        self.hip_offset_m = (np.array([0.0, sign * hrp.HIP_OFFSET_Y_M, hrp.HIP_OFFSET_Z_M])
                             if hip_offset_m is None else np.asarray(hip_offset_m, float))
        self.thigh_m, self.shank_m = float(thigh_m), float(shank_m)
        self.ankle_h_m = float(ankle_h_m)
        self.joint_names = hrp.LEFT_LEG_JOINTS if side == 'left' else hrp.RIGHT_LEG_JOINTS

    def solve(self, waist_pos, waist_rot, sole_pos, sole_rot, raise_on_unreachable=True):
        """
        Angles (N, 6) rad and status (N,) int for N frames (or one frame, shapes (3,), (3,3)).

        Raises InfeasibleTargetError naming the first failing frame unless ``raise_on_unreachable``
        is False, in which case the status array reports it.
        """
        wp = _frames('waist_pos', waist_pos, (3,))
        wr = _frames('waist_rot', waist_rot, (3, 3))
        sp = _frames('sole_pos', sole_pos, (3,))
        sr = _frames('sole_rot', sole_rot, (3, 3))
        n = wp.shape[0]
        if not (wr.shape[0] == sp.shape[0] == sr.shape[0] == n):
            raise ValueError(f'frame counts differ: waist_pos {n}, waist_rot {wr.shape[0]}, '
                             f'sole_pos {sp.shape[0]}, sole_rot {sr.shape[0]}')
        out = np.empty((n, 6))
        status = np.empty(n, dtype=np.int64)
        failures = legs_ik_batch(wp, wr, sp, sr, self.hip_offset_m, self.thigh_m,
                                 self.shank_m, self.ankle_h_m, out, status)
        if failures and raise_on_unreachable:
            k = int(np.flatnonzero(status)[0])
            raise InfeasibleTargetError(
                f'{self.side} leg: frame {k}: {STATUS_TEXT[int(status[k])]} '
                f'(sole at {sp[k].round(4).tolist()} m, waist at {wp[k].round(4).tolist()} m; '
                f'{failures} of {n} frames unreachable)')
        return out, status
