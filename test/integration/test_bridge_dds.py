# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The bridge (mock robot) as a separate OS process over real DDS.

Arms it, sends a good trajectory (followed), a malformed and a NaN one (rejected while the
good one keeps running), then a long one followed by silence (the watchdog freezes the
posture with a diagnostic error), and checks the process exits cleanly within 2 s of
SIGINT. The domain is this run's own (test/conftest.py) and discovery stays on localhost.
"""
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

pytestmark = pytest.mark.ros

WATCHDOG_S = 1.5


def _spin_until(node, predicate, timeout_s):
    import rclpy
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.02)
        if predicate():
            return True
    return False


def _spin_for(node, seconds):
    _spin_until(node, lambda: False, seconds)


@pytest.fixture
def bridge_process():
    env = dict(os.environ)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    proc = subprocess.Popen(
        [sys.executable, '-m', 'footstep_planner.nodes.bridge_node', '--ros-args',
         '-p', f'watchdog_timeout_s:={WATCHDOG_S}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(5)


def test_bridge_over_dds(bridge_process):
    from diagnostic_msgs.msg import DiagnosticArray
    from footstep_planner.types import JointPlan
    import hrp3l_description as hrp
    import msg_adapters as ma
    import rclpy
    from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from std_srvs.srv import SetBool
    from trajectory_msgs.msg import JointTrajectory

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('bridge_dds_test', context=context)
        latest = {}
        diags = []
        node.create_subscription(JointState, 'joint_states',
                                 lambda m: latest.__setitem__('js', m), qos_profile_sensor_data)
        node.create_subscription(DiagnosticArray, '/diagnostics', diags.append, 10)
        pub = node.create_publisher(JointTrajectory, 'joint_trajectory',
                                    QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        enable = node.create_client(SetBool, '/hrp3l_bridge/enable')

        import rclpy.executors
        executor = rclpy.executors.SingleThreadedExecutor(context=context)
        executor.add_node(node)

        def spin_until(pred, timeout_s):
            deadline = time.monotonic() + timeout_s
            while time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.02)
                if pred():
                    return True
            return False

        assert spin_until(lambda: 'js' in latest and enable.service_is_ready()
                          and pub.get_subscription_count() > 0, 30.0), \
            'bridge never came up: ' + _output(bridge_process)
        future = enable.call_async(SetBool.Request(data=True))
        assert spin_until(future.done, 5.0) and future.result().success

        q0 = np.array(latest['js'].position)
        names = tuple(latest['js'].name)
        assert names == hrp.JOINT_NAMES

        def plan(delta_knee, seconds, n, start=q0):
            s = np.linspace(0.0, 1.0, n)[:, None]
            target = start.copy()
            target[[3, 9]] += delta_knee
            pos = start + (3 * s ** 2 - 2 * s ** 3) * (target - start)
            vel = np.gradient(pos, seconds / (n - 1), axis=0)
            vel[[0, -1]] = 0.0
            return target, JointPlan(0.0, seconds / (n - 1), names, pos, vel, np.zeros((n, 2)),
                                     0.0, 0, True, True)

        knee = lambda: latest['js'].position[3]  # noqa: E731
        target_a, plan_a = plan(0.2, 0.8, 41)
        pub.publish(ma.joint_plan_to_trajectory(plan_a))
        spin_until(lambda: False, 0.2)
        bad_names = ma.joint_plan_to_trajectory(plan(-0.4, 0.5, 11)[1])
        bad_names.joint_names[0] = 'l_elbow'
        pub.publish(bad_names)
        spin_until(lambda: False, 0.15)
        bad_nan = ma.joint_plan_to_trajectory(plan(-0.4, 0.5, 11)[1])
        bad_nan.points[3].positions[3] = math.nan
        pub.publish(bad_nan)
        # the good trajectory keeps running to its end despite the two rejections
        assert spin_until(lambda: abs(knee() - target_a[3]) < 2e-3, 3.0), \
            f'knee {knee()} never reached {target_a[3]}'

        target_b, plan_b = plan(0.4, 8.0, 161, start=target_a)
        pub.publish(ma.joint_plan_to_trajectory(plan_b))
        assert spin_until(lambda: knee() > target_a[3] + 1e-3, 2.0), 'B not followed'
        spin_until(lambda: False, WATCHDOG_S + 0.6)  # silence: the watchdog trips
        frozen = knee()
        spin_until(lambda: False, 0.4)
        assert knee() == pytest.approx(frozen, abs=1e-9)
        assert frozen < target_b[3] - 0.2   # held mid-way, not run on to the end

        n_diag = len(diags)
        assert spin_until(lambda: len(diags) > n_diag, 3.0)
        _, statuses = ma.diagnostics_from_msg(diags[-1])
        by_name = {s[0]: s for s in statuses}
        traj = by_name['hrp3l_bridge: trajectories'][3]
        assert (traj['accepted'], traj['rejected']) == ('2', '2')
        watchdog = by_name['hrp3l_bridge: watchdog']
        assert watchdog[1] == ma.ERROR and watchdog[3]['tripped'] == 'true'
        assert by_name['hrp3l_bridge: safety'][2] == 'armed'
    finally:
        rclpy.try_shutdown(context=context)

    bridge_process.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    rc = bridge_process.wait(10)
    took = time.monotonic() - t0
    out = _output(bridge_process)
    assert rc == 0, out
    assert took < 2.0, f'exit took {took:.2f} s'
    assert 'joint_trajectory not followed' in out and 'l_elbow' in out


def _output(proc) -> str:
    if proc.poll() is None:
        return '(still running)'
    return proc.stdout.read() if proc.stdout else ''
