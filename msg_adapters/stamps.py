# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Conversions between ROS time messages and float seconds.

``builtin_interfaces/Time`` and ``Duration`` hold ``sec`` (int32) and ``nanosec`` (uint32,
always in [0, 1e9)); a negative time is ``sec < 0`` with a positive ``nanosec``. We carry
time as float seconds everywhere (resolution ~0.2 us at 1e9 s, ample for a 1 ms tick).
"""
from __future__ import annotations

import math

from builtin_interfaces.msg import Duration, Time
from msg_adapters.errors import AdapterError

_INT32_MIN = -(2 ** 31)
_INT32_MAX = 2 ** 31 - 1
_NS_PER_S = 1_000_000_000


def _split_ns(t_s: float, what: str) -> tuple:
    if not math.isfinite(t_s):
        raise AdapterError(f'{what}: non-finite time {t_s}')
    total_ns = round(t_s * 1e9)
    sec, nanosec = divmod(total_ns, _NS_PER_S)  # floor division keeps nanosec >= 0
    if not _INT32_MIN <= sec <= _INT32_MAX:
        raise AdapterError(f'{what}: {t_s} s does not fit an int32 seconds field')
    return sec, nanosec


def time_to_s(msg: Time) -> float:
    """Return the seconds (s) of a ``builtin_interfaces/Time`` (or a ``Header.stamp``)."""
    return msg.sec + msg.nanosec * 1e-9


def s_to_time(t_s: float) -> Time:
    """
    Return the ``builtin_interfaces/Time`` of ``t_s`` seconds, rounded to the nanosecond.

    Raises:
        AdapterError: ``t_s`` not finite, or beyond an int32 of seconds.

    """
    sec, nanosec = _split_ns(float(t_s), 'stamp')
    return Time(sec=sec, nanosec=nanosec)


def duration_to_s(msg: Duration) -> float:
    """Return the seconds (s) of a ``builtin_interfaces/Duration``."""
    return msg.sec + msg.nanosec * 1e-9


def s_to_duration(d_s: float) -> Duration:
    """
    Return the ``builtin_interfaces/Duration`` of ``d_s`` seconds, rounded to the nanosecond.

    Raises:
        AdapterError: ``d_s`` not finite, or beyond an int32 of seconds.

    """
    sec, nanosec = _split_ns(float(d_s), 'duration')
    return Duration(sec=sec, nanosec=nanosec)


def fill_stamp(msg_time, t_s: float) -> None:
    """
    Write ``t_s`` (s) into an existing Time/Duration message in place (no allocation).

    Raises:
        AdapterError: ``t_s`` not finite, or beyond an int32 of seconds.

    """
    sec, nanosec = _split_ns(float(t_s), 'stamp')
    msg_time.sec = sec
    msg_time.nanosec = nanosec
