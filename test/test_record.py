# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner record`` over real DDS: the bag holds exactly what was sent.

A separate recorder process on this test run's isolated domain (test/conftest.py), messages
published from here, then SIGINT or SIGTERM; the bag must be closed properly.
"""
import contextlib
from pathlib import Path
import signal
import subprocess
import sys
import time

from footstep_planner.bags.reader import BagReader
from footstep_planner.bags.record_cli import adapted_qos
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import Reader as RosbagsReader
from std_msgs.msg import String

REPO = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.ros
N = 40


@pytest.fixture
def ros_node():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('record_test_publisher', context=context)
    yield node
    node.destroy_node()
    rclpy.shutdown(context=context)


@contextlib.contextmanager
def _recorder(out, *topics):
    """Run a ``footstep-planner record`` process; kill it on the way out if still running."""
    proc = subprocess.Popen([sys.executable, '-m', 'footstep_planner', 'record', str(out),
                             *topics], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


def _wait_for_subscribers(publishers, proc, timeout_s=30.0):
    deadline = time.monotonic() + timeout_s
    while any(p.get_subscription_count() == 0 for p in publishers):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, 'recorder never subscribed'
        time.sleep(0.05)


def _stop(proc, sig):
    time.sleep(0.5)  # let the last messages arrive
    proc.send_signal(sig)
    try:
        out, err = proc.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        pytest.fail(f'recorder did not exit on {sig!r}: {err}')
    return proc.returncode, out, err


def test_records_named_topics_until_sigint(ros_node, tmp_path):
    out = tmp_path / 'rec'
    with _recorder(out, '/chatter', 'odom_test') as proc:
        chatter = ros_node.create_publisher(String, '/chatter', 10)
        latched = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        odom = ros_node.create_publisher(Odometry, '/odom_test', latched)
        ros_node.create_publisher(String, '/not_recorded', 10).publish(String(data='no'))
        _wait_for_subscribers([chatter, odom], proc)
        sent_ns = time.time_ns()
        for i in range(N):
            chatter.publish(String(data=f'hello {i}'))
            msg = Odometry()
            msg.child_frame_id = 'com'
            msg.pose.pose.position.x = 0.01 * i
            odom.publish(msg)
            time.sleep(0.005)
        code, stdout, stderr = _stop(proc, signal.SIGINT)
    assert code == 0, stderr
    assert 'Traceback' not in stderr
    assert f'/chatter  std_msgs/msg/String  {N} messages' in stdout
    reader = BagReader(out)
    assert reader.complete and set(reader.topics) == {'/chatter', '/odom_test'}
    texts = [reader.decode(m).data for m in reader.messages(topics=['/chatter'])]
    assert texts == [f'hello {i}' for i in range(N)]
    odoms = list(reader.messages(topics=['/odom_test']))
    assert [reader.decode(m).pose.pose.position.x for m in odoms] == [
        0.01 * i for i in range(N)]
    for m in odoms:  # receive time after send time, both on this machine's clock
        assert sent_ns - 10**9 < m.publish_time_ns <= m.log_time_ns < time.time_ns()
    assert reader.topics['/odom_test'].offered_qos_profiles[0]['durability'] == \
        'transient_local'
    with RosbagsReader(out) as other:  # metadata.yaml written on the way out
        assert other.message_count == 2 * N


def test_records_all_topics_and_closes_on_sigterm(ros_node, tmp_path):
    out = tmp_path / 'all'
    with _recorder(out) as proc:
        pub = ros_node.create_publisher(String, '/everything', 10)
        _wait_for_subscribers([pub], proc)
        for i in range(N):
            pub.publish(String(data=str(i)))
            time.sleep(0.002)
        code, _, stderr = _stop(proc, signal.SIGTERM)
    assert code == 0, stderr
    reader = BagReader(out)
    assert reader.complete and reader.topics['/everything'].message_count == N
    assert (out / 'metadata.yaml').exists()


def test_existing_output_is_refused(tmp_path):
    (tmp_path / 'taken').mkdir()
    (tmp_path / 'taken' / 'x.txt').write_text('x')
    out = subprocess.run([sys.executable, '-m', 'footstep_planner', 'record',
                          str(tmp_path / 'taken'), '/a'], cwd=REPO, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2 and 'not empty' in out.stderr and 'Traceback' not in out.stderr


def test_qos_is_adapted_to_the_publishers():
    from types import SimpleNamespace
    reliable = SimpleNamespace(qos_profile=QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    best_effort = SimpleNamespace(qos_profile=QoSProfile(
        depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.VOLATILE))
    both = adapted_qos([reliable, best_effort])
    assert both.reliability == ReliabilityPolicy.BEST_EFFORT
    assert both.durability == DurabilityPolicy.VOLATILE
    one = adapted_qos([reliable])
    assert one.reliability == ReliabilityPolicy.RELIABLE
    assert one.durability == DurabilityPolicy.TRANSIENT_LOCAL


def test_topics_to_record_resolve_in_the_root_namespace():
    """Named topics resolve as the replay resolves its inputs: ``odom`` is ``/odom``."""
    from footstep_planner.bags import record_cli
    from footstep_planner.bags.replay_inputs import absolute
    assert record_cli.absolute is absolute
    recorder = record_cli.Recorder(node=None, writer=None, topics=['odom', '/a/b'])
    assert recorder.wanted == ['/odom', '/a/b'] and recorder.missing() == ['/odom', '/a/b']
    assert record_cli.Recorder(node=None, writer=None, topics=[]).wanted is None


def test_options_may_come_between_the_topics():
    """``record OUT --duration 5 /a /b``: the CLI parses sub-commands intermixed."""
    from footstep_planner.cli import build_parser
    args = build_parser().parse_args(['record', 'out', '--duration', '5', '/a', '/b'])
    assert (args.out, args.duration, args.topics) == ('out', 5.0, ['/a', '/b'])
    args = build_parser().parse_args(['record', 'out', '/a', '--quiet', '/b'])
    assert args.topics == ['/a', '/b'] and args.quiet
    with pytest.raises(SystemExit):
        build_parser().parse_args(['record', 'out', '--bogus', '/a'])
