# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Iterative ZMP correction (Fig. 1): nondivergence kept, error fed back, convergence."""
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.whole_body import zmp_correction as zc
from footstep_planner.whole_body.generator import WholeBodyGenerator
import numpy as np
import pytest
import wb_plans

LQ = SingularLQ(0.005, 0.62, discretization='euler')


@pytest.fixture(scope='module')
def gen():
    # The correction's convergence is tested on the unaligned start: with the waist lead
    # (velocity_alignment_s > 0, the default) the multi-link COM starts at the measured
    # velocity and the eq. 30 offset of the swing legs' momentum (~9 mm on these plans) is
    # what no correction can remove ("What cannot be corrected" in zmp_correction).
    return WholeBodyGenerator({'whole_body.velocity_alignment_s': 0.0})


def _run(gen, plan, m, max_iterations, gain=0.8, tol=0.005, height_gain=0.0):
    settings = gen.settings(plan, m)._replace(max_iterations=max_iterations, tolerance_m=tol,
                                              gain=gain, stall_ratio=1.0,
                                              height_gain=height_gain)
    prob = gen.correction(plan, m, settings=settings)
    prob.run()
    return prob.iterations, prob.stop, prob.loop.history, prob


def test_regenerate_com_removes_the_eq30_residual():
    rng = np.random.default_rng(0)
    n = 3000
    pref = np.cumsum(rng.normal(scale=0.01, size=(2, n)), axis=1)
    pref[:, 2000:] = pref[:, 1999:2000]
    x0, v0 = np.array([0.01, -0.02]), np.array([0.3, 0.1])
    before = [LQ.nondivergence_residual(pref[a, 0], x0[a], v0[a], pref[a]) for a in range(2)]
    shifted = pref.copy()
    com, comdot = np.empty_like(pref), np.empty_like(pref)
    biggest = zc.regenerate_com(shifted, x0, v0, LQ.constants, com, comdot, np.ones(n))
    np.testing.assert_allclose(pref - shifted, np.array(before)[:, None] * np.ones((1, n)),
                               atol=1e-12)  # a constant shift by the residual
    assert biggest == pytest.approx(max(abs(r) for r in before))
    for a in range(2):
        assert abs(LQ.nondivergence_residual(shifted[a, 0], x0[a], v0[a], shifted[a])) < 1e-12
        x, v = LQ.com_trajectory(x0[a], v0[a], shifted[a])
        np.testing.assert_allclose(com[a], x, atol=1e-12)
        assert com[a, 0] == pytest.approx(x0[a], abs=1e-12)
        assert comdot[a, 0] == pytest.approx(v0[a], abs=1e-12)
        assert abs(com[a, -1] - shifted[a, -1]) < 1e-3     # bounded: settles on the last ZMP


def test_apply_correction_feeds_back_the_aligned_error():
    n = 50
    work = zc.allocate_work(n)
    pref, zmp = work.pref, work.zmp
    pref[:] = 0.1
    pplan = np.full((2, n), 0.1)
    zmp[:] = 0.1 + np.linspace(0.0, 0.01, n)
    zc.apply_correction(pplan, work, 20, 0.5)
    expected = 0.1 - 0.5 * np.linspace(0.0, 0.01, n)[:20]
    np.testing.assert_allclose(pref[:, :20], np.tile(expected, (2, 1)))
    np.testing.assert_allclose(pref[:, 20:], 0.1)       # outside the window: untouched
    zc.apply_correction(pplan, work, n - 2, 1.0)        # window to the end: tail held
    np.testing.assert_allclose(pref[:, n - 2:], pref[:, n - 3:n - 2].repeat(2, axis=1))


@pytest.mark.parametrize('kw', [{'vx0': 0.0}, {'vx0': 0.2}, {'vx0': -0.2},
                                {'vx0': 0.2, 'vy0': 0.1, 'first': 'left'}])
def test_correction_converges_within_tolerance(gen, kw):
    plan = wb_plans.step_plan(**kw)
    its0, _, h0, _ = _run(gen, plan, 1000, 0)
    its, stop, hist, prob = _run(gen, plan, 1000, 5)
    assert stop == zc.STOP_CONVERGED and its <= 5
    assert hist[its] <= 0.005 < h0[0]
    assert hist[its] < 0.2 * h0[0]           # corrected much closer than uncorrected
    assert np.all(np.diff(hist[:its + 1]) < 0)
    zmp = prob.work.zmp[:, :1000]
    assert np.max(np.hypot(*(zmp - plan.zmp_ref.T))) == pytest.approx(hist[its])


