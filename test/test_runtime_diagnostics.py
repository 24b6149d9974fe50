# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Diagnostics of the tick: plain figures and the /diagnostics level and message."""
import msg_adapters as ma
import pytest
from runtime_ticks import diagnostic, fresh, warmed_runtime


@pytest.fixture(scope='module')
def warm_runtime():
    return warmed_runtime()


@pytest.fixture
def runtime(warm_runtime):
    return fresh(warm_runtime)


def test_no_inputs_means_no_replan_and_an_error_diagnostic(runtime):
    res = runtime.tick(10.0)
    assert not res.replanned
    name, level, message, _ = diagnostic(res)
    assert level == ma.ERROR and 'no com_state' in message


def test_a_standing_robot_reports_ok_with_its_figures(runtime):
    from planner_samples import standing_inputs
    standing_inputs(runtime, 12.0)
    name, level, message, values = diagnostic(runtime.tick(12.0))  # the result is reused
    assert name == 'footstep_planner: tick' and level == ma.OK and message == 'ok'
    assert {'tick_p99_us', 'period_p99_us', 'sample_age_p99_ms', 'output_delay_estimate_ms',
            'input_age_com_state_s'} <= set(values)
    d = runtime.diagnostics(12.0)
    assert d['inputs_ok'] and d['input_problem'] == '' and d['plan_feasible'] is None
    assert d['input_age_s']['com_state'] == pytest.approx(0.0)
