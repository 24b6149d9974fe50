# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""DelayLine: the FIFO that gives the simulated loop its transport latency."""
import math

from footstep_planner.sim.delay_line import DelayLine, DUE_TOLERANCE_S
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

DT_S = 0.001
#: the two clocks the loop is driven with: ``t += DT_S`` from 100 s (the closed-loop tests)
#: and ``T0_NS + k * PERIOD_NS`` in ns (the offline demo), whose float ulp is 0.24 us
CLOCKS = {'accumulated': (100.0, True), 'epoch': (1_765_000_000.0, False)}


def run_ticks(line, puts_per_tick, extra_ticks, clock='accumulated'):
    """
    Poll ``line`` every tick of ``clock``, putting ``puts_per_tick[k]`` items at tick k first.

    Returns ``{item: (put_s, due_s)}`` and ``[(item, delivered_s, tick)]``.
    """
    t0_s, accumulated = CLOCKS[clock]
    sent, got, t, n = {}, [], t0_s, 0
    for k in range(len(puts_per_tick) + extra_ticks):
        if not accumulated:
            t = (int(t0_s * 1e9) + k * 1_000_000) * 1e-9
        for _ in range(puts_per_tick[k] if k < len(puts_per_tick) else 0):
            sent[n] = (t, line.put(n, t))
            n += 1
        for due_s, item in line.pop_due(t):
            assert due_s == sent[item][1]
            got.append((item, t, k))
        t += DT_S
    return sent, got


@settings(max_examples=300, deadline=None)
@given(puts=st.lists(st.integers(0, 3), min_size=1, max_size=120),
       delay_ticks=st.integers(0, 120), jitter_s=st.sampled_from([0.0, 0.0004, 0.003, 0.02]),
       seed=st.integers(0, 2 ** 32 - 1), clock=st.sampled_from(sorted(CLOCKS)))
def test_every_item_comes_out_once_in_order_at_the_first_tick_it_is_due(
        puts, delay_ticks, jitter_s, seed, clock):
    delay_s = delay_ticks * DT_S
    line = DelayLine(delay_s, jitter_s, np.random.default_rng(seed))
    extra = delay_ticks + int(math.ceil(jitter_s / DT_S)) * len(puts) * 3 + 2
    sent, got = run_ticks(line, puts, extra, clock)
    assert [item for item, _, _ in got] == list(range(len(sent)))   # once each, in order
    assert len(line) == 0
    previous_due = -math.inf
    for item, delivered_s, _ in got:
        put_s, due_s = sent[item]
        assert due_s >= put_s + delay_s and due_s >= previous_due
        # later than delay + jitter only when held behind the item ahead of it
        assert due_s <= max(put_s + delay_s + jitter_s, previous_due) + 1e-6
        assert delivered_s >= due_s - DUE_TOLERANCE_S           # never early
        assert delivered_s - DT_S < due_s - DUE_TOLERANCE_S     # not a tick late
        previous_due = due_s
    if jitter_s == 0.0:  # a whole number of ticks: out exactly that many ticks later
        put_tick = [k for k, n in enumerate(puts) for _ in range(n)]
        assert [k - put_tick[item] for item, _, k in got] == [delay_ticks] * len(got)


def test_zero_delay_hands_items_out_in_the_tick_they_went_in():
    line = DelayLine()
    line.put('a', 5.0)
    line.put('b', 5.0)
    assert line.pop_due(5.0) == [(5.0, 'a'), (5.0, 'b')] and len(line) == 0
    assert line.pop_due(5.0) == [] and line.next_due_s == math.inf


def test_jitter_is_reproducible_from_the_seed_and_clear_drops_what_is_in_flight():
    dues = [[DelayLine(0.01, 0.005, np.random.default_rng(7)).put(i, 1.0) for i in range(3)]
            for _ in range(2)]
    assert dues[0] == dues[1]
    line = DelayLine(0.01, 0.005, 3)
    for i in range(4):
        line.put(i, 1.0)
    assert len(line) == 4 and 1.01 <= line.next_due_s <= 1.015
    line.clear()
    assert len(line) == 0 and line.pop_due(2.0) == []
    assert line.put('x', 0.5) >= 0.51   # no memory of the dropped items' due times


@pytest.mark.parametrize('kwargs', [{'delay_s': -0.001}, {'jitter_s': float('nan')},
                                    {'delay_s': float('inf')}])
def test_negative_or_non_finite_delays_are_refused(kwargs):
    with pytest.raises(ValueError, match='finite and >= 0'):
        DelayLine(**kwargs)
