# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""cmd_vel (Twist) and footstep_goal (Path) -> the walking commands, and their refusals."""
import math

from footstep_planner.types import Footstep
from footstep_planner.walking.footsteps import goal_poses, SolePose, step_limits, VelocityCommand
from footstep_planner.walking.params import resolve_walking_params
from geometry_msgs.msg import PoseStamped, Twist
from msg_adapters import AdapterError, footsteps_to_path, path_to_footsteps
from msg_adapters.walking_commands import (is_stop, path_to_sole_goals, quaternion_to_yaw,
                                           twist_to_velocity_command)
from nav_msgs.msg import Path
import pytest


def twist(vx=0.0, vy=0.0, wz=0.0, **extra):
    msg = Twist()
    msg.linear.x, msg.linear.y, msg.angular.z = vx, vy, wz
    for name, value in extra.items():
        part, axis = name.split('_')
        setattr(getattr(msg, part), axis, value)
    return msg


def goal_path(poses, frame='odom'):
    msg = Path()
    msg.header.frame_id = frame
    for sole, x, y, yaw in poses:
        ps = PoseStamped()
        ps.header.frame_id = sole
        ps.pose.position.x, ps.pose.position.y = x, y
        ps.pose.orientation.z, ps.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        msg.poses.append(ps)
    return msg


def test_a_twist_is_the_velocity_command_in_its_field_order():
    cmd = twist_to_velocity_command(twist(0.3, -0.05, 0.3))
    assert cmd == (0.3, -0.05, 0.3)
    assert VelocityCommand(*cmd).yaw_rate_radps == 0.3
    assert is_stop(twist_to_velocity_command(twist())) and not is_stop(cmd)


@pytest.mark.parametrize('extra', [{'linear_z': 0.1}, {'angular_x': 0.2}, {'angular_y': -0.1},
                                   {'linear_x': math.nan}, {'angular_z': math.inf}])
def test_a_twist_a_biped_cannot_walk_is_refused(extra):
    with pytest.raises(AdapterError, match='cmd_vel'):
        twist_to_velocity_command(twist(**extra))


@pytest.mark.parametrize('yaw', [0.0, 0.3, -1.2, 3.0, -3.1])
def test_quaternion_yaw_round_trips(yaw):
    assert quaternion_to_yaw(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)) == \
        pytest.approx(yaw, abs=1e-12)
    # the other sign of the same rotation
    assert quaternion_to_yaw(0.0, 0.0, -math.sin(yaw / 2), -math.cos(yaw / 2)) == \
        pytest.approx(yaw, abs=1e-12)


def test_a_goal_path_is_the_sole_goals_the_walker_takes():
    goals = path_to_sole_goals(goal_path([('l_sole', 0.2, 0.09, 0.1),
                                          ('r_sole', 0.4, -0.09, 0.2)]), 'odom')
    assert [g[0] for g in goals] == ['left', 'right']
    assert goals[0][1] == pytest.approx((0.2, 0.09, 0.1), abs=1e-12)
    assert goals[1][1] == pytest.approx((0.4, -0.09, 0.2), abs=1e-12)
    lim = step_limits(resolve_walking_params())
    feet = {'left': SolePose(0.0, 0.09, 0.0), 'right': SolePose(0.0, -0.09, 0.0)}
    landings = goal_poses(feet, goals, lim)
    assert landings[0] == ('left', pytest.approx(SolePose(0.2, 0.09, 0.1), abs=1e-9))
    assert path_to_sole_goals(goal_path([])) == []


@pytest.mark.parametrize('poses, frame, match', [
    ([('base_link', 0.2, 0.09, 0.0)], 'odom', 'not a sole'),
    ([('l_sole', math.nan, 0.09, 0.0)], 'odom', 'non-finite'),
    ([('l_sole', 0.2, 0.09, 0.0)], 'map', "not the planner's"),
])
def test_a_goal_path_that_is_not_soles_on_our_floor_is_refused(poses, frame, match):
    with pytest.raises(AdapterError, match=match):
        path_to_sole_goals(goal_path(poses, frame), 'odom')


def test_a_lifted_or_tilted_goal_is_refused():
    lifted = goal_path([('l_sole', 0.2, 0.09, 0.0)])
    lifted.poses[0].pose.position.z = 0.05
    with pytest.raises(AdapterError, match='z = 0.05'):
        path_to_sole_goals(lifted)
    tilted = goal_path([('r_sole', 0.2, -0.09, 0.0)])
    q = tilted.poses[0].pose.orientation
    q.x, q.w = math.sin(0.1), math.cos(0.1)
    with pytest.raises(AdapterError, match='tilted'):
        path_to_sole_goals(tilted)
    unnormed = goal_path([('r_sole', 0.2, -0.09, 0.0)])
    unnormed.poses[0].pose.orientation.w = 0.5
    with pytest.raises(AdapterError, match='unit quaternion'):
        path_to_sole_goals(unnormed)


def test_planned_footsteps_carry_the_yaw_there_and_back():
    steps = (Footstep('left', 0.2, 0.09, 1.0, 0.24), Footstep('right', 0.3, -0.1, 1.8, -2.9),
             Footstep('left', 0.4, 0.09, 2.6))
    back = path_to_footsteps(footsteps_to_path(steps))
    assert [s.yaw_rad for s in back] == pytest.approx([0.24, -2.9, 0.0], abs=1e-12)
    # and a footstep path is a goal list the walker reads the same way
    goals = path_to_sole_goals(footsteps_to_path(steps))
    assert [g[1][2] for g in goals] == pytest.approx([0.24, -2.9, 0.0], abs=1e-12)
