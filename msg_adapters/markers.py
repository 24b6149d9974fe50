# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Footsteps as ``visualization_msgs/MarkerArray`` for RViz and Foxglove.

Each published array starts with a DELETEALL marker so a replan with fewer steps leaves no
stale soles behind; then, per step, a flat cube the size of the sole and a text label
"<n> L|R t=<landing time>". Left soles are blue, right soles red (matching the plots).
"""
from __future__ import annotations

from footstep_planner.types import RecoveryPlan
import hrp3l_description as hrp
from msg_adapters.errors import AdapterError
from msg_adapters.stamps import fill_stamp
import numpy as np
from visualization_msgs.msg import Marker, MarkerArray

NAMESPACE = 'footsteps'
COLORS_RGBA = {'left': (0.15, 0.35, 0.95, 0.8), 'right': (0.95, 0.2, 0.15, 0.8)}
SOLE_THICKNESS_M = 0.01
LABEL_HEIGHT_M = 0.04


def footsteps_to_markers(plan_or_steps, frame_id: str = 'odom', stamp_s: float = 0.0,
                         sole_length_m: float = hrp.FOOT_LENGTH_M,
                         sole_width_m: float = hrp.FOOT_WIDTH_M) -> MarkerArray:
    """
    Build the markers of the footsteps of a RecoveryPlan (or a sequence of Footstep).

    Args:
        plan_or_steps: a RecoveryPlan or a sequence of Footstep.
        frame_id: the markers' frame (the world).
        stamp_s: every marker's stamp (s; 0 = "latest transform", which RViz accepts for a
            fixed frame).
        sole_length_m: the sole cubes' length (m).
        sole_width_m: the sole cubes' width (m).

    Returns:
        A MarkerArray: a cube and a label per step.

    """
    steps = (plan_or_steps.footsteps if isinstance(plan_or_steps, RecoveryPlan)
             else tuple(plan_or_steps))
    if not (np.isfinite([sole_length_m, sole_width_m]).all() and sole_length_m > 0
            and sole_width_m > 0):
        raise AdapterError(f'markers: bad sole size {sole_length_m} x {sole_width_m} m')
    out = MarkerArray()
    clear = Marker()
    clear.header.frame_id = frame_id
    clear.ns = NAMESPACE
    clear.action = Marker.DELETEALL
    markers = [clear]
    for i, step in enumerate(steps):
        if step.side not in COLORS_RGBA:
            raise AdapterError(f"footstep #{i}: side '{step.side}' is not 'left' or 'right'")
        if not np.isfinite([step.x, step.y, step.t_land_s]).all():
            raise AdapterError(f'footstep #{i}: non-finite {step}')
        cube = _marker(frame_id, stamp_s, 2 * i, Marker.CUBE, step)
        cube.scale.x, cube.scale.y, cube.scale.z = (float(sole_length_m), float(sole_width_m),
                                                    SOLE_THICKNESS_M)
        cube.pose.position.z = SOLE_THICKNESS_M / 2
        label = _marker(frame_id, stamp_s, 2 * i + 1, Marker.TEXT_VIEW_FACING, step)
        label.scale.z = LABEL_HEIGHT_M
        label.pose.position.z = 3 * LABEL_HEIGHT_M
        label.text = f"{i + 1} {'L' if step.side == 'left' else 'R'} t={step.t_land_s:.3f}s"
        markers += [cube, label]
    out.markers = markers
    return out


def _marker(frame_id: str, stamp_s: float, marker_id: int, kind: int, step) -> Marker:
    m = Marker()
    m.header.frame_id = frame_id
    fill_stamp(m.header.stamp, stamp_s)
    m.ns = NAMESPACE
    m.id = marker_id
    m.type = kind
    m.action = Marker.ADD
    m.pose.position.x = float(step.x)
    m.pose.position.y = float(step.y)
    m.pose.orientation.w = 1.0
    m.color.r, m.color.g, m.color.b, m.color.a = COLORS_RGBA[step.side]
    return m
