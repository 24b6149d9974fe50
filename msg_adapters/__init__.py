# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
msg_adapters: the only code that knows ROS message types.

Converts measurements (Odometry, PointStamped, WrenchStamped, JointState, Imu) into
``footstep_planner.types`` and back, plans into JointTrajectory / Path / MarkerArray, and
node health into DiagnosticArray, walking commands (``cmd_vel`` Twist, ``footstep_goal``
Path) into plain tuples, and a simulator's ground truth of the waist into
Odometry (``sim/ground_truth``, for judging only). Everything raises :class:`AdapterError` (an
``InputError``) on non-finite or inconsistent data. No ``rclpy.init`` is needed.
"""
from msg_adapters.diagnostics import (diagnostics_from_msg, diagnostics_to_msg, ERROR,
                                      format_value, OK, STALE, WARN, worst_level)
from msg_adapters.errors import AdapterError
from msg_adapters.ground_truth import (fill_ground_truth_odometry, ground_truth_to_odometry,
                                       odometry_to_base_truth)
from msg_adapters.inputs import (com_state_to_odometry, decision_to_time_reference,
                                 echo_to_time_reference, imu_sample_to_msg, imu_to_sample,
                                 joint_state_sample_to_msg, joint_state_to_sample,
                                 odometry_to_com_state, point_to_zmp, probe_to_time_reference,
                                 time_reference_to_decision, time_reference_to_echo,
                                 time_reference_to_probe, wrench_sample_to_msg, wrench_to_sample,
                                 zmp_to_point)
from msg_adapters.markers import footsteps_to_markers
from msg_adapters.paths import (footsteps_to_path, path_to_arrays, path_to_footsteps,
                                plan_path_pieces, plan_to_com_path, plan_to_zmp_path, SOLE_FRAMES)
from msg_adapters.robot_state import RobotStateMessages
from msg_adapters.stamps import duration_to_s, s_to_duration, s_to_time, time_to_s
from msg_adapters.trajectory import (joint_plan_to_trajectory, trajectory_to_arrays,
                                     TrajectoryArrays, TrajectoryBuilder)
from msg_adapters.walking_commands import (is_stop, path_to_sole_goals, quaternion_to_yaw,
                                           twist_to_velocity_command)

__all__ = [
    'AdapterError', 'OK', 'WARN', 'ERROR', 'STALE',
    'diagnostics_to_msg', 'diagnostics_from_msg', 'format_value', 'worst_level',
    'odometry_to_com_state', 'com_state_to_odometry', 'point_to_zmp', 'zmp_to_point',
    'wrench_to_sample', 'wrench_sample_to_msg', 'joint_state_to_sample',
    'joint_state_sample_to_msg', 'imu_to_sample', 'imu_sample_to_msg',
    'time_reference_to_echo', 'echo_to_time_reference', 'decision_to_time_reference',
    'time_reference_to_decision', 'probe_to_time_reference', 'time_reference_to_probe',
    'footsteps_to_markers', 'SOLE_FRAMES', 'footsteps_to_path', 'path_to_footsteps',
    'path_to_arrays', 'plan_path_pieces', 'plan_to_com_path', 'plan_to_zmp_path',
    'RobotStateMessages', 'time_to_s', 's_to_time', 'duration_to_s', 's_to_duration',
    'TrajectoryArrays', 'TrajectoryBuilder', 'joint_plan_to_trajectory', 'trajectory_to_arrays',
    'fill_ground_truth_odometry', 'ground_truth_to_odometry', 'odometry_to_base_truth',
    'twist_to_velocity_command', 'is_stop', 'path_to_sole_goals', 'quaternion_to_yaw',
]
