# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Bench section ``replay``: its same-run baselines and what its headline factor times.

And (benchmark marker) the whole section in quick mode.
"""
import time
from types import SimpleNamespace

from footstep_planner.bags import mcap_storage
from footstep_planner.bags.reader import BagReader
from footstep_planner.bags.writer import BagWriter
from footstep_planner.bench import replay as bench_replay
from geometry_msgs.msg import PointStamped
import msg_adapters as ma
import pytest
from std_msgs.msg import String


def _bag(path, n=200):
    with BagWriter(path) as writer:
        for k in range(n):
            msg = PointStamped()
            msg.header.stamp.sec, msg.header.stamp.nanosec = 10**9, k * 10**6
            writer.write_message('/zmp', msg, 10**18 + k * 10**6)
            writer.write_message('/other', String(data='x'), 10**18 + k * 10**6)
    return path


def test_baselines_read_the_planner_inputs_as_the_replay_does(tmp_path, monkeypatch):
    bag = _bag(tmp_path / 'bag')

    def not_the_replays_read_path(self, topics=None):
        raise AssertionError('the replay reads BagReader.batches, not messages()')
    monkeypatch.setattr(BagReader, 'messages', not_the_replays_read_path)
    base = bench_replay._baselines(bag, duration_s=0.2)
    assert base['messages'] == 400 and base['inputs'] == 200
    assert base['read_only_factor'] > 0 and base['read_decode_factor'] > 0
    assert base['decode_us_per_input'] > 0 and base['read_cdr_inputs_factor'] > 0
    assert base['open_scan_s'] > 0


class _Runtime:
    def on_input(self, role, sample, now_s):
        return True

    def reject(self, role, reason):
        return False

    def tick(self, now_s):
        return SimpleNamespace(outputs=[], replanned=False, plan=None, events=[])


def test_headline_time_includes_opening_the_bag_and_closing_the_output(tmp_path,
                                                                       monkeypatch):
    """
    Time what a user waits for, not only the replay loop.

    The scan before the replay loop and the output bag's close after it are in the timed
    replay.
    """
    bag = _bag(tmp_path / 'bag')
    scan_file, close = mcap_storage.scan_file, BagWriter.close

    def slow_scan(path):
        time.sleep(0.2)
        return scan_file(path)

    def slow_close(self):
        time.sleep(0.1)
        close(self)
    monkeypatch.setattr(mcap_storage, 'scan_file', slow_scan)
    monkeypatch.setattr(BagWriter, 'close', slow_close)
    summary, wall_s = bench_replay._timed_replay(
        bag, tmp_path / 'out', runtime=_Runtime(), inputs={'zmp': (PointStamped,
                                                                   ma.point_to_zmp)},
        input_topics={'zmp': '/zmp'})
    assert summary.ok and summary.ticks == 200
    assert wall_s >= summary.wall_time_s + 0.3
    assert (tmp_path / 'out' / 'metadata.yaml').exists()


@pytest.mark.benchmark
def test_quick_section_reports_the_factor_and_the_decisions():
    out = bench_replay.run(quick=True)['replay_realtime_factor']
    assert out['runs'] == 1 and out['recording_s'] == 10.0
    assert out['same_decisions_as_recorded'] and out['replans'] >= 1
    assert out['median'] > 0 and out['target'] == 20.0
    # the headline includes opening the bag and closing the output: never above the loop's
    assert out['median'] <= out['loop_only_factor']['median']
