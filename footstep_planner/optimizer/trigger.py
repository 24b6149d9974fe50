# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
When to replan (paper section V): a body shift trigger, then plan-following tolerance.

* Standing (no plan running): replan when the COM has moved more than ``body_shift_m``
  (0.03 m in the paper) from its original position, horizontally.
* While a plan runs (until ``settle_time_s`` after its last ZMP change, i.e. the last
  landing or a zero-step plan's return to the centre): replan only when
  the measured divergent component ``xi = x + xdot / omega`` leaves the plan's by more
  than ``plan_tolerance_m``. The DCM rather than the COM is compared because it is what
  diverges: a stabiliser absorbs COM errors whose DCM is on track, and a DCM error shows a
  new push before the COM has moved.
* What the measured DCM is compared with: the *commanded* motion's when it is known
  (``follow_command``), else the plan's. The whole body turns the plan's point-mass COM into
  joint motions whose multi-link COM is not that point: the swing leg carries mass ahead of
  it and the ZMP correction bends it, so the commanded multi-link DCM can run several cm
  from the plan's while the robot does exactly what it is told. A tolerance of a few cm
  against the plan then fires on a robot that is on track, and each needless replan
  restarts a swing; against the command it measures what it should: a push or a tracking
  error (design note doc/design/optimizer_whole_body.md, "trigger").
* When a plan has been executed, its final COM becomes the new original position.
"""
from __future__ import annotations

import math
from typing import Any

from footstep_planner.optimizer.plan_builder import last_zmp_change


class ReplanTrigger:
    """
    Stateful trigger; ``observe`` returns True when the planner should replan now.

    Args:
        body_shift_m: COM displacement from the original position that triggers (m).
        plan_tolerance_m: DCM deviation from the running plan that triggers (m).
        settle_time_s: a plan runs until this long after its last landing (s).
        omega: LIPM natural frequency sqrt(g / z_h) (1/s).

    """

    def __init__(self, body_shift_m: float, plan_tolerance_m: float, settle_time_s: float,
                 omega: float):
        self.body_shift_m = float(body_shift_m)
        self.plan_tolerance_m = float(plan_tolerance_m)
        self.settle_time_s = float(settle_time_s)
        self.omega = float(omega)
        self.origin: tuple[float, float] | None = None   # (x, y) m
        self._plan_end_s = -math.inf
        # what a running plan is compared with, None without one:
        # (t0_s, dt_s, com (M, 2) m, com_vel (M, 2) m/s)
        self._reference: tuple[float, float, Any, Any] | None = None
        self.last_reason = ''       # why the last True of observe(): 'body shift' / 'off plan'

    def snapshot(self) -> tuple:
        """Return the trigger's state, for :meth:`restore` (a replan that is not adopted)."""
        return self.origin, self._plan_end_s, self._reference

    def restore(self, snapshot: tuple) -> None:
        """Go back to a :meth:`snapshot`: the running plan is followed as before."""
        self.origin, self._plan_end_s, self._reference = snapshot

    @property
    def following(self) -> bool:
        """Return True while a plan has started and not yet been found executed."""
        return self._reference is not None

    def reset(self, origin_xy=None) -> None:
        """Forget the running plan; the next observed COM (or ``origin_xy``) is the origin."""
        self._plan_end_s = -math.inf
        self._reference = None
        self.origin = None if origin_xy is None else (float(origin_xy[0]), float(origin_xy[1]))

    def plan_started(self, plan) -> None:
        """
        Follow ``plan`` (a RecoveryPlan) from now on.

        It is compared with its own COM until ``follow_command`` names what is sent to the
        robot.
        """
        self._reference = (plan.t0_s, plan.dt_s, plan.com, plan.com_vel)
        # the plan moves until its last ZMP change (the last landing, or a zero-step
        # plan's return to the centre)
        if plan.footsteps:
            last = max(s.t_land_s for s in plan.footsteps)
        else:
            last = plan.t0_s + plan.dt_s * last_zmp_change(plan.zmp_ref)
        self._plan_end_s = last + self.settle_time_s

    def follow_command(self, t0_s: float, dt_s: float, com, com_vel) -> None:
        """
        Compare with the commanded motion from now on.

        Its COM (M, 2) m and velocity (M, 2) m/s at ``t0_s + k dt_s`` (the multi-link COM of
        the joint trajectory the robot is executing); past its last frame the last one holds.
        """
        if self.following:
            self._reference = (float(t0_s), float(dt_s), com, com_vel)

    def running(self, time_s: float) -> bool:
        return self.following and time_s <= self._plan_end_s

    def reference_state(self, time_s: float) -> tuple:
        """
        Return ``(com (2,) m, com_vel (2,) m/s)`` to compare the state with at ``time_s``.

        The commanded motion's, else the running plan's (a plan must run).
        """
        assert self._reference is not None, 'no plan is running'
        t0, dt, ref_com, ref_vel = self._reference
        k = int(math.floor((time_s - t0) / dt + 1e-9))
        k = min(max(k, 0), ref_com.shape[0] - 1)
        return ref_com[k], ref_vel[k]

    def deviation_m(self, com, com_vel, time_s: float) -> float:
        """
        Return the distance (m) of the measured DCM from the reference's at ``time_s``.

        The reference is the commanded motion, else the running plan.
        """
        ref_com, ref_vel = self.reference_state(time_s)
        xi_x = com[0] + com_vel[0] / self.omega
        xi_y = com[1] + com_vel[1] / self.omega
        px = ref_com[0] + ref_vel[0] / self.omega
        py = ref_com[1] + ref_vel[1] / self.omega
        return math.hypot(xi_x - px, xi_y - py)

    def shift_m(self, com) -> float:
        """COM distance (m) from the original position (0 before the first observation)."""
        if self.origin is None:
            return 0.0
        return math.hypot(com[0] - self.origin[0], com[1] - self.origin[1])

    def observe(self, com, com_vel, time_s: float) -> bool:
        """Return True when a replan is due for the measured COM (m), velocity (m/s)."""
        if self._reference is not None and not self.running(time_s):
            # executed: the robot now stands where the command (else the plan) ended
            final = self._reference[2][-1]
            self.origin = (float(final[0]), float(final[1]))
            self._reference = None
        if self.origin is None:
            self.origin = (float(com[0]), float(com[1]))
        if self.following:
            fired, self.last_reason = (self.deviation_m(com, com_vel, time_s)
                                       > self.plan_tolerance_m), 'off plan'
        else:
            fired, self.last_reason = self.shift_m(com) > self.body_shift_m, 'body shift'
        return fired
