# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo --soak-s 600``: one long live run, a push every 10 s.

Pushes (:func:`schedule`): every ``PERIOD_S`` from ``FIRST_PUSH_S`` after the start while at
least ``MIN_RECOVER_S`` remain; the direction turns by 45 deg each push and the peak force
cycles through ``FORCES_N`` (400 ... 597 N in 5 steps; 5 and 8 are coprime, so 40 pushes
give each direction each force once), half-sine 0.1 s. The robot is never reset: each push
is judged (:func:`judge`) just before the next one (the last at the end) from wherever the
previous one left it, with the demo summary's criterion (``recovery_report.recovered``:
COM at rest within 2 cm of the support centre over the last 0.5 s) on the support of the
bridge's last driver report, and not fallen by that report.

Sampled while it runs: VmRSS of both nodes every ``SAMPLE_S`` (``processes.rss_mb``) and
the planner's tick p99 from each of its /diagnostics reports ('footstep_planner: tick',
1 Hz). Recorded: only the low-rate topics ``SOAK_TOPICS``, so that the recorder does not
compete with the nodes for the cores (see the design note doc/design/bags_demo.md).
Writes ``soak.png`` (RSS and tick p99 over time) and ``soak_series.json`` (the samples).
"""
from __future__ import annotations

import json
import math
from pathlib import Path
import time

from footstep_planner.demo.processes import rss_mb
from footstep_planner.demo.pushes import Push
from footstep_planner.demo.recovery_report import (Recording, recovered, reported_soles_xy,
                                                   reports_fallen, support_centre)
import numpy as np

PERIOD_S = 10.0
FIRST_PUSH_S = 1.0
MIN_RECOVER_S = 5.0
TURN_DEG = 45.0
FORCES_N = tuple(np.linspace(400.0, 597.0, 5).round(2))
DURATION_S = 0.1
SAMPLE_S = 1.0
FRESH_COM_S = 0.2    # a COM sample older than this at judgement: the bridge is not talking
SOAK_TOPICS = ('/external_force', '/planned_footsteps', '/diagnostics')


def schedule(soak_s: float) -> list:
    """Return the soak's pushes (times s after the start)."""
    count = max(int(math.floor((soak_s - MIN_RECOVER_S - FIRST_PUSH_S) / PERIOD_S)) + 1, 0)
    return [Push(float(FORCES_N[k % len(FORCES_N)]), FIRST_PUSH_S + k * PERIOD_S,
                 (k * TURN_DEG) % 360.0, DURATION_S) for k in range(count)]


def judge(com_tail, driver_values: dict, now_s: float) -> dict:
    """
    Judge the robot now, as the demo summary judges a push.

    Args:
        com_tail: rows (stamp s, x m, y m, vx m/s, vy m/s) of the last COM samples.
        driver_values: the bridge's last driver report.
        now_s: the time now (s, epoch): a COM older than ``FRESH_COM_S`` is stale.

    Returns:
        Dict of ``recovered``, ``fallen``, ``com_error_m`` (m) and ``com_fresh``.

    """
    rows = np.asarray(list(com_tail), dtype=float).reshape(-1, 5)
    xyz = np.column_stack([rows[:, 1:3], np.zeros(len(rows))])
    vel = np.column_stack([rows[:, 3:5], np.zeros(len(rows))])
    rec = Recording(t_zero_s=0.0, com_t=rows[:, 0], com=xyz, com_vel=vel)
    soles = reported_soles_xy(driver_values)
    centre = support_centre(soles)
    fresh = bool(len(rows)) and now_s - rows[-1, 0] <= FRESH_COM_S
    fallen = reports_fallen(driver_values)
    err = (float(np.linalg.norm(xyz[-1, :2] - centre))
           if len(rows) and centre is not None else math.nan)
    return {'recovered': bool(fresh and not fallen and recovered(rec, soles)),
            'fallen': fallen, 'com_error_m': err, 'com_fresh': bool(fresh)}


