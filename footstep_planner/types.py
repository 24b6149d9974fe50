# Copyright 2026 footstep_planner developers  # noqa: A005 (see the comment below)
# SPDX-License-Identifier: Apache-2.0
"""
Our own data types: plain dataclasses of numpy arrays in SI units.

They cross every boundary (planner, whole body, nodes, bags); ROS messages never do
(``msg_adapters`` converts). World frame: the planner's fixed frame (``odom`` by default),
x forward, y left, z up (REP-103). Soles: ``l_sole`` / ``r_sole`` (REP-120).
"""
# A005 (a module shadowing the standard library's ``types``): this module is only ever
# imported by its absolute name, footstep_planner.types, so it never hides the standard one;
# renaming it would touch most of the package. flake8 reports A005 on the file's first line
# and the project takes ament_flake8's configuration as it is, hence the noqa on line 1.
from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

#: LIPM discretisations of the core: 'euler' = the paper's eq. 5, 'exact' = zero-order hold
DISCRETIZATIONS = ('euler', 'exact')


@dataclass(frozen=True)
class Footstep:
    """
    One planned landing: side, sole position, landing time and heading.

    ``side`` 'left'/'right', sole position ``x``, ``y`` (m, world), landing time
    ``t_land_s`` (s, same clock as the planner state), heading ``yaw_rad`` (rad about z,
    0 for the recovery steps; last, so positional construction stays valid).
    """

    side: str
    x: float
    y: float
    t_land_s: float
    yaw_rad: float = 0.0


@dataclass
class RecoveryPlan:
    """
    What the footstep optimizer decides (paper section IV).

    Arrays have N samples spaced ``dt_s``; sample k is at time ``t0_s + k dt_s``.
    ``zmp_ref``, ``com`` (m) and ``com_vel`` (m/s) are (N, 2) world x, y;
    ``left_sole`` / ``right_sole`` (N, 3) sole positions (m) including swing height;
    ``left_contact`` / ``right_contact`` (N,) bool. ``cost`` is the peak COM-to-foot
    relative acceleration (m/s^2) plus penalties; ``evaluations`` counts cost evaluations.
    ``lift_off_s`` (s): when the foot already in the air at ``t0_s`` left the floor, NaN
    when none was (or it is not known).
    ``left_yaw_rad`` / ``right_yaw_rad`` / ``body_yaw_rad`` (N,) rad: the soles' and the
    waist's yaw about z (a walking pattern's); None means 0 (flat, axis-aligned).
    """

    t0_s: float
    dt_s: float
    com_height_m: float
    footsteps: tuple
    zmp_ref: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    left_sole: np.ndarray
    right_sole: np.ndarray
    left_contact: np.ndarray
    right_contact: np.ndarray
    cost: float
    evaluations: int
    feasible: bool
    reason: str = ''
    params: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lift_off_s: float = math.nan
    left_yaw_rad: np.ndarray | None = None
    right_yaw_rad: np.ndarray | None = None
    body_yaw_rad: np.ndarray | None = None

    @property
    def n_samples(self) -> int:
        return int(self.zmp_ref.shape[0])

    @property
    def times_s(self) -> np.ndarray:
        return self.t0_s + self.dt_s * np.arange(self.n_samples)


@dataclass
class JointPlan:
    """
    Whole-body joint trajectory for the 12 leg joints (paper section III-B).

    ``positions`` (M, 12) rad and ``velocities`` (M, 12) rad/s at ``t0_s + k dt_s``, columns
    in ``joint_names`` order. ``zmp_multilink`` (M, 2) m is the multi-link model's ZMP of the
    trajectory, ``zmp_error_m`` its worst distance from the planned ZMP, ``ilc_iterations``
    the ZMP-correction iterations run and ``converged`` whether the tolerance was met.
    """

    t0_s: float
    dt_s: float
    joint_names: tuple
    positions: np.ndarray
    velocities: np.ndarray
    zmp_multilink: np.ndarray
    zmp_error_m: float
    ilc_iterations: int
    converged: bool
    feasible: bool
    reason: str = ''

    @property
    def n_frames(self) -> int:
        return int(self.positions.shape[0])


@dataclass
class ComState:
    """
    COM estimate at ``stamp_s`` (s): position (3,) m and velocity (3,) m/s, world frame.

    From ``nav_msgs/Odometry``, child frame ``com``.
    """

    stamp_s: float
    position: np.ndarray
    velocity: np.ndarray


