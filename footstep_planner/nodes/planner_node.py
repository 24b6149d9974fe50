"""``planner_node``: the footstep planner on a 1 ms timer (node name ``footstep_planner``).

A thin shell over ``footstep_planner.runtime.PlannerRuntime``: it declares parameters,
converts messages with ``msg_adapters`` and publishes what the tick returns.

Subscribes (sensor-data QoS, history 100: ``INPUT_QOS``): ``com_state``
(nav_msgs/Odometry), ``zmp`` (geometry_msgs/PointStamped), ``lfsensor``/``rfsensor``
(geometry_msgs/WrenchStamped), ``joint_states`` (sensor_msgs/JointState). Publishes:
``joint_trajectory`` (trajectory_msgs/JointTrajectory, RELIABLE depth 1),
``planned_com``/``planned_zmp``/``planned_footsteps`` (nav_msgs/Path),
``planned_footstep_markers`` (visualization_msgs/MarkerArray), ``/diagnostics``. All names are
remappable.
"""
from __future__ import annotations

import gc
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry, Path
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import MarkerArray

import msg_adapters as ma
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.nodes.ros_params import declare_from_specs, validating_callback
from footstep_planner.runtime import PlannerRuntime, all_param_specs

#: sensor-data QoS (best effort, volatile) with a history of 100 samples instead of 5: the
#: trigger judges every COM sample (runtime._judge), and at 1 kHz a depth of 5 loses samples
#: whenever this process is descheduled for more than 5 ms (measured on a loaded 2-core
#: machine: the live planner then missed the sample that crossed the body-shift threshold,
#: triggered one sample later than a replay of its own recording, and planned otherwise)
INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                       reliability=qos_profile_sensor_data.reliability,
                       durability=qos_profile_sensor_data.durability)
INPUTS = {  # role -> (message type, converter to our types)
    'com_state': (Odometry, ma.odometry_to_com_state),
    'zmp': (PointStamped, ma.point_to_zmp),
    'lfsensor': (WrenchStamped, ma.wrench_to_sample),
    'rfsensor': (WrenchStamped, ma.wrench_to_sample),
    'joint_states': (JointState, ma.joint_state_to_sample),
}
OUTPUTS = {
    'joint_trajectory': JointTrajectory, 'planned_com': Path, 'planned_zmp': Path,
    'planned_footsteps': Path, 'planned_footstep_markers': MarkerArray,
    '/diagnostics': DiagnosticArray,
}


class FootstepPlannerNode(Node):
    """Inputs -> PlannerRuntime.tick every ``node.tick_period_s`` -> publications."""

    def __init__(self):
        super().__init__('footstep_planner')
        self._specs = all_param_specs()
        self._values = declare_from_specs(self, self._specs)
        self.runtime = PlannerRuntime(self._values)
        t0 = time.perf_counter()
        self.runtime.warm_up()  # compile every hot path before the first tick
        self.get_logger().info(f'warm-up done in {time.perf_counter() - t0:.2f} s')
        self.add_on_set_parameters_callback(validating_callback(self._specs, self._apply))

        for role, (msg_type, convert) in INPUTS.items():
            self.create_subscription(msg_type, role, self._input_callback(role, convert),
                                     INPUT_QOS)
        reliable = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
        self._pubs = {'joint_trajectory': self.create_publisher(JointTrajectory,
                                                                'joint_trajectory', reliable)}
        for topic, msg_type in OUTPUTS.items():
            if topic not in self._pubs:
                self._pubs[topic] = self.create_publisher(msg_type, topic, 10)
        self._timer = self.create_timer(self._values['node.tick_period_s'], self._on_tick)
        gc.collect()
        gc.freeze()   # start-up objects never get scanned again
        gc.disable()  # no collector pauses in the tick; young objects collected at 1 Hz
        self._next_gc = 0.0
        self.get_logger().info('footstep planner active')

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _input_callback(self, role, convert):
        logger = self.get_logger()

        def callback(msg):
            try:
                sample = convert(msg)
            except ma.AdapterError as exc:
                self.runtime.reject(role, str(exc))
                logger.warning(f'rejected {role}: {exc}', throttle_duration_sec=1.0)
                return
            if not self.runtime.on_input(role, sample, self._now_s()):
                logger.warning(f'rejected {role}: {self.runtime.last_rejection}',
                               throttle_duration_sec=1.0)
        return callback

    def _on_tick(self):
        now_s = self._now_s()
        try:
            result = self.runtime.tick(now_s)
        except Exception as exc:  # noqa: BLE001 -- a bug must not stop the 1 ms loop
            # nothing of this tick is published: the bridge holds or follows what it has
            self.get_logger().error(f'tick failed, nothing published: '
                                    f'{type(exc).__name__}: {exc}', throttle_duration_sec=1.0)
            return
        for topic, msg in result.outputs:
            self._pubs[topic].publish(msg)
        if now_s >= self._next_gc:
            self._next_gc = now_s + 1.0
            gc.collect(0)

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
    rclpy.init(args=args)
    node = None
    try:
        node = FootstepPlannerNode()
        rclpy.spin(node)
    except ConfigurationError as exc:
        print(f'footstep_planner: bad parameter: {exc}', file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a SIGINT that lands inside rclpy's C++ take_message surfaces as RuntimeError;
        # it is a normal shutdown when the signal handler has shut the context down
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