def test_first_window_alone_converges(gen):
    plan = wb_plans.step_plan(vx0=0.3)
    its, stop, hist, prob = _run(gen, plan, 40, 5)
    assert stop == zc.STOP_CONVERGED and hist[its] <= 0.005


def test_iteration_cap_is_reported(gen):
    plan = wb_plans.step_plan(vx0=0.3)
    its, stop, hist, _ = _run(gen, plan, 1000, 1, tol=1e-5)
    assert stop == zc.STOP_ITERATION_CAP and its == 1 and hist[1] < hist[0]


def test_growing_error_keeps_the_best_iteration(gen):
    plan = wb_plans.step_plan(vx0=0.3)
    its, stop, hist, prob = _run(gen, plan, 1000, 10, gain=1.6, tol=1e-5)
    assert stop in (zc.STOP_DIVERGED, zc.STOP_ITERATION_CAP)
    if stop == zc.STOP_DIVERGED:
        zmp = prob.work.zmp[:, :1000]
        err = np.max(np.hypot(*(zmp - plan.zmp_ref.T)))
        assert err == pytest.approx(hist[its]) and err <= np.nanmin(hist[:its + 1]) + 1e-12


def test_a_shaped_shift_removes_the_residual_and_leaves_the_rest_alone():
    # the whole body shifts only the stepping phase, so the final support stays where the
    # plan put it (zmp_correction, "Nondivergence")
    rng = np.random.default_rng(1)
    n = 1000
    pref = np.cumsum(rng.normal(scale=0.01, size=(2, n)), axis=1)
    pref[:, 400:] = pref[:, 399:400]
    x0, v0 = np.array([0.02, 0.01]), np.array([0.4, -0.1])
    shape = np.ones(n)
    shape[400:] = 0.0
    shifted = pref.copy()
    com, comdot = np.empty_like(pref), np.empty_like(pref)
    zc.regenerate_com(shifted, x0, v0, LQ.constants, com, comdot, shape)
    np.testing.assert_array_equal(shifted[:, 400:], pref[:, 400:])
    step = pref[:, :400] - shifted[:, :400]
    np.testing.assert_allclose(step, step[:, :1].repeat(400, axis=1), atol=1e-12)
    for a in range(2):
        assert abs(LQ.nondivergence_residual(shifted[a, 0], x0[a], v0[a], shifted[a])) < 1e-12
        assert abs(step[a, 0]) > 1e-4


@pytest.fixture(scope='module')
def paper_push_plan():
    """Return the planner's plan for the paper's push (597 N forward), as the bench does."""
    from footstep_planner.bench.whole_body import PAPER_PUSH, push_state
    from footstep_planner.optimizer.planner import FootPlacementPlanner
    planner = FootPlacementPlanner.from_yaml()
    state = push_state(PAPER_PUSH['direction'], PAPER_PUSH['peak_n'],
                       planner.params['limits.nominal_width_m'])
    return planner.replan(state)


@pytest.fixture(scope='module')
def aligned_gen():
    return WholeBodyGenerator()   # the defaults: the multi-link COM starts at the state


def _offset(prob, m):
    """Independent numpy form of the eq. 30-weighted mean error (zc.zmp_offset)."""
    rho = 1.0 / prob.lipm.lam
    w = (1.0 - rho) * rho ** np.arange(m)
    e = prob.work.zmp[:, :m] - prob.inputs.pplan[:, :m]
    return e @ w / w.sum()


def test_level_body_keeps_the_multilink_com_level(aligned_gen, paper_push_plan):
    plan, m = paper_push_plan, paper_push_plan.n_samples
    heights = {}
    for gain in (0.0, 1.0):
        _, stop, _, prob = _run(aligned_gen, plan, m, 5, tol=1e-5, height_gain=gain)
        assert stop != zc.STOP_IK_FAILED
        z = prob.work.com_ml[:m, 2]
        heights[gain] = z.max() - z.min()
        waist_z = prob.inputs.trajectory.waist_z
        if gain == 0.0:
            assert np.all(waist_z == aligned_gen.params['whole_body.body_height_m'])
    assert heights[0.0] > 0.008          # the swing leg lifts the COM by ~13 mm
    assert heights[1.0] < 0.001          # levelled to under a millimetre


