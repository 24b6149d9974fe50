# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""SafetySupervisor: arming, e-stop latch and watchdog."""
import math

from footstep_planner.bridge.safety import ARMED, DISARMED, ESTOPPED, SafetySupervisor
import pytest


def test_starts_disarmed_and_arms():
    s = SafetySupervisor(0.5)
    assert s.state == DISARMED and not s.servos_on and not s.accepts_commands
    ok, _ = s.arm(1.0)
    assert ok and s.state == ARMED and s.servos_on and s.accepts_commands


def test_emergency_stop_latches_until_disarmed_and_rearmed():
    s = SafetySupervisor(0.5)
    s.arm(0.0)
    s.emergency_stop()
    assert s.state == ESTOPPED and s.servos_on and not s.accepts_commands
    ok, message = s.arm(1.0)
    assert not ok and 'disarm first' in message and s.state == ESTOPPED
    s.disarm()
    assert s.state == DISARMED and not s.servos_on
    assert s.arm(2.0)[0] and s.state == ARMED
    assert s.estops == 1


def test_emergency_stop_never_powers_a_disarmed_robot():
    s = SafetySupervisor(0.5)
    s.emergency_stop()
    assert s.state == ESTOPPED and not s.servos_on


def test_watchdog_counts_from_the_last_command_or_arming():
    s = SafetySupervisor(0.5)
    assert not s.check_watchdog(10.0)           # disarmed: no watchdog
    s.arm(10.0)
    assert not s.check_watchdog(10.5)
    assert s.check_watchdog(10.51)              # trips once
    assert s.tripped and not s.check_watchdog(11.0)
    s.command_received(11.0)
    assert not s.tripped
    assert not s.check_watchdog(11.4)
    assert s.check_watchdog(11.6)
    assert s.trips == 2
    assert s.silence_s(12.0) == pytest.approx(1.0)


@pytest.mark.parametrize('bad', [0.0, -1.0, math.nan, math.inf])
def test_bad_timeouts_are_refused(bad):
    with pytest.raises(ValueError):
        SafetySupervisor(bad)
