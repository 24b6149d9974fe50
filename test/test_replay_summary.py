# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""What a replay reports: totals, the real-time factor, and when it is not ok."""
import json

from footstep_planner.bags.replay_summary import ReplaySummary
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState


def test_totals_and_realtime_factor():
    s = ReplaySummary(bag='b', duration_s=6.0, wall_time_s=0.25,
                      messages_read={'/com_state': 600, '/zmp': 400})
    d = s.to_dict()
    assert d['ok'] and d['messages_total'] == 1000 and d['realtime_factor'] == 24.0
    assert json.loads(json.dumps(d)) == d             # plain data: what --json prints
    assert ReplaySummary(bag='b').to_dict()['realtime_factor'] is None


def test_damage_undecodable_messages_or_an_interruption_are_not_ok():
    assert not ReplaySummary(bag='b', damage=['chunk 3: bad crc']).ok
    assert not ReplaySummary(bag='b', undecodable=1).ok
    assert not ReplaySummary(bag='b', interrupted=True).ok


def test_a_replan_is_recorded_as_plain_data_with_its_steps():
    from footstep_planner.bags.replay_summary import _plan_record
    planner = FootPlacementPlanner.from_yaml()
    w = planner.params['limits.nominal_width_m']
    plan = planner.replan(PlannerState(zmp=(0.0, 0.0), com=(0.03, 0.0), com_vel=(0.6, 0.0),
                                       left_sole=(0.0, w / 2), right_sole=(0.0, -w / 2),
                                       time_s=2.0))
    rec = _plan_record(2.001, plan)
    assert rec['t_s'] == 2.001 and rec['state_time_s'] == plan.t0_s
    assert len(rec['steps']) == len(plan.footsteps) >= 1
    assert json.loads(json.dumps(rec)) == rec
    assert _plan_record(3.0, None) == {'t_s': 3.0}
