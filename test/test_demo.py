# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo`` bookkeeping: a second run keeps the first run's recording.

(The experiment itself runs over DDS in ``test_replay.py``, which replays its bag.)
"""
import os

from footstep_planner.demo.session import keep_previous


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


def _summary(**kw):
    push = {'force_n': 597.0, 'direction_deg': 0.0, 'duration_s': 0.1, 'time_s': 0.5,
            'trigger_time_s': 0.62, 'recovered': True, 'fallen': False, 'com_error_m': 0.003}
    base = {'recovered': False, 'trigger_time_s': 0.62, 'push_time_s': 0.5, 'replans': 2,
            'replan_latency_us': 900.0, 'steps': [], 'overruns': 0, 'bag': 'b', 'plots': [],
            'tick_us': {'p50': 30.0, 'p99': 500.0, 'max': 900.0}, 'final_com_error_m': 0.2,
            'pushes': [push, dict(push, force_n=400.0, direction_deg=90.0, duration_s=0.2,
                                  time_s=4.0, trigger_time_s=None, recovered=False,
                                  fallen=True, com_error_m=0.45)],
            'exit_codes': {'bridge': 0, 'planner': -9}}
    return dict(base, **kw)


def test_the_text_summary_lists_each_push_and_both_exit_codes(capsys):
    from footstep_planner.demo.session import print_summary
    print_summary(_summary())
    text = capsys.readouterr().out
    assert 'push 1: 597 N at 0.500 s, 0 deg, 0.1 s: recovered; replan at 0.620 s' in text
    assert 'push 2: 400 N at 4.000 s, 90 deg, 0.2 s: fallen; no replan, COM 45.0 cm' in text
    assert 'node exit codes: bridge 0, planner -9' in text


def test_a_run_that_did_not_finish_still_reports_the_exit_codes(capsys):
    from footstep_planner.demo.session import print_summary
    print_summary({'recovered': False, 'error': 'the run did not finish',
                   'exit_codes': {'bridge': 1, 'planner': 0}})
    text = capsys.readouterr().out
    assert 'error: the run did not finish' in text and 'bridge 1, planner 0' in text
