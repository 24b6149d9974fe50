# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The swing foot placed in the world frame, relative to the stance sole, and its landing.

The planner commands joint positions computed for an upright waist over flat soles. A
robot that the push tilted (waist and stance foot rolled by some degrees) swings its foot
with the waist: at 5 deg and a 0.6 m leg the sole lands about 5 cm off its plan
horizontally and touches the floor early. On a walking humanoid the swing foot is placed
in the world instead (hrpsys-base's Stabilizer moves the swing leg's target by the
difference between the actual and the reference stance foot; lipm_walking_controller
tracks the swing foot's world pose in its task space, the stance sole at the contact the
state estimator holds). Here, per control period:

1. from the commanded joints (the reference's sole poses in the commanded waist frame):
   a sole is *commanded in swing* when it is more than ``swing_height_m`` above the other
   one's plane; the other is the commanded stance;
2. the swing sole's commanded pose relative to the stance sole is placed on the stance
   sole where the estimator has it (flat on the floor, its heading), which gives the swing
   sole's pose in the world; that pose seen from the estimated waist (the IMU's attitude,
   the estimator's position) is what the swing leg's IK is given;
3. the world placement fades in over ``swing_blend_s`` after lift-off and lasts until the
   foot is loaded (a foot commanded down but not touching yet keeps being placed, down to
   the floor); it fades out over ``landing_release_s`` once the foot is loaded
   (touchdown, early or not): the loaded foot then carries the posture, and the
   placement's offset must not push the waist. A foot that touches early thereby stops
   following the commanded descent.

Frames: world (REP-103, floor z = 0), the waist frame for the IK's poses; SI units.
"""
from __future__ import annotations

import math

import numpy as np


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def commanded_heights(sole_rel) -> np.ndarray:
    """
    Return each sole's height (m) above the other sole's plane, from the commanded poses.

    Args:
        sole_rel: ``[(position (3,) m, rotation (3, 3))] * 2``, the commanded sole poses in
            the commanded waist frame, left then right.

    Returns:
        ``(left above right's plane, right above left's plane)`` (2,) m.

    """
    (pl, rl), (pr, rr) = sole_rel
    return np.array([float((rr.T @ (pl - pr))[2]), float((rl.T @ (pr - pl))[2])])


class SwingPlacement:
    """
    The swing sole's IK target (waist frame) from its commanded pose relative to the stance.

    Args:
        swing_height_m: a sole this far (m) above the other's plane is commanded in swing.
        swing_blend_s: how long (s) the world placement takes to fade in after lift-off.
        landing_release_s: how long (s) it takes to fade out once the foot is loaded.

    """

    def __init__(self, swing_height_m: float, swing_blend_s: float, landing_release_s: float):
        self.swing_height_m = float(swing_height_m)
        self.swing_blend_s = float(swing_blend_s)
        self.landing_release_s = float(landing_release_s)
        self.reset()

    def reset(self) -> None:
        """Forget any swing: both feet follow the commanded joints."""
        self.weight = np.zeros(2)            # share of the world placement, per sole (-)
        self.swinging = [False, False]       # commanded in swing, per sole
        self.target: list = [None, None]     # (position (3,) m, rotation) in the waist frame
        self.placements = 0                  # periods with a foot placed in the world

    def update(self, sole_rel, estimator, supporting, dt_s: float) -> None:
        """
        Set each sole's world-placed IK target and its weight for one control period.

        Args:
            sole_rel: the commanded sole poses in the commanded waist frame (see
                :func:`commanded_heights`).
            estimator: the ``KinematicEstimator`` of this period (soles, waist pose, world).
            supporting: two booleans, whether each foot's sensor reads it loaded.
            dt_s: the control period (s).

        """
        heights = commanded_heights(sole_rel)
        for i in range(2):
            stance = 1 - i
            self.swinging[i] = bool(heights[i] > self.swing_height_m)
            # placed from lift-off until loaded: a foot commanded down that has not touched
            # yet keeps descending to the commanded pose on the floor, in the world
            placing = (self.swinging[i] or self.weight[i] > 0.0) and not supporting[i]
            if placing and supporting[stance]:
                self.target[i] = self._world_target(sole_rel, i, stance, estimator)
                self.placements += 1
                self.weight[i] = min(1.0, self.weight[i] + _rate(self.swing_blend_s, dt_s))
            elif not placing:
                # loaded (landed, or standing): the placement's offset fades out
                self.weight[i] = max(0.0, self.weight[i] - _rate(self.landing_release_s, dt_s))
            # placing with the stance foot off (flight): the target is held

    @staticmethod
    def _world_target(sole_rel, i: int, stance: int, estimator) -> tuple:
        """Return sole ``i``'s pose (m, rotation) in the estimated waist frame (step 2)."""
        ps, rs = sole_rel[stance]
        pi, ri = sole_rel[i]
        rel_p, rel_r = rs.T @ (pi - ps), rs.T @ ri
        floor = _rot_z(float(estimator.sole_yaw[stance]))
        origin = np.array([estimator.sole_position[stance][0],
                           estimator.sole_position[stance][1], 0.0])
        world_p = origin + floor @ rel_p
        world_p[2] = max(world_p[2], 0.0)  # never below the floor
        base_r = np.asarray(estimator.base_rotation)
        base_p = np.asarray(estimator.base_position)
        return base_r.T @ (world_p - base_p), base_r.T @ floor @ rel_r


def _rate(duration_s: float, dt_s: float) -> float:
    """Return the weight's change (-) per period for a ramp over ``duration_s`` (s)."""
    return 1.0 if duration_s <= 0.0 else dt_s / duration_s
