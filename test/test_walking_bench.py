# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The walking benchmark walks, regenerates at landings and reports what the issue asks."""
from footstep_planner.bench import walking


def test_quick_walking_benchmark_reports_the_tick_its_regenerations_and_baselines():
    out = walking.run(quick=True)
    for key in ('walking_tick_us', 'walking_tick_regenerating_us', 'walking_generate_us',
                'walking_eq28_baseline_us', 'walking_row_baseline_us'):
        assert 0 < out[key]['median'] <= out[key]['p99'] <= out[key]['max']
    assert out['walking_tick_us']['runs'] == 2000
    # 2 s of walking at 0.8 s a step: two or three landings, each one regeneration
    assert 2 <= out['walking_tick_regenerating_us']['runs'] <= 3
    assert out['walking_preview_samples'] == 601
    # a regenerating tick does a generation and more
    assert out['walking_tick_regenerating_us']['median'] > out['walking_row_baseline_us']['median']
