# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The compiled evaluation equals the brute-force reference; limits are penalised."""
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.cost import evaluate, evaluate_parts, reference_cost
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.steps import step_positions
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

PLANNERS = {d: FootPlacementPlanner({'discretization': d}) for d in ('euler', 'exact')}


def _prepare(planner, com, vel, zmp=(0.0, 0.0), feet=None, contacts=(True, True)):
    w = planner.params['limits.nominal_width_m']
    feet = feet or ((0.0, w / 2), (0.0, -w / 2))
    return planner.prepare(PlannerState(zmp=zmp, com=com, com_vel=vel, left_sole=feet[0],
                                        right_sole=feet[1], time_s=0.0,
                                        left_contact=contacts[0], right_contact=contacts[1]))


small = st.floats(-0.05, 0.05)


@settings(max_examples=80, deadline=None)
@given(com=st.tuples(small, small), vel=st.tuples(st.floats(-1.2, 1.2), st.floats(-0.8, 0.8)),
       zmp=st.tuples(small, small), u=st.tuples(*[st.floats(0, 1)] * 3),
       disc=st.sampled_from(['euler', 'exact']), swinging=st.booleans())
def test_compiled_evaluation_equals_brute_force(com, vel, zmp, u, disc, swinging):
    planner = PLANNERS[disc]
    contacts = (True, False) if swinging else (True, True)
    s, side, origin, lo, hi = _prepare(planner, com, vel, zmp, contacts=contacts)
    z = lo + (hi - lo) * np.asarray(u)
    fast = evaluate_parts(z, planner.problem)
    ref = reference_cost(planner.problem, z, planner.lq)
    np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=1e-9)


def test_cost_is_the_peak_relative_acceleration_when_feasible():
    planner = PLANNERS['exact']
    s, side, origin, lo, hi = _prepare(planner, (0.02, 0.0), (0.4, 0.0))
    plan = planner.replan(s)
    assert plan.feasible
    z = np.array([plan.params[0] - origin[0], plan.params[1] - origin[1], plan.params[4]])
    acc, v_step, v_reach = evaluate_parts(z, planner.problem)
    assert v_step == 0.0 and v_reach == 0.0
    assert evaluate(z, planner.problem) == acc == pytest.approx(plan.cost)
    # independent of the evaluation code: from the plan arrays (COM acc vs swing acc)
    acc_com = planner.omega ** 2 * (plan.com - plan.zmp_ref)[:planner.n_samples]
    assert acc >= np.hypot(*acc_com.T).max() - 1e-9


def test_violations_are_penalised_not_accepted():
    planner = PLANNERS['exact']
    p = planner.params
    s, side, origin, lo, hi = _prepare(planner, (0.0, 0.0), (2.5, 0.0))
    prob = planner.problem
    z = np.array([0.0, lo[1], lo[2]])   # a short first step: the second must be huge
    acc, v_step, v_reach = evaluate_parts(z, prob)
    _, p1, p2, _ = step_positions(prob, z)
    expect_len = abs(p2[0] - p1[0]) - p['limits.step_length_max_m']
    assert expect_len > 0.0
    assert v_step >= expect_len - 1e-12
    assert v_reach > 0.0    # the COM runs away from the stance foot
    c = evaluate(z, prob)
    assert c == pytest.approx(acc + p['planner.penalty_offset_mps2']
                              + p['planner.penalty_gain_mps2_per_m'] * (v_step + v_reach))


def test_leg_crossing_is_a_violation():
    planner = PLANNERS['exact']
    prob = planner.problem
    # pushed hard to the left: left steps out, the right foot must follow inward; a
    # candidate whose eq. 30 solution puts the right foot left of the left one crosses
    s, side, origin, lo, hi = _prepare(planner, (0.0, 0.0), (0.0, 1.5))
    assert side == 'left'
    z = np.array([0.0, lo[1], hi[2]])
    _, p1, p2, _ = step_positions(prob, z)
    assert p2[1] > p1[1] - (planner.params['limits.sole_width_m']
                            + planner.params['limits.min_inner_distance_m'])
    assert evaluate_parts(z, prob)[1] > 0.0


def test_evaluation_is_finite_for_extreme_states():
    planner = PLANNERS['euler']
    for vel in ((50.0, -50.0), (0.0, 0.0), (-99.0, 3.0)):
        s, side, origin, lo, hi = _prepare(planner, (0.0, 0.0), vel)
        for u in ((0, 0, 0), (1, 1, 1), (0.5, 0.2, 0.9)):
            z = lo + (hi - lo) * np.asarray(u, float)
            assert np.isfinite(evaluate(z, planner.problem))
    assert pb.problem_size(300) == planner.problem.size
