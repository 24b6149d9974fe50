# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""MockDriver: the simulated HRP3L-JSK (servo lag, LIPM balance, contacts, sensors)."""
import math

from footstep_planner.bridge.drivers import DriverError, make_driver
from footstep_planner.bridge.drivers.mock.driver import MockDriver
from footstep_planner.bridge.drivers.mock.sensors import zmp_from_wrenches
from footstep_planner.lipm.simulator import clip_to_polygon
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest

DT = 0.001


def run(driver, seconds, targets=None):
    for k in range(int(round(seconds / DT))):
        if targets is not None:
            driver.write_positions(targets(k * DT))
        driver.step(DT)


def test_standing_still_stays_put(model):
    d = MockDriver(model=model)
    d.enable()
    com0 = d.read_estimate()[0].position.copy()
    run(d, 2.0)
    com, zmp = d.read_estimate()
    np.testing.assert_allclose(com.position, com0, atol=1e-9)
    np.testing.assert_allclose(com.velocity, 0.0, atol=1e-9)
    np.testing.assert_allclose(zmp.position[:2], com0[:2], atol=1e-9)
    np.testing.assert_allclose(d.read_joints().positions, hrp.standing_leg_angles(), atol=1e-12)
    assert not d.fallen


def test_a_push_without_steps_drives_the_zmp_to_the_support_edge_and_the_robot_falls(model):
    # a stabiliser box wider than the feet: only the support clip can stop the ZMP
    d = MockDriver(model=model, stabilizer_max_offset_m=(1.0, 1.0))
    d.enable()
    poly = d.support_polygon()
    d.apply_push([597.0, 0.0, 0.0], 0.1, 'half_sine')  # the paper's kick
    zmp_x, saturated = [], []
    for _ in range(1500):
        d.step(DT)
        if not d.fallen:
            zmp_x.append(d.zmp[0])
            saturated.append(d.zmp_saturated)
    assert any(saturated)
    toe_x = poly[:, 0].max()
    assert max(zmp_x) == pytest.approx(toe_x, abs=1e-12)  # pinned on the front edge
    assert d.fallen
    com = d.read_estimate()[0].position[:2]
    assert np.linalg.norm(clip_to_polygon(com, poly) - com) > 0.29


def test_a_small_push_is_absorbed_by_the_stabiliser(model):
    d = MockDriver(model=model)
    d.enable()
    d.apply_push([60.0, -40.0, 0.0], 0.1, 'constant')
    run(d, 4.0)
    com = d.read_estimate()[0]
    assert not d.fallen
    np.testing.assert_allclose(com.position[:2], [0.0, 0.0], atol=2e-3)
    np.testing.assert_allclose(com.velocity[:2], [0.0, 0.0], atol=5e-3)


def test_joints_follow_a_commanded_posture_with_a_first_order_lag(model):
    tau = 0.02
    d = MockDriver(model=model, servo_time_constant_s=tau)
    d.enable()
    q0 = d.read_joints().positions.copy()
    target = q0.copy()
    target[[3, 9]] += 0.1  # both knees bend a little (the COM lowers, x/y stay)
    t = 0.0
    for _ in range(60):
        d.write_positions(target)
        d.step(DT)
        t += DT
        expected = target + (q0 - target) * math.exp(-t / tau)  # exact first-order response
        np.testing.assert_allclose(d.read_joints().positions, expected, atol=1e-12)
    js = d.read_joints()
    np.testing.assert_allclose(js.velocities[3], 0.1 / tau * math.exp(-t / tau), rtol=0.03)


def test_disabled_servos_ignore_commands(model):
    d = MockDriver(model=model)
    q0 = d.read_joints().positions.copy()
    d.write_positions(q0 + 0.2)
    run(d, 0.1)
    np.testing.assert_array_equal(d.read_joints().positions, q0)
    with pytest.raises(DriverError, match='non-finite'):
        d.write_positions(np.full(12, np.nan))
    with pytest.raises(DriverError, match='shape'):
        d.write_positions(np.zeros(11))


