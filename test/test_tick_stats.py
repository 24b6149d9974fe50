# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""TickStats: ring-buffer statistics of work and period."""
from footstep_planner.timing.tick_stats import TickStats
import numpy as np
import pytest


def test_percentiles_match_numpy_over_the_kept_window():
    rng = np.random.default_rng(1)
    work = rng.uniform(1e-5, 2e-3, 500)
    periods = rng.uniform(5e-4, 3e-3, 499)
    starts = np.concatenate([[0.0], np.cumsum(periods)])
    s = TickStats(size=300, period_s=1e-3)
    for t, w in zip(starts, work):
        s.record(t, w)
    out = s.summary_us()
    kept_work = work[200:]  # the last 300, in ring order (order does not matter)
    assert out['work']['p50'] == pytest.approx(np.percentile(kept_work, 50) * 1e6)
    assert out['work']['p99'] == pytest.approx(np.percentile(kept_work, 99) * 1e6)
    assert out['work']['max'] == pytest.approx(kept_work.max() * 1e6)
    assert out['period']['max'] == pytest.approx(periods[-300:].max() * 1e6)
    assert s.overruns == int((work > 1e-3).sum())
    assert s.late_periods == int((periods > 1.5e-3).sum())
    assert s.ticks == 500 and s.periods == 499


def test_empty_and_invalid():
    assert TickStats(10, 1e-3).summary_us()['work'] == {'p50': 0.0, 'p99': 0.0, 'max': 0.0}
    with pytest.raises(ValueError):
        TickStats(0, 1e-3)
