# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The URDF-limit check of joint trajectories: first violation found, velocities sent."""
from footstep_planner.whole_body import joint_limits as jl
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

DT = 0.005
LOWER, UPPER, VLIM = np.full(3, -1.0), np.full(3, 1.0), np.full(3, 2.0)


def _check(q, m=None):
    m = q.shape[0] - 1 if m is None else m
    vel = np.empty((m, q.shape[1]))
    return jl.limits_kernel(q, m, DT, LOWER, UPPER, VLIM, vel), vel


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1.2, 1.2), min_size=12, max_size=60))
def test_the_first_violation_is_the_one_a_plain_scan_finds(values):
    n = len(values) // 3
    q = np.array(values[:3 * n]).reshape(n, 3) * np.linspace(0.0, 1.0, n)[:, None]
    (k, j, kind), vel = _check(q)
    m = n - 1
    expected = np.gradient(q, DT, axis=0)[:m]
    expected[0] = (q[1] - q[0]) / DT
    np.testing.assert_allclose(vel, expected, atol=1e-9)
    found = None
    for kk in range(m):
        for jj in range(3):
            if q[kk, jj] < -1.0:
                found = (kk, jj, jl.LIMIT_LOWER)
            elif q[kk, jj] > 1.0:
                found = (kk, jj, jl.LIMIT_UPPER)
            elif abs(vel[kk, jj]) > 2.0:
                found = (kk, jj, jl.LIMIT_VELOCITY)
            if found:
                break
        if found:
            break
    assert (k, j, kind) == (found or (-1, -1, jl.LIMIT_OK))


def test_describe_names_joint_time_and_limit():
    text = jl.describe_violation(jl.LIMIT_UPPER, 'l_knee_pitch', 1.2345, 2.5, 0.0, -0.1, 2.4,
                                 17.0)
    assert 'l_knee_pitch' in text and 't=1.234 s' in text and 'upper limit 2.4000' in text
    text = jl.describe_violation(jl.LIMIT_VELOCITY, 'r_hip_yaw', 0.5, 0.0, -20.0, -1, 1, 17.45)
    assert 'velocity -20.000 rad/s' in text and '17.450' in text
    with pytest.raises(ValueError):
        jl.describe_violation(jl.LIMIT_OK, 'x', 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
