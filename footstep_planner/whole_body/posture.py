# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Whole-body posture per frame: waist pose from the COM, both legs by closed-form IK.

The paper designs the swing-leg and body z-axis trajectories in advance (III-B); only the
horizontal waist position follows the (LIPM) COM: the waist is put at ``COM + offset_k``.
``com_passes`` Newton steps on ``offset_k`` put the robot's own COM on the target COM
(the legs' mass moves less than the waist). The whole-body generator does this for the
first frame only, so that the trajectory starts at the measured COM, and keeps that offset:
tracking the LIPM COM on every frame makes the waist counter-swing against the swing leg,
adding angular momentum the ZMP correction must absorb (design note
doc/design/optimizer_whole_body.md, "posture").

Array layouts (N frames): ``com``/``offset`` (2, N) m; ``waist_z`` (N,) m; ``waist_R``,
``sole_R`` (N,3,3); ``sole_p`` (N,3) m; joint angles ``q`` (N,12) rad, left leg then right;
``status`` (N,2) ``leg_ik`` codes, left then right.
"""
from __future__ import annotations

from typing import NamedTuple

from footstep_planner.whole_body.kinematics import frame_com, KinematicsScratch, KinematicTree
from footstep_planner.whole_body.leg_ik import IK_OK, leg_ik_kernel
import hrp3l_description as hrp
import numba
import numpy as np


class LegParameters(NamedTuple):
    """The legs' geometry the closed-form IK takes (``leg_ik``)."""

    hip_left: np.ndarray    # (3,) left hip joint in the waist frame (m)
    hip_right: np.ndarray   # (3,) right hip joint in the waist frame (m)
    thigh_m: float
    shank_m: float
    ankle_h_m: float        # ankle joint above the sole


class BodyTrajectory(NamedTuple):
    """What the posture of N frames follows: the waist's height and the soles."""

    waist_z: np.ndarray     # (N,) waist height (m); the correction levels it in place
    waist_R: np.ndarray     # (N, 3, 3) waist orientation
    l_sole_p: np.ndarray    # (N, 3) left sole position (m)
    l_sole_R: np.ndarray    # (N, 3, 3) left sole orientation
    r_sole_p: np.ndarray    # (N, 3) right sole position (m)
    r_sole_R: np.ndarray    # (N, 3, 3) right sole orientation
    scale: np.ndarray       # (N,) waist = scale COM + offset (horizontal)


class BodyModel(NamedTuple):
    """The robot as the per-frame kernels take it: tree, work arrays, legs, COM gain."""

    tree: KinematicTree
    scratch: KinematicsScratch
    legs: LegParameters
    com_passes: int         # COM corrections of the waist offset per frame
    com_gain: float         # waist step per COM error, about 1 / (dCOM/dwaist)


def leg_parameters() -> LegParameters:
    """Return the HRP3L-JSK legs' geometry."""
    return LegParameters(np.array([0.0, hrp.HIP_OFFSET_Y_M, hrp.HIP_OFFSET_Z_M]),
                         np.array([0.0, -hrp.HIP_OFFSET_Y_M, hrp.HIP_OFFSET_Z_M]),
                         hrp.THIGH_LENGTH_M, hrp.SHANK_LENGTH_M, hrp.ANKLE_HEIGHT_M)


@numba.njit(cache=True, fastmath=False, nogil=True, inline='always')
def _legs(k, base_p, waist_R, lp, lr, rp, rr, legs, hip, q, status):
    hip_l, hip_r, thigh, shank, ankle_h = legs
    wr = waist_R[k]
    for i in range(3):
        hip[i] = base_p[k, i] + wr[i, 0] * hip_l[0] + wr[i, 1] * hip_l[1] + wr[i, 2] * hip_l[2]
    status[k, 0] = leg_ik_kernel(hip, wr, lp[k], lr[k], thigh, shank, ankle_h, q[k, 0:6])
    for i in range(3):
        hip[i] = base_p[k, i] + wr[i, 0] * hip_r[0] + wr[i, 1] * hip_r[1] + wr[i, 2] * hip_r[2]
    status[k, 1] = leg_ik_kernel(hip, wr, rp[k], rr[k], thigh, shank, ankle_h, q[k, 6:12])


@numba.njit(cache=True, fastmath=False, nogil=True)
def pose_frames(start, stop, com, offset, trajectory, body, com_passes, base_p, q, status):
    """
    Pose frames start..stop-1: the waist ``scale_k COM_k + offset_k``, legs by IK.

    Pose frames start..stop-1: the waist ``scale_k COM_k + offset_k``, both legs by IK.

    Args:
        com: (2, N) COM to follow (m); ``offset`` (2, N) waist offset (m), changed in
            place by ``com_passes`` COM corrections per frame of step ``body.com_gain``.
        trajectory: the ``BodyTrajectory``; ``body`` the ``BodyModel``.
        base_p: (N, 3) output waist positions (m); ``q`` (N, 12) joint angles (rad);
            ``status`` (N, 2) ``leg_ik`` codes.

    Returns
        The number of legs the IK could not reach.

    """
    waist_z, waist_R, lp, lr, rp, rr, scale = trajectory
    tree, scratch, legs, _, com_gain = body   # unpacked once, not per frame
    hip = np.empty(3)
    c = np.empty(3)
    failures = 0
    for k in range(start, stop):
        for p in range(com_passes + 1):
            base_p[k, 0] = scale[k] * com[0, k] + offset[0, k]
            base_p[k, 1] = scale[k] * com[1, k] + offset[1, k]
            base_p[k, 2] = waist_z[k]
            _legs(k, base_p, waist_R, lp, lr, rp, rr, legs, hip, q, status)
            if p == com_passes or status[k, 0] != IK_OK or status[k, 1] != IK_OK:
                break
            frame_com(base_p[k], waist_R[k], q[k], tree, scratch, c)
            offset[0, k] += com_gain * (com[0, k] - c[0])
            offset[1, k] += com_gain * (com[1, k] - c[1])
        failures += (status[k, 0] != IK_OK) + (status[k, 1] != IK_OK)
    return failures
