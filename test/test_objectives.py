# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""DIRECT's objectives: the test set at its published minimisers, and the dispatch."""
from footstep_planner.optimizer import objectives as ob
from footstep_planner.optimizer.cost import evaluate
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
import numpy as np
import pytest


@pytest.mark.parametrize('kind, x_star', [
    (ob.BRANIN, (np.pi, 2.275)), (ob.BRANIN, (-np.pi, 12.275)),
    (ob.GOLDSTEIN_PRICE, (0.0, -1.0)), (ob.SIX_HUMP_CAMEL, (0.0898, -0.7126)),
    (ob.HARTMANN3, (0.114614, 0.555649, 0.852547))])
def test_known_minima(kind, x_star):
    bounds, f_star = ob.TEST_FUNCTIONS[kind]
    x = np.asarray(x_star, dtype=float)
    assert ob.objective(kind, x, np.zeros(1)) == pytest.approx(f_star, abs=1e-4)
    # and it is a local minimum: nearby points are not lower
    rng = np.random.default_rng(0)
    for _ in range(20):
        y = x + 1e-3 * rng.standard_normal(x.size)
        assert ob.objective(kind, y, np.zeros(1)) >= f_star - 1e-4


def test_placement_dispatches_to_the_cost():
    planner = FootPlacementPlanner()
    s, side, origin, lo, hi = planner.prepare(PlannerState(
        zmp=(0, 0), com=(0, 0), com_vel=(0.6, 0.1), left_sole=(0, 0.09),
        right_sole=(0, -0.09), time_s=0.0))
    z = 0.5 * (lo + hi)
    assert ob.objective(ob.PLACEMENT, z, planner.problem) == evaluate(z, planner.problem)
