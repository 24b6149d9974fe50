# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The push benchmark: capturability bound, the paper's case, the bisection."""
import math

from footstep_planner.optimizer.planner import FootPlacementPlanner
from footstep_planner.sim.push_benchmark import (capture_bound, largest_recovered, paper_case,
                                                 PAPER_PEAK_N)
import pytest

PLANNER = FootPlacementPlanner()


def test_paper_case_recovered_in_three_steps_both_discretizations():
    out = paper_case(PLANNER.params, 0.1)
    assert out['impulse_ns'] == pytest.approx(597 * 0.1 * 2 / math.pi)
    for disc in ('exact', 'euler'):
        assert out[disc]['recovered_in_3_steps'], out[disc]


def test_bound_follows_koolen_recursion():
    p = PLANNER.params
    w = math.sqrt(p['gravity_mps2'] / p['com_height_m'])
    e1 = math.exp(-w * p['planner.first_step_time_min_s'])
    e = math.exp(-w * p['planner.step_duration_s'])
    ell = p['limits.step_length_max_m']
    d3 = ((ell * e + ell) * e + ell) * e1   # d_0 = 0, d_n = (d_(n-1) + l) e^(-w T_n)
    b = capture_bound(p, 0.0)
    assert b['dcm_offset_m'] == pytest.approx(d3)
    assert b['impulse_ns'] == pytest.approx(53.0 * w * d3)
    assert b['koolen_disc_impulse_ns'] == pytest.approx(b['impulse_ns'])
    assert capture_bound(p, 180.0)['impulse_ns'] == pytest.approx(b['impulse_ns'])
    # sideways: out by w_max, the trailing foot no further than w_min inside, out again;
    # measured from the stance foot, half a nominal width on the far side
    w_max = p['limits.step_width_max_m']
    w_min = p['limits.sole_width_m'] + p['limits.min_inner_distance_m']
    d_lat = ((w_max * e - w_min) * e + w_max) * e1 - 0.5 * p['limits.nominal_width_m']
    assert capture_bound(p, 90.0)['dcm_offset_m'] == pytest.approx(d_lat)
    assert capture_bound(p, 270.0)['dcm_offset_m'] == pytest.approx(d_lat)


def test_bisection_brackets_the_largest_recovered_push():
    bound = capture_bound(PLANNER.params, 0.0)['impulse_ns']
    best = largest_recovered(PLANNER, 0.0, 0.1, 0.8 * bound, bisections=2)
    # the paper's push is recovered, twice the bound is not (test_closed_loop)
    assert 38.0 <= best < 2.0 * bound


def test_pushes_on_the_mujoco_robot_report_the_truth_judges_verdict(capsys):
    """One short case in process: the verdict is the truth judge's, and the exit code says it."""
    import json

    from footstep_planner import cli
    code = cli.main(['pushes', '--driver', 'mujoco', '--directions', '0', '--settle-s', '1.0',
                     '--json'])
    out = json.loads(capsys.readouterr().out)
    assert out['driver'] == 'mujoco' and out['force_n'] == PAPER_PEAK_N
    (case,) = out['cases']
    verdict = case['judge']
    assert verdict['judge'] == 'ground_truth' and case['recovered'] == verdict['recovered']
    assert code == (0 if case['recovered'] else 1)
    assert set(verdict['criteria']) == {'upright', 'only_soles', 'at_rest'}
    # 1 s after the push is too short for "at rest 5 s after it": never recovered, and why
    assert not case['recovered'] and verdict['reasons']
    assert verdict['figures']['rate_hz'] == pytest.approx(500.0)
    assert case['replans'] >= 1     # the planner saw the push and replanned
    assert 'frames' not in case
    # the robot against its plan from the trigger on (sim/plan_tracking.py)
    track = case['plan_tracking']
    assert track['trigger_s'] > 0.0 and track['zmp']['samples'] > 0
    assert 0.0 < track['zmp']['rms_m'] <= track['zmp']['max_m']
    assert all(land['side'] in ('left', 'right') for land in track['landings'])


def test_pushes_on_the_mujoco_robot_refuse_bad_input(capsys):
    from footstep_planner import cli
    assert cli.main(['pushes', '--driver', 'mujoco', '--settle-s', '-1']) == 2
    assert '--settle-s' in capsys.readouterr().err
