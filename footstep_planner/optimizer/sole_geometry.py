# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The sole frame and the sole rectangle's centre: where the planner's support polygon lies.

A footstep, a ``PlannerState`` sole and a ``RecoveryPlan`` sole trajectory name the sole
*frame* (under the ankle), which the whole body and the robot command. The ZMP of the
paper's steps (section IV: the ZMP reference sits on the footstep) and the support
rectangle of ``limits.sole_length_m`` x ``limits.sole_width_m`` are about the sole
rectangle's *centre*, ``limits.sole_center_x_m`` ahead of the frame (the HRP3L's
``hrp3l_description.FOOT_CENTER_X_M``). The planner therefore searches on the centres:
``to_sole_centres`` moves the state's soles forward before the search and
``to_sole_frames`` moves the plan's footsteps and sole trajectories back, so the ZMP
reference, the zero-step support check and eq. 30 see the real sole while everything
downstream keeps sole frames. The recovery plans are axis-aligned (yaw 0), so the offset
is along the world x axis. 0 m: the frame is the centre (the paper's point-sole pendulum).
"""
from __future__ import annotations

import dataclasses

from footstep_planner.types import RecoveryPlan

__all__ = ['to_sole_centres', 'to_sole_frames']


def _ahead(xy, dx_m: float) -> tuple:
    """Return the point ``xy`` (m) moved by ``dx_m`` (m) along x, its other coordinates kept."""
    return (float(xy[0]) + dx_m,) + tuple(float(v) for v in xy[1:])


def to_sole_centres(state, center_x_m: float):
    """
    Return a validated ``PlannerState`` whose soles are the sole rectangles' centres.

    Args:
        state: a validated ``PlannerState`` with the sole frames (m, world).
        center_x_m: the rectangle's centre ahead of the sole frame (m).

    Returns:
        ``state`` itself when ``center_x_m`` is 0, else a validated copy with both soles
        and the airborne foot's ``swing_pos`` moved ``center_x_m`` along x.

    """
    if center_x_m == 0.0:
        return state
    moved = dataclasses.replace(
        state, left_sole=_ahead(state.left_sole, center_x_m),
        right_sole=_ahead(state.right_sole, center_x_m),
        swing_pos=None if state.swing_pos is None else _ahead(state.swing_pos, center_x_m))
    return moved.validated()


def to_sole_frames(plan: RecoveryPlan, center_x_m: float) -> RecoveryPlan:
    """
    Move a plan made on the sole centres back to sole frames, in place.

    The footsteps, both sole trajectories and the step positions in ``params`` move
    ``center_x_m`` back along x; the ZMP reference and the COM stay (they are where the
    sole rectangles are).

    Args:
        plan: the RecoveryPlan of a search on the centres (``to_sole_centres``).
        center_x_m: the rectangle's centre ahead of the sole frame (m).

    Returns:
        ``plan``, with sole frames (m, world).

    """
    if center_x_m == 0.0:
        return plan
    plan.footsteps = tuple(dataclasses.replace(f, x=f.x - center_x_m) for f in plan.footsteps)
    plan.left_sole[:, 0] -= center_x_m
    plan.right_sole[:, 0] -= center_x_m
    if plan.params.size >= 4:
        plan.params[0] -= center_x_m    # (x1, y1, x2, y2, t1): the first two steps
        plan.params[2] -= center_x_m
    return plan
