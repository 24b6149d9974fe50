# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Timing statistics for benchmarks: medians and tail percentiles, never single runs."""
from __future__ import annotations

import time

import numpy as np


def summarize_us(samples_s) -> dict:
    """Median, p99, max and count of durations given in seconds, reported in us."""
    a = np.asarray(samples_s, dtype=np.float64) * 1e6
    return {'median': float(np.median(a)), 'p99': float(np.percentile(a, 99)),
            'max': float(a.max()), 'runs': int(a.size)}


def summarize_counts(samples) -> dict:
    """Return the median, p99, max and number of counts (ticks, items): as counted."""
    a = np.asarray(samples, dtype=np.float64)
    return {'median': float(np.median(a)), 'p99': float(np.percentile(a, 99)),
            'max': float(a.max()), 'runs': int(a.size)}


def time_calls(fn, runs: int, warmup: int = 10) -> np.ndarray:
    """Durations (s) of ``runs`` calls of ``fn()`` after ``warmup`` untimed ones."""
    for _ in range(warmup):
        fn()
    out = np.empty(runs)
    clock = time.perf_counter
    for i in range(runs):
        t0 = clock()
        fn()
        out[i] = clock() - t0
    return out
