# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Everything the hardware bridge decides, without ROS: the node is a thin shell around it.

Per tick (``rate_hz``): check the watchdog, sample the command (the trajectory or a held
posture), check it once more (finite, inside the joint limits, and no faster than the
velocity limits from the last command: nothing else may reach a motor, whatever the
trajectory's points or their spacing), write it to the driver and advance the driver by
the elapsed time. Incoming
trajectories are validated by ``msg_adapters.trajectory_to_arrays`` like ros2_control's
JointTrajectoryController (plus NaN/Inf and limits); a rejected one is counted with its
reason and the current one keeps running. The planner's output probes are echoed at once,
whatever the safety state: the planner measures the output delay with them before it sends
any trajectory. Arming, e-stop and watchdog are
:class:`~footstep_planner.bridge.safety.SafetySupervisor`'s. Times in s (bridge clock).
"""
from __future__ import annotations

import math
import time

from footstep_planner.bridge.command_buffer import CommandBuffer
from footstep_planner.bridge.drivers.base import DriverError
from footstep_planner.bridge.safety import ARMED, ESTOPPED, SafetySupervisor
from footstep_planner.exceptions import InputError
from footstep_planner.timing.tick_stats import TickStats
from footstep_planner.types import CommandEcho, ECHO_PROBE
import msg_adapters as ma
import numpy as np

NAME = 'hrp3l_bridge'


class BridgeCore:
    """
    Trajectory in, motor commands out, under the safety state machine.

    Args:
        driver: a MotorDriver (read once here for the initial posture).
        params: resolved ``bridge.params.BRIDGE_PARAMS`` (``{name: value}``).
        limits: ``(lower (J,) rad, upper (J,) rad, velocity (J,) rad/s)``, driver joint
            order.

    Raises:
        InputError: the driver's initial posture is not finite.

    """

    def __init__(self, driver, params: dict, limits):
        self.driver = driver
        self.params = dict(params)
        self.joint_names = tuple(driver.joint_names)
        lower, upper, velocity = (np.asarray(a, dtype=np.float64) for a in limits)
        self.position_limits = np.stack([lower, upper], axis=1)
        self.velocity_limits = velocity
        self.period_s = 1.0 / self.params['rate_hz']
        self.safety = SafetySupervisor(self.params['watchdog_timeout_s'])
        self.buffer = CommandBuffer(driver.read_joints().positions,
                                    self.params['max_trajectory_points'])
        self.stats = TickStats(self.params['stats_window_ticks'], self.period_s)
        self.accepted = 0
        self.rejected = 0
        self.ignored = 0            # valid, but arrived while not armed
        self.last_rejection = ''
        self.echo: CommandEcho | None = None  # of the last accepted trajectory
        self.lateness_s = np.full(100, np.nan)  # of the last 100 accepted trajectories (s)
        self.probes_echoed = 0
        self.probes_refused = 0
        self.last_probe_refusal = ''
        self.guarded = 0            # commands the final guard stopped (must stay 0)
        self.rate_limited = 0       # ticks whose command the joint/velocity limits changed
        self.pushes = 0
        self.watchdog_interrupted = False
        self.driver_error = ''
        self._last_tick_s = math.nan
        n = len(self.joint_names)
        self._command = np.zeros(n)
        self._command_s = math.nan     # when _command was written (s)
        self._low, self._high = np.empty(n), np.empty(n)
        self._changed = np.empty(n, dtype=bool)

    # --- commands -------------------------------------------------------------------------
    def on_trajectory(self, msg, now_s: float) -> tuple:
        """
        Validate a JointTrajectory message and, if armed, follow it from now on.

        Args:
            msg: trajectory_msgs/JointTrajectory (joint names in any order).
            now_s: receive time (s, bridge clock).

        Returns:
            ``(accepted, reason)``: False with the reason for a rejected or ignored one
            (counted; the current trajectory keeps running), else ``(True, 'accepted')``
            and ``self.echo`` says when which trajectory was taken.

        """
        try:
            traj = ma.trajectory_to_arrays(msg, self.joint_names, self.position_limits,
                                           self.velocity_limits, now_s=now_s)
            if traj.times_s.shape[0] > self.buffer.max_points:
                raise InputError(f'{traj.times_s.shape[0]} points exceed max_trajectory_points '
                                 f'{self.buffer.max_points}')
        except InputError as exc:
            self.rejected += 1
            self.last_rejection = str(exc)
            return False, self.last_rejection
        if not self.safety.accepts_commands:
            self.ignored += 1
            return False, f'ignored: bridge is {self.safety.state}'
        self.buffer.load(traj, now_s)
        start_s = now_s if traj.start_s == 0.0 else traj.start_s
        # lateness: how long after its first point was due the trajectory arrived (< 0: early)
        self.lateness_s[self.accepted % self.lateness_s.size] = now_s - (start_s + traj.times_s[0])
        self.echo = CommandEcho(stamp_s=now_s, trajectory_stamp_s=traj.start_s)
        self.safety.command_received(now_s)
        self.watchdog_interrupted = False
        self.accepted += 1
        return True, 'accepted'

    def on_probe(self, msg, now_s: float) -> tuple:
        """
        Take an output probe received at ``now_s``: its echo, to send at once.

        Never touches the motors, whatever the safety state.

        Args:
            msg: sensor_msgs/TimeReference (``msg_adapters.probe_to_time_reference``).
            now_s: receive time (s, bridge clock).

        Returns:
            ``(CommandEcho, '')``, or ``(None, reason)`` for a malformed probe (counted).

        """
        try:
            probe = ma.time_reference_to_probe(msg)
        except InputError as exc:
            self.probes_refused += 1
            self.last_probe_refusal = str(exc)
            return None, self.last_probe_refusal
        self.probes_echoed += 1
        return CommandEcho(stamp_s=now_s, trajectory_stamp_s=probe.stamp_s,
                           source=ECHO_PROBE), ''

    def arm(self, now_s: float) -> tuple:
        """
        Arm at ``now_s`` (s): servos on, holding the measured posture until commanded.

        Returns:
            ``(ok, message)``: refused while an e-stop is latched.

        """
        was = self.safety.state
        ok, message = self.safety.arm(now_s)
        if ok and was != ARMED:
            self.driver.enable()
            here = self.driver.read_joints().positions
            self.buffer.hold(here)  # start from where it is
            self._command[:] = here
            self._command_s = now_s
        return ok, message

    def disarm(self) -> tuple:
        """Disarm: servos off, follow the measured posture; clears an e-stop latch."""
        ok, message = self.safety.disarm()
        self.driver.disable()
        self.buffer.hold(self.driver.read_joints().positions)
        return ok, message

    def emergency_stop(self) -> tuple:
        """Freeze at the last command, latched until disarm and arm: ``(ok, message)``."""
        ok, message = self.safety.emergency_stop()
        self.buffer.hold()  # freeze at the last command
        return ok, message

    def push(self, force_n, duration_s: float | None = None, profile: str | None = None):
        """
        Apply an external push on the robot's COM (simulating drivers only).

        Args:
            force_n: force (N, world frame), refused above ``push.max_force_n``.
            duration_s: how long (s); default ``push.duration_s``.
            profile: ``PUSH_PROFILES`` entry; default ``push.profile``.

        Returns:
            ``(ok, message)``: False with the reason when refused (here or by the driver).

        """
        f = np.asarray(force_n, dtype=np.float64)
        if not np.isfinite(f).all():
            return False, 'push refused: non-finite force'
        if float(np.linalg.norm(f)) > self.params['push.max_force_n']:
            return False, (f'push refused: |F| = {np.linalg.norm(f):.1f} N exceeds '
                           f"push.max_force_n = {self.params['push.max_force_n']} N")
        try:
            self.driver.apply_push(f, duration_s or self.params['push.duration_s'],
                                   profile or self.params['push.profile'])
        except DriverError as exc:
            return False, f'push refused: {exc}'
        self.pushes += 1
        return True, 'push applied'

    # --- the control period ---------------------------------------------------------------
    def tick(self, now_s: float, measure: bool = True) -> None:
        """
        Run one control period: watchdog, command, guard, write, advance the driver.

        Never raises for bad data; a driver error is kept in ``driver_error``.

        Args:
            now_s: now (s, bridge clock).
            measure: False when the caller times a larger unit (the node's whole
                callback, publishing included) and records it in ``self.stats`` itself.

        """
        t0 = time.perf_counter()
        safety = self.safety
        if safety.check_watchdog(now_s):
            self.watchdog_interrupted = self.buffer.active
            self.buffer.hold()
        if safety.state == ARMED:
            q = self.buffer.sample(now_s)
        else:
            q = self.buffer.position  # disarmed: measured posture; e-stopped: frozen
        if safety.servos_on:
            if not np.isfinite(q).all():  # cannot happen after validation; guard anyway
                self.guarded += 1
                self.buffer.hold(self._command)
                q = self._command
            self._guard(q, now_s)
            self.driver.write_positions(self._command)
        dt = now_s - self._last_tick_s if self._last_tick_s == self._last_tick_s else \
            self.period_s
        self._last_tick_s = now_s
        try:
            self.driver.step(min(max(dt, 1e-6), self.params['max_step_s']))
        except DriverError as exc:
            self.driver_error = str(exc)
        if not safety.servos_on:
            self.buffer.hold(self.driver.read_joints().positions)
        if measure:
            self.stats.record(t0, time.perf_counter() - t0)

    def _guard(self, q, now_s: float) -> None:
        """
        Set ``_command`` to ``q`` clipped to the joint limits and the velocity limits.

        The velocity limits bound the change from the last command in the time since: a
        trajectory with points closer than their change allows, or starting away from the
        posture, is slowed, not obeyed. Preallocated: no allocation per tick.
        """
        last, low, high = self._command, self._low, self._high
        elapsed = now_s - self._command_s
        if not elapsed == elapsed or elapsed < 0.0:   # NaN (first command) or a clock step
            elapsed = self.period_s
        elapsed = min(elapsed, self.params['max_step_s'])
        np.multiply(self.velocity_limits, elapsed, out=high)
        np.subtract(last, high, out=low)
        np.add(last, high, out=high)
        np.maximum(low, self.position_limits[:, 0], out=low)
        np.minimum(high, self.position_limits[:, 1], out=high)
        np.clip(q, low, high, out=low)     # low now holds the guarded command
        np.not_equal(low, q, out=self._changed)
        if self._changed.any():
            self.rate_limited += 1
        last[:] = low
        self._command_s = now_s

    def state_samples(self, now_s: float) -> tuple:
        """
        Return ``(joints, left, right, imu, com, zmp)``: what the bridge publishes at ``now_s``.

        Read from the driver and stamped ``now_s`` (s, bridge clock); ``com`` and ``zmp`` are
        None when the driver has no estimate. The node and ``SimulatedRobotLoop`` both
        publish these.
        """
        driver = self.driver
        joints = driver.read_joints()
        left, right = driver.read_wrenches()
        imu = driver.read_imu()
        estimate = driver.read_estimate()
        com, zmp = estimate if estimate is not None else (None, None)
        for sample in (joints, left, right, imu, com, zmp):
            if sample is not None:
                sample.stamp_s = now_s
        return joints, left, right, imu, com, zmp

    # --- health ---------------------------------------------------------------------------
    def _lateness_ms(self) -> dict:
        """
        Return p50/p99/max (ms) of how late the last 100 accepted trajectories arrived.

        Lateness is counted from when the first point was due (negative: early).
        """
        late = self.lateness_s[np.isfinite(self.lateness_s)] * 1e3
        if late.size == 0:
            return {}
        return {'lateness_p50_ms': float(np.percentile(late, 50)),
                'lateness_p99_ms': float(np.percentile(late, 99)),
                'lateness_max_ms': float(late.max())}

    def diagnostics(self, now_s: float) -> list:
        """
        Report safety, watchdog, trajectories, output probes, tick and driver.

        Args:
            now_s: now (s, bridge clock), for the watchdog's silence.

        Returns:
            ``[(name, level, message, values)]`` for ``msg_adapters.diagnostics_to_msg``
            (tick figures in us, lateness in ms, silence in s).

        """
        safety = self.safety
        out = []
        level = ma.OK if safety.state == ARMED else ma.WARN
        if safety.state == ESTOPPED:
            level = ma.ERROR
        out.append((f'{NAME}: safety', level, safety.state,
                    {'state': safety.state, 'servos_on': safety.servos_on,
                     'estops': safety.estops}))
        silence = safety.silence_s(now_s)
        if not safety.tripped:
            wd = (ma.OK, 'ok')
        elif self.watchdog_interrupted:
            wd = (ma.ERROR, f'no valid command for {silence:.2f} s: trajectory interrupted, '
                  'holding posture')
        else:
            wd = (ma.WARN, f'no valid command for {silence:.2f} s: holding posture')
        out.append((f'{NAME}: watchdog', wd[0], wd[1],
                    {'tripped': safety.tripped, 'trips': safety.trips,
                     'silence_s': silence if math.isfinite(silence) else -1.0,
                     'timeout_s': safety.watchdog_timeout_s}))
        out.append((f'{NAME}: trajectories', ma.WARN if self.rejected else ma.OK,
                    self.last_rejection or 'no rejection',
                    {'accepted': self.accepted, 'rejected': self.rejected,
                     'ignored': self.ignored, 'following': self.buffer.active,
                     'last_rejection': self.last_rejection, 'guarded': self.guarded,
                     'limited': self.rate_limited, **self._lateness_ms()}))
        out.append((f'{NAME}: output probes', ma.WARN if self.probes_refused else ma.OK,
                    self.last_probe_refusal or 'no refusal',
                    {'echoed': self.probes_echoed, 'refused': self.probes_refused,
                     'last_refusal': self.last_probe_refusal}))
        s = self.stats.summary_us()
        work, period = s['work'], s['period']
        out.append((f'{NAME}: tick', ma.WARN if self.stats.overruns else ma.OK,
                    f"work p99 {work['p99']:.0f} us, period p99 {period['p99']:.0f} us",
                    {'work_p50_us': work['p50'], 'work_p99_us': work['p99'],
                     'work_max_us': work['max'], 'period_p50_us': period['p50'],
                     'period_p99_us': period['p99'], 'period_max_us': period['max'],
                     'overruns': self.stats.overruns, 'late_periods': self.stats.late_periods,
                     'ticks': self.stats.ticks}))
        drv = dict(self.driver.status())
        drv['pushes'] = self.pushes
        fallen = bool(drv.get('fallen', False))
        level = ma.ERROR if (fallen or self.driver_error) else ma.OK
        out.append((f'{NAME}: driver', level,
                    self.driver_error or ('robot has fallen' if fallen else 'ok'), drv))
        return out
