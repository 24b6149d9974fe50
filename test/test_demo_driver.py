# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The operator's push delivery, with a fake operator on a fake clock.

The bridge's push duration is set (its parameter service) only for a push whose duration
differs, before that push and never right after the previous one; a refused duration stops
the run.
"""
from types import SimpleNamespace

from footstep_planner.demo import operator_node as demo_driver
from footstep_planner.demo.pushes import Push


class FakeOperator:
    def __init__(self, clock, duration_s=0.1, refuse=False):
        self.clock, self.push_duration_s, self.refuse = clock, duration_s, refuse
        self.log = []

    def spin_for(self, seconds):
        self.clock.t += max(seconds, 0.0)

    def set_push_duration(self, duration_s):
        self.log.append(('set', round(self.clock.t, 6), duration_s))
        if self.refuse:
            return 'refused'
        self.push_duration_s = duration_s
        return None

    def push(self, force_n, direction_deg):
        self.log.append(('push', round(self.clock.t, 6), force_n, direction_deg,
                         self.push_duration_s))
        return self.clock.t


def _setup(monkeypatch, **kw):
    clock = SimpleNamespace(t=100.0)
    monkeypatch.setattr(demo_driver, 'time', SimpleNamespace(time=lambda: clock.t))
    return clock, FakeOperator(clock, **kw)


def test_same_duration_no_parameter_call(monkeypatch):
    clock, op = _setup(monkeypatch)
    sent = demo_driver.deliver(op, Push(597.0, 0.5, 0.0, 0.1), 100.5, 100.0, lambda m: None)
    assert op.log == [('push', 100.5, 597.0, 0.0, 0.1)]
    assert sent == {'force_n': 597.0, 'direction_deg': 0.0, 'duration_s': 0.1, 't_s': 100.5}


def test_a_new_duration_is_set_shortly_before_its_push(monkeypatch):
    clock, op = _setup(monkeypatch)
    demo_driver.deliver(op, Push(400.0, 3.0, 90.0, 0.2), 103.0, 100.5, lambda m: None)
    assert op.log == [('set', round(103.0 - demo_driver.SET_LEAD_S, 6), 0.2),
                      ('push', 103.0, 400.0, 90.0, 0.2)]


def test_never_right_after_the_previous_push(monkeypatch):
    """
    Never set the duration right after the previous push.

    Pushes 0.02 s apart: the previous one must reach the bridge with its own duration first,
    so the set waits SET_AFTER_PUSH_S after it and this push goes out late.
    """
    clock, op = _setup(monkeypatch)
    clock.t = 100.5
    demo_driver.deliver(op, Push(400.0, 0.52, 0.0, 0.3), 100.52, 100.5, lambda m: None)
    t_set = round(100.5 + demo_driver.SET_AFTER_PUSH_S, 6)
    assert op.log == [('set', t_set, 0.3), ('push', t_set, 400.0, 0.0, 0.3)]


def test_a_refused_duration_sends_no_push(monkeypatch):
    clock, op = _setup(monkeypatch, refuse=True)
    said = []
    assert demo_driver.deliver(op, Push(400.0, 3.0, 0.0, 0.2), 103.0, 100.0, said.append) is None
    assert [e[0] for e in op.log] == ['set'] and said == ['refused']
