# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A recording of the push-recovery demo made offline, without DDS, at full rate.

The demo's pair of processes in one loop on a simulated clock: the bridge's ``BridgeCore``
with the mock robot publishes the five planner inputs every millisecond, the planner's
``PlannerRuntime`` ticks on them, and its joint trajectories go back to the bridge. Every
message is written to a rosbag2 bag as a recorder would log it: inputs at the bridge tick
(the planner receives them before its tick), planner outputs at the tick that produced them.

It gives the benchmark and the tests a long, realistic recording, and the decisions taken
"live" in it, to check that a replay of the bag takes exactly the same ones: same code,
same inputs, same clock.
"""
from __future__ import annotations

import math
from pathlib import Path

from footstep_planner.bags.replay import absolute
from footstep_planner.bags.writer import BagWriter
import msg_adapters as ma
import numpy as np

#: epoch of the simulated clock: a recent date, so stamps look like a real recording's
T0_NS = 1_765_000_000_000_000_000
PERIOD_NS = 1_000_000


def record_offline_demo(path, duration_s: float = 5.0, push_time_s: float = 0.5,
                        force_n=(597.0, 0.0, 0.0), planner_params: dict | None = None,
                        progress=None) -> dict:
    """
    Write the offline demo's recording as a bag at ``path``.

    Args:
        path: the bag directory to write.
        duration_s: simulated time to record (s).
        push_time_s: when the push starts (s), with the bridge's configured duration and
            profile.
        force_n: the push's peak force (N, world frame).
        planner_params: planner parameters over the node's defaults.
        progress: callable taking a progress line, or None.

    Returns:
        The decisions taken, as ``ReplaySummary.replans`` lists them (``t_s``, ``cost``,
        ``steps``...), and the message count.

    """
    from footstep_planner.bags.replay_summary import _plan_record
    from footstep_planner.config import load_param_file
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop

    runtime = PlannerRuntime(planner_params if planner_params is not None
                             else load_param_file())
    runtime.warm_up()
    loop = SimulatedRobotLoop(runtime)
    n_ticks = int(round(duration_s * 1e9 / PERIOD_NS))
    push_tick = int(round(push_time_s * 1e9 / PERIOD_NS))
    decisions, outputs = [], 0
    with BagWriter(path, overwrite=Path(path).is_dir()) as writer:
        loop.arm(T0_NS * 1e-9)
        for k in range(n_ticks):
            t_ns = T0_NS + k * PERIOD_NS
            now_s = t_ns * 1e-9
            if k == push_tick:
                force = ma.wrench_sample_to_msg(_wrench(now_s, loop.frame_id, force_n))
                writer.write_message('/external_force', force, t_ns)
                loop.push(force_n)
            sensors, result = loop.step(now_s)
            for topic, msg in sensors:
                writer.write_message(topic, msg, t_ns)
            for topic, msg in result.outputs:
                writer.write_message(absolute(topic), msg, t_ns)
                outputs += 1
            if result.replanned:
                decisions.append(_plan_record(now_s, result.plan))
            if progress is not None and k % 1000 == 0:
                progress(k / n_ticks)
        count = writer.message_count
    return {'replans': decisions, 'messages': count, 'outputs': outputs,
            'fallen': bool(getattr(loop.driver, 'fallen', False))}


def _wrench(now_s, frame, force_n):
    from footstep_planner.types import WrenchSample
    return WrenchSample(now_s, frame, np.asarray(force_n, dtype=np.float64), np.zeros(3))


def steps_close(a: list, b: list, position_tol_m: float = 1e-3,
                time_tol_s: float = 1e-3) -> bool:
    """
    Return whether two decision lists take the same steps.

    Same count and sides, positions within ``position_tol_m`` (m), landing and replan times
    within ``time_tol_s`` (s).
    """
    if len(a) != len(b):
        return False
    for pa, pb in zip(a, b):
        if abs(pa['t_s'] - pb['t_s']) > time_tol_s:
            return False
        sa, sb = pa.get('steps', []), pb.get('steps', [])
        if len(sa) != len(sb):
            return False
        for x, y in zip(sa, sb):
            if x['side'] != y['side'] or math.hypot(x['x'] - y['x'], x['y'] - y['y']) > \
                    position_tol_m or abs(x['t_land_s'] - y['t_land_s']) > time_tol_s:
                return False
    return True
