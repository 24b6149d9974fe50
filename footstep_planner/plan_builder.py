"""Turn the optimiser's answer into a RecoveryPlan on the state's clock.

The optimised horizon (N samples) is extended by holding the final ZMP until the output
horizon (>= 5 s, paper section V: "the joint trajectory for the succeeding five seconds"),
and the COM of the whole extended reference comes from the core's stable
``com_trajectory`` (eq. 28), so it settles on the final support instead of drifting.
"""
from __future__ import annotations

import numpy as np

from footstep_planner import problem as pb
from footstep_planner.steps import step_positions, zmp_reference
from footstep_planner.swing import sole_trajectories
from footstep_planner.types import Footstep, RecoveryPlan


def _com(lq, com0, vel0, ref):
    com = np.empty_like(ref)
    vel = np.empty_like(ref)
    for axis in range(2):
        com[:, axis], vel[:, axis] = lq.com_trajectory(com0[axis], vel0[axis], ref[:, axis])
    return com, vel


def build_step_plan(prob, z, lq, t0_s: float, n_out: int, a_side: str, origin,
                    cost: float, evaluations: int, feasible: bool, reason: str,
                    com0, vel0) -> RecoveryPlan:
    """The three-step plan for search parameters ``z = (x1, y1, t1)``.

    ``prob`` holds the state in a local frame shifted by ``origin`` (m); outputs are
    shifted back to the world frame. ``a_side`` is the foot that steps first.
    """
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    ox, oy = origin
    ref = zmp_reference(prob, z, n_out)
    com, vel = _com(lq, com0, vel0, ref)
    a_pos, _, a_contact, b_pos, _, b_contact = sole_trajectories(prob, z, n_out)
    for arr in (ref, com, a_pos, b_pos):
        arr[:, 0] += ox
        arr[:, 1] += oy
    com_world = com
    dt = prob[pb.DT]
    b_side = 'right' if a_side == 'left' else 'left'
    steps = (Footstep(a_side, p1[0] + ox, p1[1] + oy, t0_s + k1 * dt),
             Footstep(b_side, p2[0] + ox, p2[1] + oy, t0_s + k2 * dt),
             Footstep(a_side, p3[0] + ox, p3[1] + oy, t0_s + k3 * dt))
    left, right = (a_pos, b_pos) if a_side == 'left' else (b_pos, a_pos)
    lc, rc = (a_contact, b_contact) if a_side == 'left' else (b_contact, a_contact)
    params = np.array([p1[0] + ox, p1[1] + oy, p2[0] + ox, p2[1] + oy, k1 * dt])
    return RecoveryPlan(t0_s=t0_s, dt_s=dt, com_height_m=lq.com_height_m, footsteps=steps,
                        zmp_ref=ref, com=com_world, com_vel=vel, left_sole=left,
                        right_sole=right, left_contact=lc, right_contact=rc,
                        cost=float(cost), evaluations=int(evaluations),
                        feasible=bool(feasible), reason=reason, params=params)


def build_zero_step_plan(lq, t0_s: float, n_out: int, p0, target, centre, k_return: int,
                         left_xy, right_xy, com0, vel0, reason: str) -> RecoveryPlan:
    """No step: the ZMP moves to ``target`` (m) at sample 2 and to ``centre`` (m) at
    ``k_return`` (eq. 30 holds when ``target`` comes from ``support.zero_step_target``)."""
    ref = np.empty((n_out, 2))
    ref[:2] = p0
    ref[2:k_return] = target
    ref[k_return:] = centre
    com, vel = _com(lq, com0, vel0, ref)
    cost = float(np.max(np.hypot(*(lq.omega ** 2 * (com - ref)).T)))
    left = np.zeros((n_out, 3))
    right = np.zeros((n_out, 3))
    left[:, :2] = left_xy
    right[:, :2] = right_xy
    ones = np.ones(n_out, dtype=bool)
    return RecoveryPlan(t0_s=t0_s, dt_s=lq.dt_s, com_height_m=lq.com_height_m, footsteps=(),
                        zmp_ref=ref, com=com, com_vel=vel, left_sole=left, right_sole=right,
                        left_contact=ones, right_contact=ones.copy(), cost=cost,
                        evaluations=0, feasible=True, reason=reason, params=np.zeros(0))
