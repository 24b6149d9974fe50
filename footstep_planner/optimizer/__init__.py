# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The footstep decision.

The recovery problem, steps, swing, cost, the DIRECT search, the trigger and the plan built
from the decision (paper sections II, IV, V).
"""
