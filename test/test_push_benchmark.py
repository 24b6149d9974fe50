"""A small push benchmark: closed-loop recoveries on the independent LIPM."""
import math

import pytest

from footstep_planner.closed_loop import half_sine_force, simulate_push
from footstep_planner.planner import FootPlacementPlanner
from footstep_planner.push_benchmark import capture_bound, paper_case

PLANNER = FootPlacementPlanner()


def _push(deg, impulse_ns, duration_s=0.1):
    peak = impulse_ns * math.pi / (2 * duration_s)
    return simulate_push(PLANNER, (math.cos(math.radians(deg)), math.sin(math.radians(deg))),
                         peak, duration_s)


def test_paper_case_recovered_in_three_steps_both_discretizations():
    out = paper_case(PLANNER.params, 0.1)
    assert out['impulse_ns'] == pytest.approx(597 * 0.1 * 2 / math.pi)
    for disc in ('exact', 'euler'):
        assert out[disc]['recovered_in_3_steps'], out[disc]


@pytest.mark.parametrize('deg, impulse', [(180, 45.0), (90, 22.0), (270, 22.0), (30, 40.0)])
def test_pushes_are_recovered_with_steps_within_limits(deg, impulse):
    r = _push(deg, impulse)
    assert r.recovered and r.limits_ok and not r.fell
    assert r.steps == 3
    assert r.final_error_m <= 0.02 and r.final_speed_mps <= 0.02


def test_small_push_needs_no_step():
    r = _push(0, 5.0)
    assert r.recovered and r.steps == 0


def test_far_beyond_the_bound_is_not_recovered():
    bound = capture_bound(PLANNER.params, 0.0)['impulse_ns']
    r = _push(0, 2.0 * bound)
    assert not r.recovered


def test_bound_follows_koolen_recursion():
    p = PLANNER.params
    w = math.sqrt(p['gravity_mps2'] / p['com_height_m'])
    e1 = math.exp(-w * p['planner.first_step_time_min_s'])
    e = math.exp(-w * p['planner.step_duration_s'])
    ell = p['limits.step_length_max_m']
    d3 = ((ell * e + ell) * e + ell) * e1
    b = capture_bound(p, 0.0)
    assert b['dcm_offset_m'] == pytest.approx(d3)
    assert b['impulse_ns'] == pytest.approx(53.0 * w * d3)
    assert b['koolen_disc_impulse_ns'] == pytest.approx(b['impulse_ns'])
    assert capture_bound(p, 180.0)['impulse_ns'] == pytest.approx(b['impulse_ns'])


def test_half_sine_force():
    assert half_sine_force(0.05, 0.1, 0.1, 597.0, (1, 0)) == (0.0, 0.0)
    fx, fy = half_sine_force(0.15, 0.1, 0.1, 597.0, (0, 1))
    assert fx == 0.0 and fy == pytest.approx(597.0)
