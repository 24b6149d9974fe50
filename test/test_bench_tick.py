# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The tick benchmark runs the node's own PlannerRuntime and reports what the issue asks."""
from footstep_planner.bench import tick


def test_quick_tick_benchmark_reports_steady_and_trigger_ticks():
    out = tick.run(quick=True)
    for key in ('tick_steady_us', 'tick_trigger_us', 'tick_trigger_replan_only_us'):
        assert 0 < out[key]['median'] <= out[key]['p99'] <= out[key]['max']
    assert out['tick_steady_us']['runs'] == 500 and out['tick_trigger_us']['runs'] == 30
    # a trigger tick does the replan and more (whole-body window, message)
    assert out['tick_trigger_ratio_vs_replan'] > 1.0
    stages = out['tick_trigger_stages_median_us']
    for name in ('prediction', 'replan', 'first_window', 'message', 'refine_next_tick'):
        assert stages[name] > 0.0
    assert stages['sum'] == sum(stages[k] for k in ('prediction', 'replan', 'first_window',
                                                    'message'))
    assert out['tick_steady_median_us'] == out['tick_steady_us']['median']
    assert out['tick_trigger_without_retry_us']['runs'] == 30 - out['tick_trigger_retried']
    # every stage-tick of the pipeline, the worst of them per trigger, the latency
    ticks = out['tick_trigger_stage_ticks_us']
    assert ticks['decision']['runs'] == ticks['first window']['runs'] == 30
    assert ticks['refinement']['runs'] + ticks.get('after', {'runs': 0})['runs'] == 30
    worst = out['tick_trigger_us']
    pipeline = [name for name in ticks if name not in ('refinement', 'after')]
    assert worst['max'] >= max(ticks[name]['max'] for name in pipeline)
    latency = out['tick_trigger_latency_ticks']
    assert latency['runs'] == 30 and latency['median'] >= 1
    assert out['tick_trigger_latency_us']['median'] >= 1000 * latency['median']
