# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The trigger's pipeline: one heavy stage per tick from the trigger to the first window sent.

A mixin of :class:`~footstep_planner.runtime.planner_runtime.PlannerRuntime`. A trigger in
tick k takes the decision (``ReplanDecision._replan``: the state predicted to the act time,
the replan); tick k+1 builds the plan's first whole-body window (capped at
``whole_body.window_max_iterations``), its message, and sends it or keeps the running plan
(``ReplanDecision._conclude``); the tick after that refines the window as before. The act
time counts that extra tick (``PIPELINE_TICKS``), so the window still reaches the bridge
before it acts.

With nothing running and the first window infeasible, the slower-first-step retry ladder
(``node.retry_first_step_time_min_s``) runs one stage a tick: a candidate's replan in one
tick, dated at the act time of a window sent in the next, and its window in that next tick.
The candidates, in the stated order: the rungs from the retry minimum down to the failed
plan's own first landing (``_retry_minima``), a rung within the step limits checked by its
window at once; then the rungs past the step limits, least cost first, each planned again
at its own act time; last the plan without a minimum, planned again, whose window goes
out as the least bad if the bridge would take it. Meanwhile the robot holds: only a robot
with nothing running retries (a running feasible plan is kept at tick k+1).

While a pipeline runs, its ticks judge no samples and take no echoes (they wait for the
tick after it, and are judged against the decision then), do no deferred work and send no
probes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import time
from typing import TYPE_CHECKING

from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.types import RecoveryPlan
from footstep_planner.whole_body.generator import WholeBodyGenerator
import numpy as np

#: ticks between the decision and the tick that sends its window (the window stage)
PIPELINE_TICKS = 1

#: earliest first landings a retry tries, from node.retry_first_step_time_min_s down to the
#: failed plan's own: each costs a replan tick (and a window tick when within the limits)
RETRY_TRIES = 5

#: the kinds of a candidate plan: the decision's own, a rung of the ladder, a rung past the
#: step limits planned again, the decision's plan planned again as the last resort
FIRST, RUNG, PAST, LAST = 'first', 'rung', 'past', 'last'


def _retry_minima(retry_s: float, first_s: float) -> list:
    """
    Return the earliest first landings a retry tries (s), slowest first.

    ``RETRY_TRIES`` of them, evenly from ``retry_s`` down to the failed plan's own first
    landing ``first_s`` (one, ``retry_s``, when that is not earlier).
    """
    if first_s >= retry_s:
        return [retry_s]
    return [float(t) for t in np.linspace(retry_s, first_s, RETRY_TRIES)]


@dataclass
class PendingReplan:
    """
    A trigger's decision in flight, from its tick to the tick that concludes it.

    Times in s on the robot's clock; ``t_start`` on ``time.perf_counter``.
    """

    state: PlannerState           # the sample the trigger fired on
    reason: str                   # the trigger's reason
    now_r: float                  # the trigger tick's time
    act_s: float                  # the act time of a window sent in the tick after it
    before: tuple                 # the trigger's snapshot from before the replan
    t_start: float                # the trigger tick's start
    plan: RecoveryPlan | None     # the candidate whose window the next stage builds, if any
    kind: str = FIRST             # the candidate's kind (module doc)
    t_min_s: float | None = None  # its earliest first landing (s), None: the planner's own
    ticks: int = 0                # ticks since the trigger tick
    failed: str = ''              # why the decision's first window was infeasible
    queue: list = field(default_factory=list)   # (kind, t_min_s or None) to plan
    past: list = field(default_factory=list)    # (cost, t_min_s) of rungs past the limits
    tried: list = field(default_factory=list)   # what each rung gave, for the event

    def act_time_s(self, now_r: float) -> float:
        """Return the act time of a plan made at ``now_r`` whose window goes out a tick later."""
        return self.act_s + (now_r - self.now_r)


