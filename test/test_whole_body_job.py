# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The incremental full-horizon job: same result as one call, in many small pieces."""
from footstep_planner.whole_body.generator import standing_plan, WholeBodyGenerator
import numpy as np
import pytest
import wb_plans


@pytest.fixture(scope='module')
def gen():
    g = WholeBodyGenerator()
    g.warm_up()
    return g


def _unreachable():
    plan = standing_plan()
    plan.right_sole[300:, 0] += 0.6
    return plan


@pytest.mark.parametrize('plan', [wb_plans.step_plan(vx0=0.3), wb_plans.step_plan(vx0=-0.2),
                                  standing_plan(), _unreachable()],
                         ids=['forward', 'backward', 'standing', 'unreachable'])
def test_job_equals_one_call(gen, plan):
    full = gen.full(plan)
    job = gen.job(plan)
    assert job.step(0.0) is False and job.pieces == 1     # a zero budget still does a piece
    while not job.step(2.5e-4):
        pass
    got = job.result
    assert job.done and job.step(1.0) is True
    assert (got.ilc_iterations, got.converged, got.feasible, got.reason) == \
        (full.ilc_iterations, full.converged, full.feasible, full.reason)
    np.testing.assert_array_equal(got.positions, full.positions)
    np.testing.assert_array_equal(got.zmp_multilink, full.zmp_multilink)


def _kick():
    plan = standing_plan()
    plan.left_sole[300, 2] = 0.05               # needs the floor to pull (test_whole_body)
    return plan


@pytest.mark.parametrize('params, plan, text', [
    ({'whole_body.zmp_tolerance_m': 0.03}, wb_plans.step_plan(vx0=0.3), None),
    ({}, wb_plans.step_plan(vx0=0.3), 'at the offset'),
    ({'whole_body.ilc_gain': 1.5, 'whole_body.zmp_tolerance_m': 1e-5,
      'whole_body.max_iterations': 10}, wb_plans.step_plan(vx0=0.3), 'error grew'),
    ({'whole_body.stall_ratio': 0.1, 'whole_body.zmp_tolerance_m': 1e-5},
     wb_plans.step_plan(vx0=0.3), 'stalled'),
    ({'whole_body.max_iterations': 1, 'whole_body.zmp_tolerance_m': 1e-5,
      'whole_body.stall_ratio': 1.0}, wb_plans.step_plan(vx0=0.3), 'iteration cap'),
    ({}, _kick(), 'floor to pull'),
], ids=['converged', 'at-offset', 'diverged', 'stalled', 'cap', 'floor-pull'])
def test_job_equals_one_call_on_every_stop(params, plan, text):
    """Both loops take the one decision (zmp_correction.stop_code) on every path."""
    gen = WholeBodyGenerator(params)
    full, got = gen.full(plan), gen.job(plan).run()
    if text is None:
        assert full.converged
    else:
        assert text in full.reason, full.reason
    assert (got.ilc_iterations, got.converged, got.feasible, got.reason) == \
        (full.ilc_iterations, full.converged, full.feasible, full.reason)
    np.testing.assert_array_equal(got.positions, full.positions)
    np.testing.assert_array_equal(got.zmp_multilink, full.zmp_multilink)


def test_pieces_are_chunks_of_frames(gen):
    plan = wb_plans.step_plan(vx0=0.2)
    job = gen.job(plan)
    result = job.run()
    chunks = -(-1000 // gen.params['whole_body.chunk_frames'])
    evaluations = result.ilc_iterations + 1
    # set-up, then per evaluation: COM, the chunks, the check
    assert job.pieces == 1 + evaluations * (chunks + 2)


def test_smaller_chunks_give_the_same_answer():
    plan = wb_plans.step_plan(vx0=0.2)
    a = WholeBodyGenerator({'whole_body.chunk_frames': 7}).job(plan).run()
    b = WholeBodyGenerator().full(plan)
    np.testing.assert_array_equal(a.positions, b.positions)
