# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The trigger's pipeline: one heavy stage a tick, the window in the next tick at its act time.

The decision (prediction + replan) in the trigger tick, the first window and its message in
the next, the retry ladder one stage a tick; the act time counts the extra ticks; an
infeasible replan never replaces a running plan; no sample is judged meanwhile.
"""
import dataclasses

from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.runtime.trigger_pipeline import PIPELINE_TICKS
import msg_adapters as ma
from pipeline_ticks import MAX_CONFIRM_TICKS, push_pipeline
from planner_samples import standing_inputs
import pytest


def _count_heavy(runtime, monkeypatch, spoil_first: int = 0) -> list:
    """
    Count each tick's replans and first windows: ``[(replans, windows)]``, appended per call.

    The first ``spoil_first`` windows are made infeasible (the retry ladder then runs).
    """
    log, replan, window = [], runtime.planner.replan, runtime.whole_body.first_window

    def counted_replan(state, first_step_time_min_s=None, zero_step=True):
        log.append('replan')
        return replan(state, first_step_time_min_s=first_step_time_min_s, zero_step=zero_step)

    def counted_window(plan, n_frames=None):
        log.append('window')
        out = window(plan, n_frames)
        if log.count('window') <= spoil_first:
            out = dataclasses.replace(out, feasible=False, reason='made infeasible by the test')
        return out
    monkeypatch.setattr(runtime.planner, 'replan', counted_replan)
    monkeypatch.setattr(runtime.whole_body, 'first_window', counted_window)
    return log


def _per_tick(runtime, log, t_s, com, vel, ticks) -> list:
    """Tick ``ticks`` times from ``t_s`` (s) with a pushed sample: the heavy calls per tick."""
    out = []
    for k in range(ticks):
        n = len(log)
        t = t_s + k * 1e-3
        standing_inputs(runtime, t, com, vel)
        res = runtime.tick(t)
        out.append((res.stage, tuple(log[n:]),
                    [topic for topic, _ in res.outputs if topic != '/diagnostics']))
    return out


def test_the_decision_is_taken_in_the_trigger_tick_and_the_window_sent_in_the_next(
        runtime, monkeypatch):
    log = _count_heavy(runtime, monkeypatch)
    standing_inputs(runtime, 10.0)
    runtime.tick(10.0)
    ticks = _per_tick(runtime, log, 10.001, (0.035, 0.0), (0.5, 0.0), 3)
    assert ticks[0][:2] == ('decision', ('replan',)) and 'joint_trajectory' not in ticks[0][2]
    assert ticks[1][:2] == ('first window', ('window',))
    assert ticks[1][2].count('joint_trajectory') == 1 and 'planner_decision' in ticks[1][2]
    assert ticks[2][:2] == ('refinement', ())   # the refinement follows as before
    assert runtime.pipeline_ticks == PIPELINE_TICKS == 1


def test_the_window_starts_at_the_act_time_after_the_tick_that_sends_it(runtime):
    standing_inputs(runtime, 12.0)
    runtime.tick(12.0)
    late = runtime.late_first_windows
    res = push_pipeline(runtime, 12.001)
    (k, msg), = res.topic('joint_trajectory')
    stamp_s = ma.time_to_s(msg.header.stamp)
    p = runtime.params
    # the trigger tick, the sending tick, the output delay, the margin: explicitly
    want_s = 12.001 + 2 * p['node.tick_period_s'] + runtime.output_delay.estimate_s + \
        p['node.command_margin_s']
    assert stamp_s == pytest.approx(want_s, abs=1e-9) == runtime.plan.t0_s
    assert ma.duration_to_s(msg.points[0].time_from_start) == 0.0
    # after the end of the sending tick and the output delay, with the margin to spare
    sent_at_s = res.times[k] + p['node.tick_period_s']
    assert stamp_s - (sent_at_s + runtime.output_delay.estimate_s) == pytest.approx(
        p['node.command_margin_s'], abs=1e-9)
    assert runtime.late_first_windows == late


def test_the_retry_ladder_runs_one_heavy_stage_a_tick(runtime, monkeypatch):
    log = _count_heavy(runtime, monkeypatch, spoil_first=2)   # the first and one rung's
    standing_inputs(runtime, 14.0)
    runtime.tick(14.0)
    ticks = _per_tick(runtime, log, 14.001, (-0.035, 0.0), (-0.5, 0.0), 12)
    heavy = [calls for _, calls, _ in ticks]
    assert all(len(calls) <= 1 for calls in heavy), ticks   # never two in one tick
    sent = [k for k, (_, _, topics) in enumerate(ticks) if 'joint_trajectory' in topics]
    assert len(sent) == 1 and heavy[sent[0]] == ('window',)
    # every tick from the decision to the window sent did one stage: a replan or a window
    assert all(len(calls) == 1 for calls in heavy[:sent[0] + 1]), ticks
    assert ticks[sent[0]][0].endswith('window') and log.count('window') == 3
    assert [stage for stage, _, _ in ticks[:2]] == ['decision', 'first window']
    assert runtime.plan.feasible and runtime._commanding()
    assert runtime.plan.t0_s == pytest.approx(runtime.act_time_s(14.001 + sent[0] * 1e-3),
                                              abs=1e-9)


def test_an_infeasible_replan_in_the_pipeline_never_replaces_a_running_plan(
        runtime, monkeypatch):
    standing_inputs(runtime, 16.0)
    runtime.tick(16.0)
    push_pipeline(runtime, 16.001)
    running = runtime.plan
    assert runtime._commanding()
    log = _count_heavy(runtime, monkeypatch, spoil_first=100)
    res = push_pipeline(runtime, 16.06, com=(0.25, 0.0), vel=(1.2, 0.0))
    assert res.replanned and res.stages == ['decision', 'first window']
    assert log == ['replan', 'window']                  # no ladder while a plan runs
    assert runtime.plan is running and runtime._commanding()
    assert not res.topic('joint_trajectory')
    assert runtime.planner.last_plan is running


def test_no_sample_is_judged_while_the_pipeline_runs(runtime, monkeypatch):
    log = _count_heavy(runtime, monkeypatch, spoil_first=1)   # the ladder: several ticks
    standing_inputs(runtime, 18.0)
    runtime.tick(18.0)
    replans = runtime.replans
    standing_inputs(runtime, 18.001, (-0.035, 0.0), (-0.5, 0.0))
    assert runtime.tick(18.001).stage == 'decision'
    t, stages = 18.001, []
    while runtime._pending_replan is not None:
        t += 1e-3
        # far off the plan and stamped after its act time: judged, it would trigger
        standing_inputs(runtime, t + 0.04, (0.2, 0.0), (1.0, 0.0))
        res = runtime.tick(t)
        assert not res.replanned
        stages.append(res.stage)
    assert runtime.replans == replans + 1 and len(stages) >= 3 and log.count('window') >= 2
    # once it concluded, the samples are judged: off the plan for OFF_PLAN_CONFIRM_S
    fired = []
    for k in range(1, MAX_CONFIRM_TICKS + 1):
        standing_inputs(runtime, t + k * 1e-3 + 0.04, (0.2, 0.0), (1.0, 0.0))
        if runtime.tick(t + k * 1e-3).replanned:
            fired.append(k)
            break
    assert fired, 'the off-plan sample was never judged after the pipeline concluded'


def test_deterministic_work_gives_the_same_outputs_in_the_same_ticks():
    runs = []
    for _ in range(2):
        rt = PlannerRuntime({'node.deterministic_work': True})
        rt.warm_up()
        standing_inputs(rt, 20.0)
        rt.tick(20.0)
        out = []
        for k in range(1, 40):
            t = 20.0 + k * 1e-3
            if k == 1:
                standing_inputs(rt, t, (0.035, 0.0), (0.5, 0.0))
            else:
                com, vel = rt.planner.trigger.reference_state(t)
                standing_inputs(rt, t, tuple(com), tuple(vel))
            res = rt.tick(t)
            out.append((res.stage, [topic for topic, _ in res.outputs]))
        runs.append(out)
    assert runs[0] == runs[1]
    assert runs[0][0][0] == 'decision' and 'joint_trajectory' in runs[0][1][1]


def test_a_zero_step_plan_with_an_infeasible_window_ends_without_the_ladder(runtime,
                                                                            monkeypatch):
    # the ladder retries slower first steps: a plan without steps has none (it raised an
    # IndexError in the tick before)
    log = _count_heavy(runtime, monkeypatch, spoil_first=1)
    standing_inputs(runtime, 14.0)
    runtime.tick(14.0)
    ticks = _per_tick(runtime, log, 14.001, (0.035, 0.0), (0.0, 0.0), 3)
    assert ticks[0][:2] == ('decision', ('replan',))
    assert not runtime.plan.footsteps and ticks[1][:2] == ('first window', ('window',))
    assert 'planner_decision' in ticks[1][2] and log.count('replan') == 1
