"""When to replan (paper section V): a body shift trigger, then plan-following tolerance.

* Standing (no plan running): replan when the COM has moved more than ``body_shift_m``
  (0.03 m in the paper) from its original position, horizontally.
* While a plan runs (until ``settle_time_s`` after its last ZMP change, i.e. the last
  landing or a zero-step plan's return to the centre): replan only when
  the measured divergent component ``xi = x + xdot / omega`` leaves the plan's by more
  than ``plan_tolerance_m``. The DCM rather than the COM is compared because it is what
  diverges (NOTES.md, "Closing the loop"): a stabiliser absorbs COM errors whose DCM is
  on track, and a DCM error shows a new push before the COM has moved.
* When a plan has been executed, its final COM becomes the new original position.
"""
from __future__ import annotations

import math

import numpy as np


class ReplanTrigger:
    """Stateful trigger; ``observe`` returns True when the planner should replan now.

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
        self.origin = None          # (x, y) m
        self.plan = None
        self._plan_end_s = -math.inf

    def reset(self, origin_xy=None) -> None:
        """Forget the running plan; the next observed COM (or ``origin_xy``) is the origin."""
        self.plan = None
        self._plan_end_s = -math.inf
        self.origin = None if origin_xy is None else (float(origin_xy[0]), float(origin_xy[1]))

    def plan_started(self, plan) -> None:
        """Follow ``plan`` (a RecoveryPlan) from now on."""
        self.plan = plan
        # the plan moves until its last ZMP change (the last landing, or a zero-step
        # plan's return to the centre)
        if plan.footsteps:
            last = max(s.t_land_s for s in plan.footsteps)
        else:
            ref = plan.zmp_ref
            changes = np.flatnonzero((ref[1:, 0] != ref[:-1, 0]) | (ref[1:, 1] != ref[:-1, 1]))
            last = plan.t0_s + plan.dt_s * (changes[-1] + 1 if changes.size else 0)
        self._plan_end_s = last + self.settle_time_s

    def running(self, time_s: float) -> bool:
        return self.plan is not None and time_s <= self._plan_end_s

    def deviation_m(self, com, com_vel, time_s: float) -> float:
        """Distance (m) between the measured DCM and the running plan's at ``time_s``."""
        plan = self.plan
        k = int(math.floor((time_s - plan.t0_s) / plan.dt_s + 1e-9))
        k = min(max(k, 0), plan.n_samples - 1)
        xi_x = com[0] + com_vel[0] / self.omega
        xi_y = com[1] + com_vel[1] / self.omega
        px = plan.com[k, 0] + plan.com_vel[k, 0] / self.omega
        py = plan.com[k, 1] + plan.com_vel[k, 1] / self.omega
        return math.hypot(xi_x - px, xi_y - py)

    def shift_m(self, com) -> float:
        """COM distance (m) from the original position (0 before the first observation)."""
        if self.origin is None:
            return 0.0
        return math.hypot(com[0] - self.origin[0], com[1] - self.origin[1])

    def observe(self, com, com_vel, time_s: float) -> bool:
        """True when a replan is due for the measured COM (m), velocity (m/s) at ``time_s``."""
        if self.plan is not None and not self.running(time_s):
            # executed: the robot now stands where the plan ended
            self.origin = (float(self.plan.com[-1, 0]), float(self.plan.com[-1, 1]))
            self.plan = None
        if self.origin is None:
            self.origin = (float(com[0]), float(com[1]))
        if self.plan is not None:
            return self.deviation_m(com, com_vel, time_s) > self.plan_tolerance_m
        return self.shift_m(com) > self.body_shift_m
