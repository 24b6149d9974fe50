# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Deferred work and streaming: the rest of the whole body, the pictures, the windows.

A mixin of :class:`~footstep_planner.runtime.planner_runtime.PlannerRuntime`. A tick without
a trigger spends at most ``node.work_budget_s`` on the full-horizon whole-body job (the
iterative ZMP correction on the multi-link model, paper III-B), else builds one piece of the
deferred visualisation messages, and streams the trajectory in overlapping windows, one every
``node.window_period_s``, each reaching ``node.window_lead_s`` ahead and sent early enough for
the output delay. When the first window
is about to run out before the full trajectory is done, the job is finished at once (a late
whole body: the tick overruns, the robot keeps moving).
"""
from __future__ import annotations

import math
import time
from typing import Callable, cast, TYPE_CHECKING

from footstep_planner.optimizer.planner import FootPlacementPlanner
from footstep_planner.timing.latency import OutputDelay
from footstep_planner.types import JointPlan, RecoveryPlan
from footstep_planner.whole_body.job import WholeBodyJob
import msg_adapters as ma


class WindowStreaming:
    """Advance the deferred work and stream overlapping windows of the joint trajectory."""

    params: dict
    planner: FootPlacementPlanner
    dt_s: float
    plan: RecoveryPlan | None
    joint_plan: JointPlan | None
    late_whole_body: int
    output_delay: OutputDelay
    least_bad_sent: int
    _least_bad: bool
    _builder: ma.TrajectoryBuilder
    _job: WholeBodyJob | None
    _next_window_s: float
    _stream_n: int
    _pending: list
    _footsteps_due: Callable[[], tuple] | None

    def _stream_frames(self) -> int:
        """
        Return the frames of one streamed window, both ends in.

        ``node.window_lead_s``, at least two window periods: a window goes out every period,
        so the bridge holds between the lead less a period and the lead of trajectory; a
        planner stalled for less than that (an executor starved of the CPU) leaves the
        robot moving (the design note soak.md).
        """
        lead_s = max(2 * self.params['node.window_period_s'], self.params['node.window_lead_s'])
        return int(round(lead_s / self.dt_s)) + 1

    def _background(self, now_r, res, t_start) -> None:
        """
        Spend a non-trigger tick: footsteps due, deferred work, then a window if due.

        The deferred work gets what is left of ``node.work_budget_s`` after this tick's work
        so far (``t_start``: the tick's start, ``time.perf_counter`` s), e.g. a refined first
        window: at least one piece.
        """
        budget = self.params['node.work_budget_s'] - (time.perf_counter() - t_start)
        if self._footsteps_due is not None:
            res.outputs.append(self._footsteps_due())
            self._footsteps_due = None
        if self._job is not None:
            pieces = (self.params['node.work_pieces_per_tick']
                      if self.params['node.deterministic_work'] else None)
            if self._job.step(budget, max_pieces=pieces) and self._finish_job(res):
                # send it now, not at the next window period: the first window and the
                # full horizon are corrected apart and their commanded DCMs drift apart
                # (eq. 30 sees different futures), a step the robot and the trigger both
                # see (sizes in the design note)
                self._next_window_s = now_r
        elif self._pending:
            topic, pieces = self._pending[-1]
            msg = next(pieces)
            if msg is not None:
                self._pending.pop()
                res.outputs.append((topic, msg))
        if now_r >= self._next_window_s and self.plan is not None:
            self._stream_window(now_r, res)

    def _arrival_s(self, now_r: float) -> float:
        """
        Return when a message published in this tick reaches the bridge (s, robot clock).

        The measured output delay after ``now_r`` (now, s, robot clock), without the rest of
        this tick: a window starting a little early has its first moments skipped by the
        bridge, one starting late would be joined from the current command instead.
        """
        return now_r + self.output_delay.estimate_s

    def _stream_window(self, now_r, res) -> None:
        """
        Send the window of the full trajectory from where the bridge will be when it arrives.

        It starts at the frame due when it reaches the bridge (``_arrival_s``), not at
        ``now_r`` (s, robot clock): the bridge skips what is past (JTC semantics), so a
        window from now would lose one output delay of its two periods. The next goes out a
        period later, long before this one runs out (``_stream_frames``).
        """
        self._next_window_s = now_r + self.params['node.window_period_s']
        if self.joint_plan is None and self._job is not None:
            # deadline: the first window runs out before the next period; finishing the
            # whole body now overruns this tick but keeps the robot moving
            self.late_whole_body += 1
            while not self._job.step(1.0):
                pass
            self._finish_job(res)
        source = self.joint_plan
        if source is None:
            return  # nothing feasible to send: the bridge holds the last point
        # (a plan stamped ahead of its arrival starts in the future: its window then starts
        # at its first frame)
        first = max(0, int((self._arrival_s(now_r) - source.t0_s) / source.dt_s + 1e-9))
        if first >= source.n_frames - 1:
            self._next_window_s = math.inf  # the end was sent; the bridge holds it
            return
        stop = min(first + self._stream_n, source.n_frames)
        res.outputs.append(('joint_trajectory',
                            self._builder.build(source, first, stop, stamp_s=source.t0_s)))
        self._follow(source)

    def _finish_job(self, res) -> bool:
        """
        Take the finished full-horizon job's result: True if it is to be streamed.

        A feasible result becomes ``joint_plan``; so does an infeasible one of a plan sent as
        the least bad there was (``ReplanDecision._adopt``), when the bridge would take it
        (``_within_joint_limits``): else the bridge holds mid-step at its first window's end.
        Otherwise an event says why nothing is streamed.
        """
        job = self._job
        assert job is not None  # called only while a job runs
        full, self._job = cast(JointPlan, job.result), None  # job.py types it None
        if full.feasible:
            self.joint_plan = full
            return True
        if self._least_bad and self._within_joint_limits(full):
            res.events.append(f'whole body infeasible ({full.reason}): streamed as the least '
                              'bad, after its first window')
            self.joint_plan = full
            return True
        res.events.append(f'whole body infeasible: {full.reason}')
        return False

    def _follow(self, sent) -> None:
        """
        Make the trigger compare the measured state with the motion just sent to the robot.

        That is its multi-link COM, not the plan's point mass (``optimizer.trigger``).
        """
        if getattr(sent, 'com_multilink', None) is not None and len(sent.com_multilink):
            self.planner.trigger.follow_command(sent.t0_s, sent.dt_s, sent.com_multilink,
                                                sent.com_vel_multilink)

    if TYPE_CHECKING:  # ReplanDecision's (PlannerRuntime has both mixins)
        def _within_joint_limits(self, joint_plan) -> bool: ...
