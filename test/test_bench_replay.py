"""Bench section ``replay``: the same-run baselines it reports, and (benchmark marker) the
whole section in quick mode."""
import pytest

from footstep_planner.bags.writer import BagWriter
from footstep_planner.bench import replay as bench_replay


def test_baselines_count_and_decode_the_planner_inputs(tmp_path):
    from geometry_msgs.msg import PointStamped
    from std_msgs.msg import String
    bag = tmp_path / 'bag'
    with BagWriter(bag) as writer:
        for k in range(200):
            writer.write_message('/zmp', PointStamped(), 10**18 + k * 10**6)
            writer.write_message('/other', String(data='x'), 10**18 + k * 10**6)
    base = bench_replay._baselines(bag, duration_s=0.2)
    assert base['messages'] == 400 and base['inputs'] == 200
    assert base['read_only_factor'] > 0 and base['read_decode_factor'] > 0
    assert base['decode_us_per_input'] > 0 and base['read_cdr_inputs_factor'] > 0


@pytest.mark.benchmark
def test_quick_section_reports_the_factor_and_the_decisions():
    out = bench_replay.run(quick=True)['replay_realtime_factor']
    assert out['runs'] == 1 and out['recording_s'] == 10.0
    assert out['same_decisions_as_recorded'] and out['replans'] >= 1
    assert out['median'] > 0 and out['target'] == 20.0
