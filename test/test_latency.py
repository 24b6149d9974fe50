# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""DelayStats and OutputDelay: the output delay from the echoes of probes and trajectories."""
import math

from footstep_planner.timing.latency import DelayStats, OutputDelay
from footstep_planner.types import CommandEcho, ECHO_PROBE, ECHO_TRAJECTORY
import numpy as np
import pytest

T0_S = 1000.0


def probe_round_trip(od, sent_s, delay_s):
    """Return what a probe sent at ``sent_s`` and echoed ``delay_s`` later measures (s)."""
    od.sent(sent_s, sent_s, ECHO_PROBE)
    return od.echoed(CommandEcho(sent_s + delay_s, sent_s, ECHO_PROBE))


def connected(od):
    """``od`` after the bridge has received a first probe (which itself measures nothing)."""
    assert math.isnan(probe_round_trip(od, T0_S - 10.0, 0.3))
    return od


def test_recent_gives_the_newest_first_and_recent_max_nan_before_the_first():
    stats = DelayStats(4)
    assert math.isnan(stats.recent_max(3)) and stats.recent(3).size == 0
    for d in (0.1, 0.2, 0.3, 0.4, 0.5):
        stats.record(d)
    np.testing.assert_allclose(stats.recent(3), [0.5, 0.4, 0.3])
    assert stats.recent(10).size == 4 and stats.recent_max(2) == 0.5


def test_before_any_echo_the_assumed_delay_is_planned_with():
    od = OutputDelay(0.01)
    assert od.estimate_s == 0.01 and od.source == 'assumed'
    assert od.summary_ms()['all']['n'] == 0 and od.refused == 0


def test_probes_sent_before_the_connection_formed_measure_nothing():
    od = OutputDelay(0.01)
    # the first three go out while DDS matches: the bridge gets them at once, late
    for k in range(3):
        od.sent(T0_S + 0.1 * k, T0_S + 0.1 * k, ECHO_PROBE)
    for k in range(3):
        assert math.isnan(od.echoed(CommandEcho(T0_S + 0.45, T0_S + 0.1 * k, ECHO_PROBE)))
    assert od.before_connection == 3 and od.refused == 0 and od.source == 'assumed'
    assert probe_round_trip(od, T0_S + 0.5, 0.004) == pytest.approx(0.004)
    assert od.estimate_s == pytest.approx(0.004)


def test_a_probe_echo_measures_the_delay_before_any_trajectory():
    od = connected(OutputDelay(0.01))
    assert probe_round_trip(od, T0_S, 0.05) == pytest.approx(0.05)
    assert od.estimate_s == pytest.approx(0.05) and od.source == 'probe'
    summary = od.summary_ms()
    assert summary['probe']['p50'] == pytest.approx(50.0)
    assert summary['trajectory']['n'] == 0 and summary['estimate_ms'] == pytest.approx(50.0)


def test_the_estimate_is_a_high_percentile_of_the_window_not_the_last_or_the_max():
    od = connected(OutputDelay(0.01, window=50, percentile=95.0))
    for k in range(49):
        probe_round_trip(od, T0_S + 0.1 * k, 0.020)
    probe_round_trip(od, T0_S + 4.9, 0.400)      # one stalled probe
    assert od.estimate_s == pytest.approx(0.020)
    assert od.summary_ms()['all']['max'] == pytest.approx(400.0)
    probe_round_trip(od, T0_S + 5.0, 0.001)      # nor the last one
    assert od.estimate_s == pytest.approx(0.020)


def test_a_few_start_up_stalls_do_not_date_the_next_plans_by_the_stall():
    """
    Plan with the transport's delay, not with a few stalls among the probes.

    Live, probe echoes at start-up (discovery, the recorder joining) took 100-333 ms a few
    times among 2-5 ms ones; a 95th percentile then planned with 92 ms for 5 s.
    """
    od = connected(OutputDelay(0.01, window=50))          # the default percentile
    for k in range(50):
        stalled = k in (3, 4, 10, 11, 12)                   # 5 of 50: one tenth of the window
        probe_round_trip(od, T0_S + 0.1 * k, 0.300 if stalled else 0.003)
    assert od.estimate_s == pytest.approx(0.003)


