# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Helpers of the PlannerRuntime tests: a warmed runtime, reset between tests; pushes."""
import math

from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.timing.latency import OutputDelay
from footstep_planner.types import CommandEcho, ECHO_PROBE
import msg_adapters as ma
from planner_samples import standing_inputs


def warmed_runtime(params=None) -> PlannerRuntime:
    """Return a PlannerRuntime whose hot paths are compiled (one per test module)."""
    rt = PlannerRuntime(params)
    rt.warm_up()
    return rt


def fresh(runtime: PlannerRuntime) -> PlannerRuntime:
    """Return ``runtime`` standing, without inputs, with diagnostics and a probe due now."""
    runtime.reset()
    runtime.inputs.clear()
    runtime._next_diag_s = -math.inf
    runtime._next_probe_s, runtime.probes_sent = -math.inf, 0
    runtime.output_delay = OutputDelay(runtime.params['node.output_delay_s'])
    runtime._refused_reported = 0
    return runtime


def probes(result) -> list:
    """Return the OutputProbes among the tick's outputs."""
    return [ma.time_reference_to_probe(m) for t, m in result.outputs if t == 'output_probe']


def echo_probes(runtime, result, delay_s: float) -> None:
    """Let the bridge take this tick's probes ``delay_s`` (s) after they were sent."""
    for probe in probes(result):
        runtime.on_input('command_echo', CommandEcho(probe.stamp_s + delay_s, probe.stamp_s,
                                                     ECHO_PROBE), probe.stamp_s + delay_s)


def diagnostic(result):
    """Return ``(name, level, message, values)`` of the tick's diagnostics message."""
    msgs = [m for t, m in result.outputs if t == '/diagnostics']
    assert msgs, 'expected a diagnostics message this tick'
    return ma.diagnostics_from_msg(msgs[0])[1][0]


def push(runtime, t, com=(0.035, 0.0), vel=(0.5, 0.0)):
    """Give ``runtime`` a pushed state at ``t`` (s; COM m, velocity m/s) and tick."""
    standing_inputs(runtime, t, com, vel)
    return runtime.tick(t)
