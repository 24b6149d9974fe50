# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The demo's verdict and figures, computed from its bag (what really went over DDS).

Two judges: on the mock robot (``--driver mock``) the robot's own report (its fall flag,
the estimated COM at rest over the reported soles: ``recovery_report.push_verdicts``); on
the MuJoCo robot the simulator's truth recorded on ``/sim/ground_truth``
(``truth_report.judge_recording``), never the estimate. ``judge`` in the summary says which
and gives its figures.
"""
from __future__ import annotations

import math
from pathlib import Path

from footstep_planner.demo.recovery_report import (final_soles_xy, plot_recovery, push_verdicts,
                                                   read_recording, reports_fallen, support_centre)
import numpy as np


def _num(values: dict, key: str, default=math.nan) -> float:
    try:
        return float(values[key])
    except (KeyError, TypeError, ValueError):
        return default


def _pushes(rec, timing: dict, triggers: list) -> list:
    """
    Return each push of the run with its time, first replan and verdict.

    The pushes are ``timing['pushes']`` (epoch ``t_s``; one push at ``t_push_s`` if the
    timing has no list); each gets its time (s, the recording's), the first replan after it
    and before the next push (s, or None) and its verdict (``push_verdicts``).
    """
    pushes = timing.get('pushes') or [{'t_s': timing['t_push_s']}]
    times = [p['t_s'] - timing['t_zero_s'] for p in pushes]
    ends = times[1:] + [math.inf]
    out = []
    for push, t, end, verdict in zip(pushes, times, ends, push_verdicts(rec, times)):
        after = [x for x in triggers if t <= x < end]
        out.append({**{k: v for k, v in push.items() if k != 't_s'}, 'time_s': t,
                    'trigger_time_s': after[0] if after else None, **verdict})
    return out


def summarize(bag, timing: dict, out_dir, args) -> dict:
    """
    Return the demo's summary dict (its ``--json`` output), writing the PNG plots.

    Recovered means every push was (see ``push_verdicts``: the last one judged at the end)
    on the mock robot; on the MuJoCo robot (``args.driver``) what the truth judge says.
    """
    rec = read_recording(bag, t_zero_s=timing['t_zero_s'])
    driver = getattr(args, 'driver', 'mock')
    steps = list(rec.footsteps)
    initial = rec.initial_soles_xy
    final = final_soles_xy(rec)
    fallen = reports_fallen(rec.driver_diagnostics)
    triggers = sorted({t for t in rec.trajectory_stamps_s if t > -1e3})
    pushes = _pushes(rec, timing, triggers)
    ok = (not fallen) and all(p['recovered'] for p in pushes)  # False if a side is unknown
    centre = support_centre(final)
    final_err = (float(np.linalg.norm(rec.com[-1, :2] - centre))
                 if rec.com_t.size and centre is not None else math.nan)
    truth: dict = {}
    if driver == 'mujoco':
        truth = _truth(rec, [p['time_s'] for p in pushes], out_dir, args)
        ok = truth['judge']['recovered']
    plots = plot_recovery(rec, out_dir, initial, final, truth.get('true_com'))
    plots += truth.get('plots', [])
    diag = rec.planner_diagnostics
    judge = truth.get('judge') or {
        'judge': 'mock_report', 'recovered': ok, 'reasons': [],
        'figures': {'fallen_reported': fallen, 'final_com_error_m': final_err}}
    return {
        'recovered': ok,
        'driver': driver,
        'judge': judge,
        **({'frames': truth['frames']} if 'frames' in truth else {}),
        'fallen': fallen,
        'pushes': pushes,
        'final_soles_xy': [None if xy is None else list(map(float, xy)) for xy in final],
        'push_time_s': timing['t_push_s'] - timing['t_zero_s'],
        'trigger_time_s': triggers[0] if triggers else None,
        'replans': int(_num(diag, 'replans', 0)),
        'replan_latency_us': _num(diag, 'replan_latency_us'),
        'steps': [{'side': s.side, 'x': s.x, 'y': s.y,
                   't_land_s': s.t_land_s - timing['t_zero_s']} for s in steps],
        'tick_us': {'p50': _num(diag, 'tick_p50_us'), 'p99': _num(diag, 'tick_p99_us'),
                    'max': _num(diag, 'tick_max_us')},
        'period_us': {'p50': _num(diag, 'period_p50_us'), 'p99': _num(diag, 'period_p99_us'),
                      'max': _num(diag, 'period_max_us')},
        'overruns': int(_num(diag, 'overruns', 0)),
        'final_com_error_m': final_err,
        'bag': str(bag),
        'plots': plots,
        'decode_errors': rec.decode_errors,
    }


def _truth(rec, push_times_s: list, out_dir, args) -> dict:
    """
    Judge a MuJoCo run from its recorded truth; plot it, and draw the frames if asked.

    Returns:
        ``{'judge', 'true_com' (times s, xyz m), 'plots', 'frames' (with ``--frames``)}``.

    """
    from footstep_planner.demo.truth_report import judge_recording, plot_truth
    last_push_s = push_times_s[-1] if push_times_s else 0.0
    verdict, curves, series = judge_recording(rec, last_push_s)
    out = {'judge': verdict, 'true_com': (curves['t'], curves['com']),
           'plots': [plot_truth(curves, out_dir, push_times_s)]}
    if getattr(args, 'frames', False):
        from footstep_planner.sim.truth_frames import write_strip
        out['frames'] = write_strip(series, Path(out_dir) / 'frames.png', last_push_s)
    return out