def test_the_estimate_follows_a_change_of_the_transport_within_its_window():
    od = connected(OutputDelay(0.01, window=20))
    for k in range(20):
        probe_round_trip(od, T0_S + 0.1 * k, 0.010)
    for k in range(20, 40):
        probe_round_trip(od, T0_S + 0.1 * k, 0.050)
    assert od.estimate_s == pytest.approx(0.050)
    for k in range(40, 60):
        probe_round_trip(od, T0_S + 0.1 * k, 0.005)
    assert od.estimate_s == pytest.approx(0.005)


def test_probe_and_trajectory_echoes_share_the_window_and_never_collide():
    od = connected(OutputDelay(0.01, window=4))
    od.sent(T0_S, T0_S - 0.1, ECHO_TRAJECTORY)   # a plan and a probe with the same stamp
    od.sent(T0_S, T0_S, ECHO_PROBE)
    assert od.echoed(CommandEcho(T0_S + 0.03, T0_S, ECHO_PROBE)) == pytest.approx(0.03)
    assert od.echoed(CommandEcho(T0_S + 0.02, T0_S)) == pytest.approx(0.12)
    assert od.source == 'probe + trajectory echo'
    # a later window of the same plan: no measurement, and no refusal
    assert math.isnan(od.echoed(CommandEcho(T0_S + 0.2, T0_S))) and od.refused == 0
    for k in range(4):
        probe_round_trip(od, T0_S + 1.0 + k, 0.01)
    assert od.source == 'probe'


@pytest.mark.parametrize('echo, words', [
    (CommandEcho(T0_S + 0.05, T0_S + 7.0, ECHO_PROBE), 'unknown output probe'),
    (CommandEcho(math.nan, T0_S, ECHO_PROBE), 'non-finite'),
    (CommandEcho(T0_S, math.inf, ECHO_TRAJECTORY), 'non-finite'),
    (CommandEcho(T0_S - 0.003, T0_S, ECHO_PROBE), 'node.clock_offset_s'),
    (CommandEcho(T0_S + 2.5, T0_S, ECHO_PROBE), 'longer than'),
    (CommandEcho(T0_S + 0.05, T0_S, 'gossip'), "unknown source 'gossip'"),
])
def test_bad_echoes_are_refused_with_a_reason_and_measure_nothing(echo, words):
    od = connected(OutputDelay(0.01))
    od.sent(T0_S, T0_S, ECHO_PROBE)
    od.sent(T0_S, T0_S, ECHO_TRAJECTORY)
    assert math.isnan(od.echoed(echo))
    assert od.refused == 1 and words in od.last_refusal
    assert od.estimate_s == 0.01 and od.source == 'assumed'


def test_a_probe_echoed_twice_is_refused_the_second_time():
    od = connected(OutputDelay(0.01))
    probe_round_trip(od, T0_S, 0.02)
    assert math.isnan(od.echoed(CommandEcho(T0_S + 0.03, T0_S, ECHO_PROBE)))
    assert od.refused == 1 and od.estimate_s == pytest.approx(0.02)


def test_old_unanswered_probes_are_forgotten():
    od = connected(OutputDelay(0.01))
    for k in range(100):
        od.sent(T0_S + k, T0_S + k, ECHO_PROBE)
    assert math.isnan(od.echoed(CommandEcho(T0_S + 0.01, T0_S, ECHO_PROBE)))
    assert od.echoed(CommandEcho(T0_S + 99.01, T0_S + 99, ECHO_PROBE)) == pytest.approx(0.01)


def test_a_replacing_estimator_adopts_the_window_and_the_probes_in_flight():
    old = connected(OutputDelay(0.01, window=10))
    for k in range(15):
        probe_round_trip(old, T0_S + k, 0.03 + 0.001 * k)
    old.sent(T0_S + 20, T0_S + 20, ECHO_PROBE)
    new = OutputDelay(0.01, window=10)
    new.adopt(old)
    assert new.estimate_s == pytest.approx(old.estimate_s) and new.source == 'probe'
    assert new.echoed(CommandEcho(T0_S + 20.04, T0_S + 20, ECHO_PROBE)) == pytest.approx(0.04)
