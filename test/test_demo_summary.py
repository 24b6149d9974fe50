# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The demo's verdict from its recording: recovered or not, and the final COM error.

Also a recording that does not say where one of the soles ended up.
"""
import math
from types import SimpleNamespace

from footstep_planner.demo import summary as demo_summary
from footstep_planner.demo.recovery_report import (push_verdicts, Recording, recovered,
                                                   support_centre)
from footstep_planner.types import Footstep
import numpy as np
import pytest

TIMING = {'t_zero_s': 0.0, 't_push_s': 1.0}


def _recording(initial_soles, footsteps=(), com_xy=(0.0, 0.0)) -> Recording:
    """
    Return a recording of a COM at rest at ``com_xy`` for 2 s.

    No driver diagnostics, so the final soles are the initial ones moved by the last plan's
    steps.
    """
    t = np.linspace(0.0, 2.0, 201)
    com = np.tile([com_xy[0], com_xy[1], 0.8], (t.size, 1))
    return Recording(t_zero_s=0.0, com_t=t, com=com, com_vel=np.zeros_like(com),
                     footsteps=tuple(footsteps), initial_soles_xy=tuple(initial_soles))


def _summarize(rec, tmp_path, monkeypatch):
    monkeypatch.setattr(demo_summary, 'read_recording', lambda bag, t_zero_s: rec)
    return demo_summary.summarize('bag', TIMING, tmp_path / 'plots', SimpleNamespace())


def test_both_soles_known_gives_the_verdict_and_the_final_error(tmp_path, monkeypatch):
    rec = _recording(((0.0, 0.1), (0.0, -0.1)), [Footstep('right', 0.02, -0.1, 1.5)],
                     com_xy=(0.01, 0.0))
    out = _summarize(rec, tmp_path, monkeypatch)
    assert out['final_soles_xy'] == [[0.0, 0.1], [0.02, -0.1]]
    assert out['recovered'] is True
    assert out['final_com_error_m'] == pytest.approx(0.0, abs=1e-12)
    assert len(out['plots']) == 3


def test_an_unknown_sole_is_not_recovered_and_does_not_crash(tmp_path, monkeypatch):
    """
    Judge a recording with an unknown sole as not recovered, without crashing.

    No initial soles (no joint states) and a plan that only moved the right foot: the left
    sole's final place is unknown, so there is no support centre to measure from.
    """
    rec = _recording((), [Footstep('right', 0.3, -0.1, 1.5)])
    out = _summarize(rec, tmp_path, monkeypatch)
    assert out['final_soles_xy'] == [None, [0.3, -0.1]]
    assert out['recovered'] is False and math.isnan(out['final_com_error_m'])
    assert len(out['plots']) == 3


def test_support_centre_and_recovered_need_both_soles():
    assert support_centre(((0.0, 0.1), (0.2, -0.1))) == pytest.approx([0.1, 0.0])
    assert support_centre((None, (0.2, -0.1))) is None
    assert recovered(_recording(()), (None, (0.0, 0.0))) is False


def _report(left, right, fallen=False):
    return {'left_sole_x': str(left[0]), 'left_sole_y': str(left[1]),
            'right_sole_x': str(right[0]), 'right_sole_y': str(right[1]),
            'fallen': 'true' if fallen else 'false'}


def _two_pushes(second_settles: bool, fallen_late=False) -> Recording:
    """
    Return a recording of two pushes.

    Push 1 at 1 s moves the COM from x 0 to rest over the soles at x 0.3 (reported at
    2.5 s); push 2 at 4 s: the COM comes to rest over x 0.6, or is still moving at 6 s.
    """
    t = np.arange(0.0, 6.0, 0.001)
    x = np.where(t < 1.0, 0.0, np.where(t < 2.0, 0.3 * (t - 1.0), 0.3))
    vx = np.where((t >= 1.0) & (t < 2.0), 0.3, 0.0)
    if second_settles:
        x, vx = np.where(t < 4.0, x, np.where(t < 5.0, 0.3 + 0.3 * (t - 4.0), 0.6)), \
            np.where((t >= 4.0) & (t < 5.0), 0.3, vx)
    else:
        x, vx = np.where(t < 4.0, x, 0.3 + 0.3 * (t - 4.0)), np.where(t < 4.0, vx, 0.3)
    com = np.column_stack([x, np.zeros_like(t), np.full_like(t, 0.8)])
    vel = np.column_stack([vx, np.zeros_like(t), np.zeros_like(t)])
    reports = [(0.5, _report((0.0, 0.1), (0.0, -0.1))),
               (2.5, _report((0.3, 0.1), (0.3, -0.1))),
               (5.5, _report((0.6, 0.1), (0.6, -0.1), fallen_late))]
    return Recording(t_zero_s=0.0, com_t=t, com=com, com_vel=vel,
                     driver_diagnostics=reports[-1][1], driver_reports=reports)


def test_each_push_is_judged_where_the_previous_one_left_the_robot():
    out = push_verdicts(_two_pushes(second_settles=True), [1.0, 4.0])
    assert [v['recovered'] for v in out] == [True, True]
    assert out[0]['com_error_m'] == pytest.approx(0.0, abs=1e-9)   # over x 0.3 at 4 s


def test_a_push_the_robot_did_not_settle_from_fails_alone():
    out = push_verdicts(_two_pushes(second_settles=False), [1.0, 4.0])
    assert [v['recovered'] for v in out] == [True, False]
    assert [v['fallen'] for v in out] == [False, False]


def test_a_fall_reported_after_the_next_push_does_not_fail_the_earlier_one():
    out = push_verdicts(_two_pushes(second_settles=True, fallen_late=True), [1.0, 4.0])
    assert [(v['recovered'], v['fallen']) for v in out] == [(True, False), (False, True)]


def test_the_summary_lists_the_pushes_and_recovered_means_all(tmp_path, monkeypatch):
    rec = _two_pushes(second_settles=False)
    monkeypatch.setattr(demo_summary, 'read_recording', lambda bag, t_zero_s: rec)
    timing = {'t_zero_s': 0.0, 't_push_s': 1.0,
              'pushes': [{'force_n': 597.0, 'direction_deg': 0.0, 'duration_s': 0.1, 't_s': 1.0},
                         {'force_n': 400.0, 'direction_deg': 90.0, 'duration_s': 0.2,
                          't_s': 4.0}]}
    out = demo_summary.summarize('bag', timing, tmp_path, SimpleNamespace())
    assert out['recovered'] is False
    assert [(p['time_s'], p['duration_s'], p['recovered']) for p in out['pushes']] == [
        (1.0, 0.1, True), (4.0, 0.2, False)]


def test_the_planner_figures_come_from_its_tick_status_not_its_walking_status():
    from footstep_planner.demo.recovery_report import _add_plan_or_report, Recording
    import msg_adapters as ma
    msg = ma.diagnostics_to_msg(1.0, [
        ('footstep_planner: tick', ma.OK, 'ok', {'replans': '1', 'tick_p99_us': '300.0'}),
        ('footstep_planner: walking', ma.OK, 'standing', {'walking': 'false'})])
    rec = Recording(t_zero_s=0.0)
    _add_plan_or_report(rec, '/diagnostics', msg, 1.0)
    assert rec.planner_diagnostics == {'replans': '1', 'tick_p99_us': '300.0'}
