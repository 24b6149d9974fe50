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
* A new command is compared from when the robot has it, not from when it was sent: with
  ``await_arrival`` (the runtime sets it once the bridge echoes its trajectories) a command
  passed to ``follow_command`` waits until :meth:`command_arrived` says when the bridge
  took it; samples stamped before are still compared with the command before. Otherwise
  the samples of the flight, showing the robot on the first window, are judged against the
  full trajectory that replaces it, and the two are corrected apart and drift apart: "off
  plan" on a robot on track (figures in the design note doc/design/node_exits.md). Without
  an arrival within ``arrival_wait_s`` of its sending a command is taken from then on.
* The reference is interpolated linearly between its frames (``dt_s`` apart), as the
  bridge interpolates the trajectory the robot follows: held frame to frame, a fast DCM
  is read off by its speed times up to a frame at the end of each frame.
* One disturbance, one replan: a replan that fired off plan and was not adopted (its first
  window infeasible, the running plan kept: :meth:`restore`) leaves the same deviation, and
  the next samples would fire again and again. After it the trigger fires only once the
  deviation has grown by another ``plan_tolerance_m`` beyond the one that fired (a second
  disturbance), or once it has come back within ``REARM_FRACTION`` of the tolerance (the
  robot is on track again; a deviation hovering about the tolerance, as after the full
  trajectory replaced the first window, is the same disturbance); a new plan clears this.
