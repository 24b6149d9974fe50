# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner replay --live`` over real DDS.

A separate player process publishes a bag with /clock on this run's isolated domain; a
subscriber here checks what arrives.
"""
import json
from pathlib import Path
import subprocess
import sys
import threading
import time

from footstep_planner.bags.live_player import _qos_for
from footstep_planner.bags.writer import BagWriter
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sqlite_bags import write_db3

REPO = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.ros
T0_NS = 1_700_000_000_000_000_000
N = 100  # 0.5 s of bag at 200 Hz


def _bag(path):
    with BagWriter(path) as writer:
        for i in range(N):
            msg = Odometry()
            msg.child_frame_id = 'com'
            msg.pose.pose.position.x = float(i)
            writer.write_message('/com_state', msg, T0_NS + 5_000_000 * i)
    return path


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_live_play_publishes_remapped_topics_and_clock(tmp_path, storage):
    bag = _bag(tmp_path / 'bag')
    if storage == 'sqlite3':   # the same messages, as one bare .db3 file
        bag = next(write_db3(bag, tmp_path / 'db').glob('*.db3'))
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('live_player_test', context=context)
    got, clocks = [], []
    reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(Odometry, '/robot/com_state',
                             lambda m: got.append(m.pose.pose.position.x), reliable)
    node.create_subscription(Clock, '/clock',
                             lambda m: clocks.append(m.clock.sec * 10**9 + m.clock.nanosec),
                             reliable)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        out = subprocess.run([sys.executable, '-m', 'footstep_planner', 'replay', str(bag),
                              '--live', '--rate', '2', '--delay', '0.5',
                              '--wait-matching-subscriptions', '1',
                              '--remap', '/com_state:=/robot/com_state', '--json'],
                             cwd=REPO, capture_output=True, text=True, timeout=120)
        time.sleep(0.3)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result['published'] == {'/robot/com_state': N}
    assert result['unmatched'] == [], result
    # every one, in order: playing began once this subscription had matched (reliable)
    assert got == [float(i) for i in range(N)]
    assert clocks == sorted(clocks) and T0_NS <= clocks[0] <= T0_NS + 100_000_000
    assert T0_NS + 5_000_000 * (N - 1) - 10_000_000 <= clocks[-1] <= T0_NS + 5_000_000 * N


def test_publisher_qos_follows_the_recording():
    qos = _qos_for([{'reliability': 'best_effort', 'durability': 'transient_local',
                     'depth': 0}])
    assert qos.reliability == ReliabilityPolicy.BEST_EFFORT and qos.depth == 10
    assert _qos_for([]).reliability == ReliabilityPolicy.RELIABLE
