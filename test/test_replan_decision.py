# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The replan decision: dated at the act time, first window in the next tick, decision said."""
import dataclasses

from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.runtime.trigger_pipeline import RETRY_TRIES
import hrp3l_description as hrp
import msg_adapters as ma
import numpy as np
from pipeline_ticks import push_pipeline
from planner_samples import standing_inputs
import pytest
from runtime_ticks import echo_probes


def test_push_replans_and_sends_the_first_window_in_the_next_tick(runtime):
    standing_inputs(runtime, 20.0)
    runtime.tick(20.0)
    res = push_pipeline(runtime, 20.001)
    assert res.replanned and res.plan is not None
    traj = res.topic('joint_trajectory')
    assert [k for k, _ in traj] == [1]
    msg = traj[0][1]
    assert list(msg.joint_names) == list(hrp.JOINT_NAMES)
    # dated when it will act: after the trigger tick, the tick that sends it, the output
    # delay and the margin
    act_s = 20.001 + runtime.params['node.tick_period_s'] + sum(runtime.params[k] for k in (
        'node.tick_period_s', 'node.output_delay_s', 'node.command_margin_s'))
    assert ma.time_to_s(msg.header.stamp) == pytest.approx(act_s, abs=1e-6)
    times = [ma.duration_to_s(p.time_from_start) for p in msg.points]
    assert np.all(np.diff(times) > 0)
    window_s = runtime.whole_body.params['whole_body.window_s']
    assert abs(len(msg.points) * runtime.dt_s - window_s) <= runtime.dt_s
    assert all(v == 0.0 for v in msg.points[-1].velocities)
    assert runtime.replans >= 1 and runtime.replan_latency_s > 0


def test_each_replan_says_its_decision_with_the_sample_and_the_act_time(runtime):
    standing_inputs(runtime, 25.0)
    runtime.tick(25.0)
    res = push_pipeline(runtime, 25.001)
    assert res.replanned
    decisions = [(k, ma.time_reference_to_decision(m))
                 for k, m in res.topic('planner_decision')]
    assert len(decisions) == 1 and decisions[0][0] == 1   # said where it is concluded
    d = decisions[0][1]
    assert d.sample_stamp_s == pytest.approx(25.001, abs=1e-9)
    assert d.act_time_s == pytest.approx(runtime.act_time_s(25.001, 1), abs=1e-9)
    assert d.what.endswith('adopted')


def test_a_standing_state_predicted_ahead_keeps_its_zmp_and_moves_by_the_lipm(runtime):
    standing_inputs(runtime, 26.0, (0.01, 0.0), (0.1, 0.0))
    state = runtime.planner_state(26.0)
    ahead = runtime.predicted_state(state, 26.05)
    assert ahead.time_s == pytest.approx(26.05) and ahead.zmp == state.zmp
    assert ahead.com[0] > state.com[0] and ahead.com_vel[0] > state.com_vel[0]


def test_the_first_plan_is_dated_with_the_delay_the_probes_measured(runtime):
    t = 20.0
    for k in range(301):   # 0.3 s standing: three probes, echoed 50 ms later
        t = 20.0 + k * 1e-3
        standing_inputs(runtime, t)
        echo_probes(runtime, runtime.tick(t), 0.050)
    assert runtime.output_delay.estimate_s == pytest.approx(0.050, abs=1e-9)
    res = push_pipeline(runtime, t + 0.001)
    assert res.replanned and not res.topic('output_probe')   # no probe in its ticks
    traj = res.topic('joint_trajectory')
    act_s = t + 0.001 + 2 * runtime.params['node.tick_period_s'] + 0.050 + \
        runtime.params['node.command_margin_s']
    assert ma.time_to_s(traj[0][1].header.stamp) == pytest.approx(act_s, abs=1e-6)
    diag = runtime.diagnostics(t)['output_delay']
    assert diag['source'] == 'probe' and diag['probe']['p99'] == pytest.approx(50.0)


# ------------------------------------------------------- an infeasible first window
def _make_infeasible(window):
    return dataclasses.replace(window, feasible=False, reason='made infeasible by the test')


