# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo --driver mujoco``: one short live run, judged from the recorded truth.

Bridge (MuJoCo) and planner as separate processes over real DDS, recorded to an MCAP bag;
the summary's verdict must be the truth judge's on that bag's ``/sim/ground_truth``. The
recovery itself is another issue's: the run is short (1 s after the push, too short for
"at rest 5 s after it"), so it is never recovered, and the summary must say why.
"""
import json
from pathlib import Path
import subprocess
import sys

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize('argv, match', [
    (['--frames'], '--driver mujoco'),
    (['--driver', 'mujoco', '--soak-s', '10'], 'mock robot only'),
    (['--driver', 'mujoco', '--recover-s', '-1'], '--recover-s')])
def test_options_that_cannot_go_together_are_refused(capsys, argv, match):
    from footstep_planner import cli
    assert cli.main(['demo', *argv]) == 2
    assert match in capsys.readouterr().err


def test_the_mujoco_run_records_the_truth_but_the_mock_run_does_not():
    from footstep_planner.demo.session import GROUND_TRUTH_TOPIC, recorded_topics
    assert GROUND_TRUTH_TOPIC in recorded_topics('mujoco')
    assert GROUND_TRUTH_TOPIC not in recorded_topics('mock')


@pytest.mark.ros
def test_a_live_mujoco_demo_is_judged_from_the_recorded_truth(tmp_path):
    from footstep_planner.demo.recovery_report import read_recording
    from footstep_planner.demo.truth_report import judge_recording
    run = subprocess.run([sys.executable, '-m', 'footstep_planner', 'demo', '--driver',
                          'mujoco', '--recover-s', '1.0', '--frames', '--json', '--out',
                          str(tmp_path)], capture_output=True, text=True, cwd=REPO, timeout=600)
    assert run.stdout, run.stderr[-3000:]
    s = json.loads(run.stdout)
    assert s['driver'] == 'mujoco' and s['exit_codes'] == {'bridge': 0, 'planner': 0}, s
    verdict = s['judge']
    assert verdict['judge'] == 'ground_truth' and s['recovered'] == verdict['recovered']
    assert run.returncode == (0 if s['recovered'] else 1)
    assert not s['recovered'] and not verdict['criteria']['at_rest'] and verdict['reasons']
    assert verdict['figures']['rate_hz'] >= 100.0, verdict['figures']
    # the verdict is the bag's: judged again from the recording (pushed when the recorded
    # external_force went out), the same
    rec = read_recording(s['bag'])
    assert len(rec.truth) > 100 and rec.force_t.size == 1
    again, _, _ = judge_recording(rec, float(rec.force_t[0]))
    assert again['criteria'] == verdict['criteria']
    assert any(p.endswith('truth.png') and Path(p).is_file() for p in s['plots'])
    frames = s['frames']
    assert frames['status'] in ('written', 'unavailable'), frames
    assert frames['status'] == 'unavailable' or Path(frames['path']).is_file()
