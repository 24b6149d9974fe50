# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Measured delays of the live loop: input ages when judged, trajectory publication to use.

How old the inputs are when the planner judges them, and how long a published trajectory
takes to be followed by the bridge.

Both are measured, never assumed: an input's age is the planner's clock minus the sample's
stamp (moved onto the planner's clock by the stated ``node.clock_offset_s``); the output
delay is the bridge's echo time of a trajectory minus the time the planner published it.
Ring buffers, preallocated; summaries are for the 1 Hz diagnostics. Times in s.
"""
from __future__ import annotations

import math

import numpy as np


def stamp_key(stamp_s: float) -> int:
    """
    Return a stamp (s) as whole ns, as a message header carries it.

    It is the key that matches a trajectory with its echo.
    """
    return int(round(stamp_s * 1e9))


class DelayStats:
    """The last ``size`` delays (s): p50/p99/max for diagnostics, and the largest recent."""

    def __init__(self, size: int):
        self._buf = np.zeros(int(size))
        self.count = 0

    def record(self, delay_s: float) -> None:
        self._buf[self.count % self._buf.size] = delay_s
        self.count += 1

    def recent_max(self, n: int) -> float:
        """Return the largest of the last ``n`` delays (s); NaN before the first."""
        if self.count == 0:
            return math.nan
        k = min(n, self.count, self._buf.size)
        idx = (self.count - 1 - np.arange(k)) % self._buf.size
        return float(self._buf[idx].max())

    def summary_ms(self) -> dict:
        """Return ``{'p50', 'p99', 'max', 'n'}`` in ms over the buffer (zeros before the first)."""
        n = min(self.count, self._buf.size)
        if n == 0:
            return {'p50': 0.0, 'p99': 0.0, 'max': 0.0, 'n': 0}
        v = self._buf[:n] * 1e3
        return {'p50': float(np.percentile(v, 50)), 'p99': float(np.percentile(v, 99)),
                'max': float(v.max()), 'n': self.count}


class OutputDelay:
    """
    Publication-to-execution delay of the planner's trajectories, from the bridge's command echoes.

    Args:
        assumed_s: the delay used until echoes have measured it (s).
        window: the estimate is the largest of the last ``window`` measured delays.

    """

    def __init__(self, assumed_s: float, window: int = 20):
        self.assumed_s = float(assumed_s)
        self.window = int(window)
        self.stats = DelayStats(200)
        self._sent: dict[int, float] = {}  # stamp_key(trajectory stamp) -> published (s)

    def sent(self, trajectory_stamp_s: float, published_s: float) -> None:
        """
        Note that the first trajectory of a plan went out at ``published_s``.

        The plan is stamped ``trajectory_stamp_s``; both on the robot's clock (s).
        """
        if len(self._sent) > 32:
            self._sent.pop(next(iter(self._sent)))
        self._sent.setdefault(stamp_key(trajectory_stamp_s), published_s)

    def echoed(self, echo) -> float:
        """Take a CommandEcho; returns the delay it measured (s), NaN if unmatched."""
        published = self._sent.pop(stamp_key(echo.trajectory_stamp_s), None)
        if published is None:
            return math.nan
        delay = echo.stamp_s - published
        self.stats.record(delay)
        return delay

    @property
    def estimate_s(self) -> float:
        """Return the delay to plan with (s): the largest recent measurement, else the assumed."""
        measured = self.stats.recent_max(self.window)
        return self.assumed_s if math.isnan(measured) else max(measured, 0.0)