def test_static_wrenches_carry_the_weight_at_the_simulated_zmp(model):
    d = MockDriver(model=model)
    d.enable()
    d.apply_push([0.0, 40.0, 0.0], 0.2, 'constant')  # lean on the left foot a little
    run(d, 0.15)
    left, right = d.read_wrenches()
    poses = [d.kin.sensor_pose(s) for s in ('left', 'right')]
    weight = 53.0 * 9.80665
    total_world = sum(p.rotation @ w.force for p, w in zip(poses, (left, right)))
    assert total_world[2] == pytest.approx(weight, rel=1e-12)
    assert left.force[2] > right.force[2]  # the ZMP moved left
    zmp = zmp_from_wrenches([(w.force, w.torque, p) for w, p in zip((left, right), poses)])
    np.testing.assert_allclose(zmp, d.zmp, atol=1e-12)
    assert (left.frame_id, right.frame_id) == hrp.FORCE_SENSOR_FRAMES
    # the horizontal ground reaction bends the pendulum: m c'' = F_ground + F_push
    acc = d.read_imu().linear_acceleration
    assert acc[2] == pytest.approx(9.80665, abs=1e-9)


def solve_leg_ik(model, data, q, frame, target, iters=30):
    """Damped Newton on one leg's 6 joints (independent of the package's own IK)."""
    fid = model.getFrameId(frame)
    side = 0 if frame.startswith('l') else 6
    for _ in range(iters):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        err = pin.log6(data.oMf[fid].inverse() * target).vector
        if np.linalg.norm(err) < 1e-12:
            break
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)[:, 6 + side:12 + side]
        q[7 + side:13 + side] += np.linalg.solve(jac.T @ jac + 1e-12 * np.eye(6), jac.T @ err)
    return q


def step_motion(model):
    """
    Return the joint angles over time (s) of a slow right step.

    Shift the waist over the left sole, lift the right sole 4 cm, move it 0.1 m forward,
    put it down.
    """
    data = model.createData()
    q_stand = hrp.standing_configuration()
    pin.framesForwardKinematics(model, data, q_stand)
    sole = {f: pin.SE3(data.oMf[model.getFrameId(f)]) for f in hrp.SOLE_FRAMES}

    def at(t):
        q = q_stand.copy()
        shift = 0.09 * min(t / 1.5, 1.0)                 # waist over the left sole
        q[1] = shift
        r = pin.SE3(sole['r_sole'])
        u = min(max((t - 2.0) / 1.0, 0.0), 1.0)          # swing 2..3 s
        forward = min(u / 0.8, 1.0)                      # forward first, then straight down
        r.translation = r.translation + np.array([0.1 * forward, 0.0,
                                                  0.04 * math.sin(math.pi * u)])
        q = solve_leg_ik(model, data, q, 'l_sole', sole['l_sole'])
        q = solve_leg_ik(model, data, q, 'r_sole', r)
        return q[7:].copy()

    times = np.arange(0.0, 3.6, 0.01)
    table = np.array([at(t) for t in times])
    return lambda t: np.array([np.interp(t, times, table[:, j]) for j in range(12)])


def test_a_steady_commanded_step_changes_the_support_polygon(model):
    d = MockDriver(model=model, servo_time_constant_s=0.005)
    d.enable()
    motion = step_motion(model)
    poly0 = d.support_polygon()
    run(d, 2.3, motion)
    assert d.kin.in_contact['left'] and not d.kin.in_contact['right']
    swing_poly = d.support_polygon()
    assert swing_poly[:, 1].min() > 0.0  # left sole only
    for k in range(int(1.3 / DT)):
        d.write_positions(motion(2.3 + k * DT))
        d.step(DT)
    assert d.kin.in_contact['right'] and d.kin.in_contact['left']
    landed = d.support_polygon()
    assert landed[:, 0].max() == pytest.approx(poly0[:, 0].max() + 0.1, abs=1e-6)
    assert not d.fallen
    com = d.read_estimate()[0].position
    assert np.linalg.norm(clip_to_polygon(com[:2], landed) - com[:2]) < 1e-9  # COM over it


def test_make_driver_selects_the_mock_and_refuses_unknown_names():
    assert isinstance(make_driver('mock'), MockDriver)
    with pytest.raises(DriverError, match="unknown driver 'nao'"):
        make_driver('nao')


@pytest.mark.parametrize('bad', [{'force_n': [np.nan, 0, 0], 'duration_s': 0.1},
                                 {'force_n': [1, 2, 3, 4], 'duration_s': 0.1},
                                 {'force_n': [10, 0, 0], 'duration_s': 0.0},
                                 {'force_n': [10, 0, 0], 'duration_s': 0.1, 'profile': 'square'}])
def test_bad_pushes_are_refused(model, bad):
    with pytest.raises(DriverError):
        MockDriver(model=model).apply_push(**bad)
