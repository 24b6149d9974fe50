# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Closed-loop recoveries on the independent LIPM: planner + stabiliser + trigger."""
import math

from footstep_planner.optimizer.planner import FootPlacementPlanner
from footstep_planner.sim.closed_loop import half_sine_force, simulate_push
from footstep_planner.sim.push_benchmark import capture_bound
import pytest

PLANNER = FootPlacementPlanner()


def _push(deg, impulse_ns, duration_s=0.1):
    peak = impulse_ns * math.pi / (2 * duration_s)
    return simulate_push(PLANNER, (math.cos(math.radians(deg)), math.sin(math.radians(deg))),
                         peak, duration_s)


@pytest.mark.parametrize('deg, impulse', [(180, 45.0), (90, 22.0), (270, 22.0), (30, 40.0)])
def test_pushes_are_recovered_with_steps_within_limits(deg, impulse):
    r = _push(deg, impulse)
    assert r.recovered and r.limits_ok and not r.fell
    assert r.steps == 3 and r.replans >= 1
    assert r.final_error_m <= 0.02 and r.final_speed_mps <= 0.02
    # the steps go the way of the push
    u = (math.cos(math.radians(deg)), math.sin(math.radians(deg)))
    side, x, y, t = r.landings[-1]
    assert x * u[0] + y * u[1] > 0.05


def test_small_pushes_need_no_step_and_return_to_the_centre():
    r = _push(0, 8.0)       # the stabiliser alone: the body never moves 3 cm
    assert r.recovered and r.steps == 0 and r.replans == 0
    r = _push(0, 16.0)      # triggers, and a zero-step plan (ZMP shift) suffices
    assert r.recovered and r.steps == 0 and r.replans >= 1 and r.first_plan_steps == 0


def test_far_beyond_the_bound_is_not_recovered():
    bound = capture_bound(PLANNER.params, 0.0)['impulse_ns']
    r = _push(0, 2.0 * bound)
    assert not r.recovered


def test_half_sine_force():
    assert half_sine_force(0.05, 0.1, 0.1, 597.0, (1, 0)) == (0.0, 0.0)
    assert half_sine_force(0.2, 0.1, 0.1, 597.0, (1, 0)) == (0.0, 0.0)
    fx, fy = half_sine_force(0.15, 0.1, 0.1, 597.0, (0, 1))
    assert fx == 0.0 and fy == pytest.approx(597.0)
    # impulse of the half sine: 2 F T / pi
    dt = 1e-4
    total = sum(half_sine_force(0.1 + i * dt, 0.1, 0.1, 597.0, (1, 0))[0] * dt
                for i in range(1000))
    assert total == pytest.approx(2 * 597.0 * 0.1 / math.pi, rel=1e-4)
