# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The stabiliser of a position-controlled biped, between the joint commands and the servos.

Shared by the drivers of robots with real dynamics (MuJoCo now, the real robot later):
:mod:`.params` holds the gains, :mod:`.blend` smooths the entry into a new trajectory,
:mod:`.reference` reads the commanded COM, DCM and ZMP off the commanded joints,
:mod:`.feedback` holds the control laws, :mod:`.gravity` the servo-sag feed-forward and
:mod:`.stabilizer` runs them once per control period. Design: doc/design/stabiliser.md.
"""
from __future__ import annotations

from footstep_planner.bridge.drivers.stabilizer.blend import EntryBlend
from footstep_planner.bridge.drivers.stabilizer.params import param_specs, StabilizerParams
from footstep_planner.bridge.drivers.stabilizer.stabilizer import Stabilizer

__all__ = ['EntryBlend', 'param_specs', 'Stabilizer', 'StabilizerParams']
