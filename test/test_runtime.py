# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The planner node's tick without ROS: inputs, trigger, replan, streaming, diagnostics."""
import math

from footstep_planner.config import load_param_file
from footstep_planner.runtime.planner_runtime import all_param_specs, PlannerRuntime
from footstep_planner.types import ComState, JointStateSample
import hrp3l_description as hrp
import msg_adapters as ma
import numpy as np
from planner_samples import standing_inputs
import pytest


@pytest.fixture(scope='module')
def warm_runtime():
    rt = PlannerRuntime()
    rt.warm_up()
    return rt


@pytest.fixture
def runtime(warm_runtime):
    warm_runtime.reset()
    warm_runtime.inputs.clear()
    warm_runtime._next_diag_s = -math.inf
    return warm_runtime


def _diag(result):
    msgs = [m for t, m in result.outputs if t == '/diagnostics']
    assert msgs, 'expected a diagnostics message this tick'
    return ma.diagnostics_from_msg(msgs[0])[1][0]


def _push(runtime, t, com=(0.035, 0.0), vel=(0.5, 0.0)):
    standing_inputs(runtime, t, com, vel)
    return runtime.tick(t)


def test_no_inputs_means_no_replan_and_an_error_diagnostic(runtime):
    res = runtime.tick(10.0)
    assert not res.replanned
    name, level, message, _ = _diag(res)
    assert level == ma.ERROR and 'no com_state' in message


def test_standing_robot_does_not_trigger_and_publishes_only_diagnostics(runtime):
    for k in range(50):
        standing_inputs(runtime, 10.0 + k * 1e-3)
        res = runtime.tick(10.0 + k * 1e-3)
        assert not res.replanned
        assert all(topic == '/diagnostics' for topic, _ in res.outputs)
    assert runtime.stats.ticks >= 50


def test_push_replans_and_sends_the_first_window_in_the_same_tick(runtime):
    standing_inputs(runtime, 20.0)
    runtime.tick(20.0)
    res = _push(runtime, 20.001)
    assert res.replanned and res.plan is not None
    traj = [m for t, m in res.outputs if t == 'joint_trajectory']
    assert len(traj) == 1
    msg = traj[0]
    assert list(msg.joint_names) == list(hrp.JOINT_NAMES)
    # dated when it will act: after the tick, the output delay and the margin
    act_s = 20.001 + sum(runtime.params[k] for k in ('node.tick_period_s', 'node.output_delay_s',
                                                       'node.command_margin_s'))
    assert ma.time_to_s(msg.header.stamp) == pytest.approx(act_s, abs=1e-6)
    times = [ma.duration_to_s(p.time_from_start) for p in msg.points]
    assert np.all(np.diff(times) > 0)
    window_s = runtime.whole_body.params['whole_body.window_s']
    assert abs(len(msg.points) * runtime.dt_s - window_s) <= runtime.dt_s
    assert all(v == 0.0 for v in msg.points[-1].velocities)
    assert runtime.replans >= 1 and runtime.replan_latency_s > 0


def test_after_a_replan_paths_follow_on_later_ticks_and_windows_stream(runtime):
    standing_inputs(runtime, 30.0)
    runtime.tick(30.0)
    res = _push(runtime, 30.001)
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
    for t, start, end in windows:  # every window starts at or before the tick that sent it
        assert start <= t + 1e-9 < end


def test_stale_input_stops_replanning(runtime):
    standing_inputs(runtime, 40.0)
    runtime.tick(40.0)
    t = 40.0 + 2 * runtime.params['node.input_timeout_s']
    runtime.on_input('com_state', ComState(t, np.array([0.05, 0.0, 0.62]),
                                           np.array([0.6, 0.0, 0.0])), t)
    runtime._next_diag_s = -math.inf
    res = runtime.tick(t)
    assert not res.replanned
    _, level, message, _ = _diag(res)
    assert level == ma.ERROR and 'stale' in message


def test_wrong_joint_names_are_rejected_and_counted(runtime):
    before = runtime.rejected['joint_states']
    bad = JointStateSample(1.0, ('a', 'b'), np.zeros(2), np.zeros(2))
    assert runtime.on_input('joint_states', bad, 1.0) is False
    assert runtime.rejected['joint_states'] == before + 1
    assert 'lacks joints' in runtime.last_rejection


def test_non_finite_state_never_reaches_the_planner(runtime):
    standing_inputs(runtime, 50.0)
    runtime.on_input('com_state', ComState(50.0, np.array([np.nan, 0.0, 0.62]),
                                           np.zeros(3)), 50.0)
    res = runtime.tick(50.0)
    assert not res.replanned and not any(t == 'joint_trajectory' for t, _ in res.outputs)


def test_unknown_role_is_a_programming_error(runtime):
    with pytest.raises(KeyError, match='unknown input role'):
        runtime.on_input('lidar', None, 0.0)


