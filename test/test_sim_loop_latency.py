# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Push recovery through the real chain with transport latency (``SimulatedRobotLoop``).

A live planner sees the robot late (DDS, the network and its executor delay every sensor
message) and the robot follows its commands late (the trajectory crosses the same
transport back). The grid: 0, 10, 30, 60, 100 ms of input delay x 0, 20, 50 ms of output
delay, the paper's push (597 N peak half-sine, 0.1 s, at the COM, from standing) forward
and backward. Recovered means what the closed-loop mock test checks: not fallen, both feet
down, COM within 2 cm of the final support centre (mean of the soles) and at rest; and the
trigger must not chase the motion it commanded, which a delay makes it see late (at most
2 replans). A second push: 300 N 0.2-0.35 s (onset to onset) after a 400 N one, forward
and sideways, both pushes the same way, without latency: at least 7 of the 8 recovered.

The planner's deferred whole-body work is counted in pieces per tick
(``node.deterministic_work``, 3 a tick, what the live 0.3 ms budget does), not wall-clock
seconds, so that each case gives the same result however loaded the machine is.
"""
import math
import time

from footstep_planner.config import load_param_file
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.sim.robot_loop import SimulatedRobotLoop
import numpy as np
import pytest

DT_S = 0.001
T0_S = 100.0
PUSH_AT_S = 0.5
RUN_S = 4.5
PEAK_N = 597.0
INPUT_DELAYS_S = (0.0, 0.010, 0.030, 0.060, 0.100)
OUTPUT_DELAYS_S = (0.0, 0.020, 0.050)
DIRECTIONS = {'forward': (1.0, 0.0), 'backward': (-1.0, 0.0), 'sideways': (0.0, 1.0)}
MAX_REPLANS = 2
CENTRE_TOLERANCE_M = 0.02
REST_SPEED_M_S = 0.02
FIRST_PUSH_N, SECOND_PUSH_N = 400.0, 300.0
SECOND_PUSH_GAPS_S = (0.2, 0.25, 0.3, 0.35)


def planner_params() -> dict:
    params = load_param_file()
    params['node.deterministic_work'] = True
    params['node.work_pieces_per_tick'] = 3
    return params


def run_pushes(pushes, input_delay_s=0.0, output_delay_s=0.0, run_s=RUN_S,
               extra_params=None) -> dict:
    """
    Stand, push, watch: ``pushes`` [(start s from the run's start, force N (x, y))].

    A fresh runtime each case: nothing a previous case received is left in its inputs. Returns the
    outcome: ``recovered`` and why not, ``fallen``, ``replans``, the final COM error from the
    support centre (m) and speed (m/s), and ``wall_s`` the case took.
    """
    wall0 = time.perf_counter()
    rt = PlannerRuntime(dict(planner_params(), **(extra_params or {})))
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, input_delay_s=input_delay_s, output_delay_s=output_delay_s)
    drv = loop.driver
    due = {int(round(at_s / DT_S)): force for at_s, force in pushes}
    t = T0_S
    loop.arm(t)
    for k in range(int(round(run_s / DT_S))):
        t += DT_S
        if k in due:
            loop.push([due[k][0], due[k][1], 0.0])
        loop.step(t)
        if drv.fallen:
            break
    st, bal = drv.status(), drv.balance
    centre = 0.5 * np.array([st['left_sole_x'] + st['right_sole_x'],
                             st['left_sole_y'] + st['right_sole_y']])
    error_m = float(np.linalg.norm(np.array([bal.x, bal.y]) - centre))
    speed = math.hypot(bal.vx, bal.vy)
    if st['fallen']:
        why = f'fell at {st["sim_time_s"]:.2f} s'
    elif not (st['left_contact'] and st['right_contact']):
        why = 'not on both feet'
    elif error_m >= CENTRE_TOLERANCE_M:
        why = f'COM {100 * error_m:.1f} cm from the support centre'
    elif speed >= REST_SPEED_M_S:
        why = f'COM still moving at {speed:.3f} m/s'
    else:
        why = ''
    return {'recovered': not why, 'why': why, 'fallen': bool(st['fallen']),
            'replans': rt.replans, 'error_m': error_m, 'speed_m_s': speed,
            'wall_s': time.perf_counter() - wall0}


def paper_push(direction: str) -> list:
    dx, dy = DIRECTIONS[direction]
    return [(PUSH_AT_S, (PEAK_N * dx, PEAK_N * dy))]


def second_push(direction: str, gap_s: float) -> list:
    dx, dy = DIRECTIONS[direction]
    return [(PUSH_AT_S, (FIRST_PUSH_N * dx, FIRST_PUSH_N * dy)),
            (PUSH_AT_S + gap_s, (SECOND_PUSH_N * dx, SECOND_PUSH_N * dy))]


#: cases the planner does not recover yet (issue: a live loop that survives latency); strict,
#: so a case that starts to pass fails here until it is taken off the list (why it fails:
#: doc/design/latency_grid.md)
NOT_YET = {(0.1, 0.05, 'forward')}
GRID = [pytest.param(i, o, d, id=f'in{1000 * i:.0f}ms-out{1000 * o:.0f}ms-{d}',
                     marks=[pytest.mark.xfail(strict=True, reason='not recovered yet')]
                     if (i, o, d) in NOT_YET else [])
        for i in INPUT_DELAYS_S for o in OUTPUT_DELAYS_S for d in ('forward', 'backward')]


@pytest.mark.parametrize('input_delay_s, output_delay_s, direction', GRID)
def test_the_papers_push_is_recovered_despite_latency(input_delay_s, output_delay_s,
                                                      direction):
    out = run_pushes(paper_push(direction), input_delay_s, output_delay_s)
    assert out['recovered'], out
    assert out['replans'] <= MAX_REPLANS, out


@pytest.mark.parametrize('continue_swing', [
    pytest.param(False, marks=pytest.mark.xfail(
        strict=True, reason='4 of 8: without node.continue_swing a replan mid-swing restarts '
        'the swing foot from the floor')),
    True])
def test_a_second_push_is_recovered_in_at_least_7_of_8_cases(continue_swing):
    # node.continue_swing is off by default: with input jitter and the refined first window
    # it makes one push cascade into replans (test_input_judging, design note swing_state.md)
    cases = {(d, gap): run_pushes(second_push(d, gap),
                                  extra_params={'node.continue_swing': continue_swing})
             for d in ('forward', 'sideways') for gap in SECOND_PUSH_GAPS_S}
    recovered = [case for case, out in cases.items() if out['recovered']]
    assert len(recovered) >= 7, {f'{d} +{gap} s': (out['why'] or 'recovered', out['replans'])
                                 for (d, gap), out in cases.items()}
