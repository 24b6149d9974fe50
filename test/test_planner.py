# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Public API of FootPlacementPlanner: plans, zero-step plans, infeasible pushes, bad input."""
import math

from footstep_planner.exceptions import ConfigurationError, InputError
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.types import Footstep, RecoveryPlan
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

PLANNER = FootPlacementPlanner.from_yaml()
P = PLANNER.params
W = P['limits.nominal_width_m']


def _state(vel, com=(0.03, 0.0), t=2.0, offset=(0.0, 0.0), contacts=(True, True)):
    ox, oy = offset
    return PlannerState(zmp=(ox, oy), com=(com[0] + ox, com[1] + oy), com_vel=vel,
                        left_sole=(ox, oy + W / 2), right_sole=(ox, oy - W / 2), time_s=t,
                        left_contact=contacts[0], right_contact=contacts[1])


def _check_limits(plan, state):
    """Independent check of a feasible plan's steps against the configured limits."""
    w_min = P['limits.sole_width_m'] + P['limits.min_inner_distance_m']
    soles = {'left': state.left_sole, 'right': state.right_sole}
    for st_ in plan.footsteps:
        other = 'right' if st_.side == 'left' else 'left'
        sx, sy = soles[other]
        assert abs(st_.x - sx) <= P['limits.step_length_max_m'] + 1e-9
        width = (st_.y - sy) if st_.side == 'left' else (sy - st_.y)
        assert w_min - 1e-9 <= width <= P['limits.step_width_max_m'] + 1e-9
        soles[st_.side] = (st_.x, st_.y)
    reach = P['limits.leg_reach_ratio'] * (P['limits.thigh_length_m'] + P['limits.shank_length_m'])
    h = P['com_height_m'] - P['limits.hip_below_com_m'] - P['limits.ankle_height_m']
    n = PLANNER.n_samples
    for sole, contact, sgn in ((plan.left_sole, plan.left_contact, 1.0),
                               (plan.right_sole, plan.right_contact, -1.0)):
        hip = plan.com[:n] + [0.0, sgn * P['limits.hip_offset_y_m']]
        d = np.sqrt(np.sum((hip - sole[:n, :2]) ** 2, axis=1) + h * h)
        assert d[contact[:n]].max() <= reach + 1e-9


def test_plan_has_every_field_on_the_state_clock(planner, pushed_state):
    state = pushed_state((0.6, 0.1))
    plan = planner.replan(state)
    assert isinstance(plan, RecoveryPlan)
    assert plan.feasible and plan.reason == ''
    assert plan.t0_s == 2.0 and plan.dt_s == 0.005 and plan.com_height_m == 0.62
    n = plan.n_samples
    assert n >= 1000 and plan.times_s[-1] - plan.t0_s >= 5.0 - 1e-9
    for name, shape in (('zmp_ref', (n, 2)), ('com', (n, 2)), ('com_vel', (n, 2)),
                        ('left_sole', (n, 3)), ('right_sole', (n, 3))):
        arr = getattr(plan, name)
        assert arr.shape == shape and np.all(np.isfinite(arr)), name
    assert plan.left_contact.shape == (n,) and plan.left_contact.dtype == bool
    assert len(plan.footsteps) == 3 and all(isinstance(s, Footstep) for s in plan.footsteps)
    sides = [s.side for s in plan.footsteps]
    assert sides[0] == sides[2] != sides[1]
    times = [s.t_land_s for s in plan.footsteps]
    earliest = state.time_s + P['planner.first_step_time_min_s'] - 0.003
    assert earliest <= times[0] < times[1] < times[2]
    assert 0 < plan.evaluations <= P['planner.direct_max_evaluations']
    assert np.isfinite(plan.cost) and plan.params.shape == (5,)
    np.testing.assert_allclose(plan.com[0], state.com, atol=1e-12)
    np.testing.assert_allclose(plan.com_vel[0], state.com_vel, atol=1e-12)
    np.testing.assert_allclose(plan.zmp_ref[:2], [state.zmp, state.zmp], atol=1e-15)
    np.testing.assert_allclose(plan.left_sole[0, :2], state.left_sole, atol=1e-15)
    # the COM settles on the final support centre, at rest
    last, first_side = plan.footsteps[2], plan.footsteps[1]
    centre = 0.5 * np.array([last.x + first_side.x, last.y + first_side.y])
    np.testing.assert_allclose(plan.com[-1], centre, atol=1e-6)
    assert np.abs(plan.com_vel[-1]).max() < 1e-5
    _check_limits(plan, state)


