# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
One push recovery in closed loop: planner + DCM stabiliser on the independent LIPM.

The simulation (footstep_planner.lipm.simulator) is a continuous pendulum integrated by RK4 at
1 kHz, not the planner's discrete model. Every millisecond the measured state goes to the
trigger; on a trigger the planner replans. A stabiliser under the planner moves the ZMP
within the sole to track the planned divergent component (``lipm.simulator.DcmStabilizer``:
``p = p_plan + (1 + k / omega)(xi - xi_plan)``; the design note, "Closing the loop"), and
the ZMP is clipped to the support polygon of the feet on the floor: the pendulum can
only be pushed by the floor it stands on. The feet follow the plan's sole trajectories.

A push is recovered when, at the end, the COM is within 2 cm of the centre of the final
support and at rest (< 2 cm/s), both feet are down, and every executed step respected
the step limits.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math

from footstep_planner.lipm.simulator import (clip_to_polygon, DcmStabilizer, LipmSimulator,
                                             support_polygon)
from footstep_planner.optimizer.planner import PlannerState
from footstep_planner.types import RecoveryPlan
import numpy as np

SIM_DT_S = 0.001
SETTLE_M = 0.02
REST_MPS = 0.02


@dataclass
class PushResult:
    """Outcome of one simulated push (SI units)."""

    recovered: bool
    steps: int
    replans: int
    final_error_m: float
    final_speed_mps: float
    limits_ok: bool
    fell: bool
    landings: list = field(default_factory=list)   # (side, x, y, t) as executed
    first_plan_steps: int = 0


def half_sine_force(t_s: float, start_s: float, duration_s: float, peak_n: float,
                    direction) -> tuple:
    """Return the horizontal push (N): ``peak sin(pi (t - start) / duration)`` during it."""
    if not start_s <= t_s < start_s + duration_s:
        return 0.0, 0.0
    f = peak_n * math.sin(math.pi * (t_s - start_s) / duration_s)
    return f * direction[0], f * direction[1]


def _step_ok(side, x, y, other, params) -> bool:
    w_min = params['limits.sole_width_m'] + params['limits.min_inner_distance_m']
    width = (y - other[1]) if side == 'left' else (other[1] - y)
    return (abs(x - other[0]) <= params['limits.step_length_max_m'] + 1e-6
            and w_min - 1e-6 <= width <= params['limits.step_width_max_m'] + 1e-6)


@dataclass
class _Run:
    """What one push has done so far: feet (m), contacts, the running plan, the landings."""

    feet: dict
    contact: dict = field(default_factory=lambda: {'left': True, 'right': True})
    zmp: tuple = (0.0, 0.0)
    plan: RecoveryPlan | None = None
    replans: int = 0
    landings: list = field(default_factory=list)
    limits_ok: bool = True
    first_plan_steps: int = -1


def _sim_and_stabilizer(p: dict, mass_kg: float, stabilizer_gain_per_s: float) -> tuple:
    """Return the independent LIPM at 1 kHz and the DCM stabiliser, from planner params."""
    sole_l, sole_w = p['limits.sole_length_m'], p['limits.sole_width_m']
    sim = LipmSimulator(com_height_m=p['com_height_m'], mass_kg=mass_kg,
                        gravity_mps2=p['gravity_mps2'], dt_s=SIM_DT_S)
    stab = DcmStabilizer(sim.omega, stabilizer_gain_per_s,
                         (0.5 * sole_l - 0.03, 0.5 * sole_w - 0.02))
    return sim, stab


def _replan_if_triggered(planner, run: _Run, sim, t: float) -> None:
    """Show the trigger the measured state at ``t`` (s); replan when it fires."""
    com, vel = sim.com, sim.com_vel
    state = PlannerState(zmp=run.zmp, com=(com[0], com[1]), com_vel=(vel[0], vel[1]),
                         left_sole=run.feet['left'], right_sole=run.feet['right'], time_s=t,
                         left_contact=run.contact['left'], right_contact=run.contact['right'])
    if planner.should_replan(state):
        run.plan = planner.replan(state)
        run.replans += 1
        if run.first_plan_steps < 0:
            run.first_plan_steps = len(run.plan.footsteps)


