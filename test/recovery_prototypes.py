# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Prototypes of runtime changes for the MuJoCo recovery, measured in test/stabilizer_runs.py.

runtime/ is another engineer's: the changes the measurements call for live here as
subclasses, so they can be measured through the real chain before anyone moves them.
Figures: doc/design/mujoco_recovery.md ("Prototype of a runtime change").
"""
from __future__ import annotations

from footstep_planner.optimizer.trigger import ReplanTrigger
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


class SwingHoldTrigger(ReplanTrigger):
    """
    ``ReplanTrigger`` that does not fire ``off plan`` while the running plan has a foot up.

    In MuJoCo the true DCM leaves the plan by 3 cm within tens of milliseconds; each
    ``off plan`` replan during a swing moves the step being taken (traced at 300 N: the
    first left step went 0.305, 0.127, 0.26, 0.216, 0.083 m while in the air). Holding the
    plan while a foot swings lets each step land where it was going; between steps (both
    feet down in the plan) the tolerance applies as packaged.
    """

    def plan_started(self, plan) -> None:
        """Follow ``plan``; keep its contact schedule (s) to know when a foot swings."""
        super().plan_started(plan)
        self._schedule = (plan.t0_s, plan.dt_s, plan.left_contact, plan.right_contact)

    def observe(self, com, com_vel, time_s: float) -> bool:
        """Return whether to replan; never ``off plan`` while the plan has a foot in the air."""
        schedule = getattr(self, '_schedule', None)
        if self.following and self.running(time_s) and schedule is not None:
            t0, dt, left, right = schedule
            k = min(max(int((time_s - t0) / dt), 0), left.shape[0] - 1)
            if not (left[k] and right[k]):
                self.last_reason = 'off plan'
                return False
        return super().observe(com, com_vel, time_s)


class SwingHoldRuntime(PlannerRuntime):
    """``PlannerRuntime`` whose planner's trigger is a :class:`SwingHoldTrigger`."""

    def __init__(self, params):
        super().__init__(params)
        t = self.planner.trigger
        self.planner.trigger = SwingHoldTrigger(t.body_shift_m, t.plan_tolerance_m,
                                                t.settle_time_s, t.omega)
