# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
From a recovery plan to joint trajectories.

Leg IK, multi-link kinematics and ZMP, and the iterative ZMP correction on the multi-link model
(paper III-B).
"""
