# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The one error type of the message adapters.

A message that is non-finite, malformed or inconsistent with what the receiver expects
raises :class:`AdapterError`. It subclasses ``footstep_planner.exceptions.InputError`` (a
``ValueError``), so a node can catch every bad-input case with one ``except`` and count it,
while the message says exactly which field was wrong and why.
"""
from __future__ import annotations

from footstep_planner.exceptions import InputError
import numpy as np


class AdapterError(InputError):
    """A ROS message (or one of our types bound for a message) cannot be converted."""


def require_finite(what: str, values) -> np.ndarray:
    """
    Return ``values`` as a new float64 array, checked finite.

    The array is never a view of message storage, so callers may keep it.

    Raises:
        AdapterError: an entry is NaN or Inf; the message names ``what``.

    """
    arr = np.array(values, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        bad = np.flatnonzero(~np.isfinite(arr.ravel()))
        raise AdapterError(f'{what}: non-finite value(s) at flat index {bad[:5].tolist()}')
    return arr


def require_shape(what: str, arr: np.ndarray, shape: tuple) -> np.ndarray:
    """
    Return ``arr`` if its shape matches ``shape`` (None entries match any size).

    Raises:
        AdapterError: another shape; the message names ``what``.

    """
    if arr.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, arr.shape)):
        raise AdapterError(f'{what}: expected shape {shape}, got {arr.shape}')
    return arr
