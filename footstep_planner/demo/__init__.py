# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The live demo.

Starts the planner and bridge processes, pushes the robot over DDS, records a bag and reports
the recovery.
"""
