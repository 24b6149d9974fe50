# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The simulated robot behind the driver interface.

A LIPM body with an idealised DCM stabiliser, its kinematics, motion and sensors.
"""
