# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
One demo run: both nodes up, the operator's experiment, the summary from the bag.

The bridge (the mock HRP3L-JSK, or with ``--driver mujoco`` the MuJoCo one, which also
publishes the simulator's truth on ``/sim/ground_truth``) and the planner run as separate
processes on a private ROS domain; the operator (``operator``) records every topic, arms,
pushes and waits; each node's exit code on SIGINT goes into the summary (``summary``).
``repeat`` and ``soak`` build on these pieces; ``main`` is the command line.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
import random
import sys
import time

from footstep_planner.demo.processes import start_node, stop
from footstep_planner.resources import share_path

RECORDED_TOPICS = ('/com_state', '/zmp', '/lfsensor', '/rfsensor', '/joint_states', '/imu',
                   '/external_force', '/joint_trajectory', '/planned_com', '/planned_zmp',
                   '/planned_footsteps', '/planned_footstep_markers', '/diagnostics',
                   '/command_echo', '/planner_decision', '/output_probe')
#: recorded too when the bridge's driver is a simulation with a truth (for the judge only)
GROUND_TRUTH_TOPIC = '/sim/ground_truth'
DRIVERS = ('mock', 'mujoco')


def recorded_topics(driver: str) -> tuple:
    """Return the topics a run with the bridge's ``driver`` records (the truth for MuJoCo)."""
    return RECORDED_TOPICS + ((GROUND_TRUTH_TOPIC,) if driver == 'mujoco' else ())


def progress(msg: str) -> None:
    """Print a progress line on stderr (stdout carries only the summary, e.g. the JSON)."""
    print(f'[demo] {msg}', file=sys.stderr, flush=True)


def keep_previous(bag: Path):
    """
    Rename a recording left at ``bag`` by an earlier run to ``<bag>.<its time>``.

    A suffix is added if that exists too, so a second ``make demo`` records afresh without
    losing the first.

    Returns:
        The new path, or None if there was nothing to keep.

    """
    if not bag.exists() or (bag.is_dir() and not any(bag.iterdir())):
        return None
    stamp = time.strftime('%Y%m%d-%H%M%S', time.localtime(bag.stat().st_mtime))
    target, n = bag.with_name(f'{bag.name}.{stamp}'), 1
    while target.exists():
        n += 1
        target = bag.with_name(f'{bag.name}.{stamp}-{n}')
    bag.rename(target)
    return target


def ros_env(domain: int) -> dict:
    """Return the environment of the run's processes: ROS domain ``domain``, localhost only."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'  # our own rclpy context too
    return dict(os.environ, ROS_DOMAIN_ID=str(domain))


def default_domain() -> int:
    """``ROS_DOMAIN_ID`` if set, else a random domain in 1..200 (away from other runs)."""
    return int(os.environ.get('ROS_DOMAIN_ID') or random.SystemRandom().randint(1, 200))


def _stop_nodes(procs: dict, out: Path) -> dict:
    """SIGINT to each node (``processes.stop``); ``{name: exit code}`` (0 = clean)."""
    codes = {}
    for name, proc in procs.items():
        codes[name], _ = stop(proc)
        if codes[name] != 0:
            progress(f'{name} exited with {codes[name]}; see {out / (name + ".log")}')
    return codes


def with_nodes(out: Path, env: dict, duration_s: float, body, driver: str = 'mock',
               bridge_args: tuple = ()) -> tuple:
    """
    Start the bridge and the planner, call ``body(procs)``, stop both.

    Args:
        duration_s: the bridge's ``push.duration_s`` (s).
        driver: the bridge's ``driver`` parameter (``DRIVERS``), given on its command line.
        bridge_args: more of the bridge's command line (``-p name:=value`` pairs).

    Returns:
        (what ``body`` returned, or None if it raised RuntimeError such as a node exiting
        early; {node: exit code}).

    """
    procs, result = {}, None
    try:
        progress(f'starting bridge ({driver}) and planner on ROS domain '
                 f'{env["ROS_DOMAIN_ID"]}')
        procs['bridge'] = start_node('footstep_planner.nodes.bridge_node',
                                     share_path('config', 'bridge.yaml'), out / 'bridge.log',
                                     env, ('-p', f'push.duration_s:={duration_s}',
                                           '-p', f'driver:={driver}', *bridge_args))
        procs['planner'] = start_node('footstep_planner.nodes.planner_node',
                                      share_path('config', 'planner.yaml'),
                                      out / 'planner.log', env)
        result = body(procs)
    except RuntimeError as exc:
        progress(f'run failed: {exc}')
    finally:
        codes = _stop_nodes(procs, out)
    return result, codes


def run_once(args, out: Path, pushes: list, domain: int) -> dict:
    """
    Run the demo once into ``out``.

    Returns:
        The summary (``demo_summary``) plus ``exit_codes`` of both nodes and the
        ``ros_domain``; ``{'recovered': False, 'error': ...}`` plus those if the run did
        not get to the end.

    """
    from footstep_planner.demo.operator_node import run_experiment
    out.mkdir(parents=True, exist_ok=True)
    bag = out / 'push_recovery'
    kept = keep_previous(bag)
    if kept is not None:
        progress(f'kept the previous recording as {kept}')
    env = ros_env(domain)
    driver = getattr(args, 'driver', 'mock')
    timing, codes = with_nodes(out, env, pushes[0].duration_s, lambda procs: run_experiment(
        args, procs, bag, recorded_topics(driver), env, progress, out, pushes,
        pushes[0].duration_s), driver)
    if timing is None:
        return {'recovered': False, 'error': f'the run did not finish; see the logs in {out}',
                'exit_codes': codes, 'ros_domain': domain}
    from footstep_planner.demo.summary import summarize
    summary = summarize(bag, timing, out, args)
    return dict(summary, exit_codes=codes, ros_domain=domain)


def print_summary(s: dict) -> None:
    """Print the summary of one run (``run_once``) as text."""
    print(f"recovered: {s['recovered']}")
    codes = s.get('exit_codes', {})
    if 'error' in s:
        print(f"error: {s['error']}")
    else:
        _print_result(s)
    print('node exit codes: ' + ', '.join(f'{n} {c}' for n, c in codes.items()))


def _print_result(s: dict) -> None:
    print(f"trigger time: {s['trigger_time_s']:.3f} s (push at {s['push_time_s']:.3f} s)"
          if s['trigger_time_s'] is not None else 'trigger time: no replan')
    if len(s['pushes']) > 1:
        _print_pushes(s['pushes'])
    print(f"replans: {s['replans']}; replan latency: {s['replan_latency_us']:.0f} us")
    for k, st in enumerate(s['steps']):
        print(f"  step {k + 1}: {st['side']:5s} x={st['x']:+.3f} m y={st['y']:+.3f} m "
              f"lands at {st['t_land_s']:.3f} s")
    t = s['tick_us']
    print(f"tick: p50 {t['p50']:.0f} us, p99 {t['p99']:.0f} us, max {t['max']:.0f} us; "
          f"overruns {s['overruns']}")
    print(f"bag: {s['bag']}")
    print('plots: ' + ', '.join(s['plots']))
    judge = s.get('judge', {})
    print(f"judge: {judge.get('judge', '?')}")
    for reason in judge.get('reasons', []):
        print(f'  {reason}')
    if 'frames' in s:
        print(f"frames: {s['frames'].get('path') or s['frames'].get('message')}")
    if not math.isnan(s.get('final_com_error_m', math.nan)):
        print(f"final COM distance from support centre: {s['final_com_error_m'] * 100:.1f} cm")


def _print_pushes(pushes: list) -> None:
    for k, p in enumerate(pushes):
        verdict = 'recovered' if p['recovered'] else ('fallen' if p['fallen'] else 'NOT recovered')
        trigger = (f"replan at {p['trigger_time_s']:.3f} s" if p['trigger_time_s'] is not None
                   else 'no replan')
        err = ('' if math.isnan(p['com_error_m'])
               else f", COM {p['com_error_m'] * 100:.1f} cm from the support centre")
        print(f"  push {k + 1}: {p.get('force_n', math.nan):.0f} N at {p['time_s']:.3f} s, "
              f"{p.get('direction_deg', math.nan):.0f} deg, {p.get('duration_s', math.nan):g} s:"
              f' {verdict}; {trigger}{err}')