def test_an_infeasible_first_window_with_nothing_running_is_retried_with_a_slower_step(
        runtime, monkeypatch):
    calls, real = [], runtime.whole_body.first_window

    def first_window(plan, n_frames=None):
        calls.append(plan)
        window = real(plan, n_frames)
        return _make_infeasible(window) if len(calls) == 1 else window
    monkeypatch.setattr(runtime.whole_body, 'first_window', first_window)
    standing_inputs(runtime, 60.0)
    runtime.tick(60.0)
    res = push_pipeline(runtime, 60.001, com=(-0.035, 0.0), vel=(-0.5, 0.0))
    assert len(calls) == 2 and res.plan is calls[0] and runtime.plan is calls[1]
    assert runtime.plan.feasible
    retry_s = runtime.params['node.retry_first_step_time_min_s']
    assert runtime.plan.footsteps[0].t_land_s - runtime.plan.t0_s >= retry_s - 0.003
    assert any('retried with the first landing' in e and e.endswith('feasible')
               for e in res.events), res.events
    # one stage a tick: the rung's replan, then its window, dated for the tick that sends it
    assert res.stages == ['decision', 'first window', 'rung replan', 'rung window']
    traj = res.topic('joint_trajectory')
    assert [k for k, _ in traj] == [3] and runtime.planner.last_plan is runtime.plan
    assert ma.time_to_s(traj[0][1].header.stamp) == pytest.approx(
        runtime.act_time_s(res.times[3]), abs=1e-9) == runtime.plan.t0_s


def _past_the_joint_limits(window):
    """Return ``window`` infeasible and with velocities 100 times past the joint limits."""
    return dataclasses.replace(_make_infeasible(window), velocities=window.velocities * 100.0
                               + np.sign(window.velocities + 1e-12) * 100.0)


def _trajectories(res) -> list:
    return [m for _, m in res.topic('joint_trajectory')]


def _decision(res):
    return next(ma.time_reference_to_decision(m) for _, m in res.topic('planner_decision'))


def test_a_failed_retry_sends_the_first_plans_window_as_the_least_bad(runtime, monkeypatch):
    calls, real = [], runtime.whole_body.first_window

    def first_window(plan, n_frames=None):
        calls.append(plan)
        return _make_infeasible(real(plan, n_frames))
    monkeypatch.setattr(runtime.whole_body, 'first_window', first_window)
    standing_inputs(runtime, 62.0)
    runtime.tick(62.0)
    sent_before, late = runtime.least_bad_sent, runtime.late_first_windows
    res = push_pipeline(runtime, 62.001, com=(-0.035, 0.0), vel=(-0.5, 0.0))
    assert res.replanned and len(_trajectories(res)) == 1 and res.plan is calls[0]
    # the last resort: the decision's plan planned again, for the tick that sends it
    assert 3 <= len(calls) <= 2 + RETRY_TRIES and runtime.plan is calls[-1]
    assert runtime.planner.last_plan is runtime.plan and res.stages[-1] == 'last window'
    assert runtime.plan.t0_s == pytest.approx(runtime.act_time_s(res.times[-1]), abs=1e-9)
    assert runtime.late_first_windows == late
    assert runtime._commanding() and runtime.least_bad_sent == sent_before + 1
    assert any('sent as the least bad' in e for e in res.events), res.events
    assert _decision(res).what.endswith('adopted the least-bad window')


def test_a_least_bad_window_past_the_joint_limits_is_not_sent(runtime, monkeypatch):
    real = runtime.whole_body.first_window

    def first_window(plan, n_frames=None):
        return _past_the_joint_limits(real(plan, n_frames))
    monkeypatch.setattr(runtime.whole_body, 'first_window', first_window)
    standing_inputs(runtime, 63.0)
    runtime.tick(63.0)
    res = push_pipeline(runtime, 63.001, com=(-0.035, 0.0), vel=(-0.5, 0.0))
    assert res.replanned and not _trajectories(res) and not runtime._commanding()
    assert any('nothing sent' in e for e in res.events), res.events
    assert _decision(res).what.endswith(': adopted')


def _limits_from(runtime, monkeypatch, limit_s):
    """Make every plan asked for a first landing later than ``limit_s`` (s) past the limits."""
    asked, replan = [], runtime.planner.replan

    def replan_within(state, first_step_time_min_s=None, zero_step=True):
        plan = replan(state, first_step_time_min_s=first_step_time_min_s, zero_step=zero_step)
        asked.append((first_step_time_min_s, plan))
        if first_step_time_min_s is not None and first_step_time_min_s > limit_s:
            plan.feasible, plan.reason = False, 'made past the step limits by the test'
        return plan
    monkeypatch.setattr(runtime.planner, 'replan', replan_within)
    return asked


