# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
In-process closed loops.

The planner on the continuous LIPM, the real runtime and bridge across transport delays, and
the push benchmark.
"""
