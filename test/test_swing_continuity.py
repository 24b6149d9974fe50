# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A replan mid-swing starts where the running plan's swing foot and joints are.

The runtime predicts the state at the act time from the running plan
(``ReplanDecision.predicted_state``); the new plan's swing foot then starts at the running
cycloid's position and velocity (the cycloid's own formula is the reference, not the plan's
samples), and the first whole-body window of the new plan starts at the running command's
joint positions and velocities.
"""
import dataclasses
import math
from types import SimpleNamespace

from footstep_planner.config import load_param_file
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.runtime.replan_decision import ReplanDecision
from footstep_planner.whole_body.generator import WholeBodyGenerator
import numpy as np
import pytest

PARAMS = load_param_file()
PLANNER = FootPlacementPlanner(PARAMS)
HALF_W = 0.5 * PARAMS['limits.nominal_width_m']
T0_S = 10.0
#: act times of the replan, s after the running plan's start: early, mid and late swing
ACT_AFTER_S = (0.0437, 0.0962, 0.1513)


def running_plan():
    """Return the plan of a forward push from standing (the right foot steps first)."""
    state = PlannerState(zmp=(0.0, 0.0), com=(0.0, 0.0), com_vel=(0.45, -0.12),
                         left_sole=(0.0, HALF_W), right_sole=(0.0, -HALF_W), time_s=T0_S)
    return state, PLANNER.replan(state)


def cycloid_state(plan, t_s):
    """Return the running plan's swing foot at ``t_s`` from the cycloid's formula (m, m/s)."""
    first = plan.footsteps[0]
    sole = plan.left_sole if first.side == 'left' else plan.right_sole
    k1 = int(round((first.t_land_s - plan.t0_s) / plan.dt_s))
    t_sw = (k1 - 2) * plan.dt_s
    tau = (t_s - plan.t0_s - 2 * plan.dt_s) / t_sw
    th = 2.0 * math.pi * tau
    start, end = sole[0, :2], np.array([first.x, first.y])
    h = PARAMS['swing.step_height_m']
    pos = np.append(start + (end - start) * (tau - math.sin(th) / (2 * math.pi)),
                    0.5 * h * (1 - math.cos(th)))
    vel = np.append((end - start) * (1 - math.cos(th)) / t_sw,
                    0.5 * h * 2 * math.pi * math.sin(th) / t_sw)
    return first.side, pos, vel


def at_time(plan, values, t_s):
    """Return ``values`` (N, d) sampled like ``plan``, linearly interpolated at ``t_s``."""
    u = (t_s - plan.t0_s) / plan.dt_s
    k, f = int(u), u - int(u)
    return (1 - f) * values[k] + f * values[k + 1]


def predicted(state, plan, t_exec_s, command=None):
    """
    ``ReplanDecision.predicted_state`` of a runtime following ``plan``.

    ``command``: the WholeBodyPlan the robot executes (the trigger's reference), else the
    plan itself.
    """
    com, vel = (plan.com, plan.com_vel) if command is None else \
        (command.com_multilink, command.com_vel_multilink)

    def reference_state(t_s):
        return at_time(plan, com, t_s), at_time(plan, vel, t_s)

    trigger = SimpleNamespace(following=True, reference_state=reference_state)
    runtime = SimpleNamespace(plan=plan, _sent_plan=plan, _continues_swing=lambda plan: True,
                              planner=SimpleNamespace(trigger=trigger, omega=PLANNER.omega))
    return ReplanDecision.predicted_state(runtime, state, t_exec_s)


@pytest.mark.parametrize('after_s', ACT_AFTER_S)
def test_the_predicted_state_carries_the_running_swing(after_s):
    state, plan = running_plan()
    side, pos, vel = cycloid_state(plan, T0_S + after_s)
    ahead = predicted(state, plan, T0_S + after_s)
    assert (ahead.left_contact, ahead.right_contact) == (side == 'right', side == 'left')
    # the parabola through three samples: errors of jerk x dt^2 (position x dt^3)
    np.testing.assert_allclose(ahead.swing_pos, pos, atol=2e-4)
    np.testing.assert_allclose(ahead.swing_vel, vel, atol=0.03)
    assert ahead.lift_off_s == pytest.approx(T0_S + 2 * plan.dt_s)


@pytest.mark.parametrize('after_s', ACT_AFTER_S)
def test_a_mid_swing_replan_continues_the_swing_foot(after_s):
    state, plan = running_plan()
    side, pos, vel = cycloid_state(plan, T0_S + after_s)
    new = PLANNER.replan(predicted(state, plan, T0_S + after_s))
    assert new.feasible and new.footsteps[0].side == side
    sole = new.left_sole if side == 'left' else new.right_sole
    contact = new.left_contact if side == 'left' else new.right_contact
    assert not contact[0]          # still in the air, not put back on the floor
    np.testing.assert_allclose(sole[0], pos, atol=2e-4)
    # its starting velocity from its first samples (forward difference: O(acc dt))
    acc = np.abs(np.diff(sole[:3], 2, axis=0)).max() / new.dt_s ** 2
    np.testing.assert_allclose((sole[1] - sole[0]) / new.dt_s, vel,
                               atol=0.03 + acc * new.dt_s)


def measured_state(plan, running, t_s):
    """Return the state a robot executing ``running`` (its multi-link COM) reports at ``t_s``."""
    u = (t_s - plan.t0_s) / plan.dt_s
    k, f = int(u), u - int(u)

    def at(a):
        return tuple(float(v) for v in (1 - f) * a[k] + f * a[k + 1])

    return PlannerState(zmp=at(plan.zmp_ref), com=at(running.com_multilink),
                        com_vel=at(running.com_vel_multilink), left_sole=at(plan.left_sole)[:2],
                        right_sole=at(plan.right_sole)[:2], time_s=t_s,
                        left_contact=bool(plan.left_contact[k]),
                        right_contact=bool(plan.right_contact[k]))


def first_window_jump(gen, plan, running, state, t_exec_s):
    """Return the first window's feasibility, largest joint jump (rad), velocity jump (rad/s)."""
    new = gen.first_window(PLANNER.replan(state))
    u = (t_exec_s - plan.t0_s) / plan.dt_s
    k, f = int(u), u - int(u)
    q_run = (1 - f) * running.positions[k] + f * running.positions[k + 1]
    qd_run = (1 - f) * running.velocities[k] + f * running.velocities[k + 1]
    return (new.feasible, np.abs(new.positions[0] - q_run).max(),
            np.abs(new.velocities[0] - qd_run).max())


@pytest.mark.parametrize('after_s', ACT_AFTER_S)
def test_the_first_window_of_a_mid_swing_replan_starts_at_the_running_joints(after_s):
    _, plan = running_plan()
    gen = WholeBodyGenerator(PARAMS)
    running = gen.full(plan)
    t_exec = T0_S + after_s
    # sampled a tick plus the act margin before the act time, as the runtime does
    ahead = predicted(measured_state(plan, running, t_exec - 0.006), plan, t_exec, running)
    feasible, dq, dqd = first_window_jump(gen, plan, running, ahead, t_exec)
    assert feasible
    # the reference: the same replan with the swing restarted from the floor (no swing state)
    side = 'left' if not ahead.left_contact else 'right'
    restart = dataclasses.replace(ahead, swing_pos=None, swing_vel=None, lift_off_s=None,
                                  **{f'{side}_sole': ahead.swing_pos[:2]})
    _, dq_restart, dqd_restart = first_window_jump(gen, plan, running, restart, t_exec)
    # what is left: the two ZMP corrections place the waist apart (a few mm), and frame 0's
    # velocity is a forward difference, so it is off by about qdd dt / 2
    assert dq < 0.05 and dq < 0.5 * dq_restart
    assert dqd < 1.0 and dqd < 0.5 * dqd_restart
