# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The operator of the demo: waits for both nodes, records, arms, pushes, waits, stops.

Runs in the demo's own process as a small rclpy node on its own rclpy context (a process
can init the default context only once, and ``--repeat`` runs several demos); the planner
and the bridge run in their own processes, so everything it sees went over real DDS.
"""
from __future__ import annotations

from collections import deque
import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from footstep_planner.demo.processes import start_python, stop
from geometry_msgs.msg import Twist, WrenchStamped
import msg_adapters as ma
from nav_msgs.msg import Odometry
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from std_srvs.srv import SetBool

BRIDGE = 'hrp3l_bridge'
DRIVER_STATUS = f'{BRIDGE}: driver'
PLANNER_TICK_STATUS = 'footstep_planner: tick'
PLANNER_WALKING_STATUS = 'footstep_planner: walking'
#: the walking demo streams its cmd_vel at this period (s), well inside the planner's
#: ``node.cmd_vel_timeout_s``
CMD_VEL_PERIOD_S = 0.05
#: the COM is at rest below this speed (m/s)
REST_SPEED_MPS = 0.05
#: a push's duration is set on the bridge this long before the push (s), and never sooner
#: than SET_AFTER_PUSH_S after the previous push went out (which the bridge must have
#: taken with the previous duration: it reads the parameter when a push arrives)
SET_LEAD_S = 0.1
SET_AFTER_PUSH_S = 0.05


class Operator:
    """
    The demo's node: it arms the bridge, sets the push duration and pushes.

    It keeps what the nodes report: the last planner and driver diagnostics, the planner's
    tick p99 over time, and on request the last COM samples.
    """

    def __init__(self, domain_id: int):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('footstep_planner_demo', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.planner_status: tuple | None = None  # (level, message) of the last planner report
        self.driver_values: dict = {}     # values of the last 'hrp3l_bridge: driver'
        self.tick_p99_us: list = []       # [(epoch s, tick p99 us)] per planner report
        self.com_count = 0
        self.com_tail: deque | None = None  # (stamp s, x, y, vx, vy) rows if kept
        self.push_duration_s: float | None = None  # the bridge's push.duration_s as set
        self.walking_state: tuple = (None, False)  # (epoch s, walking) of the last report
        self.landings: list = []          # [(epoch s, side)]: contact regained, per report
        self.command: tuple | None = None  # (vx m/s, vy m/s, yaw rate rad/s) streamed
        self._cmd_pub: Publisher | None = None
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diag, 10)
        self.node.create_subscription(Odometry, '/com_state', self._on_com,
                                      qos_profile_sensor_data)
        self.push_pub = self.node.create_publisher(
            WrenchStamped, '/external_force',
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.enable = self.node.create_client(SetBool, f'/{BRIDGE}/enable')
        self.set_params = self.node.create_client(SetParameters, f'/{BRIDGE}/set_parameters')

    def _on_diag(self, msg):
        for name, level, message, values in ma.diagnostics_from_msg(msg)[1]:
            if name == PLANNER_TICK_STATUS:   # not its walking status
                self.planner_status = (level, message)
            if name == PLANNER_TICK_STATUS and 'tick_p99_us' in values:
                self.tick_p99_us.append((time.time(), float(values['tick_p99_us'])))
            elif name == DRIVER_STATUS:
                self._count_landings(values)
                self.driver_values = values
            elif name == PLANNER_WALKING_STATUS:
                self.walking_state = (time.time(), values.get('walking') == 'true')

    def _count_landings(self, values: dict) -> None:
        for side in ('left', 'right'):
            key = f'{side}_contact'
            if (str(values.get(key)).lower() == 'true'
                    and str(self.driver_values.get(key, 'true')).lower() != 'true'):
                self.landings.append((time.time(), side))

    def fallen(self) -> bool:
        """Return whether the driver's last report says the robot has fallen."""
        return str(self.driver_values.get('fallen', 'false')).lower() == 'true'

    def walk(self, command: tuple) -> None:
        """Stream ``cmd_vel`` ``command`` (vx m/s, vy m/s, yaw rate rad/s) from now on."""
        if self._cmd_pub is None:
            self._cmd_pub = self.node.create_publisher(
                Twist, '/cmd_vel', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
            self.node.create_timer(CMD_VEL_PERIOD_S, self._send_command)
        self.command = tuple(float(c) for c in command)
        self._send_command()

    def _send_command(self) -> None:
        if self.command is not None and self._cmd_pub is not None:
            msg = Twist()
            msg.linear.x, msg.linear.y, msg.angular.z = self.command
            self._cmd_pub.publish(msg)

    def stop_walking(self) -> None:
        """End the ``cmd_vel`` stream with a zero Twist (the planner closes the feet)."""
        self.command = None
        if self._cmd_pub is not None:
            self._cmd_pub.publish(Twist())

    def wait_standing(self, timeout_s: float, hold_s: float = 1.0) -> bool:
        """
        Spin until the robot has stood still for ``hold_s`` (s), at most ``timeout_s`` (s).

        Standing: the planner reports standing, both soles are down and the COM is slower
        than ``REST_SPEED_MPS``, without a break for ``hold_s``.
        """
        if self.com_tail is None:
            self.keep_com(50)
        since = [math.inf]

        def standing() -> bool:
            d, tail = self.driver_values, self.com_tail
            now = (self.walking_state[0] is not None and not self.walking_state[1]
                   and all(str(d.get(f'{s}_contact')).lower() == 'true'
                           for s in ('left', 'right'))
                   and tail is not None and len(tail) > 0
                   and math.hypot(tail[-1][3], tail[-1][4]) < REST_SPEED_MPS)
            since[0] = min(since[0], time.monotonic()) if now else math.inf
            return time.monotonic() - since[0] >= hold_s
        return self.wait(standing, timeout_s, {})

    def _on_com(self, msg):
        self.com_count += 1
        if self.com_tail is not None:  # the fields themselves: 1 kHz, no numpy per sample
            p, v = msg.pose.pose.position, msg.twist.twist.linear
            self.com_tail.append((ma.time_to_s(msg.header.stamp), p.x, p.y, v.x, v.y))

    def keep_com(self, samples: int) -> None:
        """From now on keep the last ``samples`` COM states (1 kHz: 1000 a second)."""
        self.com_tail = deque(maxlen=samples)

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(end - time.monotonic(), 0)))

    def wait(self, predicate, timeout_s: float, procs) -> bool:
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if predicate():
                return True
            for name, proc in procs.items():
                if proc.poll() is not None:
                    raise RuntimeError(f'{name} exited early with code {proc.returncode}')
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def _call(self, client, request, timeout_s: float):
        """Return the response of a service call, or None without one within ``timeout_s``."""
        if not client.wait_for_service(timeout_sec=timeout_s):
            return None
        future = client.call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=timeout_s)
        return future.result() if future.done() else None

    def arm(self, timeout_s: float = 10.0) -> bool:
        response = self._call(self.enable, SetBool.Request(data=True), timeout_s)
        return bool(response is not None and response.success)

    def set_push_duration(self, duration_s: float, timeout_s: float = 5.0):
        """
        Set the bridge's ``push.duration_s`` (s) over its parameter service.

        The bridge allows this while it runs (``bridge_params.RUNTIME_MUTABLE``); the new
        duration applies to the next push it receives.

        Returns:
            None when the bridge took it, else why not (str).

        """
        request = SetParameters.Request()
        request.parameters = [Parameter('push.duration_s', Parameter.Type.DOUBLE,
                                        float(duration_s)).to_parameter_msg()]
        response = self._call(self.set_params, request, timeout_s)
        if response is None:
            return f'no answer from /{BRIDGE}/set_parameters within {timeout_s} s'
        result = response.results[0]
        if not result.successful:
            return f'push.duration_s := {duration_s} refused: {result.reason}'
        self.push_duration_s = float(duration_s)
        return None

    def push(self, force_n: float, direction_deg: float) -> float:
        """Publish a push of peak ``force_n`` N towards ``direction_deg``; return its epoch (s)."""
        msg = WrenchStamped()
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.header.frame_id = 'odom'
        a = math.radians(direction_deg)
        msg.wrench.force.x, msg.wrench.force.y = force_n * math.cos(a), force_n * math.sin(a)
        t_s = time.time()
        self.push_pub.publish(msg)
        return t_s

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


