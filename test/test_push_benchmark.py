# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The push benchmark: capturability bound, the paper's case, the bisection."""
import math

from footstep_planner.optimizer.planner import FootPlacementPlanner
from footstep_planner.sim.push_benchmark import capture_bound, largest_recovered, paper_case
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
