# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Node health as ``diagnostic_msgs/DiagnosticArray`` (the ``/diagnostics`` topic).

Nodes describe their state as plain tuples ``(name, level, message, {key: value})`` and
never touch the message types. ``level`` is one of :data:`OK`, :data:`WARN`, :data:`ERROR`,
:data:`STALE` (ints, the values of ``DiagnosticStatus``). Values become strings the way
``rqt_robot_monitor`` and Foxglove show them best: floats with 6 significant digits, bools as
``true``/``false``, anything else with ``str``. A non-finite float is shown as ``nan``/``inf``
on purpose: diagnostics must report a bad figure, not hide it.
"""
from __future__ import annotations

import math
from numbers import Integral, Real

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from msg_adapters.errors import AdapterError
from msg_adapters.stamps import fill_stamp, time_to_s
import numpy as np

OK = 0
WARN = 1
ERROR = 2
STALE = 3
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR', STALE: 'STALE'}
_LEVEL_BYTES = {level: bytes([level]) for level in LEVEL_NAMES}


def format_value(value) -> str:
    """Return the string shown for one diagnostic value."""
    if isinstance(value, (bool, np.bool_)):
        return 'true' if value else 'false'
    if isinstance(value, Integral):
        return str(int(value))
    if isinstance(value, Real):
        v = float(value)
        return f'{v:.6g}' if math.isfinite(v) else str(v)
    return str(value)


def diagnostics_to_msg(now_s: float, statuses, hardware_id: str = '') -> DiagnosticArray:
    """
    Build a DiagnosticArray stamped ``now_s`` (s) from ``(name, level, message, values)``.

    Args:
        now_s: the header stamp (s).
        statuses: ``(name, level, message, {key: value})`` tuples, one a status.
        hardware_id: every status's ``hardware_id``.

    Raises:
        AdapterError: an unknown level or a malformed entry (a programming error in the
            caller, reported clearly rather than published wrong).

    """
    msg = DiagnosticArray()
    fill_stamp(msg.header.stamp, now_s)
    out = []
    for entry in statuses:
        try:
            name, level, message, values = entry
        except (TypeError, ValueError) as exc:
            raise AdapterError(f'diagnostics: entry {entry!r} is not (name, level, message, '
                               'values)') from exc
        if level not in _LEVEL_BYTES:
            raise AdapterError(f"diagnostics '{name}': level {level!r} is not one of "
                               f'{sorted(LEVEL_NAMES)}')
        st = DiagnosticStatus()
        st.name = str(name)
        st.level = _LEVEL_BYTES[level]
        st.message = str(message)
        st.hardware_id = hardware_id
        st.values = [KeyValue(key=str(k), value=format_value(v)) for k, v in values.items()]
        out.append(st)
    msg.status = out
    return msg


def diagnostics_from_msg(msg: DiagnosticArray) -> tuple:
    """
    Read a DiagnosticArray.

    Returns:
        ``(stamp_s, [(name, level, message, {key: value_str})])``.

    """
    statuses = []
    for st in msg.status:
        level = st.level[0] if isinstance(st.level, (bytes, bytearray)) else int(st.level)
        statuses.append((st.name, level, st.message, {kv.key: kv.value for kv in st.values}))
    return time_to_s(msg.header.stamp), statuses


def worst_level(statuses) -> int:
    """Return the most severe level among ``(name, level, ...)`` entries (OK for none)."""
    return max((entry[1] for entry in statuses), default=OK)
