# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmarks of the message adapters and the hardware bridge's tick (no DDS).

Figures (medians and p99 over many calls, us):
- ``trajectory_build_40x12_us``: JointPlan window -> JointTrajectory, fresh messages, and
  ``_pooled_us`` with ``TrajectoryBuilder`` (the tick's path); ``trajectory_pooled_ratio``
  = pooled / fresh (the naive build's earlier figure: doc/design/bags_demo.md);
- ``trajectory_validate_40x12_us``: ``trajectory_to_arrays`` with limits (the bridge's
  check of every incoming trajectory);
- ``bridge_tick_us``: ``BridgeCore.tick`` on the mock following a trajectory (command
  sampling, guard, driver write, 1 ms of simulated robot), ``mock_step_us`` alone, and
  ``state_messages_us``: refilling the six state messages (publishing not included);
- ``bridge_tick_ratio_vs_baseline``: the tick over a same-run numpy baseline (twelve
  12-element array operations), since these machines are shared and noisy.
"""
from __future__ import annotations

from footstep_planner.bench.stats import summarize_us, time_calls
import numpy as np


def _plan(n: int):
    from footstep_planner.types import JointPlan
    import hrp3l_description as hrp
    rng = np.random.default_rng(0)
    q = hrp.standing_leg_angles() + 0.05 * rng.standard_normal((n, 12))
    return JointPlan(0.0, 0.005, hrp.JOINT_NAMES, q, 0.1 * rng.standard_normal((n, 12)),
                     np.zeros((n, 2)), 0.0, 0, True, True)


def run(quick: bool = False) -> dict:
    """
    Time the trajectory adapters, the bridge's tick and a numpy baseline.

    Args:
        quick: few runs (smoke test) instead of the full benchmark.

    Returns:
        ``{name: figures}`` as the module docstring lists them (us, and ratios).

    """
    runs = 300 if quick else 5000
    fresh, pooled, validate = _trajectory_timings(runs)
    ticks, step, states = _bridge_timings(runs)
    base = _numpy_baseline(runs)
    return {
        'trajectory_build_40x12_us': summarize_us(fresh),
        'trajectory_build_40x12_pooled_us': summarize_us(pooled),
        'trajectory_pooled_ratio': float(np.median(pooled) / np.median(fresh)),
        'trajectory_validate_40x12_us': summarize_us(validate),
        'bridge_tick_us': summarize_us(ticks),
        'mock_step_us': summarize_us(step),
        'state_messages_us': summarize_us(states),
        'numpy_baseline_us': summarize_us(base),
        'bridge_tick_ratio_vs_baseline': float(np.median(ticks) / np.median(base)),
    }


def _trajectory_timings(runs: int) -> tuple:
    """Return durations (s) of a 40x12 window built fresh, built pooled, and validated."""
    import hrp3l_description as hrp
    import msg_adapters as ma
    plan = _plan(1000)
    builder = ma.TrajectoryBuilder(max_points=40)
    fresh = time_calls(lambda: ma.joint_plan_to_trajectory(plan, 100, 140), runs)
    pooled = time_calls(lambda: builder.build(plan, 100, 140, stamp_s=0.0), runs)
    msg = ma.joint_plan_to_trajectory(plan, 100, 140)
    lower, upper, vel = hrp.joint_limits()
    limits = np.stack([lower, upper], axis=1)
    validate = time_calls(lambda: ma.trajectory_to_arrays(msg, hrp.JOINT_NAMES, limits, vel),
                          runs)
    return fresh, pooled, validate


def _bridge_timings(runs: int) -> tuple:
    """Return durations (s) of the bridge tick on the mock, the mock's step, state messages."""
    from footstep_planner.bridge.core import BridgeCore
    from footstep_planner.bridge.drivers.mock.driver import MockDriver
    from footstep_planner.bridge.params import BRIDGE_PARAMS
    from footstep_planner.config import resolve
    import hrp3l_description as hrp
    import msg_adapters as ma
    params = resolve(BRIDGE_PARAMS, {'watchdog_timeout_s': 60.0})
    core = BridgeCore(MockDriver(), params, hrp.joint_limits())
    core.arm(0.0)
    slow = _plan(2001)  # 10 s at 5 ms: the tick interpolates all along
    slow.positions[:] = hrp.standing_leg_angles() + 0.05 * np.sin(
        np.linspace(0, 6.28, 2001))[:, None]
    slow.velocities[:] = 0.0
    core.on_trajectory(ma.joint_plan_to_trajectory(slow), 0.0)
    clock = {'t': 0.0}

    def tick():
        clock['t'] += 0.001
        core.tick(clock['t'])

    ticks = time_calls(tick, min(runs, 5000))
    driver = core.driver
    step = time_calls(lambda: driver.step(0.001), runs)
    msgs = ma.RobotStateMessages(driver.joint_names)

    def state():
        msgs.joint_state(driver.read_joints())
        left, right = driver.read_wrenches()
        msgs.wrench(left)
        msgs.wrench(right)
        msgs.imu(driver.read_imu())
        com, zmp = driver.read_estimate()
        msgs.com_state(com)
        msgs.zmp(zmp)

    return ticks, step, time_calls(state, runs)


def _numpy_baseline(runs: int):
    """Return durations (s) of twelve 12-element numpy operations: the same-run baseline."""
    a = np.ones(12)
    b = np.ones(12)

    def baseline():
        for _ in range(12):
            np.multiply(a, 1.0000001, out=b)

    return time_calls(baseline, runs)
