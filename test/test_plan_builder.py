# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Plan assembly: world frame, clock, held tail, COM from the core.

The zero-step test is checked against an explicit convex hull (lipm_sim).
"""
from footstep_planner.lipm.simulator import support_polygon
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.optimizer.plan_builder import (build_zero_step_plan, inside_double_support,
                                                     zero_step_target)
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np


def test_step_plan_is_shifted_back_to_the_world_and_held():
    planner = FootPlacementPlanner()
    st = PlannerState(zmp=(5.0, 5.0), com=(5.03, 5.0), com_vel=(0.6, 0.0),
                      left_sole=(5.0, 5.09), right_sole=(5.0, 4.91), time_s=7.5)
    plan = planner.replan(st)
    n = planner.n_samples
    assert np.all(plan.zmp_ref[n:] == plan.zmp_ref[-1])
    np.testing.assert_allclose(plan.times_s[:3], [7.5, 7.505, 7.51])
    for s in plan.footsteps:
        k = int(round((s.t_land_s - plan.t0_s) / plan.dt_s))
        sole = plan.left_sole if s.side == 'left' else plan.right_sole
        np.testing.assert_allclose(sole[k], [s.x, s.y, 0.0], atol=1e-12)
    # the COM is the core's eq. 28 COM for the returned reference
    lq = SingularLQ(discretization='exact')
    x, v = lq.com_trajectory(5.03, 0.6, plan.zmp_ref[:, 0])
    np.testing.assert_allclose(plan.com[:, 0], x, atol=1e-9)
    np.testing.assert_allclose(plan.com_vel[:, 0], v, atol=1e-9)


def test_zero_step_plan_shifts_the_zmp_and_returns_to_the_centre():
    lq = SingularLQ(discretization='exact')
    vel0 = (0.08, -0.03)
    k_return = 299
    target = tuple(zero_step_target(0.0, vel0[i] / lq.omega, lq.rho, 0.0, lq.rho ** k_return)
                   for i in range(2))
    plan = build_zero_step_plan(lq, 1.0, 1000, (0.0, 0.0), target, (0.0, 0.0), k_return,
                                (0, 0.09), (0, -0.09), (0.0, 0.0), vel0, 'why')
    assert plan.footsteps == () and plan.reason == 'why' and plan.n_samples == 1000
    assert np.all(plan.left_sole[:, 2] == 0.0) and plan.params.size == 0
    np.testing.assert_allclose(plan.zmp_ref[2], target)
    np.testing.assert_allclose(plan.zmp_ref[k_return:], 0.0)
    for axis in range(2):   # eq. 30 holds, so the COM comes back to the centre and rests
        assert abs(lq.nondivergence_residual(0.0, 0.0, vel0[axis], plan.zmp_ref[:, axis])) < 1e-12
    np.testing.assert_allclose(plan.com[-1], 0.0, atol=1e-6)
    assert np.isfinite(plan.cost)


L, Wd = 0.22, 0.12


def _inside_hull(p, poly, margin):
    # inside the hull and at least `margin` from every edge
    edges = np.roll(poly, -1, axis=0) - poly
    rel = p - poly
    cross = edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]
    return bool(np.all(cross / np.hypot(*edges.T) >= margin))


@settings(max_examples=300, deadline=None)
@given(p=st.tuples(st.floats(-0.4, 0.4), st.floats(-0.4, 0.4)),
       lx=st.floats(-0.2, 0.2), dy=st.floats(0.15, 0.4), rx=st.floats(-0.2, 0.2))
def test_matches_the_convex_hull(p, lx, dy, rx):
    left, right = (lx, dy / 2), (rx, -dy / 2)
    poly = support_polygon([left, right], L, Wd)
    got = inside_double_support(p, left, right, L, Wd, 0.0)
    want = _inside_hull(np.asarray(p), poly, 0.0)
    if got != want:   # only on the boundary within rounding
        edges = np.roll(poly, -1, axis=0) - poly
        rel = np.asarray(p) - poly
        dist = np.abs(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]) / np.hypot(*edges.T)
        assert dist.min() < 1e-9


def test_margin_shrinks_the_polygon():
    left, right = (0.0, 0.09), (0.0, -0.09)
    assert inside_double_support((0.10, 0.0), left, right, L, Wd, 0.0)
    assert not inside_double_support((0.10, 0.0), left, right, L, Wd, 0.02)
    assert inside_double_support((0.08, 0.0), left, right, L, Wd, 0.02)
    assert not inside_double_support((0.0, 0.16), left, right, L, Wd, 0.0)
    assert not inside_double_support((0.0, 0.0), left, right, L, Wd, 0.07)


def test_zero_step_target_zeroes_eq30():
    lq = SingularLQ(discretization='exact')
    p0, x0, v0 = 0.01, 0.02, 0.15
    q = zero_step_target(p0, x0 + v0 / lq.omega, lq.rho)
    ref = np.r_[p0, p0, np.full(100, q)]
    assert abs(lq.nondivergence_residual(p0, x0, v0, ref)) < 1e-15


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2), st.integers(0, 2)), min_size=1, max_size=40))
def test_last_zmp_change_is_the_start_of_the_final_stretch(rows):
    from footstep_planner.optimizer.plan_builder import last_zmp_change
    ref = np.array(rows, dtype=np.float64) * 0.01
    changes = np.flatnonzero(np.any(ref[1:] != ref[:-1], axis=1))
    assert last_zmp_change(ref) == (changes[-1] + 1 if changes.size else 0)


def test_compiled_step_plan_arrays_equal_the_reference_functions():
    # step_plan_arrays is the tick's fast path; the readable definitions are zmp_reference,
    # com_trajectory and sole_trajectories: the same values, bit for bit
    from footstep_planner.optimizer.plan_builder import build_step_plan
    from footstep_planner.optimizer.steps import zmp_reference
    from footstep_planner.optimizer.swing import sole_trajectories
    planner = FootPlacementPlanner()
    rng = np.random.default_rng(5)
    for _ in range(20):
        ang, speed = rng.uniform(0, 2 * np.pi), rng.uniform(0.3, 0.9)
        st = PlannerState(zmp=(0.01, -0.01), com=(0.03 * np.cos(ang), 0.03 * np.sin(ang)),
                          com_vel=(speed * np.cos(ang), speed * np.sin(ang)),
                          left_sole=(0.02, 0.09), right_sole=(-0.01, -0.09), time_s=2.0)
        s, side, origin, lo, hi = planner.prepare(st)
        z, f, count = planner.optimize(lo, hi)
        com0 = (s.com[0] - origin[0], s.com[1] - origin[1])
        plan = build_step_plan(planner.problem, z, planner.lq, s.time_s, planner.n_out, side,
                               origin, f, count, True, '', com0, s.com_vel)
        ref = zmp_reference(planner.problem, z, planner.n_out)
        a_pos, _, a_c, b_pos, _, b_c = sole_trajectories(planner.problem, z, planner.n_out)
        com = np.empty_like(ref)
        vel = np.empty_like(ref)
        for axis in range(2):
            com[:, axis], vel[:, axis] = planner.lq.com_trajectory(com0[axis], s.com_vel[axis],
                                                                   ref[:, axis])
        for arr in (ref, com, a_pos, b_pos):
            arr[:, 0] += origin[0]
            arr[:, 1] += origin[1]
        left, right = (a_pos, b_pos) if side == 'left' else (b_pos, a_pos)
        lc, rc = (a_c, b_c) if side == 'left' else (b_c, a_c)
        for got, want in ((plan.zmp_ref, ref), (plan.com, com), (plan.com_vel, vel),
                          (plan.left_sole, left), (plan.right_sole, right),
                          (plan.left_contact, lc), (plan.right_contact, rc)):
            np.testing.assert_array_equal(got, want)
