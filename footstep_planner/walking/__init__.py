# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Walking with successive replanning (issue 11): footsteps, the pattern, the horizon."""
