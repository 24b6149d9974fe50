# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Our compiled DIRECT reaches scipy.optimize.direct's minima (Jones 1993 test set, our cost)."""
# objectives.py holds the test functions, so its own test lives here too (DIRECT's inputs)
from footstep_planner.optimizer import objectives as ob
from footstep_planner.optimizer.cost import evaluate
from footstep_planner.optimizer.direct import DirectWorkspace
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
import numpy as np
import pytest
from scipy.optimize import direct

NAMES = {ob.BRANIN: 'branin', ob.GOLDSTEIN_PRICE: 'goldstein_price',
         ob.SIX_HUMP_CAMEL: 'six_hump_camel', ob.HARTMANN3: 'hartmann3'}
CASES = [(kind, bounds, f_star) for kind, (bounds, f_star) in ob.TEST_FUNCTIONS.items()]


def _fun(kind):
    return getattr(ob, NAMES[kind])


@pytest.mark.parametrize('kind, bounds, f_star', CASES, ids=[NAMES[c[0]] for c in CASES])
def test_standard_functions_reach_scipy_and_known_minimum(kind, bounds, f_star):
    data = np.zeros(1)
    fun = _fun(kind)
    lo, hi = np.array(bounds).T.copy()
    ws = DirectWorkspace(len(bounds), 600)
    x, f, count, it = ws.minimize(kind, data, lo, hi, max_iterations=200, eps=1e-4)
    ref = direct(fun, bounds, maxfun=600, maxiter=200, locally_biased=False)
    assert count <= 600
    assert f == pytest.approx(fun(x))
    assert abs(f - f_star) <= 1e-3 * max(1.0, abs(f_star))
    assert abs(ref.fun - f_star) <= 1e-3 * max(1.0, abs(f_star))
    assert f <= ref.fun + 1e-3 * max(1.0, abs(f_star))
    assert np.all(x >= lo) and np.all(x <= hi)


def test_budget_and_determinism():
    data = np.zeros(1)
    lo, hi = np.array([-5.0, 0.0]), np.array([10.0, 15.0])
    ws = DirectWorkspace(2, 175)
    first = ws.minimize(ob.BRANIN, data, lo, hi, max_iterations=1000)
    for _ in range(3):
        again = ws.minimize(ob.BRANIN, data, lo, hi, max_iterations=1000)
        assert again[1] == first[1] and again[2] == first[2]
        np.testing.assert_array_equal(again[0], first[0])
    assert first[2] <= 175
    few = ws.minimize(ob.BRANIN, data, lo, hi, max_iterations=2)
    assert few[3] == 2 and few[2] < first[2]


def test_first_division_samples_the_thirds():
    # one iteration from the centre samples c +- 1/3 of the box along every side
    data = np.zeros(1)
    ws = DirectWorkspace(3, 50)
    ws.minimize(ob.HARTMANN3, data, np.zeros(3), np.ones(3), max_iterations=1)
    pts = ws.buffers.centres[:7]
    expected = [[0.5] * 3]
    for i in range(3):
        for s in (1, -1):
            c = [0.5] * 3
            c[i] += s / 3
            expected.append(c)
    np.testing.assert_allclose(sorted(map(tuple, pts)), sorted(map(tuple, expected)))


@pytest.mark.parametrize('vel', [(0.5, 0.05), (0.9, -0.2), (-0.6, 0.3), (0.1, 0.7),
                                 (1.3, 0.0)])
def test_our_cost_within_one_percent_of_scipy(vel):
    planner = FootPlacementPlanner()
    w = planner.params['limits.nominal_width_m']
    s, side, origin, lo, hi = planner.prepare(PlannerState(
        zmp=(0, 0), com=(0.03, 0.0), com_vel=vel, left_sole=(0, w / 2),
        right_sole=(0, -w / 2), time_s=0.0))
    z, f, count = planner.optimize(lo, hi)
    prob = planner.problem
    ref = direct(lambda v: evaluate(v, prob), list(zip(lo, hi)),
                 maxfun=planner.max_evaluations, maxiter=planner.max_iterations,
                 locally_biased=False)
    assert f <= ref.fun * 1.01 + 1e-9
    assert count <= planner.max_evaluations


def test_polish_refines_the_incumbent_within_the_budget():
    data = np.zeros(1)
    lo, hi = np.zeros(3), np.ones(3)
    ws = DirectWorkspace(3, 200)
    base = ws.minimize(ob.HARTMANN3, data, lo, hi, max_iterations=6)
    polished = ws.minimize(ob.HARTMANN3, data, lo, hi, max_iterations=6, polish=3)
    assert polished[1] <= base[1] and base[2] < polished[2] <= base[2] + 3 * 6
    tight = ws.minimize(ob.HARTMANN3, data, lo, hi, max_iterations=6, polish=50,
                        max_evaluations=base[2] + 7)
    assert tight[2] <= base[2] + 7
