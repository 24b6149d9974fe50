# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the planner node's tick: the node's own ``PlannerRuntime`` and parameter file.

Steady tick: inputs fresh, no trigger (target median <= 50 us). A trigger runs as a
pipeline over consecutive ticks (``runtime.trigger_pipeline``): the decision (prediction to
the act time + replan), then the first whole-body window + its JointTrajectory message, and
with the first window infeasible and nothing running the retry ladder one stage a tick;
then the refinement (with the deferred work in what is left of ``node.work_budget_s``).
Reported: every stage-tick (p50 / p99 over the pushes), the worst tick of a trigger (the
decision to the window sent; target p99 <= 500 us), also without the pushes that ran the
retry ladder, and the latency from the trigger sample to the first window sent, in ticks
and in us on the 1 ms grid. Beside it in the same run, on the same sample: the prediction
to the act time and the replan from the predicted state (the ratio shows what the worst
tick adds), and the prediction 50 ms ahead under a running plan. The runtime reads
``config/planner.yaml`` as the node does, and the ticks run under the node's
garbage-collector regime (``collector.TickCollector``). The first whole-body window, its
message and its refinement are timed alone, on the same plans, in a pass of their own;
``tick_trigger_stages_median_us`` puts the stages' medians beside the worst tick's.
"""
from __future__ import annotations

import time

from footstep_planner.bench.stats import summarize_counts, summarize_us
from footstep_planner.runtime.collector import TickCollector
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.runtime.trigger_pipeline import PIPELINE_TICKS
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
    Time the steady tick and a trigger's ticks, with the replan and the prediction beside.

    Args:
        quick: few runs (smoke test) instead of the full benchmark.

    Returns:
        ``{name: figures}``: durations as ``summarize_us`` gives them (us), per stage-tick
        and for the worst tick of a trigger, the latency to the first window sent (ticks,
        us), the worst tick over the replan (ratio) and whether both targets are met.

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
    trig, per_stage, plans = _trigger_ticks(runtime, 30 if quick else 1000, t_s)
    window_only, refine_only, message_only = _window_and_message(runtime, plans)
    worst, retried = trig['worst'], trig['retried']
    stages = {'prediction': trig['predict_standing'], 'replan': trig['replan_only'],
              'first_window': window_only, 'message': message_only}
    medians = {name: float(np.median(v) * 1e6) for name, v in stages.items()}
    medians['sum'] = float(sum(medians.values()))
    medians['trigger_tick'] = float(np.median(worst) * 1e6)
    medians['refine_next_tick'] = float(np.median(refine_only) * 1e6)
    return {
        'tick_steady_us': summarize_us(steady),
        'tick_steady_median_us': float(np.median(steady) * 1e6),
        'tick_trigger_us': summarize_us(worst),
        'tick_trigger_without_retry_us': summarize_us(worst[~retried] if (~retried).any()
                                                      else worst),
        'tick_trigger_retried': int(retried.sum()),
        'tick_trigger_stage_ticks_us': {name: summarize_us(v) for name, v in
                                        sorted(per_stage.items())},
        'tick_trigger_latency_ticks': summarize_counts(trig['latency_ticks']),
        'tick_trigger_latency_us': summarize_us(trig['latency']),
        'tick_trigger_stages_median_us': medians,
        'tick_trigger_replan_only_us': summarize_us(trig['replan_only']),
        'tick_trigger_ratio_vs_replan': float(np.median(worst) /
                                              np.median(trig['replan_only'])),
        'tick_trigger_first_window_only_us': summarize_us(window_only),
        'tick_trigger_refine_only_us': summarize_us(refine_only),
        'tick_trigger_message_only_us': summarize_us(message_only),
        'tick_prediction_standing_us': summarize_us(trig['predict_standing']),
        'tick_prediction_50ms_command_us': summarize_us(trig['predict_command']),
        'tick_targets_met': bool(np.median(steady) <= 50e-6 and
                                 np.percentile(worst, 99) <= 500e-6),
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


def _push(rng) -> tuple:
    """Return a push: the COM just past the 0.03 m trigger (m), 0.2-0.7 m/s at random."""
    speed = rng.uniform(0.2, 0.7)
    ang = rng.uniform(0, 2 * np.pi)
    return (0.035 * np.cos(ang), 0.035 * np.sin(ang)), (speed * np.cos(ang),
                                                        speed * np.sin(ang))


def _trigger_ticks(runtime: PlannerRuntime, n: int, t: float) -> tuple:
    """
    Time ``n`` triggers tick by tick and, beside each, its prediction and replan alone.

    Each push starts from standing at (0, 0) (``_push``) and runs its pipeline to the tick
    after the one that concludes it (the refinement). After that, on the same sample: the
    prediction 50 ms ahead under the running plan, then standing the prediction to the act
    time as the trigger tick makes it and the replan from the predicted state. Returns
    ``({name: per push}`` (``worst`` tick of the pipeline s, ``latency`` from the trigger
    sample to the window sent s, ``latency_ticks``, ``retried`` bool, ``replan_only``,
    ``predict_standing``, ``predict_command`` s), ``{stage: tick durations s}``, the plans
    made).
    """
    names = ('worst', 'latency', 'latency_ticks', 'replan_only', 'predict_standing',
             'predict_command')
    out = {name: np.empty(n) for name in names}
    out['retried'] = np.zeros(n, dtype=bool)
    per_stage: dict = {}
    rng = np.random.default_rng(7)
    plans = []
    for i in range(n):
        com, vel = _push(rng)
        runtime.reset()
        t += 1.0
        _standing_inputs(runtime, t)      # the trigger's origin: standing at (0, 0)
        runtime.tick(t)
        t_trigger = t + runtime.params['node.tick_period_s']
        t, plan = _one_pipeline(runtime, t_trigger, com, vel, out, i, per_stage)
        plans.append(plan)
        _baselines(runtime, ComState(t_trigger, np.array([*com, 0.62]),
                                     np.array([*vel, 0.0])), out, i)
    out['latency_ticks'] = out['latency_ticks'].astype(int)
    return out, {name: np.asarray(v) for name, v in per_stage.items()}, plans


def _one_pipeline(runtime: PlannerRuntime, t: float, com, vel, out: dict, i: int,
                  per_stage: dict) -> tuple:
    """
    Tick one push's pipeline from its trigger at ``t`` (s): ``(last tick's time s, plan)``.

    Fills push ``i`` of ``out`` and each tick's duration (s) under its stage in
    ``per_stage``; the stage of the tick after the conclusion is ``refinement``.
    """
    period = runtime.params['node.tick_period_s']
    _standing_inputs(runtime, t, com, vel)
    res = runtime.tick(t)
    if not res.replanned:
        raise RuntimeError('the pushed state did not trigger a replan')
    plan, worst, k, sent_k, sent_s = res.plan, res.duration_s, 0, None, None
    per_stage.setdefault(res.stage, []).append(res.duration_s)
    while runtime._pending_replan is not None:   # one stage a tick, to the conclusion
        t, k = t + period, k + 1
        _standing_inputs(runtime, t, com, vel)
        res = runtime.tick(t)
        per_stage.setdefault(res.stage, []).append(res.duration_s)
        worst = max(worst, res.duration_s)
        out['retried'][i] |= any('retried' in event for event in res.events)
        if any(topic == 'joint_trajectory' for topic, _ in res.outputs):
            sent_k, sent_s = k, res.duration_s
    t += period
    _standing_inputs(runtime, t, com, vel)
    res = runtime.tick(t)
    per_stage.setdefault(res.stage or 'after', []).append(res.duration_s)
    out['worst'][i] = worst
    # nothing sent (every window infeasible): the conclusion's tick stands in
    out['latency_ticks'][i] = k if sent_k is None else sent_k
    out['latency'][i] = (k if sent_k is None else sent_k) * period + (
        res.duration_s if sent_s is None else sent_s)
    return t, runtime.plan if runtime.plan is not None else plan


def _baselines(runtime: PlannerRuntime, sample: ComState, out: dict, i: int) -> None:
    """Time push ``i``'s prediction and replan alone, from its trigger ``sample``."""
    clock = time.perf_counter
    state = runtime.planner_state(sample.stamp_s, sample)
    t = sample.stamp_s
    t0 = clock()
    runtime.predicted_state(state, state.time_s + 0.05)   # under the running plan
    out['predict_command'][i] = clock() - t0
    runtime.planner.reset()
    t0 = clock()
    predicted = runtime.predicted_state(state, runtime.act_time_s(t, PIPELINE_TICKS))
    t1 = clock()
    runtime.planner.replan(predicted)
    out['replan_only'][i] = clock() - t1
    out['predict_standing'][i] = t1 - t0


def _window_and_message(runtime: PlannerRuntime, plans: list) -> tuple:
    """
    Return durations (s) of the first window, its refinement and its message, per plan.

    The refinement is what the tick after the trigger does first (``refine_window``).
    """
    n = len(plans)
    window_only, refine_only, message_only = np.empty(n), np.empty(n), np.empty(n)
    clock = time.perf_counter
    for i, plan in enumerate(plans):
        t0 = clock()
        window = runtime.whole_body.first_window(plan)
        window_only[i] = clock() - t0
        t0 = clock()
        runtime.trajectory_builder.build(window, 0, window.n_frames, stamp_s=plan.t0_s)
        message_only[i] = clock() - t0
        t0 = clock()
        runtime.whole_body.refine_window(plan)
        refine_only[i] = clock() - t0
    return window_only, refine_only, message_only
