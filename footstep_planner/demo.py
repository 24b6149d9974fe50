"""``footstep-planner demo``: the paper's push-recovery experiment on the mock robot.

Starts the bridge (mock HRP3L-JSK) and the planner as separate processes on a private ROS
domain, records every topic to a rosbag2 MCAP bag, arms the servos, kicks the robot
(597 N peak half-sine for 0.1 s at 0.803 m, t = 0.5 s, as in paper section V), lets it
recover, stops everything, then plots (Fig. 3 and 4 of the paper, plus a top view) and
prints a summary from the bag. ``ros2 launch footstep_planner footstep_planner.launch.py``
starts the same pair on a full ROS 2 install.
"""
from __future__ import annotations

import json
import math
import os
import random
import signal
import sys
import time
from pathlib import Path

from footstep_planner.processes import start_node, stop
from footstep_planner.resources import share_path

RECORDED_TOPICS = ('/com_state', '/zmp', '/lfsensor', '/rfsensor', '/joint_states', '/imu',
                   '/external_force', '/joint_trajectory', '/planned_com', '/planned_zmp',
                   '/planned_footsteps', '/planned_footstep_markers', '/diagnostics')


def add_arguments(parser) -> None:
    parser.add_argument('--out', default='out/demo', help='directory for the bag and plots')
    parser.add_argument('--force-n', type=float, default=597.0, help='peak push force (N)')
    parser.add_argument('--duration-s', type=float, default=0.1,
                        help='half-sine push duration (s)')
    parser.add_argument('--height-m', type=float, default=0.803,
                        help='height of the push above the floor (m; the mock applies it '
                             'at the COM, as the LIPM cannot take a moment)')
    parser.add_argument('--direction-deg', type=float, default=0.0,
                        help='push direction in the horizontal plane (0 = forward, 90 = left)')
    parser.add_argument('--push-time-s', type=float, default=0.5,
                        help='push start after the recording starts (s)')
    parser.add_argument('--recover-s', type=float, default=4.0,
                        help='how long to record after the push (s)')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')


def _progress(msg: str) -> None:
    print(f'[demo] {msg}', file=sys.stderr, flush=True)


def keep_previous(bag: Path):
    """Rename a recording left at ``bag`` by an earlier run to ``<bag>.<its time>`` (a
    suffix added if that exists too), so a second ``make demo`` records afresh without
    losing the first; returns the new path, or None if there was nothing to keep."""
    if not bag.exists() or (bag.is_dir() and not any(bag.iterdir())):
        return None
    stamp = time.strftime('%Y%m%d-%H%M%S', time.localtime(bag.stat().st_mtime))
    target, n = bag.with_name(f'{bag.name}.{stamp}'), 1
    while target.exists():
        n += 1
        target = bag.with_name(f'{bag.name}.{stamp}-{n}')
    bag.rename(target)
    return target


def run(args) -> int:
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    bag = out / 'push_recovery'
    kept = keep_previous(bag)
    if kept is not None:
        _progress(f'kept the previous recording as {kept}')
    env = dict(os.environ)
    env.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(1, 200)))
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.update({k: env[k] for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')})
    procs = {}
    try:
        _progress(f'starting bridge (mock) and planner on ROS domain {env["ROS_DOMAIN_ID"]}')
        procs['bridge'] = start_node('footstep_planner.nodes.bridge_node',
                                     share_path('config', 'bridge.yaml'), out / 'bridge.log',
                                     env, ('-p', f'push.duration_s:={args.duration_s}'))
        procs['planner'] = start_node('footstep_planner.nodes.planner_node',
                                      share_path('config', 'planner.yaml'),
                                      out / 'planner.log', env)
        from footstep_planner.demo_driver import run_experiment
        result = run_experiment(args, procs, bag, RECORDED_TOPICS, env, _progress, out)
    finally:
        for name, proc in procs.items():
            code, _ = stop(proc)
            if code not in (0, -signal.SIGINT, 130, None):
                _progress(f'{name} exited with {code}; see {out / (name + ".log")}')
    if result is None:
        return 1
    from footstep_planner.demo_summary import summarize
    summary = summarize(bag, result, out, args)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_summary(summary)
    return 0 if summary['recovered'] else 1


def _print_summary(s: dict) -> None:
    print(f"recovered: {s['recovered']}")
    print(f"trigger time: {s['trigger_time_s']:.3f} s (push at {s['push_time_s']:.3f} s)"
          if s['trigger_time_s'] is not None else 'trigger time: no replan')
    print(f"replan latency: {s['replan_latency_us']:.0f} us")
    for k, st in enumerate(s['steps']):
        print(f"  step {k + 1}: {st['side']:5s} x={st['x']:+.3f} m y={st['y']:+.3f} m "
              f"lands at {st['t_land_s']:.3f} s")
    t = s['tick_us']
    print(f"tick: p50 {t['p50']:.0f} us, p99 {t['p99']:.0f} us, max {t['max']:.0f} us; "
          f"overruns {s['overruns']}")
    print(f"bag: {s['bag']}")
    print('plots: ' + ', '.join(s['plots']))
    if not math.isnan(s.get('final_com_error_m', math.nan)):
        print(f"final COM distance from support centre: {s['final_com_error_m'] * 100:.1f} cm")
