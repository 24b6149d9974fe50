# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""CommandedMotion: the commanded motion's COM rates and multi-link ZMP, against Pinocchio."""
import math

from footstep_planner.bridge.drivers.mock.motion import CommandedMotion
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin

G = 9.80665
DT = 0.001


def _motion(model):
    q0 = hrp.standing_configuration()
    data = model.createData()
    z0 = pin.centerOfMass(model, data, q0)[2]
    mo = CommandedMotion(model, hrp.joint_limits(model)[2], G, z0)
    mo.reset(q0[:3], np.eye(3), q0[7:])
    return mo, q0, data, z0


def _swing(q0, t, amp=0.4, freq_hz=2.0):
    """Swing the left leg at the hip and knee, waist fixed: positions, rates, accelerations."""
    w = 2.0 * math.pi * freq_hz
    q, v, a = q0.copy(), np.zeros(18), np.zeros(18)
    for j, sign in ((2, 1.0), (3, -1.5)):   # l_hip_pitch, l_knee_pitch (joint order)
        q[7 + j] += sign * amp * math.sin(w * t)
        v[6 + j] = sign * amp * w * math.cos(w * t)
        a[6 + j] = -sign * amp * w * w * math.sin(w * t)
    return q, v, a


def test_standing_still_is_its_own_zmp(model):
    mo, q0, _, _ = _motion(model)
    for _ in range(5):
        assert not mo.update(q0[:3], np.eye(3), q0[7:], DT)
    np.testing.assert_allclose(mo.zmp, mo.com[:2], atol=1e-12)
    np.testing.assert_allclose(mo.rest, 0.0, atol=1e-12)
    np.testing.assert_allclose(mo.vel, 0.0, atol=1e-12)


def test_a_swinging_leg_zmp_matches_pinocchio_and_differs_from_the_lipm_form(model):
    mo, q0, data, z0 = _motion(model)
    mass = sum(i.mass for i in model.inertias)
    worst, rest_seen = 0.0, 0.0
    for k in range(1, 400):
        q, v, a = _swing(q0, k * DT)
        mo.update(q[:3], np.eye(3), q[7:], DT)
        if k < 10:
            continue
        # reference at the middle of the last two periods, where the differences are centred
        qm, vm, am = _swing(q0, (k - 1) * DT)
        pin.computeCentroidalMomentumTimeVariation(model, data, qm, vm, am)
        c = pin.centerOfMass(model, data, qm)
        f = data.dhg.linear
        ld = data.dhg.angular
        ref = np.array([c[0] - (c[2] * f[0] + ld[1]) / (mass * G),
                        c[1] - (c[2] * f[1] - ld[0]) / (mass * G)])
        worst = max(worst, float(np.max(np.abs(mo.zmp - ref))))
        rest_seen = max(rest_seen, float(np.max(np.abs(mo.rest))))
    assert worst < 2e-3            # finite differences at 1 ms against the analytic rate
    assert rest_seen > 0.02        # the LIPM form of the COM alone would be cm off


def test_a_jump_in_the_command_is_not_read_as_a_motion(model):
    mo, q0, _, _ = _motion(model)
    q = q0[7:].copy()
    for _ in range(3):
        mo.update(q0[:3], np.eye(3), q, DT)
    zmp_before = mo.zmp.copy()
    jumped = q.copy()
    jumped[2] += 0.1                      # 100 rad/s for one period: a new trajectory
    assert mo.update(q0[:3], np.eye(3), jumped, DT)
    np.testing.assert_allclose(mo.vel, 0.0, atol=1e-12)      # rates held
    assert np.linalg.norm(mo.zmp - zmp_before) < 0.05         # no spike to the horizon
    for _ in range(3):                    # the new command holds still: rates restart at 0
        assert not mo.update(q0[:3], np.eye(3), jumped, DT)
    np.testing.assert_allclose(mo.zmp, mo.com[:2], atol=1e-9)
    assert mo.discontinuities == 1
