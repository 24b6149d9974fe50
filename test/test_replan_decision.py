# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The replan decision: dated at the act time, first window in the same tick, decision said."""
import hrp3l_description as hrp
import msg_adapters as ma
import numpy as np
from planner_samples import standing_inputs
import pytest
from runtime_ticks import fresh, push, warmed_runtime


@pytest.fixture(scope='module')
def warm_runtime():
    return warmed_runtime()


@pytest.fixture
def runtime(warm_runtime):
    return fresh(warm_runtime)


def test_push_replans_and_sends_the_first_window_in_the_same_tick(runtime):
    standing_inputs(runtime, 20.0)
    runtime.tick(20.0)
    res = push(runtime, 20.001)
    assert res.replanned and res.plan is not None
    traj = [m for t, m in res.outputs if t == 'joint_trajectory']
    assert len(traj) == 1
    msg = traj[0]
    assert list(msg.joint_names) == list(hrp.JOINT_NAMES)
    # dated when it will act: after the tick, the output delay and the margin
    act_s = 20.001 + sum(runtime.params[k] for k in (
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
    res = push(runtime, 25.001)
    assert res.replanned
    decisions = [ma.time_reference_to_decision(m) for t, m in res.outputs
                 if t == 'planner_decision']
    assert len(decisions) == 1
    d = decisions[0]
    assert d.sample_stamp_s == pytest.approx(25.001, abs=1e-9)
    assert d.act_time_s == pytest.approx(runtime.act_time_s(25.001), abs=1e-9)
    assert d.what.endswith('adopted')


def test_a_standing_state_predicted_ahead_keeps_its_zmp_and_moves_by_the_lipm(runtime):
    standing_inputs(runtime, 26.0, (0.01, 0.0), (0.1, 0.0))
    state = runtime.planner_state(26.0)
    ahead = runtime.predicted_state(state, 26.05)
    assert ahead.time_s == pytest.approx(26.05) and ahead.zmp == state.zmp
    assert ahead.com[0] > state.com[0] and ahead.com_vel[0] > state.com_vel[0]
