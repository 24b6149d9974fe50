# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""MujocoDriver: standing, its sensors against MuJoCo's contacts, commands, pushes."""
import time

from footstep_planner.bridge.drivers import DriverError, make_driver
from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
from footstep_planner.bridge.drivers.mujoco.sensors import contact_wrenches, zmp_of_wrenches
import hrp3l_description as hrp
import mujoco
import numpy as np
import pytest

DT = 0.001
SIDES = ('left', 'right')


@pytest.fixture(scope='module')
def pin_model():
    return hrp.load_model()


def _sensor_wrenches_world(driver) -> dict:
    """Return the force sensors' ground wrenches in the world, moments about the origin."""
    out = {}
    for i, side in enumerate(SIDES):
        force, torque = driver.sensors.ground_wrench(driver.data, i)
        sid = driver.sensors._sites[i]
        rot = driver.data.site_xmat[sid].reshape(3, 3)
        origin = driver.data.site_xpos[sid]
        f = rot @ force
        out[side] = (f, rot @ torque + np.cross(origin, f))
    return out


def _sole_pose(driver, sole):
    b = mujoco.mj_name2id(driver.model, mujoco.mjtObj.mjOBJ_BODY, sole)
    return driver.data.xpos[b].copy(), driver.data.xmat[b].reshape(3, 3).copy()


@pytest.fixture(scope='module')
def standing(pin_model):
    """Ten seconds holding the standing posture, sampled every 10 ms."""
    t0 = time.perf_counter()
    d = MujocoDriver(model=pin_model)
    built_s = time.perf_counter() - t0
    d.enable()
    q = hrp.standing_leg_angles()
    log = {k: [] for k in ('zmp_sensors', 'zmp_contacts', 'base_z', 'sole_z', 'sole_tilt')}
    for k in range(10000):
        d.write_positions(q)
        d.step(DT)
        if k % 10:
            continue
        log['zmp_sensors'].append(zmp_of_wrenches(_sensor_wrenches_world(d)))
        log['zmp_contacts'].append(zmp_of_wrenches(contact_wrenches(d.model, d.data)))
        log['base_z'].append(d.data.qpos[2])
        poses = [_sole_pose(d, s) for s in hrp.SOLE_FRAMES]
        log['sole_z'].append([p[2] for p, _ in poses])
        log['sole_tilt'].append([np.arccos(min(1.0, r[2, 2])) for _, r in poses])
    return d, built_s, {k: np.array(v) for k, v in log.items()}


def test_the_driver_builds_fast_and_is_selectable_by_name(pin_model, standing):
    _, built_s, _ = standing
    assert built_s < 0.5  # the model is generated from the URDF each time
    d = make_driver('mujoco', model=pin_model)
    assert isinstance(d, MujocoDriver) and not d.enabled


def test_it_stands_ten_seconds_soles_flat(standing):
    d, _, log = standing
    assert not d.fallen and d.time_s == pytest.approx(10.0)
    assert np.ptp(log['base_z']) < 1e-3
    assert np.abs(log['sole_z']).max() < 1e-3        # sunk less than 1 mm into the floor
    assert log['sole_tilt'].max() < 5e-3             # rad
    st = d.status()
    assert st['left_contact'] and st['right_contact'] and not st['fallen']


def test_zmp_from_the_force_sensors_equals_the_zmp_of_the_contacts(standing):
    _, _, log = standing
    err = np.linalg.norm(log['zmp_sensors'] - log['zmp_contacts'], axis=1)
    assert err.max() < 1e-5             # m: the feet's inertia, while the robot settles
    assert err[-500:].max() < 1e-8      # m: at rest the two agree exactly


def test_sensor_sign_and_the_foot_mass_against_mujocos_contact_forces(standing):
    d, _, _ = standing
    contacts = contact_wrenches(d.model, d.data)
    sensors = _sensor_wrenches_world(d)
    g = -d.model.opt.gravity[2]
    for i, side in enumerate(SIDES):
        np.testing.assert_allclose(sensors[side][0], contacts[side][0], atol=1e-6)
        np.testing.assert_allclose(sensors[side][1], contacts[side][1], atol=1e-6)
        # MuJoCo's own sensor: the ankle pushing down on the foot, less the foot's weight
        raw = d.data.sensordata[d.sensors._force[i]]
        sid = d.sensors._sites[i]
        raw_w = d.data.site_xmat[sid].reshape(3, 3) @ raw
        foot = d.model.body_mass[d.sensors._feet[i]]
        assert raw_w[2] == pytest.approx(-(contacts[side][0][2] - foot * g), abs=1e-6)
    left, right = d.read_wrenches()
    assert left.frame_id == 'lfsensor' and right.frame_id == 'rfsensor'
    weight = hrp.TOTAL_MASS_KG * g
    assert left.force[2] + right.force[2] == pytest.approx(weight, rel=1e-6)


