# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters.diagnostics: status tuples <-> DiagnosticArray."""
import math

from diagnostic_msgs.msg import DiagnosticStatus
from hypothesis import given
from hypothesis import strategies as st
import msg_adapters as ma
import numpy as np
import pytest


def test_levels_are_the_message_constants():
    assert [bytes([x]) for x in (ma.OK, ma.WARN, ma.ERROR, ma.STALE)] == [
        DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR,
        DiagnosticStatus.STALE]


def test_round_trip_with_formatted_values():
    statuses = [('hrp3l_bridge: tick', ma.OK, 'fine', {'p99_us': 123.456789, 'overruns': 3,
                                                       'armed': True, 'mode': 'hold'}),
                ('hrp3l_bridge: watchdog', ma.ERROR, 'no command for 0.5 s', {})]
    msg = ma.diagnostics_to_msg(12.25, statuses, hardware_id='hrp3l')
    stamp, back = ma.diagnostics_from_msg(msg)
    assert stamp == 12.25
    assert back[0] == ('hrp3l_bridge: tick', ma.OK, 'fine',
                       {'p99_us': '123.457', 'overruns': '3', 'armed': 'true', 'mode': 'hold'})
    assert back[1][:3] == ('hrp3l_bridge: watchdog', ma.ERROR, 'no command for 0.5 s')
    assert msg.status[0].hardware_id == 'hrp3l'
    assert ma.worst_level(back) == ma.ERROR and ma.worst_level([]) == ma.OK


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_float_formatting_is_readable_and_never_hides_bad_numbers(v):
    s = ma.format_value(v)
    if math.isfinite(v):
        assert float(s) == pytest.approx(v, rel=1e-5, abs=0)
    else:
        assert s in ('nan', 'inf', '-inf')


def test_numpy_scalars_are_formatted_like_python_ones():
    assert ma.format_value(np.int64(7)) == '7'
    assert ma.format_value(np.float64(0.5)) == '0.5'
    assert ma.format_value(np.bool_(True)) == 'true'


@pytest.mark.parametrize('bad', [[('x', 7, 'm', {})], [('x', ma.OK, 'm')], [None]])
def test_malformed_entries_are_refused(bad):
    with pytest.raises(ma.AdapterError):
        ma.diagnostics_to_msg(0.0, bad)
