# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo --walk``: its command line, its judge, and one run over real DDS.

The DDS case runs the command itself (bridge, planner, operator and recorder as the user
gets them, on this test's ``ROS_DOMAIN_ID``): a short walk, one forward push mid-swing,
the walk on for two steps, the stop; it asserts on the summary's walking figures.
"""
import json
import math
import os
from pathlib import Path
import subprocess
import sys

from footstep_planner import cli
from footstep_planner.demo.main import usage_conflict
from footstep_planner.demo.walk_report import (at_rest_in_box, landing_errors, resume_time_s,
                                               walk_verdict, WalkRecording)
from footstep_planner.types import Footstep
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]


def _parse(*argv):
    return cli.build_parser().parse_args(['demo', *argv])


def test_walk_flags_parse_with_their_defaults():
    args = _parse('--walk', '--push', '300@3.2:90:0.1')
    assert args.walk and args.walk_speed_mps == 0.25 and args.walk_steps_after == 4
    assert args.push[0].force_n == 300.0 and args.push[0].direction_deg == 90.0
    assert usage_conflict(args) is None
    assert not _parse().walk


@pytest.mark.parametrize('argv', [['--walk-speed-mps', '0'], ['--walk-speed-mps', '1.5'],
                                  ['--walk-steps-after', '0'], ['--walk-steps-after', 'x']])
def test_bad_walk_values_are_argparse_errors(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(['demo', '--walk', *argv])
    assert exc.value.code == 2
    assert '--walk-' in capsys.readouterr().err


@pytest.mark.parametrize('argv', [['--repeat', '2'], ['--soak-s', '10'],
                                  ['--driver', 'mujoco']])
def test_walk_refuses_what_it_does_not_do(argv, capsys):
    assert cli.main(['demo', '--walk', *argv]) == 2
    assert '--walk runs once on the mock robot' in capsys.readouterr().err


def _driver(t, left, right, lx=0.0, rx=0.0):
    return (t, {'left_contact': str(left).lower(), 'right_contact': str(right).lower(),
                'left_sole_x': lx, 'left_sole_y': 0.09, 'right_sole_x': rx,
                'right_sole_y': -0.09, 'fallen': 'false'})


def test_landings_are_matched_to_the_planned_step_of_their_side():
    rec = WalkRecording(t_zero_s=0.0)
    rec.driver = [_driver(0.9, True, False), _driver(1.0, True, True, rx=0.203),
                  _driver(1.5, False, True, rx=0.203), _driver(1.6, True, True, 0.5, 0.203)]
    rec.planned = {('right', 980): Footstep('right', 0.2, -0.09, 0.98),
                   ('left', 2000): Footstep('left', 0.4, 0.09, 2.0)}
    rows = landing_errors(rec)
    assert [(r['side'], r['planned']) for r in rows] == [('right', True), ('left', False)]
    assert rows[0]['error_m'] == pytest.approx(0.003)
    assert math.isnan(rows[1]['error_m'])


def test_the_walk_resumes_after_a_standing_report_or_never_broke_off():
    rec = WalkRecording(t_zero_s=0.0)
    rec.walking = [(t, {'walking': w}) for t, w in
                   ((1.0, 'true'), (2.0, 'true'), (3.0, 'false'), (4.0, 'true'))]
    assert resume_time_s(rec, 2.5) == 4.0
    assert resume_time_s(rec, 0.5) == 4.0
    rec.walking = rec.walking[:2]
    assert resume_time_s(rec, 1.5) == 1.5    # never broke off: counted from the push
    rec.walking.append((3.0, {'walking': 'false'}))   # broke off and never walked again
    assert resume_time_s(rec, 1.5) is None


def test_at_rest_in_the_box_is_ihmc_s_box_and_still():
    t = np.linspace(0.0, 1.0, 101)
    com = np.tile([2.25, 0.0, 0.8], (101, 1))
    still = np.zeros((101, 3))
    soles = ((2.0, 0.09), (2.0, -0.09))
    assert at_rest_in_box(t, com, still, soles) == (True, (0.25, 0.0))
    assert not at_rest_in_box(t, com + [0.1, 0.0, 0.0], still, soles)[0]   # 0.35 m ahead
    moving = still + [0.1, 0.0, 0.0]
    assert not at_rest_in_box(t, com, moving, soles)[0]


def _figures(**kw):
    base = {'fallen': False, 'walk_resumed': True, 'steps_after_recovery': 4,
            'at_rest_in_box': True, 'box_error_m': [0.1, 0.0], 'progress_m': 0.6}
    return dict(base, **kw)


def test_the_verdict_needs_no_fall_the_steps_after_and_rest_in_the_box():
    assert walk_verdict(_figures(), 4) == (True, [])
    assert not walk_verdict(_figures(steps_after_recovery=3), 4)[0]
    assert not walk_verdict(_figures(walk_resumed=False), 1)[0]
    assert not walk_verdict(_figures(fallen=True), 4)[0]
    assert walk_verdict(_figures(progress_m=0.4), 4, 0.4)[0]
    assert not walk_verdict(_figures(progress_m=-3.3), 4, 0.4)[0]   # walked back
    assert not walk_verdict(_figures(progress_m=math.nan), 4, 0.4)[0]
    ok, reasons = walk_verdict(_figures(at_rest_in_box=False, box_error_m=[0.4, 0.0]), 4)
    assert not ok and 'COM - centre = (+0.400, +0.000) m' in reasons[0]


STEPS_AFTER = 2
PUSH = '250@3.5:0:0.1'


@pytest.fixture(scope='module')
def walk_run(tmp_path_factory):
    """Run ``demo --walk --json`` once: a 0.25 m/s walk, 250 N forward mid-swing at 3.5 s."""
    out = tmp_path_factory.mktemp('demo_walk')
    env = dict(os.environ)
    env.setdefault('ROS_DOMAIN_ID', '87')
    cmd = [sys.executable, '-m', 'footstep_planner.cli', 'demo', '--walk', '--json',
           '--out', str(out), '--push', PUSH, '--walk-steps-after', str(STEPS_AFTER)]
    done = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True,
                          timeout=400)
    summary = json.loads(done.stdout)
    walk = summary.get('walk', {})
    print(json.dumps({k: v for k, v in walk.items() if k != 'final_soles_xy'}, indent=1),
          summary.get('judge'), summary.get('replan_reasons'))
    return out, done, summary


@pytest.mark.ros
def test_demo_walk_over_dds_walks_is_pushed_and_reports_the_walk(walk_run):
    """The run goes to its end: both nodes exit 0, the walk and the push are in the summary."""
    out, done, summary = walk_run
    assert 'error' not in summary, (summary, done.stderr[-3000:])
    assert summary['exit_codes'] == {'bridge': 0, 'planner': 0}, done.stderr[-3000:]
    walk = summary['walk']
    assert walk['steps_before_push'] >= 3, walk          # it walked before the push
    assert summary['pushes'][0]['force_n'] == 250.0 and summary['command'][0] == 0.25
    assert walk['steps_taken'] == len(summary['walk_landings']) >= walk['steps_before_push']
    first = summary['walk_landings'][0]
    assert first['planned'] and first['error_m'] <= 0.01, first   # the first step on plan
    assert walk['fallen'] == summary['fallen'] and (summary['recovered'] == (
        not walk['fallen'] and walk['at_rest_in_box'] and walk['walk_resumed']
        and walk['steps_after_recovery'] >= STEPS_AFTER
        and walk['progress_m'] >= 0.5 * STEPS_AFTER * 0.25 * 0.8)), summary['judge']
    assert Path(summary['bag']).is_dir()
    for name in ('walk_top_view.png', 'walk_com_zmp.png', 'com_zmp.png'):
        assert (out / name).stat().st_size > 10_000
    assert done.returncode == (0 if summary['recovered'] else 1)


# a measurement, not a gate (as test/integration/test_walking_dds.py's walks): live on the
# shared cores the walk recovered in few of ten runs (doc/design/walking.md, "demo --walk")
@pytest.mark.ros
@pytest.mark.benchmark
def test_demo_walk_over_dds_recovers_and_walks_on(walk_run):
    _, _, summary = walk_run
    walk = summary['walk']
    assert not walk['fallen'], walk
    assert walk['replans_before_push'] == 0, summary['decisions']
    assert walk['walk_resumed'] and walk['steps_after_recovery'] >= STEPS_AFTER, walk
    assert walk['landing_error_max_m'] <= 0.01, summary['walk_landings']
    assert walk['at_rest_in_box'], walk
    assert summary['recovered'], summary['judge']
