"""Iterative ZMP correction (Fig. 1): nondivergence kept, error fed back, convergence."""
import numpy as np
import pytest

import wb_plans
from footstep_planner import zmp_correction as zc
from footstep_planner.singular_lq import SingularLQ
from footstep_planner.whole_body import WholeBodyGenerator, _Problem

LQ = SingularLQ(0.005, 0.62, discretization='euler')


@pytest.fixture(scope='module')
def gen():
    # The correction's convergence is tested on the unaligned start: with the waist lead
    # (velocity_alignment_s > 0, the default) the multi-link COM starts at the measured
    # velocity and the eq. 30 offset of the swing legs' momentum (~9 mm on these plans) is
    # what no correction can remove ("What cannot be corrected" in zmp_correction).
    return WholeBodyGenerator({'whole_body.velocity_alignment_s': 0.0})


def _run(gen, plan, m, max_iterations, gain=0.8, tol=0.005):
    prob = _Problem(gen, plan, m)
    lq, traj, legs, com_ik, arrays, scratch, work = gen._kernel_args(prob)
    history = np.full(max_iterations + 1, np.nan)
    its, stop = zc.correct(m, max_iterations, tol, gain, prob.x0, prob.xdot0, prob.pplan, lq,
                           traj, legs, com_ik, arrays, scratch, work, plan.dt_s, 9.80665, 0.0,
                           gen.kin.total_mass_kg, history)
    return int(its), int(stop), history, prob


def test_regenerate_com_removes_the_eq30_residual():
    rng = np.random.default_rng(0)
    n = 3000
    pref = np.cumsum(rng.normal(scale=0.01, size=(2, n)), axis=1)
    pref[:, 2000:] = pref[:, 1999:2000]
    x0, v0 = np.array([0.01, -0.02]), np.array([0.3, 0.1])
    before = [LQ.nondivergence_residual(pref[a, 0], x0[a], v0[a], pref[a]) for a in range(2)]
    shifted = pref.copy()
    com, comdot = np.empty_like(pref), np.empty_like(pref)
    biggest = zc.regenerate_com(shifted, x0, v0, LQ.omega, LQ.lam, LQ.mu, com, comdot)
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
    pref, zmp = work[0], work[9]
    pref[:] = 0.1
    pplan = np.full((2, n), 0.1)
    zmp[:] = 0.1 + np.linspace(0.0, 0.01, n)
    zc.apply_correction(pplan, work, 20, 0.5)
    expected = 0.1 - 0.5 * np.linspace(0.0, 0.01, n)[:20]
    np.testing.assert_allclose(pref[:, :20], np.tile(expected, (2, 1)))
    np.testing.assert_allclose(pref[:, 20:], 0.1)       # outside the window: untouched
    zc.apply_correction(pplan, work, n - 2, 1.0)        # window to the end: tail held
    np.testing.assert_allclose(pref[:, n - 2:], pref[:, n - 3:n - 2].repeat(2, axis=1))


@pytest.mark.parametrize('kw', [dict(vx0=0.0), dict(vx0=0.2), dict(vx0=-0.2),
                                dict(vx0=0.2, vy0=0.1, first='left')])
def test_correction_converges_within_tolerance(gen, kw):
    plan = wb_plans.step_plan(**kw)
    its0, _, h0, _ = _run(gen, plan, 1000, 0)
    its, stop, hist, prob = _run(gen, plan, 1000, 5)
    assert stop == zc.STOP_CONVERGED and its <= 5
    assert hist[its] <= 0.005 < h0[0]
    assert hist[its] < 0.2 * h0[0]           # corrected much closer than uncorrected
    assert np.all(np.diff(hist[:its + 1]) < 0)
    zmp = prob.work[9][:, :1000]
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
        zmp = prob.work[9][:, :1000]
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
    zc.regenerate_com(shifted, x0, v0, LQ.omega, LQ.lam, LQ.mu, com, comdot, shape)
    np.testing.assert_array_equal(shifted[:, 400:], pref[:, 400:])
    step = pref[:, :400] - shifted[:, :400]
    np.testing.assert_allclose(step, step[:, :1].repeat(400, axis=1), atol=1e-12)
    for a in range(2):
        assert abs(LQ.nondivergence_residual(shifted[a, 0], x0[a], v0[a], shifted[a])) < 1e-12
        assert abs(step[a, 0]) > 1e-4
