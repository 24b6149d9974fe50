# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The replay's planner: the node's own inputs and runtime, deterministic, probes off."""
from footstep_planner.bags.replay_runtime import live_delay_inputs, node_inputs, planner_runtime
from msg_adapters.planner_inputs import PLANNER_INPUTS


def test_the_replay_reads_the_nodes_own_input_table():
    table, topics = node_inputs()
    assert set(table) <= set(PLANNER_INPUTS)
    assert {'com_state', 'zmp', 'lfsensor', 'rfsensor', 'joint_states'} <= set(table)
    assert set(topics) >= set(table)


def test_the_live_delay_inputs_are_the_echoes_and_the_probes():
    table, topics = live_delay_inputs()
    assert set(table) == {'command_echo', 'output_probe'}
    assert topics == {'command_echo': 'command_echo', 'output_probe': 'output_probe'}


def test_the_runtime_works_in_pieces_and_sends_no_probes_of_its_own():
    runtime, period_s = planner_runtime({'node.tick_period_s': 0.002})
    assert period_s == 0.002
    assert runtime.params['node.deterministic_work'] is True
    assert runtime.params['node.probe_period_s'] == 0.0
