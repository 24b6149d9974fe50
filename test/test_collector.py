# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The tick's garbage-collector regime: no automatic collection, young objects once a period."""
import gc

from footstep_planner.runtime.collector import TickCollector


def test_start_turns_automatic_collection_off_and_stop_gives_it_back():
    collector = TickCollector(period_s=1.0)
    was_enabled = gc.isenabled()
    collector.start()
    try:
        assert not gc.isenabled()
        assert gc.get_freeze_count() > 0   # start-up objects are never scanned again
    finally:
        collector.stop()
    assert gc.isenabled() and gc.get_freeze_count() == 0
    if not was_enabled:
        gc.disable()


def test_young_objects_are_collected_once_per_period_after_a_tick():
    collector = TickCollector(period_s=1.0)
    collector.start()
    try:
        before = gc.get_stats()[0]['collections']
        for k in range(2500):                      # 2.5 s of 1 ms ticks
            collector.after_tick(10.0 + k * 1e-3)
        young = gc.get_stats()[0]['collections'] - before
    finally:
        collector.stop()
    assert young == 3                              # at 10.0 s, 11.0 s and 12.0 s
