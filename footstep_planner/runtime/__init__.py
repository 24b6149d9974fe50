# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner's 1 ms tick without ROS.

Inputs and their ages, the trigger, the replan, the deferred whole-body work and the streaming
of windows.
"""
