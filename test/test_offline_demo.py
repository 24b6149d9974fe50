"""The offline demo recording (bridge core + mock robot + planner runtime in one loop) and
its replay: the replay through the real planner takes exactly the decisions taken while
recording, and twice the same."""
import pytest

from footstep_planner.bags.offline_demo import record_offline_demo, steps_close
from footstep_planner.bags.reader import BagReader
from footstep_planner.bags.replay import replay_bag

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
    # The same footstep messages, and the same trajectory in every trigger tick. (When the
    # deferred outputs go out depends on PlannerRuntime's wall-clock work budget, so their
    # tick may differ between runs; their content may not.)
    readers = [BagReader(tmp_path / name) for name in 'ab']
    paths = [[str(r.decode(m)) for m in r.messages(['/planned_footsteps'])] for r in readers]
    assert paths[0] == paths[1] and len(paths[0]) == len(info['replans'])
    trigger_us = {round(p['t_s'] * 1e6) for p in first.replans}  # ticks on whole ms
    first_windows = [[(m.log_time_ns, str(r.decode(m))) for m in r.messages(['/joint_trajectory'])
                      if round(m.log_time_ns / 1000) in trigger_us] for r in readers]
    assert first_windows[0] == first_windows[1] and first_windows[0]


def test_steps_close_tolerances():
    a = [{'t_s': 1.0, 'steps': [{'side': 'right', 'x': 0.2, 'y': -0.1, 't_land_s': 1.4}]}]
    near = [{'t_s': 1.0009, 'steps': [{'side': 'right', 'x': 0.2007, 'y': -0.1,
                                       't_land_s': 1.4009}]}]
    assert steps_close(a, near) and not steps_close(a, near, position_tol_m=1e-4)
    assert not steps_close(a, near, time_tol_s=1e-4)
    assert not steps_close(a, [{'t_s': 1.0, 'steps': [dict(a[0]['steps'][0], side='left')]}])
    assert not steps_close(a, a + a) and not steps_close(a, [{'t_s': 1.0, 'steps': []}])
