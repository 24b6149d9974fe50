# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Replanning trigger: 0.03 m body shift, then only when the state leaves the plan."""
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.trigger import ReplanTrigger
import numpy as np
import pytest

W = 0.18


def _state(com, vel=(0.0, 0.0), t=0.0):
    return PlannerState(zmp=(0, 0), com=com, com_vel=vel, left_sole=(0, W / 2),
                        right_sole=(0, -W / 2), time_s=t)


@pytest.mark.parametrize('direction', [(1, 0), (0, 1), (-0.6, 0.8), (0.6, -0.8)])
def test_fires_past_three_centimetres_and_not_before(direction):
    planner = FootPlacementPlanner()
    assert not planner.should_replan(_state((0.0, 0.0)))       # sets the origin
    u = np.asarray(direction, float)
    for d in (0.0, 0.01, 0.029, 0.0299):
        assert not planner.should_replan(_state(tuple(d * u), t=d))
    assert planner.should_replan(_state(tuple(0.0301 * u), t=0.1))


def test_parameterised_shift():
    planner = FootPlacementPlanner({'trigger.body_shift_m': 0.05})
    planner.should_replan(_state((1.0, 2.0)))
    assert not planner.should_replan(_state((1.045, 2.0)))
    assert planner.should_replan(_state((1.051, 2.0)))


def test_following_the_plan_does_not_replan_but_leaving_it_does():
    planner = FootPlacementPlanner()
    planner.should_replan(_state((0.0, 0.0)))
    plan = planner.replan(_state((0.031, 0.0), (0.5, 0.0), t=1.0))
    assert plan.footsteps
    # exactly on the plan at every sample: never replans, even though the COM moved far
    for k in range(0, plan.n_samples, 7):
        t = plan.t0_s + k * plan.dt_s
        if not planner.trigger.running(t):
            break
        assert not planner.should_replan(_state(tuple(plan.com[k]), tuple(plan.com_vel[k]), t))
    # a DCM error beyond the tolerance triggers; within it does not
    k = 30
    t = plan.t0_s + k * plan.dt_s
    tol = planner.params['trigger.plan_tolerance_m']
    w = planner.omega
    off = np.array([0.0, 0.9 * tol * w])   # velocity error -> DCM error of 0.9 tol
    assert not planner.should_replan(_state(tuple(plan.com[k]), tuple(plan.com_vel[k] + off), t))
    assert planner.should_replan(_state(tuple(plan.com[k]),
                                        tuple(plan.com_vel[k] + off / 0.9 * 1.1), t))


def test_after_the_plan_the_origin_is_where_it_ended():
    trig = ReplanTrigger(0.03, 0.03, 0.5, 4.0)
    planner = FootPlacementPlanner()
    plan = planner.replan(_state((0.0, 0.0), (0.6, 0.0), t=0.0))
    trig.observe((0.0, 0.0), (0.0, 0.0), 0.0)
    trig.plan_started(plan)
    end = plan.footsteps[-1].t_land_s + 0.5 + 0.01
    final = plan.com[-1]
    assert not trig.observe((final[0] + 0.02, final[1]), (0, 0), end)
    assert not trig.following and trig.origin == pytest.approx(tuple(final))
    assert trig.observe((final[0] + 0.031, final[1]), (0, 0), end + 0.01)


def test_reset_forgets_the_plan():
    trig = ReplanTrigger(0.03, 0.03, 0.5, 4.0)
    trig.reset((0.5, 0.0))
    assert trig.observe((0.54, 0.0), (0, 0), 0.0)
    assert not trig.observe((0.52, 0.0), (0, 0), 0.0)


def test_against_the_command_once_it_is_known():
    # the whole body's multi-link COM runs off the plan's point mass; once the trigger
    # follows the command, a robot on the command does not replan and one on the plan does
    planner = FootPlacementPlanner()
    planner.should_replan(_state((0.0, 0.0)))
    plan = planner.replan(_state((0.031, 0.0), (0.5, 0.0), t=1.0))
    tol = planner.params['trigger.plan_tolerance_m']
    offset = np.array([2.0 * tol, 0.0])
    command = plan.com + offset
    planner.trigger.follow_command(plan.t0_s, plan.dt_s, command, plan.com_vel)
    k = 40
    t = plan.t0_s + k * plan.dt_s
    com, vel = planner.trigger.reference_state(t)
    np.testing.assert_allclose(com, command[k])
    assert not planner.should_replan(_state(tuple(command[k]), tuple(plan.com_vel[k]), t))
    assert planner.should_replan(_state(tuple(plan.com[k]), tuple(plan.com_vel[k]), t))


