# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Pushed while walking (issue 11): IHMC's walking protocol on the mock, in process.

One protocol case per direction recovered at the task's target dv; a push mid-swing is
recovered by continuing the swing (the recovery starts in the air, the foot does not touch
down before the recovery's landing); the walk resumes toward its goals after the recovery.
"""
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.sim import walking_pushes as wp
import numpy as np
import pytest


@pytest.fixture(scope='module')
def runtime():
    rt = PlannerRuntime(wp.DETERMINISTIC)
    rt.warm_up()
    return rt


@pytest.fixture(scope='module')
def mid_swing_forward(runtime):
    return wp.run_case(runtime, 'forward', 'swing 0.45', wp.TARGET_DV['forward'])


def test_the_protocols_walk_unpushed_is_inside_the_box(runtime):
    case = wp.run_case(runtime, 'forward', 'swing 0.45', 0.0)
    assert case.recovered and case.replans == 0, case.events
    assert len(case.landings) >= wp.STEPS


@pytest.mark.parametrize('direction, phase', [('backward', 'double 0.45'),
                                              ('outward', 'swing 0.45'),
                                              ('inward', 'swing 0.45')])
def test_a_push_while_walking_is_recovered_at_the_target(runtime, direction, phase):
    case = wp.run_case(runtime, direction, phase, wp.TARGET_DV[direction])
    assert case.replans >= 1, 'the push did not trigger'
    assert case.recovered, (case.summary(), [e for e in case.events if 'replan' in e][:8])


def test_a_forward_push_mid_swing_is_recovered_at_the_target(mid_swing_forward):
    case = mid_swing_forward
    assert case.replans >= 1
    assert case.recovered, case.summary()


def test_the_swing_foot_continues_through_a_push_mid_swing(mid_swing_forward):
    case = mid_swing_forward
    plan = case.recovery
    assert plan is not None
    # planned from the air: the swing's lift-off (before the push) is on the plan
    assert np.isfinite(plan.lift_off_s) and plan.lift_off_s < case.push_time_s
    swinging = [s for s in ('left', 'right')
                if not getattr(plan, f'{s}_contact')[0]]
    assert len(swinging) == 1
    side = swinging[0]
    first = next(f for f in plan.footsteps if f.side == side)
    # the swinging foot does not touch the floor between the push and its new landing
    down = [t for t, sd, _, _ in case.landings if sd == side and t > case.push_time_s]
    assert down and down[0] > first.t_land_s - 0.1
    assert abs(down[0] - first.t_land_s) < 0.1


def test_the_walk_resumes_toward_its_goals_after_the_recovery(mid_swing_forward, runtime):
    case = mid_swing_forward
    assert case.resumed == 1
    assert any('walking resumed' in e for e in case.events)
    # the recovery's landings, then the walk's: the feet end on the last goal
    goals = wp.goal_list(runtime.walker.limits.nominal_width_m)
    last_side, (gx, gy, _) = goals[-1]
    landed = [ld for ld in case.landings if ld[1] == last_side]
    assert abs(landed[-1][2] - gx) < 0.05 and abs(landed[-1][3] - gy) < 0.05
    assert len(case.landings) > wp.STEPS + 1     # more than the unpushed walk's


def test_a_recovery_from_a_walk_steps_and_gives_the_zero_step_plans_back(runtime):
    """In a walking double support a forward push is caught by a step, not a ZMP shift."""
    margin = runtime.planner.params['planner.zero_step_margin_m']
    case = wp.run_case(runtime, 'forward', 'double 0.45', wp.TARGET_DV['forward'])
    assert case.recovered, case.summary()
    assert case.recovery is not None and case.recovery.footsteps
    assert runtime.planner.params['planner.zero_step_margin_m'] == margin
    assert not runtime.recovering_by_steps   # zero-step replans allowed again
