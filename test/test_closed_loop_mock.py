# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's push through the real chain on a simulated 1 kHz clock, no ROS.

PlannerRuntime -> JointTrajectory windows -> BridgeCore -> MockDriver -> sensor messages
(msg_adapters) -> PlannerRuntime, with the packaged config/planner.yaml and bridge.yaml.
53 kg, 597 N peak half-sine for 0.1 s at the COM, from standing. Recovered means what the
DDS test checks: not fallen, both feet down, COM within 2 cm of the final support centre
(mean of the sole frames) and at rest, feet back near the nominal width; and the trigger
must not chase the motion it commanded (at most 2 replans, 1 expected).
"""
import math

from footstep_planner.config import load_param_file
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.sim.push_benchmark import capture_bound
from footstep_planner.sim.robot_loop import SimulatedRobotLoop
import numpy as np
import pytest

PEAK_N = 597.0
PUSH_AT_S = 0.5
RUN_S = 4.0
DT_S = 0.001


@pytest.fixture(scope='module')
def runtime():
    rt = PlannerRuntime(load_param_file())
    rt.warm_up()
    return rt


def push_recovery(rt, direction, seconds=RUN_S):
    """Run one push; returns the driver's status, its balance state and the replans."""
    rt.reset()
    replans0 = rt.replans
    loop = SimulatedRobotLoop(rt)
    drv = loop.driver
    t = 100.0
    loop.arm(t)
    for k in range(int(round(seconds / DT_S))):
        t += DT_S
        if k == int(round(PUSH_AT_S / DT_S)):
            loop.push([PEAK_N * direction[0], PEAK_N * direction[1], 0.0])
        loop.step(t)
        if drv.fallen:
            break
    return drv.status(), drv.balance, rt.replans - replans0


@pytest.mark.parametrize('name, direction', [('forward', (1.0, 0.0)),
                                             ('backward', (-1.0, 0.0))])
def test_the_papers_push_is_recovered_with_a_single_replan(runtime, name, direction):
    st, bal, replans = push_recovery(runtime, direction)
    assert not st['fallen'] and st['left_contact'] and st['right_contact'], st
    centre = 0.5 * np.array([st['left_sole_x'] + st['right_sole_x'],
                             st['left_sole_y'] + st['right_sole_y']])
    com = np.array([bal.x, bal.y])
    assert np.linalg.norm(com - centre) < 0.02, (com, centre)
    assert math.hypot(bal.vx, bal.vy) < 0.02
    assert np.linalg.norm(com) > 0.3, 'the push did not move the robot'
    width = st['left_sole_y'] - st['right_sole_y']
    nominal = runtime.planner.params['limits.nominal_width_m']
    assert abs(width - nominal) < 0.02 and abs(st['left_sole_x'] - st['right_sole_x']) < 0.02
    assert 1 <= replans <= 2, f'{replans} replans'


def test_the_papers_push_sideways_exceeds_what_the_configured_steps_can_capture(runtime):
    # Koolen's N-step bound with the planner's own limits (first landing >= 0.15 s, step
    # width <= 0.45 m, no crossing): the lateral case is not recoverable by stepping alone.
    # The sideways pushes below are recovered all the same since plans are dated when they
    # act and an infeasible replan keeps the running plan: the mock's stabiliser (ZMP to
    # the sole edge) takes the rest, which the bound leaves out.
    impulse_ns = 2.0 * PEAK_N * 0.1 / math.pi
    for deg in (90.0, 270.0):
        assert capture_bound(runtime.planner.params, deg)['impulse_ns'] < impulse_ns
    assert capture_bound(runtime.planner.params, 0.0)['impulse_ns'] > impulse_ns


@pytest.mark.parametrize('direction', [(0.0, 1.0), (0.0, -1.0)])
def test_the_papers_push_sideways(runtime, direction):
    st, bal, replans = push_recovery(runtime, direction)
    assert not st['fallen'] and st['left_contact'] and st['right_contact'], st
    centre = 0.5 * np.array([st['left_sole_x'] + st['right_sole_x'],
                             st['left_sole_y'] + st['right_sole_y']])
    assert np.linalg.norm(np.array([bal.x, bal.y]) - centre) < 0.02
    assert math.hypot(bal.vx, bal.vy) < 0.02
