# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Cycloid swing: rest at both ends on the right soles, derivatives consistent."""
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.steps import step_positions
from footstep_planner.optimizer.swing import sole_trajectories, swing_segment, TWO_PI
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest


def cycloid(tau, distance_m, height_m: float, duration_s: float):
    """
    Return the module docstring's cycloid, continuous (the independent reference).

    Offset along the swing (m), height (m), their velocities (m/s) and accelerations
    (m/s^2).
    """
    tau = np.asarray(tau, dtype=np.float64)
    th = TWO_PI * tau
    s, c = np.sin(th), np.cos(th)
    pos = distance_m * (tau - s / TWO_PI)
    vel = distance_m * (1.0 - c) / duration_s
    acc = distance_m * TWO_PI * s / duration_s ** 2
    z = 0.5 * height_m * (1.0 - c)
    zvel = 0.5 * height_m * TWO_PI * s / duration_s
    zacc = 0.5 * height_m * (TWO_PI / duration_s) ** 2 * c
    return pos, z, vel, zvel, acc, zacc


@settings(max_examples=50, deadline=None)
@given(d=st.floats(-0.5, 0.5), h=st.floats(0.0, 0.2), T=st.floats(0.05, 1.0))
def test_cycloid_rests_at_both_ends_and_peaks_mid_swing(d, h, T):
    pos, z, vel, zvel, acc, zacc = cycloid(np.array([0.0, 0.5, 1.0]), d, h, T)
    assert pos[0] == 0.0 and pos[2] == pytest.approx(d, abs=1e-15)
    assert pos[1] == pytest.approx(d / 2, abs=1e-15)
    np.testing.assert_allclose(vel[[0, 2]], 0.0, atol=1e-12)
    np.testing.assert_allclose(zvel[[0, 2]], 0.0, atol=1e-12)
    np.testing.assert_allclose(z[[0, 2]], 0.0, atol=1e-15)
    assert z[1] == pytest.approx(h)


def test_cycloid_derivatives_match_finite_differences():
    d, h, T = 0.3, 0.05, 0.4
    tau = np.linspace(0.0, 1.0, 20001)
    t = tau * T
    pos, z, vel, zvel, acc, zacc = cycloid(tau, d, h, T)
    for f, df in ((pos, vel), (vel, acc), (z, zvel), (zvel, zacc)):
        num = np.gradient(f, t)
        np.testing.assert_allclose(num[5:-5], df[5:-5], atol=1e-4 * np.abs(df).max() + 1e-9)


def test_swing_segment_on_the_grid():
    pos, acc, contact = swing_segment((0.0, 0.1), (0.3, 0.2), 10, 50, 0.005, 0.05, 80)
    np.testing.assert_allclose(pos[:11], [[0.0, 0.1, 0.0]] * 11, atol=1e-15)
    np.testing.assert_allclose(pos[50:], [[0.3, 0.2, 0.0]] * 30, atol=1e-15)
    assert pos[30, 2] == pytest.approx(0.05)
    assert contact[:11].all() and contact[50:].all() and not contact[11:50].any()
    # the grid samples the continuous cycloid, positions and accelerations
    tau = (np.arange(11, 50) - 10) / 40
    p_ref, z_ref, _, _, a_ref, za_ref = cycloid(tau, 0.3, 0.05, 40 * 0.005)
    np.testing.assert_allclose(pos[11:50, 0], p_ref, atol=1e-12)
    np.testing.assert_allclose(pos[11:50, 2], z_ref, atol=1e-12)
    np.testing.assert_allclose(acc[11:50, 0], a_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(acc[11:50, 2], za_ref, rtol=1e-9, atol=1e-9)
    # the sampled acceleration is the second difference of the sampled position
    dd = np.diff(pos[10:51, 0], 2) / 0.005 ** 2
    np.testing.assert_allclose(dd, acc[11:50, 0], atol=0.02 * np.abs(acc[:, 0]).max())


@pytest.mark.parametrize('vel', [(0.6, 0.1), (-0.5, -0.2)])
def test_soles_start_on_the_current_soles_and_land_on_the_steps(vel):
    planner = FootPlacementPlanner()
    w = planner.params['limits.nominal_width_m']
    s, side, origin, lo, hi = planner.prepare(PlannerState(
        zmp=(0, 0), com=(0.02, 0), com_vel=vel, left_sole=(0, w / 2), right_sole=(0, -w / 2),
        time_s=0.0))
    z = 0.3 * lo + 0.7 * hi
    prob = planner.problem
    a_pos, a_acc, a_c, b_pos, b_acc, b_c = sole_trajectories(prob, z, 400)
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    sa = prob[[pb.AX, pb.AY]]
    np.testing.assert_allclose(a_pos[0, :2], sa)
    np.testing.assert_allclose(b_pos[0, :2], (0.0, 0.0))
    np.testing.assert_allclose(a_pos[k1, :2], p1, atol=1e-15)
    np.testing.assert_allclose(b_pos[k2, :2], p2, atol=1e-15)
    np.testing.assert_allclose(a_pos[k3:, :2], np.tile(p3, (400 - k3, 1)), atol=1e-15)
    assert np.all(a_pos[[0, k1, k2, k3], 2] == 0.0) and np.all(b_pos[[k1, k2], 2] == 0.0)
    # never both feet in the air; each foot swings when the other is down
    assert np.all(a_c | b_c)
    assert not a_c[3:k1].any() and not b_c[k1 + 1:k2].any() and not a_c[k2 + 1:k3].any()
