# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the planner node's tick: the node's own ``PlannerRuntime`` and parameter file.

Steady tick: inputs fresh, no trigger (target median <= 50 us). Trigger tick: a pushed
state, prediction to the act time + replan + first whole-body window + JointTrajectory
message (target p99 <= 500 us). Baselines in the same run: the replan alone, so the ratio
shows what the tick adds, and the prediction alone (standing, and 50 ms under a running
plan's command). The runtime reads ``config/planner.yaml`` as the node does, and the ticks
run under the node's garbage-collector regime (``collector.TickCollector``). The trigger
tick's other steps are timed alone beside it, on the same plans, in a pass of their own:
the first whole-body window and its message.
"""
from __future__ import annotations

import time

from footstep_planner.bench.stats import summarize_us
from footstep_planner.runtime.collector import TickCollector
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.types import ComState, JointStateSample, WrenchSample, ZmpSample
import numpy as np


def _standing_inputs(runtime: PlannerRuntime, now_s: float, com_xy=(0.0, 0.0),
                     com_vel_xy=(0.0, 0.0)) -> None:
    """Feed one sample of every input stamped ``now_s`` (s): standing, or pushed (m, m/s)."""
    import hrp3l_description as hrp
    weight = hrp.TOTAL_MASS_KG * 9.80665
    runtime.on_input('com_state', ComState(now_s, np.array([*com_xy, 0.62]),
                                           np.array([*com_vel_xy, 0.0])), now_s)
    runtime.on_input('zmp', ZmpSample(now_s, np.zeros(3)), now_s)
    for role, frame in (('lfsensor', 'lfsensor'), ('rfsensor', 'rfsensor')):
        runtime.on_input(role, WrenchSample(now_s, frame, np.array([0.0, 0.0, weight / 2]),
                                            np.zeros(3)), now_s)
    runtime.on_input('joint_states', JointStateSample(now_s, hrp.JOINT_NAMES,
                                                      hrp.standing_leg_angles(),
                                                      np.zeros(12)), now_s)


def run(quick: bool = False) -> dict:
    """
    Time the steady and the trigger tick, with the replan and the prediction as baselines.

    Args:
        quick: few runs (smoke test) instead of the full benchmark.

    Returns:
        ``{name: figures}``: durations as ``summarize_us`` gives them (us), the trigger tick
        over the replan (ratio) and whether both targets are met.

    Raises:
        RuntimeError: the pushed state did not trigger a replan.

    """
    collector = TickCollector(period_s=1.0)   # as planner_node
    try:
        return _run(quick, collector)
    finally:
        collector.stop()


def _run(quick: bool, collector: TickCollector) -> dict:
    from footstep_planner.config import load_param_file
    runtime = PlannerRuntime(load_param_file())   # as the node runs: config/planner.yaml
    runtime.warm_up()
    collector.start()
    steady, t_s = _steady_ticks(runtime, 500 if quick else 20000, collector)
    trigger, replan_only, predict_standing, predict_command, plans = _trigger_ticks(
        runtime, 30 if quick else 1000, t_s)
    window_only, message_only = _window_and_message(runtime, plans)
    return {
        'tick_steady_us': summarize_us(steady),
        'tick_trigger_us': summarize_us(trigger),
        'tick_trigger_replan_only_us': summarize_us(replan_only),
        'tick_trigger_ratio_vs_replan': float(np.median(trigger) / np.median(replan_only)),
        'tick_trigger_first_window_only_us': summarize_us(window_only),
        'tick_trigger_message_only_us': summarize_us(message_only),
        'tick_prediction_standing_us': summarize_us(predict_standing),
        'tick_prediction_50ms_command_us': summarize_us(predict_command),
        'tick_targets_met': bool(np.median(steady) <= 50e-6 and
                                 np.percentile(trigger, 99) <= 500e-6),
    }


def _steady_ticks(runtime: PlannerRuntime, n: int, collector: TickCollector) -> tuple:
    """Return ``n`` tick durations (s) of a standing robot, and the last tick's time (s)."""
    period = runtime.params['node.tick_period_s']
    t = 1.0
    _standing_inputs(runtime, t)
    steady = np.empty(n)
    for i in range(n):
        t += period
        _standing_inputs(runtime, t)
        steady[i] = runtime.tick(t).duration_s
        collector.after_tick(t)
    return steady, t


def _trigger_ticks(runtime: PlannerRuntime, n: int, t: float) -> tuple:
    """
    Return durations (s) of ``n`` trigger ticks and of their baselines, pushes at random.

    Each push starts from standing at (0, 0), the COM just past the 0.03 m trigger with a
    0.2-0.7 m/s velocity in a random direction; then the replan alone and the prediction
    (to the act time standing, and 50 ms ahead under the running plan) are timed on the
    same state. Durations: (trigger, replan only, prediction standing, prediction under
    the command), and the plans made.
    """
    period = runtime.params['node.tick_period_s']
    rng = np.random.default_rng(7)
    trigger, replan_only = np.empty(n), np.empty(n)
    predict_standing, predict_command = np.empty(n), np.empty(n)
    plans = []
    for i in range(n):
        speed = rng.uniform(0.2, 0.7)
        ang = rng.uniform(0, 2 * np.pi)
        vel = (speed * np.cos(ang), speed * np.sin(ang))
        com = (0.035 * np.cos(ang), 0.035 * np.sin(ang))  # just past the 0.03 m trigger
        runtime.reset()
        t += 1.0
        _standing_inputs(runtime, t)      # the trigger's origin: standing at (0, 0)
        runtime.tick(t)
        t += period
        _standing_inputs(runtime, t, com, vel)
        res = runtime.tick(t)
        if not res.replanned:
            raise RuntimeError('the pushed state did not trigger a replan')
        trigger[i] = res.duration_s
        plans.append(res.plan)
        state = runtime.planner_state(t)
        t0 = time.perf_counter()
        runtime.predicted_state(state, state.time_s + 0.05)   # under the running plan
        predict_command[i] = time.perf_counter() - t0
        runtime.planner.reset()
        t0 = time.perf_counter()
        runtime.predicted_state(state, runtime.act_time_s(t))  # standing: ZMP held
        predict_standing[i] = time.perf_counter() - t0
        t0 = time.perf_counter()
        runtime.planner.replan(state)
        replan_only[i] = time.perf_counter() - t0
    return trigger, replan_only, predict_standing, predict_command, plans


def _window_and_message(runtime: PlannerRuntime, plans: list) -> tuple:
    """Return durations (s) of the first whole-body window and of its message, per plan."""
    window_only, message_only = np.empty(len(plans)), np.empty(len(plans))
    for i, plan in enumerate(plans):
        t0 = time.perf_counter()
        window = runtime.whole_body.first_window(plan)
        window_only[i] = time.perf_counter() - t0
        t0 = time.perf_counter()
        runtime.trajectory_builder.build(window, 0, window.n_frames, stamp_s=plan.t0_s)
        message_only[i] = time.perf_counter() - t0
    return window_only, message_only
