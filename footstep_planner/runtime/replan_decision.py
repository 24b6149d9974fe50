# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The replan decision: when a new plan acts, the state it starts from, and whether it runs.

A mixin of :class:`~footstep_planner.runtime.planner_runtime.PlannerRuntime`. On a trigger
the measured state is predicted to the time the new command will act (now + this tick +
the tick that sends its window + the measured output delay + a margin), under the command
the robot follows (``lipm.prediction``: the LIPM of eq. 1 run over the commanded ZMP), and
planned from there; the next tick builds the plan's first window and concludes
(``trigger_pipeline``: one heavy stage per tick). An infeasible first window never replaces
a running trajectory: the running plan stays. With nothing running, the first window to
send is chosen by a stated order, one candidate a stage (``trigger_pipeline``): the
plan's own if feasible; else the first feasible window of a plan with a slower first step
within the step limits (``node.retry_first_step_time_min_s`` down to the failed plan's
own: the point-mass plan does not see the legs' dynamics, which a fast long first step
makes the multi-link ZMP follow); else the feasible window of the least costly of those
plans past the step limits (the whole body is the robot's own check, the step limits the
point mass's); else the plan's own infeasible window, the least bad, if the bridge would
take it (within the joint limits, legs reached), since standing still the robot falls;
else nothing. Each decision goes out as a ``planner_decision`` (the sample planned from,
the act time and what was decided), so a replay of the recording dates its plans as the
live node did.
"""
from __future__ import annotations

import math
from typing import Callable, TYPE_CHECKING

from footstep_planner.lipm.prediction import command_zmp_pieces, lipm_forward
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.swing import sole_state_at
from footstep_planner.runtime.trigger_pipeline import PendingReplan, PIPELINE_TICKS
from footstep_planner.timing.latency import OutputDelay, stamp_key
from footstep_planner.types import DecisionRecord, JointPlan, RecoveryPlan
from footstep_planner.whole_body.generator import WholeBodyGenerator
from footstep_planner.whole_body.job import WholeBodyJob
import msg_adapters as ma
import numpy as np

#: in a whole-body reason: a leg did not reach its target (``whole_body.generator``)
UNREACHABLE = ' leg unreachable '


def _once(build, *args):
    """Yield ``build(*args)`` as a one-piece job, in the form of ``plan_path_pieces``."""
    yield build(*args)


def _later(pieces, *args):
    """Yield from ``pieces(*args)`` set up at the first ``next()``, a tick after the replan."""
    yield from pieces(*args)


class ReplanDecision:
    """Plan from the predicted state, then adopt the plan or keep the running one."""

    params: dict
    planner: FootPlacementPlanner
    whole_body: WholeBodyGenerator
    frame_id: str
    output_delay: OutputDelay
    plan: RecoveryPlan | None
    joint_plan: JointPlan | None
    replans: int
    replan_latency_s: float
    kept_running: int
    late_first_windows: int
    _refine_plan: RecoveryPlan | None
    _pending_replan: PendingReplan | None
    #: first windows sent although infeasible (the least bad; see ``_replan``), and whether
    #: the running plan was sent as the least bad there was (``_adopt``): class defaults,
    #: each runtime counts its own
    least_bad_sent: int
    _least_bad: bool
    replan_reasons: dict[str, int]
    recorded_act_times: dict[int, float]
    _builder: ma.TrajectoryBuilder
    _job: WholeBodyJob | None
    _next_window_s: float
    _pending: list
    _footsteps_due: Callable[[], tuple] | None
    _echoes_seen: bool
    _judge_from_s: float
    _awaiting: float | None
    _sent_plan: RecoveryPlan | None

    def act_time_s(self, now_r: float, ticks_ahead: int = 0) -> float:
        """
        Return when a trajectory published ``ticks_ahead`` ticks after this one acts (s).

        After the publishing tick's end, the measured output delay and
        ``node.command_margin_s``. ``now_r``: now on the robot's clock (s); the result is
        on it too.
        """
        p = self.params
        return (now_r + (1 + ticks_ahead) * p['node.tick_period_s']
                + self.output_delay.estimate_s + p['node.command_margin_s'])

    def predicted_state(self, state: PlannerState, t_exec_s: float) -> PlannerState:
        """
        Return ``state`` run forward to ``t_exec_s`` (s, robot clock) under the command followed.

        The LIPM runs over the ZMP the robot is commanded (``lipm.prediction``) by the
        plan whose trajectory it executes (the last one sent); the soles and contacts are
        where that plan has them at ``t_exec_s``, and a foot it has in the air continues
        its swing (``_continues_swing``): its position (with height) and
        velocity from the plan's sole samples (``swing.sole_state_at``), its lift-off time
        from the plan's contacts.
        """
        # the plan the robot executes: an adopted plan whose window was not sent moved nothing
        plan = self._sent_plan if self.planner.trigger.following else None
        command = None if plan is None else (plan.t0_s, plan.dt_s, plan.zmp_ref)
        pieces = command_zmp_pieces(state.zmp, state.time_s, t_exec_s, command)
        if not pieces:
            return state
        com, vel = lipm_forward(state.com, state.com_vel, pieces, self.planner.omega)
        zmp = pieces[-1][0]
        left, right = state.left_sole, state.right_sole
        contacts = (state.left_contact, state.right_contact)
        swing: dict = {}
        if plan is not None:
            k = min(max(int((t_exec_s - plan.t0_s) / plan.dt_s), 0), plan.n_samples - 1)
            left = (float(plan.left_sole[k, 0]), float(plan.left_sole[k, 1]))
            right = (float(plan.right_sole[k, 0]), float(plan.right_sole[k, 1]))
            contacts = (bool(plan.left_contact[k]), bool(plan.right_contact[k]))
            if contacts[0] != contacts[1] and self._continues_swing(plan):
                sole, flags = ((plan.left_sole, plan.left_contact) if contacts[1]
                               else (plan.right_sole, plan.right_contact))
                pos, v = sole_state_at(sole, t_exec_s - plan.t0_s, plan.dt_s)
                down = np.flatnonzero(flags[:k + 1])
                lift = (plan.t0_s + plan.dt_s * int(down[-1]) if down.size else
                        plan.lift_off_s if math.isfinite(plan.lift_off_s) else plan.t0_s)
                swing = {'swing_pos': tuple(float(x) for x in pos),
                         'swing_vel': tuple(float(x) for x in v),
                         'lift_off_s': min(lift, t_exec_s)}
                if contacts[1]:
                    left = swing['swing_pos'][:2]
                else:
                    right = swing['swing_pos'][:2]
                # the measured COM velocity holds the swing leg's momentum, which the
                # whole body adds again on top of the point mass's: take out the running
                # command's part of it
                ref_vel = self.planner.trigger.reference_state(t_exec_s)[1]
                vel = (vel[0] - (float(ref_vel[0]) - float(plan.com_vel[k, 0])),
                       vel[1] - (float(ref_vel[1]) - float(plan.com_vel[k, 1])))
        return PlannerState(zmp=(float(zmp[0]), float(zmp[1])), com=com, com_vel=vel,
                            left_sole=left, right_sole=right, time_s=t_exec_s,
                            left_contact=contacts[0], right_contact=contacts[1],
                            **swing).validated()

    def _continues_swing(self, plan: RecoveryPlan) -> bool:
        """
        Return True when a replan continues ``plan``'s swing instead of restarting it.

        Always for a walking plan and a recovery from a walk (``from_a_walk``, the hook
        ``walking_mode.WalkingMode`` provides: a walk is mostly single support); for a
        recovery from standing only with ``node.continue_swing`` (the design note
        swing_state.md).
        """
        return bool(self.params['node.continue_swing']) or self.from_a_walk(plan)

    if TYPE_CHECKING:  # WalkingMode's hook: it follows ReplanDecision in PlannerRuntime's bases
        def from_a_walk(self, plan: RecoveryPlan) -> bool: ...
        recovering_by_steps: bool   # WalkingMode's: a recovery from a walk takes steps

    def _zero_step_allowed(self) -> bool:
        """Return False while a push in a walking double support is recovered by steps."""
        return not self.recovering_by_steps

    def _replan(self, state, now_r, res, t_start) -> None:
        """
        Take the decision of a trigger: plan from ``state`` predicted to the act time.

        The trigger tick's stage of the pipeline (``trigger_pipeline``): the act time is
        that of a window sent ``PIPELINE_TICKS`` later, when the next tick builds the
        plan's first window and concludes (``_conclude``). ``now_r``: now (s, robot
        clock); ``t_start``: the tick's start (``time.perf_counter`` s).
        """
        reason = self.planner.trigger.last_reason
        self.replan_reasons[reason] = self.replan_reasons.get(reason, 0) + 1
        t_exec = self.recorded_act_times.pop(stamp_key(state.time_s), None)
        if t_exec is None:
            t_exec = self.act_time_s(now_r, PIPELINE_TICKS)
        before = self.planner.trigger.snapshot()
        plan = self.planner.replan(self.predicted_state(state, t_exec),
                                   zero_step=self._zero_step_allowed())
        self.replans += 1
        res.replanned, res.plan, res.stage = True, plan, 'decision'
        res.events.append(f'replan t={now_r:.3f}s ({reason}) cost={plan.cost:.3f} '
                          f'steps={len(plan.footsteps)} feasible={plan.feasible}')
        # retry only with samples taken once this plan would have acted
        self._judge_from_s, self._refine_plan = t_exec, None
        self._pending_replan = PendingReplan(state, reason, now_r, t_exec, before, t_start,
                                             plan)

    def _conclude(self, pending: PendingReplan, plan, window, now_r, res) -> None:
        """
        Adopt ``plan`` and send its first ``window``, or keep the running plan.

        The plan is adopted if its first window is feasible or nothing runs (the order of
        the module doc); the decision's text says which, and whether the least bad went out.
        The decision is dated with the trigger tick's act time (a replay dates its plans
        from it); a plan of the retry ladder starts later, at its own (``plan.t0_s``).
        """
        keep = not window.feasible and self._running_at(pending.act_s)
        least_bad = not window.feasible and not keep and self._within_joint_limits(window)
        what = 'kept the running plan' if keep else \
            'adopted the least-bad window' if least_bad else 'adopted'
        res.outputs.append(('planner_decision', ma.decision_to_time_reference(DecisionRecord(
            pending.state.time_s, pending.act_s, f'{pending.reason}: {what}'))))
        self._judge_from_s = max(self._judge_from_s, plan.t0_s)
        if keep:   # the running trajectory, feasible or the least bad, beats an infeasible one
            self.planner.trigger.restore(pending.before)
            self.planner.last_plan = self.plan
            self.kept_running += 1
            res.events.append(f'kept the running plan: first window infeasible: '
                              f'{window.reason}')
            return
        if not window.feasible and not least_bad:   # nothing runs: adopted, nothing sent
            res.events.append(f'first window infeasible, nothing sent: {window.reason}')
        else:
            if self.act_time_s(now_r) > plan.t0_s + 1e-9:   # a late tick ate the margin
                self.late_first_windows += 1
            self._send_first_window(plan, window, least_bad, now_r, res)
            self._refine_plan = plan
        self._adopt(plan, window, now_r, res, window.feasible or least_bad,
                    least_bad or not plan.feasible)

    def _send_first_window(self, plan, window, least_bad, now_r, res) -> None:
        """
        Send ``window``, the first of ``plan``, and follow it (``now_r``: now, s).

        ``least_bad``: it is infeasible, and sent because nothing feasible runs and it is
        within the joint limits (``_within_joint_limits``): standing still, the robot falls.
        """
        if least_bad:
            self.least_bad_sent += 1
            res.events.append(f'first window infeasible ({window.reason}): sent as the least '
                              'bad, nothing feasible runs and it is within the joint limits')
        res.outputs.append(('joint_trajectory', self._builder.build(
            window, 0, window.n_frames, stamp_s=plan.t0_s)))
        self.output_delay.sent(plan.t0_s, now_r)
        self._follow(window)
        if self._echoes_seen:  # judge the new command's samples once it is followed
            self._judge_from_s, self._awaiting = math.inf, plan.t0_s

    def _within_joint_limits(self, joint_plan) -> bool:
        """
        Return True if the bridge would take ``joint_plan`` (a window or the full horizon).

        Every frame within the URDF position (rad) and velocity (rad/s) limits, which the
        bridge refuses a trajectory past, and both legs at their targets: an unreachable
        frame's posture is the IK's last guess, not the motion planned.
        """
        q, v = joint_plan.positions, joint_plan.velocities
        if UNREACHABLE in joint_plan.reason or q.size == 0:
            return False
        if not (np.isfinite(q).all() and np.isfinite(v).all()):
            return False
        wb = self.whole_body
        return bool((q >= wb.lower).all() and (q <= wb.upper).all()
                    and (np.abs(v) <= wb.velocity_limit).all())

    def _commanding(self) -> bool:
        """Return True while the robot follows a feasible trajectory of the running plan."""
        return self.plan is not None and self._sent_plan is self.plan

    def _running_at(self, t_exec_s: float) -> bool:
        """Return True if a running plan still moves the robot at ``t_exec_s`` (s, robot)."""
        return self._commanding() and self._steps_ahead(t_exec_s)

    def _steps_ahead(self, t_exec_s: float) -> bool:
        """
        Return True if the running plan still has a landing after ``t_exec_s`` (s, robot).

        Once its last foot is down, what is left of a plan is standing on its final support,
        which the bridge's hold at the end does as well: such a plan is no reason to keep
        the robot from a new replan's window, feasible or the least bad (the design note
        soak.md).
        """
        steps = self.plan.footsteps if self.plan is not None else ()
        return bool(steps) and steps[-1].t_land_s > t_exec_s

    def _adopt(self, plan, window, now_r, res, sent: bool, fallback: bool) -> None:
        """
        Make ``plan`` the running plan: its whole-body job, streaming, and pictures.

        ``sent``: its first ``window`` went out; ``fallback``: it is the least bad there was
        (that window infeasible, or the plan past its step limits), so its full horizon is
        streamed even if infeasible, as long as the bridge takes it (``window_streaming``).
        """
        self.plan, self.joint_plan = plan, None
        self._sent_plan = plan if sent else None
        self._least_bad = sent and fallback
        self._job = self.whole_body.job(plan)
        # the next window must be at the bridge before the first one runs out
        self._next_window_s = plan.t0_s + max(
            window.n_frames * window.dt_s - 2.0 * (self.act_time_s(now_r) - now_r), 0.0)
        stride = self.params['node.path_stride']
        fid = self.frame_id
        if self._footsteps_due is not None:  # back-to-back replans: no decision goes unsaid
            res.outputs.append(self._footsteps_due())
        # the decision itself goes out in the next tick (a Path is slow to build: see the
        # design note), the pictures of it once the whole body is done
        self._footsteps_due = lambda: ('planned_footsteps', ma.footsteps_to_path(plan, fid))
        # (topic, pieces): each next() builds ``chunk_poses`` (40) poses, None until the message
        self._pending = [
            ('planned_footstep_markers', _once(ma.footsteps_to_markers, plan, fid, now_r)),
            ('planned_com', _later(ma.plan_path_pieces, plan, 'com', fid, stride)),
            ('planned_zmp', _later(ma.plan_path_pieces, plan, 'zmp', fid, stride)),
        ]

    if TYPE_CHECKING:  # WindowStreaming's (PlannerRuntime has both mixins)
        def _follow(self, sent) -> None: ...
