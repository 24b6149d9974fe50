# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Deferred work and streaming: paths on later ticks, overlapping windows, clocks ahead."""
from footstep_planner.runtime.planner_runtime import PlannerRuntime
import msg_adapters as ma
from planner_samples import standing_inputs
import pytest
from runtime_ticks import push


def test_after_a_replan_paths_follow_on_later_ticks_and_windows_stream(runtime):
    standing_inputs(runtime, 30.0)
    runtime.tick(30.0)
    res = push(runtime, 30.001)
    assert res.replanned
    seen, windows = set(), []
    for k in range(2, 400):
        t = 30.0 + k * 1e-3
        # the robot does exactly what it is commanded (the multi-link COM of the joint
        # trajectory it was sent, which the trigger compares with): no new trigger
        com, vel = runtime.planner.trigger.reference_state(t)
        standing_inputs(runtime, t, tuple(com), tuple(vel))
        res = runtime.tick(t)
        assert not res.replanned, f'replanned at {t} although the robot follows the plan'
        for topic, msg in res.outputs:
            seen.add(topic)
            if topic == 'joint_trajectory':  # pooled messages: read them now
                stamp = ma.time_to_s(msg.header.stamp)
                windows.append((t, stamp + ma.duration_to_s(msg.points[0].time_from_start),
                                stamp + ma.duration_to_s(msg.points[-1].time_from_start)))
    assert {'planned_com', 'planned_zmp', 'planned_footsteps',
            'planned_footstep_markers'} <= seen
    assert runtime.joint_plan is not None, 'the full 5 s whole body never finished'
    assert len(windows) >= 3
    # every window starts where the bridge will be when it arrives (the tick that sent it
    # plus the output delay), at most a frame before, or at the plan's first frame while
    # the plan has not begun to act (the whole body may finish before it does)
    t0_s, dt_s = runtime.plan.t0_s, runtime.plan.dt_s
    delay_s = runtime.output_delay.estimate_s
    assert delay_s > 0.0
    for t, start, end in windows:
        due_s = max(t + delay_s, t0_s)
        assert due_s - dt_s < start <= due_s + 1e-9 < end


@pytest.mark.parametrize('ahead_s, budget_s', [(0.045, 0.0003), (0.01, 0.005)])
def test_a_com_stamped_ahead_of_our_clock_never_breaks_the_tick(ahead_s, budget_s):
    """
    Stream from a plan that starts in the future: the robot clock is ahead of ours.

    Up to node.input_timeout_s ahead, every window streamed from it starts at its first
    frame and no tick raises. (The robot follows the command: its state is the trigger's
    reference.)
    """
    rt = PlannerRuntime({'node.work_budget_s': budget_s})
    rt.warm_up()
    t = 60.0
    standing_inputs(rt, t + ahead_s)
    rt.tick(t)
    t += 1e-3
    standing_inputs(rt, t + ahead_s, (0.035, 0.0), (0.5, 0.0))
    assert rt.tick(t).replanned
    windows = 0
    for _ in range(400):
        t += 1e-3
        com, vel = rt.planner.trigger.reference_state(t + ahead_s)
        standing_inputs(rt, t + ahead_s, tuple(com), tuple(vel))
        res = rt.tick(t)
        windows += sum(topic == 'joint_trajectory' for topic, _ in res.outputs)
    assert rt.joint_plan is not None and windows >= 2
