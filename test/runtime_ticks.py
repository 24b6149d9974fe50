# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Helpers of the PlannerRuntime tests: a warmed runtime, reset between tests; pushes."""
import math

from footstep_planner.runtime.planner_runtime import PlannerRuntime
import msg_adapters as ma
from planner_samples import standing_inputs


def warmed_runtime(params=None) -> PlannerRuntime:
    """Return a PlannerRuntime whose hot paths are compiled (one per test module)."""
    rt = PlannerRuntime(params)
    rt.warm_up()
    return rt


def fresh(runtime: PlannerRuntime) -> PlannerRuntime:
    """Return ``runtime`` standing, without inputs, with diagnostics due at the next tick."""
    runtime.reset()
    runtime.inputs.clear()
    runtime._next_diag_s = -math.inf
    return runtime


def diagnostic(result):
    """Return ``(name, level, message, values)`` of the tick's diagnostics message."""
    msgs = [m for t, m in result.outputs if t == '/diagnostics']
    assert msgs, 'expected a diagnostics message this tick'
    return ma.diagnostics_from_msg(msgs[0])[1][0]


def push(runtime, t, com=(0.035, 0.0), vel=(0.5, 0.0)):
    """Give ``runtime`` a pushed state at ``t`` (s; COM m, velocity m/s) and tick."""
    standing_inputs(runtime, t, com, vel)
    return runtime.tick(t)
