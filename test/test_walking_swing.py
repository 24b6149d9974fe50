# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The walking swing: vertical at both ends (walking.swing_vertical_share), cycloid between."""
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.walking import kernels as kn
from footstep_planner.walking.footsteps import SolePose, WalkingStep
from footstep_planner.walking.pattern import WalkingPatternGenerator, WalkingState
import numpy as np
import pytest

START = WalkingState(0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), SolePose(0.0, 0.09, 0.0),
                     SolePose(0.0, -0.09, 0.0))
# the left sole from (0, 0.09, 0) to (0.25, 0.12, 0.2): lift-off 0.8 s, landing 1.4 s
STEP = WalkingStep('left', 0.25, 0.12, 1.4, 0.2, 0.8)


def _left_swing(share):
    gen = WalkingPatternGenerator({'walking.swing_vertical_share': share})
    table = gen.generate(START, (STEP,), stopping=True).table
    k0, k1 = int(round(0.8 / gen.dt_s)), int(round(1.4 / gen.dt_s))
    tau = (np.arange(k0, k1 + 1) - k0) / (k1 - k0)
    return tau, table[k0:k1 + 1], gen


@pytest.mark.parametrize('share', [0.1, 0.15, 0.25])
def test_the_sole_moves_only_vertically_near_lift_off_and_touch_down(share):
    tau, rows, _ = _left_swing(share)
    start = (0.0, 0.09, 0.0)
    end = (STEP.x, STEP.y, STEP.yaw_rad)
    early, late = tau <= share + 1e-12, tau >= 1.0 - share - 1e-12
    for col, a, b in zip((kn.LX, kn.LY, kn.LYAW), start, end):
        np.testing.assert_allclose(rows[early, col], a, atol=1e-12)
        np.testing.assert_allclose(rows[late, col], b, atol=1e-12)
    inner = ~early & ~late
    assert np.all(np.diff(rows[inner, kn.LX]) > 0.0)   # forward, monotonic, between
    # the height is the cycloid of the whole swing, whatever the share
    z = 0.5 * 0.04 * (1.0 - np.cos(2.0 * np.pi * tau))
    np.testing.assert_allclose(rows[:, kn.LZ], z, atol=1e-12)


def test_share_zero_is_the_cycloid_of_the_whole_swing():
    tau, rows, _ = _left_swing(0.0)
    u = tau - np.sin(2.0 * np.pi * tau) / (2.0 * np.pi)
    np.testing.assert_allclose(rows[:, kn.LX], STEP.x * u, atol=1e-12)
    np.testing.assert_allclose(rows[:, kn.LYAW], STEP.yaw_rad * u, atol=1e-12)


def test_a_share_beyond_its_range_is_refused():
    with pytest.raises(ConfigurationError, match='swing_vertical_share'):
        WalkingPatternGenerator({'walking.swing_vertical_share': 0.5})
