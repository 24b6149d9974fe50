# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A planner starved of the CPU mid-recovery (``SimulatedRobotLoop.stall``), the paper's push.

Live on a loaded 2-core machine the planner's executor stalled for up to 285 ms during a
recovery (the demo's ``period_us`` max); the bridge then ran out of trajectory mid-step,
held, and the trigger chased the robot into a fall (69 replans). Each streamed window now
reaches ``node.window_lead_s`` ahead, so a stall shorter than that leaves the robot moving.
"""
import math

from footstep_planner.runtime.params import RUNTIME_PARAMS
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.sim.robot_loop import SimulatedRobotLoop
import numpy as np
import pytest
from test_sim_loop_latency import CENTRE_TOLERANCE_M, planner_params, REST_SPEED_M_S, T0_S

PUSH_TICK = 500
#: the stall: 150 ms after the trigger (about 97 ms after the push's onset), for 300 ms
STALL_AT_S, STALL_S = 0.75, 0.3


def _pushed_with_a_stall(window_lead_s: float) -> dict:
    params = dict(planner_params(), **{'node.window_lead_s': window_lead_s})
    rt = PlannerRuntime(params)
    rt.warm_up()
    loop = SimulatedRobotLoop(rt)
    loop.stall(T0_S + STALL_AT_S, STALL_S)
    t = T0_S
    loop.arm(t)
    for k in range(4500):
        t += 0.001
        if k == PUSH_TICK:
            loop.push([597.0, 0.0, 0.0])
        loop.step(t)
        if loop.driver.fallen:
            break
    st, bal = loop.driver.status(), loop.driver.balance
    centre = 0.5 * np.array([st['left_sole_x'] + st['right_sole_x'],
                             st['left_sole_y'] + st['right_sole_y']])
    return {'fallen': bool(st['fallen']), 'replans': rt.replans,
            'error_m': float(np.hypot(bal.x - centre[0], bal.y - centre[1])),
            'speed_m_s': math.hypot(bal.vx, bal.vy)}


def test_a_300ms_stall_after_the_trigger_leaves_the_robot_recovering():
    lead_s = next(spec.default for spec in RUNTIME_PARAMS if spec.name == 'node.window_lead_s')
    out = _pushed_with_a_stall(lead_s)
    assert not out['fallen'] and out['replans'] == 1, out
    assert out['error_m'] < CENTRE_TOLERANCE_M and out['speed_m_s'] < REST_SPEED_M_S, out


@pytest.mark.parametrize('lead_s', [0.2])
def test_with_windows_of_two_periods_the_same_stall_drops_the_robot(lead_s):
    # the contrast: windows two 0.1 s periods long (before node.window_lead_s) run out
    out = _pushed_with_a_stall(lead_s)
    assert out['fallen'], out
