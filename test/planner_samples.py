# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Test helper: planner inputs of a standing (or pushed) HRP3L-JSK, fed straight to a runtime."""
from footstep_planner.types import ComState, JointStateSample, WrenchSample, ZmpSample
import hrp3l_description as hrp
import numpy as np

#: standard gravity (m/s^2): the soles share the robot's weight
GRAVITY_MPS2 = 9.80665
#: COM height of the standing robot (m)
COM_HEIGHT_M = 0.62


def standing_inputs(runtime, now_s: float, com_xy=(0.0, 0.0), com_vel_xy=(0.0, 0.0)) -> None:
    """
    Feed one sample of every planner input, all stamped ``now_s`` (s).

    Args:
        runtime: the ``PlannerRuntime`` (or anything with its ``on_input``).
        now_s: stamp and arrival time of every sample (s).
        com_xy: COM position (m, world); off the origin it is a pushed state.
        com_vel_xy: COM velocity (m/s, world).

    """
    weight_n = hrp.TOTAL_MASS_KG * GRAVITY_MPS2
    runtime.on_input('com_state', ComState(now_s, np.array([*com_xy, COM_HEIGHT_M]),
                                           np.array([*com_vel_xy, 0.0])), now_s)
    runtime.on_input('zmp', ZmpSample(now_s, np.zeros(3)), now_s)
    for role, frame in (('lfsensor', 'lfsensor'), ('rfsensor', 'rfsensor')):
        runtime.on_input(role, WrenchSample(now_s, frame, np.array([0.0, 0.0, weight_n / 2]),
                                            np.zeros(3)), now_s)
    runtime.on_input('joint_states', JointStateSample(now_s, hrp.JOINT_NAMES,
                                                      hrp.standing_leg_angles(),
                                                      np.zeros(12)), now_s)
