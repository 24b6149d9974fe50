"""The planner node's 1 ms tick, free of rclpy: the node, the bag replay and the benchmarks
all call this same code, so a figure measured offline is the figure of the live node.

Time is explicit: samples are stamped on the robot's clock, which is the planner's clock
plus ``node.clock_offset_s``; plans are dated on the robot's clock. Each ``tick(now_s)``:

1. checks that every input is present (received within ``node.input_timeout_s``) and takes
   the bridge's command echoes (which trajectory it follows since when; they measure the
   output delay);
2. shows the trigger (paper V: the body moved 0.03 m, or the measured state left the
   command) every COM sample received since the last tick, each with the ZMP and forces
   of its stamp; a sample older than ``node.max_input_age_s`` is refused for planning
   (counted), and samples taken before the last new command acted are not judged (they
   show the old command, which the replan already answered: one disturbance, one replan);
3. on a trigger predicts the state at the time the new command will act (now + the
   measured output delay + a margin; ``prediction``), plans from there, and returns the
   first window of the whole-body trajectory; a replan whose first window is infeasible
   leaves a feasible running plan in place;
4. otherwise spends at most ``node.work_budget_s`` on the rest of the 5 s whole-body
   trajectory and streams it in overlapping windows, each sent early enough for the
   output delay;
5. publishes each decision (``planner_decision``: the sample planned from and the act
   time, so a replay of the recording dates its plans as live), the replan's footsteps in
   the next tick, the planned paths one per tick once
   the whole body is done, and diagnostics (with input ages and output delays) at 1 Hz.

Ticks allocate little: the outputs list and the ring buffers are reused, the trajectory
messages come from a pool, and nothing logs.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import msg_adapters as ma
from footstep_planner.config import resolve
from footstep_planner.exceptions import InputError
from footstep_planner.input_buffer import INPUT_ROLES, InputBuffer
from footstep_planner.latency import DelayStats, OutputDelay, stamp_key
from footstep_planner.planner import FootPlacementPlanner, PlannerState
from footstep_planner.prediction import command_zmp_pieces, lipm_forward
from footstep_planner.runtime_params import RUNTIME_PARAMS, all_param_specs  # noqa: F401
from footstep_planner.sole_estimator import SoleEstimator
from footstep_planner.tick_stats import TickStats
from footstep_planner.types import DecisionRecord
from footstep_planner.whole_body import WholeBodyGenerator

#: role -> default topic name (relative, remappable in the node)
INPUT_TOPICS = {role: role for role in INPUT_ROLES}


def _once(build, *args):
    """A one-piece job in the form of ``msg_adapters.plan_path_pieces``."""
    yield build(*args)


def _later(pieces, *args):
    """``pieces(*args)`` (a job in the form of ``msg_adapters.plan_path_pieces``) set up at
    its first ``next()``, in a later tick, instead of in the tick that makes it."""
    yield from pieces(*args)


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

    Takes the bridge's ``command_echo`` input (``accepts_command_echo``) when it comes.

    Args:
        params: flat dotted parameters (``config.load_param_file``); every module's specs
            validate their own section.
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
        self._stale_reported = 0
        self._sole_estimator = SoleEstimator()
        self.clock_offset_s = p['node.clock_offset_s']
        self.input_age = DelayStats(1000)          # COM sample ages when judged (s)
        # the node's I/O per tick outside tick() (draining inputs, publishing; s)
        self.io_stats = DelayStats(p['node.stats_window_ticks'])
        self.output_delay = OutputDelay(p['node.output_delay_s'])
        self.stale_samples = 0          # COM samples refused for planning: too old
        self.kept_running = 0           # infeasible replans that left the running plan
        self.echo_missing = 0           # new plans whose echo did not come in time
        self.replan_reasons = {}        # trigger reason -> count
        self._echoes_seen = False
        self._judge_from_s = -math.inf  # samples stamped earlier are not judged (robot clock)
        self._awaiting = None           # (plan stamp, act time) of a plan not echoed yet
        self._sent_plan = None          # the plan whose trajectory the robot follows
        # {sample stamp (ns): act time (s)} of decisions taken live (a replay of their
        # recording sets it), so a replan from such a sample is dated as it was live
        self.recorded_act_times = {}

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
        self.plan = self.joint_plan = self._job = self._sent_plan = None
        self._judge_from_s, self._awaiting = -math.inf, None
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

    def _take_echoes(self, now_r: float) -> None:
        """Read the bridge's command echoes: they measure the output delay, and the echo
        of the newest plan says from when its samples show the new command. Without an
        echo within ``node.echo_wait_s`` of the act time, judging resumes at that time."""
        echoes = self.inputs.echoes
        while echoes:
            echo = echoes.popleft()
            self._echoes_seen = True
            self.output_delay.echoed(echo)
            if self._awaiting is not None and \
                    stamp_key(echo.trajectory_stamp_s) == stamp_key(self._awaiting[0]):
                self._judge_from_s = max(self._awaiting[1], echo.stamp_s)
                self._awaiting = None
        if self._awaiting is not None and \
                now_r > self._awaiting[1] + self.params['node.echo_wait_s']:
            self.echo_missing += 1
            self._judge_from_s = self._awaiting[1]
            self._awaiting = None

    def _judge(self, now_s: float, now_r: float):
        """(state, triggered): show the trigger every COM sample received since the last
        tick, oldest first, each with the ZMP and forces of its stamp, until one calls for
        a replan (the rest wait for the next tick, to be judged against the new plan).
        Judging samples, not ticks, makes the decisions a function of the sample stream
        alone. Too old a sample is refused; one taken before the last new command acted
        is skipped (``_judge_from_s``)."""
        state, wait_s = None, self.params['node.pair_wait_s']
        max_age_s = self.params['node.max_input_age_s']
        while True:
            judged = self.inputs.next_com(now_s, wait_s)
            if judged is None:
                break
            com, paired = judged
            age_s = now_r - com.stamp_s
            self.input_age.record(age_s)
            if age_s > max_age_s:
                self.stale_samples += 1
                continue
            if com.stamp_s < self._judge_from_s:
                continue
            state = self.planner_state(now_s, com, paired).validated()
            if self.planner.should_replan(state):
                return state, True
        return state, False

    def predicted_state(self, state: PlannerState, t_exec_s: float) -> PlannerState:
        """``state`` run forward to ``t_exec_s`` (robot clock) under the command the robot
        follows (``prediction``); soles and contacts where the running plan has them then."""
        plan = self.plan if self.planner.trigger.following else None
        command = None if plan is None else (plan.t0_s, plan.dt_s, plan.zmp_ref)
        pieces = command_zmp_pieces(state.zmp, state.time_s, t_exec_s, command)
        if not pieces:
            return state
        com, vel = lipm_forward(state.com, state.com_vel, pieces, self.planner.omega)
        zmp = pieces[-1][0]
        left, right = state.left_sole, state.right_sole
        contacts = (state.left_contact, state.right_contact)
        if plan is not None:
            k = min(max(int((t_exec_s - plan.t0_s) / plan.dt_s), 0), plan.n_samples - 1)
            left = (float(plan.left_sole[k, 0]), float(plan.left_sole[k, 1]))
            right = (float(plan.right_sole[k, 0]), float(plan.right_sole[k, 1]))
            contacts = (bool(plan.left_contact[k]), bool(plan.right_contact[k]))
        return PlannerState(zmp=(float(zmp[0]), float(zmp[1])), com=com, com_vel=vel,
                            left_sole=left, right_sole=right, time_s=t_exec_s,
                            left_contact=contacts[0], right_contact=contacts[1]).validated()

    def planner_state(self, now_s: float, com=None, paired=None) -> PlannerState:
        """The state of COM sample ``com`` with the ZMP and force samples ``paired``
        ({role: sample}; default: the latest of each)."""
        com = self.latest['com_state'] if com is None else com
        paired = paired or {}
        zmp = paired.get('zmp', self.latest['zmp']).position
        t_s = com.stamp_s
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
        """One control period at ``now_s`` (s, the planner's clock); see the module doc."""
        t_start = time.perf_counter()
        res = self._result
        res.outputs.clear()
        res.events.clear()
        res.replanned = False
        res.plan = None
        now_r = now_s + self.clock_offset_s      # the same instant on the robot's clock
        self._take_echoes(now_r)
        self._input_problem = self.inputs.problem(now_s)
        self._inputs_ok = not self._input_problem
        triggered = False
        if self._inputs_ok:
            try:
                state, triggered = self._judge(now_s, now_r)
            except InputError as exc:  # non-finite state: nothing reaches the motors
                self.reject('com_state', str(exc))
                self._inputs_ok = False
        else:
            self.inputs.com_backlog.clear()  # never judge samples from before an input gap
        if triggered:
            self._replan(state, now_r, res, t_start)
        else:
            self._background(now_r, res, t_start)
        if now_s >= self._next_diag_s:
            self._next_diag_s = now_s + self.params['node.diagnostics_period_s']
            res.outputs.append(('/diagnostics', self.diagnostics_msg(now_s)))
        res.duration_s = time.perf_counter() - t_start
        self.stats.record(t_start, res.duration_s)
        return res

    def act_time_s(self, now_r: float) -> float:
        """When a trajectory published in this tick will act (s, robot clock): after this
        tick, the measured output delay and the margin."""
        p = self.params
        return (now_r + p['node.tick_period_s'] + self.output_delay.estimate_s
                + p['node.command_margin_s'])

    def _replan(self, state, now_r, res, t_start) -> None:
        """Plan from ``state`` predicted to the act time; adopt the plan if its first
        window is feasible or nothing feasible runs, else keep the running plan."""
        reason = self.planner.trigger.last_reason
        self.replan_reasons[reason] = self.replan_reasons.get(reason, 0) + 1
        t_exec = self.recorded_act_times.pop(stamp_key(state.time_s), None)
        if t_exec is None:
            t_exec = self.act_time_s(now_r)
        before = self.planner.trigger.snapshot()
        plan = self.planner.replan(self.predicted_state(state, t_exec))
        window = self.whole_body.first_window(plan)
        self.replans += 1
        res.replanned, res.plan = True, plan
        res.events.append(f'replan t={now_r:.3f}s ({reason}) cost={plan.cost:.3f} '
                          f'steps={len(plan.footsteps)} feasible={plan.feasible}')
        # retry only with samples taken once this plan would have acted
        self._judge_from_s = t_exec
        keep = not window.feasible and self._commanding()
        res.outputs.append(('planner_decision', ma.decision_to_time_reference(DecisionRecord(
            state.time_s, t_exec, f"{reason}: {'kept the running plan' if keep else 'adopted'}"))))
        if keep:
            self.planner.trigger.restore(before)
            self.kept_running += 1
            res.events.append(f'kept the running plan: first window infeasible: '
                              f'{window.reason}')
            self.replan_latency_s = time.perf_counter() - t_start
            return
        if window.feasible:
            res.outputs.append(('joint_trajectory', self._builder.build(
                window, 0, window.n_frames, stamp_s=plan.t0_s)))
            self.output_delay.sent(plan.t0_s, now_r)
            self._follow(window)
            if self._echoes_seen:  # judge the new command's samples once it is followed
                self._judge_from_s, self._awaiting = math.inf, (plan.t0_s, t_exec)
        self.replan_latency_s = time.perf_counter() - t_start
        self._adopt(plan, window, now_r, res)

    def _commanding(self) -> bool:
        """True while the robot follows a feasible trajectory of the running plan."""
        return self.plan is not None and self._sent_plan is self.plan

    def _adopt(self, plan, window, now_r, res) -> None:
        """Make ``plan`` the running plan: its whole-body job, streaming, and pictures."""
        self.plan, self.joint_plan = plan, None
        self._sent_plan = plan if window.feasible else None
        self._job = self.whole_body.job(plan)
        # the next window must be at the bridge before the first one runs out
        self._next_window_s = plan.t0_s + max(
            window.n_frames * window.dt_s - 2.0 * (self.act_time_s(now_r) - now_r), 0.0)
        stride = self.params['node.path_stride']
        fid = self.frame_id
        if self._footsteps_due is not None:  # back-to-back replans: no decision goes unsaid
            res.outputs.append(self._footsteps_due())
        # the decision itself goes out in the next tick (a Path takes ~50 us to build), the
        # pictures of it once the whole body is done
        self._footsteps_due = lambda: ('planned_footsteps', ma.footsteps_to_path(plan, fid))
        # (topic, pieces): each next() does ~40 poses of work, None until the message
        self._pending = [
            ('planned_footstep_markers', _once(ma.footsteps_to_markers, plan, fid, now_r)),
            ('planned_com', _later(ma.plan_path_pieces, plan, 'com', fid, stride)),
            ('planned_zmp', _later(ma.plan_path_pieces, plan, 'zmp', fid, stride)),
        ]

    def _background(self, now_r, res, t_start) -> None:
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
                self._next_window_s = now_r
        elif self._pending:
            topic, pieces = self._pending[-1]
            msg = next(pieces)
            if msg is not None:
                self._pending.pop()
                res.outputs.append((topic, msg))
        if now_r >= self._next_window_s and self.plan is not None:
            self._stream_window(now_r, res)

    def _stream_window(self, now_r, res) -> None:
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
        # (a plan stamped up to node.input_timeout_s ahead of our clock starts in the future:
        # its window then starts at its first frame)
        first = max(0, int((now_r - source.t0_s) / source.dt_s))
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
                'sample_age_ms': self.input_age.summary_ms(),
                'output_delay_ms': self.output_delay.stats.summary_ms(),
                'io_ms': self.io_stats.summary_ms(),
                'output_delay_estimate_s': self.output_delay.estimate_s,
                'stale_samples': self.stale_samples, 'kept_running': self.kept_running,
                'echo_missing': self.echo_missing, 'echoes_seen': self._echoes_seen,
                'replan_reasons': dict(self.replan_reasons),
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
        for key in ('sample_age_ms', 'output_delay_ms', 'io_ms'):
            values.update({f'{key[:-3]}_{q}_ms': f'{d[key][q]:.2f}' for q in ('p50', 'p99', 'max')})
        values.update({'stale_samples': str(d['stale_samples']),
                       'kept_running': str(d['kept_running']),
                       'echo_missing': str(d['echo_missing']),
                       'output_delay_estimate_ms': f"{d['output_delay_estimate_s'] * 1e3:.2f}"})
        values.update({f'replans_{r.replace(" ", "_")}': str(n)
                       for r, n in d['replan_reasons'].items()})
        per = d['period_us']
        values.update({'period_p50_us': f"{per['p50']:.1f}", 'period_p99_us': f"{per['p99']:.1f}",
                       'period_max_us': f"{per['max']:.1f}", 'late_periods': str(d['late_periods'])})
        if not d['inputs_ok']:
            level, message = ma.ERROR, f"not replanning: {d['input_problem']}"
        elif d['stale_samples'] > self._stale_reported:
            level, message = ma.WARN, (f"{d['stale_samples'] - self._stale_reported} COM "
                                       f"samples older than node.max_input_age_s refused")
        elif d['plan_feasible'] is False:
            level, message = ma.WARN, 'last plan infeasible: ' + self.plan.reason
        elif d['overruns'] > self._overruns_reported:
            level, message = ma.WARN, (f"{d['overruns'] - self._overruns_reported} tick "
                                       f"overruns since the last report")
        else:
            level, message = ma.OK, 'ok'
        self._overruns_reported = d['overruns']
        self._stale_reported = d['stale_samples']
        return ma.diagnostics_to_msg(now_s, [('footstep_planner: tick', level, message,
                                              values)])
