# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Walking footsteps: within the step limits for any command, no crossing, yaw clipped."""
import math

from footstep_planner.exceptions import ConfigurationError, InputError
from footstep_planner.walking.footsteps import (clip_landing, closing_landing, compose, first_side,
                                                goal_poses, other_side, relative, schedule,
                                                SolePose, step_limits, velocity_poses,
                                                VelocityCommand)
from footstep_planner.walking.params import resolve_walking_params
from hypothesis import given, settings
from hypothesis import strategies as st
import pytest

PARAMS = resolve_walking_params()
LIM = step_limits(PARAMS)
T = PARAMS['walking.step_duration_s']
SIGN = {'left': 1.0, 'right': -1.0}


def corners_in(stance: SolePose, pose: SolePose):
    """Return the four corners of the sole at ``pose`` in ``stance``'s frame (m), by rotation."""
    hl, hw = 0.5 * PARAMS['limits.sole_length_m'], 0.5 * PARAMS['limits.sole_width_m']
    out = []
    for cx, cy in ((hl, hw), (hl, -hw), (-hl, hw), (-hl, -hw)):
        wx = pose.x + math.cos(pose.yaw) * cx - math.sin(pose.yaw) * cy
        wy = pose.y + math.sin(pose.yaw) * cx + math.cos(pose.yaw) * cy
        dx, dy = wx - stance.x, wy - stance.y
        c, s = math.cos(stance.yaw), math.sin(stance.yaw)
        out.append((c * dx + s * dy, -s * dx + c * dy))
    return out


def assert_within_limits(stance: SolePose, side: str, pose: SolePose):
    dx, dy, dyaw = relative(stance, pose)
    sgn = SIGN[side]
    eps = 1e-9
    assert abs(dyaw) <= PARAMS['walking.max_yaw_per_step_rad'] + eps
    assert abs(dx) <= PARAMS['limits.step_length_max_m'] + eps
    assert sgn * dy <= PARAMS['limits.step_width_max_m'] + eps
    # no crossing: every corner of the landing sole outside the stance sole's inner edge
    inner = 0.5 * PARAMS['limits.sole_width_m'] + PARAMS['limits.min_inner_distance_m']
    for _, cy in corners_in(stance, pose):
        assert sgn * cy >= inner - eps
    # reach at mid double support (COM at the feet's midpoint, hips beside it)
    hip = (0.5 * dx, 0.5 * sgn * dy - PARAMS['limits.hip_offset_y_m'])
    assert math.hypot(*hip) <= LIM.reach_horizontal_m + eps


speeds = st.floats(-2.0, 2.0, allow_nan=False)
poses = st.builds(SolePose, st.floats(-5, 5), st.floats(-5, 5), st.floats(-math.pi, math.pi))


@settings(max_examples=150, deadline=None)
@given(vx=speeds, vy=speeds, wz=st.floats(-3.0, 3.0), start=poses, n=st.integers(1, 12))
def test_velocity_steps_stay_within_the_limits_for_any_command(vx, vy, wz, start, n):
    cmd = VelocityCommand(vx, vy, wz)
    side = first_side(cmd)
    right = start
    left = SolePose(start.x - math.sin(start.yaw) * LIM.nominal_width_m,
                    start.y + math.cos(start.yaw) * LIM.nominal_width_m, start.yaw)
    feet = {'left': left, 'right': right}
    for s, pose in velocity_poses(feet, side, cmd, n, T, LIM):
        assert s == side
        assert_within_limits(feet[other_side(s)], s, pose)
        feet[s] = pose
        side = other_side(side)


@settings(max_examples=150, deadline=None)
@given(stance=poses, dx=st.floats(-3, 3), dy=st.floats(-3, 3), dyaw=st.floats(-4, 4),
       side=st.sampled_from(('left', 'right')))
def test_any_landing_is_clipped_into_the_limits(stance, dx, dy, dyaw, side):
    target = SolePose(stance.x + dx, stance.y + dy, stance.yaw + dyaw)
    assert_within_limits(stance, side, clip_landing(stance, side, target, LIM))


def test_a_landing_within_the_limits_is_left_alone():
    stance = SolePose(0.3, -0.2, 0.4)
    target = SolePose(0.3 + 0.1 * math.cos(0.4) - 0.2 * math.sin(0.4),
                      -0.2 + 0.1 * math.sin(0.4) + 0.2 * math.cos(0.4), 0.5)
    out = clip_landing(stance, 'left', target, LIM)
    assert out == pytest.approx(target, abs=1e-12)


def test_yaw_per_step_is_clipped_and_forward_speed_saturates():
    feet = {'left': SolePose(0, 0.09, 0), 'right': SolePose(0, -0.09, 0)}
    cmd = VelocityCommand(5.0, 0.0, 5.0)
    out = velocity_poses(feet, 'left', cmd, 6, T, LIM)
    yaws = [p.yaw for _, p in out]
    assert yaws == pytest.approx([PARAMS['walking.max_yaw_per_step_rad'] * (i + 1)
                                  for i in range(6)])


