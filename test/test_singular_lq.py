# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The singular-LQ core against independent references (DARE, continuous LIPM, brute force)."""
import math

from footstep_planner.lipm.singular_lq import SingularLQ
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
import scipy.linalg

DTS = (0.001, 0.005, 0.01)
HEIGHTS = (0.5, 0.62, 0.9)
RS = (1e-4, 1e-6, 1e-8, 1e-10, 1e-12)


def dare_solution(lq, r):
    """K, P and the first 30 preview gains from the numerical Riccati solution (eq. 10-12)."""
    P = scipy.linalg.solve_discrete_are(lq.A, lq.b[:, None], np.outer(lq.c, lq.c),
                                        np.array([[r]]))
    den = r + lq.b @ P @ lq.b
    K = (lq.b @ P @ lq.A) / den
    a_cl = lq.A - np.outer(lq.b, K)
    f, v = [], lq.c.copy()
    for _ in range(30):  # eq. 11: f_i = (R + b'Pb)^-1 b' (A - bK)'^(i-1) c' Q
        f.append(lq.b @ v / den)
        v = a_cl.T @ v
    return K, P, np.array(f)


@pytest.mark.parametrize('dt', DTS)
@pytest.mark.parametrize('height', HEIGHTS)
def test_gains_are_the_dare_limit_as_r_goes_to_zero(dt, height):
    lq = SingularLQ(dt_s=dt, com_height_m=height)
    f_star = lq.preview_gains(30)
    errs = []
    for r in RS:
        K, P, f = dare_solution(lq, r)
        errs.append((np.max(np.abs(K - lq.K_star) / np.abs(lq.K_star)),
                     np.max(np.abs(P - lq.P_star)) / np.max(np.abs(lq.P_star)),
                     np.max(np.abs(f - f_star)) / np.max(np.abs(f_star))))
    errs = np.array(errs)
    # every error shrinks as R -> 0, roughly in proportion to R once R is small
    assert np.all(np.diff(errs, axis=0) < 0), errs
    assert np.all(errs[-2] / errs[-1] > 30), errs
    assert np.all(errs[-1] < 1e-5), errs


def test_p_star_solves_the_lyapunov_form_eq18():
    lq = SingularLQ()
    a_cl = lq.A - np.outer(lq.b, lq.K_star)
    rhs = np.outer(lq.c, lq.c) + a_cl.T @ lq.P_star @ a_cl
    assert np.allclose(lq.P_star, rhs, rtol=1e-12, atol=1e-12)
    assert np.allclose(lq.P_star, lq.P_star.T)


def test_closed_loop_eigenvalues():
    lq = SingularLQ()
    eig = np.sort(np.linalg.eigvals(lq.A - np.outer(lq.b, lq.K_star)).real)
    assert np.allclose(eig, np.sort([0.0, 1 - lq.omega * lq.dt_s, 1 / (1 + lq.omega * lq.dt_s)]),
                       atol=1e-9)


def test_preview_gain_matches_array_and_rejects_bad_index():
    lq = SingularLQ()
    assert np.allclose([lq.preview_gain(i) for i in range(1, 11)], lq.preview_gains(10))
    with pytest.raises(ValueError, match='preview index'):
        lq.preview_gain(0)


def _closed_loop_zmp(lq, ref, s0):
    """Simulate (A, b) under u = -K* s + sum_i f*_i pref_(k+i) (eq. 9 at R -> 0)."""
    u_ff = lq.feedforward(ref)
    s = np.array(s0, dtype=float)
    zmp = [s[0]]
    for k in range(len(ref) - 1):
        u = -lq.K_star @ s + u_ff[k]
        s = lq.A @ s + lq.b * u
        zmp.append(s[0])
    return np.array(zmp)


