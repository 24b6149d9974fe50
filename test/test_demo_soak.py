# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The soak's schedule, its verdict on one push, and the trend figures it reports.

The verdict comes from the live COM tail and driver report; the trends are RSS growth, tick
p99 slope and first/last window.
"""
import json
import math

from footstep_planner.demo import soak as demo_soak
from footstep_planner.demo.pushes import Push
import numpy as np
import pytest

SOLES = {'left_sole_x': '0.0', 'left_sole_y': '0.1', 'right_sole_x': '0.2',
         'right_sole_y': '-0.1', 'fallen': 'false'}


def test_a_push_every_10_s_turning_45_deg_with_the_force_cycling_400_to_597_n():
    pushes = demo_soak.schedule(600.0)
    assert len(pushes) == 60
    assert [p.time_s for p in pushes[:3]] == [1.0, 11.0, 21.0] and pushes[-1].time_s == 591.0
    assert [p.direction_deg for p in pushes[:9]] == [0, 45, 90, 135, 180, 225, 270, 315, 0]
    forces = [p.force_n for p in pushes]
    assert forces[:6] == pytest.approx([400.0, 449.25, 498.5, 547.75, 597.0, 400.0])
    assert {p.duration_s for p in pushes} == {0.1}
    # 5 forces and 8 directions: the first 40 pushes give every pair once
    assert len({(p.force_n, p.direction_deg) for p in pushes[:40]}) == 40


def test_a_short_soak_keeps_5_s_for_its_last_push():
    assert [p.time_s for p in demo_soak.schedule(40.0)] == [1.0, 11.0, 21.0, 31.0]
    assert [p.time_s for p in demo_soak.schedule(36.0)] == [1.0, 11.0, 21.0, 31.0]
    assert [p.time_s for p in demo_soak.schedule(35.9)] == [1.0, 11.0, 21.0]
    assert demo_soak.schedule(3.0) == []


def _tail(now_s, xy=(0.1, 0.0), v=(0.0, 0.0), seconds=1.0):
    t = np.arange(now_s - seconds, now_s, 0.001)
    return [(ti, xy[0], xy[1], v[0], v[1]) for ti in t]


def test_at_rest_over_the_support_centre_is_recovered():
    out = demo_soak.judge(_tail(50.0, xy=(0.105, 0.0)), SOLES, 50.0)
    assert out['recovered'] and not out['fallen'] and out['com_fresh']
    assert out['com_error_m'] == pytest.approx(0.005)


@pytest.mark.parametrize('tail, driver, now', [
    (_tail(50.0, xy=(0.15, 0.0)), SOLES, 50.0),                  # 5 cm off the centre
    (_tail(50.0, v=(0.1, 0.0)), SOLES, 50.0),                    # still moving
    (_tail(50.0), dict(SOLES, fallen='true'), 50.0),             # the driver says fallen
    (_tail(50.0), {'fallen': 'false'}, 50.0),                    # no soles reported
    (_tail(50.0), SOLES, 50.5),                                  # COM stream stopped
    ([], SOLES, 50.0),                                           # no COM at all
])
def test_not_recovered(tail, driver, now):
    assert demo_soak.judge(tail, driver, now)['recovered'] is False


def test_trend_of_a_line_and_its_first_and_last_minute():
    t = np.arange(0.0, 300.0, 1.0)
    out = demo_soak.trend(t, 500.0 + 2.0 * t / 60.0)   # +2 us per minute
    assert out['slope_per_min'] == pytest.approx(2.0)
    assert out['window_s'] == 60.0 and out['samples'] == 300
    assert out['first_mean'] == pytest.approx(500.0 + 1.0, abs=0.02)
    assert out['last_mean'] == pytest.approx(500.0 + 2.0 * 269.5 / 60.0, abs=0.02)


def test_a_short_series_uses_half_its_span_and_skips_nan():
    out = demo_soak.trend([0.0, 10.0, 20.0, 30.0, 40.0], [1.0, math.nan, 3.0, 4.0, 5.0])
    assert out['window_s'] == 20.0 and out['samples'] == 4
    assert out['first_mean'] == pytest.approx(2.0) and out['last_mean'] == pytest.approx(4.0)
    assert math.isnan(demo_soak.trend([0.0], [1.0])['slope_per_min'])


def test_rss_growth():
    r = demo_soak.rss_report([0.0, 60.0, 120.0], [250.0, 251.0, 252.5])
    assert r['growth_mb'] == pytest.approx(2.5) and r['peak_mb'] == 252.5
    assert r['slope_mb_per_min'] == pytest.approx(1.25)
    assert math.isnan(demo_soak.rss_report([], [])['growth_mb'])


def test_summary_counts_pushes_and_writes_the_plot_and_series(tmp_path):
    data = {'pushes': [dict(vars(Push(400.0, 1.0, 0.0, 0.1)), t_s=5.0, recovered=True),
                       dict(vars(Push(449.25, 11.0, 45.0, 0.1)), t_s=15.0, recovered=False)],
            'error': None, 'sample_t_s': [0.0, 1.0, 2.0],
            'rss_mb': {'bridge': [250.0, 250.0, 250.5], 'planner': [260.0, 261.0, 262.0]},
            'tick_t_s': [0.5, 1.5], 'tick_p99_us': [600.0, 700.0]}
    s = demo_soak.summarize(data, tmp_path, 20.0)
    assert (s['recovered'], s['of']) == (1, 2)
    assert s['rss_mb']['planner']['growth_mb'] == pytest.approx(2.0)
    assert 't_s' not in s['pushes'][0]
    assert (tmp_path / 'soak.png').stat().st_size > 0
    assert json.loads((tmp_path / 'soak_series.json').read_text())['tick_p99_us'] == [600, 700]


def test_the_text_summary(tmp_path, capsys):
    data = {'pushes': [dict(vars(Push(400.0, 1.0, 0.0, 0.1)), t_s=5.0, recovered=True,
                            fallen=False, com_error_m=0.004)],
            'error': None, 'sample_t_s': [0.0, 60.0],
            'rss_mb': {'bridge': [250.0, 250.5], 'planner': [260.0, 262.0]},
            'tick_t_s': [0.5, 59.5], 'tick_p99_us': [600.0, 660.0]}
    s = dict(demo_soak.summarize(data, tmp_path, 60.0), exit_codes={'bridge': 0, 'planner': 0},
             bag='b', recorded_topics=list(demo_soak.SOAK_TOPICS))
    demo_soak.print_summary(s)
    text = capsys.readouterr().out
    assert 'recovered 1 of 1' in text
    assert 'push 1 at 1.0 s: 400 N, 0 deg, 0.1 s: recovered, COM 0.4 cm' in text
    assert 'RSS planner: +2.0 MB (260.0 -> 262.0 MB, peak 262.0 MB, slope +2.00 MB/min)' in text
    assert 'slope +61.0 us/min (2 reports)' in text
    assert 'node exit codes: bridge 0, planner 0' in text
