"""Benchmarks of the planner node's tick (the same PlannerRuntime the node runs, with the
node's parameter file ``config/planner.yaml``, whose ``whole_body.window_s`` sets the first
window).

Steady tick: inputs fresh, no trigger (target median <= 50 us). Trigger tick: a pushed
state, prediction to the act time + replan + first whole-body window + JointTrajectory
message (target p99 <= 500 us). Baselines in the same run: the replan alone, so the ratio
shows what the tick adds, and the prediction alone (standing, and 50 ms under a running
plan's command). The ticks run under the node's garbage-collector regime
(``collector.TickCollector``: nothing collected inside a tick, young objects once a simulated
second). The trigger tick's other steps are timed alone beside it, on the same
plan: the first whole-body window (``WholeBodyGenerator.first_window``) and its message
(``TrajectoryBuilder.build``).
"""
from __future__ import annotations

import time

import numpy as np

from footstep_planner.bench.stats import summarize_us
from footstep_planner.collector import TickCollector
from footstep_planner.runtime import PlannerRuntime
from footstep_planner.types import ComState, JointStateSample, WrenchSample, ZmpSample


def standing_inputs(runtime: PlannerRuntime, now_s: float, com_xy=(0.0, 0.0),
                    com_vel_xy=(0.0, 0.0)) -> None:
    """Feed one sample of every input: a standing robot, or a pushed one."""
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
    period = runtime.params['node.tick_period_s']
    n_steady = 500 if quick else 20000
    t = 1.0
    standing_inputs(runtime, t)
    steady = np.empty(n_steady)
    for i in range(n_steady):
        t += period
        standing_inputs(runtime, t)
        steady[i] = runtime.tick(t).duration_s
        collector.after_tick(t)
    rng = np.random.default_rng(7)
    n_trig = 30 if quick else 1000
    trigger, replan_only = np.empty(n_trig), np.empty(n_trig)
    window_only, message_only = np.empty(n_trig), np.empty(n_trig)
    plans = []
    predict_standing, predict_command = np.empty(n_trig), np.empty(n_trig)
    for i in range(n_trig):
        speed = rng.uniform(0.2, 0.7)
        ang = rng.uniform(0, 2 * np.pi)
        vel = (speed * np.cos(ang), speed * np.sin(ang))
        com = (0.035 * np.cos(ang), 0.035 * np.sin(ang))  # just past the 0.03 m trigger
        runtime.reset()
        t += 1.0
        standing_inputs(runtime, t)      # the trigger's origin: standing at (0, 0)
        runtime.tick(t)
        collector.after_tick(t)
        t += period
        standing_inputs(runtime, t, com, vel)
        res = runtime.tick(t)
        collector.after_tick(t)
        if not res.replanned:
            raise RuntimeError('the pushed state did not trigger a replan')
        trigger[i] = res.duration_s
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
        plans.append(res.plan)
    # in a pass of their own, so that the trigger ticks above run as they always did
    for i, plan in enumerate(plans):
        t0 = time.perf_counter()
        window = runtime.whole_body.first_window(plan)
        window_only[i] = time.perf_counter() - t0
        t0 = time.perf_counter()
        runtime._builder.build(window, 0, window.n_frames, stamp_s=plan.t0_s)
        message_only[i] = time.perf_counter() - t0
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

