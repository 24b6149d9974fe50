# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Replanning trigger: 0.03 m body shift, then only when the state leaves the plan."""
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.trigger import ReplanTrigger
import numpy as np
import pytest

W = 0.18


def _state(com, vel=(0.0, 0.0), t=0.0):
    return PlannerState(zmp=(0, 0), com=com, com_vel=vel, left_sole=(0, W / 2),
                        right_sole=(0, -W / 2), time_s=t)


@pytest.mark.parametrize('direction', [(1, 0), (0, 1), (-0.6, 0.8), (0.6, -0.8)])
def test_fires_past_three_centimetres_and_not_before(direction):
    planner = FootPlacementPlanner()
    assert not planner.should_replan(_state((0.0, 0.0)))       # sets the origin
    u = np.asarray(direction, float)
    for d in (0.0, 0.01, 0.029, 0.0299):
        assert not planner.should_replan(_state(tuple(d * u), t=d))
    assert planner.should_replan(_state(tuple(0.0301 * u), t=0.1))


def test_parameterised_shift():
    planner = FootPlacementPlanner({'trigger.body_shift_m': 0.05})
    planner.should_replan(_state((1.0, 2.0)))
    assert not planner.should_replan(_state((1.045, 2.0)))
    assert planner.should_replan(_state((1.051, 2.0)))


def test_following_the_plan_does_not_replan_but_leaving_it_does():
    planner = FootPlacementPlanner()
    planner.should_replan(_state((0.0, 0.0)))
    plan = planner.replan(_state((0.031, 0.0), (0.5, 0.0), t=1.0))
    assert plan.footsteps
    # exactly on the plan at every sample: never replans, even though the COM moved far
    for k in range(0, plan.n_samples, 7):
        t = plan.t0_s + k * plan.dt_s
        if not planner.trigger.running(t):
            break
        assert not planner.should_replan(_state(tuple(plan.com[k]), tuple(plan.com_vel[k]), t))
    # a DCM error beyond the tolerance triggers; within it does not
    k = 30
    t = plan.t0_s + k * plan.dt_s
    tol = planner.params['trigger.plan_tolerance_m']
    w = planner.omega
    off = np.array([0.0, 0.9 * tol * w])   # velocity error -> DCM error of 0.9 tol
    assert not planner.should_replan(_state(tuple(plan.com[k]), tuple(plan.com_vel[k] + off), t))
    assert planner.should_replan(_state(tuple(plan.com[k]),
                                        tuple(plan.com_vel[k] + off / 0.9 * 1.1), t))


def test_after_the_plan_the_origin_is_where_it_ended():
    trig = ReplanTrigger(0.03, 0.03, 0.5, 4.0)
    planner = FootPlacementPlanner()
    plan = planner.replan(_state((0.0, 0.0), (0.6, 0.0), t=0.0))
    trig.observe((0.0, 0.0), (0.0, 0.0), 0.0)
    trig.plan_started(plan)
    end = plan.footsteps[-1].t_land_s + 0.5 + 0.01
    final = plan.com[-1]
    assert not trig.observe((final[0] + 0.02, final[1]), (0, 0), end)
    assert not trig.following and trig.origin == pytest.approx(tuple(final))
    assert trig.observe((final[0] + 0.031, final[1]), (0, 0), end + 0.01)


def test_reset_forgets_the_plan():
    trig = ReplanTrigger(0.03, 0.03, 0.5, 4.0)
    trig.reset((0.5, 0.0))
    assert trig.observe((0.54, 0.0), (0, 0), 0.0)
    assert not trig.observe((0.52, 0.0), (0, 0), 0.0)


def test_against_the_command_once_it_is_known():
    # the whole body's multi-link COM runs off the plan's point mass; once the trigger
    # follows the command, a robot on the command does not replan and one on the plan does
    planner = FootPlacementPlanner()
    planner.should_replan(_state((0.0, 0.0)))
    plan = planner.replan(_state((0.031, 0.0), (0.5, 0.0), t=1.0))
    tol = planner.params['trigger.plan_tolerance_m']
    offset = np.array([2.0 * tol, 0.0])
    command = plan.com + offset
    planner.trigger.follow_command(plan.t0_s, plan.dt_s, command, plan.com_vel)
    k = 40
    t = plan.t0_s + k * plan.dt_s
    com, vel = planner.trigger.reference_state(t)
    np.testing.assert_allclose(com, command[k])
    assert not planner.should_replan(_state(tuple(command[k]), tuple(plan.com_vel[k]), t))
    assert planner.should_replan(_state(tuple(plan.com[k]), tuple(plan.com_vel[k]), t))


def test_the_robot_rests_where_the_command_ended():
    planner = FootPlacementPlanner({'trigger.settle_time_s': 0.0})
    planner.should_replan(_state((0.0, 0.0)))
    plan = planner.replan(_state((0.031, 0.0), (0.5, 0.0), t=1.0))
    command = plan.com + np.array([0.025, 0.0])   # ends 2.5 cm from the plan's final COM
    planner.trigger.follow_command(plan.t0_s, plan.dt_s, command, plan.com_vel)
    t_end = plan.t0_s + plan.n_samples * plan.dt_s
    end = tuple(command[-1])
    assert not planner.should_replan(_state(end, t=t_end))
    assert planner.trigger.origin == pytest.approx(end)