def test_the_robot_rests_where_the_command_ended():
    planner = FootPlacementPlanner({'trigger.settle_time_s': 0.0})
    planner.should_replan(_state((0.0, 0.0)))
    plan = planner.replan(_state((0.031, 0.0), (0.5, 0.0), t=1.0))
    command = plan.com + np.array([0.025, 0.0])   # ends 2.5 cm from the plan's final COM
    planner.trigger.follow_command(plan.t0_s, plan.dt_s, command, plan.com_vel)
    t_end = plan.t0_s + plan.n_samples * plan.dt_s
    end = tuple(command[-1])
    assert not planner.should_replan(_state(end, t=t_end))
    assert planner.trigger.origin == pytest.approx(end)


# --- the reference between frames, one disturbance one replan, commands once they arrive
W_1S = 4.0     # omega (1/s) of the synthetic references below
DT = 0.005


def _line(speed_m_s, n=400, start_m=0.0):
    """Return a reference moving along x at ``speed_m_s``: com (n, 2) m, com_vel (n, 2) m/s."""
    t = np.arange(n) * DT
    com = np.stack([start_m + speed_m_s * t, np.zeros(n)], axis=1)
    return com, np.tile([speed_m_s, 0.0], (n, 1))


def _plan(com, vel):
    from types import SimpleNamespace
    return SimpleNamespace(t0_s=0.0, dt_s=DT, com=com, com_vel=vel,
                           footsteps=[SimpleNamespace(t_land_s=1.5)])


def _following(speed_m_s=2.0):
    trig = ReplanTrigger(0.03, 0.03, 0.5, W_1S)
    com, vel = _line(speed_m_s)
    trig.observe((0.0, 0.0), (0.0, 0.0), 0.0)
    trig.plan_started(_plan(com, vel))
    return trig, com, vel


def test_the_reference_is_interpolated_between_its_frames():
    # a robot exactly on a reference moving at 2 m/s, sampled 1 ms before the next frame:
    # held frame to frame it would read 0.8 cm off; interpolated, on track
    trig, com, vel = _following(2.0)
    t = 10 * DT + 0.004
    assert trig.deviation_m((2.0 * t, 0.0), (2.0, 0.0), t) == pytest.approx(0.0, abs=1e-12)
    assert trig.deviation_m(tuple(com[10]), tuple(vel[10]), 10 * DT) == pytest.approx(0.0)


def _off(trig, t, dev_m, speed_m_s=2.0):
    """Observe a robot ``dev_m`` ahead of the reference (moving at ``speed_m_s``) at ``t``."""
    return trig.observe((speed_m_s * t + dev_m, 0.0), (speed_m_s, 0.0), t)


def test_a_replan_that_is_kept_does_not_fire_again_for_the_same_disturbance():
    trig, com, vel = _following()
    assert _off(trig, 0.1, 0.035)                     # the disturbance fires once
    before = trig.snapshot()
    trig.plan_started(_plan(*_line(1.0)))           # (what a replan does) ...
    trig.restore(before)                             # ... then its plan is not adopted
    for k in range(20):                              # the same deviation, or a bit more
        assert not _off(trig, 0.11 + k * 0.001, 0.035 + 0.001 * k)
    assert _off(trig, 0.14, 0.035 + 0.031)           # grown by another tolerance: a new one


def test_back_on_track_the_next_disturbance_fires_as_usual():
    trig, com, vel = _following()
    assert _off(trig, 0.1, 0.04)
    before = trig.snapshot()
    trig.restore(before)
    assert not _off(trig, 0.11, 0.05)
    for k, dev_m in enumerate((0.025, 0.02, 0.032, 0.039)):  # hovering about the tolerance
        assert not _off(trig, 0.115 + 0.001 * k, dev_m)
    assert not _off(trig, 0.12, 0.01)                # back on track (within half of it)
    assert _off(trig, 0.13, 0.035)


