# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""KinematicEstimator: COM and ZMP from encoders, force sensors and the IMU."""
from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
from footstep_planner.bridge.estimator import KinematicEstimator
from footstep_planner.types import ImuSample, JointStateSample, WrenchSample
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest

DT = 0.001


@pytest.fixture(scope='module')
def model():
    return hrp.load_model()


def _wrench(frame, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)):
    return WrenchSample(0.0, frame, np.array(force, dtype=float), np.array(torque, dtype=float))


def _imu(rotation=np.eye(3), gyro=(0.0, 0.0, 0.0)):
    quat = pin.Quaternion(rotation).coeffs().copy()   # x, y, z, w
    return ImuSample(0.0, hrp.IMU_FRAME, quat, np.array(gyro, dtype=float), np.zeros(3))


def _joints(q, dq, stamp=0.0):
    return JointStateSample(stamp, hrp.JOINT_NAMES, np.asarray(q), np.asarray(dq))


def test_standing_still_gives_the_models_com_and_the_sensors_zmp(model):
    est = KinematicEstimator(model=model)
    data = model.createData()
    com = pin.centerOfMass(model, data, hrp.standing_configuration())
    # each foot carries half the weight with its centre of pressure 2 cm ahead of the sensor
    fz = 0.5 * hrp.TOTAL_MASS_KG * 9.80665
    torque_y = -0.02 * fz       # (cop - o) x f about the sensor, y part
    wrenches = (_wrench('lfsensor', (0, 0, fz), (0, torque_y, 0)),
                _wrench('rfsensor', (0, 0, fz), (0, torque_y, 0)))
    c, z = est.update(_joints(hrp.standing_leg_angles(), np.zeros(12), 1.5), wrenches, _imu())
    assert c.stamp_s == z.stamp_s == 1.5
    np.testing.assert_allclose(c.position, com, atol=1e-12)
    np.testing.assert_allclose(c.velocity, 0.0, atol=1e-12)
    np.testing.assert_allclose(z.position, [0.02, 0.0, 0.0], atol=1e-12)


def _single_support_state(model, rng):
    """
    Return a single-support state with the left sole flat where standing puts it.

    The velocity keeps that sole still; the COM state is Pinocchio's for both.
    """
    data = model.createData()
    q = hrp.standing_configuration()
    pin.framesForwardKinematics(model, data, q)
    sole_id = model.getFrameId('l_sole')
    sole_world = pin.SE3(data.oMf[sole_id])
    q[7:] += rng.uniform(-0.15, 0.15, 12)
    pin.framesForwardKinematics(model, data, q)
    base = sole_world * data.oMf[sole_id].inverse() * pin.XYZQUATToSE3(q[:7])
    q[:7] = pin.SE3ToXYZQUAT(base)
    v = np.zeros(model.nv)
    v[6:] = rng.uniform(-1.0, 1.0, 12)
    jac = pin.computeFrameJacobian(model, data, q, sole_id, pin.LOCAL)
    v[:6] = -np.linalg.solve(jac[:, :6], jac[:, 6:] @ v[6:])   # the sole does not move
    com = pin.centerOfMass(model, data, q, v)
    return q, v, com.copy(), data.vcom[0].copy(), base


def test_single_support_with_moving_legs_matches_the_kinematics(model):
    rng = np.random.default_rng(3)
    for _ in range(10):
        est = KinematicEstimator(model=model)
        q, v, com, vcom, base = _single_support_state(model, rng)
        wrenches = (_wrench('lfsensor', (0, 0, 520.0)), _wrench('rfsensor'))
        # first reading: the right foot lifts off; the left one stays where it stood
        c, _ = est.update(_joints(q[7:], v[6:]), wrenches, _imu(base.rotation, v[3:6]))
        assert est.in_contact == [True, False]
        np.testing.assert_allclose(c.position, com, atol=1e-10)
        np.testing.assert_allclose(c.velocity, vcom, atol=1e-10)
        np.testing.assert_allclose(est.base_position, base.translation, atol=1e-10)


def test_a_landing_sole_is_placed_flat_where_the_estimate_puts_it(model):
    est = KinematicEstimator(model=model)
    q, v, _, _, base = _single_support_state(model, np.random.default_rng(4))
    imu = _imu(base.rotation)
    lifted = (_wrench('lfsensor', (0, 0, 520.0)), _wrench('rfsensor'))
    est.update(_joints(q[7:], np.zeros(12)), lifted, imu)
    landed = (_wrench('lfsensor', (0, 0, 300.0)), _wrench('rfsensor', (0, 0, 220.0)))
    est.update(_joints(q[7:], np.zeros(12)), landed, imu)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    right = data.oMf[model.getFrameId('r_sole')]
    assert est.in_contact == [True, True]
    np.testing.assert_allclose(est.sole_position[1][:2], right.translation[:2], atol=1e-10)
    assert est.sole_position[1][2] == 0.0
    assert est.sole_yaw[1] == pytest.approx(np.arctan2(right.rotation[1, 0],
                                                       right.rotation[0, 0]), abs=1e-10)