* When a plan has been executed, its final COM becomes the new original position.
"""
from __future__ import annotations

from collections import deque
import math
from typing import Any

from footstep_planner.optimizer.plan_builder import last_zmp_change
from footstep_planner.timing.latency import stamp_key

#: after a replan that was not adopted, the trigger re-arms once the deviation is back within
#: this share of ``plan_tolerance_m`` (hysteresis: one disturbance, one replan)
REARM_FRACTION = 0.5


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
        self.last_deviation_m = 0.0  # the deviation (m) of the last observe() while following
        self._fired_m = 0.0          # the deviation (m) of the last 'off plan' firing
        # after a replan that was not adopted, fire off plan only past this (m); 0: tolerance
        self._refire_m = 0.0
        # commands not yet at the robot: (t0_s, dt_s, com, com_vel, sent at s), oldest first
        self.await_arrival = False
        self.arrival_wait_s = 0.1
        self._pending: deque = deque(maxlen=8)
        # the command before the newest: compared with samples stamped before ``_from_s``
        self._previous: tuple[float, float, Any, Any] | None = None
        self._from_s = -math.inf
        self._last_time_s = -math.inf   # the newest sample observed (s, robot clock)

    def snapshot(self) -> tuple:
        """Return the trigger's state, for :meth:`restore` (a replan that is not adopted)."""
        return (self.origin, self._plan_end_s, self._reference, self._fired_m,
                tuple(self._pending), self._previous, self._from_s)

    def restore(self, snapshot: tuple) -> None:
        """
        Go back to a :meth:`snapshot`: the running plan is followed as before.

        The replan was not adopted: the same disturbance fires again only once its
        deviation has grown by ``plan_tolerance_m`` (module doc).
        """
        (self.origin, self._plan_end_s, self._reference, fired_m, pending, self._previous,
         self._from_s) = snapshot
        self._pending = deque(pending, maxlen=self._pending.maxlen)
        self._fired_m = fired_m
        if self._reference is not None and fired_m > 0.0:
            self._refire_m = fired_m + self.plan_tolerance_m

    @property
    def following(self) -> bool:
        """Return True while a plan has started and not yet been found executed."""
        return self._reference is not None

    def reset(self, origin_xy=None) -> None:
        """Forget the running plan; the next observed COM (or ``origin_xy``) is the origin."""
        self._plan_end_s = -math.inf
        self._reference = None
        self._fired_m = self._refire_m = 0.0
        self._forget_commands()
        self.origin = None if origin_xy is None else (float(origin_xy[0]), float(origin_xy[1]))

    def plan_started(self, plan) -> None:
        """
        Follow ``plan`` (a RecoveryPlan) from now on.

        It is compared with its own COM until ``follow_command`` names what is sent to the
        robot.
        """
        self._reference = (plan.t0_s, plan.dt_s, plan.com, plan.com_vel)
        self._fired_m = self._refire_m = 0.0
        self._forget_commands()
        # the plan moves until its last ZMP change (the last landing, or a zero-step
        # plan's return to the centre)
        self._plan_end_s = self._end_of(plan)

    def plan_continued(self, plan) -> None:
        """
        Follow ``plan``, which continues the running motion (a walk's regenerated horizon).

        Unlike ``plan_started``, the command the robot is executing stays the reference
        until the new plan's own command arrives (``follow_command``, ``command_arrived``):
        the new plan's point-mass COM differs from the commanded multi-link motion by a few
        mm, and that step alone must not fire. The re-arm state is kept (the plan answers
        no new disturbance). With nothing followed yet, as ``plan_started``.
        """
        if self._reference is None:
            self.plan_started(plan)
            return
        self._plan_end_s = self._end_of(plan)

    def _end_of(self, plan) -> float:
        """Return when ``plan`` stops moving (s): its last ZMP change plus the settle time."""
        if plan.footsteps:
            last = max(s.t_land_s for s in plan.footsteps)
        else:
            last = plan.t0_s + plan.dt_s * last_zmp_change(plan.zmp_ref)
        return last + self.settle_time_s

    def hold_until(self, end_s: float) -> None:
        """Follow the running plan at least until ``end_s`` (s), e.g. a walk's stop at rest."""
        self._plan_end_s = max(self._plan_end_s, float(end_s))

    def _forget_commands(self) -> None:
        self._pending.clear()
        self._previous, self._from_s = None, -math.inf

    def follow_command(self, t0_s: float, dt_s: float, com, com_vel) -> None:
        """
        Compare with the commanded motion from now on (``await_arrival``: once it arrived).

        Its COM (M, 2) m and velocity (M, 2) m/s at ``t0_s + k dt_s`` (the multi-link COM of
        the joint trajectory the robot is executing); past its last frame the last one holds.
        """
        if not self.following:
            return
        command = (float(t0_s), float(dt_s), com, com_vel)
        if self.await_arrival:
            self._pending.append(command + (self._last_time_s,))
        else:
            self._reference = command

    def command_arrived(self, t0_s: float, stamp_s: float) -> None:
        """
        Say the bridge took the oldest pending command of plan ``t0_s`` at ``stamp_s`` (s).

        Samples stamped from ``stamp_s`` on (robot clock) are compared with it. An echo of
        another plan's command (sent before the running plan) changes nothing.
        """
        if self._pending and stamp_key(self._pending[0][0]) == stamp_key(t0_s):
            self._activate(self._pending.popleft()[:4], stamp_s)

    def _activate(self, command: tuple, from_s: float) -> None:
        if self._reference is None or command[2] is not self._reference[2]:
            self._previous = self._reference  # a window of the same command changes nothing
            self._from_s = from_s
        self._reference = command

    def _expire(self, time_s: float) -> None:
        """Take the pending commands sent ``arrival_wait_s`` before ``time_s`` (s) as arrived."""
        while self._pending and time_s - self._pending[0][4] > self.arrival_wait_s:
            command = self._pending.popleft()
            self._activate(command[:4], command[4] + self.arrival_wait_s)

    def running(self, time_s: float) -> bool:
        return self.following and time_s <= self._plan_end_s

    def _frame(self, time_s: float) -> tuple:
        """
        Return ``(com, com_vel, k, f)`` of the reference at ``time_s`` (s).

        The commanded motion's, else the running plan's (a plan must run): its frames ``k``
        and ``k + 1`` weighed ``1 - f`` and ``f``; before the first and after the last, that
        frame (``f`` 0).
        """
        assert self._reference is not None, 'no plan is running'
        reference = self._reference
        if self._previous is not None and time_s < self._from_s:
            reference = self._previous  # the robot did not have the newest command yet
        t0, dt, ref_com, ref_vel = reference
        last = ref_com.shape[0] - 1
        x = min(max((time_s - t0) / dt, 0.0), float(last))
        k = min(int(x + 1e-9), last)
        f = x - k
        if f <= 1e-9 or k == last:
            f = 0.0
        return ref_com, ref_vel, k, f

    def reference_state(self, time_s: float) -> tuple:
        """
        Return ``(com (2,) m, com_vel (2,) m/s)`` to compare the state with at ``time_s``.

        Interpolated linearly between the reference's frames (``_frame``).
        """
        ref_com, ref_vel, k, f = self._frame(time_s)
        if f == 0.0:
            return ref_com[k], ref_vel[k]
        return ((1.0 - f) * ref_com[k] + f * ref_com[k + 1],
                (1.0 - f) * ref_vel[k] + f * ref_vel[k + 1])

    def deviation_m(self, com, com_vel, time_s: float) -> float:
        """
        Return the distance (m) of the measured DCM from the reference's at ``time_s``.

        Per judged sample in the 1 ms tick: the reference DCM is interpolated in scalars,
        no array is built.
        """
        ref_com, ref_vel, k, f = self._frame(time_s)
        w = 1.0 / self.omega
        px = float(ref_com[k, 0]) + float(ref_vel[k, 0]) * w
        py = float(ref_com[k, 1]) + float(ref_vel[k, 1]) * w
        if f != 0.0:
            px += f * (float(ref_com[k + 1, 0]) + float(ref_vel[k + 1, 0]) * w - px)
            py += f * (float(ref_com[k + 1, 1]) + float(ref_vel[k + 1, 1]) * w - py)
        return math.hypot(com[0] + com_vel[0] * w - px, com[1] + com_vel[1] * w - py)

    def shift_m(self, com) -> float:
        """COM distance (m) from the original position (0 before the first observation)."""
        if self.origin is None:
            return 0.0
        return math.hypot(com[0] - self.origin[0], com[1] - self.origin[1])

    def observe(self, com, com_vel, time_s: float) -> bool:
        """Return True when a replan is due for the measured COM (m), velocity (m/s)."""
        self._last_time_s = max(self._last_time_s, time_s)
        self._expire(time_s)
        if self._reference is not None and not self.running(time_s):
            # executed: the robot now stands where the command (else the plan) ended
            final = self._reference[2][-1]
            self.origin = (float(final[0]), float(final[1]))
            self._reference = None
            self._forget_commands()
        if self.origin is None:
            self.origin = (float(com[0]), float(com[1]))
        if self.following:
            deviation = self.last_deviation_m = self.deviation_m(com, com_vel, time_s)
            if deviation <= REARM_FRACTION * self.plan_tolerance_m:
                self._refire_m = 0.0   # back on track: the next disturbance fires as usual
            fired = deviation > max(self.plan_tolerance_m, self._refire_m)
            if fired:
                self._fired_m = deviation
            self.last_reason = 'off plan'
        else:
            fired, self.last_reason = self.shift_m(com) > self.body_shift_m, 'body shift'
        return fired
