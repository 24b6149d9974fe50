"""The planner node's 1 ms tick, free of rclpy: the node, the bag replay and the benchmarks
all call this same code, so a figure measured offline is the figure of the live node.

Each ``tick(now_s)``:

1. checks that every input is present and fresh (older than ``node.input_timeout_s`` stops
   replanning with a diagnostic error);
2. builds the planner state and asks the trigger (paper V: the body moved 0.03 m, or the
   measured state left the running plan);
3. on a trigger runs the DIRECT replan and the first window of the whole-body trajectory
   and returns it for publication in that same tick;
4. otherwise spends at most ``node.work_budget_s`` on the rest of the 5 s whole-body
   trajectory and streams it in overlapping windows (a 1000-point JointTrajectory takes
   ~6 ms to build and ~2 ms to publish from Python, far more than one tick);
5. publishes the replan's footsteps in the next tick, the planned paths one per tick once
   the whole body is done, and diagnostics at 1 Hz.

The trigger judges every COM sample received since the last tick, each with the ZMP and
force samples of its stamp, and the plan starts at that sample's stamp: the decisions are
a function of the sensor stream, not of when the ticks happen to run.

Ticks allocate little: the outputs list and the tick-duration ring buffer are reused, the
trajectory messages come from a pool, and nothing logs.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import msg_adapters as ma
from footstep_planner.config import resolve
from footstep_planner.exceptions import InputError
from footstep_planner.input_buffer import INPUT_ROLES, InputBuffer
from footstep_planner.planner import FootPlacementPlanner, PlannerState
from footstep_planner.runtime_params import RUNTIME_PARAMS, all_param_specs  # noqa: F401
from footstep_planner.sole_estimator import SoleEstimator
from footstep_planner.tick_stats import TickStats
from footstep_planner.whole_body import WholeBodyGenerator

#: role -> default topic name (relative, remappable in the node)
INPUT_TOPICS = {role: role for role in INPUT_ROLES}


def _once(build, *args):
    """A one-piece job in the form of ``msg_adapters.plan_path_pieces``."""
    yield build(*args)


@dataclass
class TickResult:
    """What one tick produced. Reused from tick to tick: consume it before the next one."""

    outputs: list = field(default_factory=list)   # (topic, ros message) to publish now
    replanned: bool = False
    plan: object = None                           # the RecoveryPlan of this tick's replan
    events: list = field(default_factory=list)    # short strings, for replay summaries
    duration_s: float = 0.0


class PlannerRuntime:
    """Latest inputs -> trigger -> replan -> whole body -> messages, one tick at a time.

    Args:
        params: flat dotted parameters (``config.load_param_file``); every module's specs
            validate their own section.
    """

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
        self._builder = ma.TrajectoryBuilder(max_points=max(first, self._stream_frames()),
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
        self._next_window_s = math.inf
        self._pending = []              # deferred visualisation messages, one per tick
        self._footsteps_due = None      # the last replan's footsteps, for the next tick
        self._next_diag_s = -math.inf
        self._soles = None              # world (x, y) of l_sole, r_sole
        self._inputs_ok = False
        self._input_problem = 'waiting for inputs'
        self._result = TickResult()
        self._overruns_reported = 0
        self._sole_estimator = SoleEstimator()

    def _stream_frames(self) -> int:
        return int(round(2 * self.params['node.window_period_s'] / self.dt_s)) + 1

    # ------------------------------------------------------------- start-up
    def warm_up(self) -> None:
        """Compile and exercise every hot path once (numba), before the node goes active."""
        self.planner.warm_up()
        self.whole_body.warm_up()
        state = PlannerState(zmp=(0.0, 0.0), com=(0.05, 0.0), com_vel=(0.3, 0.1),
                             left_sole=(0.0, 0.09), right_sole=(0.0, -0.09), time_s=1.0)
        plan = self.planner.replan(state)
        window = self.whole_body.first_window(plan)
        self._builder.build(window, 0, window.n_frames, stamp_s=plan.t0_s)
        job = self.whole_body.job(plan)
        while not job.step(0.01):
            pass
        ma.plan_to_com_path(plan, self.frame_id, stride=self.params['node.path_stride'])
        self.planner.reset()

    # ---------------------------------------------------------------- inputs
    def on_input(self, role: str, sample, now_s: float) -> bool:
        """Store the latest sample of an input (our types, from msg_adapters) received at
        ``now_s``; False (and a counted rejection) for a sample inconsistent with the robot,
        such as unknown joint names."""
        return self.inputs.store(role, sample, now_s)

    def reject(self, role: str, reason: str) -> bool:
        """Count an input that could not be used (the node calls this on AdapterError)."""
        return self.inputs.reject(role, reason)

    @property
    def latest(self) -> dict:
        return self.inputs.latest

    @property
    def rejected(self) -> dict:
        return self.inputs.rejected

    @property
    def last_rejection(self) -> str:
        return self.inputs.last_rejection

    def reset(self) -> None:
        """Forget the running plan (the robot stands again); inputs and counters stay."""
        self.planner.reset()
        self.plan = self.joint_plan = self._job = None
        self._pending = []
        self._footsteps_due = None
        self._next_window_s = math.inf
        self._soles = None

    def adopt_inputs(self, other: 'PlannerRuntime') -> None:
        """Carry the latest inputs and counters over from the runtime this one replaces.
        Not the soles: ``other``'s estimate dates from before its plans moved the feet, and
        this runtime has no plan to read them from, so it estimates them afresh."""
        self.inputs.adopt(other.inputs)

    def _contact(self, role: str, sample=None) -> bool:
        sample = self.latest[role] if sample is None else sample
        return float(sample.force[2]) > self.params['node.contact_force_n']

    def state_time_s(self, now_s: float, com=None) -> float:
        """The time of the planner state (s): the COM sample's own stamp (its sensor time),
        so the plan, its trajectory stamps and the trigger refer to when the robot was in
        that state, whatever the transport delay and timer jitter -- a live node and a
        replay of its recording then plan alike. A stamp off our clock by more than
        ``node.input_timeout_s`` (another clock: sim time, an unsynchronised robot) would
        misplace every trajectory, so the tick time is used then."""
        stamp_s = (self.latest['com_state'] if com is None else com).stamp_s
        if abs(now_s - stamp_s) <= self.params['node.input_timeout_s']:
            return stamp_s
        return now_s

    def _judge(self, now_s: float):
        """(state, triggered): show the trigger every COM sample received since the last
        tick, oldest first, each with the ZMP and forces of its stamp, until one calls for
        a replan (the rest wait for the next tick, to be judged against the new plan).
        Judging samples, not ticks, makes the decisions a function of the sample stream
        alone: a tick that comes late (timer jitter, an overrun) or a replay whose clock
        groups the samples differently takes the same decisions from the same samples."""
        state, wait_s = None, self.params['node.pair_wait_s']
        while True:
            judged = self.inputs.next_com(now_s, wait_s)
            if judged is None:
                break
            com, paired = judged
            state = self.planner_state(now_s, com, paired).validated()
            if self.planner.should_replan(state):
                return state, True
        return state, False

    def planner_state(self, now_s: float, com=None, paired=None) -> PlannerState:
        """The state of COM sample ``com`` with the ZMP and force samples ``paired``
        ({role: sample}; default: the latest of each)."""
        com = self.latest['com_state'] if com is None else com
        paired = paired or {}
        zmp = paired.get('zmp', self.latest['zmp']).position
        t_s = self.state_time_s(now_s, com)
        if self._soles is None:
            self._soles = self._sole_estimator.soles_xy(self.latest['joint_states'],
                                                        com.position)
        if self.plan is not None:  # the soles are where the running plan put them
            k = min(max(int((t_s - self.plan.t0_s) / self.plan.dt_s), 0),
                    self.plan.n_samples - 1)
            left, right = self.plan.left_sole[k, :2], self.plan.right_sole[k, :2]
        else:
            left, right = self._soles
        return PlannerState(zmp=(float(zmp[0]), float(zmp[1])),
                            com=(float(com.position[0]), float(com.position[1])),
                            com_vel=(float(com.velocity[0]), float(com.velocity[1])),
                            left_sole=(float(left[0]), float(left[1])),
                            right_sole=(float(right[0]), float(right[1])), time_s=t_s,
                            left_contact=self._contact('lfsensor', paired.get('lfsensor')),
                            right_contact=self._contact('rfsensor', paired.get('rfsensor')))

    # ------------------------------------------------------------------ tick
    def tick(self, now_s: float) -> TickResult:
        t_start = time.perf_counter()
        res = self._result
        res.outputs.clear()
        res.events.clear()
        res.replanned = False
        res.plan = None
        self._input_problem = self.inputs.problem(now_s)
        self._inputs_ok = not self._input_problem
        triggered = False
        if self._inputs_ok:
            try:
                state, triggered = self._judge(now_s)
            except InputError as exc:  # non-finite state: nothing reaches the motors
                self.reject('com_state', str(exc))
                self._inputs_ok = False
        else:
            self.inputs.com_backlog.clear()  # never judge samples from before an input gap
        if triggered:
            self._replan(state, now_s, res, t_start)
        else:
            self._background(now_s, res, t_start)
        if now_s >= self._next_diag_s:
            self._next_diag_s = now_s + self.params['node.diagnostics_period_s']
            res.outputs.append(('/diagnostics', self.diagnostics_msg(now_s)))
        res.duration_s = time.perf_counter() - t_start
        self.stats.record(t_start, res.duration_s)
        return res

    def _replan(self, state, now_s, res, t_start) -> None:
        plan = self.planner.replan(state)
        window = self.whole_body.first_window(plan)
        if window.feasible:
            res.outputs.append(('joint_trajectory', self._builder.build(
                window, 0, window.n_frames, stamp_s=plan.t0_s)))
            self._follow(window)
        self.replan_latency_s = time.perf_counter() - t_start
        self.replans += 1
        self.plan, self.joint_plan = plan, None
        self._job = self.whole_body.job(plan)
        self._next_window_s = plan.t0_s + self.params['node.window_period_s']
        stride = self.params['node.path_stride']
        fid = self.frame_id
        if self._footsteps_due is not None:  # back-to-back replans: no decision goes unsaid
            res.outputs.append(self._footsteps_due())
        # the decision itself goes out in the next tick (a Path takes ~50 us to build), the
        # pictures of it once the whole body is done
        self._footsteps_due = lambda: ('planned_footsteps', ma.footsteps_to_path(plan, fid))
        # (topic, pieces): each next() does ~40 poses of work, None until the message
        self._pending = [
            ('planned_footstep_markers', _once(ma.footsteps_to_markers, plan, fid, now_s)),
            ('planned_com', ma.plan_path_pieces(plan, 'com', fid, stride=stride)),
            ('planned_zmp', ma.plan_path_pieces(plan, 'zmp', fid, stride=stride)),
        ]
        res.replanned, res.plan = True, plan
        res.events.append(f'replan t={now_s:.3f}s cost={plan.cost:.3f} '
                          f'steps={len(plan.footsteps)} feasible={plan.feasible}')

    def _background(self, now_s, res, t_start) -> None:
        budget = self.params['node.work_budget_s']
        if self._footsteps_due is not None:
            res.outputs.append(self._footsteps_due())
            self._footsteps_due = None
        if self._job is not None:
            pieces = (self.params['node.work_pieces_per_tick']
                      if self.params['node.deterministic_work'] else None)
            if self._job.step(budget, max_pieces=pieces) and self._finish_job(res):
                # send it now, not at the next window period: the first window and the
                # full horizon are corrected apart and their commanded DCMs drift apart
                # (eq. 30 sees different futures): on the paper's push 0.5 cm at 50 ms,
                # 1.2 cm at 100 ms, a step the robot and the trigger both see
                self._next_window_s = now_s
        elif self._pending:
            topic, pieces = self._pending[-1]
            msg = next(pieces)
            if msg is not None:
                self._pending.pop()
                res.outputs.append((topic, msg))
        if now_s >= self._next_window_s and self.plan is not None:
            self._stream_window(now_s, res)

    def _stream_window(self, now_s, res) -> None:
        self._next_window_s = now_s + self.params['node.window_period_s']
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
        # (a plan stamped up to node.input_timeout_s ahead of our clock starts in the future:
        # its window then starts at its first frame)
        first = max(0, int((now_s - source.t0_s) / source.dt_s))
        if first >= source.n_frames - 1:
            self._next_window_s = math.inf  # the end was sent; the bridge holds it
            return
        stop = min(first + self._stream_frames(), source.n_frames)
        res.outputs.append(('joint_trajectory',
                            self._builder.build(source, first, stop, stamp_s=source.t0_s)))
        self._follow(source)

    def _finish_job(self, res) -> bool:
        """Take the finished full-horizon job's result: True if it is feasible (it becomes
        ``joint_plan``), else an event says why."""
        full, self._job = self._job.result, None
        if full.feasible:
            self.joint_plan = full
            return True
        res.events.append(f'whole body infeasible: {full.reason}')
        return False

    def _follow(self, sent) -> None:
        """The trigger compares the measured state with the motion just sent to the robot
        (its multi-link COM), not with the plan's point mass (``trigger``)."""
        if getattr(sent, 'com_multilink', None) is not None and len(sent.com_multilink):
            self.planner.trigger.follow_command(sent.t0_s, sent.dt_s, sent.com_multilink,
                                                sent.com_vel_multilink)

    # ----------------------------------------------------------- diagnostics
    def diagnostics(self, now_s: float) -> dict:
        """Figures of the last statistics window, as plain data."""
        ages = {role: (now_s - t if math.isfinite(t) else -1.0)
                for role, t in self.inputs.received_s.items()}
        summary = self.stats.summary_us()
        return {'tick_us': summary['work'], 'period_us': summary['period'],
                'overruns': self.stats.overruns, 'late_periods': self.stats.late_periods,
                'ticks': self.stats.ticks, 'replans': self.replans,
                'late_whole_body': self.late_whole_body,
                'replan_latency_us': self.replan_latency_s * 1e6,
                'rejected_inputs': dict(self.rejected), 'last_rejection': self.last_rejection,
                'input_age_s': ages, 'inputs_ok': self._inputs_ok,
                'input_problem': self._input_problem,
                'plan_feasible': None if self.plan is None else bool(self.plan.feasible)}

    def diagnostics_msg(self, now_s: float):
        d = self.diagnostics(now_s)
        tick = d['tick_us']
        values = {'tick_p50_us': f"{tick['p50']:.1f}", 'tick_p99_us': f"{tick['p99']:.1f}",
                  'tick_max_us': f"{tick['max']:.1f}", 'overruns': str(d['overruns']),
                  'ticks': str(d['ticks']), 'replans': str(d['replans']),
                  'late_whole_body': str(d['late_whole_body']),
                  'replan_latency_us': f"{d['replan_latency_us']:.1f}",
                  'rejected_inputs': str(sum(d['rejected_inputs'].values())),
                  'last_rejection': d['last_rejection']}
        values.update({f'input_age_{r}_s': f'{a:.4f}' for r, a in d['input_age_s'].items()})
        per = d['period_us']
        values.update({'period_p50_us': f"{per['p50']:.1f}", 'period_p99_us': f"{per['p99']:.1f}",
                       'period_max_us': f"{per['max']:.1f}", 'late_periods': str(d['late_periods'])})
        if not d['inputs_ok']:
            level, message = ma.ERROR, f"not replanning: {d['input_problem']}"
        elif d['plan_feasible'] is False:
            level, message = ma.WARN, 'last plan infeasible: ' + self.plan.reason
        elif d['overruns'] > self._overruns_reported:
            level, message = ma.WARN, (f"{d['overruns'] - self._overruns_reported} tick "
                                       f"overruns since the last report")
        else:
            level, message = ma.OK, 'ok'
        self._overruns_reported = d['overruns']
        return ma.diagnostics_to_msg(now_s, [('footstep_planner: tick', level, message,
                                              values)])
