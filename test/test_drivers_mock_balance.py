# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""ScalarBalance against the reference implementation in footstep_planner.lipm.simulator."""
from footstep_planner.bridge.drivers.mock.balance import ScalarBalance
from footstep_planner.lipm.simulator import (clip_to_polygon, DcmStabilizer, LipmSimulator,
                                             support_polygon)
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

coord = st.floats(-0.5, 0.5)
POLYGONS = [support_polygon([(0.0, 0.09), (0.0, -0.09)], 0.22, 0.12),
            support_polygon([(0.1, 0.09, 0.3)], 0.22, 0.12),
            support_polygon([(0.25, -0.1, -0.2), (0.0, 0.1)], 0.22, 0.12)]


@given(coord, coord, st.sampled_from(range(len(POLYGONS))))
def test_clip_matches_lipm_sim(x, y, k):
    bal = ScalarBalance(4.0, 53.0, 2.0, (0.08, 0.04))
    bal.set_polygon(POLYGONS[k])
    qx, qy, clipped = bal.clip(x, y)
    ref = clip_to_polygon([x, y], POLYGONS[k])
    np.testing.assert_allclose([qx, qy], ref, atol=1e-15)
    assert clipped == (not np.allclose(ref, [x, y], atol=0.0))


@settings(max_examples=50)
@given(st.lists(coord, min_size=10, max_size=10), st.floats(0.0, 5.0))
def test_stabiliser_and_rk4_match_lipm_sim(v, gain):
    omega = np.sqrt(9.80665 / 0.62)
    bal = ScalarBalance(omega, 53.0, gain, (0.08, 0.04), com_xy=(v[0], v[1]))
    bal.vx, bal.vy = v[2], v[3]
    bal.set_polygon([(-10, -10), (10, -10), (10, 10), (-10, 10)])  # no support clip here
    ref_sim = LipmSimulator(0.62, 53.0, 9.80665, dt_s=0.001, com=(v[0], v[1]),
                            com_vel=(v[2], v[3]))
    ref_stab = DcmStabilizer(omega, gain, (0.08, 0.04))
    px, py, _ = bal.zmp(v[4], v[5], v[6], v[7], v[8], v[9])
    ref_p = ref_stab.zmp(ref_sim.com, ref_sim.com_vel, (v[4], v[5]), (v[6], v[7]),
                         (v[8], v[9]))
    np.testing.assert_allclose([px, py], ref_p, atol=1e-14)
    force = (120.0, -40.0)
    for _ in range(20):
        bal.step(px, py, *force, 0.001)
        ref_sim.step(ref_p, force)
    np.testing.assert_allclose([bal.x, bal.y], ref_sim.com, atol=1e-12)
    np.testing.assert_allclose([bal.vx, bal.vy], ref_sim.com_vel, atol=1e-11)
    np.testing.assert_allclose([bal.ax, bal.ay], ref_sim.com_acc, atol=1e-9)


def test_rk4_agrees_with_the_exact_pendulum():
    # x'' = w^2 (x - p): x(t) = p + (x0 - p) cosh(wt) + v0/w sinh(wt)
    w = 4.0
    bal = ScalarBalance(w, 53.0, 0.0, (0.0, 0.0), com_xy=(0.01, 0.0))
    for _ in range(500):
        bal.step(0.0, 0.0, 0.0, 0.0, 0.001)
    assert bal.x == pytest.approx(0.01 * np.cosh(w * 0.5), rel=1e-10)


def test_distance_outside():
    bal = ScalarBalance(4.0, 53.0, 2.0, (0.08, 0.04))
    bal.set_polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    assert bal.distance_outside(0.5, 0.5) == 0.0
    assert bal.distance_outside(2.0, 0.5) == pytest.approx(1.0)
