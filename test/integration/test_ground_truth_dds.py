# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
sim/ground_truth over real DDS: the bridge with the MuJoCo driver publishes it, the mock not.

The MuJoCo bridge runs as its own OS process; the rate is counted over the messages'
stamps (the bridge clock), not over the test's wall clock.
"""
import os
from pathlib import Path
import time

from footstep_planner.demo.processes import start_node, stop
import pytest

pytestmark = pytest.mark.ros

REPO = Path(__file__).resolve().parents[2]


def _spin_until(executor, predicate, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not predicate():
        executor.spin_once(timeout_sec=0.02)
    return predicate()


def test_the_mujoco_bridge_publishes_the_truth_at_100_hz_or_more(tmp_path):
    import msg_adapters as ma
    from nav_msgs.msg import Odometry
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    proc = start_node('footstep_planner.nodes.bridge_node', REPO / 'config' / 'bridge.yaml',
                      tmp_path / 'bridge.log', dict(os.environ), ('-p', 'driver:=mujoco'))
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('ground_truth_dds_test', context=context)
        truths = []
        node.create_subscription(Odometry, '/sim/ground_truth',
                                 lambda m: truths.append(ma.odometry_to_base_truth(m, 'odom')),
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
        ticks = []   # joint_states stamps: one a bridge tick (best effort: a few may be lost)
        node.create_subscription(JointState, '/joint_states',
                                 lambda m: ticks.append(ma.time_to_s(m.header.stamp)),
                                 qos_profile_sensor_data)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        assert _spin_until(executor, lambda: len(truths) >= 400 or proc.poll() is not None,
                           90.0), (tmp_path / 'bridge.log').read_text()[-3000:]
        assert proc.poll() is None, (tmp_path / 'bridge.log').read_text()[-3000:]
    finally:
        rclpy.try_shutdown(context=context)
        code, _ = stop(proc)
    stamps = [t.stamp_s for t in truths]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    window = stamps[50:]   # after discovery: the first ones may be from before it matched
    rate_hz = (len(window) - 1) / (window[-1] - window[0])
    seen = [t for t in ticks if window[0] <= t <= window[-1]]
    tick_hz = (len(seen) - 1) / (window[-1] - window[0])
    print(f'sim/ground_truth: {rate_hz:.1f} Hz over {len(window)} stamps; '
          f'joint_states {tick_hz:.1f} Hz')
    assert rate_hz >= 100.0, f'{rate_hz:.1f} Hz; the bridge ticked {tick_hz:.1f} times a second'
    # the standing robot, disarmed (braked): waist upright at its standing height
    last = truths[-1]
    assert 0.55 < last.position[2] < 0.7 and abs(last.orientation_xyzw[3]) > 0.999
    assert code == 0


def test_a_driver_without_ground_truth_publishes_nothing_on_it():
    from footstep_planner.nodes.bridge_node import Hrp3lBridgeNode
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context)
    node = None
    try:
        node = Hrp3lBridgeNode(context=context)   # the packaged driver: the mock
        assert node.core.driver.__class__.__name__ == 'MockDriver'
        assert node.count_publishers('/sim/ground_truth') == 0
        assert node.count_publishers('/joint_states') == 1
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(context=context)
