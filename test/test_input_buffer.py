# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""InputBuffer: freshness on receive time, pairing on the samples' own stamps."""
from footstep_planner.runtime.input_buffer import INPUT_ROLES, InputBuffer
from footstep_planner.types import ComState, JointStateSample, WrenchSample, ZmpSample
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

JOINTS = ('a', 'b')


def _fill(buf, t, stamp=None):
    stamp = t if stamp is None else stamp
    buf.store('com_state', ComState(stamp, np.zeros(3), np.zeros(3)), t)
    buf.store('zmp', ZmpSample(stamp, np.zeros(3)), t)
    for role in ('lfsensor', 'rfsensor'):
        buf.store(role, WrenchSample(stamp, role, np.array([0, 0, 200.0]), np.zeros(3)), t)
    buf.store('joint_states', JointStateSample(stamp, JOINTS, np.zeros(2), np.zeros(2)), t)


def test_problem_names_the_missing_then_the_stale_input():
    buf = InputBuffer(JOINTS, timeout_s=0.05)
    assert buf.problem(0.0) == 'no com_state received yet'
    _fill(buf, 1.0)
    assert buf.problem(1.01) == ''
    buf.store('zmp', ZmpSample(1.5, np.zeros(3)), 1.5)
    assert buf.problem(1.52).startswith('com_state is stale')


def test_joint_states_without_our_joints_are_rejected_and_counted():
    buf = InputBuffer(JOINTS, timeout_s=0.05)
    ok = buf.store('joint_states', JointStateSample(0.0, ('a',), np.zeros(1), np.zeros(1)), 0.0)
    assert ok is False and buf.rejected['joint_states'] == 1
    assert "lacks joints ['b']" in buf.last_rejection and buf.latest['joint_states'] is None


def test_unknown_role_raises():
    with pytest.raises(KeyError, match='unknown input role'):
        InputBuffer(JOINTS, 0.05).store('lidar', None, 0.0)


@settings(max_examples=50, deadline=None)
@given(stamps=st.lists(st.integers(0, 1000), min_size=1, max_size=8, unique=True),
       query=st.integers(0, 1000))
def test_pairing_takes_the_newest_sample_not_after_the_stamp(stamps, query):
    buf = InputBuffer(JOINTS, timeout_s=10.0)
    for s in sorted(stamps):
        buf.store('zmp', ZmpSample(s * 1e-3, np.array([s, 0.0, 0.0])), s * 1e-3)
        for role in ('lfsensor', 'rfsensor'):
            buf.store(role, WrenchSample(s * 1e-3, role, np.zeros(3), np.zeros(3)), s * 1e-3)
    paired = buf.paired(query * 1e-3, wait=False)
    not_after = [s for s in stamps if s <= query]
    expected = max(not_after) if not_after else min(stamps)
    assert paired['zmp'].position[0] == expected


def test_pairing_waits_for_a_zmp_of_the_com_instant():
    buf = InputBuffer(JOINTS, timeout_s=10.0)
    _fill(buf, 1.000)
    assert buf.paired(1.001, wait=True) is None     # the 1.001 ZMP has not arrived yet
    assert buf.paired(1.001, wait=False) is not None
    buf.store('zmp', ZmpSample(1.001, np.zeros(3)), 1.001)
    for role in ('lfsensor', 'rfsensor'):
        buf.store(role, WrenchSample(1.001, role, np.zeros(3), np.zeros(3)), 1.001)
    assert buf.paired(1.001, wait=True)['zmp'].stamp_s == 1.001


@settings(max_examples=50, deadline=None)
@given(zmp_delay_ms=st.integers(0, 12), wait_ms=st.integers(0, 10))
def test_a_com_sample_waits_for_its_zmp_as_long_as_pair_wait_s_and_no_longer(
        zmp_delay_ms, wait_ms):
    """
    The COM of 1.001 s arrives on time; its ZMP and forces ``zmp_delay_ms`` later.

    Polled every 1 ms tick, the COM is paired with its own ZMP if that arrives within the wait,
    else judged with the 1.000 s ZMP once the wait is over -- never earlier, never later.
    """
    buf = InputBuffer(JOINTS, timeout_s=10.0)
    _fill(buf, 1.000)
    assert buf.next_com(1.000, wait_ms * 1e-3)[0].stamp_s == 1.000
    buf.store('com_state', ComState(1.001, np.zeros(3), np.zeros(3)), 1.001)
    judged, tick_ms = None, 1
    while judged is None:
        now_s = 1.001 + (tick_ms - 1) * 1e-3 + 1e-6
        if tick_ms - 1 == zmp_delay_ms:
            buf.store('zmp', ZmpSample(1.001, np.ones(3)), now_s)
            for role in ('lfsensor', 'rfsensor'):
                buf.store(role, WrenchSample(1.001, role, np.zeros(3), np.zeros(3)), now_s)
        judged = buf.next_com(now_s, wait_ms * 1e-3)
        tick_ms += 1
    com, paired = judged
    waited_ms = tick_ms - 2
    assert com.stamp_s == 1.001 and not buf.com_backlog
    if zmp_delay_ms <= wait_ms:
        assert paired['zmp'].stamp_s == 1.001 and waited_ms == zmp_delay_ms
    else:
        assert paired['zmp'].stamp_s == 1.000 and waited_ms == wait_ms
    assert buf.next_com(now_s, wait_ms * 1e-3) is None


def test_every_com_sample_waits_in_the_backlog_until_judged_and_clear_forgets():
    buf = InputBuffer(JOINTS, timeout_s=0.05)
    for k in range(3):
        _fill(buf, 1.0 + k * 1e-3)
    assert [c.stamp_s for c, _ in buf.com_backlog] == [1.0, 1.001, 1.002]
    buf.clear()
    assert not buf.com_backlog and all(buf.latest[r] is None for r in INPUT_ROLES)


def test_adopt_takes_samples_and_counters():
    old, new = InputBuffer(JOINTS, 0.05), InputBuffer(JOINTS, 0.05)
    _fill(old, 2.0)
    old.reject('zmp', 'NaN')
    new.adopt(old)
    assert new.latest['com_state'] is old.latest['com_state'] and new.rejected['zmp'] == 1
