# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Turn the optimiser's answer, or a zero-step decision, into a RecoveryPlan.

The optimised horizon (N samples) is extended by holding the final ZMP until the output
horizon (>= 5 s, paper section V: "the joint trajectory for the succeeding five seconds"),
and the COM of the whole extended reference comes from the core's stable
``com_trajectory`` (eq. 28), so it settles on the final support instead of drifting.

Zero-step plans: when the ZMP that satisfies eq. 30 without a step lies
inside the support, the plan only shifts the ZMP. With both soles flat and axis-aligned
(the planner does not turn the feet) the support polygon is the convex hull of two equal
rectangles, i.e. the Minkowski sum of one rectangle with the segment joining the sole
centres: a point is inside when some point of the segment is within the rectangle's half
sizes of it, a 1-D interval test per axis with no hull to build.
"""
from __future__ import annotations

from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.steps import step_positions, zmp_reference
from footstep_planner.optimizer.swing import sole_trajectories
from footstep_planner.types import Footstep, RecoveryPlan
import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def last_zmp_change(zmp_ref) -> int:
    """
    Return the sample after the last ZMP change of ``zmp_ref`` (N, 2) m, 0 if none.

    The first sample of the last constant stretch, scanned from the end, where a plan's
    final support is (design note, "plan_builder").
    """
    for k in range(zmp_ref.shape[0] - 1, 0, -1):
        if zmp_ref[k, 0] != zmp_ref[k - 1, 0] or zmp_ref[k, 1] != zmp_ref[k - 1, 1]:
            return k
    return 0


def _com(lq, com0, vel0, ref):
    com = np.empty_like(ref)
    vel = np.empty_like(ref)
    for axis in range(2):
        com[:, axis], vel[:, axis] = lq.com_trajectory(com0[axis], vel0[axis], ref[:, axis])
    return com, vel


def build_step_plan(prob, z, lq, t0_s: float, n_out: int, a_side: str, origin,
                    cost: float, evaluations: int, feasible: bool, reason: str,
                    com0, vel0) -> RecoveryPlan:
    """
    Return the three-step plan for search parameters ``z = (x1, y1, t1)``.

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
    dt = prob[pb.DT]
    b_side = 'right' if a_side == 'left' else 'left'
    steps = (Footstep(a_side, p1[0] + ox, p1[1] + oy, t0_s + k1 * dt),
             Footstep(b_side, p2[0] + ox, p2[1] + oy, t0_s + k2 * dt),
             Footstep(a_side, p3[0] + ox, p3[1] + oy, t0_s + k3 * dt))
    left, right = (a_pos, b_pos) if a_side == 'left' else (b_pos, a_pos)
    lc, rc = (a_contact, b_contact) if a_side == 'left' else (b_contact, a_contact)
    params = np.array([p1[0] + ox, p1[1] + oy, p2[0] + ox, p2[1] + oy, k1 * dt])
    return RecoveryPlan(t0_s=t0_s, dt_s=dt, com_height_m=lq.com_height_m, footsteps=steps,
                        zmp_ref=ref, com=com, com_vel=vel, left_sole=left,
                        right_sole=right, left_contact=lc, right_contact=rc,
                        cost=float(cost), evaluations=int(evaluations),
                        feasible=bool(feasible), reason=reason, params=params)


def build_zero_step_plan(lq, t0_s: float, n_out: int, p0, target, centre, k_return: int,
                         left_xy, right_xy, com0, vel0, reason: str) -> RecoveryPlan:
    """
    Return the plan without a step: the ZMP moves to ``target``, then to ``centre``.

    To ``target`` (m) at sample 2 (``problem.LIFT_SAMPLE``) and to ``centre`` (m) at
    ``k_return``; eq. 30 holds when ``target`` comes from ``zero_step_target``.
    """
    ref = np.empty((n_out, 2))
    ref[:pb.LIFT_SAMPLE] = p0
    ref[pb.LIFT_SAMPLE:k_return] = target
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


def inside_double_support(point, left_xy, right_xy, sole_length_m: float,
                          sole_width_m: float, margin_m: float = 0.0) -> bool:
    """Return True when ``point`` (m) lies in the double-support polygon shrunk by ``margin_m``."""
    half = (0.5 * sole_length_m - margin_m, 0.5 * sole_width_m - margin_m)
    if half[0] < 0.0 or half[1] < 0.0:
        return False
    t_lo, t_hi = 0.0, 1.0
    for axis in range(2):
        start = left_xy[axis]
        d = right_xy[axis] - start
        rel = point[axis] - start
        # need |rel - t d| <= half[axis]
        if abs(d) < 1e-12:
            if abs(rel) > half[axis]:
                return False
            continue
        a = (rel - half[axis]) / d
        b = (rel + half[axis]) / d
        if a > b:
            a, b = b, a
        t_lo, t_hi = max(t_lo, a), min(t_hi, b)
    return t_lo <= t_hi


def zero_step_target(p0: float, xi0: float, rho: float, centre: float = 0.0,
                     rho_return: float = 0.0) -> float:
    """
    Return the ZMP (m) that satisfies eq. 30 without a step.

    It is held from sample 2 (``problem.LIFT_SAMPLE``) until the return sample ``k_r``, then
    the ZMP goes back to ``centre``:

        0 = p0 - xi0 + rho^2 (q - p0) + rho^k_r (centre - q)

    ``rho_return`` = rho^k_r; 0 means never return (``q = p0 + (xi0 - p0) / rho^2``).
    """
    r2 = rho ** pb.LIFT_SAMPLE
    return (xi0 - p0 + r2 * p0 - rho_return * centre) / (r2 - rho_return)
