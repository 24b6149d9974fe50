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
from footstep_planner.optimizer.swing import (accel_coefficients, airborne_swing, poly4,
                                              sole_trajectories)
import numba
import numpy as np

TWO_PI = 2.0 * math.pi
# fused multiply-add and no signed-zero care: a few ulp, no reordering of the recurrences
FAST = {'contract', 'nsz'}
# the per-sample loop: also no NaN/inf (all inputs finite), so LLVM may vectorise it
VECTOR = {'contract', 'nsz', 'nnan', 'ninf', 'reassoc'}


@numba.njit(cache=True, nogil=True, fastmath=VECTOR)
def _segment(prob, k0, k_end, q, xi_end, e, hip_fy, swing_d, w2, peaks):
    """
    Sample k0 .. k_end-1 with constant ZMP ``q`` (m) on the stance foot.

    The stance hip's lateral offset is ``hip_fy``; the other foot swings by ``swing_d``
    (m). ``e`` = eta_k0 - q (convergent component), ``xi_end`` = xi at k_end; ``peaks``
    = running maxima (squared relative acceleration, squared hip-ankle horizontal
    distance). Returns the eta error at k_end and the updated peaks. One kernel on
    purpose: split into its two passes it ran 5-9 % slower (design note, "cost").
    """
    qx, qy = q
    fx, fy = q                  # the stance foot is where the ZMP is
    xi_end_x, xi_end_y = xi_end
    ex, ey = e
    sw_dx, sw_dy = swing_d
    acc2, reach2 = peaks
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
    return (ex * g, ey * g), (max(acc2, a_max), max(reach2, h_max))