def test_a_level_body_lets_the_correction_converge_on_the_paper_push(aligned_gen,
                                                                     paper_push_plan):
    """
    Check that levelling the body makes the error fall every iteration on the paper's push.

    With the waist at one height the error grows after two iterations (the vertical terms
    are not a constant the projection removes); levelled, it falls every iteration and ends
    within 10 % of the bound no correction can go below.
    """
    plan, m = paper_push_plan, paper_push_plan.n_samples
    _, stop_flat, h_flat, _ = _run(aligned_gen, plan, m, 5, tol=1e-5)
    its, stop, hist, prob = _run(aligned_gen, plan, m, 5, tol=1e-5, height_gain=1.0)
    assert stop_flat == zc.STOP_DIVERGED
    assert stop == zc.STOP_ITERATION_CAP and its == 5
    assert np.all(np.diff(hist[:its + 1]) < 0)
    assert hist[its] < 0.9 * np.nanmin(h_flat)
    bound = np.hypot(*_offset(prob, m))
    assert bound <= hist[its] <= 1.1 * bound


def test_zmp_offset_is_the_weighted_mean_error_and_a_lower_bound(gen, paper_push_plan):
    plan, m = paper_push_plan, paper_push_plan.n_samples
    for max_iterations in (0, 3):
        _, _, hist, prob = _run(gen, plan, m, max_iterations)
        got = np.array(zc.zmp_offset(prob.inputs.pplan, prob.work, m, 1.0 / prob.lipm.lam))
        np.testing.assert_allclose(got, _offset(prob, m), rtol=1e-9, atol=1e-12)
        err = np.max(np.hypot(*(prob.work.zmp[:, :m] - prob.inputs.pplan[:, :m])))
        assert err >= np.hypot(*got)


@pytest.mark.parametrize('height_gain', [0.0, 1.0])
def test_the_correction_moves_the_offset_little_and_the_error_towards_it(
        aligned_gen, paper_push_plan, height_gain):
    """
    Check that the correction moves the offset little and the error towards it.

    The offset is set by the initial state and the legs' momentum, not by the reference
    (design note, "zmp_correction"): iterations that cut the error by 5x move it by less
    than 20 %, and with a level body the error ends near it.
    """
    plan, m = paper_push_plan, paper_push_plan.n_samples
    offsets, errors = [], []
    for max_iterations in (0, 1, 3, 5):
        its, _, hist, prob = _run(aligned_gen, plan, m, max_iterations, tol=1e-5,
                                  height_gain=height_gain)
        offsets.append(_offset(prob, m))
        errors.append(hist[its])
    offsets = np.array(offsets)
    spread = np.max(np.hypot(*(offsets - offsets[-1]).T))
    assert errors[-1] < errors[0] / 5
    assert spread < 0.2 * np.hypot(*offsets[-1])
    if height_gain:  # levelled, the loop gets there (flat, it stops ~45 % above)
        assert errors[-1] < 1.1 * np.hypot(*offsets[-1])


def test_beyond_offset_is_zero_exactly_at_the_fixed_point():
    """
    Check that an error that is a multiple of ``shape`` is the correction's fixed point.

    Distance 0 and the level is the multiple; any other error is some distance from it.
    """
    rng = np.random.default_rng(3)
    n = 800
    work = zc.allocate_work(n)
    pplan, shape, zmp = rng.normal(size=(2, n)) * 0.01, work.shape, work.zmp
    shape[:] = 1.0
    shape[500:] = 0.0
    c = np.array([0.02, -0.007])
    zmp[:] = pplan + c[:, None] * shape[None, :]
    rho = 1.0 / LQ.lam
    distance, level = zc.beyond_offset(pplan, work, n, rho)
    assert distance < 1e-12 and level == pytest.approx(np.hypot(*c), rel=1e-9)
    assert zc.at_offset(pplan, work, n, rho, 0.005)          # 21 mm left, none removable
    assert not zc.at_offset(pplan, work, n, rho, 0.03)       # within tolerance: converged
    assert not zc.at_offset(pplan, work, 40, rho, 0.005)     # a short window: not judged
    bump = np.zeros(n)
    bump[100:120] = 0.004
    zmp[0] += bump
    distance, _ = zc.beyond_offset(pplan, work, n, rho)
    assert 0.003 < distance < 0.004 + 1e-9


