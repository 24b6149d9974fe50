# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner's input topics as messages: their types, converters and a decoder from bytes.

The decoder takes serialised bytes (what a polled subscription or a bag gives) to our
sample types.

The node and the bag replay both read their inputs through this table, so a live sample and
a replayed one are decoded by the same code: the fast CDR readers of
:mod:`msg_adapters.cdr_inputs` where they apply, else ``rclpy`` deserialisation and the
message adapter, with the same results and the same ``AdapterError`` texts.
"""
from __future__ import annotations

from typing import Any, Callable

from geometry_msgs.msg import PointStamped, WrenchStamped
from msg_adapters import inputs
from msg_adapters.cdr_inputs import cdr_reader_for
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState, TimeReference

#: role -> (message type, converter to our types); the five the planner needs
REQUIRED_INPUTS: dict[str, tuple[Any, Callable[[Any], Any]]] = {
    'com_state': (Odometry, inputs.odometry_to_com_state),
    'zmp': (PointStamped, inputs.point_to_zmp),
    'lfsensor': (WrenchStamped, inputs.wrench_to_sample),
    'rfsensor': (WrenchStamped, inputs.wrench_to_sample),
    'joint_states': (JointState, inputs.joint_state_to_sample),
}
#: inputs used when present: the bridge's echo of the trajectory it follows
OPTIONAL_INPUTS: dict[str, tuple[Any, Callable[[Any], Any]]] = {
    'command_echo': (TimeReference, inputs.time_reference_to_echo),
}
PLANNER_INPUTS = {**REQUIRED_INPUTS, **OPTIONAL_INPUTS}


class InputDecoder:
    """
    Decode the serialised CDR bytes of one input role to our sample type.

    Calling it raises ``AdapterError`` on bad content, as the message adapter does.

    Args:
        role: a key of ``PLANNER_INPUTS``.

    """

    def __init__(self, role: str) -> None:
        self.msg_type, self.convert = PLANNER_INPUTS[role]
        self._fast = cdr_reader_for(self.convert)

    def __call__(self, data: bytes):
        if self._fast is not None:
            sample = self._fast(data)
            if sample is not None:
                return sample
        from rclpy.serialization import deserialize_message
        return self.convert(deserialize_message(data, self.msg_type))