@numba.njit(cache=True, nogil=True, inline='always')
def _hip2(cx, cy, hip_fy, fx, fy):
    hx = cx - fx
    hy = cy + hip_fy - fy
    return hx * hx + hy * hy


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _step_phase(prob, k0, k_end, q, xi_end, e, r, hip_fy, foot, target, w2, peaks):
    """
    One single-support phase: the swing foot's reach at lift-off, then its swing.

    The ZMP is at the stance foot ``q`` (hip offset ``hip_fy``); the other foot, still
    on the floor at its lift-off sample, swings from ``foot`` to ``target`` (m). ``r`` =
    rho^(k_end - k0). Returns the eta error at k_end and the updated peaks.
    """
    qx, qy = q
    cx = qx + 0.5 * ((xi_end[0] - qx) * r + e[0])
    cy = qy + 0.5 * ((xi_end[1] - qy) * r + e[1])
    reach2 = max(peaks[1], _hip2(cx, cy, -hip_fy, foot[0], foot[1]))
    return _segment(prob, k0, k_end, q, xi_end, e, hip_fy,
                    (target[0] - foot[0], target[1] - foot[1]), w2, (peaks[0], reach2))


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _xi_at_landings(prob, p1, p2, c, k1):
    """
    Return xi (m) at lift-off and at the first two landings (eq. 25-27 / com_kernel).

    Backward from the held final ZMP ``c``: within a segment of constant q,
    ``xi_start - q = rho^m (xi_end - q)``; xi at the third landing is ``c`` itself.
    """
    o_rho = pb.RHO_POW
    r_sw = prob[o_rho + int(prob[pb.N_SWING])]
    xi2 = (p2[0] + r_sw * (c[0] - p2[0]), p2[1] + r_sw * (c[1] - p2[1]))
    xi1 = (p1[0] + r_sw * (xi2[0] - p1[0]), p1[1] + r_sw * (xi2[1] - p1[1]))
    r_1 = prob[o_rho + k1 - pb.LIFT_SAMPLE]
    bx, by = prob[pb.BX], prob[pb.BY]
    xil = (bx + r_1 * (xi1[0] - bx), by + r_1 * (xi1[1] - by))
    return xil, xi1, xi2


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _double_support_start(prob, xil, hip_a, w2):
    """
    Sample the double-support start: 0 .. LIFT_SAMPLE-1, ZMP at p0.

    Both feet are down (section IV). Returns eta - p0 at lift-off and the peaks (squared
    acceleration, squared reach).
    """
    p0x, p0y = prob[pb.P0X], prob[pb.P0Y]
    mu = prob[pb.MU]
    k_lift = pb.LIFT_SAMPLE
    acc2 = 0.0
    reach2 = 0.0
    ex = prob[pb.ETA0X] - p0x
    ey = prob[pb.ETA0Y] - p0y
    for k in range(k_lift):
        r = prob[pb.RHO_POW + k_lift - k]
        dx = 0.5 * ((xil[0] - p0x) * r + ex)
        dy = 0.5 * ((xil[1] - p0y) * r + ey)
        a2 = w2 * w2 * (dx * dx + dy * dy)
        if a2 > acc2:
            acc2 = a2
        reach2 = max(reach2, _hip2(p0x + dx, p0y + dy, hip_a, prob[pb.AX], prob[pb.AY]),
                     _hip2(p0x + dx, p0y + dy, -hip_a, prob[pb.BX], prob[pb.BY]))
        ex *= mu
        ey *= mu
    return (ex, ey), (acc2, reach2)


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _air_phase(prob, k0, k_end, q, xi_end, e, hip_fy, swing, w2, peaks):
    """
    Sample k0 .. k_end-1 with constant ZMP ``q`` (m) while foot A is still in the air.

    Only the stance foot B (hip offset ``hip_fy``) reaches; A accelerates as ``swing = (1 /
    k1, ax, ay, az)``, polynomials (m/s^2) in tau = k / k1 (``swing.airborne_swing``);
    ``e``, ``xi_end``, ``peaks`` and the return value as in ``_segment`` (eq. 28).
    """
    n = int(prob[pb.N_SAMPLES])
    m = k_end - k0
    _, o_mu, o_rev_n, _ = pb.table_offsets(n)
    o_rev = o_rev_n + n - m                    # rho^(m - j) at o_rev + j
    half_w2 = 0.5 * w2
    kx, ky = half_w2 * (xi_end[0] - q[0]), half_w2 * (xi_end[1] - q[1])
    fx_e, fy_e = half_w2 * e[0], half_w2 * e[1]
    rx, ry = q[0] - prob[pb.BX], q[1] + hip_fy - prob[pb.BY]
    inv_k1, cx, cy, cz = swing
    acc2, reach2 = peaks
    for j in range(m):
        r, g = prob[o_rev + j], prob[o_mu + j]
        acx = kx * r + fx_e * g           # COM acceleration of the LIPM (m/s^2)
        acy = ky * r + fy_e * g
        tau = (k0 + j) * inv_k1
        bx = acx - poly4(cx, tau)         # the airborne foot relative to the COM
        by = acy - poly4(cy, tau)
        bz = poly4(cz, tau)
        acc2 = max(acc2, acx * acx + acy * acy, bx * bx + by * by + bz * bz)
        hx = rx + acx / w2                # stance hip over the stance ankle (m)
        hy = ry + acy / w2
        reach2 = max(reach2, hx * hx + hy * hy)
    g = prob[o_mu + m]
    return (e[0] * g, e[1] * g), (acc2, reach2)


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _airborne_first_step(prob, p1, k1, xil, xi1, hip_a, w2):
    """
    Sample 0 .. k1-1 when foot A is in the air at the replan: it lands on P1 at ``k1``.

    ZMP at p0, then on B from LIFT_SAMPLE (as without a swing state); returns eta - B at
    k1 and the peaks.
    """
    dur = k1 * prob[pb.DT]
    cx, cy, cz = airborne_swing(prob, p1[0], p1[1], k1)
    swing = (1.0 / k1, accel_coefficients(cx, dur), accel_coefficients(cy, dur),
             accel_coefficients(cz, dur))
    p0 = (prob[pb.P0X], prob[pb.P0Y])
    b = (prob[pb.BX], prob[pb.BY])
    e = (prob[pb.ETA0X] - p0[0], prob[pb.ETA0Y] - p0[1])
    e, peaks = _air_phase(prob, 0, pb.LIFT_SAMPLE, p0, xil, e, -hip_a, swing, w2, (0.0, 0.0))
    e = (e[0] + (p0[0] - b[0]), e[1] + (p0[1] - b[1]))
    return _air_phase(prob, pb.LIFT_SAMPLE, k1, b, xi1, e, -hip_a, swing, w2, peaks)


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _after_third_landing(prob, e, c, p2, p3, k3, hip_a, w2, peaks):
    """
    Return the peaks including the third landing and the horizon's last sample.

    From the third landing xi = C: the COM goes straight to C with decaying
    acceleration, so only these two samples can hold a maximum.
    """
    n = int(prob[pb.N_SAMPLES])
    acc2, reach2 = peaks
    ex, ey = e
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
        reach2 = max(reach2, _hip2(c[0] + dx, c[1] + dy, hip_a, p3[0], p3[1]),
                     _hip2(c[0] + dx, c[1] + dy, -hip_a, p2[0], p2[1]))
    return acc2, reach2