def test_off_the_floor_the_zmp_falls_back_on_the_com(model):
    est = KinematicEstimator(model=model)
    nothing = (_wrench('lfsensor'), _wrench('rfsensor'))
    c, z = est.update(_joints(hrp.standing_leg_angles(), np.zeros(12)), nothing, _imu())
    assert est.in_contact == [False, False]
    np.testing.assert_allclose(z.position[:2], c.position[:2])


@pytest.mark.parametrize('bad', [0.0, -1.0, float('nan')])
def test_a_contact_threshold_must_be_positive(model, bad):
    with pytest.raises(ValueError):
        KinematicEstimator(contact_threshold_n=bad, model=model)


# --- against the simulator's truth --------------------------------------------------------
def _run_mujoco(model, seconds, sway_rad=0.0, freq_hz=1.0):
    d = MujocoDriver(model=model)
    d.enable()
    q0 = hrp.standing_leg_angles()
    errors = {'com': [], 'vel': [], 'zmp': [], 'com_true': []}
    for k in range(int(round(seconds / DT))):
        q = q0.copy()
        a = sway_rad * np.sin(2 * np.pi * freq_hz * k * DT)
        q[[1, 7]] += a      # hip rolls and ankle rolls opposite: the waist slides sideways
        q[[5, 11]] -= a
        d.write_positions(q)
        d.step(DT)
        if k % 10 == 0:
            truth = d.ground_truth()
            com, zmp = d.read_estimate()
            errors['com'].append(com.position - truth.com)
            errors['vel'].append(com.velocity - truth.com_velocity)
            errors['zmp'].append(zmp.position[:2] - truth.zmp)
            errors['com_true'].append(truth.com)
    return {k: np.array(v) for k, v in errors.items()}


def test_the_com_estimate_follows_the_true_com_standing(model):
    e = _run_mujoco(model, 3.0)
    assert np.linalg.norm(e['com'], axis=1).max() < 1e-3       # m (the soles sink ~0.4 mm)
    assert np.linalg.norm(e['vel'], axis=1).max() < 2e-3       # m/s
    assert np.linalg.norm(e['zmp'], axis=1).max() < 2e-4       # m


def test_the_com_estimate_follows_the_true_com_swaying(model):
    e = _run_mujoco(model, 3.0, sway_rad=0.05, freq_hz=1.0)
    assert np.ptp(e['com_true'][:, 1]) > 0.03                  # a real sway, +-2 cm
    assert np.linalg.norm(e['com'], axis=1).max() < 2e-3       # m
    assert np.linalg.norm(e['vel'], axis=1).max() < 1e-2       # m/s
    assert np.linalg.norm(e['zmp'], axis=1).max() < 3e-3       # m


def test_in_flight_the_com_follows_the_ballistic_parabola(model):
    est = KinematicEstimator(model=model)
    joints = hrp.standing_leg_angles()
    half = 0.5 * hrp.TOTAL_MASS_KG * 9.80665
    standing = (_wrench('lfsensor', (0, 0, half)), _wrench('rfsensor', (0, 0, half)))
    c0, _ = est.update(_joints(joints, np.zeros(12), 0.0), standing, _imu())
    est.com_velocity = np.array([0.5, -0.1, 0.2])   # as if thrown (m/s)
    nothing = (_wrench('lfsensor'), _wrench('rfsensor'))
    for k in range(1, 51):
        c, _ = est.update(_joints(joints, np.zeros(12), k * DT), nothing, _imu())
    assert est.flight and est.flight_updates == 50 and est.anchored == [False, False]
    t = 50 * DT
    np.testing.assert_allclose(c.velocity, [0.5, -0.1, 0.2 - 9.80665 * t], atol=1e-12)
    np.testing.assert_allclose(c.position[:2], c0.position[:2] + t * np.array([0.5, -0.1]),
                               atol=1e-12)