def test_a_retry_takes_the_slowest_first_step_within_the_limits_never_one_past(
        runtime, monkeypatch):
    calls, real = [], runtime.whole_body.first_window

    def first_window(plan, n_frames=None):   # the whole body of any retry passes
        calls.append(plan)
        window = real(plan, n_frames)
        if len(calls) == 1:
            return _make_infeasible(window)
        return dataclasses.replace(window, feasible=True, reason='')
    monkeypatch.setattr(runtime.whole_body, 'first_window', first_window)
    asked = _limits_from(runtime, monkeypatch, 0.22)
    standing_inputs(runtime, 66.0)
    runtime.tick(66.0)
    res = push_pipeline(runtime, 66.001, com=(-0.035, 0.0), vel=(-0.8, 0.0))   # 0.17 s step
    retried = [t for t, _ in asked if t is not None]
    assert retried[0] == runtime.params['node.retry_first_step_time_min_s']
    assert retried == sorted(retried, reverse=True) and retried[-1] <= 0.22
    assert runtime.plan is calls[-1] is asked[-1][1] and runtime.plan.feasible
    # a rung past the step limits costs its replan's tick only
    assert res.stages == ['decision', 'first window'] + ['rung replan'] * len(retried) + [
        'rung window']
    past = [plan for t, plan in asked if t is not None and t > 0.22]
    assert len(past) == 2 and not any(plan is c for plan in past for c in calls)
    assert any('past the step limits' not in e and e.endswith('feasible')
               for e in res.events if 'retried' in e), res.events
    assert _trajectories(res)


def test_a_retry_past_the_step_limits_is_whole_body_checked_least_cost_first(
        runtime, monkeypatch):
    calls, real = [], runtime.whole_body.first_window

    def first_window(plan, n_frames=None):   # only plans past the step limits pass
        calls.append(plan)
        window = real(plan, n_frames)
        if plan.feasible:
            return _make_infeasible(window)
        return dataclasses.replace(window, feasible=True, reason='')
    monkeypatch.setattr(runtime.whole_body, 'first_window', first_window)
    asked = _limits_from(runtime, monkeypatch, 0.0)
    standing_inputs(runtime, 69.0)
    runtime.tick(69.0)
    res = push_pipeline(runtime, 69.001, com=(-0.035, 0.0), vel=(-0.8, 0.0))
    rungs = [(t, plan) for t, plan in asked[1:1 + RETRY_TRIES]]
    assert all(t is not None and not plan.feasible for t, plan in rungs)
    # the least costly rung, planned again with its minimum for the tick that sends it
    cheapest = min(rungs, key=lambda tp: tp[1].cost)[0]
    assert len(asked) == 2 + RETRY_TRIES and asked[-1][0] == cheapest and len(calls) == 2
    assert calls[1] is asked[-1][1] is runtime.plan
    assert not runtime.plan.feasible and runtime.planner.last_plan is runtime.plan
    assert res.stages[-2:] == ['past replan', 'past window']
    assert len(_trajectories(res)) == 1 and runtime._commanding()
    assert any('past them' in e and e.endswith('sent') for e in res.events), res.events


def test_a_retry_with_every_window_infeasible_sends_the_least_bad(runtime, monkeypatch):
    calls, real = [], runtime.whole_body.first_window

    def first_window(plan, n_frames=None):
        calls.append(plan)
        return _make_infeasible(real(plan, n_frames))
    monkeypatch.setattr(runtime.whole_body, 'first_window', first_window)
    asked = _limits_from(runtime, monkeypatch, 0.0)
    standing_inputs(runtime, 68.0)
    runtime.tick(68.0)
    res = push_pipeline(runtime, 68.001, com=(-0.035, 0.0), vel=(-0.8, 0.0))
    # the decision, the rungs (all past the limits), each of them again, the last resort
    assert len(asked) == 2 + 2 * RETRY_TRIES and len(calls) == 2 + RETRY_TRIES
    assert asked[-1][0] is None and runtime.plan is calls[-1] is asked[-1][1]
    assert res.plan is calls[0] and runtime.planner.last_plan is runtime.plan
    assert len(_trajectories(res)) == 1
    retry = next(e for e in res.events if 'retried' in e)
    assert retry.count('past the step limits') == RETRY_TRIES, retry


