"""The incremental full-horizon job: same result as one call, in many small pieces."""
import numpy as np
import pytest

import wb_plans
from footstep_planner.whole_body import WholeBodyGenerator, standing_plan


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