def test_a_foot_at_its_friction_edge_is_re_placed_not_trusted(model):
    est = KinematicEstimator(model=model, slip_ratio=0.7)
    q, v, _, _, base = _single_support_state(model, np.random.default_rng(5))
    imu = _imu(base.rotation)
    # the left foot holds the waist; the right one touches down pushed sideways (ratio 0.8)
    lifted = (_wrench('lfsensor', (0, 0, 520.0)), _wrench('rfsensor'))
    est.update(_joints(q[7:], np.zeros(12)), lifted, imu)
    sliding = (_wrench('lfsensor', (0, 0, 400.0)), _wrench('rfsensor', (80.0, 0, 100.0)))
    for _ in range(3):
        est.update(_joints(q[7:], np.zeros(12)), sliding, imu)
    assert est.anchored == [True, False] and est.slip_updates == 3
    # moved under the kinematics (as if it slid), it follows them
    data = model.createData()
    q2 = q.copy()
    q2[7 + 6] += 0.05                               # right hip yaw: the right sole turns
    pin.framesForwardKinematics(model, data, q2)
    right = data.oMf[model.getFrameId('r_sole')]
    est.update(_joints(q2[7:], np.zeros(12)), sliding, imu)
    np.testing.assert_allclose(est.sole_position[1][:2], right.translation[:2], atol=1e-9)
    np.testing.assert_allclose(est.base_position, base.translation, atol=1e-9)


def test_through_an_impact_the_velocity_is_carried_by_the_forces_not_the_joints(model):
    est = KinematicEstimator(model=model, impact_hold_s=0.01)
    q, _, _, _, base = _single_support_state(model, np.random.default_rng(6))
    imu = _imu(base.rotation)
    lifted = (_wrench('lfsensor', (0, 0, 520.0)), _wrench('rfsensor'))
    est.update(_joints(q[7:], np.zeros(12), 0.0), lifted, imu)
    v0 = est.com_velocity.copy()
    # the right foot lands: the joints jolt (1 rad/s at every joint) for the impact's period
    jolt = np.ones(12)
    landed = (_wrench('lfsensor', (0, 0, 300.0)), _wrench('rfsensor', (0, 0, 220.0)))
    for k in range(1, 6):
        c, _ = est.update(_joints(q[7:], jolt, k * DT), landed, imu)
    assert est.impact_updates == 5
    # Newton: about the weight sensed, over 5 ms: the velocity barely changes (the jolt ignored)
    assert np.linalg.norm(c.velocity[:2] - v0[:2]) < 0.02
    plain = KinematicEstimator(model=model)
    plain.update(_joints(q[7:], np.zeros(12), 0.0), lifted, imu)
    for k in range(1, 6):
        jolted, _ = plain.update(_joints(q[7:], jolt, k * DT), landed, imu)
    assert np.linalg.norm(jolted.velocity[:2] - v0[:2]) > 0.1   # what the hold avoids
    # after the hold the kinematics take over again
    for k in range(6, 20):
        c, _ = est.update(_joints(q[7:], jolt, k * DT), landed, imu)
    np.testing.assert_allclose(c.velocity, jolted.velocity, atol=1e-9)


def test_a_joint_jolt_moves_the_limited_velocity_by_the_limit_only(model):
    limit_mps2 = 20.0
    est = KinematicEstimator(model=model, velocity_innovation_mps2=limit_mps2)
    plain = KinematicEstimator(model=model)
    q, _, _, _, base = _single_support_state(model, np.random.default_rng(6))
    imu = _imu(base.rotation)
    weight = (_wrench('lfsensor', (0, 0, 300.0)), _wrench('rfsensor', (0, 0, 220.0)))
    for e in (est, plain):
        e.update(_joints(q[7:], np.zeros(12), 0.0), weight, imu)
    v0 = est.com_velocity.copy()
    np.testing.assert_allclose(v0, plain.com_velocity, atol=1e-12)
    # the joints jolt (1 rad/s at every joint) for 5 ms: the kinematic velocity jumps
    jolt = np.ones(12)
    for k in range(1, 6):
        limited, _ = est.update(_joints(q[7:], jolt, k * DT), weight, imu)
        jolted, _ = plain.update(_joints(q[7:], jolt, k * DT), weight, imu)
    assert np.linalg.norm(jolted.velocity - v0) > 0.1
    # Newton on the sensed forces (about the weight: the sensor frames tilt by the random
    # joints, a few m/s^2 sideways at most) plus at most the limit over the 5 ms
    assert np.linalg.norm(limited.velocity - v0) <= limit_mps2 * 5 * DT + 0.03
    assert est.limited_updates == 5 and plain.limited_updates == 0
    # a steady kinematic velocity is reached at about the limit's rate, then followed exactly
    for k in range(6, 400):
        limited, _ = est.update(_joints(q[7:], jolt, k * DT), weight, imu)
        jolted, _ = plain.update(_joints(q[7:], jolt, k * DT), weight, imu)
    np.testing.assert_allclose(limited.velocity, jolted.velocity, atol=1e-6)


def test_the_velocity_innovation_limit_must_be_positive(model):
    with pytest.raises(ValueError, match='velocity_innovation_mps2'):
        KinematicEstimator(model=model, velocity_innovation_mps2=0.0)
