# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters.stamps: float seconds <-> builtin_interfaces Time/Duration."""
import math

from builtin_interfaces.msg import Time
from hypothesis import given
from hypothesis import strategies as st
from msg_adapters import AdapterError, duration_to_s, s_to_duration, s_to_time, time_to_s
from msg_adapters.stamps import fill_stamp
import pytest

seconds = st.floats(min_value=-2.0e9, max_value=2.0e9, allow_nan=False)


@given(seconds)
def test_time_round_trip_within_a_nanosecond(t_s):
    msg = s_to_time(t_s)
    assert 0 <= msg.nanosec < 1_000_000_000
    # float seconds near 2e9 resolve ~0.24 us; the message resolves 1 ns
    assert time_to_s(msg) == pytest.approx(t_s, abs=1e-9 + abs(t_s) * 1e-15)


@given(seconds)
def test_duration_round_trip(d_s):
    assert duration_to_s(s_to_duration(d_s)) == pytest.approx(d_s, abs=1e-9 + abs(d_s) * 1e-15)


def test_negative_time_keeps_nanosec_positive():
    msg = s_to_time(-1.25)
    assert (msg.sec, msg.nanosec) == (-2, 750_000_000)


def test_rounding_carries_into_seconds():
    msg = s_to_time(1.9999999999)
    assert (msg.sec, msg.nanosec) == (2, 0)


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf, 3.0e9, -3.0e9])
def test_unrepresentable_times_are_refused(bad):
    with pytest.raises(AdapterError):
        s_to_time(bad)
    with pytest.raises(AdapterError):
        s_to_duration(bad)


def test_fill_stamp_writes_in_place():
    msg = Time()
    fill_stamp(msg, 3.5)
    assert (msg.sec, msg.nanosec) == (3, 500_000_000)
