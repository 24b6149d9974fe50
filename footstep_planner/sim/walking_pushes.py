# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
IHMC's push-recovery walking protocol on the mock, in process (issue 11).

Adapted to our robot: walk a goal list of ``STEPS`` steps of ``STEP_M`` (0.25 m, each
landing 0.25 m ahead of the last one, the feet at ``limits.nominal_width_m``; the step
duration is ``walking.step_duration_s``), push the waist once for ``PUSH_S`` (0.05 s,
constant) with ``force = dv * mass / PUSH_S`` (so the push changes the COM velocity by
``dv`` m/s) at 0.2, 0.45 or 0.7 of the swing of step ``PUSHED_STEP``, or at 0.45 of the
double support after it, forward, backward, outward or inward. The mock's push acts at
its COM (its waist carries the COM in the LIPM it integrates).

Directions: forward +x, backward -x (the walk goes along +x); *outward* pushes the robot
away from the stance foot's side toward the swing foot's side, *inward* the other way
(IHMC). In double support the "swing foot" is the one that lifts next (the trailing foot).

Success, as IHMC's: no fall, and the base (the mock's waist) ends inside a box of
+-``BOX_M`` (0.3 m) in x and y around the midpoint of the last two steps of the walk. The
run goes through ``SimulatedRobotLoop`` (bridge, mock, the runtime with the walking mode:
the trigger against the walking plan, DIRECT from the swing state, the walk resumed
toward the goals after the recovery). Deterministic work (``node.deterministic_work``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

STEPS = 10
STEP_M = 0.25
PUSHED_STEP = 4          # the 4th landing's swing (0-based 3: a steady step)
PUSH_S = 0.05
BOX_M = 0.3
PHASES = ('swing 0.2', 'swing 0.45', 'swing 0.7', 'double 0.45')
DIRECTIONS = ('forward', 'backward', 'outward', 'inward')
#: the task's targets (m/s) and IHMC's Atlas values, per direction
TARGET_DV = {'forward': 0.5, 'backward': 0.5, 'outward': 0.4, 'inward': 0.2}
ATLAS_DV = {'forward': 0.8, 'backward': 0.8, 'outward': 0.6, 'inward': 0.3}
#: the dv rungs climbed per direction and phase (m/s)
LADDER = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
DETERMINISTIC = {'node.deterministic_work': True, 'node.work_pieces_per_tick': 3}


@dataclass
class CaseResult:
    """One protocol case: the push, the outcome and what happened."""

    direction: str
    phase: str
    dv_mps: float
    recovered: bool = False
    fallen: bool = False
    base_error_m: tuple = (math.nan, math.nan)   # base - box centre (x, y) m at the end
    replans: int = 0
    resumed: int = 0
    push_time_s: float = math.nan
    landings: list = field(default_factory=list)   # (t s, side, x m, y m)
    recovery: object = None    # the first plan adopted after the push (a RecoveryPlan)
    events: list = field(default_factory=list)

    def summary(self) -> dict:
        """Return the case as plain JSON values."""
        return {'direction': self.direction, 'phase': self.phase, 'dv_mps': self.dv_mps,
                'recovered': self.recovered, 'fallen': self.fallen,
                'base_error_m': list(self.base_error_m), 'replans': self.replans,
                'resumed': self.resumed, 'landings': len(self.landings)}


def goal_list(width_m: float, steps: int = STEPS, step_m: float = STEP_M) -> list:
    """Return the walk's goals ``[(side, (x m, y m, yaw rad))]``: left first, along +x."""
    goals = []
    for n in range(1, steps + 1):
        side = 'left' if n % 2 else 'right'
        goals.append((side, (step_m * n, 0.5 * width_m * (1 if side == 'left' else -1),
                             0.0)))
    return goals


def push_time_s(steps: list, phase: str, pushed: int = PUSHED_STEP) -> tuple:
    """
    Return ``(t s, side of the swing foot)`` of a phase of the walk's planned ``steps``.

    ``steps``: the walker's ``WalkingStep`` list in landing order; ``phase``: one of
    ``PHASES``: a share of step ``pushed``'s swing (lift-off to landing), or of the double
    support after its landing (to the next lift-off), whose swing foot is the next to lift.
    """
    kind, share = phase.split()
    step = steps[pushed - 1]
    if kind == 'swing':
        return step.t_lift_s + float(share) * (step.t_land_s - step.t_lift_s), step.side
    after = steps[pushed]
    return step.t_land_s + float(share) * (after.t_lift_s - step.t_land_s), after.side


def push_force_n(direction: str, swing_side: str, dv_mps: float, mass_kg: float) -> list:
    """Return the push (N, world, (3,)): ``dv * mass / PUSH_S`` along ``direction``."""
    out = 1.0 if swing_side == 'left' else -1.0    # toward the swing side, in y
    unit = {'forward': (1.0, 0.0), 'backward': (-1.0, 0.0), 'outward': (0.0, out),
            'inward': (0.0, -out)}[direction]
    f = dv_mps * mass_kg / PUSH_S
    return [f * unit[0], f * unit[1], 0.0]


def run_case(runtime, direction: str, phase: str, dv_mps: float, t0_s: float = 100.0,
             settle_s: float = 2.0, max_s: float = 30.0) -> CaseResult:
    """
    Walk the protocol once with one push and judge it (module doc).

    Args:
        runtime: a warmed-up ``PlannerRuntime`` (reset here).
        direction: one of ``DIRECTIONS``; phase: one of ``PHASES``.
        dv_mps: the push's velocity change (m/s); 0 walks unpushed.
        t0_s: the simulated clock's start (s); settle_s: standing time judged after the
            walk (s); max_s: the longest simulated run (s).

    Returns:
        The CaseResult.

    """
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop
    runtime.reset()
    loop = SimulatedRobotLoop(runtime)
    loop.arm(t0_s)
    driver = loop.driver
    mass_kg = float(getattr(driver, 'mass_kg'))   # the mock's (the protocol runs on the mock)
    goals = goal_list(runtime.walker.limits.nominal_width_m)
    res = CaseResult(direction, phase, dv_mps)
    replans0, resumed0 = runtime.replans, runtime.walking_resumes
    contacts = {'left': True, 'right': True}
    t_push, end_s, k = math.inf, math.inf, 0
    while True:
        t = t0_s + 1e-3 * k
        if k == 200:
            runtime.start_walking(goals=goals)
        if k > 200 and math.isinf(t_push) and runtime.walking:
            t_rel, side = push_time_s(runtime.walker.goal_steps, phase)
            t_push = t_rel
            res.push_time_s = t_push
            swing_side = side
        if dv_mps > 0.0 and abs(t - t_push) < 0.5e-3:
            driver.apply_push(push_force_n(direction, swing_side, dv_mps, mass_kg),
                              PUSH_S, 'constant')
        _, out = loop.step(t)
        res.events += out.events
        if out.replanned and res.recovery is None and t >= t_push:
            res.recovery = out.plan
        _landings(driver, contacts, t, res)
        if k > 200 and t > t_push and not runtime.walking and runtime._walk_request is None \
                and math.isinf(end_s):
            end_s = t + settle_s
        if t >= end_s or res.fallen or t - t0_s > max_s:
            break
        k += 1
    res.replans = runtime.replans - replans0
    res.resumed = runtime.walking_resumes - resumed0
    _judge(res, driver, goals)
    return res


def _landings(driver, contacts: dict, t_s: float, res: CaseResult) -> None:
    """Log the mock's touch-downs and a fall into ``res``."""
    status = driver.status()
    for side in ('left', 'right'):
        now = status[f'{side}_contact']
        if now and not contacts[side]:
            p = driver.kin.sole[side].translation
            res.landings.append((t_s, side, float(p[0]), float(p[1])))
        contacts[side] = now
    res.fallen = res.fallen or bool(status['fallen'])


def _judge(res: CaseResult, driver, goals: list) -> None:
    """Recovered: no fall, the walk ended, the base inside the box (module doc)."""
    (_, (x1, y1, _)), (_, (x2, y2, _)) = goals[-2], goals[-1]
    base = driver.kin.waist.translation
    err = (float(base[0]) - 0.5 * (x1 + x2), float(base[1]) - 0.5 * (y1 + y2))
    res.base_error_m = err
    res.recovered = (not res.fallen and abs(err[0]) <= BOX_M and abs(err[1]) <= BOX_M)


def largest_recovered(runtime, direction: str, phase: str, ladder: tuple) -> tuple:
    """
    Return ``(largest dv m/s recovered, [CaseResult])`` over every rung of ``ladder`` (m/s).

    Every rung is run (a smaller push may fail where a larger one is recovered: the
    results keep them all); 0 when none is recovered.
    """
    cases = [run_case(runtime, direction, phase, dv) for dv in ladder]
    return max([c.dv_mps for c in cases if c.recovered], default=0.0), cases


def run_protocol(params: dict | None = None, ladder: tuple = LADDER,
                 directions=DIRECTIONS, phases=PHASES, progress=None) -> dict:
    """
    Run the protocol per direction and phase: the largest recovered dv beside the targets.

    Args:
        params: planner parameters over the defaults (``walking.step_duration_s`` sets the
            step duration); the deterministic work is added.
        ladder: the dv rungs (m/s, rising); directions, phases: the cells run.
        progress: called ``progress(direction, phase, dv m/s)`` after each cell, or None.

    Returns:
        ``{'table': {direction: {phase: dv m/s}}, 'failed_dv': {direction: {phase: [dv]}},
        'targets', 'atlas', 'targets_met', 'cases': [...]}``.

    """
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    runtime = PlannerRuntime(dict(params or {}, **DETERMINISTIC))
    runtime.warm_up()
    table: dict = {}
    failed: dict = {}
    cases: list = []
    for direction in directions:
        for phase in phases:
            best, tried = largest_recovered(runtime, direction, phase, ladder)
            table.setdefault(direction, {})[phase] = best
            failed.setdefault(direction, {})[phase] = [
                c.dv_mps for c in tried if not c.recovered]
            cases += [c.summary() for c in tried]
            if progress is not None:
                progress(direction, phase, best)
    # met: the target and every rung up to it recovered
    met = {d: all(v >= TARGET_DV[d] - 1e-9 and not [f for f in failed[d][ph]
                                                    if f <= TARGET_DV[d] + 1e-9]
                  for ph, v in table[d].items()) for d in table}
    return {'step_m': STEP_M, 'steps': STEPS, 'push_s': PUSH_S, 'box_m': BOX_M,
            'step_duration_s': runtime.walker.generator.period_s,
            'table': table, 'failed_dv': failed, 'targets': TARGET_DV, 'atlas': ATLAS_DV,
            'targets_met': met, 'cases': cases}


def plot_protocol(result: dict, path: str) -> str:
    """Write the table as grouped bars (PNG at ``path``), targets and Atlas marked."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    table = result['table']
    dirs = list(table)
    phases = list(next(iter(table.values())))
    fig, ax = plt.subplots(figsize=(8, 4))
    width = 0.8 / len(phases)
    for i, ph in enumerate(phases):
        xs = np.arange(len(dirs)) + (i - 0.5 * (len(phases) - 1)) * width
        ax.bar(xs, [table[d][ph] for d in dirs], width, label=ph)
    for j, d in enumerate(dirs):
        ax.hlines(result['targets'][d], j - 0.4, j + 0.4, colors='k', linestyles='--')
        ax.hlines(result['atlas'][d], j - 0.4, j + 0.4, colors='r', linestyles=':')
    ax.set_xticks(np.arange(len(dirs)), dirs)
    ax.set_ylabel('largest recovered dv (m/s)')
    ax.set_title('pushed while walking (mock): -- target, : IHMC Atlas')
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