@settings(max_examples=25, deadline=None)
@given(vx=st.floats(-0.9, 0.9), vy=st.floats(-0.4, 0.4))
def test_plans_are_finite_and_feasible_plans_respect_limits(vx, vy):
    state = _state((vx, vy))
    plan = PLANNER.replan(state)
    for arr in (plan.zmp_ref, plan.com, plan.com_vel, plan.left_sole, plan.right_sole):
        assert np.all(np.isfinite(arr))
    assert math.isfinite(plan.cost)
    if plan.feasible and plan.footsteps:
        _check_limits(plan, state)
    # eq. 30 holds for the returned reference: the COM stays bounded over 5 s
    assert np.abs(plan.com - plan.zmp_ref[-1]).max() < 2.0


def test_zero_step_plan_when_the_dcm_is_inside_the_support():
    plan = PLANNER.replan(_state((0.05, 0.02), com=(0.01, 0.0)))
    assert plan.footsteps == () and plan.feasible and plan.evaluations == 0
    assert 'zero-step' in plan.reason
    lq = SingularLQ(discretization=P['discretization'])
    for axis in range(2):
        r = lq.nondivergence_residual(0.0, 0.01 if axis == 0 else 0.0,
                                      (0.05, 0.02)[axis], plan.zmp_ref[:, axis])
        assert abs(r) < 1e-12
    np.testing.assert_allclose(plan.com[-1], plan.zmp_ref[-1], atol=1e-6)
    assert np.all(plan.left_contact) and np.all(plan.right_contact)


@settings(max_examples=15, deadline=None)
@given(vx=st.floats(-0.05, 0.05), vy=st.floats(-0.05, 0.05), cx=st.floats(-0.01, 0.01))
def test_replan_without_zero_step_steps_and_leaves_the_params_untouched(vx, vy, cx):
    state = _state((vx, vy), com=(cx, 0.0))   # the DCM inside the support: zero-step allowed
    before = dict(PLANNER.params)
    assert PLANNER.replan(state).footsteps == ()
    plan = PLANNER.replan(state, zero_step=False)
    assert len(plan.footsteps) == 3 and plan.evaluations > 0
    assert 'zero-step' not in plan.reason
    assert PLANNER.params == before


def test_infeasible_push_gives_least_bad_flagged_plan():
    plan = PLANNER.replan(_state((4.0, 1.0)))
    assert not plan.feasible and ('limit' in plan.reason or 'reach' in plan.reason)
    assert len(plan.footsteps) == 3
    assert np.all(np.isfinite(plan.com)) and math.isfinite(plan.cost)
    assert plan.cost >= P['planner.penalty_offset_mps2']


def test_translation_invariance(planner, pushed_state):
    a = planner.replan(pushed_state((0.7, -0.15)))
    b = planner.replan(pushed_state((0.7, -0.15), offset=(123.4, -56.7)))
    for sa, sb in zip(a.footsteps, b.footsteps):
        assert sa.side == sb.side and sa.t_land_s == sb.t_land_s
        assert sb.x - 123.4 == pytest.approx(sa.x, abs=1e-9)
        assert sb.y + 56.7 == pytest.approx(sa.y, abs=1e-9)
    assert a.cost == pytest.approx(b.cost, rel=1e-9)


