# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Both nodes exit 0 on SIGINT and on SIGTERM, every time; the stop-signal handler itself.

The node tests start five processes of one node at once, each on a ROS domain of its own
(201..232: above the 1..200 that conftest and the demo draw from, so they meet no other
run), wait until each is up, and stop them one by one by pid, each a random moment into
its 1 kHz tick. Before the fix the bridge exited 1 on every SIGTERM ("Failed to publish:
publisher's context is invalid", "failed to initialize wait set: context not valid"):
rclpy's handler had shut the context down under a running callback.
"""
import os
import random
import signal
import time

from footstep_planner.demo.processes import start_node, stop
from footstep_planner.nodes.shutdown import StopSignals
from footstep_planner.resources import share_path
import pytest

NODES = {'bridge': ('footstep_planner.nodes.bridge_node', 'bridge.yaml', 'bridge ready'),
         'planner': ('footstep_planner.nodes.planner_node', 'planner.yaml',
                     'footstep planner active')}
TIMES = 5


def _wait_for(log, text, proc, timeout_s=90.0):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if log.exists() and text in log.read_text():
            return
        assert proc.poll() is None, log.read_text()
        time.sleep(0.05)
    raise AssertionError(f'{text!r} never appeared in {log}')


@pytest.mark.ros
@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
@pytest.mark.parametrize('name', list(NODES))
def test_the_node_exits_0_on_every_stop_signal(name, sig, tmp_path):
    module, config, ready = NODES[name]
    rng = random.SystemRandom()
    logs = [tmp_path / f'{name}-{k}.log' for k in range(TIMES)]
    procs = [start_node(module, share_path('config', config), log,
                        dict(os.environ, ROS_DOMAIN_ID=str(domain)))
             for log, domain in zip(logs, rng.sample(range(201, 233), TIMES))]
    try:
        for log, proc in zip(logs, procs):
            _wait_for(log, ready, proc)
        codes = []
        for proc in procs:
            time.sleep(rng.uniform(0.05, 0.4))
            codes.append(stop(proc, timeout_s=10.0, sig=sig)[0])
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    failed = {str(log): log.read_text()[-1500:] for log, c in zip(logs, codes) if c != 0}
    assert codes == [0] * TIMES, failed


@pytest.fixture
def restored_handlers():
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    yield
    for s, handler in saved.items():
        signal.signal(s, handler)


def _deliver(sig):
    os.kill(os.getpid(), sig)
    time.sleep(0.01)  # the handler runs in the main thread at the next bytecode


def test_the_first_signal_raises_and_is_noted_a_second_only_noted(restored_handlers):
    """
    End whatever the main thread runs with KeyboardInterrupt, a long callback too.

    During the clean-up that follows, another signal must not interrupt it.
    """
    stop_signals = StopSignals().install()
    with pytest.raises(KeyboardInterrupt):
        _deliver(signal.SIGTERM)
        time.sleep(1.0)                # a stuck callback: not run to its end
    assert stop_signals.signum == signal.SIGTERM
    _deliver(signal.SIGINT)            # neither raises nor overwrites
    assert stop_signals.signum == signal.SIGTERM


def test_a_signal_inside_deferred_is_only_noted(restored_handlers):
    stop_signals = StopSignals().install()
    done = []
    with stop_signals.deferred():
        _deliver(signal.SIGINT)
        done.append(True)              # the block (the bridge's construction) finishes
    assert done and stop_signals.signum == signal.SIGINT