def test_the_imu_at_rest_reads_plus_g_upwards_and_the_waist_orientation(standing):
    d, _, _ = standing
    imu = d.read_imu()
    truth = d.ground_truth()
    assert imu.frame_id == hrp.IMU_FRAME
    np.testing.assert_allclose(np.abs(imu.orientation_xyzw), np.abs(truth.base_quat_xyzw),
                               atol=1e-12)
    np.testing.assert_allclose(imu.angular_velocity, 0.0, atol=1e-6)
    x, y, z, w = truth.base_quat_xyzw
    up_in_imu = np.array([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])
    np.testing.assert_allclose(imu.linear_acceleration, 9.80665 * up_in_imu, atol=1e-4)


def test_bad_commands_are_refused(pin_model):
    d = MujocoDriver(model=pin_model)
    d.enable()
    for bad in ([0.0] * 11, [np.nan] * 12, np.full(12, np.inf), [[0.0] * 12]):
        with pytest.raises(DriverError):
            d.write_positions(bad)
    for dt in (0.0, -0.001, np.nan):
        with pytest.raises(DriverError):
            d.step(dt)
    with pytest.raises(DriverError):
        d.apply_push([np.nan, 0.0], 0.1)
    with pytest.raises(DriverError):
        d.apply_push([10.0, 0.0], 0.1, 'square')
    with pytest.raises(DriverError, match='friction'):
        MujocoDriver(friction=0.5, model=pin_model)
    np.testing.assert_array_equal(d.target, d.setpoint)  # nothing refused reached the servos


def test_the_velocity_limit_is_enforced_on_the_servo_setpoint(pin_model):
    d = MujocoDriver(model=pin_model)
    d.enable()
    limit = d.velocity_limit_radps
    q = hrp.standing_leg_angles()
    q[[3, 9]] += 0.3            # knees bend, hips and ankles follow: a crouch in one step
    q[[2, 8, 4, 10]] -= 0.15
    start = d.setpoint.copy()   # enable() held the measured posture
    rates, speeds = [], []
    for _ in range(100):
        d.write_positions(q)
        before = d.setpoint.copy()
        d.step(DT)
        rates.append(np.abs(d.setpoint - before) / DT)
        speeds.append(np.abs(d.read_joints().velocities))
    assert (np.array(rates) <= limit * (1 + 1e-12)).all()
    assert (np.array(speeds) < limit).all()           # the joints follow below the limit
    ramp_steps = np.abs(q - start).max() / (limit[3] * DT)  # the knees' ramp is the longest
    assert d.status()['rate_limited_steps'] == int(ramp_steps)
    np.testing.assert_allclose(d.setpoint, q, atol=1e-12)   # the ramp reaches the target


def test_disabled_servos_hold_and_ignore_commands(pin_model):
    d = MujocoDriver(model=pin_model)
    held = d.setpoint.copy()
    start = d.read_joints().positions
    d.write_positions(hrp.standing_leg_angles() + 0.1)
    for _ in range(100):
        d.step(DT)
    np.testing.assert_array_equal(d.setpoint, held)
    np.testing.assert_allclose(d.read_joints().positions, start, atol=1e-4)


def test_a_push_acts_at_the_papers_height_on_the_waist(pin_model):
    d = MujocoDriver(model=pin_model)
    d.enable()
    force = np.array([100.0, -50.0, 0.0])
    d.apply_push(force, 0.05, 'constant')
    d.step(DT)
    base = d._base
    frc = d.data.xfrc_applied[base]
    np.testing.assert_allclose(frc[:3], force)
    # the moment about the waist's COM of the force applied 0.803 m above the floor
    com = d.data.xipos[base]
    arm = np.array([0.0, 0.0, 0.803 - com[2]])
    np.testing.assert_allclose(frc[3:], np.cross(arm, force), atol=0.05)
    for _ in range(60):
        d.step(DT)
    assert d.status()['active_pushes'] == 0
    np.testing.assert_array_equal(d.data.xfrc_applied[base], 0.0)


def test_the_papers_kick_with_the_posture_held_makes_it_fall(pin_model):
    d = MujocoDriver(model=pin_model)
    d.enable()
    d.apply_push([597.0, 0.0, 0.0], 0.1, 'half_sine')
    q = hrp.standing_leg_angles()
    for _ in range(1500):
        d.write_positions(q)
        d.step(DT)
    assert d.fallen and d.status()['fallen']


def test_ground_truth_is_the_simulators_state(standing):
    d, _, _ = standing
    truth = d.ground_truth()
    np.testing.assert_allclose(truth.base_position, d.data.qpos[:3])
    assert truth.base_position[2] == pytest.approx(hrp.standing_waist_height_m(), abs=5e-3)
    assert np.linalg.norm(truth.com_velocity) < 1e-3
    np.testing.assert_allclose(truth.zmp, truth.com[:2], atol=1e-5)   # at rest