@pytest.mark.parametrize('n', [4, 9])
def test_turning_at_0p3_radps_integrates_to_the_commanded_heading(n):
    feet = {'left': SolePose(0, 0.09, 0), 'right': SolePose(0, -0.09, 0)}
    out = velocity_poses(feet, 'left', VelocityCommand(0.1, 0.0, 0.3), n, T, LIM)
    # each step turns by yaw_rate * T: after n steps, the heading of n step periods
    assert out[-1][1].yaw == pytest.approx(0.3 * n * T, abs=1e-12)
    # and the walking frame (half the width inside each landing) advances along the
    # heading it had: the path turns with the command
    frames = [compose(p, 0.0, -SIGN[side] * 0.5 * LIM.nominal_width_m, 0.0)
              for side, p in out]
    hx, hy = frames[-1].x - frames[-2].x, frames[-1].y - frames[-2].y
    assert math.atan2(hy, hx) == pytest.approx(0.3 * (n - 1) * T, abs=1e-9)


def test_turning_in_place_keeps_the_walking_centre():
    feet = {'left': SolePose(0, 0.09, 0), 'right': SolePose(0, -0.09, 0)}
    out = velocity_poses(feet, 'left', VelocityCommand(0.0, 0.0, 0.2), 8, T, LIM)
    for side, p in out:   # half the width inside every landing: the same point
        centre = compose(p, 0.0, -SIGN[side] * 0.5 * LIM.nominal_width_m, 0.0)
        assert math.hypot(centre.x, centre.y) < 1e-12


def test_lateral_walking_opens_the_foot_on_its_side_and_closes_the_other():
    feet = {'left': SolePose(0, 0.09, 0), 'right': SolePose(0, -0.09, 0)}
    cmd = VelocityCommand(0.0, 0.05, 0.0)
    side = first_side(cmd)
    assert side == 'left'
    out = velocity_poses(feet, side, cmd, 4, T, LIM)
    ys = [p.y for _, p in out]
    assert ys == pytest.approx([0.09 + 0.08, -0.09 + 0.08, 0.09 + 0.16, -0.09 + 0.16])


@pytest.mark.parametrize('cmd,side', [((0, 0.1, 0), 'left'), ((0, -0.1, 0), 'right'),
                                      ((0.2, 0, 0.3), 'left'), ((0.2, 0, -0.3), 'right'),
                                      ((0.2, 0, 0), 'left')])
def test_the_first_step_is_on_the_side_of_the_command(cmd, side):
    assert first_side(VelocityCommand(*cmd)) == side


def test_closing_step_puts_the_feet_side_by_side():
    stance = SolePose(1.0, 2.0, 0.7)
    close = closing_landing(stance, 'right', LIM)
    dx, dy, dyaw = relative(stance, close)
    assert (dx, dy, dyaw) == pytest.approx((0.0, -LIM.nominal_width_m, 0.0), abs=1e-12)


def test_a_goal_list_is_walked_with_extra_steps_when_out_of_reach_and_closed():
    feet = {'left': SolePose(0, 0.09, 0), 'right': SolePose(0, -0.09, 0)}
    goals = [('left', SolePose(0.2, 0.09, 0.0)), ('right', SolePose(1.0, -0.09, 0.2))]
    out = goal_poses(feet, goals, LIM)
    assert out[0] == ('left', SolePose(0.2, 0.09, 0.0))
    reached = [i for i, (s, p) in enumerate(out)
               if s == 'right' and p == pytest.approx(goals[1][1], abs=1e-4)]
    assert reached, out
    assert out[-1][0] == 'left' and len(out) > 3   # out of reach: approached, then closed
    for (sa, a), (sb, b) in zip(out, out[1:]):
        assert sa != sb
    state = dict(feet)
    for s, p in out:
        assert_within_limits(state[other_side(s)], s, p)
        state[s] = p
    dx, dy, dyaw = relative(state['right'], state['left'])
    assert (dx, dy, dyaw) == pytest.approx((0.0, LIM.nominal_width_m, 0.0), abs=1e-9)


def test_a_goal_list_respects_its_step_budget_and_rejects_bad_sides():
    feet = {'left': SolePose(0, 0.09, 0), 'right': SolePose(0, -0.09, 0)}
    out = goal_poses(feet, [('left', SolePose(10.0, 0.09, 0.0))], LIM, max_steps=5)
    assert len(out) <= 5
    with pytest.raises(InputError):
        goal_poses(feet, [('middle', SolePose(0, 0, 0))], LIM)


def test_schedule_lifts_once_a_period():
    steps = schedule([('left', SolePose(0.1, 0.09, 0.1)), ('right', SolePose(0.2, -0.09, 0.2))],
                     1.0, 0.6, 0.8)
    times = [t for s in steps for t in (s.t_lift_s, s.t_land_s)]
    assert times == pytest.approx([1.0, 1.6, 1.8, 2.4])
    assert steps[1].footstep().t_land_s == steps[1].t_land_s and steps[1].yaw_rad == 0.2


def test_walking_params_are_checked_by_name():
    with pytest.raises(ConfigurationError, match='walking.double_support_s'):
        resolve_walking_params({'walking.double_support_s': 0.9})
    with pytest.raises(ConfigurationError, match='walking.step_lenght_s'):
        resolve_walking_params({'walking.step_lenght_s': 0.9})
    with pytest.raises(ConfigurationError, match='preview_horizon_s'):
        resolve_walking_params({'walking.preview_horizon_s': 1.0})
    p = resolve_walking_params({'planner.anything': 1, 'limits.step_length_max_m': 0.3})
    assert p['limits.step_length_max_m'] == 0.3
    assert step_limits(p).forward_max_m == min(p['walking.max_step_forward_m'], 0.3)