def test_closed_loop_zmp_follows_a_stepped_reference_with_one_sample_delay():
    lq = SingularLQ(dt_s=0.005, com_height_m=0.62, discretization='euler')
    ref = np.r_[np.zeros(40), 0.1 * np.ones(60), -0.05 * np.ones(100)]
    # section IV: pref_0 = pref_1 = p0; choose the COM velocity so that eq. 30 holds,
    # which is what makes e_1* of eq. 22 vanish
    p0, x0 = 0.0, 0.01
    xdot0 = lq.omega * lq.nondivergence_residual(p0, x0, 0.0, ref)
    s0 = np.array([p0, x0, xdot0])
    e1 = p0 - ref[0] + lq.dt_s * (-lq.K_star @ s0 + lq.feedforward(ref)[0])
    assert abs(e1) < 1e-12
    zmp = _closed_loop_zmp(lq, ref, s0)
    # u_k previews pref_(k+1) (eq. 9 sums from i = 1): the input applied at sample k puts
    # the ZMP exactly on the reference at sample k + 1, one sample later, for every k
    assert np.max(np.abs(zmp[1:] - ref[1:])) < 1e-9
    # and a reference violating eq. 30 is not tracked exactly
    zmp_bad = _closed_loop_zmp(lq, ref, s0 + np.array([0.0, 0.0, 0.05]))
    assert np.max(np.abs(zmp_bad[1:] - ref[1:])) > 1e-3


def test_zmp_error_decays_by_rho_per_sample_eq21():
    lq = SingularLQ(discretization='euler')
    ref = np.r_[np.zeros(20), 0.1 * np.ones(80)]
    zmp = _closed_loop_zmp(lq, ref, [0.02, 0.0, 0.0])
    e = zmp[1:30] - ref[1:30]  # same index shift as above
    assert abs(e[0]) > 1e-4
    assert np.allclose(e[1:] / e[:-1], 1 / (1 + lq.omega * lq.dt_s), rtol=1e-6)


def test_feedforward_recurrence_equals_explicit_convolution_eq24():
    lq = SingularLQ()
    rng = np.random.default_rng(1)
    ref = np.cumsum(rng.normal(0, 0.01, 200))
    f = lq.preview_gains(3000)
    ext = np.r_[ref, np.full(3000, ref[-1])]
    conv = np.array([f @ ext[k + 1:k + 3001] for k in range(len(ref))])
    assert np.allclose(lq.feedforward(ref), conv, rtol=0, atol=1e-9)


def step_reference(n, steps, p0):
    ref = np.full(n, p0, dtype=float)
    for idx, value in steps:
        ref[idx:] = value
    return ref


reference_steps = st.lists(st.tuples(st.integers(2, 280), st.floats(-0.4, 0.4)),
                           min_size=0, max_size=4)


@settings(max_examples=60, deadline=None)
@given(steps=reference_steps, x0=st.floats(-0.2, 0.2), p0=st.floats(-0.1, 0.1),
       disc=st.sampled_from(['euler', 'exact']))
def test_zero_residual_reference_gives_bounded_com_settling_on_final_zmp(steps, x0, p0, disc):
    lq = SingularLQ(discretization=disc)
    ref = step_reference(300, sorted(steps), p0)
    # eq. 30 is affine in xdot0 with slope -1/a: solve it for the velocity
    xdot0 = lq.omega * lq.nondivergence_residual(p0, x0, 0.0, ref)
    assert abs(lq.nondivergence_residual(p0, x0, xdot0, ref)) < 1e-12
    long_ref = np.r_[ref, np.full(1700, ref[-1])]
    x, _ = lq.com_trajectory(x0, xdot0, long_ref)
    assert np.all(np.isfinite(x))
    assert np.max(np.abs(x)) < 2.0
    assert abs(x[-1] - ref[-1]) < 1e-6


