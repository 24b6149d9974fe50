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
(sensor_msgs/TimeReference). Publishes: ``joint_trajectory`` (trajectory_msgs/JointTrajectory,
RELIABLE depth 1), ``output_probe`` (sensor_msgs/TimeReference, the QoS of
``joint_trajectory``, every ``node.probe_period_s``: the bridge echoes it on
``command_echo``, which measures the output delay before any trajectory is sent),
``planned_com``/``planned_zmp``/``planned_footsteps`` (nav_msgs/Path),
``planned_footstep_markers`` (visualization_msgs/MarkerArray), ``planner_decision``
(sensor_msgs/TimeReference, one per replan: ``header.stamp`` = act time, ``time_ref`` = the
sample planned from), ``/diagnostics``. All names are remappable.
"""
from __future__ import annotations

import contextlib
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.nodes.ros_params import declare_from_specs, validating_callback
from footstep_planner.runtime.collector import TickCollector
from footstep_planner.runtime.planner_runtime import all_param_specs, PlannerRuntime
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
        self._timer = self.create_timer(self._values['node.tick_period_s'], self._on_tick)
        self._collector = TickCollector(period_s=1.0)  # young objects collected at 1 Hz
        self._collector.start()
        self.get_logger().info('footstep planner active')

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_tick(self):
        t0 = time.perf_counter()
        now_s = self._now_s()
        for role, problem in self._inputs.drain(self.runtime, now_s):
            self.get_logger().warning(f'rejected {role}: {problem}', throttle_duration_sec=1.0)
        try:
            result = self.runtime.tick(now_s)
        except Exception as exc:  # noqa: BLE001 -- a bug must not stop the 1 ms loop
            # nothing of this tick is published: the bridge holds or follows what it has
            self.get_logger().error(f'tick failed, nothing published: '
                                    f'{type(exc).__name__}: {exc}', throttle_duration_sec=1.0)
            return
        for topic, msg in result.outputs:
            self._pubs[topic].publish(msg)
        # the callback's own I/O (draining, publishing) beside the tick's work: a RELIABLE
        # publisher can block while a subscriber does not acknowledge
        self.runtime.io_stats.record(time.perf_counter() - t0 - result.duration_s)
        self._collector.after_tick(now_s)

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
