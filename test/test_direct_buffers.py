# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""DIRECT's buffers: sized for the budget, one search's worth, typed for the kernel."""
from footstep_planner.optimizer.direct_buffers import allocate_buffers, MAX_LEVEL
import numpy as np
import pytest


@pytest.mark.parametrize('n_dims, budget', [(3, 200), (2, 10)])
def test_buffers_hold_every_rectangle_of_a_budget(n_dims, budget):
    b = allocate_buffers(n_dims, budget)
    m = b.centres.shape[0]
    assert m >= budget + 2 * n_dims - 1          # the last division may overshoot
    assert b.centres.shape == b.levels.shape == (m, n_dims)
    assert b.fvals.shape == b.tsum.shape == (m,)
    assert b.size_best.shape[0] > n_dims * MAX_LEVEL
    assert b.third.shape == (MAX_LEVEL + 2,)
    for name in ('levels', 'tsum', 'size_idx', 'selected', 'order', 'perm'):
        assert getattr(b, name).dtype == np.int64, name
    assert all(not np.any(a) for a in b)           # zeroed
