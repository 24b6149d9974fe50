# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The offline demo recording (bridge core + mock robot + planner runtime in one loop) replayed.

The replay through the real planner takes exactly the decisions taken while recording, and
twice the same.
"""
from footstep_planner.bags.offline_demo import PERIOD_NS, record_offline_demo, steps_close, T0_NS
from footstep_planner.bags.reader import BagReader
from footstep_planner.bags.replay import replay_bag
from footstep_planner.bags.writer import BagWriter
import pytest

DURATION_S = 1.5


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    bag = tmp_path_factory.mktemp('offline') / 'demo'
    return bag, record_offline_demo(bag, duration_s=DURATION_S, push_time_s=0.3)


def test_recording_has_inputs_outputs_and_a_replan(recording):
    bag, info = recording
    reader = BagReader(bag)
    assert reader.complete
    n = int(DURATION_S * 1000)
    for topic in ('/com_state', '/zmp', '/lfsensor', '/rfsensor', '/joint_states', '/imu'):
        assert reader.topics[topic].message_count == n
    assert reader.topics['/external_force'].message_count == 1
    assert info['replans'], 'the 597 N push must trigger a replan'
    first = info['replans'][0]
    assert 0.3 < first['t_s'] - 1_765_000_000 < 0.6 and first['steps']
    assert reader.topics['/joint_trajectory'].message_count >= 1
    assert reader.topics['/planned_footsteps'].message_count == len(info['replans'])


def test_replay_takes_the_recorded_decisions_exactly(recording, tmp_path):
    bag, info = recording
    first = replay_bag(bag, tmp_path / 'a')
    assert first.ok and first.rejected == {}
    assert steps_close(info['replans'], first.replans, 0.0, 0.0)
    assert [p['cost'] for p in first.replans] == [p['cost'] for p in info['replans']]
    second = replay_bag(bag, tmp_path / 'b')
    assert second.replans == first.replans
    assert second.published == first.published and second.events == first.events
    # every output, in the same tick, the same content -- the deferred ones too (the replay
    # counts the whole-body work in pieces, not seconds); only timing figures may differ
    outputs = [_outputs(tmp_path / name) for name in 'ab']
    assert outputs[0] == outputs[1]
    topics = {topic for topic, _, _ in outputs[0]}
    assert {'/joint_trajectory', '/planned_footsteps', '/planned_footstep_markers',
            '/planned_com', '/planned_zmp', '/diagnostics'} <= topics
    # the streamed windows of the full trajectory are there, not just the trigger's one
    assert sum(t == '/joint_trajectory' for t, _, _ in outputs[0]) > len(first.replans)


def test_recorder_delays_do_not_change_the_replay(recording, tmp_path):
    """
    Replay a late recorder's bag as the punctual one.

    A recorder that logs every bridge tick 4.3-4.7 ms late (DDS delivery, its own timer and
    disk): the replay runs on the header stamps, so it publishes the same outputs in the
    same ticks as from the punctual recording.
    """
    bag, _ = recording
    late = tmp_path / 'late'
    reader = BagReader(bag)
    with BagWriter(late) as writer:
        for name, info in reader.topics.items():
            writer.add_topic(name, info.type_name)
        for m in reader.messages():
            k = (m.log_time_ns - T0_NS) // PERIOD_NS
            writer.write(m.topic, m.data, m.log_time_ns + 4_700_000 - 200_000 * (k % 3),
                         m.publish_time_ns)
    on_time, delayed = replay_bag(bag, tmp_path / 'a'), replay_bag(late, tmp_path / 'b')
    assert on_time.replans and delayed.replans == on_time.replans
    assert _outputs(tmp_path / 'a') == _outputs(tmp_path / 'b')


def test_decisions_do_not_depend_on_how_ticks_group_the_samples(recording, tmp_path):
    """
    Take the same decisions however ticks group the samples.

    Ticking every 2 ms, each tick gets two COM samples (as a late tick does live): the
    planner judges every sample, so it replans from the same samples; the plans act at most
    a tick later (prediction to the act time) and choose the same steps within that.
    """
    bag, _ = recording
    every_ms = replay_bag(bag, tmp_path / 'a')
    every_2ms = replay_bag(bag, tmp_path / 'b', params={'node.tick_period_s': 0.002})
    assert every_ms.replans and len(every_2ms.replans) == len(every_ms.replans)
    for a, b in zip(every_ms.replans, every_2ms.replans):
        assert 0.0 <= b['t_s'] - a['t_s'] <= 2.5e-3
        assert 0.0 <= b['state_time_s'] - a['state_time_s'] <= 2.5e-3
        assert [s['side'] for s in b['steps']] == [s['side'] for s in a['steps']]
        for sa, sb in zip(a['steps'], b['steps']):
            assert abs(sb['x'] - sa['x']) + abs(sb['y'] - sa['y']) <= 5e-3
            assert abs(sb['t_land_s'] - sa['t_land_s']) <= 5e-3


#: diagnostics values that measure the machine, not the planner's decisions
TIMING_KEYS = {'tick_p50_us', 'tick_p99_us', 'tick_max_us', 'overruns', 'replan_latency_us',
               'period_p50_us', 'period_p99_us', 'period_max_us', 'late_periods'}
INPUTS = {'/com_state', '/zmp', '/lfsensor', '/rfsensor', '/joint_states'}


def _outputs(bag):
    """
    Return (topic, log time ns, content) of every planner output of a replay's bag.

    The content is the decoded message (its text: every field, floats exactly), for
    diagnostics without the timing values. Not the CDR bytes: rclpy leaves alignment padding
    uninitialised, so equal messages can serialise to different bytes.
    """
    reader = BagReader(bag)
    out = []
    for m in reader.messages():
        if m.topic in INPUTS:
            continue
        content = str(reader.decode(m))
        if m.topic == '/diagnostics':
            content = []
            for status in reader.decode(m).status:
                # a tick's work longer than its period is a timing fact (a WARN), so is
                # its absence ('ok'): either may come on a loaded machine
                timing = 'overrun' in status.message or status.message == 'ok'
                content.append((status.name, status.hardware_id,
                                None if timing else (status.level, status.message),
                                [(kv.key, kv.value) for kv in status.values
                                 if kv.key not in TIMING_KEYS]))
        out.append((m.topic, m.log_time_ns, content))
    return out


def test_steps_close_tolerances():
    a = [{'t_s': 1.0, 'steps': [{'side': 'right', 'x': 0.2, 'y': -0.1, 't_land_s': 1.4}]}]
    near = [{'t_s': 1.0009, 'steps': [{'side': 'right', 'x': 0.2007, 'y': -0.1,
                                       't_land_s': 1.4009}]}]
    assert steps_close(a, near) and not steps_close(a, near, position_tol_m=1e-4)
    assert not steps_close(a, near, time_tol_s=1e-4)
    assert not steps_close(a, [{'t_s': 1.0, 'steps': [dict(a[0]['steps'][0], side='left')]}])
    assert not steps_close(a, a + a) and not steps_close(a, [{'t_s': 1.0, 'steps': []}])
