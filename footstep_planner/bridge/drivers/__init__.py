# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Motor drivers behind the hardware bridge: the interface, the simulated robot, real ones.

``make_driver(name, **params)`` picks one by the bridge's ``driver`` parameter.
"""
from __future__ import annotations

from footstep_planner.bridge.drivers.base import DriverError, DriverUnavailableError, MotorDriver

DRIVERS = {
    'mock': ('footstep_planner.bridge.drivers.mock.driver', 'MockDriver'),
    'hrp3l': ('footstep_planner.bridge.drivers.hrp3l', 'Hrp3lDriver'),
    'mujoco': ('footstep_planner.bridge.drivers.mujoco.driver', 'MujocoDriver'),
}


def make_driver(name: str, **params) -> MotorDriver:
    """
    Build the driver called ``name`` ('mock' | 'hrp3l') with ``params``.

    Raises DriverError for an unknown name, DriverUnavailableError when it cannot run here.
    """
    import importlib
    if name not in DRIVERS:
        raise DriverError(f"unknown driver '{name}' (known: {', '.join(DRIVERS)})")
    module_name, class_name = DRIVERS[name]
    cls = getattr(importlib.import_module(module_name), class_name)
    return cls(**params)


__all__ = ['DRIVERS', 'DriverError', 'DriverUnavailableError', 'MotorDriver', 'make_driver']
