# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo``: the paper's push-recovery experiment on the mock robot.

Starts the bridge (mock HRP3L-JSK) and the planner as separate processes on a private ROS
domain, records every topic to a rosbag2 MCAP bag, arms the servos, kicks the robot
(597 N peak half-sine for 0.1 s at 0.803 m, t = 0.5 s, as in paper section V), lets it
recover, stops everything (SIGINT; each node's exit code is in the summary), then plots
(Fig. 3 and 4 of the paper, plus a top view) and prints a summary from the bag.
``--push`` (repeatable) pushes several times in one run (``demo_pushes``), ``--repeat N``
runs the whole demo N times (``demo_repeat``), ``--soak-s`` runs one long live soak
(``demo_soak``). ``--walk`` walks forward on ``cmd_vel`` instead, is pushed mid-walk,
recovers and walks on (``demo.walk``). ``--driver mujoco`` runs the bridge on the MuJoCo
robot instead of the mock, records the simulator's truth (``/sim/ground_truth``) and
judges the recovery from it (``footstep_planner.sim.truth_judge``); ``--frames`` adds a
strip of key frames rendered offscreen from that truth. ``ros2 launch footstep_planner
footstep_planner.launch.py`` starts the same pair on a full ROS 2 install.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import sys

from footstep_planner.demo.session import default_domain, DRIVERS, print_summary, run_once


def _run_count(text: str) -> int:
    """Argparse type of ``--repeat``: 1..200 runs (each takes one of the ROS domains 1..200)."""
    value = int(text)
    if not 1 <= value <= 200:
        raise argparse.ArgumentTypeError(f'{text}: expected 1..200 (one ROS domain each)')
    return value


def _seconds(text: str) -> float:
    """Argparse type of ``--soak-s``: a finite duration > 0 s."""
    value = float(text)
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f'{text}: expected a duration > 0 s')
    return value


def _speed(text: str) -> float:
    """Argparse type of ``--walk-speed-mps``: a forward speed in (0, 1] m/s."""
    value = float(text)
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f'{text}: expected a forward speed in (0, 1] m/s')
    return value


def _steps(text: str) -> int:
    """Argparse type of ``--walk-steps-after``: 1..20 landings."""
    value = int(text)
    if not 1 <= value <= 20:
        raise argparse.ArgumentTypeError(f'{text}: expected 1..20 steps')
    return value


#: the walking demo's push without ``--push``: mid-swing of the 4th step at 0.25 m/s, forward
WALK_PUSH_TEXT = '250@3.5:0:0.1'


