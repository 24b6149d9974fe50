# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Both nodes exit 0 on SIGINT and on SIGTERM, every time; the stop-signal handler itself.

The node tests start three pairs of nodes (bridge and planner), each pair on a ROS domain
of its own (201..232: above the 1..200 that conftest and the demo draw from, so they meet
no other run), wait until each pair is up with messages flowing both ways (the bridge's
state to the planner, the planner's probes to the bridge and their echoes back), and stop
the node under test by pid, each a random moment into its 1 kHz tick. Two failures they
guard against: rclpy's own handler shut the context down under a running callback (the
bridge exited 1 on every SIGTERM: "Failed to publish: publisher's context is invalid");
our handler raised KeyboardInterrupt inside a message that rclpy's ``take_message`` was
building, and pybind11 turned it into "RuntimeError: Unable to convert call argument '0'
to Python object" (the bridge exited 1 once in 50 demo runs). The in-process test below
makes the second one likely: stop signals while a 1 kHz stream of trajectories is taken.
"""
import os
import random
import signal
import threading
import time

from footstep_planner.demo.processes import start_node, stop
from footstep_planner.nodes.shutdown import spin_until_stopped, StopSignals
from footstep_planner.resources import share_path
import pytest

NODES = {'bridge': ('footstep_planner.nodes.bridge_node', 'bridge.yaml', 'bridge ready'),
         'planner': ('footstep_planner.nodes.planner_node', 'planner.yaml',
                     'footstep planner active')}
PAIRS = 3
#: after both are up: the planner's first probes are echoed within this (s)
FLOWING_S = 1.0


def _wait_for(log, text, proc, timeout_s=90.0):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if log.exists() and text in log.read_text():
            return
        assert proc.poll() is None, log.read_text()
        time.sleep(0.05)
    raise AssertionError(f'{text!r} never appeared in {log}')


def _start_pairs(tmp_path, rng):
    pairs = []
    for k, domain in enumerate(rng.sample(range(201, 233), PAIRS)):
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
        pair = {}
        for name, (module, config, _) in NODES.items():
            log = tmp_path / f'{name}-{k}.log'
            pair[name] = (start_node(module, share_path('config', config), log, env), log)
        pairs.append(pair)
    return pairs


@pytest.mark.ros
@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
@pytest.mark.parametrize('name', list(NODES))
def test_the_node_exits_0_on_every_stop_signal_under_traffic(name, sig, tmp_path):
    rng = random.SystemRandom()
    pairs = _start_pairs(tmp_path, rng)
    codes, logs = [], []
    try:
        for pair in pairs:
            for other, (proc, log) in pair.items():
                _wait_for(log, NODES[other][2], proc)
        time.sleep(FLOWING_S)
        for pair in pairs:
            proc, log = pair[name]
            time.sleep(rng.uniform(0.05, 0.4))
            codes.append(stop(proc, timeout_s=10.0, sig=sig)[0])
            logs.append(log)
    finally:
        for pair in pairs:
            for proc, _ in pair.values():
                if proc.poll() is None:
                    stop(proc, timeout_s=10.0)
    failed = {str(log): log.read_text()[-1500:] for log, c in zip(logs, codes) if c != 0}
    assert codes == [0] * PAIRS, failed


@pytest.fixture
def restored_handlers():
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGALRM)}
    yield
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    for s, handler in saved.items():
        signal.signal(s, handler)


def _deliver(sig):
    os.kill(os.getpid(), sig)
    time.sleep(0.01)  # the handler runs in the main thread at the next bytecode


def test_a_signal_is_only_noted_and_a_second_changes_nothing(restored_handlers):
    stop_signals = StopSignals(grace_s=0.0).install()
    _deliver(signal.SIGTERM)           # no KeyboardInterrupt: the spin loop sees signum
    assert stop_signals.signum == signal.SIGTERM
    _deliver(signal.SIGINT)            # neither raises nor overwrites
    assert stop_signals.signum == signal.SIGTERM


def test_interruptible_ends_its_block_and_refuses_to_start_after_a_signal(restored_handlers):
    stop_signals = StopSignals().install()
    with pytest.raises(KeyboardInterrupt):
        with stop_signals.interruptible():   # the planner's warm-up
            _deliver(signal.SIGINT)
            time.sleep(1.0)                  # not run to its end
    assert stop_signals.signum == signal.SIGINT
    with pytest.raises(KeyboardInterrupt):
        with stop_signals.interruptible():
            pass


def test_a_callback_still_running_grace_s_after_the_signal_is_interrupted(restored_handlers):
    stop_signals = StopSignals(grace_s=0.05).install()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        _deliver(signal.SIGTERM)
        time.sleep(2.0)                # a stuck tick
    assert time.monotonic() - t0 < 1.0
    stop_signals.stopping()            # the clean-up: the timer is off, nothing raises
    _deliver(signal.SIGINT)


@pytest.mark.ros
def test_stop_signals_while_messages_are_taken_end_the_spin_normally(restored_handlers):
    """The bridge's exit 1: a signal inside ``take_message`` must not raise there."""
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('shutdown_test', context=context)
    try:
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        pub = node.create_publisher(JointTrajectory, 'shutdown_test_trajectory', qos)
        msg = JointTrajectory(joint_names=['j'] * 12, points=[
            JointTrajectoryPoint(positions=[0.0] * 12) for _ in range(50)])
        taken = []
        node.create_subscription(JointTrajectory, 'shutdown_test_trajectory',
                                 taken.append, qos)
        node.create_timer(0.001, lambda: pub.publish(msg))
        rng = random.Random(7)
        for _ in range(40):
            stop_signals = StopSignals(grace_s=0.0).install()
            killer = threading.Timer(rng.uniform(0.0005, 0.02), os.kill,
                                     (os.getpid(), rng.choice((signal.SIGINT, signal.SIGTERM))))
            killer.start()
            spin_until_stopped(node, stop_signals)   # returns: neither raises nor hangs
            killer.join()
            assert stop_signals.signum in (signal.SIGINT, signal.SIGTERM)
        assert taken, 'no message was taken'
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
