"""The demo's two nodes in one process on a simulated clock, without DDS.

Each ``step(now_s)`` is one millisecond of the live system: the bridge (``BridgeCore`` with
the mock robot) ticks and publishes its state, the planner receives the five inputs,
converted from the messages exactly as its subscriptions convert them, the planner's
``PlannerRuntime`` ticks, and its joint trajectories go back to the bridge. Tests, the
offline demo recording and benchmarks drive the real chain this way, deterministically.
"""
from __future__ import annotations

import numpy as np

import hrp3l_description as hrp
import msg_adapters as ma
from footstep_planner.bridge_core import BridgeCore
from footstep_planner.bridge_params import driver_kwargs, load_bridge_params
from footstep_planner.drivers import make_driver


class SimulatedRobotLoop:
    """Bridge + mock robot + ``runtime`` on a shared simulated clock (s).

    Args:
        runtime: a (warmed-up) ``PlannerRuntime``.
        bridge_params_path: bridge parameter file (default: the packaged bridge.yaml).
    """

    def __init__(self, runtime, bridge_params_path=None):
        values = load_bridge_params(bridge_params_path)
        self.driver = make_driver(values['driver'], **driver_kwargs(values))
        self.core = BridgeCore(self.driver, values, hrp.joint_limits())
        self.frame_id = values['frame_id']
        self.divider = values['state_divider']
        self.runtime = runtime
        self._ticks = 0

    def arm(self, now_s: float) -> None:
        ok, why = self.core.arm(now_s)
        if not ok:
            raise RuntimeError(f'the bridge refused to arm: {why}')

    def push(self, force_n) -> None:
        """A push on the mock's COM (N, world frame), with the bridge's duration/profile."""
        ok, why = self.core.push(np.asarray(force_n, dtype=np.float64))
        if not ok:
            raise RuntimeError(f'push refused: {why}')

    def step(self, now_s: float):
        """One tick of both nodes; returns ``(sensor messages [(topic, msg)], TickResult)``.

        The TickResult is the runtime's reused object: consume it before the next step."""
        self.core.tick(now_s)
        self._ticks += 1
        sensors = []
        published = self._ticks % self.divider == 0   # as the bridge node's state topics
        for topic, role, msg, sample in (self._sensor_messages(now_s) if published else ()):
            sensors.append((topic, msg))
            if role is not None:
                self.runtime.on_input(role, sample, now_s)
        result = self.runtime.tick(now_s)
        for topic, msg in result.outputs:
            if topic == 'joint_trajectory':
                self.core.on_trajectory(msg, now_s)
        return sensors, result

    def _sensor_messages(self, now_s: float):
        """(topic, planner role or None, message, our sample) the bridge publishes now
        (``BridgeCore.state_samples``); the sample is converted back from the message, as
        the planner's subscription does. Fresh messages, not the node's pooled ones: the
        caller may keep them (the offline demo records them)."""
        frame = self.frame_id
        joints, left, right, imu, com, zmp = self.core.state_samples(now_s)
        msgs = [('/joint_states', 'joint_states', ma.joint_state_sample_to_msg(joints),
                 ma.joint_state_to_sample),
                ('/lfsensor', 'lfsensor', ma.wrench_sample_to_msg(left), ma.wrench_to_sample),
                ('/rfsensor', 'rfsensor', ma.wrench_sample_to_msg(right), ma.wrench_to_sample),
                ('/imu', None, ma.imu_sample_to_msg(imu), None)]
        if com is not None:
            msgs += [('/com_state', 'com_state', ma.com_state_to_odometry(com, frame),
                      ma.odometry_to_com_state),
                     ('/zmp', 'zmp', ma.zmp_to_point(zmp, frame), ma.point_to_zmp)]
        for topic, role, msg, convert in msgs:
            yield topic, role, msg, (convert(msg) if convert is not None else None)
