# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner node's garbage-collector regime, shared by the node and the tick benchmark.

Sharing it makes the benchmark time the tick as the node runs it.

After start-up every object is frozen (the collector never scans it again) and automatic
collection is off, so no collector pause lands inside a tick; young objects are collected
once every ``period_s``, after a tick, outside its measured work.
"""
from __future__ import annotations

import gc


class TickCollector:
    """
    Keep collector pauses out of the tick.

    ``start()`` once the hot paths are warm, ``after_tick(now_s)`` after every tick
    (``now_s`` in s on the tick's clock), ``stop()`` to give the process its default
    collector back (a benchmark inside a process that goes on).
    """

    def __init__(self, period_s: float = 1.0):
        self.period_s = float(period_s)
        self._next_s = 0.0

    def start(self) -> None:
        gc.collect()
        gc.freeze()   # start-up objects never get scanned again
        gc.disable()  # no collector pauses in the tick; young objects collected each period

    def after_tick(self, now_s: float) -> None:
        if now_s >= self._next_s:
            self._next_s = now_s + self.period_s
            gc.collect(0)

    def stop(self) -> None:
        gc.enable()
        gc.unfreeze()
