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
                 settle_s: float = 2.0, tick_s: float = 1e-3, push=None,
                 delays=(0.0, 0.0)) -> WalkLog:
    """
    Stand 0.2 s, walk ``n_steps`` landings, stop, stand ``settle_s``: the WalkLog.

    ``push``: ``(time after t0 s, force (3,) N)`` to push the mock once while walking;
    ``delays``: the loop's input and output delays (s).
    """
    runtime.reset()
    loop = SimulatedRobotLoop(runtime, input_delay_s=delays[0], output_delay_s=delays[1])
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


def measure(input_delay_s: float = 0.0, output_delay_s: float = 0.0) -> list:
    """
    Return one summary line per walk of doc/design/walking.md's table (figures in mm, ms).

    Forward 0.25 m steps, sideways 0.12 m, turning 0.3 rad/s, forward with turning; each
    10 steps, stop, 2 s standing, with the given transport delays (s).
    """
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    from footstep_planner.walking.footsteps import VelocityCommand

    class Timed(PlannerRuntime):
        def tick(self, now_s):
            res = super().tick(now_s)
            regen = any(e.startswith('walking plan') for e in res.events)
            (self.regen_s if regen else self.other_s).append(res.duration_s)
            return res

    rt = Timed(DETERMINISTIC)
    rt.warm_up()
    lines = []
    for name, cmd, t0 in (('forward', VelocityCommand(0.3125, 0.0, 0.0), 100.0),
                          ('sideways', VelocityCommand(0.0, 0.075, 0.0), 200.0),
                          ('turning', VelocityCommand(0.0, 0.0, 0.3), 300.0),
                          ('forward+turn', VelocityCommand(0.25, 0.0, 0.3), 400.0)):
        rt.regen_s, rt.other_s, late0 = [], [], rt.late_whole_body
        log = walk_on_mock(rt, t0, 10, cmd, delays=(input_delay_s, output_delay_s))
        land = max(math.hypot(x - log.planned_step(s, t).x, y - log.planned_step(s, t).y)
                   for t, s, x, y, _ in log.landings)
        dc = 1e3 * np.array([g for _, g in log.dcm_to_command_m])
        dp = 1e3 * np.array([g for _, g in log.dcm_to_pattern_m])
        r, o = 1e3 * np.array(rt.regen_s), 1e3 * np.array(rt.other_s)
        lines.append(
            f'{name}: fallen={log.fallen} landings={len(log.landings)} replans={log.replans} '
            f'landing error max={land * 1e3:.4f} mm; DCM-command max={dc.max():.1f} '
            f'p50={np.median(dc):.1f} mm; DCM-pattern max={dp.max():.1f} '
            f'p50={np.median(dp):.1f} mm; late whole body={rt.late_whole_body - late0}; '
            f'regenerating ticks {r.size} median={np.median(r):.2f} max={r.max():.2f} ms; '
            f'other ticks median={np.median(o):.3f} p99={np.percentile(o, 99):.2f} ms')
    return lines


if __name__ == '__main__':
    import sys
    for line in measure(*map(float, sys.argv[1:3])):
        print(line)
