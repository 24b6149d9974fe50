# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
footstep_planner: online foot placement by singular LQ preview regulation.

Pure algorithms live in this package (no rclpy outside ``footstep_planner.nodes``);
ROS message conversion lives in the sibling package ``msg_adapters``.
"""

__version__ = '0.1.0'
