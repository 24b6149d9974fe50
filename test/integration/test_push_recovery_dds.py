# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Planner and bridge (mock robot) as separate processes over real DDS: the paper's push.

One scenario, in order: both nodes come up, the test arms the bridge, kicks the robot,
sends a malformed and a NaN trajectory while the planner's is running, lets the robot
recover, listens to the watchdog on the silence after the plan, and stops both with
SIGINT.
"""
import time

from footstep_planner.demo.processes import stop
from listener_node import ListenerNode
import numpy as np
import pytest

pytestmark = pytest.mark.ros


@pytest.fixture(scope='module')
def stack(node_pair):
    pair = node_pair()
    return pair.procs, pair.logs, pair.domain_id


class Listener(ListenerNode):
    def __init__(self, domain_id: int):
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import WrenchStamped
        import msg_adapters as ma
        from nav_msgs.msg import Odometry
        from nav_msgs.msg import Path as PathMsg
        from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
        from std_srvs.srv import SetBool
        from trajectory_msgs.msg import JointTrajectory
        self.ma = ma
        super().__init__('push_recovery_test', domain_id)
        self.com: list = []
        self.trajectories: list = []
        self.diag: dict = {}
        self.footsteps = None
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(Odometry, '/com_state', self._on_com,
                                      qos_profile_sensor_data)
        self.node.create_subscription(JointTrajectory, '/joint_trajectory', self._on_traj,
                                      QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diag, 50)
        self.node.create_subscription(PathMsg, '/planned_footsteps', self._on_steps, reliable)
        from sensor_msgs.msg import TimeReference
        self.decisions: list = []
        self.node.create_subscription(
            TimeReference, '/planner_decision',
            lambda m: self.decisions.append(ma.time_reference_to_decision(m)), reliable)
        self.push_pub = self.node.create_publisher(WrenchStamped, '/external_force', reliable)
        self.traj_pub = self.node.create_publisher(
            JointTrajectory, '/joint_trajectory',
            QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.enable = self.node.create_client(SetBool, '/hrp3l_bridge/enable')

    def _on_com(self, msg):
        s = self.ma.odometry_to_com_state(msg)
        self.com.append((s.stamp_s, s.position[:2].copy(), s.velocity[:2].copy()))

    def _on_traj(self, msg):
        self.trajectories.append((time.time(), msg))

    def _on_diag(self, msg):
        for name, level, message, values in self.ma.diagnostics_from_msg(msg)[1]:
            self.diag[name] = (level, message, values)

    def _on_steps(self, msg):
        self.footsteps = self.ma.path_to_footsteps(msg)


def _bad_trajectories(ma):
    import hrp3l_description as hrp
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    wrong = JointTrajectory()
    wrong.joint_names = ['not_a_joint'] * 12
    nan = JointTrajectory()
    nan.joint_names = list(hrp.JOINT_NAMES)
    for msg in (wrong, nan):
        for k in range(2):
            p = JointTrajectoryPoint()
            p.positions = [float('nan') if msg is nan else 0.0] * 12
            p.velocities = [0.0] * 12
            p.time_from_start = ma.s_to_duration(0.1 * (k + 1))
            msg.points.append(p)
    return wrong, nan


def _rejections(diag):
    for name, (level, message, values) in diag.items():
        if name.startswith('hrp3l_bridge') and 'rejected' in values:
            return int(values['rejected'])
    return None


def test_push_recovery_over_dds(stack):
    from geometry_msgs.msg import WrenchStamped
    from std_srvs.srv import SetBool
    procs, logs, domain_id = stack
    ear = Listener(domain_id)
    ma = ear.ma
    try:
        def planner_ready():
            d = ear.diag.get('footstep_planner: tick')
            return bool(ear.com) and d is not None and d[0] < ma.ERROR
        for name, proc in procs.items():
            assert proc.poll() is None, f'{name} died: {(logs / (name + ".log")).read_text()}'
        assert ear.spin(120.0, planner_ready), (
            'planner not ready: ' + (logs / 'planner.log').read_text()[-2000:])
        assert ear.enable.wait_for_service(timeout_sec=10.0)
        future = ear.enable.call_async(SetBool.Request(data=True))
        assert ear.spin(10.0, future.done) and future.result().success
        ear.spin(0.5)

        def delay_probed():   # the bridge echoes the planner's probes: a measured delay
            d = ear.diag.get('footstep_planner: tick')
            return d is not None and d[2].get('output_delay_source') == 'probe'
        assert ear.spin(5.0, delay_probed), ear.diag.get('footstep_planner: tick')
        tick = ear.diag['footstep_planner: tick'][2]
        print(f"output delay before the push: probe p50 {tick['output_delay_probe_p50_ms']} "
              f"ms, p99 {tick['output_delay_probe_p99_ms']} ms, planned with "
              f"{tick['output_delay_estimate_ms']} ms")
        origin = ear.com[-1][1].copy()
        push = WrenchStamped()
        push.header.frame_id = 'odom'
        push.wrench.force.x = 597.0
        ear.push_pub.publish(push)
        assert ear.spin(3.0, lambda: bool(ear.trajectories)), 'no replan after the push'
        assert ear.spin(3.0, lambda: bool(ear.decisions)), 'no planner_decision'
        first = ear.decisions[0]

        def crossed():
            return any(np.linalg.norm(p - origin) > 0.03 for _, p, _ in ear.com)
        # the decision and the COM samples come on different topics: on a loaded machine the
        # listener may hear the decision before the samples that led to it
        assert ear.spin(3.0, crossed), 'the COM never heard 3 cm from where it stood'
        crossing = next(t for t, p, _ in ear.com if np.linalg.norm(p - origin) > 0.03)
        # /com_state is best effort: the listener may miss the very sample that crossed, so
        # the crossing lies after its last sample still inside 3 cm (not before)
        inside = max(t for t, p, _ in ear.com if t < crossing)
        t_traj = ma.time_to_s(ear.trajectories[0][1].header.stamp)
        print(f'decided from the sample {(first.sample_stamp_s - crossing) * 1e3:+.2f} ms '
              f'from the first heard past 3 cm; acts '
              f'{(first.act_time_s - first.sample_stamp_s) * 1e3:.2f} ms after it ({first.what})')
        # the decision is the sample that crossed: a function of the samples, not of time
        assert inside < first.sample_stamp_s <= crossing + 1e-9
        # the first trajectory is dated at the decision's act time, later than the sample
        assert t_traj == pytest.approx(first.act_time_s, abs=1e-6)
        assert first.act_time_s > first.sample_stamp_s
        before = _rejections(ear.diag) or 0
        for bad in _bad_trajectories(ma):
            ear.traj_pub.publish(bad)
            ear.spin(0.05)
        ear.spin(4.0)
        tick = ear.diag['footstep_planner: tick'][2]
        print(f"output delay after the recovery: probe p50 {tick['output_delay_probe_p50_ms']}"
              f" / p99 {tick['output_delay_probe_p99_ms']} ms, trajectory echo p50 "
              f"{tick['output_delay_trajectory_p50_ms']} / p99 "
              f"{tick['output_delay_trajectory_p99_ms']} ms ({tick['output_delay_source']})")
        assert (_rejections(ear.diag) or 0) >= before + 2, ear.diag
        # recovered: at rest over the support the plan ends on
        t, pos, vel = ear.com[-1]
        assert np.linalg.norm(vel) < 0.05, f'still moving at {vel} m/s'
        drv = ear.diag['hrp3l_bridge: driver'][2]
        # diagnostics carry booleans as 'true'/'false' (msg_adapters.diagnostics)
        flags = {k: str(drv[k]).lower() for k in ('fallen', 'left_contact', 'right_contact')}
        assert flags == {'fallen': 'false', 'left_contact': 'true', 'right_contact': 'true'}, (
            drv, ear.diag.get('hrp3l_bridge: trajectories'),
            ear.diag.get('footstep_planner: tick'),
            [(round(t - ear.trajectories[0][0], 3), len(m.points)) for t, m in ear.trajectories])
        centre = np.array([float(drv['left_sole_x']) + float(drv['right_sole_x']),
                           float(drv['left_sole_y']) + float(drv['right_sole_y'])]) / 2
        assert np.linalg.norm(pos - origin) > 0.05, 'the push did not move the robot'
        assert np.linalg.norm(pos - centre) < 0.02, (pos, centre, drv)
        # silence after the plan: the bridge's watchdog holds and says so
        assert ear.spin(3.0, lambda: any(
            n.startswith('hrp3l_bridge') and 'watchdog' in n and lvl > ma.OK
            for n, (lvl, _, _) in ear.diag.items())), ear.diag
    finally:
        ear.close()
    for name, proc in procs.items():
        code, seconds = stop(proc, 5.0)
        assert code == 0 and seconds <= 2.0, (
            name, code, seconds, (logs / (name + '.log')).read_text()[-2000:])
