# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Walking on the mock through the real chain (issue 11): bridge, mock, runtime, in process.

Ten steps forward (0.25 m), sideways (0.12 m opening) and turning (0.3 rad/s): no fall,
the mock's soles land on the planned steps, the measured DCM stays on the command and no
replan fires; the stop ends standing.
"""
import math

from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.walking.footsteps import relative, SolePose, VelocityCommand
import numpy as np
import pytest
from walking_runs import DETERMINISTIC, walk_on_mock

STEPS = 10
LANDING_TOL_M = 0.01
DCM_TOL_M = 0.02
COMMANDS = {
    # 0.25 m per 0.8 s step: walking.max_step_forward_m, within limits.step_length_max_m
    'forward': (VelocityCommand(0.3125, 0.0, 0.0), 100.0),
    # 2 vy T = 0.12 m: walking.max_step_lateral_m
    'sideways': (VelocityCommand(0.0, 0.075, 0.0), 200.0),
    'turning': (VelocityCommand(0.0, 0.0, 0.3), 300.0),
}


@pytest.fixture(scope='module')
def runtime():
    rt = PlannerRuntime(DETERMINISTIC)
    rt.warm_up()
    return rt


@pytest.fixture(scope='module')
def walks(runtime):
    return {name: walk_on_mock(runtime, t0, STEPS, command)
            for name, (command, t0) in COMMANDS.items()}


@pytest.mark.parametrize('name', sorted(COMMANDS))
def test_ten_steps_without_a_fall_or_a_replan(walks, name):
    log = walks[name]
    assert not log.fallen
    # the ten steps, then the closing one unless the tenth closed the feet (sideways)
    assert len(log.landings) in (STEPS, STEPS + 1)
    assert log.replans == 0, log.events
    assert not math.isnan(log.stood_at_s)


@pytest.mark.parametrize('name', sorted(COMMANDS))
def test_the_mock_soles_land_on_the_planned_steps(walks, name):
    log = walks[name]
    for t, side, x, y, yaw in log.landings:
        step = log.planned_step(side, t)
        # touch-down is seen a few mm above the floor, before the planned instant
        assert 0.0 <= step.t_land_s - t < 0.1
        assert math.hypot(x - step.x, y - step.y) < LANDING_TOL_M, (t, side)
        assert abs(yaw - step.yaw_rad) < 0.01


def test_the_commanded_steps_are_the_largest_allowed(walks, runtime):
    lim = runtime.walker.limits
    forward = sorted(walks['forward'].planned.values(), key=lambda s: s.t_land_s)
    advances = np.diff([s.x for s in forward[:STEPS]])
    np.testing.assert_allclose(advances, lim.forward_max_m, atol=1e-9)
    assert lim.forward_max_m == pytest.approx(0.25)
    landed = walks['turning'].landings
    yaws = [yaw for _, _, _, _, yaw in landed[:STEPS]]
    np.testing.assert_allclose(np.diff(yaws), 0.3 * 0.8, atol=1e-6)
    lefts = [y for _, side, _, y, _ in walks['sideways'].landings[:STEPS] if side == 'left']
    np.testing.assert_allclose(np.diff(lefts), 0.12, atol=1e-6)


@pytest.mark.parametrize('name', sorted(COMMANDS))
def test_the_measured_dcm_stays_on_the_command(walks, name):
    log = walks[name]
    gaps = np.array([g for _, g in log.dcm_to_command_m])
    assert gaps.size > 5000
    assert gaps.max() < DCM_TOL_M


@pytest.mark.parametrize('name', sorted(COMMANDS))
def test_the_dcm_gap_to_the_point_mass_pattern_does_not_grow(walks, name):
    """The multi-link command and the LIPM pattern differ per step, not more and more."""
    log = walks[name]
    times = np.array([t for t, _ in log.dcm_to_pattern_m])
    gaps = np.array([g for _, g in log.dcm_to_pattern_m])
    period = 0.8
    t_first = times[0] + 1.5 * period      # after the start's double support and a step
    first = gaps[(times >= t_first) & (times < t_first + 2 * period)]
    last = gaps[(times >= t_first + 4 * period) & (times < t_first + 6 * period)]
    assert first.size and last.size
    assert last.max() < first.max() + 0.005


@pytest.mark.parametrize('name', sorted(COMMANDS))
def test_stop_ends_standing_on_closed_feet(walks, name, runtime):
    log = walks[name]
    driver = log.loop.driver
    status = driver.status()
    assert status['left_contact'] and status['right_contact']
    com = driver.read_estimate()[0]
    assert np.hypot(*com.velocity[:2]) < 0.02
    soles = driver.kin.sole
    centre = 0.5 * (soles['left'].translation[:2] + soles['right'].translation[:2])
    assert np.hypot(*(com.position[:2] - centre)) < 0.02
    _, last_side, x, y, yaw = log.landings[-1]
    other = [ld for ld in log.landings if ld[1] != last_side][-1]
    dx, dy, dyaw = relative(_pose(other), _pose(log.landings[-1]))
    assert abs(dx) < 1e-3 and abs(dyaw) < 1e-3
    assert abs(abs(dy) - runtime.walker.limits.nominal_width_m) < 1e-3


def _pose(landing):
    return SolePose(landing[2], landing[3], landing[4])


def test_a_push_while_walking_ends_the_walk_and_replans(runtime):
    log = walk_on_mock(runtime, 400.0, 4, VelocityCommand(0.2, 0.0, 0.0),
                       push=(1.6, [0.0, 400.0, 0.0]), settle_s=1.0)
    assert log.replans >= 1
    assert any('walking ended by a trigger' in e for e in log.events)
    assert not runtime.walking


def test_a_goal_list_is_walked_on_the_mock_and_ends_standing(runtime):
    goals = [('left', (0.15, 0.09, 0.0)), ('right', (0.3, -0.09, 0.1)),
             ('left', (0.45, 0.11, 0.2))]
    log = walk_on_mock(runtime, 500.0, 100, goals=goals, settle_s=1.0)
    assert not log.fallen and log.replans == 0, log.events
    assert not math.isnan(log.stood_at_s)
    landed = log.landings[:3]
    for (t, side, x, y, yaw), (goal_side, (gx, gy, gyaw)) in zip(landed, goals):
        assert side == goal_side
        assert math.hypot(x - gx, y - gy) < LANDING_TOL_M and abs(yaw - gyaw) < 0.01
    assert len(log.landings) == 4                 # and the closing step


def test_a_new_command_while_walking_turns_from_the_next_landing_without_a_replan(runtime):
    switched = {}
    original = runtime.tick

    def tick(now_s):
        """Walk forward; after the fourth walking plan (the third landing), turn too."""
        res = original(now_s)
        if not switched and runtime.walker.regenerations >= 4:
            runtime.set_walking_command(VelocityCommand(0.2, 0.0, 0.3))
            switched['t'] = now_s
        return res

    runtime.tick = tick
    try:
        log = walk_on_mock(runtime, 600.0, 8, VelocityCommand(0.2, 0.0, 0.0), settle_s=1.0)
    finally:
        del runtime.tick
    assert switched and not log.fallen and log.replans == 0, log.events
    landed = log.landings[:8]
    yaws = np.array([yaw for _, _, _, _, yaw in landed])
    before = np.array([t < switched['t'] for t, *_ in landed])
    np.testing.assert_allclose(yaws[before], 0.0, atol=1e-9)
    turns = np.diff(yaws)
    # each later step turns by 0.3 rad/s x 0.8 s or (the step in flight) not at all
    assert np.all((np.abs(turns) < 1e-6) | (np.abs(turns - 0.24) < 1e-6)), turns
    assert yaws[-1] > 0.4
    for t, side, x, y, _ in log.landings:
        step = log.planned_step(side, t)
        assert math.hypot(x - step.x, y - step.y) < LANDING_TOL_M
