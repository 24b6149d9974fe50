# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The whole body's plans: what a malformed plan is refused for, and the standing plan."""
import dataclasses

from footstep_planner.exceptions import InputError
from footstep_planner.whole_body.plans import check_plan, standing_plan
import numpy as np
import pytest


def test_the_standing_plan_passes_the_check():
    plan = standing_plan(200)
    assert check_plan(plan) == 200
    assert plan.feasible and not plan.footsteps


@pytest.mark.parametrize('field, value, words', [
    ('dt_s', 0.0, 'dt_s'),
    ('t0_s', float('nan'), 't0_s'),
    ('com_height_m', -0.6, 'com_height_m'),
])
def test_bad_timing_or_height_is_refused_by_name(field, value, words):
    plan = dataclasses.replace(standing_plan(50), **{field: value})
    with pytest.raises(InputError, match=words):
        check_plan(plan)


def test_a_non_finite_sample_or_a_wrong_shape_is_refused_by_name():
    plan = standing_plan(50)
    plan.com[17, 1] = np.inf
    with pytest.raises(InputError, match='plan.com contains non-finite'):
        check_plan(plan)
    short = dataclasses.replace(standing_plan(50), com=np.zeros((49, 2)))
    with pytest.raises(InputError, match=r'plan.com must have shape \(50, 2\), got \(49'):
        check_plan(short)


def test_anything_but_a_plan_is_refused():
    with pytest.raises(InputError, match='expected a RecoveryPlan'):
        check_plan({'dt_s': 0.005})
