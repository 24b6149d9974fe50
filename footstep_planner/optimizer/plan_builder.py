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

from footstep_planner.lipm.singular_lq import com_kernel
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.steps import step_positions
from footstep_planner.optimizer.swing import fill_first_swing, fill_swing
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


@numba.njit(cache=True, nogil=True)
def step_plan_arrays(prob, x1, y1, x2, y2, x3, y3, k1, k2, k3, n_out, origin_x, origin_y,
                     com0_x, com0_y, vel0_x, vel0_y, omega, lam, mu, residual_tol_m):
    """
    Build every sample array of a three-step plan in one compiled pass.

    One pass because the tick builds the whole 5 s plan, and Python-level slicing and
    checks cost more than the arithmetic.

    The stepped ZMP reference (``steps.zmp_reference``: p0 for samples 0, 1, stance foot B,
    P1, P2, then the centre of P2 and P3), the COM of eq. 28 from it (``com_kernel``, the
    stable form, in the local frame where the state was given), both soles' cycloid swings
    (``swing.sole_trajectories``), then everything shifted by the origin (m) back to the
    world frame. Returns ``(zmp_ref, com, com_vel, a_pos, a_contact, b_pos, b_contact)``:
    (n, 2) m, (n, 2) m, (n, 2) m/s, (n, 3) m, (n,) bool, (n, 3) m, (n,) bool.
    """
    n = n_out
    ref = np.empty((n, 2))
    cx, cy = 0.5 * (x2 + x3), 0.5 * (y2 + y3)
    for k in range(n):
        if k < pb.LIFT_SAMPLE:
            ref[k, 0], ref[k, 1] = prob[pb.P0X], prob[pb.P0Y]
        elif k < k1:
            ref[k, 0], ref[k, 1] = prob[pb.BX], prob[pb.BY]
        elif k < k2:
            ref[k, 0], ref[k, 1] = x1, y1
        elif k < k3:
            ref[k, 0], ref[k, 1] = x2, y2
        else:
            ref[k, 0], ref[k, 1] = cx, cy
    com = np.empty((n, 2))
    vel = np.empty((n, 2))
    axis_ref = np.empty(n)
    axis_com = np.empty(n)
    axis_vel = np.empty(n)
    for axis in range(2):
        for k in range(n):
            axis_ref[k] = ref[k, axis]
        x0, v0 = (com0_x, vel0_x) if axis == 0 else (com0_y, vel0_y)
        com_kernel(x0, v0, axis_ref, omega, lam, mu, residual_tol_m, axis_com, axis_vel)
        for k in range(n):
            com[k, axis] = axis_com[k]
            vel[k, axis] = axis_vel[k]
    dt, h = prob[pb.DT], prob[pb.STEP_H]
    a_pos, b_pos, acc = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    a_contact = np.empty(n, dtype=np.bool_)
    b_contact = np.empty(n, dtype=np.bool_)
    fill_first_swing(prob, a_pos, acc, a_contact, x1, y1, k1, k2)
    fill_swing(a_pos, acc, a_contact, x1, y1, x3, y3, k2, k3, dt, h, k2, n)
    fill_swing(b_pos, acc, b_contact, prob[pb.BX], prob[pb.BY], x2, y2, k1, k2, dt, h, 0, n)
    for k in range(n):
        ref[k, 0] += origin_x
        ref[k, 1] += origin_y
        com[k, 0] += origin_x
        com[k, 1] += origin_y
        a_pos[k, 0] += origin_x
        a_pos[k, 1] += origin_y
        b_pos[k, 0] += origin_x
        b_pos[k, 1] += origin_y
    return ref, com, vel, a_pos, a_contact, b_pos, b_contact


def build_step_plan(prob, z, lq, t0_s: float, n_out: int, a_side: str, origin,
                    cost: float, evaluations: int, feasible: bool, reason: str,
                    com0, vel0) -> RecoveryPlan:
    """
    Return the three-step plan for search parameters ``z = (x1, y1, t1)``.

    ``prob`` holds the state in a local frame shifted by ``origin`` (m); outputs are
    shifted back to the world frame. ``a_side`` is the foot that steps first. The sample
    arrays come from ``step_plan_arrays`` (the same values as ``steps.zmp_reference``,
    ``lq.com_trajectory`` and ``swing.sole_trajectories``).
    """
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    ox, oy = float(origin[0]), float(origin[1])
    ref, com, vel, a_pos, a_contact, b_pos, b_contact = step_plan_arrays(
        prob, p1[0], p1[1], p2[0], p2[1], p3[0], p3[1], k1, k2, k3, int(n_out), ox, oy,
        float(com0[0]), float(com0[1]), float(vel0[0]), float(vel0[1]), lq.omega, lq.lam,
        lq.mu, lq.residual_tol_m)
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
