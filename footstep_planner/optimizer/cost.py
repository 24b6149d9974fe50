# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Evaluation of one candidate (paper section IV): ZMP reference -> swing -> COM -> cost.

The cost is the paper's heuristic: the maximum over the horizon of the acceleration of
each foot relative to the COM (m/s^2), plus a penalty when a kinematic limit is broken
(``penalty_offset + penalty_gain * violation_m``), so DIRECT is steered back towards
feasible steps and an infeasible push still yields the least-bad plan:

* step length / width of the first step around the stance foot and of the second around
  the first (the third closes at the nominal width), first landing time within limits,
* no leg crossing: lateral centre distance >= sole width + minimum inner gap,
* leg reach: hip-to-ankle distance <= reach ratio x (thigh + shank) for every foot on the
  floor at every sample (hip = COM - hip_below_com, +-hip_offset_y; ankle above the sole).

``evaluate`` is the compiled hot path. It computes eq. 28's COM exactly as the core's
``com_kernel`` does (divergent component backward from the final ZMP, convergent one
forward), but segment by segment: for a step-function ZMP the backward recurrence within
a segment of constant q is ``xi_k - q = rho^(k_end - k) (xi_k_end - q)`` and the forward
one ``eta_k - q = mu^(k - k0) (eta_k0 - q)``, both read from tables, as is the cycloid's
phase (swing.py), so each sample is independent of the previous one: the per-sample loop
has no carried dependency and vectorises (SIMD). numba cannot vectorise a max reduction,
so the loop stores the per-sample squares into the problem's scratch area and a second,
4-way unrolled pass takes the maxima. After the third landing the COM moves on a straight
line to the final ZMP with decaying acceleration, so only that landing and the last
sample are examined. ``reference_cost`` is the plain version (arrays,
``SingularLQ.com_trajectory``, every sample); the tests hold the two equal to 1e-9.
"""
from __future__ import annotations

import math

from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.steps import (landing_samples, second_step, step_positions,
                                              third_step, zmp_reference)
from footstep_planner.optimizer.swing import sole_trajectories
import numba
import numpy as np

TWO_PI = 2.0 * math.pi
# fused multiply-add and no signed-zero care: a few ulp, no reordering of the recurrences
FAST = {'contract', 'nsz'}
# the per-sample loop: also no NaN/inf (all inputs finite), so LLVM may vectorise it
VECTOR = {'contract', 'nsz', 'nnan', 'ninf', 'reassoc'}


@numba.njit(cache=True, nogil=True, fastmath=VECTOR)
def _segment(prob, k0, k_end, qx, qy, xi_end_x, xi_end_y, ex, ey, fx, fy, hip_fy,
             sw_dx, sw_dy, w2, acc2, reach2):
    """
    Sample k0 ..

    k_end-1 with constant ZMP q (m), the stance foot at (fx, fy) (hip lateral offset ``hip_fy``)
    and the other foot swinging by (sw_dx, sw_dy) m.

    ``ex, ey`` = eta_k0 - q (convergent component); returns the updated eta error at
    k_end and the running maxima of the squared relative acceleration and hip-ankle
    horizontal distance.
    """
    m = k_end - k0
    n = int(prob[pb.N_SAMPLES])
    t_sw = m * prob[pb.DT]
    gain_h = TWO_PI / (t_sw * t_sw)            # cycloid horizontal accel per metre (1/s^2)
    az0 = 0.5 * prob[pb.STEP_H] * TWO_PI * gain_h  # vertical accel amplitude (m/s^2)
    ax0 = sw_dx * gain_h
    ay0 = sw_dy * gain_h
    _, o_mu, o_rev_n, _ = pb.table_offsets(n)
    o_rev = o_rev_n + n - m                    # rho^(m - j) at o_rev + j
    o_trig = pb.trig_row(n, m)
    o_sin = o_trig + m
    # acceleration units: a_k = w2 (x_k - q) = kx rho^(m-j) + fx_e mu^j (eq. 28 per segment)
    half_w2 = 0.5 * w2
    inv_w2 = 1.0 / w2
    kx = half_w2 * (xi_end_x - qx)
    ky = half_w2 * (xi_end_y - qy)
    fx_e = half_w2 * ex
    fy_e = half_w2 * ey
    rx = qx - fx
    ry = qy + hip_fy - fy
    # pass 1, element-wise (SIMD): squared accelerations and reach per sample into the
    # scratch area; numba cannot vectorise a max reduction, so pass 2 does it with four
    # independent running maxima
    o_acc = pb.scratch_offset(n)
    o_reach = o_acc + n
    # unsigned indices: no negative-index wraparound test, so the loop vectorises
    u_rev, u_mu = np.uint64(o_rev), np.uint64(o_mu)
    u_cos, u_sin = np.uint64(o_trig), np.uint64(o_sin)
    u_acc, u_reach = np.uint64(o_acc), np.uint64(o_reach)
    for j in range(np.uint64(m)):
        r = prob[u_rev + j]
        g = prob[u_mu + j]
        acx = kx * r + fx_e * g           # COM acceleration of the LIPM (m/s^2)
        acy = ky * r + fy_e * g
        a2 = acx * acx + acy * acy
        s = prob[u_sin + j]
        bx = acx - ax0 * s                # swing foot relative to the COM
        by = acy - ay0 * s
        bz = az0 * prob[u_cos + j]
        b2 = bx * bx + by * by + bz * bz
        prob[u_acc + j] = a2 if a2 > b2 else b2
        hx = rx + acx * inv_w2            # hip over the stance ankle (m)
        hy = ry + acy * inv_w2
        prob[u_reach + j] = hx * hx + hy * hy
    a0 = a1 = a2_ = a3 = acc2
    h0 = h1 = h2 = h3 = reach2
    m4 = np.uint64(m - m % 4)
    for j in range(np.uint64(0), m4, np.uint64(4)):
        v0 = prob[u_acc + j]
        v1 = prob[u_acc + j + np.uint64(1)]
        v2 = prob[u_acc + j + np.uint64(2)]
        v3 = prob[u_acc + j + np.uint64(3)]
        a0 = a0 if a0 > v0 else v0
        a1 = a1 if a1 > v1 else v1
        a2_ = a2_ if a2_ > v2 else v2
        a3 = a3 if a3 > v3 else v3
        u0 = prob[u_reach + j]
        u1 = prob[u_reach + j + np.uint64(1)]
        u2 = prob[u_reach + j + np.uint64(2)]
        u3 = prob[u_reach + j + np.uint64(3)]
        h0 = h0 if h0 > u0 else u0
        h1 = h1 if h1 > u1 else u1
        h2 = h2 if h2 > u2 else u2
        h3 = h3 if h3 > u3 else u3
    for j in range(m4, np.uint64(m)):
        v0 = prob[u_acc + j]
        u0 = prob[u_reach + j]
        a0 = a0 if a0 > v0 else v0
        h0 = h0 if h0 > u0 else u0
    a_max = max(max(a0, a1), max(a2_, a3))
    h_max = max(max(h0, h1), max(h2, h3))
    g = prob[o_mu + m]
    return ex * g, ey * g, max(acc2, a_max), max(reach2, h_max)


@numba.njit(cache=True, nogil=True, inline='always')
def _hip2(cx, cy, hip_fy, fx, fy):
    hx = cx - fx
    hy = cy + hip_fy - fy
    return hx * hx + hy * hy


@numba.njit(cache=True, nogil=True, fastmath=FAST)
def evaluate_parts(z, prob):
    """(peak relative acceleration m/s^2, step violation m, reach violation m) of
    candidate ``z = (x1, y1, t1)``."""
    n = int(prob[pb.N_SAMPLES])
    nsw = int(prob[pb.N_SWING])
    k_lift = pb.LIFT_SAMPLE
    k1, k2, k3 = landing_samples(z[2], prob[pb.DT], nsw, n, k_lift)
    x1 = z[0]
    y1 = z[1]
    x2, y2 = second_step(prob, x1, y1, k1, k2, k3)
    x3, y3 = third_step(prob, x2, y2)
    cx = 0.5 * (x2 + x3)
    cy = 0.5 * (y2 + y3)
    sgn = prob[pb.SGN]
    hip_a = sgn * prob[pb.HIP_Y]
    hip_b = -hip_a
    o_rho = pb.RHO_POW
    w = prob[pb.OMEGA]
    w2 = w * w
    mu = prob[pb.MU]
    ax, ay = prob[pb.AX], prob[pb.AY]
    bx, by = prob[pb.BX], prob[pb.BY]
    p0x, p0y = prob[pb.P0X], prob[pb.P0Y]
    # xi at the segment ends, backward from the held final ZMP (eq. 25-27 / com_kernel)
    xi3x, xi3y = cx, cy
    xi2x = x2 + prob[o_rho + nsw] * (xi3x - x2)
    xi2y = y2 + prob[o_rho + nsw] * (xi3y - y2)
    xi1x = x1 + prob[o_rho + nsw] * (xi2x - x1)
    xi1y = y1 + prob[o_rho + nsw] * (xi2y - y1)
    xil_x = bx + prob[o_rho + k1 - k_lift] * (xi1x - bx)
    xil_y = by + prob[o_rho + k1 - k_lift] * (xi1y - by)
    acc2 = 0.0
    reach2 = 0.0
    # samples 0, 1: ZMP at p0, both feet down
    ex = prob[pb.ETA0X] - p0x
    ey = prob[pb.ETA0Y] - p0y
    for k in range(k_lift):
        r = prob[o_rho + k_lift - k]
        dx = 0.5 * ((xil_x - p0x) * r + ex)
        dy = 0.5 * ((xil_y - p0y) * r + ey)
        a2 = w2 * w2 * (dx * dx + dy * dy)
        if a2 > acc2:
            acc2 = a2
        reach2 = max(reach2, _hip2(p0x + dx, p0y + dy, hip_a, ax, ay),
                     _hip2(p0x + dx, p0y + dy, hip_b, bx, by))
        ex *= mu
        ey *= mu
    # lift-off samples count as contact of the swinging foot: check its reach there
    ex += p0x - bx
    ey += p0y - by
    r = prob[o_rho + k1 - k_lift]
    reach2 = max(reach2, _hip2(bx + 0.5 * ((xi1x - bx) * r + ex),
                               by + 0.5 * ((xi1y - by) * r + ey), hip_a, ax, ay))
    ex, ey, acc2, reach2 = _segment(prob, k_lift, k1, bx, by, xi1x, xi1y, ex, ey, bx, by,
                                    hip_b, x1 - ax, y1 - ay, w2, acc2, reach2)
    ex += bx - x1
    ey += by - y1
    r = prob[o_rho + nsw]
    reach2 = max(reach2, _hip2(x1 + 0.5 * ((xi2x - x1) * r + ex),
                               y1 + 0.5 * ((xi2y - y1) * r + ey), hip_b, bx, by))
    ex, ey, acc2, reach2 = _segment(prob, k1, k2, x1, y1, xi2x, xi2y, ex, ey, x1, y1,
                                    hip_a, x2 - bx, y2 - by, w2, acc2, reach2)
    ex += x1 - x2
    ey += y1 - y2
    reach2 = max(reach2, _hip2(x2 + 0.5 * ((xi3x - x2) * r + ex),
                               y2 + 0.5 * ((xi3y - y2) * r + ey), hip_a, x1, y1))
    ex, ey, acc2, reach2 = _segment(prob, k2, k3, x2, y2, xi3x, xi3y, ex, ey, x2, y2,
                                    hip_b, x3 - x1, y3 - y1, w2, acc2, reach2)
    ex += x2 - cx
    ey += y2 - cy
    # third landing: xi = C from here on, COM goes straight to C (|acc| decays)
    for rep in range(2):
        if rep == 1:  # the last sample of the horizon
            f = prob[pb.table_offsets(n)[1] + (n - 1 - k3)]  # mu^(n-1-k3)
            ex *= f
            ey *= f
        dx = 0.5 * ex
        dy = 0.5 * ey
        a2 = w2 * w2 * (dx * dx + dy * dy)
        if a2 > acc2:
            acc2 = a2
        reach2 = max(reach2, _hip2(cx + dx, cy + dy, hip_a, x3, y3),
                     _hip2(cx + dx, cy + dy, hip_b, x2, y2))
    # kinematic limits
    l_max, w_min, w_max = prob[pb.L_MAX], prob[pb.W_MIN], prob[pb.W_MAX]
    v_step = 0.0
    d1 = abs(x1 - bx) - l_max
    d2 = abs(x2 - x1) - l_max
    v_step += max(d1, 0.0) + max(d2, 0.0)
    wid1 = sgn * (y1 - by)           # A lies on its own side of B
    wid2 = sgn * (y1 - y2)           # B lies on its own side of A: no crossing
    v_step += max(w_min - wid1, 0.0) + max(wid1 - w_max, 0.0)
    v_step += max(w_min - wid2, 0.0) + max(wid2 - w_max, 0.0)
    # first landing time outside its limits (the search box reaches past them)
    v_step += max(prob[pb.T1_MIN] - z[2], 0.0) + max(z[2] - prob[pb.T1_MAX], 0.0)
    v_reach = max(math.sqrt(reach2 + prob[pb.HLEG2]) - prob[pb.REACH], 0.0)
    return math.sqrt(acc2), v_step, v_reach


@numba.njit(cache=True, nogil=True)
def evaluate(z, prob):
    """Cost (m/s^2) of candidate ``z = (x1 m, y1 m, t1 s)`` for the replan in ``prob``."""
    acc, v_step, v_reach = evaluate_parts(z, prob)
    v = v_step + v_reach
    if v > 0.0:
        return acc + prob[pb.PEN_OFF] + prob[pb.PEN_GAIN] * v
    return acc


def reference_cost(prob: np.ndarray, z, lq) -> tuple:
    """
    Brute-force ``evaluate_parts``: whole arrays, the core's ``com_trajectory`` (eq.

    28) and every sample of the horizon. ``lq`` is the SingularLQ of the same model.
    """
    n = int(prob[pb.N_SAMPLES])
    ref = zmp_reference(prob, z, n)
    x0 = 0.5 * (prob[[pb.XI0X, pb.XI0Y]] + prob[[pb.ETA0X, pb.ETA0Y]])
    v0 = 0.5 * prob[pb.OMEGA] * (prob[[pb.XI0X, pb.XI0Y]] - prob[[pb.ETA0X, pb.ETA0Y]])
    com = np.empty((n, 2))
    for axis in range(2):
        com[:, axis], _ = lq.com_trajectory(x0[axis], v0[axis], ref[:, axis])
    acc_com = np.zeros((n, 3))
    acc_com[:, :2] = lq.omega ** 2 * (com - ref)
    a_pos, a_acc, a_contact, b_pos, b_acc, b_contact = sole_trajectories(prob, z, n)
    peak = max(np.linalg.norm(acc_com - a_acc, axis=1).max(),
               np.linalg.norm(acc_com - b_acc, axis=1).max())
    sgn = prob[pb.SGN]
    worst = 0.0
    for pos, contact, side in ((a_pos, a_contact, sgn), (b_pos, b_contact, -sgn)):
        hip = com + np.array([0.0, side * prob[pb.HIP_Y]])
        d = np.sqrt(np.sum((hip - pos[:, :2]) ** 2, axis=1) + prob[pb.HLEG2])
        worst = max(worst, float(d[contact].max()))
    v_reach = max(worst - prob[pb.REACH], 0.0)
    _, p1, p2, _ = step_positions(prob, z)
    b = (prob[pb.BX], prob[pb.BY])
    v_step = 0.0
    for (sx, sy), (fx, fy), s in ((p1, b, sgn), (p2, p1, -sgn)):
        v_step += max(abs(sx - fx) - prob[pb.L_MAX], 0.0)
        width = s * (sy - fy)
        v_step += max(prob[pb.W_MIN] - width, 0.0) + max(width - prob[pb.W_MAX], 0.0)
    v_step += max(prob[pb.T1_MIN] - z[2], 0.0) + max(z[2] - prob[pb.T1_MAX], 0.0)
    return float(peak), float(v_step), float(v_reach)
