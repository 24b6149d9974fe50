# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A smooth entry into a new joint trajectory: blend out the jump instead of switching.

A trajectory's points move the joints smoothly, so one command is close to the straight
extrapolation of the two before it; a new trajectory whose first point differs from what
is being applied breaks that. At such a jump the blend keeps the applied command where it
was and lets the offset ``d0 = applied - new`` fade with a half cosine over ``duration_s``:
``out(t) = target(t) + d0 (1 + cos(pi s)) / 2``, ``s = (t - t_jump) / duration_s``. The
output is continuous, the new trajectory's own motion passes through from the first
sample, and the offset's rate is zero at both ends. A jump during a blend starts a new
blend from the output, so blends chain without a step.
"""
from __future__ import annotations

import math

import numpy as np


class EntryBlend:
    """
    Joint targets in, blended joint targets out (rad, s).

    Args:
        duration_s: how long a jump takes to fade out (s); 0 switches at once.
        jump_rad: a joint this far (rad) from the extrapolation of its last two targets
            marks a new trajectory.

    Raises:
        ValueError: a negative duration or a jump threshold that is not > 0.

    """

    def __init__(self, duration_s: float = 0.05, jump_rad: float = 0.005):
        if not (math.isfinite(duration_s) and duration_s >= 0.0):
            raise ValueError(f'duration_s must be finite and >= 0, got {duration_s!r}')
        if not (math.isfinite(jump_rad) and jump_rad > 0.0):
            raise ValueError(f'jump_rad must be finite and > 0, got {jump_rad!r}')
        self.duration_s = float(duration_s)
        self.jump_rad = float(jump_rad)
        self.blends = 0          # jumps blended since the last reset
        self._last = np.zeros(0)     # the last two targets (rad); empty before any
        self._prev = np.zeros(0)
        self._offset = np.zeros(0)   # the last jump's offset (rad)
        self._t_jump_s = -math.inf

    def reset(self, positions_rad) -> None:
        """Start from ``positions_rad`` (the posture held when the servos come on)."""
        q = np.array(positions_rad, dtype=np.float64)
        self._last, self._prev = q.copy(), q.copy()
        self._offset = np.zeros_like(q)
        self._t_jump_s = -math.inf

    def write(self, target_rad, now_s: float) -> None:
        """
        Take a new joint target at ``now_s`` (s); a jump starts a blend from the output.

        Args:
            target_rad: joint targets (rad), the order of :meth:`reset`'s.
            now_s: the driver's clock (s).

        """
        q = np.asarray(target_rad, dtype=np.float64)
        if self._last.shape != q.shape:
            self.reset(q)
        predicted = 2.0 * self._last - self._prev
        if self.duration_s > 0.0 and np.max(np.abs(q - predicted)) > self.jump_rad:
            self._offset = self.output(now_s) - q
            self._t_jump_s = now_s
            self.blends += 1
            self._last = q.copy()  # the new trajectory's rate is not known yet: none
        self._prev, self._last = self._last, q.copy()

    def weight(self, now_s: float) -> float:
        """Return the share (1 at the jump, 0 once faded) of the offset left at ``now_s``."""
        if self.duration_s <= 0.0:
            return 0.0
        s = (now_s - self._t_jump_s) / self.duration_s
        if s >= 1.0:
            return 0.0
        return 0.5 * (1.0 + math.cos(math.pi * max(0.0, s)))

    def output(self, now_s: float) -> np.ndarray:
        """
        Return the blended target at ``now_s`` (s).

        Returns:
            joint targets (rad): the last target plus the offset left of the last jump.

        """
        w = self.weight(now_s)
        if w == 0.0:
            return self._last.copy()
        return self._last + w * self._offset

    def blending(self, now_s: float) -> bool:
        """Return whether a jump's offset is still fading at ``now_s`` (s)."""
        return self.weight(now_s) > 0.0
