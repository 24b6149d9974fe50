# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Input judging: the tick's inputs, the bridge's command echoes and the trigger's samples.

A mixin of :class:`~footstep_planner.runtime.planner_runtime.PlannerRuntime`. Every COM
sample received since the last tick is shown to the trigger (paper V: the body moved 0.03 m,
or the measured state left the command), oldest first, each with the ZMP and forces of its
own stamp: the decisions are then a function of the sample stream alone, not of the ticks'
timing. A sample older than ``node.max_input_age_s`` is refused for planning; one taken
before the last new command acted is not judged (it shows the old command, which the replan
already answered: one disturbance, one replan). While a plan is followed, a deviation
from it replans only once it has lasted ``OFF_PLAN_CONFIRM_S`` (unless the replan would
continue the swing): a landing or a switch of the command puts the measured DCM past the
tolerance for a sample or two, and a plan must not be adopted from such a sample mid-step
(the live failures behind it: doc/design/node_exits.md, "Live failures hunted"). The
command echoes say from when the samples show the new command; they and the echoes of the
output probes measure the output delay.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.runtime.input_buffer import InputBuffer
from footstep_planner.runtime.sole_estimator import SoleEstimator
from footstep_planner.timing.latency import DelayStats, OutputDelay, stamp_key
from footstep_planner.types import ECHO_PROBE, RecoveryPlan

#: an off-plan deviation replans once every judged sample for this long (s) was past the
#: tolerance; a shorter one is counted (``off_plan_unconfirmed``) and not answered
OFF_PLAN_CONFIRM_S = 0.015


class InputJudging:
    """Store the inputs, take the echoes and judge the COM samples (state of the runtime)."""

    params: dict
    planner: FootPlacementPlanner
    inputs: InputBuffer
    plan: RecoveryPlan | None
    input_age: DelayStats
    output_delay: OutputDelay
    stale_samples: int
    echo_missing: int
    _echoes_seen: bool
    _judge_from_s: float
    _awaiting: float | None    # the stamp (s) of a plan sent and not echoed yet
    _soles: tuple | None
    _sent_plan: RecoveryPlan | None   # ReplanDecision's: the plan the robot follows
    _sole_estimator: SoleEstimator
    #: stamp (s, robot clock) of the first sample of the off-plan run being confirmed
    _off_plan_since_s: float | None = None
    #: off-plan runs that ended before ``OFF_PLAN_CONFIRM_S`` (class default; each runtime
    #: counts its own)
    off_plan_unconfirmed: int = 0

    def on_input(self, role: str, sample, now_s: float) -> bool:
        """
        Store the latest sample of an input, received at ``now_s`` (s, planner clock).

        A replay also hands over the probes the live planner sent (role ``'output_probe'``,
        an OutputProbe), so that the recorded echoes measure the delay they measured live.

        Args:
            role: one of ``INPUT_ROLES``, ``'command_echo'`` or ``'output_probe'``.
            sample: our type for the role (``msg_adapters`` converts the messages).
            now_s: receive time (s, planner clock).

        Returns:
            False (and a counted rejection) for a sample inconsistent with the robot, such
            as unknown joint names; True otherwise.

        Raises:
            KeyError: for an unknown role (a programming error).

        """
        if role == 'output_probe':
            self.output_delay.sent(sample.stamp_s, sample.stamp_s, ECHO_PROBE)
            return True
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

    def _contact(self, role: str, sample=None) -> bool:
        sample = self.latest[role] if sample is None else sample
        return float(sample.force[2]) > self.params['node.contact_force_n']

    def _take_echoes(self, now_r: float) -> None:
        """
        Read the bridge's command echoes: output delays, and from when samples show a plan.

        The echo of the newest plan says from when its samples show the new command; each
        trajectory's echo, from when the trigger compares samples with it. Without an
        echo within ``node.echo_wait_s`` of the act time, judging resumes at that time. A
        probe's echo only measures the output delay. ``now_r``: now on the robot's clock
        (s).
        """
        echoes = self.inputs.echoes
        trigger = self.planner.trigger
        while echoes:
            echo = echoes.popleft()
            self.output_delay.echoed(echo)
            if echo.source == ECHO_PROBE:
                continue
            if not self._echoes_seen:   # the bridge echoes: compare a command once it acts
                self._echoes_seen = trigger.await_arrival = True
                trigger.arrival_wait_s = self.params['node.echo_wait_s']
            trigger.command_arrived(echo.trajectory_stamp_s, echo.stamp_s)
            if self._awaiting is not None and \
                    stamp_key(echo.trajectory_stamp_s) == stamp_key(self._awaiting):
                self._judge_from_s = max(self._awaiting, echo.stamp_s)
                self._awaiting = None
        # a plan's stamp is its act time: judge from it when no echo comes
        if self._awaiting is not None and \
                now_r > self._awaiting + self.params['node.echo_wait_s']:
            self.echo_missing += 1
            self._judge_from_s = self._awaiting
            self._awaiting = None

    def _judge(self, now_s: float, now_r: float):
        """
        Show the trigger every COM sample received since the last tick: ``(state, triggered)``.

        Oldest first, each with the ZMP and forces of its stamp, until one calls for a
        replan (the rest wait for the next tick, to be judged against the new plan); an
        off-plan deviation only once confirmed (``_confirmed``). Too old a sample is
        refused; one taken before the last new command acted is skipped
        (``_judge_from_s``). ``now_s``, ``now_r``: now on the planner's and the robot's
        clock (s).
        """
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
            if self._confirmed(self.planner.should_replan(state), com.stamp_s):
                return state, True
        return state, False

    def _confirmed(self, fired: bool, stamp_s: float) -> bool:
        """
        Return True when the trigger's firing on the sample stamped ``stamp_s`` (s) stands.

        A body shift stands at once; an off-plan deviation once the judged samples have been
        past the tolerance for ``OFF_PLAN_CONFIRM_S`` without a break (module doc). When
        the replan would continue the running plan's swing (``_continues_swing``: with
        ``node.continue_swing``, and for a walking plan or a recovery from a walk) every
        firing stands.
        """
        trigger = self.planner.trigger
        confirming = (fired and trigger.last_reason == 'off plan' and trigger.following
                      and not (self._sent_plan is not None
                               and self._continues_swing(self._sent_plan)))
        if not confirming:
            if self._off_plan_since_s is not None and not fired:
                self.off_plan_unconfirmed += 1
            self._off_plan_since_s = None
            return fired
        if self._off_plan_since_s is None:
            self._off_plan_since_s = stamp_s
        if stamp_s - self._off_plan_since_s < OFF_PLAN_CONFIRM_S - 1e-9:
            return False
        self._off_plan_since_s = None
        return True

    def planner_state(self, now_s: float, com=None, paired=None) -> PlannerState:
        """
        Return the state of COM sample ``com`` with the ZMP and force samples ``paired``.

        Args:
            now_s: now (s, planner clock).
            com: a ComState (default: the latest).
            paired: ``{role: sample}`` of the ZMP and the force sensors (default: the
                latest of each).

        Returns:
            The PlannerState at the sample's stamp (s, robot clock); the soles where the
            running plan has them, else estimated from the joints (m, world frame).

        """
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

    if TYPE_CHECKING:  # ReplanDecision's (PlannerRuntime has both mixins)
        def _continues_swing(self, plan: RecoveryPlan) -> bool: ...
