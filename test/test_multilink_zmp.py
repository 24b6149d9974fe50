# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Multi-link ZMP from momentum: against Pinocchio, a point-mass identity and RNEA."""
from footstep_planner.exceptions import InfeasibleTargetError
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.whole_body.multilink_zmp import MultiLinkZmp
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest

MODEL = hrp.load_model()
ZMP = MultiLinkZmp(MODEL)
Q0 = hrp.standing_configuration()


def _wiggle(t):
    """
    Return q (19,), v (18,), a (18,) of a smooth whole-body motion at time t.

    The waist sways and bobs, every joint oscillates; the waist is upright, so local =
    world axes.
    """
    w = np.linspace(3.0, 7.0, 12)
    amp = np.linspace(0.05, 0.15, 12)
    p = np.array([0.03 * np.sin(2 * t), 0.02 * np.sin(3 * t), -0.02 * np.sin(4 * t)])
    pd = np.array([0.06 * np.cos(2 * t), 0.06 * np.cos(3 * t), -0.08 * np.cos(4 * t)])
    pdd = np.array([-0.12 * np.sin(2 * t), -0.18 * np.sin(3 * t), 0.32 * np.sin(4 * t)])
    q = np.r_[Q0[:3] + p, 0, 0, 0, 1, Q0[7:] + amp * np.sin(w * t)]
    v = np.r_[pd, 0, 0, 0, amp * w * np.cos(w * t)]
    a = np.r_[pdd, 0, 0, 0, -amp * w * w * np.sin(w * t)]
    return q, v, a


def _sampled(dt, duration=0.6):
    ts = np.arange(0.0, duration, dt)
    qs = np.array([_wiggle(t)[0] for t in ts])
    return ts, qs[:, :3], np.tile(np.eye(3), (len(ts), 1, 1)), qs[:, 7:]


def test_compiled_equals_pinocchio_reference():
    ts, base_p, _, q = _sampled(0.005, duration=0.3)
    base_r = np.array([pin.exp3(np.array([0.05 * np.sin(3 * t), -0.04 * t, 0.2 * t]))
                       for t in ts])   # the waist also turns, so the SO(3) difference counts
    ours = ZMP.compute(base_p, base_r, q, 0.005)
    ref = ZMP.pinocchio_reference(base_p, base_r, q, 0.005)
    assert ours.shape == (len(ts) - 2, 2)
    np.testing.assert_allclose(ours, ref, atol=1e-9)


def test_point_mass_following_eq28_gives_the_reference_exactly():
    """
    A rigid robot (joints frozen) moved by eq. 28 has its ZMP equal to pref.

    Sample by sample: the difference quotients are aligned with the reference (no delay
    left).
    """
    lq = SingularLQ(0.005, hrp.NOMINAL_COM_HEIGHT_M, discretization='euler')
    n = 200
    pref = np.where(np.arange(n) < 60, 0.0, 0.1)
    pref = np.where(np.arange(n) < 130, pref, -0.05)
    v0 = lq.nondivergence_residual(0.0, 0.0, 0.0, pref) * lq.omega
    x, _ = lq.com_trajectory(0.0, v0, pref)
    base_p = np.tile(Q0[:3], (n, 1))
    base_p[:, 0] += x           # the COM is straight above the waist origin when standing
    zmp = ZMP.compute(base_p, np.tile(np.eye(3), (n, 1, 1)), np.tile(Q0[7:], (n, 1)), 0.005)
    np.testing.assert_allclose(zmp[:, 0], pref[:n - 2], atol=1e-9)
    np.testing.assert_allclose(zmp[:, 1], 0.0, atol=1e-12)


def _rnea_zmp(t):
    """Exact ZMP from Pinocchio's inverse dynamics: the floor must supply the base wrench."""
    data = MODEL.createData()
    q, v, a = _wiggle(t)
    tau = pin.rnea(MODEL, data, q, v, a)
    f = tau[:3]                                 # upright waist: local axes = world axes
    n_o = tau[3:6] + np.cross(q[:3], f)         # moment about the world origin
    return np.array([-n_o[1] / f[2], n_o[0] / f[2]])


def test_converges_to_inverse_dynamics_at_first_order():
    errors = []
    for dt in (0.004, 0.002, 0.001):
        ts, bp, br, q = _sampled(dt)
        zmp = ZMP.compute(bp, br, q, dt)
        # zmp[k] is the momentum rate around t_k + dt with the COM of t_k
        exact = np.array([_rnea_zmp(t + dt) for t in ts[:len(zmp)]])
        errors.append(np.abs(zmp - exact).max())
    assert errors[2] < 0.6 * errors[1] < 0.36 * errors[0]
    assert errors[2] < 2e-3


def test_floor_pull_is_reported():
    n, dt = 30, 0.005
    base_p = np.tile(Q0[:3], (n, 1))
    base_p[:, 2] -= 0.5 * 15.0 * (np.arange(n) * dt) ** 2   # falling faster than gravity
    with pytest.raises(InfeasibleTargetError, match='lift the robot'):
        ZMP.compute(base_p, np.tile(np.eye(3), (n, 1, 1)), np.tile(Q0[7:], (n, 1)), dt)


def test_bad_arguments():
    with pytest.raises(ValueError, match='gravity'):
        MultiLinkZmp(MODEL, gravity_mps2=0.0)
    with pytest.raises(ValueError, match='floor_z_m'):
        MultiLinkZmp(MODEL, floor_z_m=np.inf)
    with pytest.raises(ValueError, match='at least 3 frames'):
        ZMP.compute(np.zeros((2, 3)), np.tile(np.eye(3), (2, 1, 1)), np.zeros((2, 12)), 0.005)