@numba.njit(cache=True, nogil=True, fastmath=FAST, inline='always')
def _step_violation(prob, p1, p2, t1_s):
    """Return how far (m, s) the steps break the length, width and landing-time limits."""
    bx, by, sgn = prob[pb.BX], prob[pb.BY], prob[pb.SGN]
    l_max, w_min, w_max = prob[pb.L_MAX], prob[pb.W_MIN], prob[pb.W_MAX]
    v_step = 0.0
    d1 = abs(p1[0] - bx) - l_max
    d2 = abs(p2[0] - p1[0]) - l_max
    v_step += max(d1, 0.0) + max(d2, 0.0)
    wid1 = sgn * (p1[1] - by)        # A lies on its own side of B
    wid2 = sgn * (p1[1] - p2[1])     # B lies on its own side of A: no crossing
    v_step += max(w_min - wid1, 0.0) + max(wid1 - w_max, 0.0)
    v_step += max(w_min - wid2, 0.0) + max(wid2 - w_max, 0.0)
    # first landing time outside its limits (the search box reaches past them)
    v_step += max(prob[pb.T1_MIN] - t1_s, 0.0) + max(t1_s - prob[pb.T1_MAX], 0.0)
    return v_step


@numba.njit(cache=True, nogil=True, fastmath=FAST)
def evaluate_parts(z, prob):
    """
    Return the cost's parts for candidate ``z = (x1 m, y1 m, t1 s)``.

    Steps: landings and steps (eq. 30), xi at the landings, the double-support start,
    the three single-support phases, the settling after the third landing, the limits.

    Returns
        ``(peak foot-to-COM acceleration m/s^2, step violation m, reach violation m)``.

    """
    nsw = int(prob[pb.N_SWING])
    k_lift = pb.LIFT_SAMPLE
    k1, k2, k3 = landing_samples(z[2], prob[pb.DT], nsw, int(prob[pb.N_SAMPLES]), k_lift)
    p1 = (z[0], z[1])
    p2 = second_step(prob, p1[0], p1[1], k1, k2, k3)
    p3 = third_step(prob, p2[0], p2[1])
    c = (0.5 * (p2[0] + p3[0]), 0.5 * (p2[1] + p3[1]))
    a = (prob[pb.AX], prob[pb.AY])
    b = (prob[pb.BX], prob[pb.BY])
    hip_a = prob[pb.SGN] * prob[pb.HIP_Y]
    w2 = prob[pb.OMEGA] * prob[pb.OMEGA]
    r_sw = prob[pb.RHO_POW + nsw]
    xil, xi1, xi2 = _xi_at_landings(prob, p1, p2, c, k1)
    # A swings to P1 over B, B to P2 over P1, A from P1 to P3 over P2; at each change of
    # support the convergent component's error moves to the new ZMP
    if prob[pb.AIR] != 0.0:
        e, peaks = _airborne_first_step(prob, p1, k1, xil, xi1, hip_a, w2)
    else:
        e, peaks = _double_support_start(prob, xil, hip_a, w2)
        e = (e[0] + (prob[pb.P0X] - b[0]), e[1] + (prob[pb.P0Y] - b[1]))
        e, peaks = _step_phase(prob, k_lift, k1, b, xi1, e, prob[pb.RHO_POW + k1 - k_lift],
                               -hip_a, a, p1, w2, peaks)
    e = (e[0] + (b[0] - p1[0]), e[1] + (b[1] - p1[1]))
    e, peaks = _step_phase(prob, k1, k2, p1, xi2, e, r_sw, hip_a, b, p2, w2, peaks)
    e = (e[0] + (p1[0] - p2[0]), e[1] + (p1[1] - p2[1]))
    e, peaks = _step_phase(prob, k2, k3, p2, c, e, r_sw, -hip_a, p1, p3, w2, peaks)
    e = (e[0] + (p2[0] - c[0]), e[1] + (p2[1] - c[1]))
    acc2, reach2 = _after_third_landing(prob, e, c, p2, p3, k3, hip_a, w2, peaks)
    v_step = _step_violation(prob, p1, p2, z[2])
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
    Compute ``evaluate_parts`` by brute force, the independent reference.

    Whole arrays, the core's ``com_trajectory`` (eq. 28) and every sample of the horizon.
    ``lq`` is the SingularLQ of the same model.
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