#: how long (s) the demo waits for a healthy planner report; while it waits, a planner that
#: exits ends the wait at once. A cold kernel cache compiles in the planner's warm-up: 82 s
#: and more than 90 s were measured on a loaded 2-core machine (design note node_exits.md)
PLANNER_READY_S = 300.0


def bring_up(op: Operator, procs, progress) -> bool:
    """Wait for the bridge's COM states, arm it, wait for a healthy planner report."""
    progress('waiting for the robot (bridge) and the planner (planner warm-up compiles)')
    if not op.wait(lambda: op.com_count > 10, 60.0, procs):
        progress('no com_state from the bridge within 60 s')
        return False
    if not op.arm():
        progress('could not arm the bridge (~/enable)')
        return False
    progress('servos armed')
    if not op.wait(lambda: op.planner_status is not None and op.planner_status[0] < ma.ERROR,
                   PLANNER_READY_S, procs):
        progress(f'planner not ready: {op.planner_status}')
        return False
    return True


def start_recorder(op: Operator, procs, bag, topics, env, out, progress):
    """
    Start ``footstep-planner record`` of ``topics`` into ``bag`` and wait for it to subscribe.

    Returns:
        (the recorder's process, whether it subscribed to every topic within 30 s); the
        caller stops the process in either case.

    """
    progress('recording ' + str(bag))
    log = out / 'record.log'
    recorder = start_python(['-m', 'footstep_planner.cli', 'record', str(bag), *topics],
                            log, env)
    ok = op.wait(lambda: all(f'recording {t} (' in log.read_text() for t in topics),
                 30.0, dict(procs, recorder=recorder))
    if not ok:
        progress('the recorder did not subscribe to every topic within 30 s: '
                 + log.read_text()[-500:])
    return recorder, ok


