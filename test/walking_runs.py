# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Walks of the runtime on the mock through SimulatedRobotLoop, logged for the tests."""
from dataclasses import dataclass, field
import math

from footstep_planner.sim.robot_loop import SimulatedRobotLoop
import numpy as np

#: the deferred whole-body work counted in pieces, not seconds: the same walk every run
DETERMINISTIC = {'node.deterministic_work': True, 'node.work_pieces_per_tick': 3}
SIDES = ('left', 'right')


@dataclass
class WalkLog:
    """What a walk did: landings on the mock, the plan's steps, DCM gaps, the end."""

    landings: list = field(default_factory=list)    # (t s, side, x m, y m, yaw rad) on the mock
    planned: dict = field(default_factory=dict)     # (side, t_land ms) -> WalkingStep
    dcm_to_command_m: list = field(default_factory=list)   # (t, |xi - commanded xi|)
    dcm_to_pattern_m: list = field(default_factory=list)   # (t, |xi - pattern's xi|)
    replans: int = 0
    fallen: bool = False
    events: list = field(default_factory=list)
    stood_at_s: float = math.nan
    loop: object = None

    def planned_step(self, side: str, t_s: float):
        """Return the planned step of ``side`` landing nearest ``t_s`` (s)."""
        steps = [s for (sd, _), s in self.planned.items() if sd == side]
        return min(steps, key=lambda s: abs(s.t_land_s - t_s))


def _record_landings(loop, contacts: dict, t_s: float, log: WalkLog) -> None:
    status = loop.driver.status()
    for side in SIDES:
        now = status[f'{side}_contact']
        if now and not contacts[side]:
            sole = loop.driver.kin.sole[side]
            yaw = math.atan2(sole.rotation[1, 0], sole.rotation[0, 0])
            log.landings.append((t_s, side, float(sole.translation[0]),
                                 float(sole.translation[1]), yaw))
        contacts[side] = now
    log.fallen = log.fallen or status['fallen']


def _record_dcm(runtime, loop, t_s: float, log: WalkLog) -> None:
    """Log the mock's DCM against the command the trigger follows and the pattern's."""
    com = loop.driver.read_estimate()[0]
    trigger = runtime.planner.trigger
    if trigger.following:
        log.dcm_to_command_m.append((t_s, trigger.deviation_m(com.position, com.velocity,
                                                              t_s)))
    pattern = runtime.walker.pattern
    if runtime.walking and pattern is not None and t_s >= pattern.t0_s:
        sample = pattern.sample(t_s)
        omega = runtime.planner.omega
        xi = com.position[:2] + com.velocity[:2] / omega
        planned = np.asarray(sample.com) + np.asarray(sample.com_vel) / omega
        log.dcm_to_pattern_m.append((t_s, float(np.hypot(*(xi - planned)))))


def walk_on_mock(runtime, t0_s: float, n_steps: int, command=None, goals=None,
                 settle_s: float = 2.0, tick_s: float = 1e-3, push=None) -> WalkLog:
    """
    Stand 0.2 s, walk ``n_steps`` landings, stop, stand ``settle_s``: the WalkLog.

    ``push``: ``(time after t0 s, force (3,) N)`` to push the mock once while walking.
    """
    runtime.reset()
    loop = SimulatedRobotLoop(runtime)
    loop.arm(t0_s)
    log = WalkLog(loop=loop)
    replans0 = runtime.replans
    contacts = dict.fromkeys(SIDES, True)
    k, stop_at, end_s = 0, None, math.inf
    while True:
        t = t0_s + k * tick_s
        if k == 200:
            runtime.start_walking(command, goals)
        if push is not None and abs(t - (t0_s + push[0])) < 0.5 * tick_s:
            loop.push(push[1])
        _, res = loop.step(t)
        log.events += res.events
        for step in runtime.walker.steps:
            log.planned[(step.side, int(round(step.t_land_s * 1e3)))] = step
        _record_landings(loop, contacts, t, log)
        _record_dcm(runtime, loop, t, log)
        if stop_at is None and len(log.landings) >= n_steps:
            runtime.stop_walking()
            stop_at = t
        if k > 200 and not runtime.walking and math.isinf(end_s):
            log.stood_at_s, end_s = t, t + settle_s
        if t >= end_s or log.fallen or k > 100000:
            break
        k += 1
    log.replans = runtime.replans - replans0
    return log