def _running_plan(runtime, t_s):
    """Stand, push at ``t_s`` (s): return the tick whose feasible plan now runs."""
    standing_inputs(runtime, t_s)
    runtime.tick(t_s)
    res = push_pipeline(runtime, t_s + 0.001)
    assert res.replanned and _trajectories(res) and runtime._commanding()
    return res


@pytest.mark.parametrize('new_window', ['infeasible', 'past the joint limits'])
def test_an_infeasible_replan_never_throws_away_the_running_plan(runtime, monkeypatch,
                                                                 new_window):
    first = _running_plan(runtime, 70.0)
    running, kept = runtime.plan, runtime.kept_running
    spoil = _make_infeasible if new_window == 'infeasible' else _past_the_joint_limits
    real = runtime.whole_body.first_window
    monkeypatch.setattr(runtime.whole_body, 'first_window',
                        lambda plan, n_frames=None: spoil(real(plan, n_frames)))
    assert first.plan is running
    res = push_pipeline(runtime, 70.05, com=(0.25, 0.0), vel=(1.2, 0.0))   # far off the plan
    assert res.replanned and res.plan is not running
    assert res.stages == ['decision', 'first window']   # no retry while a plan runs
    assert runtime.plan is running and runtime._commanding() and not _trajectories(res)
    assert runtime.kept_running == kept + 1
    assert runtime.planner.last_plan is running   # the trigger still follows it
    assert any(e.startswith('kept the running plan') for e in res.events), res.events
    assert _decision(res).what.endswith('kept the running plan')


def test_a_running_least_bad_plan_is_kept_against_a_new_infeasible_one(runtime, monkeypatch):
    real = runtime.whole_body.first_window
    monkeypatch.setattr(runtime.whole_body, 'first_window',
                        lambda plan, n_frames=None: _make_infeasible(real(plan, n_frames)))
    standing_inputs(runtime, 72.0)
    runtime.tick(72.0)
    res = push_pipeline(runtime, 72.001, com=(-0.035, 0.0), vel=(-0.5, 0.0))
    assert _trajectories(res) and runtime._least_bad
    running, sent = runtime.plan, runtime.least_bad_sent
    res = push_pipeline(runtime, 72.05, com=(-0.25, 0.0), vel=(-1.2, 0.0))
    assert res.replanned and runtime.plan is running and not _trajectories(res)
    assert runtime.least_bad_sent == sent


@pytest.mark.parametrize('why', ['switched off', 'a least-bad step plan'])
def test_no_retry_when_switched_off_or_the_steps_cannot_capture(why):
    rt = PlannerRuntime({'node.retry_first_step_time_min_s': 0.0 if why == 'switched off'
                         else 0.25})
    rt.warm_up()
    calls, real = [], rt.whole_body.first_window

    def first_window(plan, n_frames=None):
        calls.append(plan)
        return _make_infeasible(real(plan, n_frames))
    rt.whole_body.first_window = first_window
    if why == 'a least-bad step plan':   # a push beyond the steps' reach: slower reaches less
        replan = rt.planner.replan

        def least_bad(state, **kwargs):
            plan = replan(state, **kwargs)
            plan.feasible, plan.reason = False, 'made a least-bad plan by the test'
            return plan
        rt.planner.replan = least_bad
    standing_inputs(rt, 64.0)
    rt.tick(64.0)
    res = push_pipeline(rt, 64.001, com=(-0.035, 0.0), vel=(-0.5, 0.0))
    assert res.replanned and len(calls) == 1
    assert not any('retried' in e for e in res.events)


def test_a_caller_may_ask_the_planner_for_a_slower_first_step():
    planner = FootPlacementPlanner.from_yaml()
    half_width_m = 0.5 * planner.params['limits.nominal_width_m']
    state = PlannerState(zmp=(0.0, 0.0), com=(-0.035, 0.0), com_vel=(-0.6, 0.0),
                         left_sole=(0.0, half_width_m), right_sole=(0.0, -half_width_m),
                         time_s=2.0)
    fast = planner.replan(state)
    slow = planner.replan(state, first_step_time_min_s=0.25)
    assert fast.footsteps[0].t_land_s - state.time_s < 0.25 - 0.003
    assert slow.feasible and slow.footsteps[0].t_land_s - state.time_s >= 0.25 - 0.003
    assert planner.replan(state).params.tolist() == fast.params.tolist()   # nothing kept
