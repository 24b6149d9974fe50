# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The stabiliser's reference: COM, DCM and ZMP from the commanded joints."""

from footstep_planner.bridge.drivers.stabilizer.reference import Reference
import hrp3l_description as hrp
import numpy as np
import pytest


def test_reference_at_rest_puts_the_zmp_and_dcm_under_the_com(model):
    ref = Reference(model, 0.0)
    q = hrp.standing_leg_angles()
    for _ in range(5):
        ref.update(q, 1e-3)
    for i in range(2):
        np.testing.assert_allclose(ref.zmp[i], ref.com_from_sole[i, :2], atol=1e-12)
        np.testing.assert_allclose(ref.dcm()[i], ref.com_from_sole[i, :2], atol=1e-12)
        np.testing.assert_allclose(ref.waist_tilt(i), 0.0, atol=1e-12)
    # standing: the COM sits over the sole frames' middle, the nominal height up
    assert abs(ref.com_from_sole[0, 0]) < 0.01 and ref.com_from_sole[0, 1] == \
        pytest.approx(-hrp.HIP_OFFSET_Y_M, abs=0.01)
    assert ref.com_from_sole[0, 2] == pytest.approx(hrp.NOMINAL_COM_HEIGHT_M, abs=0.01)


def test_reference_of_a_steady_sway_has_its_dcm_ahead_by_v_over_omega(model):
    ref = Reference(model, 0.0)
    q0 = hrp.standing_leg_angles()
    dt, rate = 1e-3, 0.2          # hip and ankle rolls turning at 0.2 rad/s, opposite
    for k in range(20):
        q = q0.copy()
        for leg in (0, 6):
            q[leg + 1] += rate * k * dt
            q[leg + 5] -= rate * k * dt
        ref.update(q, dt)
    v = ref.velocity[0]
    assert abs(v[1]) > 0.05
    np.testing.assert_allclose(ref.dcm()[0], ref.com_from_sole[0, :2] + v[:2] / ref.omega[0])