def _follow_plan(run: _Run, t: float, p: dict) -> tuple:
    """
    Return the plan's ``(com, com_vel, zmp)`` at ``t`` (s) and move the feet as it says.

    Each landing is recorded and checked against the step limits. Without a plan the robot
    stands: the reference is the origin at rest.
    """
    plan = run.plan
    if plan is None:
        return np.array([0.0, 0.0]), np.zeros(2), np.array([0.0, 0.0])
    s = (t - plan.t0_s) / plan.dt_s
    k = min(int(math.floor(s + 1e-9)), plan.n_samples - 2)
    a = min(max(s - k, 0.0), 1.0)
    com_plan = (1 - a) * plan.com[k] + a * plan.com[k + 1]
    vel_plan = (1 - a) * plan.com_vel[k] + a * plan.com_vel[k + 1]
    zmp_plan = plan.zmp_ref[k]
    new_contact = {'left': bool(plan.left_contact[k]),
                   'right': bool(plan.right_contact[k])}
    new_feet = {'left': tuple(plan.left_sole[k, :2]),
                'right': tuple(plan.right_sole[k, :2])}
    for side in ('left', 'right'):
        if new_contact[side] and not run.contact[side]:
            other = 'right' if side == 'left' else 'left'
            x, y = new_feet[side]
            run.landings.append((side, x, y, t))
            run.limits_ok &= _step_ok(side, x, y, new_feet[other], p)
    run.contact, run.feet = new_contact, new_feet
    return com_plan, vel_plan, zmp_plan


def _outcome(sim, run: _Run, fell: bool) -> PushResult:
    """Return the PushResult: recovered if settled at rest on both feet within the limits."""
    feet, contact = run.feet, run.contact
    centre = 0.5 * (np.asarray(feet['left']) + np.asarray(feet['right']))
    err = float(np.hypot(*(sim.com - centre)))
    speed = float(np.hypot(*sim.com_vel))
    recovered = (not fell and err <= SETTLE_M and speed <= REST_MPS and run.limits_ok
                 and contact['left'] and contact['right'])
    return PushResult(recovered=recovered, steps=len(run.landings), replans=run.replans,
                      final_error_m=err, final_speed_mps=speed, limits_ok=run.limits_ok,
                      fell=fell, landings=run.landings,
                      first_plan_steps=max(run.first_plan_steps, 0))


def simulate_push(planner, direction, peak_n: float, duration_s: float = 0.1,
                  mass_kg: float = 53.0, start_s: float = 0.2, total_s: float = 5.0,
                  stabilizer_gain_per_s: float = 2.0) -> PushResult:
    """
    Push a robot standing at the origin and return whether it recovered (module doc).

    Args:
        planner: a FootPlacementPlanner (its params give the model and the step limits).
        direction: horizontal push direction (any length, normalised here).
        peak_n: peak of the half-sine push (N).
        duration_s: duration of the push (s).
        mass_kg: mass of the simulated pendulum (kg).
        start_s: when the push starts (s).
        total_s: simulated time (s); the run stops early when the robot falls.
        stabilizer_gain_per_s: gain of the DCM stabiliser (1/s).

    Returns:
        The PushResult (SI units).

    """
    p = planner.params
    half_w = 0.5 * p['limits.nominal_width_m']
    sole_l, sole_w = p['limits.sole_length_m'], p['limits.sole_width_m']
    sim, stab = _sim_and_stabilizer(p, mass_kg, stabilizer_gain_per_s)
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    planner.trigger.reset((0.0, 0.0))
    run = _Run(feet={'left': (0.0, half_w), 'right': (0.0, -half_w)})
    fell = False
    for i in range(int(round(total_s / SIM_DT_S))):
        t = i * SIM_DT_S
        com, vel = sim.com, sim.com_vel
        _replan_if_triggered(planner, run, sim, t)
        com_plan, vel_plan, zmp_plan = _follow_plan(run, t, p)
        cmd = stab.zmp(com, vel, com_plan, vel_plan, zmp_plan)
        down = [run.feet[s] for s in ('left', 'right') if run.contact[s]]
        cmd = clip_to_polygon(cmd, support_polygon(down, sole_l, sole_w))
        run.zmp = (float(cmd[0]), float(cmd[1]))
        sim.step(cmd, half_sine_force(t, start_s, duration_s, peak_n, u))
        if np.hypot(*(sim.com - np.mean([run.feet['left'], run.feet['right']], axis=0))) > 1.0:
            fell = True
            break
    return _outcome(sim, run, fell)
