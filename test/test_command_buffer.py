# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""CommandBuffer: JTC-like interpolation and hold, against scipy's Hermite spline."""
from footstep_planner.bridge.command_buffer import CommandBuffer
from footstep_planner.exceptions import InputError
from hypothesis import given, settings
from hypothesis import strategies as st
from msg_adapters import TrajectoryArrays
import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

J = 12


def traj(times, q, v=None, start=0.0):
    return TrajectoryArrays(start_s=start, times_s=np.asarray(times, float),
                            positions=np.asarray(q, float),
                            velocities=None if v is None else np.asarray(v, float),
                            order=np.arange(J))


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 8), st.integers(0, 10_000))
def test_hermite_matches_scipy(n, seed):
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.001, 0.05, n))
    q = rng.uniform(-1, 1, (n, J))
    v = rng.uniform(-2, 2, (n, J))
    buf = CommandBuffer(np.zeros(J))
    buf.load(traj(times, q, v, start=10.0), now_s=10.0 + times[0])  # first point due now
    ref = CubicHermiteSpline(10.0 + times, q, v)
    for t in np.linspace(10.0 + times[0], 10.0 + times[-1] - 1e-9, 57):
        np.testing.assert_allclose(buf.sample(t), ref(t), atol=1e-10)
        np.testing.assert_allclose(buf.velocity, ref(t, 1), atol=1e-8)


def test_positions_only_interpolate_linearly():
    times = [0.0, 0.1, 0.3]
    q = np.outer([0.0, 1.0, -1.0], np.ones(J))
    buf = CommandBuffer(np.zeros(J))
    buf.load(traj(times, q), now_s=5.0)  # stamp 0: starts on receipt
    for t in (5.0, 5.05, 5.1, 5.2, 5.29):
        np.testing.assert_allclose(buf.sample(t), np.interp(t - 5.0, times, q[:, 0]),
                                   atol=1e-12)


def test_after_the_last_point_it_holds_with_zero_velocity():
    buf = CommandBuffer(np.zeros(J))
    buf.load(traj([0.0, 0.1], np.ones((2, J)) * [[0.0], [0.5]], np.zeros((2, J))), now_s=0.0)
    assert buf.active
    buf.sample(0.2)
    assert not buf.active
    np.testing.assert_array_equal(buf.position, 0.5)
    np.testing.assert_array_equal(buf.velocity, 0.0)
    np.testing.assert_array_equal(buf.sample(9.0), 0.5)


def test_a_later_first_point_is_reached_from_the_current_command():
    q0 = np.full(J, 0.2)
    buf = CommandBuffer(q0)
    buf.load(traj([0.5], np.full((1, J), 0.7), np.zeros((1, J))), now_s=1.0)
    np.testing.assert_allclose(buf.sample(1.0), 0.2)     # no jump on receipt
    ref = CubicHermiteSpline([1.0, 1.5], [0.2, 0.7], [0.0, 0.0])
    np.testing.assert_allclose(buf.sample(1.25), ref(1.25), atol=1e-12)
    np.testing.assert_allclose(buf.sample(1.6), 0.7)


def test_a_trajectory_that_started_in_the_past_is_joined_at_the_present():
    times = np.arange(0.0, 1.0, 0.1)
    q = np.outer(times, np.ones(J))
    buf = CommandBuffer(np.zeros(J))
    buf.load(traj(times, q, np.ones((10, J)), start=100.0), now_s=100.45)
    np.testing.assert_allclose(buf.sample(100.45), 0.45, atol=1e-12)


def test_replacement_and_hold():
    buf = CommandBuffer(np.zeros(J))
    buf.load(traj([0.0, 1.0], np.outer([0.0, 1.0], np.ones(J)), np.ones((2, J))), now_s=0.0)
    buf.sample(0.5)
    buf.hold()
    assert not buf.active
    held = buf.position.copy()
    np.testing.assert_array_equal(buf.sample(0.9), held)
    buf.hold(np.full(J, 0.3))
    np.testing.assert_array_equal(buf.sample(1.0), 0.3)
    with pytest.raises(InputError):
        buf.hold(np.full(J, np.nan))


def test_capacity_and_shape_are_enforced():
    buf = CommandBuffer(np.zeros(J), max_points=3)
    with pytest.raises(InputError, match='max_points'):
        buf.load(traj(np.arange(4) * 0.1, np.zeros((4, J))), now_s=0.0)
    with pytest.raises(InputError):
        buf.load(traj([0.1], np.zeros((1, J - 1))), now_s=0.0)
    with pytest.raises(InputError):
        CommandBuffer([0.0, np.inf])
