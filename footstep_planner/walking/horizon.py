# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Walking with a moving horizon: the pattern regenerated at every landing (issue 11).

``Walker`` holds the command (a velocity command or a goal list of sole poses), the
footsteps, and the current ``WalkingPattern``. ``tick(time_s)`` is what a 1 ms tick does
while walking: sample the pattern, and at each landing regenerate the horizon from the
pattern's own state there (COM, COM velocity, ZMP, soles) with the steps not yet lifted
re-planned from the command, the horizon extended with the command's nominal steps until
it is covered. ``regenerate(state)`` does the same from any state (a measured one, each
tick if wanted). Stop: the next free step closes the feet, the ZMP goes to their centre
and the COM comes to rest over it; the walker stands again ``walking.start_shift_s``
after the closing landing.

Timing: one lift-off every ``walking.step_duration_s``; the swing lasts the step duration
less ``walking.double_support_s``; the first lift-off and the end of the stop are
``walking.start_shift_s`` after the start and the closing landing. Times in s.
"""
from __future__ import annotations

import math
from typing import Sequence

from footstep_planner.exceptions import InputError
from footstep_planner.walking.footsteps import (closing_landing, first_side, goal_poses,
                                                other_side, schedule, SolePose, step_limits,
                                                velocity_poses, VelocityCommand, WalkingStep)
from footstep_planner.walking.pattern import (WalkingPattern, WalkingPatternGenerator,
                                              WalkingSample, WalkingState)

STANDING, WALKING, STOPPING = 'standing', 'walking', 'stopping'


class Walker:
    """
    The walking session: command, footsteps and the moving-horizon pattern.

    Args:
        params: flat ``{dotted name: value}`` (``walking.WALKING_PARAMS``).

    Raises:
        ConfigurationError: a bad parameter, named.

    """

    def __init__(self, params: dict | None = None):
        self.generator = WalkingPatternGenerator(params)
        self.limits = step_limits(self.generator.params)
        self.max_goal_steps = int(self.generator.params['walking.max_goal_steps'])
        self.mode = STANDING
        self.command = VelocityCommand()
        self.goal_steps: list | None = None
        self.steps: tuple = ()
        self.pattern: WalkingPattern | None = None
        self.next_regeneration_s = math.inf
        self.regenerations = 0
        self.stop_time_s = math.inf
        self.last_landed: WalkingStep | None = None

    # ---------------------------------------------------------------- commands
    def start(self, state: WalkingState, command: VelocityCommand | None = None,
              goals: Sequence | None = None) -> WalkingPattern:
        """
        Start walking from standing ``state``: a velocity command, or a goal list.

        Args:
            state: the standing state (s, m, m/s; both soles on the floor).
            command: vx, vy (m/s), yaw rate (rad/s); ignored with ``goals``.
            goals: sole poses ``[(side, SolePose)]`` to walk, then stop.

        Returns:
            The first pattern.

        Raises:
            InputError: already walking, or a bad goal.

        """
        if self.mode != STANDING:
            raise InputError(f'start: the walker is {self.mode}')
        feet = {'left': SolePose(*state.left), 'right': SolePose(*state.right)}
        t_lift = state.time_s + self.generator.shift_s
        if goals is not None:
            poses = goal_poses(feet, goals, self.limits, self.max_goal_steps)
            self.goal_steps = list(schedule(poses, t_lift, self.generator.swing_s,
                                            self.generator.period_s))
            self.mode = STOPPING
        else:
            self.command = VelocityCommand(*command) if command is not None \
                else VelocityCommand()
            self.goal_steps = None
            self.mode = WALKING
        self._first_lift_s = t_lift
        self.stop_time_s = math.inf
        self.last_landed = None
        self._first_side = first_side(self.command)
        self.steps = ()
        return self.regenerate(state)

    def set_command(self, command: VelocityCommand) -> None:
        """Take a new velocity command (m/s, rad/s) for the steps not yet lifted."""
        self.command = VelocityCommand(*command)

    def request_stop(self) -> None:
        """Stop: from the next landing on, the next step closes the feet."""
        if self.mode == WALKING:
            self.mode = STOPPING

    # ------------------------------------------------------------------ tick
    def tick(self, time_s: float) -> WalkingSample:
        """
        Return the pattern at ``time_s`` (s); regenerate it first at a landing.

        Args:
            time_s: the tick's time (s, the clock of the start state), non-decreasing.

        Returns:
            The WalkingSample: ZMP, COM (m), COM velocity (m/s), soles (m, rad), contacts.

        Raises:
            InputError: not started.

        """
        if self.pattern is None:
            raise InputError('tick: the walker has not started')
        if self.mode == STOPPING and time_s >= self.stop_time_s:
            self.mode = STANDING
        if time_s >= self.next_regeneration_s:
            pat = self.pattern
            k = int(round((self.next_regeneration_s - pat.t0_s) / pat.dt_s))
            self.regenerate(pat.state_at(min(k, pat.n_samples - 1)))
        return self.pattern.sample(time_s)

    def regenerate(self, state: WalkingState) -> WalkingPattern:
        """
        Return the pattern from ``state`` with the footsteps re-planned (module docstring).

        Steps in flight at ``state.time_s`` are kept; later ones follow the command (or
        the goal list).

        Args:
            state: the pattern's own state (``WalkingPattern.state_at``) or a measured one
                (s, m, m/s; soles m, rad, a foot in the air at its lift-off pose).

        Returns:
            The new WalkingPattern, also ``self.pattern``.

        Raises:
            InputError: a non-finite state.

        """
        t0 = state.time_s
        landed = [s for s in self._history() if s.t_land_s <= t0 + 1e-9]
        if landed:
            self.last_landed = landed[-1]
        kept = tuple(s for s in self.steps if s.t_lift_s <= t0 < s.t_land_s)
        steps = kept + self._free_steps(state, kept)
        self.steps = steps
        stopping = self.mode == STOPPING
        self.pattern = self.generator.generate(state, steps, stopping)
        landings = [s.t_land_s for s in steps if s.t_land_s > t0 + 1e-9]
        self.next_regeneration_s = landings[0] if landings else math.inf
        if stopping:
            t_last = max([s.t_land_s for s in steps], default=t0)
            self.stop_time_s = t_last + self.generator.shift_s
        self.regenerations += 1
        return self.pattern

    # ------------------------------------------------------------- footsteps
    def _free_steps(self, state: WalkingState, kept: tuple) -> tuple:
        """Return the steps after ``kept``: from the goal list or the command."""
        gen = self.generator
        feet = {'left': SolePose(*state.left), 'right': SolePose(*state.right)}
        for s in kept:
            feet[s.side] = s.pose
        last = kept[-1] if kept else self.last_landed
        if last is None:
            side, t_lift = self._first_side, max(self._first_lift_s, state.time_s)
        else:
            side = other_side(last.side)
            t_lift = max(last.t_land_s + gen.double_support_s, state.time_s)
        if self.goal_steps is not None:
            return tuple(s for s in self.goal_steps if s.t_lift_s > state.time_s)
        if self.mode == STOPPING:
            if last is None:
                return ()
            close = closing_landing(feet[last.side], side, self.limits)
            if math.hypot(close.x - feet[side].x, close.y - feet[side].y) < 1e-6 \
                    and abs(close.yaw - feet[side].yaw) < 1e-6:
                return ()
            return schedule([(side, close)], t_lift, gen.swing_s, gen.period_s)
        count = int(math.ceil((state.time_s + gen.horizon_s - t_lift) / gen.period_s)) + 1
        poses = velocity_poses(feet, side, self.command, max(count, 1), gen.period_s,
                               self.limits)
        return schedule(poses, t_lift, gen.swing_s, gen.period_s)

    def _history(self) -> tuple:
        return self.steps if self.goal_steps is None else tuple(self.goal_steps)
