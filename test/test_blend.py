# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The entry blend: a jump in the commanded joints fades out, smooth targets pass."""
import math

from footstep_planner.bridge.drivers.stabilizer import EntryBlend
import numpy as np
import pytest


def _ramp(t):
    return np.array([0.1 * t, -0.2 * t])


def test_a_smooth_trajectory_passes_through_unchanged():
    blend = EntryBlend(0.05)
    blend.reset(_ramp(0.0))
    for k in range(1, 200):
        t = k * 0.001
        blend.write(_ramp(t), t)
        np.testing.assert_allclose(blend.output(t), _ramp(t), atol=1e-15)
    assert blend.blends == 0


def test_a_jump_fades_out_over_the_duration_with_no_step():
    blend = EntryBlend(0.05)
    blend.reset(np.zeros(2))
    for k in range(1, 11):
        blend.write(np.zeros(2), k * 1e-3)
    t_jump = 0.011
    target = np.array([0.2, -0.1])
    blend.write(target, t_jump)
    assert blend.blends == 1
    np.testing.assert_allclose(blend.output(t_jump), 0.0, atol=1e-15)  # no step
    np.testing.assert_allclose(blend.output(t_jump + 0.025), 0.5 * target, atol=1e-12)
    np.testing.assert_allclose(blend.output(t_jump + 0.05), target, atol=1e-15)
    assert blend.blending(t_jump + 0.049) and not blend.blending(t_jump + 0.05)
    outputs = [blend.output(t_jump + k * 1e-3) for k in range(51)]
    steps = np.abs(np.diff(outputs, axis=0)).max(axis=0)
    # the half cosine's steepest step is pi/2 times the mean one
    assert np.all(steps <= np.abs(target) * math.pi / 2 / 50 * 1.01)


def test_a_jump_during_a_blend_starts_from_the_output():
    blend = EntryBlend(0.05)
    blend.reset(np.zeros(1))
    blend.write(np.ones(1), 0.001)
    before = blend.output(0.02)
    blend.write(-np.ones(1), 0.02)
    assert blend.blends == 2
    np.testing.assert_allclose(blend.output(0.02), before, atol=1e-15)
    np.testing.assert_allclose(blend.output(0.07), -1.0)


def test_without_duration_the_target_switches_at_once():
    blend = EntryBlend(0.0)
    blend.reset(np.zeros(1))
    blend.write(np.ones(1), 0.001)
    assert blend.output(0.001)[0] == 1.0 and blend.blends == 0
    with pytest.raises(ValueError):
        EntryBlend(-0.1)
    with pytest.raises(ValueError):
        EntryBlend(0.05, jump_rad=0.0)
