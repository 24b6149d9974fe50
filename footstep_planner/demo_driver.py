"""The operator of the demo: waits for both nodes, records, arms, pushes, waits, stops.

Runs in the demo's own process as a small rclpy node; the planner and the bridge run in
their own processes, so everything it sees went over real DDS.
"""
from __future__ import annotations

import math
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from std_srvs.srv import SetBool

import msg_adapters as ma
from footstep_planner.processes import start_python, stop

BRIDGE = 'hrp3l_bridge'


class _Operator:
    def __init__(self):
        self.node = rclpy.create_node('footstep_planner_demo')
        self.planner_status = None
        self.com_count = 0
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diag, 10)
        self.node.create_subscription(Odometry, '/com_state', self._on_com,
                                      qos_profile_sensor_data)
        self.push_pub = self.node.create_publisher(
            WrenchStamped, '/external_force',
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.enable = self.node.create_client(SetBool, f'/{BRIDGE}/enable')

    def _on_diag(self, msg):
        for name, level, message, _ in ma.diagnostics_from_msg(msg)[1]:
            if name.startswith('footstep_planner'):
                self.planner_status = (level, message)

    def _on_com(self, _msg):
        self.com_count += 1

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            rclpy.spin_once(self.node, timeout_sec=min(0.05, max(end - time.monotonic(), 0)))

    def wait(self, predicate, timeout_s: float, procs) -> bool:
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if predicate():
                return True
            for name, proc in procs.items():
                if proc.poll() is not None:
                    raise RuntimeError(f'{name} exited early with code {proc.returncode}')
            rclpy.spin_once(self.node, timeout_sec=0.05)
        return predicate()

    def arm(self, timeout_s: float = 10.0) -> bool:
        if not self.enable.wait_for_service(timeout_sec=timeout_s):
            return False
        future = self.enable.call_async(SetBool.Request(data=True))
        rclpy.spin_until_future_complete(self.node, future, timeout_sec=timeout_s)
        return bool(future.done() and future.result().success)

    def push(self, force_n: float, direction_deg: float) -> None:
        msg = WrenchStamped()
        now = self.node.get_clock().now().to_msg()
        msg.header.stamp = now
        msg.header.frame_id = 'odom'
        a = math.radians(direction_deg)
        msg.wrench.force.x, msg.wrench.force.y = force_n * math.cos(a), force_n * math.sin(a)
        self.push_pub.publish(msg)

    def close(self) -> None:
        self.node.destroy_node()


def run_experiment(args, procs, bag, topics, env, progress, out):
    """Returns timing facts of the run (dict), or None when a node did not come up."""
    rclpy.init()
    op = _Operator()
    recorder = None
    try:
        progress('waiting for the mock robot and the planner (planner warm-up compiles)')
        if not op.wait(lambda: op.com_count > 10, 60.0, procs):
            progress('no com_state from the bridge within 60 s')
            return None
        if not op.arm():
            progress('could not arm the bridge (~/enable)')
            return None
        progress('servos armed')
        if not op.wait(lambda: op.planner_status is not None and op.planner_status[0] < ma.ERROR,
                       90.0, procs):
            progress(f'planner not ready: {op.planner_status}')
            return None
        progress('planner ready; recording ' + str(bag))
        recorder = start_python(['-m', 'footstep_planner.cli', 'record', str(bag), *topics],
                                out / 'record.log', env)
        log = out / 'record.log'
        if not op.wait(lambda: all(f'recording {t} (' in log.read_text() for t in topics),
                       30.0, dict(procs, recorder=recorder)):
            progress('the recorder did not subscribe to every topic within 30 s: '
                     + log.read_text()[-500:])
            return None
        op.spin_for(0.2)
        t_zero = time.time()
        op.spin_for(args.push_time_s)
        t_push = time.time()
        op.push(args.force_n, args.direction_deg)
        progress(f'push: {args.force_n:.0f} N peak, half-sine {args.duration_s} s, '
                 f'direction {args.direction_deg:.0f} deg')
        for k in range(int(math.ceil(args.recover_s))):
            op.spin_for(min(1.0, args.recover_s - k))
            progress(f'recovering... {k + 1:.0f}/{args.recover_s:.0f} s; planner: '
                     f'{op.planner_status[1] if op.planner_status else "?"}')
        return {'t_zero_s': t_zero, 't_push_s': t_push}
    finally:
        if recorder is not None:
            code, _ = stop(recorder, timeout_s=10.0)
            if code not in (0, None):
                print(f'[demo] recorder exited with {code}', file=sys.stderr)
        op.close()
        rclpy.try_shutdown()