@settings(max_examples=40, deadline=None)
@given(steps=reference_steps, delta=st.floats(1e-4, 0.05), sign=st.sampled_from([-1, 1]))
def test_nonzero_residual_makes_the_com_diverge_like_lambda_to_the_k(steps, delta, sign):
    lq = SingularLQ(discretization='euler')
    ref = step_reference(1000, sorted(steps), 0.0)
    xdot0 = lq.omega * lq.nondivergence_residual(0.0, 0.0, 0.0, ref) + sign * delta
    r = lq.nondivergence_residual(0.0, 0.0, xdot0, ref)
    assert r == pytest.approx(-sign * delta / lq.omega, rel=1e-9, abs=1e-15)
    x_fwd, _ = lq.forward_integration(0.0, xdot0, ref)
    x, _ = lq.com_trajectory(0.0, xdot0, ref)
    assert np.allclose(x, x_fwd, rtol=1e-7, atol=1e-9)
    # x - p_final = -(r/2) lam^k + a decaying mode: the growth is exactly lam per sample
    k = np.arange(900, 1000)
    lam = 1 + lq.omega * lq.dt_s
    assert np.allclose((x[k] - ref[-1]) / lam ** k, -r / 2, rtol=1e-6)


@settings(max_examples=40, deadline=None)
@given(steps=reference_steps, x0=st.floats(-0.2, 0.2), xdot0=st.floats(-1, 1))
def test_stable_com_matches_forward_integration_at_n300(steps, x0, xdot0):
    lq = SingularLQ(discretization='euler')
    ref = step_reference(300, sorted(steps), 0.0)
    x, v = lq.com_trajectory(x0, xdot0, ref)
    xf, vf = lq.forward_integration(x0, xdot0, ref)
    assert np.max(np.abs(x - xf)) < 1e-9
    assert np.max(np.abs(v - vf)) < 1e-8


def test_long_horizon_stays_finite_where_forward_integration_blows_up():
    lq = SingularLQ(discretization='euler')
    ref = step_reference(3000, [(100, 0.1), (200, -0.1), (300, 0.05)], 0.0)
    xdot0 = lq.omega * lq.nondivergence_residual(0.0, 0.0, 0.0, ref)
    x, v = lq.com_trajectory(0.0, xdot0, ref)
    assert np.all(np.isfinite(x)) and abs(x[-1] - 0.05) < 1e-9 and abs(v[-1]) < 1e-9
    xf, _ = lq.forward_integration(0.0, xdot0, ref)
    assert abs(xf[-1] - 0.05) > 1.0  # the numerical trap: rounding times lam^3000


def test_residual_is_vectorised_over_candidates():
    lq = SingularLQ()
    rng = np.random.default_rng(2)
    cands = rng.normal(0, 0.1, (50, 120))
    batch = lq.nondivergence_residual(0.01, 0.02, 0.3, cands)
    single = [lq.nondivergence_residual(0.01, 0.02, 0.3, c) for c in cands]
    assert batch.shape == (50,) and np.allclose(batch, single, atol=1e-15)
    # independent form (before summation by parts): xi0 must equal
    # sum_k (lam - 1) rho^(k+1) q_k over the reference held after its end
    q = np.concatenate([cands, np.repeat(cands[:, -1:], 6000, axis=1)], axis=1)
    q[:, 0] = 0.01
    k = np.arange(q.shape[1])
    xi_bounded = q @ ((lq.lam - 1) * lq.rho ** (k + 1))
    expected = xi_bounded - (0.02 + 0.3 / lq.omega)
    assert np.allclose(batch, expected, atol=1e-12)


def test_exact_discretization_tracks_the_continuous_pendulum():
    lq = SingularLQ(discretization='exact')
    ref = step_reference(600, [(50, 0.1), (150, 0.2)], 0.0)
    x, v = lq.com_trajectory(0.0, 0.4, ref)
    xf, vf = lq.forward_integration(0.0, 0.4, ref)  # exact ZOH propagation, short horizon
    assert np.max(np.abs(x - xf)) < 1e-8


def continuous_capture_residual(omega, x0, xdot0, times, values, p0):
    """x0 + xdot0/omega - int_0^inf omega e^(-omega t) p(t) dt for a stepped p(t)."""
    edges = np.r_[0.0, times, np.inf]
    levels = np.r_[p0, values]
    integral = np.sum(levels * (np.exp(-omega * edges[:-1]) - np.exp(-omega * edges[1:])))
    return integral - (x0 + xdot0 / omega)


