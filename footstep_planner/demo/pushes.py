# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The pushes of one demo run: ``--push FORCE_N@TIME_S[:DIRECTION_DEG[:DURATION_S]]``.

A push is what the bridge takes on ``/external_force`` (geometry_msgs/WrenchStamped: the
peak force of a half-sine, in N, in the world frame) plus its duration, which the message
cannot carry: the bridge reads it from its parameter ``push.duration_s`` when the push
arrives, so the demo sets that parameter (rcl_interfaces/srv/SetParameters) before a push
whose duration differs from the previous one (see ``demo_driver``).
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass, replace
import math

FORMAT = 'FORCE_N@TIME_S[:DIRECTION_DEG[:DURATION_S]]'


@dataclass(frozen=True)
class Push:
    """
    One push: peak force, start time, direction and duration.

    ``force_n`` peak (N), starting ``time_s`` after the recording starts (s), towards
    ``direction_deg`` in the horizontal plane (deg, 0 = forward +x, 90 = left +y), lasting
    ``duration_s`` (s). None for a part the command line left out.
    """

    force_n: float
    time_s: float
    direction_deg: float | None = None
    duration_s: float | None = None

    def describe(self) -> str:
        return (f'{self.force_n:.0f} N peak at {self.time_s:.2f} s, direction '
                f'{self.direction_deg:.0f} deg, half-sine {self.duration_s:g} s')


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{what}: not a number: {text!r}') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{what}: must be finite, got {text!r}')
    return value


def duration_s(text: str) -> float:
    """Argparse type: a push duration (s) inside the bridge's ``push.duration_s`` range."""
    from footstep_planner.bridge.params import BRIDGE_PARAMS
    spec = next(s for s in BRIDGE_PARAMS if s.name == 'push.duration_s')
    value = _number(text, 'push duration')
    assert spec.min is not None and spec.max is not None  # the bridge declares the range
    if not spec.min <= value <= spec.max:
        raise argparse.ArgumentTypeError(f"push duration {value:g} s outside the bridge's "
                                         f'push.duration_s range [{spec.min:g}, {spec.max:g}] s')
    return value


def parse_push(text: str) -> Push:
    """Argparse type of ``--push``: ``597@0.5``, ``400@1.5:90``, ``500@3:45:0.2``."""
    force, at, rest = text.partition('@')
    if not at:
        raise argparse.ArgumentTypeError(f'{text!r}: expected {FORMAT}')
    parts = rest.split(':')
    if len(parts) > 3 or not all(parts):
        raise argparse.ArgumentTypeError(f'{text!r}: expected {FORMAT}')
    force_n = _number(force, 'push force')
    if force_n <= 0.0:
        raise argparse.ArgumentTypeError(f'{text!r}: the force must be > 0 N (turn the '
                                         'direction for the opposite push)')
    time_s = _number(parts[0], 'push time')
    if time_s < 0.0:
        raise argparse.ArgumentTypeError(f'{text!r}: the push time must be >= 0 s')
    direction = _number(parts[1], 'push direction') if len(parts) > 1 else None
    duration = duration_s(parts[2]) if len(parts) > 2 else None
    return Push(force_n, time_s, direction, duration)


def pushes_from_args(args) -> list:
    """
    Return the run's pushes in time order.

    Every ``--push`` (parts left out taken from ``--direction-deg`` and ``--duration-s``),
    or the single push of the old flags.
    """
    given = getattr(args, 'push', None) or [Push(args.force_n, args.push_time_s)]
    full = [replace(p, direction_deg=args.direction_deg if p.direction_deg is None
                    else p.direction_deg,
                    duration_s=args.duration_s if p.duration_s is None else p.duration_s)
            for p in given]
    return sorted(full, key=lambda p: p.time_s)