def test_a_new_command_is_compared_from_when_the_bridge_took_it():
    trig, com, vel = _following()
    trig.await_arrival = True
    trig.follow_command(0.0, DT, com, vel)
    trig.command_arrived(0.0, 0.02)                  # the first window, at the bridge
    later = com + np.array([0.025, 0.0])             # the full trajectory: 2.5 cm ahead
    assert not _off(trig, 0.10, 0.0)                 # sent at 0.1 s ...
    trig.follow_command(0.0, DT, later, vel)
    for t in (0.101, 0.11, 0.119):                   # ... in flight: the robot on the first
        assert trig.deviation_m((2.0 * t, 0.0), (2.0, 0.0), t) == pytest.approx(0.0)
    trig.command_arrived(1.0, 0.12)                  # another plan's echo: changes nothing
    assert trig.deviation_m((0.24, 0.0), (2.0, 0.0), 0.12) == pytest.approx(0.0)
    trig.command_arrived(0.0, 0.12)                  # at the bridge at 0.12 s
    assert trig.deviation_m((0.238, 0.0), (2.0, 0.0), 0.119) == pytest.approx(0.0)
    assert trig.deviation_m((0.265, 0.0), (2.0, 0.0), 0.12) == pytest.approx(0.0)


def test_a_command_never_echoed_is_taken_arrival_wait_s_after_it_was_sent():
    trig, com, vel = _following()
    trig.await_arrival, trig.arrival_wait_s = True, 0.05
    assert not _off(trig, 0.10, 0.0)
    trig.follow_command(0.0, DT, com + np.array([0.025, 0.0]), vel)
    assert trig.deviation_m((0.28, 0.0), (2.0, 0.0), 0.14) == pytest.approx(0.0)
    assert not _off(trig, 0.16, 0.025)               # taken from 0.15 s on
    assert trig.deviation_m((0.345, 0.0), (2.0, 0.0), 0.16) == pytest.approx(0.0)


def test_a_continued_plan_is_compared_with_the_running_command_until_its_own_arrives():
    trig, com, vel = _following()
    trig.await_arrival = True
    trig.follow_command(0.0, DT, com, vel)
    trig.command_arrived(0.0, 0.02)                  # the walk's command, at the bridge
    regenerated = com + np.array([0.005, 0.0])       # its point-mass COM, 5 mm off
    trig.plan_continued(_plan(regenerated, vel))
    assert trig.deviation_m((0.2, 0.0), (2.0, 0.0), 0.1) == pytest.approx(0.0)
    trig.follow_command(0.0, DT, regenerated, vel)  # its first window, in flight
    assert trig.deviation_m((0.22, 0.0), (2.0, 0.0), 0.11) == pytest.approx(0.0)
    trig.command_arrived(0.0, 0.12)                  # taken by the bridge at 0.12 s
    assert trig.deviation_m((0.245, 0.0), (2.0, 0.0), 0.12) == pytest.approx(0.0)


def test_a_started_plan_replaces_the_command_at_once():
    # the contrast: plan_started compares with the new plan's own COM straight away
    trig, com, vel = _following()
    trig.await_arrival = True
    trig.follow_command(0.0, DT, com, vel)
    trig.command_arrived(0.0, 0.02)
    trig.plan_started(_plan(com + np.array([0.005, 0.0]), vel))
    assert trig.deviation_m((0.2, 0.0), (2.0, 0.0), 0.1) == pytest.approx(0.005)


def test_a_continued_plan_with_nothing_followed_starts_it():
    trig = ReplanTrigger(0.03, 0.03, 0.5, W_1S)
    com, vel = _line(2.0)
    trig.observe((0.0, 0.0), (0.0, 0.0), 0.0)
    trig.plan_continued(_plan(com, vel))
    assert trig.following and trig.running(1.0)
    assert trig.deviation_m((0.2, 0.0), (2.0, 0.0), 0.1) == pytest.approx(0.0)
