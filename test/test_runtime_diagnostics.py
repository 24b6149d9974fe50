# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Diagnostics of the tick: plain figures and the /diagnostics level and message."""
import math

from footstep_planner.types import CommandEcho, ECHO_PROBE
import msg_adapters as ma
from planner_samples import standing_inputs
import pytest
from runtime_ticks import diagnostic, echo_probes


def test_no_inputs_means_no_replan_and_an_error_diagnostic(runtime):
    res = runtime.tick(10.0)
    assert not res.replanned
    name, level, message, _ = diagnostic(res)
    assert level == ma.ERROR and 'no com_state' in message


def test_a_standing_robot_reports_ok_with_its_figures(runtime):
    from planner_samples import standing_inputs
    standing_inputs(runtime, 12.0)
    name, level, message, values = diagnostic(runtime.tick(12.0))  # the result is reused
    # a tick that really overran (a loaded machine) is reported as such, and only then
    overran = runtime.diagnostics(12.0)['overruns'] > 0
    assert name == 'footstep_planner: tick'
    assert (level, message) == (ma.OK, 'ok') or (overran and level == ma.WARN
                                                 and 'tick overruns' in message), message
    assert {'tick_p99_us', 'period_p99_us', 'sample_age_p99_ms', 'output_delay_estimate_ms',
            'input_age_com_state_s'} <= set(values)
    d = runtime.diagnostics(12.0)
    assert d['inputs_ok'] and d['input_problem'] == '' and d['plan_feasible'] is None
    assert d['input_age_s']['com_state'] == pytest.approx(0.0)


def test_diagnostics_report_the_measured_delay_and_its_source(runtime):
    for k in range(201):
        t = 22.0 + k * 1e-3
        standing_inputs(runtime, t)
        echo_probes(runtime, runtime.tick(t), 0.020)
    runtime._next_diag_s = -math.inf
    standing_inputs(runtime, 22.25)
    _, level, message, values = diagnostic(runtime.tick(22.25))
    assert level != ma.ERROR and 'echo' not in message and 'probe' not in message, message
    assert values['output_delay_source'] == 'probe'
    assert values['output_delay_probe_p50_ms'] == '20.00'
    assert values['output_delay_probe_p99_ms'] == '20.00'
    assert values['output_delay_estimate_ms'] == '20.00' and values['probes_sent'] == '3'
    assert values['probes_before_connection'] == '1'   # the first one


@pytest.mark.parametrize('echo, words', [
    (CommandEcho(24.5, 24.3, ECHO_PROBE), 'unknown output probe'),
    (CommandEcho(float('nan'), 24.0, ECHO_PROBE), 'non-finite'),
    (CommandEcho(23.99, 24.0, ECHO_PROBE), 'node.clock_offset_s'),
])
def test_bad_echoes_are_refused_with_a_warning_and_never_break_the_tick(runtime, echo, words):
    standing_inputs(runtime, 24.0)
    runtime.tick(24.0)                                    # sends the probe stamped 24.0
    runtime.on_input('command_echo', echo, 24.001)
    runtime._next_diag_s = -math.inf
    standing_inputs(runtime, 24.001)
    _, level, message, values = diagnostic(runtime.tick(24.001))
    assert level == ma.WARN and 'echoes refused' in message and words in message
    assert words in values['last_echo_refusal'] and values['output_delay_source'] == 'assumed'
    assert runtime.output_delay.estimate_s == runtime.params['node.output_delay_s']


def test_unanswered_probes_warn_that_the_delay_is_assumed(runtime):
    for k in range(1200):
        t = 26.0 + k * 1e-3
        standing_inputs(runtime, t)
        runtime.tick(t)
    runtime._next_diag_s = -math.inf
    standing_inputs(runtime, 27.2)
    _, level, message, _ = diagnostic(runtime.tick(27.2))
    assert level == ma.WARN and 'output probes unanswered' in message
