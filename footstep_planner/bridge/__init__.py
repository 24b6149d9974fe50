# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The robot side.

The bridge core that checks and interpolates trajectories, its safety rules and parameters, and
the motor drivers behind one interface.
"""