def test_swinging_foot_steps_first_and_may_land_sooner():
    plan = PLANNER.replan(_state((0.5, 0.3), contacts=(False, True)))
    assert plan.footsteps[0].side == 'left'
    plan = PLANNER.replan(_state((0.5, 0.3), contacts=(True, False)))
    assert plan.footsteps[0].side == 'right'
    assert plan.footsteps[0].t_land_s >= 2.0 + P['planner.first_step_time_min_swinging_s'] - 0.003


@pytest.mark.parametrize('field, value', [('com', (math.nan, 0.0)), ('com_vel', (0.0, math.inf)),
                                          ('zmp', (None, 0.0)), ('left_sole', (0.0,)),
                                          ('time_s', math.nan), ('com_vel', (500.0, 0.0))])
def test_bad_state_raises_input_error_naming_the_field(field, value):
    kw = {'zmp': (0, 0), 'com': (0, 0), 'com_vel': (0.5, 0), 'left_sole': (0, 0.09),
          'right_sole': (0, -0.09), 'time_s': 0.0}
    kw[field] = value
    with pytest.raises(InputError, match=field):
        PLANNER.replan(PlannerState(**kw))
    with pytest.raises(ValueError):
        PLANNER.should_replan(PlannerState(**kw))


def test_configuration_errors_name_the_parameter(tmp_path):
    with pytest.raises(ConfigurationError, match='limits.step_length_max_m'):
        FootPlacementPlanner({'limits.step_length_max_m': -1.0})
    with pytest.raises(ConfigurationError, match='planner.direct_max_evaluations'):
        FootPlacementPlanner({'planner.direct_max_evaluations': 2.5})
    with pytest.raises(ConfigurationError, match='limits.step_lenght_max_m'):
        FootPlacementPlanner({'limits.step_lenght_max_m': 0.3})
    with pytest.raises(ConfigurationError, match='discretization'):
        FootPlacementPlanner({'discretization': 'rk4'})
    f = tmp_path / 'p.yaml'
    f.write_text('footstep_planner:\n  ros__parameters:\n    trigger:\n      body_shift_m: 9.0\n')
    with pytest.raises(ConfigurationError, match='trigger.body_shift_m'):
        FootPlacementPlanner.from_yaml(f)
    f.write_text('footstep_planner:\n  ros__parameters:\n    swing:\n      step_height_m: 0.08\n')
    assert FootPlacementPlanner.from_yaml(f).params['swing.step_height_m'] == 0.08


def test_warm_up_leaves_a_fresh_trigger():
    planner = FootPlacementPlanner()
    planner.warm_up()
    assert planner.last_plan is None and not planner.trigger.following
    assert not planner.should_replan(_state((0.0, 0.0)))


def test_reset_forgets_the_plan_and_takes_the_next_state_as_origin():
    planner = FootPlacementPlanner()
    planner.replan(_state((0.5, 0.0)))
    assert planner.last_plan is not None
    planner.reset()
    assert planner.last_plan is None and not planner.trigger.following
    shift = P['trigger.body_shift_m']
    assert not planner.should_replan(_state((0.0, 0.0), com=(0.2, 0.0), t=3.0))  # origin
    assert not planner.should_replan(_state((0.0, 0.0), com=(0.2 + 0.8 * shift, 0.0), t=3.1))
    assert planner.should_replan(_state((0.0, 0.0), com=(0.2 + 1.2 * shift, 0.0), t=3.2))


def test_a_validated_state_is_checked_once_and_a_fresh_one_always():
    s = PlannerState(zmp=(0.0, 0.0), com=(0.01, 0.0), com_vel=(0.1, 0.0),
                     left_sole=(0.0, 0.09), right_sole=(0.0, -0.09), time_s=1.0)
    checked = s.validated()
    assert checked is not s and checked.validated() is checked
    bad = PlannerState(zmp=(0.0, 0.0), com=(float('nan'), 0.0), com_vel=(0.1, 0.0),
                       left_sole=(0.0, 0.09), right_sole=(0.0, -0.09), time_s=1.0)
    with pytest.raises(InputError):
        bad.validated()