def test_the_paper_push_stops_at_the_offset_where_more_iterations_gain_nothing(
        aligned_gen, paper_push_plan):
    plan = paper_push_plan
    jp = aligned_gen.full(plan)
    assert jp.feasible and not jp.converged and jp.ilc_iterations <= 5
    assert 'at the offset' in jp.reason
    assert jp.zmp_error_beyond_offset_m <= aligned_gen.params['whole_body.zmp_tolerance_m']
    # 20 iterations with neither the tolerance nor the offset stop: what more could give
    its, _, hist, _ = _run(aligned_gen, plan, plan.n_samples, 20, tol=1e-7, height_gain=1.0)
    best = np.nanmin(hist[:its + 1])
    assert jp.zmp_error_m - best <= aligned_gen.params['whole_body.zmp_tolerance_m']
    assert best >= np.hypot(*jp.zmp_offset_m) * 0.95


@pytest.mark.parametrize('frames', [20, 40])
def test_a_level_body_first_window_stays_on_the_floor_and_closer_to_the_plan(
        aligned_gen, paper_push_plan, frames):
    """The window's last posed frame moves with the levelled ones (no normal-force spike)."""
    flat = WholeBodyGenerator({'whole_body.height_gain': 0.0})
    level = aligned_gen.first_window(paper_push_plan, n_frames=frames)
    assert level.feasible, level.reason
    assert level.zmp_error_m < flat.first_window(paper_push_plan, n_frames=frames).zmp_error_m


@pytest.fixture(scope='module', params=[1.0, -1.0], ids=['forward', 'backward'])
def late_push_plan(request):
    """
    Return the planner's plan from the paper's push seen 156 ms late (the 100 + 50 ms case).

    The first step goes 0.4 m in 0.14 s: the swing leg lifts and drops the multi-link COM
    fast enough that, with the waist at one height, the floor would have to pull.
    """
    from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
    planner = FootPlacementPlanner.from_yaml()
    s = request.param
    h = 0.5 * planner.params['limits.nominal_width_m']
    state = PlannerState(zmp=(0.08 * s, 0.0), com=(0.1268 * s, 0.0),
                         com_vel=(0.6347 * s, 0.0), left_sole=(0.0, h),
                         right_sole=(0.0, -h), time_s=0.0)
    return planner.replan(state)


def test_an_unlevelled_floor_pull_is_levelled_before_the_floor_is_judged(aligned_gen,
                                                                         late_push_plan):
    """
    Check that a floor pull of the unlevelled body is levelled away, not taken as the plan's.

    With the waist at one height (``height_gain`` 0: no levelling) the first evaluation
    needs the floor to pull; levelled first, the same frames stay on the floor, with no
    correction fed back from the pass (the iteration count stays 0), and the window of the
    trigger tick is feasible.
    """
    plan, m = late_push_plan, 40
    assert plan.feasible and plan.footsteps[0].t_land_s - plan.t0_s <= 0.15
    _, stop_flat, _, _ = _run(aligned_gen, plan, m, 0, height_gain=0.0)
    assert stop_flat == zc.STOP_FLOOR_PULL
    its, stop, _, prob = _run(aligned_gen, plan, m, 0, height_gain=1.0)
    assert stop == zc.STOP_ITERATION_CAP and its == 0
    assert prob.loop.levelled[0] >= 1
    window = aligned_gen.first_window(plan)
    assert window.feasible, window.reason


def test_a_body_on_the_floor_is_not_levelled_before_its_first_correction(aligned_gen,
                                                                         paper_push_plan):
    """The levelling-only pass is taken only for a floor pull: the paper's push has none."""
    _, stop, _, prob = _run(aligned_gen, paper_push_plan, 40, 5, height_gain=1.0)
    assert stop != zc.STOP_FLOOR_PULL
    assert prob.loop.levelled[0] == 0
