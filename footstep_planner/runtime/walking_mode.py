# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The runtime's walking mode: one planner for walking and standing (issue 11).

A mixin of :class:`~footstep_planner.runtime.planner_runtime.PlannerRuntime` holding a
``walking.Walker``. ``start_walking(command)`` (or a goal list), ``set_walking_command``
and ``stop_walking`` are requests the next tick carries out (the node's ``cmd_vel`` and
``footstep_goal`` subscriptions call them; the tick knows the time). While walking:

* each regeneration of the moving horizon (the start, then every landing: paper eq. 28
  with eq. 30 as the boundary condition, ``walking.pattern``) is made *ahead* of the
  landing, as soon as a trajectory published now would act at it
  (``ReplanDecision.act_time_s``), from the pattern's own state there; its
  ``recovery_plan()`` then takes the path of a recovery plan: the first whole-body window
  goes out in this tick, the full-horizon job runs in the later ticks and the windows
  stream (``WindowStreaming``), dated at the landing;
* the trigger follows the walking plan like a recovery plan (``plan_started``, then the
  commanded multi-link motion): no replan while the measured DCM stays within
  ``trigger.plan_tolerance_m`` of it;
* a trigger (a push) hands over to the DIRECT replan (the same search as from standing,
  paper section IV): its state is the measured one predicted to the act time under the
  walking plan the robot executes (``ReplanDecision.predicted_state``), the contacts of
  that plan and, in single support, the swing foot's position, velocity and lift-off, so
  the recovery decides the next two landings and the next landing time and the foot in
  the air continues its swing (``doc/design/swing_state.md``). The recovery is planned in
  the world frame with axis-aligned soles: straight walks only (a turned walk's recovery
  needs the stance sole's yaw frame: the design note);
* with ``walking.recovery_steps``, a push in a walking double support (after a lift-off:
  the feet a step apart) is recovered by steps: no zero-step plan (a ZMP shift) until the
  robot stands again. A push in the start's double support (the feet side by side) is
  caught as from standing. In a walking double support the support polygon is long (the
  step length) and a forward push's DCM is still inside it, so without this DIRECT is never
  asked and the zero-step plans hold the ZMP at the front sole's edge, which the multi-link
  robot does not follow (the variants tried, and what fell: doc/design/walking.md);
* once recovered (the recovery plan has ended and the robot stands), the walk resumes
  toward the same command: a velocity command restarts as it was, a goal list with its
  goals not yet landed when the push came (``walking_resumes``); ``stop_walking`` in the
  meantime cancels that.

The walk ends standing: after ``stop_walking`` the next free step closes the feet, and
the walker stands ``walking.start_shift_s`` after the closing landing; the last pattern
(the COM settling over the soles' centre) keeps streaming to its end. Times in s (robot
clock), lengths in m, angles in rad.
"""
from __future__ import annotations

import math
from typing import Sequence, TYPE_CHECKING

from footstep_planner.optimizer.plan_builder import last_zmp_change
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.timing.latency import OutputDelay
from footstep_planner.types import RecoveryPlan
from footstep_planner.walking.footsteps import SolePose, VelocityCommand
from footstep_planner.walking.horizon import STANDING, Walker, WALKING
from footstep_planner.walking.pattern import WalkingPattern, WalkingState
from footstep_planner.whole_body.generator import WholeBodyGenerator
import msg_adapters as ma


def _yaw_at(plan: RecoveryPlan | None, time_s: float) -> tuple:
    """Return the soles' yaw (left, right) rad where ``plan`` has them at ``time_s``, else 0."""
    if plan is None or plan.left_yaw_rad is None or plan.right_yaw_rad is None:
        return 0.0, 0.0
    k = min(max(int(round((time_s - plan.t0_s) / plan.dt_s)), 0), plan.n_samples - 1)
    return float(plan.left_yaw_rad[k]), float(plan.right_yaw_rad[k])


class WalkingMode:
    """Walk from a command through the runtime's whole body and streaming (module doc)."""

    params: dict
    planner: FootPlacementPlanner
    whole_body: WholeBodyGenerator
    plan: RecoveryPlan | None
    _builder: ma.TrajectoryBuilder
    _inputs_ok: bool
    output_delay: OutputDelay

    def _init_walking(self, params: dict) -> None:
        """Set up the walker (``walking.*`` and the planner's ``limits.*`` from ``params``)."""
        self.walker = Walker(params)
        self.walking = False            # a walk is running (from its start to standing)
        self.walking_regenerations = 0  # walking plans sent to the whole body
        self.walking_plans: list = []   # (the WalkingPattern, its RecoveryPlan), newest last
        self._walk_request: tuple | None = None
        self.walking_resumes = 0        # walks resumed after a recovery
        self.recovering_by_steps = False  # no zero-step replan (walking.recovery_steps)
        self._walk_keep = 8             # patterns kept in walking_plans (tests, tools)

    # -------------------------------------------------------------- requests
    def start_walking(self, command: VelocityCommand | None = None,
                      goals: Sequence | None = None) -> None:
        """
        Ask the next tick to start walking from standing: a velocity command or goals.

        Carried out once the robot stands (no plan running: after a recovery or a walk's
        stop, once it has settled) and the inputs are fresh; until then it waits.

        Args:
            command: ``VelocityCommand`` (vx, vy m/s, yaw rate rad/s, world-aligned in the
                walking frame); ignored with ``goals``.
            goals: sole poses ``[(side, SolePose(x m, y m, yaw rad))]`` to step to, then
                stop.

        """
        self._walk_request = ('start', command, goals)

    def set_walking_command(self, command: VelocityCommand) -> None:
        """Take a new velocity command (m/s, rad/s): it acts from the next landing on."""
        self.walker.set_command(VelocityCommand(*command))

    def stop_walking(self) -> None:
        """Stop: the next free step closes the feet, then the robot stands."""
        self._walk_request = None
        self.walker.request_stop()

    def _reset_walking(self) -> None:
        """Forget the walk (the runtime's ``reset``): the walker stands again."""
        self._recovered()
        self.walker = Walker(self.params_for_walker)
        self.walking, self._walk_request = False, None

    @property
    def params_for_walker(self) -> dict:
        return self.walker.generator.params

    # ------------------------------------------------------------------ tick
    def _walking_step(self, now_s: float, now_r: float, triggered: bool, res) -> bool:
        """
        Carry out a walking request or the next regeneration; return ``triggered``.

        A trigger while walking ends the walk (the replan that follows recovers).
        ``now_s``, ``now_r``: now on the planner's and the robot's clock (s).
        """
        if triggered:
            if self.walking:
                self._hand_over_to_recovery(now_r, res)
            return True
        if self._walk_request is not None and self._inputs_ok and not self.walking \
                and not self.planner.trigger.running(now_r):   # standing: start
            what, command, goals = self._walk_request
            self._walk_request = None
            self._recovered()
            if what == 'resume':
                self.walking_resumes += 1
                res.events.append(f'walking resumed after the recovery at t={now_r:.3f}s')
            self.walking = True
            t_act = self.act_time_s(now_r)
            self._send_walking(self.walker.start(self._standing_state(now_s, t_act),
                                                 command, goals), now_r, res)
        if not self.walking:
            if self.recovering_by_steps and self._walk_request is None and \
                    not self.planner.trigger.running(now_r):
                self._recovered()
            return False
        w = self.walker
        if self.act_time_s(now_r) >= w.next_regeneration_s:
            pat = w.pattern
            assert pat is not None  # walking: started
            k = int(round((w.next_regeneration_s - pat.t0_s) / pat.dt_s))
            self._send_walking(w.regenerate(pat.state_at(min(k, pat.n_samples - 1))),
                               now_r, res)
        w.tick(now_r)
        if w.mode == STANDING:
            self.walking = False
            res.events.append(f'walking: standing at t={now_r:.3f}s')
        return False

    def from_a_walk(self, plan) -> bool:
        """Return True for a walking plan, or while a recovery from a walk runs."""
        if self._walk_request is not None and self._walk_request[0] == 'resume':
            return True
        return any(walked is plan for _, walked in self.walking_plans)

    def _hand_over_to_recovery(self, now_r: float, res) -> None:
        """
        End the walk on a trigger and ask for its resumption once the recovery stands.

        The replan that follows in this tick starts from the walking plan the robot
        executes (it stays the sent plan until the recovery's first window goes out), so
        the swing foot's state comes from it. Kept for the resumption: the velocity
        command, or the goals whose landing is later than the act time (``now_r`` s).
        """
        old = self.walker
        goals = None
        if old.goal_steps is not None:
            t_act = self.act_time_s(now_r)
            goals = [(s.side, s.pose) for s in old.goal_steps if s.t_land_s > t_act]
        stopping = old.mode != WALKING and goals is None
        self.walking = False
        self.walker = Walker(self.params_for_walker)
        res.events.append('walking ended by a trigger: the replan recovers')
        if not stopping and (goals is None or goals):
            self._walk_request = ('resume', old.command if goals is None else None, goals)
        if self.params_for_walker['walking.recovery_steps'] and \
                self._in_walking_double_support(old, self.act_time_s(now_r)):
            self.recovering_by_steps = True

    @staticmethod
    def _in_walking_double_support(walker: Walker, t_s: float) -> bool:
        """Return True when ``walker`` has both feet down at ``t_s`` (s) after a lift-off."""
        if walker.pattern is None or t_s < walker.pattern.t0_s:
            return False
        sample = walker.pattern.sample(t_s)
        stepped = walker.last_landed is not None or any(
            s.t_lift_s <= t_s for s in walker.steps)
        return bool(sample.left_contact and sample.right_contact and stepped)

    def _recovered(self) -> None:
        """Allow zero-step replans again (the recovery from a walk is over)."""
        self.recovering_by_steps = False

    def _standing_state(self, now_s: float, t_act_s: float) -> WalkingState:
        """Return the measured state predicted to ``t_act_s`` (s) as a WalkingState."""
        state = self.predicted_state(self.planner_state(now_s), t_act_s)
        yaw_l, yaw_r = _yaw_at(self.plan, t_act_s)
        (lx, ly), (rx, ry) = state.left_sole, state.right_sole
        return WalkingState(t_act_s, state.zmp, state.com, state.com_vel,
                            SolePose(lx, ly, yaw_l), SolePose(rx, ry, yaw_r))

    def _send_walking(self, pattern: WalkingPattern, now_r: float, res) -> None:
        """
        Send the pattern's first whole-body window and make it the running plan.

        The whole-body job and the streaming then go on as for a recovery plan. A
        regeneration of the running walk keeps the trigger on the command being executed
        until the new one is echoed (``ReplanTrigger.plan_continued``).
        """
        plan = pattern.recovery_plan()
        window = self.whole_body.first_window(plan)
        regenerated = self._commanding() and bool(self.walking_plans) and \
            self.walking_plans[-1][1] is self.plan
        self.planner.last_plan = plan
        if regenerated:   # the walk goes on: compare with the running command until echoed
            self.planner.trigger.plan_continued(plan)
        else:
            self.planner.trigger.plan_started(plan)
        if pattern.stopping:
            self._follow_until_rest(plan)
        self.walking_regenerations += 1
        self.walking_plans = self.walking_plans[-(self._walk_keep - 1):] + [(pattern, plan)]
        res.events.append(f'walking plan t0={plan.t0_s:.3f}s steps={len(plan.footsteps)} '
                          f'shift={math.hypot(*pattern.zmp_shift_m) * 1e3:.2f}mm')
        if window.feasible:
            res.outputs.append(('joint_trajectory', self._builder.build(
                window, 0, window.n_frames, stamp_s=plan.t0_s)))
            self.output_delay.sent(plan.t0_s, now_r)
            self._follow(window)
        else:
            res.events.append(f'walking window infeasible, nothing sent: {window.reason}')
        self._adopt(plan, window, now_r, res, window.feasible, False)

    def _follow_until_rest(self, plan: RecoveryPlan) -> None:
        """
        Make the trigger follow a stopping plan until its ZMP rests, not its last landing.

        ``ReplanTrigger.plan_started`` ends a plan with footsteps at its last landing plus
        ``trigger.settle_time_s``; a walk's stop moves the ZMP to the soles' centre for
        ``walking.start_shift_s`` more, and the COM still rides towards it: judged as
        standing then, the body-shift test would fire on the walk's own end. Through the
        trigger's ``hold_until``.
        """
        trigger = self.planner.trigger
        trigger.hold_until(plan.t0_s + plan.dt_s * last_zmp_change(plan.zmp_ref)
                           + trigger.settle_time_s)

    def _warm_up_walking(self) -> None:
        """Compile the walking pattern's kernels once (numba), then stand again."""
        state = WalkingState(0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0),
                             SolePose(0.0, 0.09, 0.0), SolePose(0.0, -0.09, 0.0))
        walker = Walker(self.params_for_walker)
        walker.start(state, VelocityCommand(0.1, 0.0, 0.1))
        walker.tick(1.0)

    if TYPE_CHECKING:  # the other mixins' (PlannerRuntime has them all)

        def act_time_s(self, now_r: float) -> float: ...

        def predicted_state(self, state: PlannerState, t_exec_s: float) -> PlannerState: ...

        def planner_state(self, now_s: float, com=None, paired=None) -> PlannerState: ...

        def _follow(self, sent) -> None: ...

        def _commanding(self) -> bool: ...

        def _adopt(self, plan, window, now_r, res, sent: bool,
                   fallback: bool) -> None: ...
