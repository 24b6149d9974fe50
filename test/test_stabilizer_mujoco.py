# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The stabiliser and the entry blend on the MuJoCo robot, judged from its ground truth.

Standing 10 s: the ZMP stays within 1 cm of the support centre (the sole frames' middle)
after the first 2 s and the servo sag's COM offset is gone. Pushes on the waist (half sine,
0.1 s, 0.803 m up) with the standing posture commanded: 400 N forward topples the bare
robot and not the stabilised one. A jump of the command: switched directly, both feet
leave the floor; blended, they stay down. Figures: doc/design/stabiliser.md.
"""
from footstep_planner.bridge.drivers import DriverError
from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
from footstep_planner.bridge.drivers.mujoco.sensors import contact_wrenches
from footstep_planner.bridge.drivers.stabilizer import StabilizerParams
import hrp3l_description as hrp
import numpy as np
import pytest
import stabilizer_runs as runs


@pytest.fixture(scope='module')
def pin_model():
    return hrp.load_model()


@pytest.fixture(scope='module')
def standing(pin_model):
    return {on: runs.stand(pin_model, on) for on in (False, True)}


def test_standing_the_zmp_stays_within_1_cm_of_the_support_centre(standing):
    run = standing[True]
    assert run['up'].all()
    late = run['t'] >= 2.0
    for key in ('zmp_est', 'zmp_true'):
        offset = np.linalg.norm(run[key][late] - run['centre'], axis=1)
        assert offset.max() < 0.01, (key, offset.max())


def test_the_sag_no_longer_puts_the_com_behind_the_support_centre(standing):
    bare = standing[False]['com'][-1, 0] - standing[False]['centre'][0]
    held = standing[True]['com'][-1, 0] - standing[True]['centre'][0]
    assert bare < -0.003            # the servos' sag puts it behind
    assert abs(held) < 0.001, held


def test_standing_the_knees_hold_their_commanded_angle(pin_model):
    bare = runs.make_driver(False, pin_model)
    held = runs.make_driver(True, pin_model)
    q = hrp.standing_leg_angles()
    for _ in range(1000):
        for d in (bare, held):
            d.write_positions(q)
            d.step(runs.DT_S)
    knee = hrp.JOINT_NAMES.index('l_knee_pitch')
    sag = [abs(d.read_joints().positions[knee] - q[knee]) for d in (bare, held)]
    assert sag[0] > 0.005 and sag[1] < 0.001, sag


def test_a_400_n_push_topples_the_bare_robot_and_not_the_stabilised_one(pin_model):
    assert not runs.push(pin_model, 400.0, stabilized=False)
    assert runs.push(pin_model, 400.0, stabilized=True)


def _airborne_ms(driver, jump_rad: float) -> int:
    """Command a crouch of ``jump_rad`` at the knees in one step; return ms with both feet up."""
    q = hrp.standing_leg_angles()
    crouch = q.copy()
    for leg in (0, 6):
        crouch[leg + 2] -= 0.5 * jump_rad
        crouch[leg + 3] += jump_rad
        crouch[leg + 4] -= 0.5 * jump_rad
    airborne = 0
    for k in range(800):
        driver.write_positions(q if k < 200 else crouch)
        driver.step(runs.DT_S)
        wrenches = contact_wrenches(driver.model, driver.data)
        airborne += sum(f[2] for f, _ in wrenches.values()) < 1.0
    return airborne


@pytest.mark.parametrize('stabilized', [False, True])
def test_a_jump_in_the_command_is_blended_and_the_feet_stay_down(pin_model, stabilized):
    direct = MujocoDriver(model=pin_model)
    direct.enable()
    assert _airborne_ms(direct, 0.05) >= 20
    st = StabilizerParams() if stabilized else None
    blended = MujocoDriver(model=pin_model, stabilizer=st, entry_blend_s=runs.BLEND_S)
    blended.enable()
    assert _airborne_ms(blended, 0.05) == 0
    # two jumps: from the sagged posture held at enable to the standing angles, the crouch
    assert blended.blend.blends == 2 and blended.rate_limited_steps == 0


def test_bad_stabiliser_settings_are_driver_errors(pin_model):
    with pytest.raises(DriverError, match='stabilizer.ankle_damping'):
        MujocoDriver(model=pin_model, stabilizer=StabilizerParams(ankle_damping_nms_per_rad=0.0))
    with pytest.raises(DriverError, match='duration_s'):
        MujocoDriver(model=pin_model, entry_blend_s=float('nan'))


def test_disabled_the_stabilised_robot_ignores_commands(pin_model):
    d = MujocoDriver(model=pin_model, stabilizer=StabilizerParams(), entry_blend_s=0.05)
    before = d.target.copy()
    d.write_positions(d.read_joints().positions + 0.1)
    for _ in range(50):
        d.step(runs.DT_S)
    np.testing.assert_allclose(d.target, before)


def _airborne_after_push_ms(pin_model, **gains) -> int:
    """Push the stabilised robot (597 N forward) with the posture held; ms both feet up."""
    d = runs.make_driver(True, pin_model, **gains)
    q = hrp.standing_leg_angles()
    airborne = 0
    for k in range(800):
        if k == int(round(runs.PUSH_AT_S / runs.DT_S)):
            d.apply_push([597.0, 0.0, 0.0], 0.1)
        d.write_positions(q)
        d.step(runs.DT_S)
        airborne += not contact_wrenches(d.model, d.data)
    return airborne


def test_a_rate_limited_waist_shift_keeps_the_pushed_robot_on_the_floor(pin_model):
    # the waist pulled back at the admittance's own rate over feet rolled onto their toes
    # throws the robot off the floor; at the default 0.3 m/s it stays down
    assert _airborne_after_push_ms(pin_model, waist_rate_limit_mps=10.0) >= 10
    assert _airborne_after_push_ms(pin_model) == 0
