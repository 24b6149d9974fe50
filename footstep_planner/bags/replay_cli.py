# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner replay BAG``: run the planner over a recorded bag, or play it on DDS.

Exit codes: 0 replayed cleanly; 2 the bag cannot be replayed (not a bag, planner inputs
missing, bad parameters or arguments: nothing was run); 3 replayed, but the bag is damaged
or some messages did not decode (what could be read was replayed; the summary says where
the damage starts); 130 interrupted (the output bag is finished all the same).
"""
from __future__ import annotations

import json
import signal
import sys

from footstep_planner.exceptions import BagError, ConfigurationError

EXIT_OK, EXIT_UNUSABLE, EXIT_DAMAGED, EXIT_INTERRUPTED = 0, 2, 3, 130
#: bags longer than this (s) get a progress bar on a terminal
PROGRESS_MIN_DURATION_S = 10.0


def add_arguments(parser) -> None:
    parser.add_argument('bag', help='bag directory (metadata.yaml + .mcap or .db3 files), or '
                                    'one .mcap or .db3 file')
    parser.add_argument('--out', help='output bag directory (default: <bag>_replay beside it)')
    parser.add_argument('--params', metavar='FILE',
                        help='ROS 2 parameter file for the planner (default: the packaged '
                             'config/planner.yaml)')
    parser.add_argument('--remap', action='append', default=[], metavar='FROM:=TO',
                        help='map a recorded topic to a planner input, e.g. '
                             "'/robot/odom:=/com_state' (repeatable)")
    parser.add_argument('--rate', type=float, default=None,
                        help='pace the replay at RATE x real time (default: as fast as '
                             'possible offline; 1.0 with --live)')
    parser.add_argument('--live', action='store_true',
                        help='publish the bag on DDS with /clock (like ros2 bag play --clock) '
                             'for a planner node running elsewhere')
    parser.add_argument('--delay', type=float, default=1.0, metavar='S',
                        help='with --live: wait S seconds for subscribers before playing')
    parser.add_argument('--wait-matching-subscriptions', type=int, default=0, metavar='N',
                        help='with --live: then wait until every topic has N matched '
                             'subscriptions (as ros2 topic pub -w), up to 60 s')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')
    bar = parser.add_mutually_exclusive_group()
    bar.add_argument('--progress', dest='progress', action='store_true', default=None,
                     help='always show the progress bar (stderr)')
    bar.add_argument('--no-progress', dest='progress', action='store_false')


class ProgressBar:
    """A one-line bar on stderr, redrawn only when the shown percentage changes."""

    def __init__(self, stream=None, width: int = 40):
        self.stream = stream if stream is not None else sys.stderr
        self.width, self.shown = width, -1

    def __call__(self, fraction: float) -> None:
        percent = int(max(0.0, min(1.0, fraction)) * 100)
        if percent == self.shown:
            return
        self.shown = percent
        filled = self.width * percent // 100
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {percent:3d}%")
        if percent == 100:
            self.stream.write('\n')
        self.stream.flush()


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt  # SIGTERM ends a replay like Ctrl-C: output bag finished


def run(args) -> int:
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        return _run(args)
    except (BagError, ConfigurationError) as exc:
        print(f'footstep-planner replay: {exc}', file=sys.stderr)
        return EXIT_UNUSABLE
    except KeyboardInterrupt:
        print('interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        signal.signal(signal.SIGTERM, previous)


def _run(args) -> int:
    from footstep_planner.bags.reader import BagReader
    from footstep_planner.bags.replay import parse_remaps, replay_bag
    remap = parse_remaps(args.remap)
    if args.rate is not None and not args.rate > 0:
        raise BagError(f'--rate must be positive, got {args.rate}')
    if args.live:
        from footstep_planner.bags.live_player import play_live
        reader = BagReader(args.bag)
        result = play_live(reader, remap=remap, rate=args.rate or 1.0,
                           start_delay_s=max(args.delay, 0.0),
                           wait_matching_subscriptions=max(
                               args.wait_matching_subscriptions, 0),
                           progress=_progress(args, reader))
        _print_live(result, args.json)
        if result.get('interrupted'):
            return EXIT_INTERRUPTED
        return EXIT_OK if not result['damage'] else EXIT_DAMAGED
    from footstep_planner.config import load_param_file
    params = load_param_file(args.params)
    reader = BagReader(args.bag)
    summary = replay_bag(reader, args.out, params=params, remap=remap, rate=args.rate,
                         progress=_progress(args, reader))
    if args.json:
        print(json.dumps(summary.to_dict(), indent=2))
    else:
        print(format_summary(summary))
    if summary.interrupted:
        return EXIT_INTERRUPTED
    return EXIT_OK if summary.ok else EXIT_DAMAGED


def _progress(args, reader):
    show = args.progress
    if show is None:
        first, last = reader.time_range_ns()
        show = sys.stderr.isatty() and (last - first) * 1e-9 >= PROGRESS_MIN_DURATION_S
    return ProgressBar() if show else None


def format_summary(s) -> str:
    """Return the human-readable summary (times relative to the bag's first message)."""
    t0 = s.start_time_s
    lines = [f'bag: {s.bag}', f'output bag: {s.out}']
    rate = f' ({s.duration_s / s.wall_time_s:.1f}x real time)' if s.wall_time_s > 0 else ''
    lines.append(f'duration: {s.duration_s:.3f} s of recording, replayed in '
                 f'{s.wall_time_s:.2f} s{rate}; {s.ticks} ticks')
    lines.append(f'messages read: {sum(s.messages_read.values())}')
    lines += [f'  {topic}: {n}' for topic, n in sorted(s.messages_read.items())]
    lines.append(f'triggers: {len(s.triggers_s)}'
                 + (' at ' + ', '.join(f'{t - t0:.3f} s' for t in s.triggers_s)
                    if s.triggers_s else ''))
    for plan in s.replans:
        steps = '; '.join(f"{st['side']} ({st['x']:.3f}, {st['y']:.3f}) m at "
                          f"{st['t_land_s'] - t0:.3f} s" for st in plan.get('steps', []))
        cost = f"cost {plan['cost']:.4g}" if 'cost' in plan else 'no plan'
        feasible = '' if plan.get('feasible', True) else f" INFEASIBLE ({plan['reason']})"
        lines.append(f"  replan at {plan['t_s'] - t0:.3f} s: {cost}{feasible}; steps: "
                     f'{steps or "none"}')
    total = sum(s.rejected.values())
    lines.append(f'rejected inputs: {total}' + (' (' + ', '.join(
        f'{r}: {n}' for r, n in sorted(s.rejected.items())) + ')' if total else ''))
    lines += [f'  {reason}' for reason in s.rejection_reasons]
    lines.append('published: ' + (', '.join(f'{t} {n}' for t, n in sorted(s.published.items()))
                                  or 'nothing'))
    lines += [f'  {event}' for event in s.events[:20]]
    if s.damage or s.undecodable:
        lines.append(f'DAMAGED BAG: read {sum(s.messages_read.values())} messages; '
                     f'{s.undecodable} did not decode')
        lines += [f'  damage starts in {d}' for d in s.damage]
    if s.interrupted:
        lines.append('INTERRUPTED: the output bag holds what was replayed so far')
    return '\n'.join(lines)


def _print_live(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
        return
    print(f"played {result['messages']} messages of {result['bag']} in "
          f"{result['wall_time_s']:.2f} s with /clock")
    for topic, n in sorted(result['published'].items()):
        print(f'  {topic}: {n}')
    for topic, why in sorted(result['skipped'].items()):
        print(f'  skipped {topic}: {why}')
    for d in result['damage']:
        print(f'  damage starts in {d}')
    for topic in result.get('unmatched', []):
        print(f'  {topic}: fewer matched subscriptions than asked when playing began')