class TriggerPipeline:
    """Run a trigger's decision one stage per tick (module doc)."""

    params: dict
    planner: FootPlacementPlanner
    whole_body: WholeBodyGenerator
    _pending_replan: PendingReplan | None

    def _pipeline_tick(self, now_r: float, res) -> None:
        """
        Run the next stage of the trigger's pipeline in this tick (``now_r``: s, robot clock).

        A window stage after a candidate's replan, else the next candidate's replan.
        """
        pending = self._pending_replan
        assert pending is not None   # called only while one runs
        pending.ticks += 1
        if pending.plan is not None:
            res.stage = f'{pending.kind} window'
            self._window_stage(pending, now_r, res)
        else:
            res.stage = f'{pending.queue[0][0]} replan'
            self._plan_stage(pending, now_r, res)

    def _window_stage(self, pending: PendingReplan, now_r: float, res) -> None:
        """Build the candidate's first window: conclude, or go on down the ladder."""
        plan, pending.plan = pending.plan, None
        assert plan is not None   # a window stage follows a candidate's replan
        window = self.whole_body.first_window(plan)
        if window.feasible:
            if pending.kind != FIRST:
                res.events.append(self._retry_event(pending, window))
            self._finish(pending, plan, window, now_r, res)
        elif pending.kind == FIRST and plan.feasible and plan.footsteps and \
                not self._running_at(pending.act_s) and \
                self.params['node.retry_first_step_time_min_s'] > 0.0:
            pending.failed = window.reason
            first_s = plan.footsteps[0].t_land_s - plan.t0_s
            pending.queue = [(RUNG, t) for t in _retry_minima(
                self.params['node.retry_first_step_time_min_s'], first_s)]
        elif pending.kind == FIRST or pending.kind == LAST:
            if pending.kind == LAST:
                res.events.append(self._retry_event(pending, window))
            self._finish(pending, plan, window, now_r, res)
        else:
            pending.tried.append(f'>= {pending.t_min_s:.3f} s: {window.reason}')
            self._queue_after_the_rungs(pending)

    def _plan_stage(self, pending: PendingReplan, now_r: float, res) -> None:
        """Plan the next candidate from the trigger's sample, dated at its own act time."""
        kind, t_min_s = pending.queue.pop(0)
        act_s = pending.act_time_s(now_r)
        predicted = self.predicted_state(pending.state, act_s)
        plan = self.planner.replan(predicted, first_step_time_min_s=t_min_s,
                                   zero_step=self._zero_step_allowed())
        pending.kind, pending.t_min_s = kind, t_min_s
        if kind == RUNG and not plan.feasible:   # past the step limits: checked later
            pending.tried.append(f'>= {t_min_s:.3f} s past the step limits')
            pending.past.append((plan.cost, t_min_s))
            self._queue_after_the_rungs(pending)
            return
        pending.plan = plan

    @staticmethod
    def _queue_after_the_rungs(pending: PendingReplan) -> None:
        """Once the rungs are done, queue those past the limits, least cost first, then LAST."""
        if pending.queue:
            return
        if pending.kind == RUNG:
            pending.queue = [(PAST, t) for _, t in sorted(pending.past, key=lambda c: c[0])]
        if not pending.queue and pending.kind != LAST:
            pending.queue = [(LAST, None)]

    @staticmethod
    def _retry_event(pending: PendingReplan, window) -> str:
        """Return the event that says what the ladder sent (``window``: the candidate's)."""
        head = f'first window infeasible ({pending.failed}); retried'
        if pending.kind == RUNG:
            return f'{head} with the first landing >= {pending.t_min_s:.3f} s: feasible'
        if pending.kind == PAST:
            return (f'{head}: no plan within the step limits has a feasible window; the '
                    f'first landing >= {pending.t_min_s:.3f} s is past them with a feasible '
                    'whole body: sent')
        return f"{head} with the first landing {'; '.join(pending.tried)}"

    def _finish(self, pending: PendingReplan, plan, window, now_r: float, res) -> None:
        """Conclude the pipeline with ``plan`` and its first ``window`` (``_conclude``)."""
        self._pending_replan = None
        self._conclude(pending, plan, window, now_r, res)
        self.pipeline_ticks = pending.ticks
        self.replan_latency_s = time.perf_counter() - pending.t_start

    if TYPE_CHECKING:  # ReplanDecision's (PlannerRuntime has both mixins)
        replan_latency_s: float
        pipeline_ticks: int

        def predicted_state(self, state: PlannerState, t_exec_s: float) -> PlannerState: ...

        def _running_at(self, t_exec_s: float) -> bool: ...

        def _zero_step_allowed(self) -> bool: ...

        def _conclude(self, pending: PendingReplan, plan, window, now_r: float,
                      res) -> None: ...