def add_arguments(parser) -> None:
    from footstep_planner.demo.pushes import duration_s, FORMAT, parse_push
    parser.add_argument('--out', default='out/demo', help='directory for the bag and plots')
    parser.add_argument('--force-n', type=float, default=597.0, help='peak push force (N)')
    parser.add_argument('--duration-s', type=duration_s, default=0.1,
                        help='half-sine push duration (s)')
    parser.add_argument('--height-m', type=float, default=0.803,
                        help='height of the push above the floor (m; the mock applies it '
                             'at the COM, as the LIPM cannot take a moment)')
    parser.add_argument('--direction-deg', type=float, default=0.0,
                        help='push direction in the horizontal plane (0 = forward, 90 = left)')
    parser.add_argument('--push-time-s', type=float, default=0.5,
                        help='push start after the recording starts (s)')
    parser.add_argument('--push', action='append', type=parse_push, metavar=FORMAT,
                        help='a push (repeatable; replaces --force-n/--push-time-s): peak '
                             'force (N) at a time after the recording starts (s), direction '
                             '(deg, default --direction-deg), duration (s, default '
                             '--duration-s); e.g. --push 597@0.5 --push 400@3:90:0.2')
    parser.add_argument('--recover-s', type=float, default=None,
                        help='how long to record after the (last) push (s; default 4 s, '
                             '5.5 s with --driver mujoco: its judge wants the COM at rest 5 s '
                             'after the push)')
    parser.add_argument('--driver', choices=DRIVERS, default='mock',
                        help="the bridge's motor driver: 'mock' (the simulated pendulum "
                             "robot, judged from its own report) or 'mujoco' (rigid-body "
                             "simulation, judged from the simulator's truth)")
    parser.add_argument('--frames', action='store_true',
                        help='--driver mujoco: write OUT/frames.png, key frames of the '
                             'recorded truth rendered offscreen (MUJOCO_GL=egl or osmesa)')
    parser.add_argument('--repeat', type=_run_count, default=1, metavar='N',
                        help='run the demo N times (OUT/run-01, ...; a ROS domain each) and '
                             'report the recovery rate')
    parser.add_argument('--soak-s', type=_seconds, default=None, metavar='SECONDS',
                        help='soak test instead: a push every 10 s for this long (see '
                             'demo_soak), memory and tick p99 sampled; a low-rate bag only')
    parser.add_argument('--walk', action='store_true',
                        help='walking demo: walk forward on cmd_vel, get pushed (--push; '
                             f'default {WALK_PUSH_TEXT}), recover, walk on, stop')
    parser.add_argument('--walk-speed-mps', type=_speed, default=0.25, metavar='VX',
                        help='--walk: the forward cmd_vel (m/s)')
    parser.add_argument('--walk-steps-after', type=_steps, default=4, metavar='N',
                        help='--walk: landings after the recovery before the stop; a run '
                             'with fewer did not recover')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')


def usage_conflict(args):
    """Why these options cannot go together, or None."""
    if getattr(args, 'walk', False) and (args.soak_s is not None or args.repeat > 1
                                         or args.driver != 'mock' or args.frames):
        return ('--walk runs once on the mock robot: no --soak-s, --repeat, --driver mujoco '
                'or --frames')
    if args.soak_s is not None and (args.repeat > 1 or args.push):
        return '--soak-s has its own pushes and runs once: no --repeat or --push with it'
    if args.soak_s is not None and args.driver != 'mock':
        return '--soak-s runs on the mock robot only'
    if args.frames and args.driver != 'mujoco':
        return "--frames draws the simulator's truth: it needs --driver mujoco"
    if args.recover_s is not None and not (math.isfinite(args.recover_s)
                                           and args.recover_s > 0.0):
        return f'--recover-s must be a duration > 0 s, got {args.recover_s}'
    return None


def run(args) -> int:
    conflict = usage_conflict(args)
    if conflict is not None:
        print(f'footstep-planner demo: error: {conflict}', file=sys.stderr)
        return 2
    if args.recover_s is None:
        args.recover_s = 5.5 if args.driver == 'mujoco' else 4.0
    if args.frames:
        from footstep_planner.sim.truth_frames import prefer_offscreen
        prefer_offscreen()  # before anything in this process imports mujoco
    if getattr(args, 'walk', False):
        return _run_walk(args)
    if args.soak_s is not None:
        from footstep_planner.demo.soak import run_soak
        return run_soak(args)
    if args.repeat > 1:
        from footstep_planner.demo.repeat import run_repeat
        return run_repeat(args)
    from footstep_planner.demo.pushes import pushes_from_args
    summary = run_once(args, Path(args.out).resolve(), pushes_from_args(args),
                       default_domain())
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print_summary(summary)
    return 0 if summary['recovered'] else 1


def _run_walk(args) -> int:
    """Run ``demo --walk`` once; print its summary; 0 if the walk recovered."""
    from footstep_planner.demo.pushes import parse_push, pushes_from_args
    from footstep_planner.demo.walk import print_walk_summary, run_walk_once
    if not args.push:
        args.push = [parse_push(WALK_PUSH_TEXT)]
    summary = run_walk_once(args, Path(args.out).resolve(), pushes_from_args(args),
                            default_domain())
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print_walk_summary(summary)
    return 0 if summary['recovered'] else 1
