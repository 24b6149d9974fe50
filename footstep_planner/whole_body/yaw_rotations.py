# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The whole body's orientations from a plan's yaws: ``Rz(yaw)`` per frame, else identity.

A recovery plan's soles and waist are axis-aligned (identity rotations, paper III-B: the
body's orientation is designed in advance, upright). A walking pattern turns: its
``RecoveryPlan`` carries the soles' and the waist's yaw (``left_yaw_rad``,
``right_yaw_rad``, ``body_yaw_rad``, rad about z, REP-103), and the whole body then poses
every frame with the soles at ``Rz(sole yaw)`` and the waist at ``Rz(body yaw)``; the
closed-form leg IK (``leg_ik``) takes both rotations, and the hips follow the waist's.
"""
from __future__ import annotations

from footstep_planner.exceptions import InputError
from footstep_planner.types import RecoveryPlan
import numpy as np


def rz(yaw_rad: np.ndarray) -> np.ndarray:
    """
    Return the rotations about z of the angles ``yaw_rad`` (n,) rad: (n, 3, 3).

    Args:
        yaw_rad: heading angles (rad).

    Returns:
        ``Rz(yaw)`` per angle, C-contiguous float64.

    """
    yaw = np.asarray(yaw_rad, dtype=np.float64).reshape(-1)
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.zeros((yaw.size, 3, 3))
    out[:, 0, 0], out[:, 0, 1] = c, -s
    out[:, 1, 0], out[:, 1, 1] = s, c
    out[:, 2, 2] = 1.0
    return out


def _extended(yaw: np.ndarray, n: int, ext: int, fill: int) -> np.ndarray:
    """Return ``yaw`` over ``ext`` frames: frames < ``fill`` from the plan (the last held)."""
    out = np.zeros(ext)
    m = min(fill, n)
    out[:m] = yaw[:m]
    out[m:] = yaw[m - 1]
    return out


def plan_rotations(plan: RecoveryPlan, ext: int, fill: int, eye: np.ndarray) -> tuple:
    """
    Return the waist's, the left sole's and the right sole's rotations (ext, 3, 3).

    From the plan's yaws where it has them (frames past ``fill`` and past the plan hold
    the last posed one, as the soles' positions do); ``eye`` (the shared identities) for
    a plan without (every recovery plan), so nothing changes for those.

    Args:
        plan: the RecoveryPlan; its yaw arrays (n,) rad or None.
        ext: frames of the correction's arrays (the plan's samples + 2).
        fill: the frames the kernels pose.
        eye: (ext, 3, 3) identities, shared (not written).

    Returns:
        ``(waist_R, l_sole_R, r_sole_R)``.

    """
    n = plan.n_samples
    out = []
    for yaw in (plan.body_yaw_rad, plan.left_yaw_rad, plan.right_yaw_rad):
        if yaw is None:
            out.append(eye)
            continue
        yaw = np.asarray(yaw, dtype=np.float64)
        if yaw.shape != (n,) or not np.all(np.isfinite(yaw)):
            raise InputError(f'plan yaw must be ({n},) finite rad, got shape {yaw.shape}')
        out.append(rz(_extended(yaw, n, ext, fill)))
    return tuple(out)
