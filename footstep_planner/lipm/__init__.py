# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The linear inverted pendulum.

The singular-LQ preview regulator (paper eq. 1-30), its continuous simulator, and the forward
prediction to a command's act time.
"""
