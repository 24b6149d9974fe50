# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What a refactor must not change: the planner's decisions and the whole-body trajectories.

Recorded before the kernels took NamedTuples and the two correction loops became one;
they must hold to floating-point round-off (the discrete parts exactly). A change of
behaviour that is meant updates these numbers in the same commit, saying why.
"""
from footstep_planner.bench.optimizer import pushed_states
from footstep_planner.optimizer.planner import FootPlacementPlanner
from footstep_planner.whole_body.generator import standing_plan, WholeBodyGenerator
import numpy as np
import pytest
import wb_plans

# (footsteps (side, x m, y m, landing s), cost, evaluations, feasible) of pushed_states(8)
PLANNER = [
    ((('right', -0.119563539674, -0.36, 0.15), ('left', -0.511276618598, -0.218641057388, 0.45),
      ('right', -0.511276618598, -0.398641057388, 0.75)), 1184.786345007852, 79, False),
    ((('right', 0.377346290897, -0.343333333333, 1.21),
      ('left', 0.701489786923, -0.174568022564, 1.51),
      ('right', 0.701489786923, -0.354568022564, 1.81)), 73.71125635369296, 89, True),
    ((('left', -0.103500737186, 0.36, 2.15), ('right', -0.387218417927, 0.176687159135, 2.45),
      ('left', -0.387218417927, 0.356687159135, 2.75)), 94.58334364079256, 79, True),
    ((('right', 0.401521259349, -0.143333333333, 3.17),
      ('left', 0.724018464704, 0.011498772264, 3.47),
      ('right', 0.724018464704, -0.168501227736, 3.77)), 104.63534858065229, 91, True),
    ((('left', -0.406502859968, 0.16, 4.175), ('right', -0.779818757311, -0.014362899278, 4.475),
      ('left', -0.779818757311, 0.165637100722, 4.775)), 95.05801699735618, 97, True),
    ((('right', 0.111477942738, -0.31, 5.15), ('left', 0.305583459474, -0.156759923477, 5.45),
      ('right', 0.305583459474, -0.336759923477, 5.75)), 85.81853512541667, 75, True),
    ((), 1.6614150938421357, 0, True),
    ((('right', -0.21447573313, -0.36, 7.21), ('left', -0.392360129406, -0.205192680149, 7.51),
      ('right', -0.392360129406, -0.385192680149, 7.81)), 59.73488971836234, 77, True),
]

# (generator params, plan, call) -> (iterations, converged, feasible, ZMP error m,
# sum |q| rad, sum of the multi-link ZMP m, sum |qdot| rad/s)
WHOLE_BODY = {
    ('default', 'forward', 'full'): (3, False, True, 0.01585193529222076, 6136.426526377669,
                                     189.91022267589074, 2371.574404061397),
    ('default', 'backward', 'full'): (3, False, True, 0.01024530047302358, 6151.974801290844,
                                      -455.75077719879545, 1979.1439205212237),
    ('default', 'standing', 'full'): (0, True, True, 2.578874692880458e-18, 6000.260569864664,
                                      1.309225264888157e-15, 0.0),
    ('default', 'forward', 'first_window'): (4, True, True, 0.0044054298286211645,
                                             248.5044398009411, 2.899758813040671,
                                             331.5157884663891),
    ('unaligned', 'forward', 'first_window'): (4, True, True, 0.003035759839222245,
                                               249.40178955333087, 2.6159295962055467,
                                               318.6505882245029),
    ('flat', 'forward', 'full'): (3, False, True, 0.013754460299668838, 6115.593599340021,
                                  189.66181528360906, 2271.4489416308475),
}
PARAMS = {'default': {}, 'unaligned': {'whole_body.velocity_alignment_s': 0.0},
          'flat': {'whole_body.height_gain': 0.0}}


def _plans():
    return {'forward': wb_plans.step_plan(vx0=0.3), 'backward': wb_plans.step_plan(vx0=-0.2),
            'standing': standing_plan()}


def test_planner_decisions_are_pinned():
    planner = FootPlacementPlanner.from_yaml()
    states = pushed_states(len(PLANNER), planner.params['limits.nominal_width_m'])
    for state, (steps, cost, evaluations, feasible) in zip(states, PLANNER):
        plan = planner.replan(state)
        assert (plan.evaluations, plan.feasible, len(plan.footsteps)) == \
            (evaluations, feasible, len(steps))
        for got, (side, x, y, t_land) in zip(plan.footsteps, steps):
            assert got.side == side
            np.testing.assert_allclose((got.x, got.y, got.t_land_s), (x, y, t_land),
                                       rtol=0, atol=1e-11)
        assert plan.cost == pytest.approx(cost, rel=1e-11)


@pytest.mark.parametrize('key', sorted(WHOLE_BODY))
def test_whole_body_trajectories_are_pinned(key):
    params, plan_name, call = key
    jp = getattr(WholeBodyGenerator(PARAMS[params]), call)(_plans()[plan_name])
    iterations, converged, feasible, error, q_sum, zmp_sum, qd_sum = WHOLE_BODY[key]
    assert (jp.ilc_iterations, jp.converged, jp.feasible) == (iterations, converged, feasible)
    got = (jp.zmp_error_m, np.abs(jp.positions).sum(), jp.zmp_multilink.sum(),
           np.abs(jp.velocities).sum())
    np.testing.assert_allclose(got, (error, q_sum, zmp_sum, qd_sum), rtol=1e-9, atol=1e-12)