@dataclass
class BaseTruth:
    """
    The simulator's state of ``base_link``, world frame (REP-103).

    ``stamp_s`` (s); ``position`` (3,) m; ``orientation_xyzw`` (4,) unit quaternion;
    ``linear_velocity`` (3,) m/s and ``angular_velocity`` (3,) rad/s, both expressed in the
    world frame. From ``sim/ground_truth`` (``msg_adapters.ground_truth``): for judging a
    run only, never read by the planner or the robot side.
    """

    stamp_s: float
    position: np.ndarray
    orientation_xyzw: np.ndarray
    linear_velocity: np.ndarray
    angular_velocity: np.ndarray

    def rotation(self) -> np.ndarray:
        """Return the rotation matrix (3, 3) of ``base_link`` in the world."""
        return quat_xyzw_to_matrix(self.orientation_xyzw)


def quat_xyzw_to_matrix(q) -> np.ndarray:
    """Return the rotation matrix (3, 3) of a unit quaternion ``(x, y, z, w)``."""
    x, y, z, w = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@dataclass
class ZmpSample:
    """Measured ZMP (3,) m in the world frame at ``stamp_s``."""

    stamp_s: float
    position: np.ndarray


@dataclass
class WrenchSample:
    """Force (3,) N and torque (3,) N m in ``frame_id`` at ``stamp_s``."""

    stamp_s: float
    frame_id: str
    force: np.ndarray
    torque: np.ndarray


@dataclass
class JointStateSample:
    """Joint positions (rad) and velocities (rad/s) by name at ``stamp_s``."""

    stamp_s: float
    names: tuple
    positions: np.ndarray
    velocities: np.ndarray


@dataclass
class ImuSample:
    """
    IMU sample at ``stamp_s`` (s) in ``frame_id``.

    Orientation quaternion (x, y, z, w), angular velocity (3,) rad/s, linear acceleration
    (3,) m/s^2.
    """

    stamp_s: float
    frame_id: str
    orientation_xyzw: np.ndarray
    angular_velocity: np.ndarray
    linear_acceleration: np.ndarray


#: what a command echo answers (its ``source``): a joint trajectory the bridge took, or an
#: output probe it echoed at once
ECHO_TRAJECTORY, ECHO_PROBE = 'joint_trajectory', 'output_probe'
ECHO_SOURCES = (ECHO_TRAJECTORY, ECHO_PROBE)


@dataclass
class CommandEcho:
    """
    What the bridge received: which joint trajectory it follows since when, or a probe.

    At ``stamp_s`` (s, bridge clock) it started following the joint trajectory whose header
    stamp is ``trajectory_stamp_s`` (s; the plan's identity, shared by every window of one
    plan), or, with ``source`` ``ECHO_PROBE``, it received the output probe stamped
    ``trajectory_stamp_s``. Sent on ``command_echo`` as a ``sensor_msgs/TimeReference``
    (``header.stamp`` = ``stamp_s``, ``time_ref`` = ``trajectory_stamp_s``, ``source`` =
    ``source``), so the planner can tell which command the robot executed when a sample
    was taken, and how late its messages arrive.
    """

    stamp_s: float
    trajectory_stamp_s: float
    source: str = ECHO_TRAJECTORY


@dataclass
class OutputProbe:
    """
    A probe of the output delay, published at ``stamp_s`` (s, robot clock).

    The planner sends it on ``output_probe``, through the transport its trajectories take,
    and the bridge echoes it at once. Why: the first trajectory goes out only after a push,
    too late to learn the delay it will meet from its own echo. Sent as a
    ``sensor_msgs/TimeReference`` (``header.stamp`` = ``time_ref`` = ``stamp_s``,
    ``source`` = ``ECHO_PROBE``).
    """

    stamp_s: float


@dataclass
class DecisionRecord:
    """
    A replan as the planner took it: the sample it started from and when the plan acts.

    From the COM sample stamped ``sample_stamp_s``, a plan dated ``act_time_s`` (when its
    first point acts; both s, robot clock); ``what`` says why and whether it was adopted.
    Published on ``planner_decision`` as a ``sensor_msgs/TimeReference`` (``header.stamp``
    = act time, ``time_ref`` = sample stamp, ``source`` = what), so a replay of the
    recording dates its plans as live.
    """

    sample_stamp_s: float
    act_time_s: float
    what: str = ''
