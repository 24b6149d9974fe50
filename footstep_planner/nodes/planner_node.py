# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``planner_node``: the footstep planner on a 1 ms timer (node name ``footstep_planner``).

A thin shell over ``footstep_planner.runtime.planner_runtime.PlannerRuntime``: it declares
parameters, takes its inputs, and publishes what the tick returns.

Inputs are polled, not dispatched: the subscriptions sit on a helper node that no executor
spins (``<name>_inputs``, topic names resolved and remapped by this node), and each tick
drains them as serialised bytes, decoded by ``msg_adapters.planner_inputs``. The executor
then only runs the timer: five 1 kHz input streams dispatched one callback each are more
than a loaded core can serve in time (the design note).

Subscribes (best effort, history ``INPUT_DEPTH``): ``com_state`` (nav_msgs/Odometry),
``zmp`` (geometry_msgs/PointStamped), ``lfsensor``/``rfsensor`` (geometry_msgs/WrenchStamped),
``joint_states`` (sensor_msgs/JointState), and (reliable) the bridge's ``command_echo``
(sensor_msgs/TimeReference). Walking commands (reliable depth 10, dispatched by the
executor: a few messages a second): ``cmd_vel`` (geometry_msgs/Twist: forward, lateral m/s,
yaw rate rad/s; a zero Twist stops; a walk it started stops when no Twist has come for
``node.cmd_vel_timeout_s``) and ``footstep_goal`` (nav_msgs/Path of sole poses, each
pose's ``frame_id`` naming the foot; taken from standing, an empty Path stops).
Publishes: ``joint_trajectory`` (trajectory_msgs/JointTrajectory,
RELIABLE depth 1), ``output_probe`` (sensor_msgs/TimeReference, the QoS of
``joint_trajectory``, every ``node.probe_period_s``: the bridge echoes it on
``command_echo``, which measures the output delay before any trajectory is sent),
``planned_com``/``planned_zmp``/``planned_footsteps`` (nav_msgs/Path),
``planned_footstep_markers`` (visualization_msgs/MarkerArray), ``planner_decision``
(sensor_msgs/TimeReference, one per replan: ``header.stamp`` = act time, ``time_ref`` = the
sample planned from), ``/diagnostics`` (the tick's status, and ``footstep_planner:
walking``: the walk, its commands and how far the measured DCM strayed from the commanded
motion). All names are remappable.
"""
from __future__ import annotations

import contextlib
import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.nodes.ros_params import declare_from_specs, validating_callback
from footstep_planner.runtime.collector import TickCollector
from footstep_planner.runtime.planner_runtime import all_param_specs, PlannerRuntime
from footstep_planner.walking.horizon import WALKING
from geometry_msgs.msg import Twist
import msg_adapters as ma
from msg_adapters.planner_inputs import InputDecoder, OPTIONAL_INPUTS, PLANNER_INPUTS
from nav_msgs.msg import Path
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import TimeReference
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import MarkerArray

#: samples kept per input between two drains: 50 ms at 1 kHz; older ones are dropped by DDS
#: (a backlog of stale samples is worse than none: node.max_input_age_s refuses them anyway)
INPUT_DEPTH = 50
INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=INPUT_DEPTH,
                       reliability=qos_profile_sensor_data.reliability,
                       durability=qos_profile_sensor_data.durability)
ECHO_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
OUTPUTS = {
    'joint_trajectory': JointTrajectory, 'planned_com': Path, 'planned_zmp': Path,
    'planned_footsteps': Path, 'planned_footstep_markers': MarkerArray,
    '/diagnostics': DiagnosticArray, 'planner_decision': TimeReference,
    'output_probe': TimeReference,
}
#: outputs that must meet the delay of the trajectories: their QoS
COMMAND_OUTPUTS = ('joint_trajectory', 'output_probe')
#: the walking commands' QoS: every command counts (a lost stop must not be the last one)
COMMAND_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


class PolledInputs:
    """
    The planner's input subscriptions on a helper node no executor spins.

    Each tick drains them as serialised bytes (see the module docstring).

    Args:
        node: the planner node (its name, namespace and remappings name the topics).
        qos: QoS of the sensor inputs.
        echo_qos: QoS of the command echo.

    """

    def __init__(self, node: Node, qos: QoSProfile, echo_qos: QoSProfile):
        self._node = rclpy.create_node(
            f'{node.get_name()}_inputs', namespace=node.get_namespace(), context=node.context,
            use_global_arguments=False, enable_rosout=False, start_parameter_services=False)
        self._subs = []
        for role, (msg_type, _) in PLANNER_INPUTS.items():
            topic = node.resolve_topic_name(role)
            sub = self._node.create_subscription(
                msg_type, topic, lambda _msg: None,
                echo_qos if role in OPTIONAL_INPUTS else qos, raw=True)
            self._subs.append((role, sub, InputDecoder(role)))

    def drain(self, runtime, now_s: float):
        """
        Hand every waiting sample to ``runtime``, received at ``now_s`` (s).

        Yields ``(role, problem)`` for each one refused.
        """
        for role, sub, decode in self._subs:
            while True:
                taken = sub.handle.take_message(sub.msg_type, True)
                if taken is None:
                    break
                try:
                    sample = decode(taken[0])
                except ma.AdapterError as exc:
                    runtime.reject(role, str(exc))
                    yield role, str(exc)
                    continue
                if not runtime.on_input(role, sample, now_s):
                    yield role, runtime.last_rejection

    def destroy(self) -> None:
        self._node.destroy_node()


class WalkingCommands:
    """
    ``cmd_vel`` and ``footstep_goal`` -> the runtime's walking requests, and their timeout.

    The messages are converted by ``msg_adapters.walking_commands``; a malformed one is
    refused (counted by the runtime's ``reject`` under its role; the node logs it). A walk
    started by ``cmd_vel`` belongs to the Twist stream: when none has come for
    ``timeout_s`` it stops (the next free step closes the feet), so a lost teleoperation
    link does not leave the robot walking. A goal-list walk ends by itself: no timeout.
    Figures for ``footstep_planner: walking`` in ``/diagnostics`` are kept here too.

    Args:
        timeout_s: ``node.cmd_vel_timeout_s`` (s).
        frame_id: the planner's world frame (a goal Path must be in it).

    """

    def __init__(self, timeout_s: float, frame_id: str):
        self.timeout_s = float(timeout_s)
        self.frame_id = frame_id
        self.last_twist_s = -math.inf   # when the last valid Twist came (s, planner clock)
        self.by_twist = False           # the walk running or requested follows cmd_vel
        self.command = (0.0, 0.0, 0.0)  # the last Twist's (vx m/s, vy m/s, yaw rate rad/s)
        self.twists = self.goal_lists = self.timeouts = 0
        self._timeouts_reported = 0
        self.dcm_deviation_max_m = 0.0  # DCM to the commanded motion, since the last report

    def on_twist(self, runtime, msg: Twist, now_s: float) -> str:
        """Take a ``cmd_vel`` received at ``now_s`` (s); return '' or why it was refused."""
        try:
            cmd = ma.twist_to_velocity_command(msg)
        except ma.AdapterError as exc:
            runtime.reject('cmd_vel', str(exc))
            return str(exc)
        self.twists += 1
        self.last_twist_s, self.command = now_s, cmd
        if ma.is_stop(cmd):
            self.by_twist = False
            runtime.stop_walking()
        elif runtime.walking and runtime.walker.mode == WALKING:
            self.by_twist = True
            runtime.set_walking_command(cmd)   # acts from the next landing on
        else:  # standing or closing the feet: walks once the robot stands
            self.by_twist = True
            runtime.start_walking(cmd)
        return ''

    def on_goal(self, runtime, msg: Path) -> str:
        """Take a ``footstep_goal``; return '' or why it was refused."""
        try:
            goals = ma.path_to_sole_goals(msg, self.frame_id)
        except ma.AdapterError as exc:
            runtime.reject('footstep_goal', str(exc))
            return str(exc)
        if not goals:
            self.by_twist = False
            runtime.stop_walking()
        elif runtime.walking:
            reason = 'footstep_goal: a goal list is taken from standing only (stop first)'
            runtime.reject('footstep_goal', reason)
            return reason
        else:
            self.by_twist = False
            runtime.start_walking(goals=goals)
        self.goal_lists += 1
        return ''

    def check(self, runtime, now_s: float) -> str:
        """Each tick: stop a Twist walk whose stream ended; return '' or the stop's reason."""
        trigger = runtime.planner.trigger
        if runtime.walking and trigger.following:
            self.dcm_deviation_max_m = max(self.dcm_deviation_max_m, trigger.last_deviation_m)
        silent_s = now_s - self.last_twist_s
        if not self.by_twist or silent_s <= self.timeout_s:
            return ''
        self.by_twist = False
        self.timeouts += 1
        runtime.stop_walking()
        return (f'cmd_vel: none for {silent_s:.3f} s > node.cmd_vel_timeout_s = '
                f'{self.timeout_s} s: stopping the walk')

    def status(self, runtime, now_s: float) -> tuple:
        """Return ``footstep_planner: walking`` as ``(name, level, message, values)``."""
        vx, vy, wz = self.command
        age_s = now_s - self.last_twist_s if math.isfinite(self.last_twist_s) else -1.0
        values = {'walking': str(runtime.walking).lower(), 'mode': runtime.walker.mode,
                  'regenerations': str(runtime.walking_regenerations),
                  'follows_cmd_vel': str(self.by_twist).lower(),
                  'cmd_vel_received': str(self.twists), 'cmd_vel_age_s': f'{age_s:.3f}',
                  'cmd_vel_timeouts': str(self.timeouts),
                  'command_vx_mps': f'{vx:.4f}', 'command_vy_mps': f'{vy:.4f}',
                  'command_yaw_rate_radps': f'{wz:.4f}',
                  'footstep_goals_received': str(self.goal_lists),
                  'rejected_cmd_vel': str(runtime.rejected.get('cmd_vel', 0)),
                  'rejected_footstep_goal': str(runtime.rejected.get('footstep_goal', 0)),
                  'dcm_to_command_max_mm': f'{self.dcm_deviation_max_m * 1e3:.2f}'}
        self.dcm_deviation_max_m = 0.0
        level, message = ma.OK, 'walking' if runtime.walking else 'standing'
        if self.timeouts > self._timeouts_reported:
            level, message = ma.WARN, 'cmd_vel timed out: walk stopped'
        self._timeouts_reported = self.timeouts
        return 'footstep_planner: walking', level, message, values


class FootstepPlannerNode(Node):
    """Inputs -> PlannerRuntime.tick every ``node.tick_period_s`` -> publications."""

    def __init__(self, warm_up_guard=contextlib.nullcontext):
        # warm_up_guard(): the context the warm-up runs in (main: a stop signal may end it)
        super().__init__('footstep_planner')
        self._specs = all_param_specs()
        self._values = declare_from_specs(self, self._specs)
        self.runtime = PlannerRuntime(self._values)
        t0 = time.perf_counter()
        with warm_up_guard():
            self.runtime.warm_up()  # compile every hot path before the first tick
        self.get_logger().info(f'warm-up done in {time.perf_counter() - t0:.2f} s')
        self.add_on_set_parameters_callback(validating_callback(self._specs, self._apply))

        self._inputs = PolledInputs(self, INPUT_QOS, ECHO_QOS)
        reliable = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
        self._pubs = {topic: self.create_publisher(OUTPUTS[topic], topic, reliable)
                      for topic in COMMAND_OUTPUTS}
        for topic, msg_type in OUTPUTS.items():
            if topic not in self._pubs:
                self._pubs[topic] = self.create_publisher(msg_type, topic, 10)
        self._walking = WalkingCommands(self._values['node.cmd_vel_timeout_s'],
                                        self._values['node.frame_id'])
        self.create_subscription(Twist, 'cmd_vel', self._on_cmd_vel, COMMAND_QOS)
        self.create_subscription(Path, 'footstep_goal', self._on_footstep_goal, COMMAND_QOS)
        self._timer = self.create_timer(self._values['node.tick_period_s'], self._on_tick)
        self._collector = TickCollector(period_s=1.0)  # young objects collected at 1 Hz
        self._collector.start()
        self.get_logger().info('footstep planner active')

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_cmd_vel(self, msg: Twist) -> None:
        problem = self._walking.on_twist(self.runtime, msg, self._now_s())
        if problem:
            self.get_logger().warning(f'rejected cmd_vel: {problem}', throttle_duration_sec=1.0)

    def _on_footstep_goal(self, msg: Path) -> None:
        problem = self._walking.on_goal(self.runtime, msg)
        if problem:
            self.get_logger().warning(f'rejected footstep_goal: {problem}')
        else:
            self.get_logger().info(f'footstep_goal: {len(msg.poses)} sole poses'
                                   if msg.poses else 'footstep_goal: empty, stopping')

    def _on_tick(self):
        t0 = time.perf_counter()
        now_s = self._now_s()
        for role, problem in self._inputs.drain(self.runtime, now_s):
            self.get_logger().warning(f'rejected {role}: {problem}', throttle_duration_sec=1.0)
        stopped = self._walking.check(self.runtime, now_s)
        if stopped:
            self.get_logger().warning(stopped)
        try:
            result = self.runtime.tick(now_s)
        except Exception as exc:  # noqa: BLE001 -- a bug must not stop the 1 ms loop
            # nothing of this tick is published: the bridge holds or follows what it has
            self.get_logger().error(f'tick failed, nothing published: '
                                    f'{type(exc).__name__}: {exc}', throttle_duration_sec=1.0)
            return
        for topic, msg in result.outputs:
            if topic == '/diagnostics':  # the walk's status beside the tick's
                msg.status.extend(ma.diagnostics_to_msg(
                    now_s, [self._walking.status(self.runtime, now_s)]).status)
            self._pubs[topic].publish(msg)
        if result.events:  # decisions: a replan, a walking plan, an infeasible window
            self._log_events(result)
        # the callback's own I/O (draining, publishing) beside the tick's work: a RELIABLE
        # publisher can block while a subscriber does not acknowledge
        self.runtime.io_stats.record(time.perf_counter() - t0 - result.duration_s)
        self._collector.after_tick(now_s)

    def _log_events(self, result) -> None:
        """Log the tick's decisions (a few a second while walking; after the publishing)."""
        text = '; '.join(result.events)
        if result.replanned:
            trigger = self.runtime.planner.trigger
            text += f' (DCM to the command {trigger.last_deviation_m * 1e3:.1f} mm)'
        self.get_logger().info(text)

    def destroy_node(self):
        self._inputs.destroy()
        super().destroy_node()

    def _apply(self, changes: dict) -> None:
        """Rebuild the runtime with the new values (refused as a whole if any is invalid)."""
        if not changes:
            return
        values = dict(self._values, **changes)
        runtime = PlannerRuntime(values)  # raises ConfigurationError for cross-checks
        runtime.warm_up()
        runtime.adopt_inputs(self.runtime)
        self.runtime, self._values = runtime, values
        self._walking.timeout_s = values['node.cmd_vel_timeout_s']
        self.get_logger().info(f'parameters changed: {", ".join(sorted(changes))}')


def main(args=None):
    """
    Run the node until SIGINT or SIGTERM (exit code 0; 2 for a bad parameter).

    The signals are ours, not rclpy's, and only end the spin (``footstep_planner.nodes.
    shutdown``), except during the warm-up (seconds of numba and numpy), which they interrupt.
    """
    from footstep_planner.nodes.shutdown import init_ros, spin_until_stopped
    node = stop = None
    try:
        stop = init_ros(args)
        node = FootstepPlannerNode(warm_up_guard=stop.interruptible)
        spin_until_stopped(node, stop)
    except ConfigurationError as exc:
        print(f'footstep_planner: bad parameter: {exc}', file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if stop is not None:
            stop.stopping()  # nothing interrupts the clean-up
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