def test_every_parameter_is_declared_once_with_a_range_or_choices():
    specs = all_param_specs()
    names = [s.name for s in specs]
    assert len(names) == len(set(names))
    for s in specs:
        if isinstance(s.default, (int, float)) and not isinstance(s.default, bool):
            assert s.min is not None and s.max is not None, s.name


def _plan_when_the_zmp_arrives_late(runtime, t0, late_ticks):
    """Stand, then push: COM samples arrive on time, the ZMP and force samples of the push
    instants ``late_ticks`` ticks after them (a bridge descheduled between the two)."""
    from footstep_planner.types import WrenchSample, ZmpSample
    weight = hrp.TOTAL_MASS_KG * 9.80665
    for k in range(3):
        standing_inputs(runtime, t0 + k * 1e-3)
        runtime.tick(t0 + k * 1e-3)
    pending = []
    for k in range(3, 40):
        t = t0 + k * 1e-3
        x = 0.012 * (k - 2)  # crosses the 0.03 m body shift at k = 5
        runtime.on_input('com_state', ComState(t, np.array([x, 0.0, 0.62]),
                                               np.array([0.6, 0.0, 0.0])), t)
        pending.append((t + late_ticks * 1e-3, t, np.array([0.01 * (k - 2), 0.0, 0.0])))
        while pending and pending[0][0] <= t + 1e-9:
            _, stamp, zmp = pending.pop(0)
            runtime.on_input('zmp', ZmpSample(stamp, zmp), t)
            for role in ('lfsensor', 'rfsensor'):
                runtime.on_input(role, WrenchSample(stamp, role, np.array([0, 0, weight / 2]),
                                                    np.zeros(3)), t)
        res = runtime.tick(t)
        if res.replanned:
            return res.plan
    raise AssertionError('the push did not trigger a replan')


@pytest.mark.parametrize('late_ticks', [1, 3])
def test_a_zmp_late_by_a_few_ticks_gives_the_decision_of_one_on_time(runtime, late_ticks):
    """A state is judged with the ZMP of its own stamp as long as that arrives within
    node.pair_wait_s: the decision is taken that much later, so it acts that much later,
    from the same sample run forward (prediction) to the same steps within the delay."""
    on_time = _plan_when_the_zmp_arrives_late(runtime, 40.0, 0)
    runtime.reset()
    runtime.inputs.clear()
    late = _plan_when_the_zmp_arrives_late(runtime, 40.0, late_ticks)
    assert late.t0_s - on_time.t0_s == pytest.approx(late_ticks * 1e-3, abs=1e-9)
    assert [s.side for s in late.footsteps] == [s.side for s in on_time.footsteps]
    for a, b in zip(late.footsteps, on_time.footsteps):
        assert math.hypot(a.x - b.x, a.y - b.y) <= late_ticks * 1e-2
        assert abs(a.t_land_s - b.t_land_s) <= late_ticks * 1e-3 + 5e-3


def test_a_zmp_later_than_pair_wait_s_is_not_waited_for(runtime):
    """Past the wait the state is judged with the ZMP there is (the previous one)."""
    runtime.params['node.pair_wait_s'] = 0.002
    try:
        on_time = _plan_when_the_zmp_arrives_late(runtime, 50.0, 0)
        runtime.reset()
        runtime.inputs.clear()
        late = _plan_when_the_zmp_arrives_late(runtime, 50.0, 4)
    finally:
        runtime.params['node.pair_wait_s'] = 0.005
    # decided after the 2 ms wait, before the ZMP of its stamp came 4 ms late
    assert 1e-3 - 1e-9 <= late.t0_s - on_time.t0_s <= 3e-3 + 1e-9


@pytest.mark.parametrize('ahead_s, budget_s', [(0.045, 0.0003), (0.01, 0.005)])
def test_a_com_stamped_ahead_of_our_clock_never_breaks_the_tick(ahead_s, budget_s):
    """A robot clock up to node.input_timeout_s ahead: the plan starts in the future and
    every window streamed from it starts at its first frame; no tick raises. (The robot
    follows the command: its state is the trigger's reference.)"""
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


def test_a_rebuilt_runtime_estimates_the_soles_afresh():
    """After a parameter change the node builds a new runtime and adopts the inputs; the
    soles must come from the latest joints and COM, not from the old runtime's estimate
    made before its plans moved the feet."""
    old = PlannerRuntime()
    standing_inputs(old, 70.0)
    old.planner_state(70.0)                 # the old estimate: soles around x = 0
    standing_inputs(old, 70.001, (0.6, 0.0))  # the robot has since stepped 0.6 m forward
    new = PlannerRuntime()
    new.adopt_inputs(old)
    s = new.planner_state(70.001)
    assert abs(s.left_sole[0] - 0.6) < 0.05 and abs(s.right_sole[0] - 0.6) < 0.05
