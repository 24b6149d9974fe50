# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What a replay did: its summary and the record of each replan.

:class:`ReplaySummary` is what ``footstep-planner replay`` prints (and gives as ``--json``);
:func:`_plan_record` is one decision in the form the summary and the offline demo's live
decisions share, so a replay can be compared with the run it replays.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class ReplaySummary:
    """What a replay did, as printed and as ``--json``. Times in s of bag time."""

    bag: str
    out: str = ''
    duration_s: float = 0.0
    start_time_s: float = 0.0
    messages_read: dict = field(default_factory=dict)      # bag topic -> count
    ticks: int = 0
    triggers_s: list = field(default_factory=list)
    replans: list = field(default_factory=list)            # dicts: t_s, cost, steps, ...
    rejected: dict = field(default_factory=dict)           # role -> count
    rejection_reasons: list = field(default_factory=list)  # first few, verbatim
    published: dict = field(default_factory=dict)          # output topic -> count
    events: list = field(default_factory=list)
    damage: list = field(default_factory=list)
    undecodable: int = 0
    interrupted: bool = False
    wall_time_s: float = 0.0

    @property
    def ok(self) -> bool:
        """Whether the replay ran to the end on an undamaged, decodable bag."""
        return not (self.damage or self.undecodable or self.interrupted)

    def to_dict(self) -> dict:
        """Return the summary as plain data (``--json``), with totals."""
        out = dict(self.__dict__)
        out['ok'] = self.ok
        out['messages_total'] = sum(self.messages_read.values())
        out['realtime_factor'] = (self.duration_s / self.wall_time_s
                                  if self.wall_time_s > 0 else None)
        return out


def _plan_record(now_s: float, plan) -> dict:
    """Return one replan as plain data: tick time, plan start, cost, steps (s, m)."""
    if plan is None:
        return {'t_s': now_s}
    # t_s: the tick that replanned (bag log time); state_time_s: the plan's start, the time
    # it acts (from the recorded /planner_decision when the bag has it, as live)
    return {'t_s': now_s, 'state_time_s': float(plan.t0_s), 'cost': float(plan.cost),
            'feasible': bool(plan.feasible),
            'evaluations': int(plan.evaluations), 'reason': plan.reason,
            'steps': [{'side': f.side, 'x': float(f.x), 'y': float(f.y),
                       't_land_s': float(f.t_land_s)} for f in plan.footsteps]}
