# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The stabiliser's control laws: DCM feedback, ZMP distribution, clipping, integrators."""
import math

from footstep_planner.bridge.drivers.stabilizer import feedback as fb
import numpy as np
import pytest


def test_dcm_feedback_moves_the_zmp_by_one_plus_k_over_omega_times_the_error():
    zmp = fb.desired_zmp([0.01, 0.0], [0.02, 0.0], [0.03, -0.01], 4.0, 2.0)
    np.testing.assert_allclose(zmp, [0.01 + 1.5 * 0.01, -1.5 * 0.01])
    np.testing.assert_allclose(fb.desired_zmp([0.0, 0.0], [0.1, 0.1], [0.1, 0.1], 4.0, 9.0),
                               0.0)


def test_distribution_keeps_the_zmp_and_splits_the_force_along_the_feet():
    centres = np.array([[0.02, 0.09], [0.02, -0.09]])
    for p in ([0.02, 0.0], [0.05, 0.045], [-0.01, -0.06]):
        share, cop = fb.distribute(p, centres, (True, True))
        assert share.sum() == pytest.approx(1.0)
        np.testing.assert_allclose(share @ cop, p, atol=1e-15)
    share, _ = fb.distribute([0.0, 0.09], centres, (True, True))
    np.testing.assert_allclose(share, [1.0, 0.0])
    share, cop = fb.distribute([0.05, -0.1], centres, (False, True))
    np.testing.assert_allclose(share, [0.0, 1.0])
    np.testing.assert_allclose(cop[1], [0.05, -0.1])
    share, cop = fb.distribute([0.05, -0.1], centres, (False, False))
    assert share.sum() == 0.0
    np.testing.assert_allclose(cop, centres)


def test_a_centre_of_pressure_is_clipped_into_the_sole_less_the_margin():
    clipped = fb.clip_to_sole([0.5, -0.5], 0.11, 0.06, 0.02, 0.01)
    np.testing.assert_allclose(clipped, [0.02 + 0.10, -0.05])
    np.testing.assert_allclose(fb.clip_to_sole([0.0, 0.01], 0.11, 0.06, 0.02, 0.01),
                               [0.0, 0.01])


def test_leaky_integrators_integrate_decay_and_clip():
    x = np.zeros(2)
    for _ in range(1000):
        fb.leaky_step(x, [1.0, -100.0], 1e9, 0.5, 1e-3)
    np.testing.assert_allclose(x, [0.5, -0.5])  # 1.0 integrated, clipped at 0.5
    y = np.array([1.0])
    fb.leaky_step(y, 0.0, 0.5, 10.0, 0.5)
    assert y[0] == pytest.approx(math.exp(-1.0))


def test_ankle_rates_press_the_toe_to_move_the_cop_forward():
    roll_rate, pitch_rate = fb.ankle_rates([0.03, 0.0], [0.0, 0.0], 300.0, 150.0)
    assert pitch_rate == pytest.approx(300.0 * 0.03 / 150.0) and roll_rate == 0.0
    roll_rate, pitch_rate = fb.ankle_rates([0.0, 0.02], [0.0, 0.0], 300.0, 150.0)
    assert roll_rate == pytest.approx(-300.0 * 0.02 / 150.0) and pitch_rate == 0.0
    assert np.all(fb.ankle_rates([0.1, 0.1], [0.0, 0.0], -5.0, 150.0) == 0.0)
