# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Prototypes of runtime changes for the MuJoCo recovery, measured in test/stabilizer_runs.py.

runtime/ is another engineer's: the changes the measurements call for live here as
subclasses, so they can be measured through the real chain before anyone moves them.
Figures: doc/design/mujoco_recovery.md ("Prototype of a runtime change").
"""
from __future__ import annotations

from footstep_planner.runtime.planner_runtime import PlannerRuntime


class KinematicSolesRuntime(PlannerRuntime):
    """
    ``PlannerRuntime`` whose first replan takes the soles from that sample's joints.

    The packaged runtime estimates the soles once, from the first COM sample after a reset
    (``SoleEstimator.soles_xy``: the COM (m, world) less the leg kinematics' COM-to-sole
    vector with the waist upright), and keeps them until a plan runs. A robot that a push
    rolled onto its toes has its COM ahead of the soles by the roll, not by its joints; a
    plan from those soles makes the first window move the joints by the roll's share
    (about 3 cm at 4 deg) at once. Re-estimating the soles from the sample that triggers
    puts them where the joints have them relative to the COM, so the first window starts
    at the posture held.
    """

    def planner_state(self, now_s: float, com=None, paired=None):
        """Return the state of a COM sample; soles from its joints while no plan runs (m)."""
        if self.plan is None:
            self._soles = None
        return super().planner_state(now_s, com, paired)
