# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The first window from buffers kept between calls equals the window set up afresh, bit for bit.

``first_window`` rewrites the inputs of the last window's correction (``whole_body.window``);
``solve(plan, correction(plan, m))`` allocates them anew. Over plans of different pushes, in
turn and after a change of the parameters, every array of the results must be equal.
"""
import dataclasses

from footstep_planner.whole_body.generator import standing_plan, WholeBodyGenerator
import numpy as np
import pytest
import wb_plans


def _fresh(gen, plan):
    m = gen._frames(plan, gen.params['whole_body.window_s'], None)
    return gen.solve(plan, gen.correction(plan, m))


def _assert_same(got, want):
    for f in dataclasses.fields(want):
        a, b = getattr(got, f.name), getattr(want, f.name)
        if isinstance(b, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        elif isinstance(b, float) and np.isnan(b):
            assert np.isnan(a), f.name
        else:
            assert a == b, f.name


@pytest.fixture(scope='module')
def gen():
    return WholeBodyGenerator()


def test_reused_window_buffers_give_the_fresh_windows(gen):
    plans = [wb_plans.step_plan(vx0=0.3), wb_plans.step_plan(vx0=-0.2),
             wb_plans.step_plan(vx0=0.1, vy0=0.25, first='left'), standing_plan(),
             wb_plans.step_plan(vx0=0.3)]
    for plan in plans + plans[::-1]:
        _assert_same(gen.first_window(plan), _fresh(gen, plan))


def test_a_parameter_change_reaches_the_reused_window(gen):
    plan = wb_plans.step_plan(vx0=0.3)
    saved = dict(gen.params)
    try:
        for name, value in (('whole_body.max_iterations', 2),
                            ('whole_body.velocity_alignment_s', 0.0),
                            ('whole_body.body_height_m', 0.6)):
            gen.params[name] = value
            _assert_same(gen.first_window(plan), _fresh(gen, plan))
    finally:
        gen.params.update(saved)
    _assert_same(gen.first_window(plan), _fresh(gen, plan))


def test_a_window_of_fewer_frames_and_a_shorter_plan(gen):
    plan = wb_plans.step_plan(vx0=0.3)
    _assert_same(gen.first_window(plan, n_frames=7), _fresh_n(gen, plan, 7))
    short = wb_plans.step_plan(vx0=0.3, n=300)
    _assert_same(gen.first_window(short), _fresh(gen, short))
    _assert_same(gen.first_window(plan), _fresh(gen, plan))


def _fresh_n(gen, plan, m):
    return gen.solve(plan, gen.correction(plan, m))


@pytest.mark.parametrize('cap', [0, 1, 2, 3, 4])
def test_a_window_stopped_by_the_trigger_ticks_cap_is_refined_to_the_full_one(cap):
    gen = WholeBodyGenerator({'whole_body.window_max_iterations': cap})
    full = WholeBodyGenerator()
    for plan in (wb_plans.step_plan(vx0=0.3), wb_plans.step_plan(vx0=-0.2),
                 wb_plans.step_plan(vx0=0.1, vy0=0.25, first='left'), standing_plan()):
        want = full.first_window(plan)
        got = gen.first_window(plan)
        refined = gen.refine_window(plan)
        if refined is None:   # complete in the trigger tick: converged, or not feasible short
            _assert_same(got, want)
            continue
        assert got.feasible and got.ilc_iterations == cap < want.ilc_iterations
        _assert_same(refined, want)
        assert gen.refine_window(plan) is None   # once


def test_refine_window_only_finishes_the_last_window_of_that_plan():
    gen = WholeBodyGenerator({'whole_body.window_max_iterations': 2})
    first, second = wb_plans.step_plan(vx0=0.3), wb_plans.step_plan(vx0=-0.2)
    gen.first_window(first)
    gen.first_window(second)
    assert gen.refine_window(first) is None
    _assert_same(gen.refine_window(second), WholeBodyGenerator().first_window(second))
