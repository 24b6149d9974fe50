# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The MuJoCo driver's benchmark section runs and reports its figures (smoke test)."""
from footstep_planner.bench import mujoco as bench


def test_the_quick_benchmark_reports_every_figure():
    out = bench.run(quick=True)['mujoco']
    for key in ('mj_step_us', 'driver_step_us', 'sensors_us', 'estimator_us'):
        assert out[key]['runs'] == 300 and out[key]['median'] > 0.0
    assert out['driver_step_ratio_vs_mj_step'] > 1.0
    assert out['stood']
