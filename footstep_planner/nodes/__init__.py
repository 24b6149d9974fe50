# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""ROS 2 nodes: thin shells (parameters, QoS, timers, diagnostics) over the pure modules."""
