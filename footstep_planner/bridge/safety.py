# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The bridge's safety state machine: arming, emergency stop, command watchdog.

States:

- ``disarmed`` at start-up and after ``disarm``: servos off, commands ignored;
- ``armed``: servos on, valid commands followed;
- ``estopped``: entered from any state by ``emergency_stop``; the posture is frozen (servos
  keep whatever power they had: an e-stop never powers a limp robot) and commands are
  ignored. It latches: ``arm`` is refused until ``disarm`` has been called, so a stop is
  never undone by accident.

Watchdog (armed only): if no valid command arrived for longer than ``watchdog_timeout_s``
(counted from the last valid message, or from arming, never from the end of a trajectory),
the bridge must hold its posture. A trip that interrupts a trajectory still in motion is an
ERROR; silence while the robot already holds a finished trajectory is reported as a WARN
(that is the normal state of a standing robot whose planner has nothing to say). A valid
command clears the trip. Times in s.
"""
from __future__ import annotations

import math

DISARMED = 'disarmed'
ARMED = 'armed'
ESTOPPED = 'estopped'


class SafetySupervisor:
    """Arming, e-stop latch and watchdog; pure state, the caller acts on it."""

    def __init__(self, watchdog_timeout_s: float):
        if not (math.isfinite(watchdog_timeout_s) and watchdog_timeout_s > 0.0):
            raise ValueError(f'watchdog_timeout_s must be finite and > 0, got '
                             f'{watchdog_timeout_s!r}')
        self.watchdog_timeout_s = float(watchdog_timeout_s)
        self.state = DISARMED
        self.last_command_s = -math.inf
        self.armed_at_s = -math.inf
        self.tripped = False
        self.trips = 0
        self.estops = 0
        self._servos_on = False

    @property
    def servos_on(self) -> bool:
        return self._servos_on

    @property
    def accepts_commands(self) -> bool:
        return self.state == ARMED

    def arm(self, now_s: float) -> tuple:
        """Arm (disarmed -> armed), refused while an e-stop is latched: ``(ok, message)``."""
        if self.state == ESTOPPED:
            return False, 'emergency stop latched: disarm first, then arm'
        if self.state == ARMED:
            return True, 'already armed'
        self.state = ARMED
        self._servos_on = True
        self.armed_at_s = now_s
        self.tripped = False
        return True, 'armed: servos on, holding the current posture'

    def disarm(self) -> tuple:
        """Disarm from any state (servos off), clearing an e-stop latch: ``(ok, message)``."""
        was = self.state
        self.state = DISARMED
        self._servos_on = False
        self.tripped = False
        if was == ESTOPPED:
            return True, 'disarmed: emergency stop cleared, servos off'
        return True, 'disarmed: servos off'

    def emergency_stop(self) -> tuple:
        """Freeze the posture, latched until disarmed and re-armed: ``(ok, message)``."""
        if self.state != ESTOPPED:
            self.estops += 1
        self.state = ESTOPPED
        return True, 'emergency stop: posture frozen, latched until disarm + arm'

    def command_received(self, now_s: float) -> None:
        """Note that a valid command arrived (call only for accepted trajectories)."""
        self.last_command_s = now_s
        self.tripped = False

    def silence_s(self, now_s: float) -> float:
        """Return the seconds without a valid command, counted from arming at the earliest."""
        return now_s - max(self.last_command_s, self.armed_at_s)

    def check_watchdog(self, now_s: float) -> bool:
        """Return True exactly once when the watchdog trips (the caller then holds the posture)."""
        if self.state != ARMED or self.tripped:
            return False
        if self.silence_s(now_s) > self.watchdog_timeout_s:
            self.tripped = True
            self.trips += 1
            return True
        return False
