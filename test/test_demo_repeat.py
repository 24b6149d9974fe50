# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``demo --repeat N``: N runs, each in OUT/run-NN on a ROS domain of its own.

The recovery rate and the exit codes per run, one JSON document; exit code 0 only if all
recovered. ``run_once`` (one whole demo over DDS) is replaced by a stand-in.
"""
import json

from footstep_planner import cli
from footstep_planner.demo import repeat as demo_repeat
from footstep_planner.demo import session as demo
import pytest


def _fake_runs(monkeypatch, verdicts, codes=None):
    calls = []

    def run_once(args, out, pushes, domain):
        k = len(calls)
        calls.append((out, pushes, domain))
        return {'recovered': verdicts[k], 'replans': k + 1, 'fallen': False,
                'exit_codes': (codes or {}).get(k, {'bridge': 0, 'planner': 0}),
                'ros_domain': domain, 'pushes': [], 'bag': str(out / 'push_recovery')}

    monkeypatch.setattr(demo, 'run_once', run_once)
    monkeypatch.setattr(demo, 'print_summary', lambda s: print('summary', s['recovered']))
    return calls


def test_json_document_with_rate_replans_and_exit_codes(monkeypatch, tmp_path, capsys):
    monkeypatch.delenv('ROS_DOMAIN_ID', raising=False)
    calls = _fake_runs(monkeypatch, [True, False, True], {1: {'bridge': 1, 'planner': 0}})
    code = cli.main(['demo', '--repeat', '3', '--json', '--out', str(tmp_path),
                     '--push', '597@0.5', '--push', '400@3:90:0.2'])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1
    assert (doc['recovered'], doc['of']) == (2, 3)
    assert doc['replans'] == [1, 2, 3] and [r['run'] for r in doc['runs']] == [1, 2, 3]
    assert doc['exit_codes'][1] == {'bridge': 1, 'planner': 0}
    assert doc['clean_exits'] == {'bridge': 2, 'planner': 3}
    assert [out.name for out, _, _ in calls] == ['run-01', 'run-02', 'run-03']
    assert all(out.parent == tmp_path for out, _, _ in calls)
    assert len({domain for _, _, domain in calls}) == 3          # a domain each
    assert all(1 <= domain <= 200 for _, _, domain in calls)
    assert [len(p) for _, p, _ in calls] == [2, 2, 2]


def test_with_ros_domain_id_set_every_run_uses_it(monkeypatch, tmp_path, capsys):
    # the user's isolation wins over the random domains (another team's may be 1..200)
    monkeypatch.setenv('ROS_DOMAIN_ID', '57')
    calls = _fake_runs(monkeypatch, [True, True, True])
    assert cli.main(['demo', '--repeat', '3', '--json', '--out', str(tmp_path)]) == 0
    assert [domain for _, _, domain in calls] == [57, 57, 57]
    assert json.loads(capsys.readouterr().out)['of'] == 3


def test_text_report_and_exit_code_0_when_all_recovered(monkeypatch, tmp_path, capsys):
    _fake_runs(monkeypatch, [True, True])
    assert cli.main(['demo', '--repeat', '2', '--out', str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert text.count('summary True') == 2
    assert 'recovered 2 of 2' in text
    assert 'replans per run: 1, 2' in text
    assert 'run-01 bridge 0 planner 0; run-02 bridge 0 planner 0' in text
    assert 'exited 0: bridge 2/2, planner 2/2' in text


def test_aggregate_counts_a_run_that_did_not_finish_as_not_recovered():
    report = demo_repeat.aggregate([{'recovered': False, 'error': 'x', 'exit_codes': {}},
                                    {'recovered': True, 'replans': 1,
                                     'exit_codes': {'bridge': 0, 'planner': -9}}])
    assert (report['recovered'], report['of']) == (1, 2)
    assert report['replans'] == [None, 1]
    assert report['clean_exits'] == {'bridge': 1, 'planner': 0}


@pytest.mark.parametrize('argv', [['--repeat', '0'], ['--repeat', '201'], ['--repeat', 'x'],
                                  ['--soak-s', '0'], ['--soak-s', '-5']])
def test_bad_counts_are_argparse_errors(argv):
    with pytest.raises(SystemExit) as exc:
        cli.main(['demo', *argv])
    assert exc.value.code == 2


@pytest.mark.parametrize('argv', [['--soak-s', '40', '--repeat', '2'],
                                  ['--soak-s', '40', '--push', '597@1']])
def test_a_soak_does_not_combine_with_repeat_or_push(argv, capsys):
    assert cli.main(['demo', *argv]) == 2
    assert '--soak-s has its own pushes' in capsys.readouterr().err
