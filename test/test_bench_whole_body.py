# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The whole-body benchmark section runs and reports every key of issue 4 (slow: timings)."""
from footstep_planner.bench import whole_body
import pytest


@pytest.mark.benchmark
def test_section_reports_the_issue_keys():
    result = whole_body.run(quick=True)
    for key in ('ik_frame_us', 'whole_body_5s_ms', 'whole_body_first_200ms_us',
                'ilc_iterations', 'ilc_zmp_error_mm'):
        assert key in result
    for key in ('ik_frame_us', 'whole_body_5s_ms', 'whole_body_first_200ms_us'):
        assert result[key]['median'] > 0 and result[key]['p99'] >= result[key]['median']
        assert any(k.startswith('ratio_vs_') for k in result[key])
    assert result['whole_body_plans'][0]['peak_n'] == 597.0


def test_push_state_reaches_the_trigger():
    state = whole_body.push_state((1.0, 0.0), 597.0, 0.18)
    assert state.com[0] == pytest.approx(0.03, abs=1e-3)
    assert state.com_vel[0] > 0.3 and 0.05 < state.time_s < 0.2
