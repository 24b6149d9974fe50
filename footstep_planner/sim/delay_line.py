# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A FIFO delay line: what goes in at ``now_s`` comes out ``delay_s`` (+ jitter) later, in order.

Why: ``SimulatedRobotLoop`` hands messages between the bridge and the planner within the
tick that produced them, but a real transport (DDS, the network, the executors' queues)
delivers them late. Putting each stream through a ``DelayLine`` lets the deterministic
simulated loop test the planner against that latency. One line models one stream (one
topic, one reliable, in-order connection): items never overtake each other, so a jittered
item that would be due before its predecessor is held back to the predecessor's due time,
as an in-order transport does (head-of-line blocking).

Times are seconds on the caller's clock. The caller polls with :meth:`pop_due` (the
simulated loop does so every tick); an item comes out at the first poll at or after its
due time. Due times and tick times are sums of floats, which round differently (by up to
~0.2 us on an epoch-based clock near 1.7e9 s), so an item counts as due from
``tolerance_s`` (default 1 us, a thousandth of a 1 ms tick) before its due time: a 10 ms
delay on a 1 ms clock is then exactly 10 ticks, not 11 when rounding puts the tick early.
"""
from __future__ import annotations

from collections import deque
import math

import numpy as np

#: default tolerance (s): an item is due when ``now_s >= due_s - tolerance_s``
DUE_TOLERANCE_S = 1e-6


class DelayLine:
    """
    FIFO of ``(due_s, item)``: each item comes out a delay after it was put, in order.

    Each item is due ``delay_s`` plus a uniform random ``[0, jitter_s]`` (s) after it was
    put, and never before the item put before it.

    Args:
        delay_s: fixed latency (s), >= 0.
        jitter_s: extra latency drawn per item, uniform in ``[0, jitter_s]`` (s), >= 0.
        rng: the ``numpy.random.Generator`` drawing the jitter, or a seed for one; the
            default seed 0 keeps runs reproducible. Unused when ``jitter_s`` is 0.
        tolerance_s: how early (s) an item may come out, for float rounding of the clock.

    """

    def __init__(self, delay_s: float = 0.0, jitter_s: float = 0.0, rng=None,
                 tolerance_s: float = DUE_TOLERANCE_S):
        for name, value in (('delay_s', delay_s), ('jitter_s', jitter_s),
                            ('tolerance_s', tolerance_s)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'DelayLine: {name} must be finite and >= 0, got {value!r}')
        self.delay_s = float(delay_s)
        self.jitter_s = float(jitter_s)
        self.tolerance_s = float(tolerance_s)
        self._rng = rng if isinstance(rng, np.random.Generator) else \
            np.random.default_rng(0 if rng is None else rng)
        self._queue: deque = deque()
        self._last_due_s = -math.inf

    def put(self, item, now_s: float) -> float:
        """Send ``item`` at ``now_s`` (s); returns its due time (s)."""
        due_s = now_s + self.delay_s
        if self.jitter_s > 0.0:
            due_s += float(self._rng.uniform(0.0, self.jitter_s))
        if due_s < self._last_due_s:  # in order: it waits for the one ahead of it
            due_s = self._last_due_s
        self._last_due_s = due_s
        self._queue.append((due_s, item))
        return due_s

    def pop_due(self, now_s: float) -> list:
        """Take out ``[(due_s, item)]`` of every item due at ``now_s`` (s), oldest first."""
        queue, horizon_s = self._queue, now_s + self.tolerance_s
        if not queue or queue[0][0] > horizon_s:
            return []
        out = []
        while queue and queue[0][0] <= horizon_s:
            out.append(queue.popleft())
        return out

    @property
    def next_due_s(self) -> float:
        """Due time (s) of the oldest item in flight; ``inf`` when empty."""
        return self._queue[0][0] if self._queue else math.inf

    def __len__(self) -> int:
        """Return the number of items in flight."""
        return len(self._queue)

    def clear(self) -> None:
        """Drop everything in flight (a lost connection)."""
        self._queue.clear()
        self._last_due_s = -math.inf
