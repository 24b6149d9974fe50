# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Filling message fields from numpy arrays, shared by the adapters that build messages."""
from __future__ import annotations

import array

import numpy as np


def set_xyz(vec, values) -> None:
    """Set ``vec.x, vec.y, vec.z`` (a geometry_msgs Vector3/Point) from ``values[:3]``."""
    vec.x, vec.y, vec.z = float(values[0]), float(values[1]), float(values[2])


def doubles(values) -> array.array:
    """
    Return ``values`` flattened as an ``array('d')``, for a float64[] message field.

    rclpy takes such an array without checking it element by element (a list of floats is
    checked one by one).
    """
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out
