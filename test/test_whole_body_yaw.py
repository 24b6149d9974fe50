# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The whole body turns with a walking plan: the IK soles' yaw against Pinocchio's FK."""
import copy
import dataclasses
import math

from footstep_planner.config import load_param_file
from footstep_planner.exceptions import InputError
from footstep_planner.types import Footstep
from footstep_planner.walking.footsteps import SolePose, VelocityCommand
from footstep_planner.walking.horizon import Walker
from footstep_planner.walking.pattern import WalkingState
from footstep_planner.whole_body.generator import standing_plan, WholeBodyGenerator
from footstep_planner.whole_body.yaw_rotations import plan_rotations, rz
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest

MODEL = hrp.load_model()
H = hrp.HIP_OFFSET_Y_M


@pytest.fixture(scope='module')
def gen():
    g = WholeBodyGenerator(load_param_file())
    g.warm_up()
    return g


@pytest.fixture(scope='module')
def turning_plan():
    """Return the walking pattern 2.4 s into a 0.2 m/s, 0.3 rad/s walk, as a RecoveryPlan."""
    walker = Walker(load_param_file())
    walker.start(WalkingState(0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), SolePose(0.0, H, 0.0),
                              SolePose(0.0, -H, 0.0)), VelocityCommand(0.2, 0.0, 0.3))
    for i in range(2401):
        walker.tick(i * 1e-3)
    return walker.pattern.recovery_plan()


def _sole_poses_in_waist(q_legs):
    """Return the l_sole and r_sole placements (pinocchio.SE3) in the waist frame."""
    data = MODEL.createData()
    q = hrp.standing_configuration()
    q[:7] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    q[7:] = q_legs
    pin.framesForwardKinematics(MODEL, data, q)
    return [pin.SE3(data.oMf[MODEL.getFrameId(f)]) for f in hrp.SOLE_FRAMES]


def test_footstep_yaw_is_a_compatible_last_field():
    old = Footstep('left', 0.1, 0.09, 1.0)
    assert old.yaw_rad == 0.0
    assert Footstep('right', 0.1, -0.09, 1.0, 0.3).yaw_rad == 0.3
    assert [f.name for f in dataclasses.fields(Footstep)][-1] == 'yaw_rad'


def test_the_walking_plan_carries_the_yaws_and_turns(turning_plan):
    plan = turning_plan
    n = plan.n_samples
    for yaw in (plan.left_yaw_rad, plan.right_yaw_rad, plan.body_yaw_rad):
        assert yaw is not None and yaw.shape == (n,)
    # regenerated at the landing at 2.2 s: two and three steps of 0.24 rad turned, and
    # the preview turns on
    assert sorted((plan.left_yaw_rad[0], plan.right_yaw_rad[0])) == pytest.approx([0.24, 0.48])
    assert plan.left_yaw_rad[-1] > 1.0 and plan.right_yaw_rad[-1] > 1.0
    np.testing.assert_allclose(plan.body_yaw_rad, 0.5 * (plan.left_yaw_rad
                                                         + plan.right_yaw_rad))
    # each footstep's yaw is its sole's at the landing
    landed = 0
    for step in plan.footsteps:
        k = int(round((step.t_land_s - plan.t0_s) / plan.dt_s))
        if 0 <= k < n:
            yaw = plan.left_yaw_rad if step.side == 'left' else plan.right_yaw_rad
            assert yaw[k] == pytest.approx(step.yaw_rad, abs=1e-9)
            landed += 1
    assert landed >= 2


def test_ik_soles_turn_with_the_plan_in_pinocchio_fk(gen, turning_plan):
    plan = turning_plan
    jp = gen.full(plan)
    assert jp.feasible, jp.reason
    worst_yaw = worst_flat = worst_pos = 0.0
    for k in range(0, jp.n_frames, 7):
        left, right = _sole_poses_in_waist(jp.positions[k])
        body = plan.body_yaw_rad[k]
        for pose, yaw in ((left, plan.left_yaw_rad[k]), (right, plan.right_yaw_rad[k])):
            got = math.atan2(pose.rotation[1, 0], pose.rotation[0, 0])
            worst_yaw = max(worst_yaw, abs(got - (yaw - body)))
            worst_flat = max(worst_flat, float(np.linalg.norm(pose.rotation[:, 2]
                                                              - [0.0, 0.0, 1.0])))
        # the soles' separation, seen from the waist, is the plan's turned by -body yaw
        sep = rz([body])[0].T @ (plan.left_sole[k] - plan.right_sole[k])
        worst_pos = max(worst_pos, float(np.linalg.norm(
            (left.translation - right.translation) - sep)))
    assert worst_yaw < 1e-6          # rad
    assert worst_flat < 1e-6         # the soles stay flat
    assert worst_pos < 1e-6          # m


def test_the_first_window_turns_too_and_a_plan_without_yaws_does_not(gen, turning_plan):
    plan = turning_plan
    window = gen.first_window(plan)   # the trigger tick's path, from kept buffers
    full = gen.full(plan)
    for k in range(0, window.n_frames, 5):
        left, right = _sole_poses_in_waist(window.positions[k])
        body = plan.body_yaw_rad[k]
        for pose, yaw in ((left, plan.left_yaw_rad[k]), (right, plan.right_yaw_rad[k])):
            got = math.atan2(pose.rotation[1, 0], pose.rotation[0, 0])
            assert abs(got - (yaw - body)) < 1e-6
    assert abs(window.positions[0] - full.positions[0]).max() < 1e-6   # the same start
    flat = copy.copy(plan)
    flat.left_yaw_rad = flat.right_yaw_rad = flat.body_yaw_rad = None
    again = gen.first_window(flat)    # the same buffers: back to the identities
    left, right = _sole_poses_in_waist(again.positions[0])
    assert abs(math.atan2(left.rotation[1, 0], left.rotation[0, 0])) < 1e-6
    assert abs(math.atan2(right.rotation[1, 0], right.rotation[0, 0])) < 1e-6


def test_without_yaws_the_rotations_are_the_identity_as_before(gen):
    plan = standing_plan(n_samples=50)
    eye = gen.eye(52)
    waist, left, right = plan_rotations(plan, 52, 52, eye)
    assert waist is eye and left is eye and right is eye


def test_yaws_are_held_past_the_posed_frames_and_checked():
    plan = standing_plan(n_samples=10)
    plan.left_yaw_rad = np.linspace(0.0, 0.9, 10)
    plan.right_yaw_rad = plan.body_yaw_rad = np.zeros(10)
    _, left, _ = plan_rotations(plan, 12, 6, np.zeros((12, 3, 3)))
    yaws = np.arctan2(left[:, 1, 0], left[:, 0, 0])
    np.testing.assert_allclose(yaws[:6], plan.left_yaw_rad[:6], atol=1e-15)
    np.testing.assert_allclose(yaws[6:], plan.left_yaw_rad[5], atol=1e-15)
    plan.left_yaw_rad = np.full(9, 0.1)
    with pytest.raises(InputError, match='yaw'):
        plan_rotations(plan, 12, 6, np.zeros((12, 3, 3)))
