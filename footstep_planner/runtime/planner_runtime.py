# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner node's 1 ms tick, free of rclpy: inputs -> trigger -> replan -> messages.

The node, the bag replay and the benchmarks all call this same code, so a figure measured
offline is the figure of the live node. Time is explicit: samples are stamped on the robot's
clock, which is the planner's clock plus ``node.clock_offset_s``; plans are dated on the
robot's clock. Each ``tick(now_s)``:

1. checks that every input is present (received within ``node.input_timeout_s``) and takes
   the bridge's command echoes: they, and the echoes of the output probes, measure the
   output delay (``input_judging``);
2. shows the trigger (paper V) every COM sample received since the last tick, each with the
   ZMP and forces of its stamp (``input_judging``);
3. on a trigger predicts the state at the time the new command will act and plans from
   there (the decision); the next tick builds the first window of the whole-body
   trajectory and sends it, so no tick does more than one heavy stage, and the act time
   counts that tick (``trigger_pipeline``); a replan whose first window is infeasible
   leaves a feasible running plan in place, and with none running the window to send is
   chosen by a stated order, slower first steps first, one stage a tick
   (``replan_decision``, ``trigger_pipeline``); while the pipeline runs no sample is
   judged; the window is corrected within ``whole_body.window_max_iterations`` (the
   window tick's budget), and the tick after it sends it again corrected to the full cap,
   before it acts;
4. otherwise spends at most ``node.work_budget_s`` on the rest of the 5 s whole-body
   trajectory and streams it in overlapping windows, each sent early enough for the output
   delay (``window_streaming``);
5. publishes each decision (``planner_decision``), the replan's footsteps in the next tick,
   the planned paths one per tick once the whole body is done, and diagnostics (with input
   ages and output delays) at ``node.diagnostics_period_s`` (``diagnostics``);
6. every ``node.probe_period_s`` (not in a replan's tick) sends an output probe, which the
   bridge echoes at once: the output delay is measured from start-up on, before the first
   trajectory (sent after the push) could measure it.

Ticks allocate little: the outputs list and the ring buffers are reused, the trajectory
messages come from a pool, and nothing logs.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
import time

from footstep_planner.config import resolve
from footstep_planner.exceptions import InputError
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.runtime.diagnostics import RuntimeDiagnostics
from footstep_planner.runtime.input_buffer import INPUT_ROLES, InputBuffer
from footstep_planner.runtime.input_judging import InputJudging
from footstep_planner.runtime.params import all_param_specs, RUNTIME_PARAMS
from footstep_planner.runtime.replan_decision import ReplanDecision
from footstep_planner.runtime.sole_estimator import SoleEstimator
from footstep_planner.runtime.trigger_pipeline import PendingReplan, TriggerPipeline
from footstep_planner.runtime.walking_mode import WalkingMode
from footstep_planner.runtime.window_streaming import WindowStreaming
from footstep_planner.timing.latency import DelayStats, OutputDelay
from footstep_planner.timing.tick_stats import TickStats
from footstep_planner.types import ECHO_PROBE, OutputProbe, RecoveryPlan
from footstep_planner.whole_body.generator import WholeBodyGenerator
import msg_adapters as ma

#: role -> default topic name (relative, remappable in the node)
INPUT_TOPICS = {role: role for role in INPUT_ROLES}


@dataclass
class TickResult:
    """What one tick produced. Reused from tick to tick: consume it before the next one."""

    outputs: list = field(default_factory=list)   # (topic, ros message) to publish now
    replanned: bool = False
    plan: object = None                           # the RecoveryPlan of this tick's replan
    stage: str = ''                               # the trigger pipeline's stage, if any
    events: list = field(default_factory=list)    # short strings, for replay summaries
    duration_s: float = 0.0


class PlannerRuntime(InputJudging, ReplanDecision, TriggerPipeline, WindowStreaming,
                     RuntimeDiagnostics, WalkingMode):
    """
    Latest inputs -> trigger -> replan -> whole body -> messages, one tick at a time.

    Takes the bridge's ``command_echo`` input (``accepts_command_echo``) when it comes. The
    methods live in one mixin per stage (see the module doc); the state lives here.

    Args:
        params: flat dotted parameters (``config.load_param_file``); every module's specs
            validate their own section, ``node.*`` strictly (unknown names refused).

    Raises:
        ConfigurationError: for a parameter out of its range or unknown.

    """

    accepts_command_echo = True

    def __init__(self, params: dict | None = None):
        params = dict(params or {})
        self.params = resolve(RUNTIME_PARAMS, params, strict_prefixes=('node.',))
        p = self.params
        self.planner = FootPlacementPlanner(params)
        self.whole_body = WholeBodyGenerator(params)
        self.joint_names = tuple(self.whole_body.joint_names)
        self.frame_id = p['node.frame_id']
        self.dt_s = self.planner.lq.dt_s
        first = int(round(self.whole_body.params['whole_body.window_s'] / self.dt_s)) + 1
        self._stream_n = self._stream_frames()   # frames of a streamed window (fixed)
        self._builder = ma.TrajectoryBuilder(max_points=max(first, self._stream_n),
                                             n_buffers=3)
        self.inputs = InputBuffer(self.joint_names, p['node.input_timeout_s'])
        # work per tick and start-to-start periods (the executor's and the OS's jitter)
        self.stats = TickStats(p['node.stats_window_ticks'], p['node.tick_period_s'])
        self.replans = 0
        self.late_whole_body = 0        # times the full trajectory was forced at a deadline
        self.replan_latency_s = 0.0
        self.plan = None
        self.joint_plan = None          # the full corrected trajectory, once computed
        self._job = None
        # the plan whose first window the next tick finishes (refine_window)
        self._refine_plan: RecoveryPlan | None = None
        self._pending_replan: PendingReplan | None = None   # a trigger's pipeline in flight
        self.pipeline_ticks = 0         # ticks from the last trigger to its conclusion
        self.late_first_windows = 0     # first windows sent after their act time's tick
        self._next_window_s = math.inf
        self._pending = []              # deferred visualisation messages, one per tick
        self._footsteps_due = None      # the last replan's footsteps, for the next tick
        self._next_diag_s = -math.inf
        self._soles = None              # world (x, y) of l_sole, r_sole
        self._inputs_ok = False
        self._input_problem = 'waiting for inputs'
        self._result = TickResult()
        self._overruns_reported = 0
        self._stale_reported = 0
        self._refused_reported = 0
        self._sole_estimator = SoleEstimator()
        self.clock_offset_s = p['node.clock_offset_s']
        self.input_age = DelayStats(1000)          # COM sample ages when judged (s)
        # the node's I/O per tick outside tick() (draining inputs, publishing; s)
        self.io_stats = DelayStats(p['node.stats_window_ticks'])
        self.output_delay = OutputDelay(p['node.output_delay_s'], p['node.output_delay_window'],
                                        p['node.output_delay_percentile'])
        self._next_probe_s = -math.inf  # when the next output probe is due (s, robot clock)
        self.probes_sent = 0
        self.stale_samples = 0          # COM samples refused for planning: too old
        self.kept_running = 0           # infeasible replans that left the running plan
        self.least_bad_sent = 0         # infeasible windows sent: nothing feasible ran
        self._least_bad = False         # the running plan streams a least-bad trajectory
        self.echo_missing = 0           # new plans whose echo did not come in time
        self.replan_reasons = {}        # trigger reason -> count
        self._echoes_seen = False
        self._judge_from_s = -math.inf  # samples stamped earlier are not judged (robot clock)
        self._awaiting = None           # stamp (= act time, s) of a plan not echoed yet
        self._sent_plan = None          # the plan whose trajectory the robot follows
        # {sample stamp (ns): act time (s)} of decisions taken live (a replay of their
        # recording sets it), so a replan from such a sample is dated as it was live
        self.recorded_act_times = {}
        self._init_walking(params)      # walking_mode: the walker, idle until started

    # ------------------------------------------------------------- start-up
    @property
    def trajectory_builder(self) -> ma.TrajectoryBuilder:
        """Return the pooled builder of the ``joint_trajectory`` messages (the tick bench)."""
        return self._builder

    def warm_up(self) -> None:
        """Compile and exercise every hot path once (numba), before the node goes active."""
        self.planner.warm_up()
        self.whole_body.warm_up()
        state = PlannerState(zmp=(0.0, 0.0), com=(0.05, 0.0), com_vel=(0.3, 0.1),
                             left_sole=(0.0, 0.09), right_sole=(0.0, -0.09), time_s=1.0)
        plan = self.planner.replan(state)
        window = self.whole_body.first_window(plan)
        self._builder.build(window, 0, window.n_frames, stamp_s=plan.t0_s)
        self.whole_body.refine_window(plan)
        job = self.whole_body.job(plan)
        while not job.step(0.01):
            pass
        ma.plan_to_com_path(plan, self.frame_id, stride=self.params['node.path_stride'])
        self.planner.reset()
        self._warm_up_walking()

    def reset(self) -> None:
        """Forget the running plan (the robot stands again); inputs and counters stay."""
        self.planner.reset()
        self.plan = self.joint_plan = self._job = self._sent_plan = None
        self._refine_plan = self._pending_replan = None
        self._least_bad = False
        self._judge_from_s, self._awaiting = -math.inf, None
        self._off_plan_since_s = None
        self._pending = []
        self._footsteps_due = None
        self._next_window_s = math.inf
        self._soles = None
        self._reset_walking()

    def adopt_inputs(self, other: 'PlannerRuntime') -> None:
        """
        Carry the latest inputs and counters over from the runtime this one replaces.

        Not the soles: ``other``'s estimate dates from before its plans moved the feet, and this
        runtime has no plan to read them from, so it estimates them afresh. The output
        delay's measurements and the probes in flight carry over too.
        """
        self.inputs.adopt(other.inputs)
        self.output_delay.adopt(other.output_delay)
        self._next_probe_s = other._next_probe_s
        self.probes_sent = other.probes_sent

    # ------------------------------------------------------------------ tick
    def tick(self, now_s: float) -> TickResult:
        """
        Run one control period at ``now_s``: judge, replan or stream, report (module doc).

        Args:
            now_s: now (s, the planner's clock).

        Returns:
            The TickResult: the ``(topic, message)`` outputs to publish now, whether it
            replanned and the plan, events, and the tick's work (s). The object is reused:
            consume it before the next tick.

        """
        t_start = time.perf_counter()
        res = self._result
        res.outputs.clear()
        res.events.clear()
        res.replanned = False
        res.plan = None
        res.stage = ''
        now_r = now_s + self.clock_offset_s      # the same instant on the robot's clock
        self._input_problem = self.inputs.problem(now_s)
        self._inputs_ok = not self._input_problem
        if self._pending_replan is not None:   # a trigger's pipeline: its next stage only
            if not self._inputs_ok:
                self.inputs.com_backlog.clear()
            self._pipeline_tick(now_r, res)
        else:
            self._plain_tick(now_s, now_r, res, t_start)
        if now_s >= self._next_diag_s:
            self._next_diag_s = now_s + self.params['node.diagnostics_period_s']
            res.outputs.append(('/diagnostics', self.diagnostics_msg(now_s)))
        res.duration_s = time.perf_counter() - t_start
        self.stats.record(t_start, res.duration_s)
        return res

    def _plain_tick(self, now_s: float, now_r: float, res: TickResult, t_start: float) -> None:
        """
        Judge the samples and replan on a trigger, else refine, stream and probe.

        ``now_s``, ``now_r``: now on the planner's and the robot's clock (s); ``t_start``:
        the tick's start (``time.perf_counter`` s).
        """
        self._take_echoes(now_r)
        triggered = False
        if self._inputs_ok:
            try:
                state, triggered = self._judge(now_s, now_r)
            except InputError as exc:  # non-finite state: nothing reaches the motors
                self.reject('com_state', str(exc))
                self._inputs_ok = False
        else:
            self.inputs.com_backlog.clear()  # never judge samples from before an input gap
        triggered = self._walking_step(now_s, now_r, triggered, res)  # walking_mode
        if triggered:
            self._replan(state, now_r, res, t_start)   # the decision: its window next tick
            return
        if self._refine_plan is not None:
            res.stage = 'refinement'
            self._refine_window(res)
        self._background(now_r, res, t_start)
        self._probe(now_r, res)

    def _refine_window(self, res: TickResult) -> None:
        """
        Send the first window just sent again, corrected to the full cap.

        The tick that sends a first window corrects it within
        ``whole_body.window_max_iterations`` (its time budget); this tick, before that
        window acts (the act time leaves the output delay and ``node.command_margin_s``),
        finishes the correction and sends the window the full cap gives, under the same
        stamp, so the robot executes what an uncapped window would have been. A refinement
        that is not feasible is not sent: the feasible window sent stays.
        """
        plan, self._refine_plan = self._refine_plan, None
        if plan is None or plan is not self.plan or self._sent_plan is not plan:
            return
        window = self.whole_body.refine_window(plan)
        if window is None or not window.feasible:
            return
        res.outputs.append(('joint_trajectory', self._builder.build(
            window, 0, window.n_frames, stamp_s=plan.t0_s)))
        self._follow(window)

    def _probe(self, now_r: float, res: TickResult) -> None:
        """
        Send an output probe if one is due, stamped with its publication time.

        Its echo measures the output delay from that stamp (``now_r``: now, s, robot clock).
        Probes keep to the period's grid, so a late tick does not shift the later ones.
        """
        period_s = self.params['node.probe_period_s']
        if period_s <= 0.0 or now_r < self._next_probe_s:
            return
        self._next_probe_s += period_s
        if self._next_probe_s <= now_r:   # the first probe, or ticks stalled past one
            self._next_probe_s = now_r + period_s
        res.outputs.append(('output_probe', ma.probe_to_time_reference(OutputProbe(now_r))))
        self.output_delay.sent(now_r, now_r, ECHO_PROBE)
        self.probes_sent += 1


__all__ = ['all_param_specs', 'INPUT_TOPICS', 'PlannerRuntime', 'RUNTIME_PARAMS',
           'TickResult']
