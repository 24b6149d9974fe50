# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The one ZMP-correction loop: stepped a piece at a time it ends where one call ends."""
from footstep_planner.whole_body.generator import WholeBodyGenerator
from footstep_planner.whole_body.zmp_correction import CONTINUE
import numpy as np
import pytest
from wb_plans import step_plan


@pytest.fixture(scope='module')
def generator():
    gen = WholeBodyGenerator()
    gen.warm_up()
    return gen


@pytest.mark.parametrize('m, chunk', [(40, 7), (40, 40), (120, 13)])
def test_stepping_in_pieces_gives_the_one_call_result_bit_for_bit(generator, m, chunk):
    plan = step_plan()
    whole = generator.correction(plan, m)
    whole.run()
    pieces = generator.correction(plan, m)
    steps = 0
    while not pieces.step(chunk):
        steps += 1
        assert steps < 10000
    assert steps > 1                                    # it did stop between pieces
    assert pieces.stop == whole.stop != CONTINUE
    assert pieces.iterations == whole.iterations
    posed = m + 2   # the frames a window poses; the samples after them are never formed
    for name, a, b in zip(whole.work._fields, pieces.work, whole.work):
        if a.ndim == 2 and a.shape[0] == 2 and a.shape[1] > 2:   # (2, N) samples
            a, b = a[:, :posed], b[:, :posed]
        elif a.shape[0] > posed:                                 # (N, ...) frames
            a, b = a[:posed], b[:posed]
        assert np.array_equal(a, b), name
    assert pieces.error_m == whole.error_m
