# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
An off-plan deviation replans only once it has lasted ``OFF_PLAN_CONFIRM_S``.

The live failures of the design note node_exits.md ("Live failures hunted"): a deviation
just over ``trigger.plan_tolerance_m`` for one or two samples (a landing, a command switch)
was replanned at once, the plan adopted mid-step, and the robot fell.
"""
from footstep_planner.runtime.input_judging import OFF_PLAN_CONFIRM_S
from pipeline_ticks import push_pipeline
from planner_samples import standing_inputs
import pytest

T0_S = 10.0
DT_S = 0.001


def _stand(runtime) -> float:
    """Feed 3 ms of standing (the trigger's origin); return the time (s) of the last sample."""
    for k in range(3):
        standing_inputs(runtime, T0_S + k * DT_S)
        assert not runtime.tick(T0_S + k * DT_S).replanned
    return T0_S + 2 * DT_S


def _following(runtime) -> float:
    """Push ``runtime``, let the plan act; return the time (s) of the last sample fed."""
    res = push_pipeline(runtime, _stand(runtime) + DT_S)   # decided, then sent a tick later
    assert res.replanned and res.plan is runtime.plan
    t = res.times[-1]
    for _ in range(100):   # 0.1 s on the command: nothing to replan
        t += DT_S
        assert not _on_command(runtime, t).replanned
    assert runtime.planner.trigger.following
    return t


def _on_command(runtime, t: float, offset_m: float = 0.0):
    """Feed the robot at ``t`` (s) on the followed command, ``offset_m`` (m) ahead in x; tick."""
    com, vel = runtime.planner.trigger.reference_state(t)
    standing_inputs(runtime, t, (float(com[0]) + offset_m, float(com[1])),
                    (float(vel[0]), float(vel[1])))
    return runtime.tick(t)


def _run(runtime, t: float, seconds: float, offset_m: float) -> tuple:
    """Feed ``seconds`` (s) of samples ``offset_m`` (m) off; return (last t, t of a replan)."""
    for _ in range(int(round(seconds / DT_S))):
        t += DT_S
        if _on_command(runtime, t, offset_m).replanned:
            return t, t
    return t, None


def test_a_deviation_shorter_than_the_confirmation_does_not_replan(runtime):
    """10 ms 4 cm off (over the 3 cm tolerance), then back on the command: no replan."""
    t = _following(runtime)
    replans = runtime.replans
    t, fired = _run(runtime, t, OFF_PLAN_CONFIRM_S - 0.005, 0.04)
    assert fired is None, 'replanned on a transient deviation'
    t, fired = _run(runtime, t, 0.05, 0.0)
    assert fired is None and runtime.replans == replans
    assert runtime.off_plan_unconfirmed == 1


def test_a_lasting_deviation_replans_once_confirmed(runtime):
    """4 cm off from some instant on: the replan comes OFF_PLAN_CONFIRM_S later, not sooner."""
    t = _following(runtime)
    start = t + DT_S
    t, fired = _run(runtime, t, 0.05, 0.04)
    assert fired is not None, 'a lasting deviation never replanned'
    assert fired - start == pytest.approx(OFF_PLAN_CONFIRM_S, abs=1.5 * DT_S)
    assert runtime.planner.trigger.last_reason == 'off plan'


def test_a_body_shift_replans_at_once(runtime):
    """The first trigger (paper V, standing) is not delayed: the push's own sample plans."""
    t = _stand(runtime) + DT_S
    res = push_pipeline(runtime, t)
    assert res.replanned and res.times[0] == t   # the push's own sample
    assert runtime.planner.trigger.last_reason == 'body shift'
