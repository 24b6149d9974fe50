"""``footstep-planner demo`` bookkeeping: a second run keeps the first run's recording.

(The experiment itself runs over DDS in ``test_replay.py``, which replays its bag.)"""
import os

from footstep_planner.demo import keep_previous


def _recording(path, text):
    path.mkdir()
    (path / 'push_recovery_0.mcap').write_text(text)
    (path / 'metadata.yaml').write_text('rosbag2_bagfile_information: {}\n')


def test_a_second_run_keeps_the_first_recording_intact(tmp_path):
    bag = tmp_path / 'push_recovery'
    _recording(bag, 'first')
    os.utime(bag, (1_800_000_000, 1_800_000_000))
    kept = keep_previous(bag)
    assert kept is not None and not bag.exists()
    assert kept.name.startswith('push_recovery.') and kept.parent == tmp_path
    assert (kept / 'push_recovery_0.mcap').read_text() == 'first'
    _recording(bag, 'second')
    os.utime(bag, (1_800_000_000, 1_800_000_000))   # same second: a suffix, not a clash
    kept2 = keep_previous(bag)
    assert kept2 != kept and (kept2 / 'push_recovery_0.mcap').read_text() == 'second'
    assert (kept / 'push_recovery_0.mcap').read_text() == 'first'


def test_nothing_to_keep(tmp_path):
    bag = tmp_path / 'push_recovery'
    assert keep_previous(bag) is None
    bag.mkdir()
    assert keep_previous(bag) is None and bag.exists()   # empty: the recorder may use it