def deliver(op: Operator, push, t_push_s: float, t_previous_s: float, progress):
    """
    Send ``push`` at epoch ``t_push_s`` (s), setting the bridge's push duration first if needed.

    Args:
        op: the operator.
        push: a :class:`footstep_planner.demo.pushes.Push`.
        t_push_s: when to push (s, epoch).
        t_previous_s: when the previous push went out (s, epoch): the duration is set no
            sooner than ``SET_AFTER_PUSH_S`` after it.
        progress: callable taking a progress line.

    Returns:
        The push as sent (dict; ``t_s`` its epoch time, s), or None if the bridge refused
        the duration.

    """
    if push.duration_s != op.push_duration_s:
        op.spin_for(max(t_push_s - SET_LEAD_S, t_previous_s + SET_AFTER_PUSH_S) - time.time())
        error = op.set_push_duration(push.duration_s)
        if error is not None:
            progress(error)
            return None
    op.spin_for(t_push_s - time.time())
    t_s = op.push(push.force_n, push.direction_deg)
    progress(f'push: {push.describe()}')
    return {'force_n': push.force_n, 'direction_deg': push.direction_deg,
            'duration_s': push.duration_s, 't_s': t_s}


def _recover(op: Operator, recover_s: float, progress) -> None:
    for k in range(int(math.ceil(recover_s))):
        op.spin_for(min(1.0, recover_s - k))
        progress(f'recovering... {k + 1:.0f}/{recover_s:.0f} s; planner: '
                 f'{op.planner_status[1] if op.planner_status else "?"}')


def _stop_recorder(recorder) -> None:
    if recorder is not None:
        code, _ = stop(recorder, timeout_s=10.0)
        if code not in (0, None):
            print(f'[demo] recorder exited with {code}', file=sys.stderr)


def operate(env, procs, bag, topics, out, progress, duration_s: float, body):
    """
    Run ``body(op)`` inside the operator's frame of a run: bring up, then record.

    The recorder of ``topics`` into ``bag`` is stopped and the operator closed however the
    run ends.

    Args:
        duration_s: the bridge's ``push.duration_s`` at start (s).
        body: callable taking the :class:`Operator`.

    Returns:
        What ``body`` returned, or None when the nodes or the recorder did not come up.

    """
    op = Operator(int(env['ROS_DOMAIN_ID']))
    op.push_duration_s = duration_s
    recorder = None
    try:
        if not bring_up(op, procs, progress):
            return None
        recorder, ok = start_recorder(op, procs, bag, topics, env, out, progress)
        return body(op) if ok else None
    finally:
        _stop_recorder(recorder)
        op.close()


def _push_and_recover(op: Operator, pushes, recover_s: float, progress):
    op.spin_for(0.2)
    t_zero = time.time()
    sent: list = []
    for push in pushes:
        done = deliver(op, push, t_zero + push.time_s,
                       sent[-1]['t_s'] if sent else t_zero, progress)
        if done is None:
            return None
        sent.append(done)
    _recover(op, recover_s, progress)
    return {'t_zero_s': t_zero, 't_push_s': sent[0]['t_s'], 'pushes': sent}


def run_experiment(args, procs, bag, topics, env, progress, out, pushes, duration_s):
    """
    Bring up, record ``topics``, deliver ``pushes``, then record ``args.recover_s`` more.

    Args:
        pushes: :class:`footstep_planner.demo.pushes.Push` list, times in s after the
            recording starts.
        duration_s: the bridge's ``push.duration_s`` at start (s).

    Returns:
        The timing of the run (dict, epoch s: the recording's zero and each push as sent),
        or None when something failed.

    """
    return operate(env, procs, bag, topics, out, progress, duration_s,
                   lambda op: _push_and_recover(op, pushes, args.recover_s, progress))
