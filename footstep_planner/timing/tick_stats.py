# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Self-measurement of a periodic callback: work duration and period, in a ring buffer.

A timer tick records when it started and how long its work took. The period (start to
start) shows the executor's and the operating system's jitter; the work shows our own
cost. Both are kept in preallocated buffers of the last ``size`` ticks, so recording is
O(1) and allocation-free; :meth:`summary_us` (p50/p99/max) is meant for the 1 Hz
diagnostics, not the tick. Times in s, reported in us.
"""
from __future__ import annotations

import math

import numpy as np


class TickStats:
    """Ring buffers of the last ``size`` work durations and periods."""

    def __init__(self, size: int, period_s: float, late_factor: float = 1.5):
        if size < 1 or not (math.isfinite(period_s) and period_s > 0.0):
            raise ValueError(f'TickStats: size >= 1 and period_s > 0 needed, got {size}, '
                             f'{period_s}')
        self.period_s = float(period_s)
        self.late_s = late_factor * self.period_s
        self._work = np.zeros(int(size))
        self._period = np.zeros(int(size))
        self.ticks = 0
        self.periods = 0
        self.overruns = 0        # work longer than the period
        self.late_periods = 0    # start-to-start longer than late_factor periods
        self._last_start = math.nan

    def record(self, start_s: float, work_s: float) -> None:
        """Record a tick that started at ``start_s`` (monotonic s) and worked ``work_s`` s."""
        self._work[self.ticks % self._work.size] = work_s
        self.ticks += 1
        if work_s > self.period_s:
            self.overruns += 1
        if self._last_start == self._last_start:  # not NaN: a previous tick exists
            period = start_s - self._last_start
            self._period[self.periods % self._period.size] = period
            self.periods += 1
            if period > self.late_s:
                self.late_periods += 1
        self._last_start = start_s

    @staticmethod
    def _summary(buf: np.ndarray, n: int) -> dict:
        if n == 0:
            return {'p50': 0.0, 'p99': 0.0, 'max': 0.0}
        a = buf[:min(n, buf.size)] * 1e6
        p50, p99 = np.percentile(a, (50, 99))
        return {'p50': float(p50), 'p99': float(p99), 'max': float(a.max())}

    def summary_us(self) -> dict:
        """Return ``{'work': {p50, p99, max}, 'period': {...}}`` in us over the buffered ticks."""
        return {'work': self._summary(self._work, self.ticks),
                'period': self._summary(self._period, self.periods)}
