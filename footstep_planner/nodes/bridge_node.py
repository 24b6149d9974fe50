# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``hrp3l_bridge``: the hardware bridge between the planner and a motor driver.

A thin shell over :class:`footstep_planner.bridge.core.BridgeCore` (all decisions live
there and are unit-tested without ROS); this file only does parameters, QoS, timers,
services and message conversion (``msg_adapters``).

Subscribes: ``joint_trajectory`` (trajectory_msgs/JointTrajectory, RELIABLE depth 10),
``output_probe`` (sensor_msgs/TimeReference, the QoS of ``joint_trajectory``: the
planner's probes of its output delay, echoed at once on ``command_echo``) and
``external_force`` (geometry_msgs/WrenchStamped: ``wrench.force`` is the push force in N in
the ``frame_id`` world frame — its peak for ``push.profile: half_sine`` — and the push lasts
``push.duration_s`` (a parameter: the message has no duration field); header.frame_id must
be empty or ``frame_id``). Publishes with sensor-data QoS: ``joint_states``,
``lfsensor``/``rfsensor``, ``imu``, and for the robot's state estimator ``com_state``
(nav_msgs/Odometry, child frame ``com``) and ``zmp``; ``/diagnostics`` every
``diagnostics_period_s``; ``command_echo`` (sensor_msgs/TimeReference, RELIABLE depth 10:
``header.stamp`` = when an accepted trajectory (``source`` ``joint_trajectory``) or a probe
(``source`` ``output_probe``) was received, ``time_ref`` = its header stamp), so the planner
knows which command the robot followed when, and how late its messages arrive. Only when
the driver is a simulation with the simulator's truth (``ground_truth()``: MuJoCo):
``sim/ground_truth`` (nav_msgs/Odometry, RELIABLE depth 50, every
``1/ground_truth_rate_hz`` s on the control tick: ``base_link``'s true pose in ``frame_id``
and twist in ``base_link``), for judging runs only. Services:
``~/enable`` (std_srvs/SetBool: true arms, false disarms) and ``~/emergency_stop``
(std_srvs/Trigger: freeze, latched until disarm + arm).
"""
from __future__ import annotations

import gc
import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from footstep_planner.bridge.core import BridgeCore
from footstep_planner.bridge.drivers import DriverError, make_driver
from footstep_planner.bridge.params import BRIDGE_PARAMS, driver_kwargs, NODE_NAME, RUNTIME_MUTABLE
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.nodes.ros_params import declare_from_specs, validating_callback
from geometry_msgs.msg import PointStamped, WrenchStamped
import hrp3l_description as hrp
import msg_adapters as ma
from nav_msgs.msg import Odometry
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState, TimeReference
from std_srvs.srv import SetBool, Trigger
from trajectory_msgs.msg import JointTrajectory

#: the most sim/ground_truth messages owed after a stall (see ``_publish_truth``)
TRUTH_DEBT_MAX = 50.0


class Hrp3lBridgeNode(Node):
    """Driver <-> ROS at ``rate_hz``, under the bridge's safety state machine."""

    def __init__(self, **node_kwargs):
        # node_kwargs (e.g. context=, parameter_overrides=) go to rclpy's Node: for tests
        super().__init__(NODE_NAME, **node_kwargs)
        values = declare_from_specs(self, BRIDGE_PARAMS)
        self.frame_id = values['frame_id']
        driver = make_driver(values['driver'], **driver_kwargs(values))
        self.core = BridgeCore(driver, values, hrp.joint_limits())
        self.add_on_set_parameters_callback(validating_callback(BRIDGE_PARAMS, self._apply))

        # depth 10, not 1: every trajectory is validated in arrival order; with depth 1 a
        # malformed one arriving before the executor took a good one would replace it unseen
        self.create_subscription(JointTrajectory, 'joint_trajectory', self._on_trajectory,
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        # the probe takes the trajectories' QoS and executor, so it meets their delay
        self.create_subscription(TimeReference, 'output_probe', self._on_probe,
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.create_subscription(WrenchStamped, 'external_force', self._on_force,
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        sensor = qos_profile_sensor_data
        self._pub_joints = self.create_publisher(JointState, 'joint_states', sensor)
        self._pub_left = self.create_publisher(WrenchStamped, 'lfsensor', sensor)
        self._pub_right = self.create_publisher(WrenchStamped, 'rfsensor', sensor)
        self._pub_imu = self.create_publisher(Imu, 'imu', sensor)
        self._pub_com = self.create_publisher(Odometry, 'com_state', sensor)
        self._pub_zmp = self.create_publisher(PointStamped, 'zmp', sensor)
        self._pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self._pub_echo = self.create_publisher(
            TimeReference, 'command_echo',
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self._init_ground_truth(driver, values)
        self.create_service(SetBool, '~/enable', self._on_enable)
        self.create_service(Trigger, '~/emergency_stop', self._on_estop)

        self._msgs = ma.RobotStateMessages(driver.joint_names, self.frame_id)
        self._divider = values['state_divider']
        self._tick_count = 0
        self._clock = self.get_clock()
        self.create_timer(1.0 / values['rate_hz'], self._on_tick)
        self.create_timer(values['diagnostics_period_s'], self._on_diagnostics)
        gc.collect()
        gc.freeze()  # start-up objects are never scanned again: shorter collector pauses
        self.get_logger().info(f"bridge ready: driver '{values['driver']}', "
                               f"{values['rate_hz']:.0f} Hz, servos off until ~/enable")

    def _init_ground_truth(self, driver, values: dict) -> None:
        """Create the ``sim/ground_truth`` publisher if the driver has the simulator's truth."""
        truth = getattr(driver, 'ground_truth', None)
        self._truth = truth if callable(truth) else None
        self._truth_rate_hz = values['ground_truth_rate_hz']
        self._truth_credit = 1.0    # messages owed (the first tick publishes)
        self._truth_last_s = math.nan
        self._truth_msg = Odometry()
        self._pub_truth = None if self._truth is None else self.create_publisher(
            Odometry, 'sim/ground_truth',
            QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))

    def _now_s(self) -> float:
        return self._clock.now().nanoseconds * 1e-9

    # --- parameters -----------------------------------------------------------------------
    def _apply(self, changes: dict) -> None:
        fixed = [n for n in changes if n not in RUNTIME_MUTABLE
                 and changes[n] != self.core.params.get(n)]
        if fixed:
            raise ConfigurationError(f"{', '.join(fixed)}: read-only while the bridge runs "
                                     f"(changeable: {', '.join(RUNTIME_MUTABLE)})")
        self.core.params.update(changes)
        if 'watchdog_timeout_s' in changes:
            self.core.safety.watchdog_timeout_s = changes['watchdog_timeout_s']

    # --- inputs ---------------------------------------------------------------------------
    def _on_trajectory(self, msg: JointTrajectory) -> None:
        ok, reason = self.core.on_trajectory(msg, self._now_s())
        if ok:
            self._pub_echo.publish(ma.echo_to_time_reference(self.core.echo))
        else:
            self.get_logger().warning(f'joint_trajectory not followed: {reason}',
                                      throttle_duration_sec=1.0)

    def _on_probe(self, msg: TimeReference) -> None:
        echo, reason = self.core.on_probe(msg, self._now_s())
        if echo is not None:
            self._pub_echo.publish(ma.echo_to_time_reference(echo))
        else:
            self.get_logger().warning(f'output_probe not echoed: {reason}',
                                      throttle_duration_sec=1.0)

    def _on_force(self, msg: WrenchStamped) -> None:
        try:
            sample = ma.wrench_to_sample(msg)
        except ma.AdapterError as exc:
            self.get_logger().warning(f'external_force refused: {exc}')
            return
        if sample.frame_id not in ('', self.frame_id):
            self.get_logger().warning(f"external_force refused: frame '{sample.frame_id}' is "
                                      f"not the world frame '{self.frame_id}'")
            return
        ok, message = self.core.push(sample.force)
        log = self.get_logger().info if ok else self.get_logger().warning
        log(f'{message}: F = {sample.force.round(1).tolist()} N for '
            f"{self.core.params['push.duration_s']} s ({self.core.params['push.profile']})")

    def _on_enable(self, request, response):
        if request.data:
            response.success, response.message = self.core.arm(self._now_s())
        else:
            response.success, response.message = self.core.disarm()
        self.get_logger().info(f'~/enable {request.data}: {response.message}')
        return response

    def _on_estop(self, _request, response):
        response.success, response.message = self.core.emergency_stop()
        self.get_logger().warning(response.message)
        return response

    # --- the control period ---------------------------------------------------------------
    def _on_tick(self) -> None:
        t0 = time.perf_counter()
        now = self._now_s()
        core = self.core
        core.tick(now, measure=False)
        self._tick_count += 1
        if self._tick_count % self._divider == 0:
            self._publish_state(now)
        if self._truth is not None and self._pub_truth is not None:
            self._publish_truth(self._truth, self._pub_truth, now)
        core.stats.record(t0, time.perf_counter() - t0)

    def _publish_state(self, now: float) -> None:
        core = self.core
        msgs = self._msgs
        try:
            joints, left, right, imu, com, zmp = core.state_samples(now)
            self._pub_joints.publish(msgs.joint_state(joints))
            self._pub_left.publish(msgs.wrench(left))
            self._pub_right.publish(msgs.wrench(right))
            self._pub_imu.publish(msgs.imu(imu))
            if com is not None:
                self._pub_com.publish(msgs.com_state(com))
                self._pub_zmp.publish(msgs.zmp(zmp))
        except ma.AdapterError as exc:  # a diverged simulation: report, never crash
            core.driver_error = f'state not published: {exc}'

    def _publish_truth(self, truth, publisher, now: float) -> None:
        """
        Publish the simulator's truth stamped ``now`` (s) when one is owed at its rate.

        Each tick owes ``elapsed * ground_truth_rate_hz`` more messages; one is sent when
        a whole one is owed, never more than one a tick (the truth changes only at ticks).
        The rate is then the parameter's, or every tick's when the ticks come slower. A
        debt of up to ``TRUTH_DEBT_MAX`` is kept: a loaded machine's bridge ticks in bursts
        between stalls of 10-50 ms, and the burst's ticks then carry the stall's share (a
        fixed grid of due times would skip every other tick near the period).
        """
        elapsed = now - self._truth_last_s
        self._truth_last_s = now
        if elapsed == elapsed and elapsed > 0.0:   # not the first tick (NaN), no clock step
            self._truth_credit = min(self._truth_credit + elapsed * self._truth_rate_hz,
                                     TRUTH_DEBT_MAX)
        if self._truth_credit < 1.0:
            return
        self._truth_credit -= 1.0
        try:
            msg = ma.fill_ground_truth_odometry(self._truth_msg, truth(), now, self.frame_id)
        except ma.AdapterError as exc:  # a diverged simulation: report, never crash
            self.core.driver_error = f'ground truth not published: {exc}'
            return
        publisher.publish(msg)

    def _on_diagnostics(self) -> None:
        now = self._now_s()
        self._pub_diag.publish(ma.diagnostics_to_msg(now, self.core.diagnostics(now),
                                                     hardware_id='hrp3l'))

    def destroy_node(self):
        try:
            self.core.driver.close()  # servos off whatever happens
        finally:
            super().destroy_node()


def main(args=None) -> int:
    """
    Run the bridge until SIGINT or SIGTERM: exit code 0 (1 for a bad parameter or driver).

    The signals are ours, not rclpy's, and only end the spin (``footstep_planner.nodes.
    shutdown``): a signal during construction is noted, the driver, once made, is closed by
    ``destroy_node``, and the bridge then stops without spinning.
    """
    from footstep_planner.nodes.shutdown import init_ros, spin_until_stopped
    node = stop = None
    status = 0
    try:
        stop = init_ros(args)
        node = Hrp3lBridgeNode()
        spin_until_stopped(node, stop)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ConfigurationError, DriverError) as exc:
        print(f'{NODE_NAME}: {exc}', file=sys.stderr)
        status = 1
    finally:
        if stop is not None:
            stop.stopping()  # nothing interrupts the clean-up
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == '__main__':
    sys.exit(main())
