# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Compiled FK / COM / centroidal momentum against Pinocchio."""
from footstep_planner.whole_body.kinematics import (com_and_momentum, frame_com, frame_state,
                                                    RobotKinematics, rotation_rate)
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest

MODEL = hrp.load_model()


def _tilted_model(seed=0):
    """
    Return the robot with every joint placement rotated.

    It exercises the general (non-flat) path.
    """
    model = hrp.load_model()
    rng = np.random.default_rng(seed)
    for j in range(2, model.njoints):
        rot = pin.Quaternion(rng.normal(size=4)).normalized().matrix()
        model.jointPlacements[j] = pin.SE3(rot, model.jointPlacements[j].translation)
    return model


def _random_state(model, rng):
    lo = np.r_[-np.ones(7), model.lowerPositionLimit[7:]]
    hi = np.r_[np.ones(7), model.upperPositionLimit[7:]]
    return pin.randomConfiguration(model, lo, hi), rng.normal(size=model.nv)


@pytest.mark.parametrize('model', [MODEL, _tilted_model()], ids=['hrp3l', 'tilted'])
def test_frame_state_equals_pinocchio_centroidal_momentum(model):
    kin = RobotKinematics(model)
    data = model.createData()
    scratch = kin.scratch()
    rng = np.random.default_rng(3)
    com, h, c2 = np.empty(3), np.empty(6), np.empty(3)
    for _ in range(300):
        q, v = _random_state(model, rng)
        rot = pin.Quaternion(q[3:7]).normalized().matrix()
        # Pinocchio's free-flyer velocity is in the waist frame; ours in world axes
        mass = frame_state(q[:3], rot, q[7:], rot @ v[:3], rot @ v[3:6], v[6:], kin.arrays,
                           scratch, com, h)
        hg = pin.computeCentroidalMomentum(model, data, q, v)
        assert mass == pytest.approx(53.0)
        np.testing.assert_allclose(com, data.com[0], atol=1e-12)
        np.testing.assert_allclose(h[:3], hg.linear, atol=1e-11)
        np.testing.assert_allclose(h[3:], hg.angular, atol=1e-11)
        frame_com(q[:3], rot, q[7:], kin.arrays, scratch, c2)
        np.testing.assert_allclose(c2, pin.centerOfMass(model, data, q), atol=1e-12)


def test_rotation_rate_is_the_world_log():
    rng = np.random.default_rng(4)
    out = np.empty(3)
    for scale in (1e-9, 1e-5, 1e-2, 0.5):
        r0 = pin.Quaternion(rng.normal(size=4)).normalized().matrix()
        w = rng.normal(size=3) * scale
        r1 = r0 @ pin.exp3(w)
        rotation_rate(r0, r1, 0.005, out)
        np.testing.assert_allclose(out, r0 @ w / 0.005, rtol=1e-7, atol=1e-12)


def test_trajectory_momentum_uses_forward_differences():
    kin = RobotKinematics(MODEL)
    data = MODEL.createData()
    rng = np.random.default_rng(5)
    n, dt = 20, 0.005
    q0 = hrp.standing_configuration()
    base_p = q0[:3] + np.cumsum(rng.normal(scale=1e-3, size=(n, 3)), axis=0)
    base_r = np.array([pin.exp3(np.array([0.0, 0.0, 0.01 * k])) for k in range(n)])
    q = q0[7:] + np.cumsum(rng.normal(scale=1e-2, size=(n, 12)), axis=0)
    com, h = com_and_momentum(kin, base_p, base_r, q, dt)
    assert com.shape == (n - 1, 3) and h.shape == (n - 1, 6)
    for k in range(n - 1):
        qk = np.r_[base_p[k], pin.Quaternion(base_r[k]).coeffs(), q[k]]
        v = np.r_[base_r[k].T @ (base_p[k + 1] - base_p[k]) / dt,
                  pin.log3(base_r[k].T @ base_r[k + 1]) / dt, (q[k + 1] - q[k]) / dt]
        hg = pin.computeCentroidalMomentum(MODEL, data, qk, v)
        np.testing.assert_allclose(h[k], np.r_[hg.linear, hg.angular], atol=1e-10)


def test_rigid_translation_momentum_is_mass_times_velocity():
    kin = RobotKinematics(MODEL)
    q0 = hrp.standing_configuration()
    n, dt = 5, 0.01
    base_p = q0[:3] + np.outer(np.arange(n) * dt, [0.3, -0.2, 0.0])
    com, h = com_and_momentum(kin, base_p, np.tile(np.eye(3), (n, 1, 1)),
                              np.tile(q0[7:], (n, 1)), dt)
    np.testing.assert_allclose(h[:, :3], np.tile(53.0 * np.array([0.3, -0.2, 0.0]), (n - 1, 1)))
    np.testing.assert_allclose(h[:, 3:], 0.0, atol=1e-12)


def test_bad_input_rejected():
    kin = RobotKinematics(MODEL)
    good = (np.zeros((3, 3)), np.tile(np.eye(3), (3, 1, 1)), np.zeros((3, 12)))
    with pytest.raises(ValueError, match='dt_s'):
        com_and_momentum(kin, *good, 0.0)
    with pytest.raises(ValueError, match='q contains non-finite'):
        com_and_momentum(kin, good[0], good[1], np.full((3, 12), np.nan), 0.005)
    with pytest.raises(ValueError, match='N >= 2'):
        com_and_momentum(kin, np.zeros((3, 3)), good[1], np.zeros((3, 11)), 0.005)
    with pytest.raises(ValueError, match='free flyer'):
        RobotKinematics(pin.buildModelFromUrdf(str(hrp.urdf_path())))
