# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The demo's two nodes in one process on a simulated clock, without DDS.

Each ``step(now_s)`` is one millisecond of the live system: the bridge (``BridgeCore`` with
the mock robot) ticks and publishes its state, the planner receives the five inputs,
converted from the messages exactly as its subscriptions convert them, the planner's
``PlannerRuntime`` ticks, and its joint trajectories go back to the bridge. Tests, the
offline demo recording and benchmarks drive the real chain this way, deterministically.

Transport latency, to test the planner against what DDS, the network and the executors do
to a live system: each sensor stream reaches the planner ``input_delay_s`` later (plus an
optional ``input_jitter_s``), and the planner's joint trajectories reach the bridge
``output_delay_s`` later (plus ``output_jitter_s``), each stream in order, through one
``DelayLine`` per topic. A delayed message is received at the tick it arrives, which is
its receive time; the samples keep their own stamps (the bridge's sensor time). With both
delays 0 (the default) every message reaches the other side in the tick that sent it.

The bridge's command echo: whenever the bridge accepts a joint trajectory it sends a
``CommandEcho`` (when, on its clock, it took the trajectory of which header stamp) back on
``/command_echo``, through the input delay like the sensors, so the planner can tell which
command the robot was executing when a sample was taken. The planner's output probes take
the trajectories' way (the same output delay line, in order with them) and the bridge
echoes each at once on ``/command_echo`` the same way. An echo is delivered only to a
runtime that says ``accepts_command_echo``; it is always in the step's message list, so a
recording keeps it.

A stalled planner (``stall(start_s, duration_s)``): its executor starved of the CPU, it
neither ticks nor takes its inputs, which wait in the transport; when it runs again it takes
the backlog and ticks. The bridge and the robot go on meanwhile.
"""
from __future__ import annotations

from footstep_planner.bridge.core import BridgeCore
from footstep_planner.bridge.drivers import make_driver
from footstep_planner.bridge.params import driver_kwargs, load_bridge_params
from footstep_planner.runtime.planner_runtime import TickResult
from footstep_planner.sim.delay_line import DelayLine
from footstep_planner.types import CommandEcho
import hrp3l_description as hrp
import msg_adapters as ma
import numpy as np

#: the echo's topic, and its role on the planner side
ECHO_TOPIC, ECHO_ROLE = '/command_echo', 'command_echo'
#: the planner's outputs that go to the bridge, through the output delay
TO_BRIDGE = ('joint_trajectory', 'output_probe')


class SimulatedRobotLoop:
    """
    Bridge + mock robot + ``runtime`` on a shared simulated clock (s).

    Args:
        runtime: a (warmed-up) ``PlannerRuntime``.
        bridge_params_path: bridge parameter file (default: the packaged bridge.yaml).
        input_delay_s: latency (s) of every message the bridge sends the planner (the
            sensor topics and the command echo), >= 0.
        output_delay_s: latency (s) of the planner's joint trajectories (and output probes)
            to the bridge, >= 0.
        input_jitter_s, output_jitter_s: extra latency (s) per message, uniform in
            ``[0, jitter]``; a message never overtakes an earlier one of its topic.
        rng: ``numpy.random.Generator`` (or seed) drawing the jitter; default seed 0.

    """

    def __init__(self, runtime, bridge_params_path=None, input_delay_s: float = 0.0,
                 output_delay_s: float = 0.0, input_jitter_s: float = 0.0,
                 output_jitter_s: float = 0.0, rng=None):
        values = load_bridge_params(bridge_params_path)
        self.driver = make_driver(values['driver'], **driver_kwargs(values))
        self.core = BridgeCore(self.driver, values, hrp.joint_limits())
        self.frame_id = values['frame_id']
        self.divider = values['state_divider']
        self.runtime = runtime
        self._ticks = 0
        self._rng = rng if isinstance(rng, np.random.Generator) else \
            np.random.default_rng(0 if rng is None else rng)
        self.input_delay_s, self.input_jitter_s = float(input_delay_s), float(input_jitter_s)
        self._output = DelayLine(output_delay_s, output_jitter_s, self._rng)
        # trajectories come from the runtime's message pool, rewritten two builds later:
        # one that waits in the line is sent as a copy, as DDS serialises on publish
        self._copy_outputs = self._output.delay_s > 0.0 or self._output.jitter_s > 0.0
        DelayLine(input_delay_s, input_jitter_s)  # refuse bad input delays now, not later
        self._inputs: dict = {}   # topic -> DelayLine of (sequence number, role, sample)
        self._sequence = 0        # send order: breaks ties between topics due at one tick
        self.echoes_sent = 0      # command echoes of trajectories the bridge sent
        self.probe_echoes_sent = 0   # and of output probes
        self._stalls: list = []   # (start s, end s) in which the planner does not run
        self._stalled_result = TickResult()   # what a stalled planner's tick produced

    def stall(self, start_s: float, duration_s: float) -> None:
        """Stop the planner from ``start_s`` (s, the loop's clock) for ``duration_s`` (s)."""
        self._stalls.append((float(start_s), float(start_s) + float(duration_s)))

    def arm(self, now_s: float) -> None:
        ok, why = self.core.arm(now_s)
        if not ok:
            raise RuntimeError(f'the bridge refused to arm: {why}')

    def push(self, force_n) -> None:
        """Push the mock's COM (N, world frame), with the bridge's duration/profile."""
        ok, why = self.core.push(np.asarray(force_n, dtype=np.float64))
        if not ok:
            raise RuntimeError(f'push refused: {why}')

    def step(self, now_s: float):
        """
        Run one tick of both nodes at ``now_s`` (s, the shared simulated clock).

        Returns ``(messages the bridge sent [(topic, msg)], TickResult)``: the state topics,
        and ``/command_echo`` for each trajectory it accepted and each probe it received this
        tick. The TickResult is
        the runtime's reused object: consume it before the next step.
        """
        self.core.tick(now_s)
        self._ticks += 1
        sensors = []
        published = self._ticks % self.divider == 0   # as the bridge node's state topics
        for topic, role, msg, sample in (self._sensor_messages(now_s) if published else ()):
            sensors.append((topic, msg))
            if role is not None:
                self._send_input(topic, role, sample, now_s)
        stalled = any(a <= now_s < b for a, b in self._stalls)
        if stalled:
            result = self._stalled_result   # what was in flight still lands
        else:
            self._deliver_inputs(now_s)
            result = self.runtime.tick(now_s)
        for topic, msg in result.outputs:
            if topic in TO_BRIDGE:
                self._output.put((topic, _copy_message(msg) if self._copy_outputs else msg),
                                 now_s)
        for _, (topic, msg) in self._output.pop_due(now_s):
            self._to_bridge(topic, msg, now_s, sensors)
        # an echo due now reaches the planner now, before its next tick (as a callback would)
        if not stalled:
            self._deliver_inputs(now_s)
        return sensors, result

    def in_flight(self) -> tuple:
        """Return the messages in flight: ``(to the planner, to the bridge)``."""
        return sum(len(line) for line in self._inputs.values()), len(self._output)

    # ------------------------------------------------------------------ transport
    def _send_input(self, topic: str, role: str, sample, now_s: float) -> None:
        line = self._inputs.get(topic)
        if line is None:
            line = self._inputs[topic] = DelayLine(self.input_delay_s, self.input_jitter_s,
                                                   self._rng)
        line.put((self._sequence, role, sample), now_s)
        self._sequence += 1

    def _deliver_inputs(self, now_s: float) -> None:
        """
        Hand the planner every input due at ``now_s`` (s), received then.

        By due time, then in the order the bridge sent them (without delays: exactly the
        order it published).
        """
        due = []
        for line in self._inputs.values():
            due += line.pop_due(now_s)
        if len(due) > 1:
            due.sort(key=lambda d: (d[0], d[1][0]))
        for _, (_, role, sample) in due:
            self.runtime.on_input(role, sample, now_s)

    def _to_bridge(self, topic: str, msg, now_s: float, sent: list) -> None:
        """
        Hand the bridge a trajectory or a probe at ``now_s`` (s).

        It echoes a trajectory it accepts, and a probe at once (as the bridge node does).
        """
        if topic == 'output_probe':
            probe_echo, _ = self.core.on_probe(msg, now_s)
            if probe_echo is None:
                return
            echo = ma.echo_to_time_reference(probe_echo)
            self.probe_echoes_sent += 1
        else:
            accepted, _ = self.core.on_trajectory(msg, now_s)
            if not accepted:
                return
            echo = ma.echo_to_time_reference(CommandEcho(
                stamp_s=now_s, trajectory_stamp_s=ma.time_to_s(msg.header.stamp)))
            self.echoes_sent += 1
        sent.append((ECHO_TOPIC, echo))
        if getattr(self.runtime, 'accepts_command_echo', False):
            self._send_input(ECHO_TOPIC, ECHO_ROLE, ma.time_reference_to_echo(echo), now_s)

    def _sensor_messages(self, now_s: float):
        """
        Yield ``(topic, planner role or None, message, our sample)`` the bridge publishes now.

        From ``BridgeCore.state_samples``; the sample is converted back from the message, as
        the planner's subscription does. Fresh messages, not the node's pooled ones: the
        caller may keep them (the offline demo records them), and a delay may hold them.
        """
        frame = self.frame_id
        joints, left, right, imu, com, zmp = self.core.state_samples(now_s)
        msgs: list = [
            ('/joint_states', 'joint_states', ma.joint_state_sample_to_msg(joints),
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


def _copy_message(msg):
    """Return a copy of an rclpy message, by the serialisation a publish does."""
    from rclpy.serialization import deserialize_message, serialize_message
    return deserialize_message(serialize_message(msg), type(msg))
