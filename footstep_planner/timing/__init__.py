# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Time measured, not guessed.

Tick statistics (duration, period, overruns), delay statistics and the output delay
measured from command echoes: shared by the planner's tick and the bridge.
"""