def trend(t_s, values, window_s: float = 60.0) -> dict:
    """
    Return the least-squares slope (per minute) of ``values`` over ``t_s`` (s), and two means.

    The means are of the first and the last ``window_s`` (s; at most half the span, so they
    do not overlap).
    """
    t, v = np.asarray(t_s, dtype=float), np.asarray(values, dtype=float)
    ok = np.isfinite(t) & np.isfinite(v)
    t, v = t[ok], v[ok]
    if t.size < 2 or t[-1] <= t[0]:
        return {'slope_per_min': math.nan, 'first_mean': math.nan, 'last_mean': math.nan,
                'window_s': 0.0, 'samples': int(t.size)}
    w = min(window_s, 0.5 * (t[-1] - t[0]))
    return {'slope_per_min': float(np.polyfit(t - t[0], v, 1)[0] * 60.0),
            'first_mean': float(v[t <= t[0] + w].mean()),
            'last_mean': float(v[t >= t[-1] - w].mean()),
            'window_s': float(w), 'samples': int(t.size)}


def rss_report(t_s, rss) -> dict:
    """RSS (MB) first and last sample, growth (last - first), peak, slope per minute."""
    v = np.asarray(rss, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return {'first_mb': math.nan, 'last_mb': math.nan, 'growth_mb': math.nan,
                'peak_mb': math.nan, 'slope_mb_per_min': math.nan}
    return {'first_mb': float(v[0]), 'last_mb': float(v[-1]),
            'growth_mb': float(v[-1] - v[0]), 'peak_mb': float(v.max()),
            'slope_mb_per_min': trend(t_s, rss)['slope_per_min']}


class Series:
    """What the soak samples, times in s since its start."""

    def __init__(self, pids: dict):
        self.pids = pids
        self.t_s: list = []
        self.rss_mb: dict = {name: [] for name in pids}

    def sample(self, t_s: float) -> None:
        self.t_s.append(t_s)
        for name, pid in self.pids.items():
            self.rss_mb[name].append(rss_mb(pid))


def _spin_sampling(op, procs, series, t_zero: float, until_s: float, next_sample: list):
    """
    Spin ``op`` until epoch ``until_s`` (s), sampling RSS every ``SAMPLE_S``.

    Returns:
        The name and code of a node that exited meanwhile (str), or None.

    """
    while time.time() < until_s:
        for name, proc in procs.items():
            if proc.poll() is not None:
                return f'{name} exited early with code {proc.returncode}'
        now = time.time()
        if now >= next_sample[0]:
            series.sample(now - t_zero)
            next_sample[0] += SAMPLE_S
        op.spin_for(max(min(until_s, next_sample[0]) - time.time(), 0.0))
    return None


def _judged(op, entry: dict, progress) -> None:
    entry.update(judge(op.com_tail, op.driver_values, time.time()))
    err = entry['com_error_m']
    progress(f"push at {entry['time_s']:.0f} s: "
             f"{'recovered' if entry['recovered'] else 'NOT recovered'}"
             + ('' if math.isnan(err) else f', COM {err * 100:.1f} cm from the support centre'))


def soak_loop(op, procs, soak_s: float, progress) -> dict:
    """Deliver the schedule, judge each push, sample; the raw soak data (dict)."""
    from footstep_planner.demo.operator_node import deliver
    op.keep_com(2000)  # 2 s at 1 kHz: the verdict looks at the last 0.5 s
    series = Series({name: proc.pid for name, proc in procs.items()})
    t_zero = time.time()
    next_sample, error = [t_zero], None
    entries: list = []
    for push in schedule(soak_s) + [None]:
        until = t_zero + (soak_s if push is None else push.time_s)
        error = _spin_sampling(op, procs, series, t_zero, until, next_sample)
        if entries:
            _judged(op, entries[-1], progress)
        if error is not None or push is None:
            break
        sent = deliver(op, push, until, entries[-1]['t_s'] if entries else t_zero, progress)
        if sent is None:
            error = 'the bridge refused the push duration'
            break
        entries.append(dict(sent, time_s=sent['t_s'] - t_zero))
    ticks = [(t - t_zero, v) for t, v in op.tick_p99_us if t >= t_zero]
    return {'t_zero_s': t_zero, 'pushes': entries, 'error': error, 'sample_t_s': series.t_s,
            'rss_mb': series.rss_mb, 'tick_t_s': [t for t, _ in ticks],
            'tick_p99_us': [v for _, v in ticks]}


def plot(data: dict, out: Path) -> str:
    """
    Write soak.png: each node's RSS (MB) and the planner's tick p99 (us) over time.

    Pushes are marked (green recovered, red not). Returns the PNG's path.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (ax_rss, ax_tick) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for name, values in data['rss_mb'].items():
        ax_rss.plot(data['sample_t_s'], values, label=f'{name} RSS')
    ax_tick.plot(data['tick_t_s'], data['tick_p99_us'], 'k.-', lw=0.8, label='planner tick p99')
    for p in data['pushes']:
        for ax in (ax_rss, ax_tick):
            ax.axvline(p['time_s'], color='g' if p.get('recovered') else 'r', lw=0.6)
    ax_rss.set(ylabel='RSS [MB]', title='Soak: memory and planner tick p99 (pushes marked)')
    ax_tick.set(xlabel='time since the soak started [s]', ylabel='tick p99 [us]')
    for ax in (ax_rss, ax_tick):
        ax.grid(True)
        ax.legend(loc='best', fontsize=8)
    path = out / 'soak.png'
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)


def summarize(data: dict, out: Path, soak_s: float) -> dict:
    """
    Return the soak's summary (``--json`` output) from :func:`soak_loop`'s data.

    Writes the plot and the raw series (``soak_series.json``) into ``out`` too.
    """
    (out / 'soak_series.json').write_text(json.dumps(
        {k: data[k] for k in ('sample_t_s', 'rss_mb', 'tick_t_s', 'tick_p99_us')}))
    pushes = [{k: v for k, v in p.items() if k != 't_s'} for p in data['pushes']]
    return {'soak_s': soak_s, 'period_s': PERIOD_S,
            'recovered': sum(1 for p in pushes if p.get('recovered')), 'of': len(pushes),
            'pushes': pushes, 'error': data['error'],
            'rss_mb': {n: rss_report(data['sample_t_s'], v) for n, v in data['rss_mb'].items()},
            'tick_p99_us': trend(data['tick_t_s'], data['tick_p99_us']),
            'plot': plot(data, out), 'series': str(out / 'soak_series.json')}


def print_summary(s: dict) -> None:
    """Print the soak's summary as text."""
    print(f"soak: {s['soak_s']:.0f} s, a push every {s['period_s']:.0f} s: "
          f"recovered {s['recovered']} of {s['of']}")
    for k, p in enumerate(s['pushes']):
        err = p.get('com_error_m', math.nan)
        print(f"  push {k + 1} at {p['time_s']:.1f} s: {p['force_n']:.0f} N, "
              f"{p['direction_deg']:.0f} deg, {p['duration_s']:g} s: "
              f"{'recovered' if p.get('recovered') else 'NOT recovered'}"
              + (' (fallen)' if p.get('fallen') else '')
              + ('' if math.isnan(err) else f', COM {err * 100:.1f} cm from the support centre'))
    for name, r in s['rss_mb'].items():
        print(f"RSS {name}: {r['growth_mb']:+.1f} MB ({r['first_mb']:.1f} -> {r['last_mb']:.1f}"
              f" MB, peak {r['peak_mb']:.1f} MB, slope {r['slope_mb_per_min']:+.2f} MB/min)")
    t = s['tick_p99_us']
    print(f"planner tick p99: {t['first_mean']:.0f} us over the first {t['window_s']:.0f} s, "
          f"{t['last_mean']:.0f} us over the last {t['window_s']:.0f} s; slope "
          f"{t['slope_per_min']:+.1f} us/min ({t['samples']} reports)")
    if s.get('error'):
        print(f"error: {s['error']}")
    print('node exit codes: ' + ', '.join(f'{n} {c}' for n, c in s['exit_codes'].items()))
    print(f"plot: {s['plot']}")
    print(f"bag: {s['bag']} (only {', '.join(s['recorded_topics'])})")


def run_soak(args) -> int:
    """``--soak-s``: 0 if every push recovered and the soak ran to its end, else 1."""
    from footstep_planner.demo.operator_node import operate
    from footstep_planner.demo.session import (default_domain, keep_previous, progress, ros_env,
                                               with_nodes)
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    bag = out / 'soak'
    keep_previous(bag)
    domain = default_domain()
    env = ros_env(domain)
    data, codes = with_nodes(out, env, DURATION_S, lambda procs: operate(
        env, procs, bag, SOAK_TOPICS, out, progress, DURATION_S,
        lambda op: soak_loop(op, procs, args.soak_s, progress)))
    if data is None:
        print(f'soak did not start; node exit codes {codes}; see the logs in {out}')
        return 1
    summary = dict(summarize(data, out, args.soak_s), exit_codes=codes, ros_domain=domain,
                   bag=str(bag), recorded_topics=list(SOAK_TOPICS))
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print_summary(summary)
    ok = summary['error'] is None and 0 < summary['recovered'] == summary['of']
    return 0 if ok else 1