def test_eq30_converges_to_the_continuous_capture_point_condition_at_first_order():
    times, values = np.array([0.2, 0.5, 0.8]), np.array([0.12, -0.05, 0.03])
    height = 0.62
    omega = math.sqrt(9.80665 / height)
    x0 = 0.01
    # a state that satisfies the continuous condition exactly
    xdot0 = omega * (continuous_capture_residual(omega, x0, 0.0, times, values, 0.0))
    assert abs(continuous_capture_residual(omega, x0, xdot0, times, values, 0.0)) < 1e-15
    res = []
    for dt in (0.01, 0.005, 0.0025, 0.001):
        lq = SingularLQ(dt_s=dt, com_height_m=height, discretization='euler')
        n = int(round(2.0 / dt))
        ref = step_reference(n, [(int(round(t / dt)), v) for t, v in zip(times, values)], 0.0)
        res.append(lq.nondivergence_residual(0.0, x0, xdot0, ref))
    res = np.abs(res)
    orders = np.log(res[:-1] / res[1:]) / np.log(np.array([2.0, 2.0, 2.5]))
    assert np.all(res[1:] < res[:-1])
    assert np.allclose(orders, 1.0, atol=0.15), orders


@pytest.mark.parametrize('kwargs, name', [
    ({'dt_s': 0.0}, 'dt_s'), ({'dt_s': -1e-3}, 'dt_s'), ({'com_height_m': 0}, 'com_height_m'),
    ({'com_height_m': float('nan')}, 'com_height_m'),
    ({'gravity_mps2': float('inf')}, 'gravity_mps2'),
    ({'discretization': 'rk4'}, 'discretization')])
def test_bad_construction_is_refused_with_the_argument_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        SingularLQ(**kwargs)


def test_bad_references_and_states_are_refused():
    lq = SingularLQ()
    with pytest.raises(ValueError, match='zmp_ref'):
        lq.com_trajectory(0.0, 0.0, [])
    with pytest.raises(ValueError, match='zmp_ref'):
        lq.nondivergence_residual(0.0, 0.0, 0.0, [0.0, float('nan')])
    with pytest.raises(ValueError, match='xdot0'):
        lq.com_trajectory(0.0, float('inf'), [0.0, 0.1])
    with pytest.raises(ValueError, match='p0'):
        lq.nondivergence_residual(None, 0.0, 0.0, [0.0])
    with pytest.raises(ValueError, match='zmp_ref'):
        lq.feedforward(np.zeros((2, 2, 2)))


@settings(max_examples=30, deadline=None)
@given(st.integers(min_value=1, max_value=400), st.floats(-0.1, 0.1), st.floats(-0.5, 0.5))
def test_com_prefix_kernel_is_the_full_kernel_cut_short(n_keep, x0, xdot0):
    # the whole-body window reads only its first frames' COM: the prefix kernel must give
    # exactly those of com_kernel, the eq. 30 residual included
    from footstep_planner.lipm.singular_lq import com_kernel, com_prefix_kernel
    lq = SingularLQ(discretization='euler')
    rng = np.random.default_rng(n_keep)
    pref = np.cumsum(rng.normal(scale=0.01, size=400))
    x_full, v_full = np.empty(400), np.empty(400)
    r_full = com_kernel(x0, xdot0, pref, lq.omega, lq.lam, lq.mu, 1e-9, x_full, v_full)
    x, v = np.full(400, np.nan), np.full(400, np.nan)
    r = com_prefix_kernel(x0, xdot0, pref, lq.omega, lq.lam, lq.mu, 1e-9, n_keep, x, v)
    assert r == r_full
    np.testing.assert_array_equal(x[:n_keep], x_full[:n_keep])
    np.testing.assert_array_equal(v[:n_keep], v_full[:n_keep])
