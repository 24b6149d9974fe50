# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Replay engine and ``footstep-planner replay``: inputs on a simulated sensor clock, outputs.

Inputs in header-stamp order on a simulated sensor clock (log time only for stamps on
another clock), outputs in a finished bag, deterministic, clear failures on bags it cannot
use.

Most tests drive the engine with a small scripted runtime (same interface as
PlannerRuntime) so they check the replay machinery itself; the last ones run the real
planner over the demo's own recording.
"""
import argparse
import io
import json
from pathlib import Path
import re
import subprocess
import sys
from types import SimpleNamespace

from footstep_planner.bags import replay as replay_mod
from footstep_planner.bags import replay_cli
from footstep_planner.bags.reader import BagReader
from footstep_planner.bags.replay import MissingInputsError, parse_remaps, replay_bag, ReplayEngine
from footstep_planner.bags.writer import BagWriter
from footstep_planner.exceptions import BagError
from footstep_planner.types import (ComState, Footstep, JointStateSample, RecoveryPlan,
                                    WrenchSample, ZmpSample)
from geometry_msgs.msg import PointStamped, WrenchStamped
import msg_adapters as ma
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rosbag2_bags import rosbag2_bag
from rosbags.rosbag2 import Reader as RosbagsReader
from sensor_msgs.msg import JointState
from sqlite_bags import write_db3

REPO = Path(__file__).resolve().parents[1]
T0_NS = 1_700_000_000_000_000_000
INPUTS = {'com_state': (Odometry, ma.odometry_to_com_state),
          'zmp': (PointStamped, ma.point_to_zmp),
          'lfsensor': (WrenchStamped, ma.wrench_to_sample),
          'rfsensor': (WrenchStamped, ma.wrench_to_sample),
          'joint_states': (JointState, ma.joint_state_to_sample)}
INPUT_TOPICS = {role: role for role in INPUTS}
JOINTS = ('hip', 'knee')


def _input_messages(k: int, push_k: int):
    """Return the five inputs at sample k (1 ms apart); the COM runs off after push_k."""
    t_s = (T0_NS + 1_000_000 * k) * 1e-9
    x = 0.0 if k < push_k else 0.0005 * (k - push_k)
    com = ComState(t_s, np.array([x, 0.0, 0.8]), np.array([0.5 if k >= push_k else 0, 0, 0]))
    wrench = WrenchSample(t_s, 'l_sole', np.array([0.0, 0.0, 300.0]), np.zeros(3))
    joints = JointStateSample(t_s, JOINTS, np.array([0.1, 0.2]), np.zeros(2))
    return [('/com_state', ma.com_state_to_odometry(com)),
            ('/zmp', ma.zmp_to_point(ZmpSample(t_s, np.array([x / 2, 0.0, 0.0])))),
            ('/lfsensor', ma.wrench_sample_to_msg(wrench)),
            ('/rfsensor', ma.wrench_sample_to_msg(wrench)),
            ('/joint_states', ma.joint_state_sample_to_msg(joints))]


def make_input_bag(path, n_ms=400, push_k=200, rename=None, extra=None, **writer_kwargs):
    rename = rename or {}
    with BagWriter(path, **writer_kwargs) as writer:
        for k in range(n_ms):
            for j, (topic, msg) in enumerate(_input_messages(k, push_k)):
                # the recorder receives the five inputs a few us apart, in a fixed order
                writer.write_message(rename.get(topic, topic), msg,
                                     T0_NS + 1_000_000 * k + 7_000 * j + 3_000)
            if extra is not None:
                extra(writer, k)
    return Path(path)


class ScriptedRuntime:
    """Replans once when the COM passes 0.03 m; diagnostics every 100 ms of bag time."""

    def __init__(self):
        self.seen, self.ticks, self.rejections = [], [], []
        self.latest, self.last_rejection, self.done, self.next_diag = {}, '', False, 0.0

    def on_input(self, role, sample, now_s):
        self.seen.append((role, now_s))
        self.latest[role] = sample
        return True

    def reject(self, role, reason):
        self.rejections.append((role, reason))
        return False

    def tick(self, now_s):
        self.ticks.append(now_s)
        res = SimpleNamespace(outputs=[], replanned=False, plan=None, events=[])
        com = self.latest.get('com_state')
        if com is not None and com.position[0] > 0.03 and not self.done:
            self.done = True
            step = Footstep('right', float(com.position[0]) + 0.2, -0.1, now_s + 0.4)
            plan = RecoveryPlan(now_s, 0.005, 0.8, (step,), *([np.zeros((1, 2))] * 3),
                                *([np.zeros((1, 3))] * 2), *([np.ones(1, bool)] * 2),
                                cost=float(com.position[0]) * 10, evaluations=7,
                                feasible=True)
            res.outputs.append(('planned_footsteps', ma.footsteps_to_path(plan)))
            res.replanned, res.plan = True, plan
            res.events += [f'replan t={now_s:.3f}s', 'whole body started']
        if now_s >= self.next_diag:
            self.next_diag = now_s + 0.1
            res.outputs.append(('/diagnostics', ma.diagnostics_to_msg(
                now_s, [('fake', ma.OK, 'ok', {'inputs': str(len(self.seen))})])))
        return res


@pytest.fixture(scope='module')
def input_bag(tmp_path_factory):
    return make_input_bag(tmp_path_factory.mktemp('in') / 'rec')


def _replay(bag, out, runtime=None, **kwargs):
    runtime = runtime or ScriptedRuntime()
    summary = replay_bag(bag, out, runtime=runtime, inputs=INPUTS,
                         input_topics=INPUT_TOPICS, **kwargs)
    return summary, runtime


def _decoded(bag):
    reader = BagReader(bag)
    return [(m.topic, m.log_time_ns, str(reader.decode(m))) for m in reader.messages()]


def test_inputs_reach_the_runtime_in_stamp_order_on_the_sensor_clock(input_bag, tmp_path):
    summary, rt = _replay(input_bag, tmp_path / 'out')
    times = [t for _, t in rt.seen]
    assert len(rt.seen) == 5 * 400 and times == sorted(times)
    # an input arrives at its header stamp (k ms), not at its log time (3-31 us later)
    assert times[0] == T0_NS * 1e-9 and times[5] == (T0_NS + 1_000_000) * 1e-9
    assert [role for role, _ in rt.seen[:5]] == list(INPUTS)  # ties in log order
    # one tick per ms of sensor time, from the first sample to the last
    assert summary.ticks == len(rt.ticks) == 400
    assert np.allclose(np.diff(rt.ticks), 1e-3, atol=1e-6)
    # the inputs logged before a tick's instant are delivered before it
    assert rt.ticks[1] == pytest.approx(rt.seen[5][1], abs=1e-6)  # same ns, input first
    assert summary.messages_read == dict.fromkeys(
        ['/com_state', '/zmp', '/lfsensor', '/rfsensor', '/joint_states'], 400)
    # COM passes 0.03 m 61 samples after the push (k = 261); the tick at that sample's
    # stamp runs after it and replans
    (trigger,) = summary.triggers_s
    assert trigger == pytest.approx((T0_NS + 261_000_000) * 1e-9, abs=1e-7)
    (plan,) = summary.replans
    assert plan['cost'] == pytest.approx(0.305) and plan['steps'][0]['side'] == 'right'
    assert summary.events == ['t=0.261s whole body started']
    assert summary.ok and summary.damage == [] and summary.rejected == {}


def test_a_recorder_stall_does_not_bunch_or_age_the_inputs(tmp_path):
    """
    Keep a recorder's stall from bunching or ageing the inputs.

    The recorder logs samples 20..89 in one burst 60 ms late (longer than the node's input
    timeout): on the sensor clock every sample still arrives at its own stamp, one per tick,
    and the output bag logs them there.
    """
    with BagWriter(tmp_path / 'stall') as writer:
        for k in range(120):
            log_ns = T0_NS + 1_000_000 * (90 if 20 <= k < 90 else k) + 50_000 + 10_000 * k
            for j, (topic, msg) in enumerate(_input_messages(k, push_k=10_000)):
                writer.write_message(topic, msg, log_ns + 1_000 * j)
    summary, rt = _replay(tmp_path / 'stall', tmp_path / 'out')
    com = [t for role, t in rt.seen if role == 'com_state']
    assert com == [(T0_NS + 1_000_000 * k) * 1e-9 for k in range(120)]
    assert summary.ticks == 120 and np.allclose(np.diff(rt.ticks), 1e-3, atol=1e-6)
    out = [m.log_time_ns for m in BagReader(tmp_path / 'out').messages(['/com_state'])]
    assert out == [T0_NS + 1_000_000 * k for k in range(120)]


def test_stamps_on_another_clock_arrive_at_their_log_time(tmp_path):
    """
    Deliver inputs stamped on another clock at their log time.

    A robot stamping with its boot time (1 s here) against a wall-clock recorder: the replay
    cannot use such stamps as its clock and keeps the log times.
    """
    with BagWriter(tmp_path / 'boot') as writer:
        for k in range(30):
            for topic, msg in _input_messages(k, push_k=10_000):
                msg.header.stamp.sec = 1
                writer.write_message(topic, msg, T0_NS + 1_000_000 * k + 5_000)
    _, rt = _replay(tmp_path / 'boot', tmp_path / 'out')
    assert rt.seen[0][1] == (T0_NS + 5_000) * 1e-9 and len(rt.seen) == 150


def test_arrival_is_the_stamp_in_whole_us_unless_it_is_on_another_clock():
    arrival, lag = replay_mod.arrival_time_ns, replay_mod.MAX_RECORDER_LAG_NS
    assert arrival(T0_NS + 499, T0_NS + 30_000) == T0_NS
    assert arrival(T0_NS + 500, T0_NS + 30_000) == T0_NS + 1_000
    assert arrival(T0_NS, T0_NS + lag) == T0_NS  # at most the lag either way
    assert arrival(T0_NS, T0_NS - lag) == T0_NS
    assert arrival(T0_NS, T0_NS + lag + 1) == T0_NS + lag + 1
    assert arrival(T0_NS, T0_NS - lag - 1) == T0_NS - lag - 1
    assert arrival(10**9, T0_NS + 7) == T0_NS + 7  # boot-time stamp: the log time, as is


def test_inputs_read_through_rclpy_arrive_as_those_read_from_the_bytes(tmp_path):
    """
    Give inputs read through rclpy the arrival times of those read from the bytes.

    A converter the CDR readers do not know goes through rclpy; its inputs get the same
    arrival times (stamps in whole us, or log times for stamps on another clock).
    """
    def extra(writer, k):
        if k == 5:  # a stamp on another clock
            msg = ma.zmp_to_point(ZmpSample(1.0, np.zeros(3)))
            writer.write_message('/zmp', msg, T0_NS + 1_000_000 * k + 600_123)
    bag = make_input_bag(tmp_path / 'bag', n_ms=20, extra=extra)
    via_rclpy = dict(INPUTS, zmp=(PointStamped, lambda msg: ma.point_to_zmp(msg)))
    runtimes = []
    for inputs in (INPUTS, via_rclpy):
        runtimes.append(ScriptedRuntime())
        replay_bag(bag, tmp_path / f'out{len(runtimes)}', runtime=runtimes[-1],
                   inputs=inputs, input_topics=INPUT_TOPICS)
    fast, slow = runtimes
    assert fast.seen == slow.seen and len(fast.seen) == 5 * 20 + 1
    assert ('zmp', (T0_NS + 5_600_123) * 1e-9) in slow.seen


class TrajectoryRuntime(ScriptedRuntime):
    """Also publishes a joint trajectory every tick, as the planner does while stepping."""

    def tick(self, now_s):
        from trajectory_msgs.msg import JointTrajectory
        res = super().tick(now_s)
        res.outputs.append(('joint_trajectory', JointTrajectory()))
        return res


def test_outputs_offer_the_node_publishers_qos(input_bag, tmp_path):
    summary, _ = _replay(input_bag, tmp_path / 'out', runtime=TrajectoryRuntime())
    assert summary.published['/joint_trajectory'] == summary.ticks
    topics = BagReader(tmp_path / 'out').topics
    depth = {name: [q['depth'] for q in topics[name].offered_qos_profiles]
             for name in ('/joint_trajectory', '/planned_footsteps', '/diagnostics')}
    assert depth == {'/joint_trajectory': [1], '/planned_footsteps': [10],
                     '/diagnostics': [10]}
    assert topics['/joint_trajectory'].offered_qos_profiles[0]['reliability'] == 'reliable'


def test_output_bag_has_inputs_and_outputs_and_ros_tools_read_it(input_bag, tmp_path):
    summary, _ = _replay(input_bag, tmp_path / 'out')
    assert summary.published == {'/planned_footsteps': 1, '/diagnostics': 4}
    with RosbagsReader(tmp_path / 'out') as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts == {'/com_state': 400, '/zmp': 400, '/lfsensor': 400, '/rfsensor': 400,
                      '/joint_states': 400, '/planned_footsteps': 1, '/diagnostics': 4}
    out = BagReader(tmp_path / 'out')
    path_msg = next(m for m in out.messages(topics=['/planned_footsteps']))
    assert path_msg.log_time_ns == round(summary.triggers_s[0] * 1e9 / 1e3) * 1000
    (step,) = ma.path_to_footsteps(out.decode(path_msg))
    assert step.side == 'right' and step.x == pytest.approx(0.2305)


def test_replaying_twice_gives_identical_outputs(input_bag, tmp_path):
    a, _ = _replay(input_bag, tmp_path / 'a')
    b, _ = _replay(input_bag, tmp_path / 'b')
    assert _decoded(tmp_path / 'a') == _decoded(tmp_path / 'b')
    strip = ('out', 'wall_time_s')
    assert {k: v for k, v in a.to_dict().items() if k not in strip + ('realtime_factor',)} == \
        {k: v for k, v in b.to_dict().items() if k not in strip + ('realtime_factor',)}


def test_remap_maps_recorded_names_to_inputs(tmp_path):
    bag = make_input_bag(tmp_path / 'ns', n_ms=50, rename={'/com_state': '/robot/odom'})
    with pytest.raises(MissingInputsError) as info:
        _replay(bag, tmp_path / 'out')
    text = str(info.value)
    assert '/robot/odom' in text and 'nav_msgs/msg/Odometry' in text
    assert re.search(r'/com_state +nav_msgs/msg/Odometry +<- missing', text)
    assert not (tmp_path / 'out').exists()  # nothing written for an unusable bag
    summary, _ = _replay(bag, tmp_path / 'out', remap=parse_remaps(['/robot/odom:=com_state']))
    assert summary.messages_read['/robot/odom'] == 50
    assert '/com_state' in BagReader(tmp_path / 'out').topics
    with pytest.raises(BagError, match='FROM:=TO'):
        parse_remaps(['/a=/b'])


def test_wrong_type_on_an_input_topic_is_named(tmp_path):
    from std_msgs.msg import String

    def extra(writer, k):
        writer.write_message('/zmp_text', String(data='x'), T0_NS + 1_000_000 * k)
    bag = make_input_bag(tmp_path / 'bag', n_ms=5, rename={'/zmp': '/zmp_raw'}, extra=extra)
    with pytest.raises(MissingInputsError, match='/zmp_text is std_msgs/msg/String, the zmp'):
        _replay(bag, tmp_path / 'out', remap={'/zmp_text': '/zmp'})


def test_input_topic_with_an_unknown_schema_is_refused(tmp_path):
    from mcap.writer import Writer
    path = tmp_path / 'odd.mcap'
    with open(path, 'wb') as fh:
        writer = Writer(fh)
        writer.start(profile='ros2', library='test')
        ids = {}
        for role, (cls, _) in INPUTS.items():
            encoding = 'protobuf' if role == 'zmp' else 'ros2msg'
            schema = writer.register_schema(f'{cls.__module__.split(".")[0]}/msg/'
                                            f'{cls.__name__}', encoding, b'')
            ids[role] = writer.register_channel(f'/{role}', 'cdr', schema)
        for role, cid in ids.items():
            writer.add_message(cid, T0_NS, b'\x00\x01\x00\x00', T0_NS)
        writer.finish()
    with pytest.raises(MissingInputsError, match=r'/zmp \(zmp\) cannot be decoded: schema '
                                                 r"encoding 'protobuf'"):
        _replay(path, tmp_path / 'out')


def test_rejected_and_undecodable_inputs_are_counted(tmp_path):
    def extra(writer, k):
        if k == 10:  # an estimator glitch: COM odometry in the wrong child frame
            bad = ma.com_state_to_odometry(ComState(1.0, np.zeros(3), np.zeros(3)))
            bad.child_frame_id = 'base_link'
            writer.write_message('/com_state', bad, T0_NS + 1_000_000 * k + 500_000)
        if k == 20:
            writer.write('/zmp', b'\x00\x01\x00\x00\x01', T0_NS + 1_000_000 * k + 500_000)
    bag = make_input_bag(tmp_path / 'bag', n_ms=30, extra=extra)
    summary, rt = _replay(bag, tmp_path / 'out')
    assert summary.rejected == {'com_state': 1, 'zmp': 1} and summary.undecodable == 1
    assert "child_frame_id is 'base_link'" in summary.rejection_reasons[0]
    assert 'undecodable' in summary.rejection_reasons[1]
    assert [r for r, _ in rt.rejections] == ['com_state', 'zmp']
    assert not summary.ok  # a message that does not decode makes the replay exit non-zero


class InterruptedRuntime(ScriptedRuntime):
    """Ctrl-C arrives during the 300th tick."""

    def tick(self, now_s):
        if len(self.ticks) == 299:
            raise KeyboardInterrupt
        return super().tick(now_s)


def test_interrupted_replay_still_finishes_the_output_bag(input_bag, tmp_path):
    summary, rt = _replay(input_bag, tmp_path / 'out', runtime=InterruptedRuntime())
    assert summary.interrupted and not summary.ok
    assert 0 < len(rt.seen) < 2000
    with RosbagsReader(tmp_path / 'out') as reader:  # metadata.yaml and summary written
        assert reader.message_count == len(rt.seen) + sum(summary.published.values())


def test_rate_paces_bag_time_against_the_wall_clock(input_bag, tmp_path, monkeypatch):
    class FakeClock:  # wall time advances only by sleeping: the replay itself takes 0 s
        now, slept = 100.0, []

        def perf_counter(self):
            return self.now

        def sleep(self, s):
            self.slept.append(s)
            self.now += s
    clock = FakeClock()
    monkeypatch.setattr(replay_mod, 'time', clock)
    summary, _ = _replay(input_bag, tmp_path / 'out', rate=4.0)
    # ticks 0..399 ms of sensor time at 4x, paced from the first log time (3 us after the
    # first stamp): the last one waits until (0.399 s - 3 us) / 4
    assert clock.now - 100.0 == pytest.approx((0.399 - 3e-6) / 4, abs=1e-9)
    assert len(clock.slept) == summary.ticks - 1  # every tick but the first waited


@pytest.fixture(scope='module')
def chunked_bag(tmp_path_factory):
    return make_input_bag(tmp_path_factory.mktemp('chunked') / 'rec', chunk_bytes=20_000)


@pytest.mark.parametrize('cut_fraction', [0.3, 0.6])
def test_damaged_bag_replays_what_it_can_and_exits_3(chunked_bag, tmp_path, monkeypatch,
                                                     capsys, cut_fraction):
    damaged = tmp_path / 'cut'
    damaged.mkdir()
    data = (chunked_bag / 'rec_0.mcap').read_bytes()
    (damaged / 'rec_0.mcap').write_bytes(data[:int(len(data) * cut_fraction)])
    monkeypatch.setattr(replay_mod, 'node_inputs', lambda: (INPUTS, INPUT_TOPICS))
    monkeypatch.setattr(replay_mod, 'planner_runtime', lambda params: (ScriptedRuntime(), 1e-3))
    code = replay_cli.run(_args(str(damaged), '--json', '--out', str(tmp_path / 'out')))
    out = json.loads(capsys.readouterr().out)
    assert code == 3 and not out['ok']
    assert 0 < out['messages_total'] < 2000
    assert 'without a footer' in out['damage'][0] or 'past the end' in out['damage'][0]
    assert BagReader(tmp_path / 'out').complete


def test_flipped_byte_loses_one_chunk_and_is_reported(chunked_bag, tmp_path, monkeypatch,
                                                      capsys):
    from mcap.reader import make_reader
    path = chunked_bag / 'rec_0.mcap'
    with open(path, 'rb') as fh:
        chunk = sorted(make_reader(fh).get_summary().chunk_indexes,
                       key=lambda c: c.chunk_start_offset)[2]
    data = bytearray(path.read_bytes())
    data[chunk.chunk_start_offset + chunk.chunk_length - 10] ^= 0x40
    damaged = tmp_path / 'flip'
    damaged.mkdir()
    (damaged / 'rec_0.mcap').write_bytes(bytes(data))
    monkeypatch.setattr(replay_mod, 'node_inputs', lambda: (INPUTS, INPUT_TOPICS))
    monkeypatch.setattr(replay_mod, 'planner_runtime', lambda params: (ScriptedRuntime(), 1e-3))
    code = replay_cli.run(_args(str(damaged), '--out', str(tmp_path / 'out')))
    text = capsys.readouterr().out
    assert code == 3
    assert f'damage starts in {damaged / "rec_0.mcap"} at byte {chunk.chunk_start_offset}' \
        in text
    assert 'DAMAGED BAG: read ' in text


def _args(*argv):
    parser = argparse.ArgumentParser()
    replay_cli.add_arguments(parser)
    return parser.parse_args(argv)


def test_text_summary_and_progress_bar(input_bag, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(replay_mod, 'node_inputs', lambda: (INPUTS, INPUT_TOPICS))
    monkeypatch.setattr(replay_mod, 'planner_runtime', lambda params: (ScriptedRuntime(), 1e-3))
    code = replay_cli.run(_args(str(input_bag), '--progress', '--out', str(tmp_path / 'o')))
    captured = capsys.readouterr()
    assert code == 0
    assert 'messages read: 2000' in captured.out and 'triggers: 1 at 0.261 s' in captured.out
    assert 'replan at 0.261 s: cost 0.305; steps: right (0.231, -0.100) m' in captured.out
    assert 'rejected inputs: 0' in captured.out
    assert captured.err.rstrip().endswith('100%')
    bar = io.StringIO()
    progress = replay_cli.ProgressBar(bar, width=10)
    for f in (0.0, 0.5, 0.5, 1.0):
        progress(f)
    assert bar.getvalue() == '\r[..........]   0%\r[#####.....]  50%\r[##########] 100%\n'


def test_engine_refuses_bad_rate_and_period(input_bag):
    reader = BagReader(input_bag)
    with pytest.raises(BagError, match='rate'):
        ReplayEngine(reader, ScriptedRuntime(), inputs=INPUTS, input_topics=INPUT_TOPICS,
                     rate=0.0)
    with pytest.raises(BagError, match='period'):
        ReplayEngine(reader, ScriptedRuntime(), inputs=INPUTS, input_topics=INPUT_TOPICS,
                     tick_period_s=0.0)


@pytest.mark.parametrize('bag', ['talker', 'cdr_test', 'sqlite3/talker', 'sqlite3/cdr_test'])
def test_rosbag2_bags_without_inputs_exit_2_listing_topics(bag):
    out = subprocess.run([sys.executable, '-m', 'footstep_planner', 'replay',
                          str(rosbag2_bag(bag))], capture_output=True, text=True,
                         cwd=REPO, timeout=120)
    assert out.returncode == 2, out.stderr
    assert 'Traceback' not in out.stderr
    assert 'lacks planner inputs' in out.stderr
    expected = {'talker': ['/topic', 'std_msgs/msg/String', '/rosout'],
                'cdr_test': ['/test_topic', 'test_msgs/msg/BasicTypes', '/array_topic']
                }[bag.split('/')[-1]]
    for word in expected + ['/com_state', 'nav_msgs/msg/Odometry', '/joint_states',
                            'sensor_msgs/msg/JointState', 'geometry_msgs/msg/WrenchStamped']:
        assert word in out.stderr


# -- sqlite3 bags ---------------------------------------------------------------------------
def _db3(mcap_bag, out):
    """Return the .db3 file of a sqlite3 copy of ``mcap_bag`` written at ``out``."""
    return next(write_db3(mcap_bag, out).glob('*.db3'))


def _comparable(summary):
    return {k: v for k, v in summary.to_dict().items()
            if k not in ('bag', 'out', 'wall_time_s', 'realtime_factor')}


def test_sqlite3_bag_replays_as_its_mcap_form_with_the_same_refusals(tmp_path):
    """
    Replay a sqlite3 bag as its MCAP form, with the same refusals.

    Rejected (non-finite COM, wrong frame) and undecodable inputs, counted alike; the whole
    summary is the MCAP replay's, from the bag directory or the bare .db3.
    """
    def extra(writer, k):
        if k == 10:   # an estimator glitch: non-finite COM
            bad = ma.com_state_to_odometry(ComState(1.0, np.zeros(3), np.zeros(3)))
            bad.pose.pose.position.x = float('nan')
            writer.write_message('/com_state', bad, T0_NS + 1_000_000 * k + 500_000)
        if k == 20:
            bad = ma.com_state_to_odometry(ComState(1.0, np.zeros(3), np.zeros(3)))
            bad.child_frame_id = 'base_link'
            writer.write_message('/com_state', bad, T0_NS + 1_000_000 * k + 500_000)
        if k == 30:
            writer.write('/zmp', b'\x00\x01\x00\x00\x01', T0_NS + 1_000_000 * k + 500_000)
    mcap = make_input_bag(tmp_path / 'mcap', n_ms=300, push_k=100, extra=extra)
    db3 = _db3(mcap, tmp_path / 'db')
    from_mcap, _ = _replay(mcap, tmp_path / 'out_mcap')
    for bag in (db3.parent, db3):
        summary, rt = _replay(bag, tmp_path / f'out_{bag.name}')
        assert _comparable(summary) == _comparable(from_mcap)
    assert summary.rejected == {'com_state': 2, 'zmp': 1} and summary.undecodable == 1
    assert 'non-finite' in summary.rejection_reasons[0]
    assert "child_frame_id is 'base_link'" in summary.rejection_reasons[1]
    assert summary.replans and not summary.ok
    assert BagReader(tmp_path / f'out_{db3.name}').complete   # the output bag is MCAP


def test_sqlite3_bag_lacking_or_mistyping_inputs_is_refused(tmp_path):
    from std_msgs.msg import String

    def extra(writer, k):
        writer.write_message('/zmp_text', String(data='x'), T0_NS + 1_000_000 * k)
    mcap = make_input_bag(tmp_path / 'mcap', n_ms=5, rename={'/zmp': '/zmp_raw'}, extra=extra)
    db3 = _db3(mcap, tmp_path / 'db')
    with pytest.raises(MissingInputsError, match='/zmp_text is std_msgs/msg/String, the zmp'):
        _replay(db3, tmp_path / 'out', remap={'/zmp_text': '/zmp'})
    with pytest.raises(MissingInputsError, match=r'(?s)lacks planner inputs: zmp.*'
                                                 r'/zmp_raw +geometry_msgs/msg/PointStamped'):
        _replay(db3.parent, tmp_path / 'out')
    assert not (tmp_path / 'out').exists()


@pytest.mark.parametrize('cut_fraction', [0.3, 0.7])
def test_truncated_db3_replays_what_it_can_and_exits_3(tmp_path, monkeypatch, capsys,
                                                       cut_fraction):
    db3 = _db3(make_input_bag(tmp_path / 'mcap'), tmp_path / 'db')
    data = db3.read_bytes()
    db3.write_bytes(data[:int(len(data) * cut_fraction)])
    monkeypatch.setattr(replay_mod, 'node_inputs', lambda: (INPUTS, INPUT_TOPICS))
    monkeypatch.setattr(replay_mod, 'planner_runtime', lambda params: (ScriptedRuntime(), 1e-3))
    code = replay_cli.run(_args(str(db3.parent), '--json', '--out', str(tmp_path / 'out')))
    out = json.loads(capsys.readouterr().out)
    assert code == 3 and not out['ok']
    assert 0 < out['messages_total'] < 2000
    assert any('truncated' in d for d in out['damage'])
    # what was read is all in the output bag, each message as it was recorded
    replayed = BagReader(tmp_path / 'out')
    assert replayed.complete
    original = {(m.topic, bytes(m.data)) for m in BagReader(tmp_path / 'mcap').messages()}
    inputs = [(m.topic, bytes(m.data))
              for m in replayed.messages(topics=[f'/{t}' for t in INPUT_TOPICS.values()])]
    assert len(inputs) == out['messages_total'] and set(inputs) <= original


def test_db3_with_a_table_missing_is_a_clean_error(tmp_path, monkeypatch, capsys):
    """
    Fail cleanly on a .db3 with a table missing.

    No messages table: the topics are known (the inputs are there), nothing is replayed,
    exit 3 naming the damage. No topics table in a bare .db3: nothing says what the messages
    are, the bag is refused (exit 2) with the damage listed.
    """
    import sqlite3
    monkeypatch.setattr(replay_mod, 'node_inputs', lambda: (INPUTS, INPUT_TOPICS))
    monkeypatch.setattr(replay_mod, 'planner_runtime', lambda params: (ScriptedRuntime(), 1e-3))
    db3 = _db3(make_input_bag(tmp_path / 'mcap', n_ms=50), tmp_path / 'db')
    good = db3.read_bytes()
    for table, bag, expected_code, said in [
            ('messages', db3.parent, 3, 'DAMAGED BAG: read 0 messages'),
            ('topics', db3, 2, 'lacks planner inputs')]:
        db3.write_bytes(good)
        conn = sqlite3.connect(db3)
        conn.execute(f'DROP TABLE {table}')
        conn.commit()
        conn.close()
        code = replay_cli.run(_args(str(bag), '--out', str(tmp_path / f'out_{table}')))
        captured = capsys.readouterr()
        text = captured.out + captured.err
        assert code == expected_code, text
        assert 'Traceback' not in text
        assert f'no {table} table' in text and said in text


def _footstep_paths(bag):
    """(log time s, footsteps) of every /planned_footsteps message in a bag."""
    reader = BagReader(bag)
    return [(m.log_time_ns * 1e-9, ma.path_to_footsteps(reader.decode(m)))
            for m in reader.messages(topics=['/planned_footsteps'])]


@pytest.mark.ros
def test_demo_recording_replays_to_the_decisions_taken_live(tmp_path):
    """
    Replay the demo's recording offline to the decisions the live planner took.

    The demo (bridge + planner as separate processes over DDS, recorded with
    ``footstep-planner record``) replayed offline decides the push as the live planner did:
    same sides, positions within 1 mm, landing times within 1 ms.

    The push's decision depends on the recorded inputs and on when it acts (from the live
    input age and output delay), which the live planner records on /planner_decision.
    Later ones (a healthy recovery has none) also depend on when the live node's deferred
    whole-body work went out, which its wall-clock budget set and no bag records (the
    replay counts work in pieces instead): on a machine too loaded for the live 1 kHz
    loops, the live robot needs more replans, and those are compared in number only when
    the live recovery was the healthy single replan.
    """
    demo = subprocess.run([sys.executable, '-m', 'footstep_planner', 'demo', '--out',
                           str(tmp_path / 'demo'), '--json'], capture_output=True, text=True,
                          cwd=REPO, timeout=600)
    assert demo.stdout, demo.stderr
    summary = json.loads(demo.stdout)
    bag = summary['bag']
    out = subprocess.run([sys.executable, '-m', 'footstep_planner', 'replay', bag, '--out',
                          str(tmp_path / 'replay'), '--json'], capture_output=True, text=True,
                         cwd=REPO, timeout=600)
    assert out.returncode == 0, out.stderr
    live, replayed = _footstep_paths(bag), _footstep_paths(tmp_path / 'replay')
    assert live and replayed, 'no footsteps published'
    if len(live) == 1:  # the healthy recovery: one decision, live and replayed
        assert len(replayed) == 1, (summary, len(replayed))
    (_, steps_live), (_, steps_replay) = live[0], replayed[0]
    assert [s.side for s in steps_live] == [s.side for s in steps_replay]
    for a, b in zip(steps_live, steps_replay):
        assert np.hypot(a.x - b.x, a.y - b.y) <= 1e-3
        assert abs(a.t_land_s - b.t_land_s) <= 1e-3


def _planner_outputs(bag):
    """
    Return (topic, log time ns, decoded text) of the plans a replay published.

    Not the diagnostics, whose timing figures vary.
    """
    reader = BagReader(bag)
    topics = ['/planned_footsteps', '/planned_com', '/planned_zmp', '/joint_trajectory',
              '/planner_decision']
    return [(m.topic, m.log_time_ns, str(reader.decode(m)))
            for m in reader.messages(topics=topics)]


def test_db3_of_a_demo_recording_replays_to_the_decisions_of_its_mcap_form(tmp_path):
    """
    Replay a .db3 of a demo recording to the decisions of its MCAP form.

    The offline demo's recording (the planner's inputs at 1 kHz, its outputs and
    /planner_decision) copied to a .db3: the real planner replayed over it decides as over
    the MCAP bag -- same replans, same outputs in the same ticks -- and as while recording.
    """
    from footstep_planner.bags.offline_demo import record_offline_demo, steps_close
    mcap = tmp_path / 'demo'
    recorded = record_offline_demo(mcap, duration_s=1.5, push_time_s=0.3)
    db3 = _db3(mcap, tmp_path / 'demo_db3')
    assert BagReader(db3).message_count == BagReader(mcap).message_count
    from_mcap = replay_bag(mcap, tmp_path / 'replay_mcap')
    from_db3 = replay_bag(db3, tmp_path / 'replay_db3')
    assert from_db3.ok and from_db3.rejected == {} and from_db3.replans
    assert from_db3.replans == from_mcap.replans
    assert steps_close(recorded['replans'], from_db3.replans, 0.0, 0.0)
    assert from_db3.published == from_mcap.published
    assert from_db3.messages_read == from_mcap.messages_read
    assert _planner_outputs(tmp_path / 'replay_db3') == _planner_outputs(tmp_path / 'replay_mcap')


def _record_live(path, output_delay_s: float, duration_s: float = 1.2, push_at_s: float = 0.5):
    """
    Record the simulated loop with ``output_delay_s`` (s) of output delay, as a recorder would.

    Everything the demo records: inputs, echoes, probes, outputs, decisions. Returns the live
    decisions as ``ReplaySummary.replans`` lists them, and the planner's estimate (s).
    """
    from footstep_planner.bags.replay_summary import _plan_record
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop
    runtime = PlannerRuntime({'node.deterministic_work': True})
    runtime.warm_up()
    loop = SimulatedRobotLoop(runtime, output_delay_s=output_delay_s)
    decisions = []
    with BagWriter(path) as writer:
        loop.arm(T0_NS * 1e-9)
        for k in range(int(round(duration_s * 1000))):
            t_ns = T0_NS + k * 1_000_000
            if k == int(round(push_at_s * 1000)):
                loop.push([597.0, 0.0, 0.0])
            sensors, result = loop.step(t_ns * 1e-9)
            for topic, msg in sensors + [(replay_mod.absolute(t), m) for t, m in result.outputs]:
                writer.write_message(topic, msg, t_ns)
            if result.replanned:
                decisions.append(_plan_record(t_ns * 1e-9, result.plan))
    return decisions, runtime.output_delay.estimate_s


def test_a_replay_of_a_new_bag_measures_the_live_output_delay_from_its_probes(tmp_path):
    """
    Date the replayed plans as live from the recorded probes and their echoes.

    The live planner dates a plan with the output delay its probes measured; without the
    recorded decisions (``/planner_decision`` remapped away) the replay dates its plans with
    the same measured delay, so it takes the same decisions; it sends no probes itself.
    """
    from footstep_planner.bags.offline_demo import steps_close
    live, estimate_s = _record_live(tmp_path / 'live', output_delay_s=0.020)
    assert live and estimate_s == pytest.approx(0.020, abs=1e-6)
    summary = replay_bag(tmp_path / 'live', tmp_path / 'replay',
                         remap={'/planner_decision': '/live_decision'})
    assert summary.ok and summary.rejected == {}
    assert steps_close(live, summary.replans, 0.0, 0.0), (live, summary.replans)
    assert '/output_probe' not in summary.published
    probes = BagReader(tmp_path / 'replay').topics['/output_probe'].message_count
    assert probes == BagReader(tmp_path / 'live').topics['/output_probe'].message_count
