# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner node's runtime and inputs, set up for a replay.

A replay runs what the node runs: its input table, its runtime warmed up the same way (with
the deferred work counted per tick, so outputs land in the same ticks every time) and the
act times the live node gave its decisions, read back from the bag. The live node's output
probes and the bridge's echoes, when the bag has them, are replayed too, so the replay
plans with the output delay they measured live; the replay sends no probes of its own (no
bridge would echo them).
"""
from __future__ import annotations

from footstep_planner.bags.reader import BagReader, DecodeError
from footstep_planner.exceptions import InputError


def node_inputs() -> tuple:
    """
    Return the planner node's own input table and its default topic per role.

    The table maps role -> (message class, msg_adapters converter).
    """
    from footstep_planner.runtime.planner_runtime import INPUT_TOPICS
    from msg_adapters.planner_inputs import REQUIRED_INPUTS as INPUTS
    return INPUTS, INPUT_TOPICS


def live_delay_inputs() -> tuple:
    """
    Return the optional inputs that replay the live output-delay measurements.

    As ``(table, topics)``: role -> (message class, msg_adapters converter), and role ->
    the node's topic, for the bridge's ``command_echo`` and the live ``output_probe``.
    """
    from msg_adapters.inputs import time_reference_to_probe
    from msg_adapters.planner_inputs import OPTIONAL_INPUTS
    from sensor_msgs.msg import TimeReference
    table = dict(OPTIONAL_INPUTS, output_probe=(TimeReference, time_reference_to_probe))
    return table, {role: role for role in table}


def recorded_act_times(reader: BagReader, remap: dict) -> dict:
    """
    Return {sample stamp (ns): act time (s)} of the live decisions recorded in the bag.

    From ``/planner_decision``: a live plan is dated from the live input age and measured
    output delay, which the bag does not hold, so the replay takes its dates from here.
    """
    from footstep_planner.timing.latency import stamp_key
    import msg_adapters as ma
    names = [n for n in reader.topics if remap.get(n, n) == '/planner_decision']
    out = {}
    for m in reader.messages(topics=names) if names else ():
        try:
            d = ma.time_reference_to_decision(reader.decode(m))
        except (DecodeError, InputError):
            continue
        out[stamp_key(d.sample_stamp_s)] = d.act_time_s
    return out


def planner_runtime(params: dict | None):
    """
    Return (runtime, tick period s): the node's runtime, warmed up like the node does.

    Its deferred work is counted in pieces per tick (``node.deterministic_work``) so that every
    output goes out in the same tick on every replay; it sends no output probes.
    """
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    params = dict(params or {})
    params['node.deterministic_work'] = True
    params['node.probe_period_s'] = 0.0   # the live probes come from the bag
    runtime = PlannerRuntime(params)
    runtime.warm_up()
    return runtime, runtime.params['node.tick_period_s']
